//! Robustness of the loaders: no input file may make seatdyn panic (or hang), and every rejection names the
//! file and the line and gives a hint.
//!
//! A small structured fuzzer, deterministic and dependency-free: a xorshift RNG mutates the seed pairs
//! (tests/data/branched.yaml/.urdf, and postures/*.yaml with the models/*.urdf they name when those exist) by
//! byte flips, line deletion/duplication/swaps, number replacement (0, -1, nan, inf, 1e308, ...), name swaps
//! and typos, removed keys and attributes, unicode, huge strings and truncation, and runs
//! `Model::from_texts`, then `System::new`, linearisation, modes and FRFs, under `catch_unwind` with a
//! watchdog for hangs. Inputs that load become new seeds, so mutations reach the mechanics.
//!
//! `cargo test --release --test integration fuzz_loaders` runs a short, fixed campaign (well under 2 s).
//! To fuzz long: `SEATDYN_FUZZ_ITERS=200000 [SEATDYN_FUZZ_SEED=7] [SEATDYN_FUZZ_SAVE=dir] cargo test --release
//! --test integration fuzz_loaders::fuzz -- --nocapture`; with SEATDYN_FUZZ_SAVE every new crasher is
//! minimised and written to `dir/<n>/posture.yaml` + `model.urdf` (the layout of tests/data/fuzz-corpus/);
//! SEATDYN_FUZZ_SLOW=1 prints every case slower than 50 ms (slow inputs are denial-of-service bugs too).
//!
//! tests/data/fuzz-corpus/ holds every input that ever crashed the loaders (see its README.md); it is
//! replayed here so that those stay fixed (a missing or empty corpus folder fails the test). The table of
//! targeted rejections at the end checks that each kind of rejection points at the right file and line with
//! a useful hint; add a row there for a new one.

use std::collections::{BTreeMap, HashSet};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, Once};
use std::time::{Duration, Instant};

use seatdyn::analysis::{frequency_response, linearise, modes, Method};
use seatdyn::mechanics::System;
use seatdyn::model::{LoadError, Model};

use crate::common::{files_in, read, BRANCHED, BRANCHED_URDF};

/// Iterations of the committed campaign (release build: a fraction of a second).
const DEFAULT_ITERS: u64 = 1500;
/// One case that runs longer than this is a hang.
const HANG_LIMIT: Duration = Duration::from_secs(20);

// ---------------------------------------------------------------------------------------------------------
// Random numbers and seeds

/// xorshift64*: small, fast, deterministic.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

/// A posture and the URDF it stands with.
#[derive(Clone)]
struct Case {
    posture_path: PathBuf,
    posture: String,
    urdf: String,
}

fn seeds() -> Vec<Case> {
    let mut out = vec![Case {
        posture_path: PathBuf::from(BRANCHED),
        posture: read(BRANCHED),
        urdf: read(BRANCHED_URDF),
    }];
    // The shipped postures and models, when they exist (other work adds them).
    let mut used_models = HashSet::new();
    for posture_path in files_in("postures", "yaml") {
        let posture = read(&posture_path);
        let Some(model) = posture
            .lines()
            .find_map(|l| l.strip_prefix("model:"))
            .map(|m| {
                strip_yaml_comment(m)
                    .trim()
                    .trim_matches(['"', '\''])
                    .to_string()
            })
        else {
            continue;
        };
        let urdf_path = posture_path.parent().unwrap_or(Path::new("")).join(model);
        if let Ok(urdf) = std::fs::read_to_string(&urdf_path) {
            used_models.insert(urdf_path.canonicalize().unwrap_or(urdf_path));
            out.push(Case {
                posture_path,
                posture,
                urdf,
            });
        }
    }
    for urdf_path in files_in("models", "urdf") {
        let key = urdf_path.canonicalize().unwrap_or(urdf_path.clone());
        if !used_models.contains(&key) {
            out.push(Case {
                urdf: read(&urdf_path),
                ..out[0].clone()
            });
        }
    }
    out
}

fn strip_yaml_comment(s: &str) -> &str {
    s.find(" #").map(|i| &s[..i]).unwrap_or(s)
}

// ---------------------------------------------------------------------------------------------------------
// Mutations

const YAML_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "nan",
    ".nan",
    "NaN",
    ".inf",
    "-.inf",
    "inf",
    "1e308",
    "-1e308",
    "1e309",
    "1e-308",
    "5e-324",
    "1e-320",
    "1e300",
    "1e12",
    "-1e12",
    "1e6",
    "99999999999999999999999",
    "0x10",
    "1_000",
    "0o17",
    "+1",
    ".5",
    "1.",
    "~",
    "null",
    "\"\"",
    "[]",
    "{}",
    "true",
    "-",
    "1e",
    "1:2",
    "18446744073709551616",
    "4294967296",
    "-4294967297",
];
const XML_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1e308",
    "-1e308",
    "1e309",
    "1e-308",
    "5e-324",
    "1e300",
    "1e12",
    "-1e12",
    "99999999999999999999999",
    "",
    " ",
    "0x10",
    "1,5",
    "1e",
    "+1",
    ".5",
    "1 2",
    "1 2 3 4",
    "1e-320",
];
const UNICODE: &[&str] = &[
    "é",
    "😀",
    "\u{FEFF}",
    "\u{0}",
    "\u{3000}",
    "\u{200F}",
    "\u{301}",
    "\u{85}",
    "\u{2028}",
    "\t",
    "\r",
    "\u{FFFD}",
    "ß",
    "Ω",
    "\u{1F}",
    "\u{7F}",
    "ǅ",
    "\u{10FFFF}",
    "∞",
    "−",
];
const PUNCT: &[&str] = &[
    ":",
    ": ",
    "{",
    "}",
    "[",
    "]",
    ",",
    "#",
    " #",
    "&a ",
    "*a",
    "!",
    "!!str ",
    "|",
    ">",
    "'",
    "\"",
    "%",
    "@",
    "`",
    "- ",
    "? ",
    "<",
    ">",
    "/>",
    "</link>",
    "&amp;",
    "&#0;",
    "&#x10FFFF;",
    "&bogus;",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "=",
    " ",
    "\n",
    "\n- ",
    "\n  ",
    "---\n",
    "...\n",
];
const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
    "bogus",
    "",
    "Revolute",
];
const AXES: &[&str] = &[
    "0 1 0",
    "0 -1 0",
    "1 0 0",
    "0 0 1",
    "0 1 1",
    "0 0 0",
    "nan 1 0",
    "0 1",
    "0 1 0 0",
    "1e308 1e308 0",
    "1e-320 0 0",
    "0.6 0 0.8",
    "0 1e-12 1",
    "1e-300 1e-300 0",
    "inf 0 0",
    "0 1e308 0",
];

fn lines(s: &str) -> Vec<String> {
    s.split_inclusive('\n').map(str::to_string).collect()
}

fn char_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Spans of the runs of `s` that begin where `start(bytes, i)` holds and go on while `more(bytes, j)` does.
fn spans(
    s: &str,
    start: impl Fn(&[u8], usize) -> bool,
    more: impl Fn(&[u8], usize) -> bool,
) -> Vec<(usize, usize)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if start(b, i) {
            let mut j = i + 1;
            while j < b.len() && more(b, j) {
                j += 1;
            }
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// Spans of numeric literals.
fn number_spans(s: &str) -> Vec<(usize, usize)> {
    let start = |b: &[u8], i: usize| {
        let starts = b[i].is_ascii_digit()
            || ((b[i] == b'-' || b[i] == b'.') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let prev_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        starts && !prev_word
    };
    let more = |b: &[u8], j: usize| {
        b[j].is_ascii_digit()
            || b[j] == b'.'
            || ((b[j] == b'e' || b[j] == b'E') && j + 1 < b.len())
            || ((b[j] == b'-' || b[j] == b'+') && (b[j - 1] == b'e' || b[j - 1] == b'E'))
    };
    spans(s, start, more)
}

/// Spans of identifiers (names, keys, element and attribute names).
fn word_spans(s: &str) -> Vec<(usize, usize)> {
    let word = |b: &[u8], i: usize| b[i].is_ascii_alphanumeric() || b[i] == b'_';
    spans(s, |b, i| b[i].is_ascii_alphabetic() || b[i] == b'_', word)
}

/// `attr="..."` spans (the whole attribute) in XML text.
fn attribute_spans(s: &str) -> Vec<(usize, usize, usize, usize)> {
    // (attribute start, value start, value end, attribute end)
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(rel) = s[from..].find("=\"") {
        let eq = from + rel;
        let mut start = eq;
        while start > 0
            && (s.as_bytes()[start - 1].is_ascii_alphanumeric() || s.as_bytes()[start - 1] == b'_')
        {
            start -= 1;
        }
        let vstart = eq + 2;
        let Some(vlen) = s[vstart..].find('"') else {
            break;
        };
        out.push((start, vstart, vstart + vlen, vstart + vlen + 1));
        from = vstart + vlen + 1;
    }
    out
}

fn replace_span(s: &str, a: usize, b: usize, with: &str) -> String {
    let mut out = String::with_capacity(s.len() + with.len());
    out.push_str(&s[..a]);
    out.push_str(with);
    out.push_str(&s[b..]);
    out
}

/// One random mutation of `s` (`xml` selects the number spellings and structured URDF edits).
fn mutate(rng: &mut Rng, s: &str, xml: bool) -> String {
    let numbers = if xml { XML_NUMBERS } else { YAML_NUMBERS };
    match rng.below(20) {
        // Flip one bit of one byte.
        0 => {
            let mut b = s.as_bytes().to_vec();
            if !b.is_empty() {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
            String::from_utf8_lossy(&b).into_owned()
        }
        // Delete, duplicate, swap or move lines.
        1 | 2 => {
            let mut l = lines(s);
            if l.is_empty() {
                return s.to_string();
            }
            let i = rng.below(l.len());
            let n = 1 + rng.below(3).min(l.len() - i - 1);
            match rng.below(4) {
                0 => {
                    l.drain(i..i + n);
                }
                1 => {
                    let dup: Vec<String> = l[i..i + n].to_vec();
                    let at = rng.below(l.len() + 1);
                    l.splice(at..at, dup);
                }
                2 => {
                    let j = rng.below(l.len());
                    l.swap(i, j);
                }
                _ => {
                    let line = l.remove(i);
                    let at = rng.below(l.len() + 1);
                    l.insert(at, line);
                }
            }
            l.concat()
        }
        // Replace a number.
        3..=5 => {
            let spans = number_spans(s);
            if spans.is_empty() {
                return s.to_string();
            }
            let (a, b) = *rng.pick(&spans);
            let with = numbers[rng.below(numbers.len())];
            replace_span(s, a, b, with)
        }
        // Replace a name with another name of the text, or a typo of it.
        6 | 7 => {
            let spans = word_spans(s);
            if spans.is_empty() {
                return s.to_string();
            }
            let (a, b) = *rng.pick(&spans);
            let with = match rng.below(3) {
                0 => {
                    let (c, d) = *rng.pick(&spans);
                    s[c..d].to_string()
                }
                1 => {
                    let w = &s[a..b];
                    let k = rng.below(w.len());
                    format!("{}{}", &w[..k], &w[(k + 1).min(w.len())..])
                }
                _ => format!("{}x", &s[a..b]),
            };
            replace_span(s, a, b, &with)
        }
        // Remove a key (YAML: from a key to the end of its value; XML: an attribute).
        8 => {
            if xml {
                let spans = attribute_spans(s);
                if spans.is_empty() {
                    return s.to_string();
                }
                let (a, _, _, d) = *rng.pick(&spans);
                replace_span(s, a, d, "")
            } else {
                let spans = word_spans(s);
                let keys: Vec<(usize, usize)> = spans
                    .into_iter()
                    .filter(|&(_, b)| s[b..].starts_with(": ") || s[b..].starts_with(":\n"))
                    .collect();
                if keys.is_empty() {
                    return s.to_string();
                }
                let (a, _) = *rng.pick(&keys);
                let end = s[a..]
                    .find([',', '}', '\n'])
                    .map(|e| a + e)
                    .unwrap_or(s.len());
                replace_span(s, a, end, "")
            }
        }
        // Insert unicode or punctuation.
        9 | 10 => {
            let at = char_boundary(s, rng.below(s.len() + 1));
            let what = if rng.chance(50) {
                rng.pick(UNICODE)
            } else {
                rng.pick(PUNCT)
            };
            replace_span(s, at, at, what)
        }
        // Huge strings: long runs, deep nesting, many repeats.
        11 => {
            let at = char_boundary(s, rng.below(s.len() + 1));
            let n = [10, 1000, 100_000][rng.below(3)];
            let unit = if xml {
                *rng.pick(&["a", "<link>", "<robot>", "1", "&#65;"])
            } else {
                *rng.pick(&["a", "[", "{", "- ", "1", "  ", "a: "])
            };
            replace_span(s, at, at, &unit.repeat(n))
        }
        // Truncate.
        12 => {
            let at = char_boundary(s, rng.below(s.len() + 1));
            s[..at].to_string()
        }
        // Change the indentation of a line.
        13 => {
            let mut l = lines(s);
            if l.is_empty() {
                return s.to_string();
            }
            let i = rng.below(l.len());
            if rng.chance(50) {
                l[i] = format!("{}{}", ["  ", " ", "\t"][rng.below(3)], l[i]);
            } else {
                l[i] = l[i].trim_start().to_string();
            }
            l.concat()
        }
        // Line endings.
        14 => {
            if rng.chance(50) {
                s.replace('\n', "\r\n")
            } else {
                s.replace('\n', "\r")
            }
        }
        // Replace an attribute value (XML) or a scalar value (YAML) wholesale.
        15 | 16 => {
            if xml {
                let spans = attribute_spans(s);
                if spans.is_empty() {
                    return s.to_string();
                }
                let (a, vs, ve, _) = *rng.pick(&spans);
                let with = match &s[a..vs - 2] {
                    "type" => rng.pick(JOINT_TYPES).to_string(),
                    "xyz" | "rpy" | "size" => {
                        if rng.chance(50) {
                            rng.pick(AXES).to_string()
                        } else {
                            let n = if rng.chance(80) { 3 } else { rng.below(5) };
                            (0..n)
                                .map(|_| *rng.pick(XML_NUMBERS))
                                .collect::<Vec<_>>()
                                .join(" ")
                        }
                    }
                    _ => rng.pick(numbers).to_string(),
                };
                replace_span(s, vs, ve, &with)
            } else {
                let spans = number_spans(s);
                if spans.is_empty() {
                    return s.to_string();
                }
                // Every number on one line at once (e.g. a whole `position: [..]`).
                let (a, _) = *rng.pick(&spans);
                let line_start = s[..a].rfind('\n').map(|i| i + 1).unwrap_or(0);
                let line_end = s[a..].find('\n').map(|i| a + i).unwrap_or(s.len());
                let value = rng.pick(numbers);
                let mut line = s[line_start..line_end].to_string();
                for (c, d) in number_spans(&line).into_iter().rev() {
                    line = replace_span(&line, c, d, value);
                }
                replace_span(s, line_start, line_end, &line)
            }
        }
        // Copy a block of lines elsewhere (duplicate names, duplicate keys, extra items).
        17 => {
            let l = lines(s);
            if l.is_empty() {
                return s.to_string();
            }
            let i = rng.below(l.len());
            let n = 1 + rng.below(12).min(l.len() - i - 1);
            let mut out = l.clone();
            let at = rng.below(l.len() + 1);
            out.splice(at..at, l[i..i + n].iter().cloned());
            out.concat()
        }
        // Swap two names everywhere (turns trees into loops, references into others).
        18 => {
            let spans = word_spans(s);
            if spans.len() < 2 {
                return s.to_string();
            }
            let (a, b) = *rng.pick(&spans);
            let (c, d) = *rng.pick(&spans);
            let (x, y) = (s[a..b].to_string(), s[c..d].to_string());
            if x == y {
                return s.to_string();
            }
            s.replace(&x, "\u{0}SWAP\u{0}")
                .replace(&y, &x)
                .replace("\u{0}SWAP\u{0}", &y)
        }
        // Splice a random byte range away.
        _ => {
            let a = char_boundary(s, rng.below(s.len() + 1));
            let b = char_boundary(s, a + rng.below(64));
            replace_span(s, a, b.max(a), "")
        }
    }
}

fn mutate_case(rng: &mut Rng, c: &Case) -> Case {
    let mut out = c.clone();
    let n = 1 + rng.below(4);
    for _ in 0..n {
        match rng.below(10) {
            0..=5 => out.posture = mutate(rng, &out.posture, false),
            _ => out.urdf = mutate(rng, &out.urdf, true),
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------------------
// Running a case

thread_local! {
    /// Set while this thread runs fuzz cases: the panic hook records instead of printing.
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static LAST_PANIC: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if QUIET.with(|q| q.get()) {
                let location = info
                    .location()
                    .map(|l| format!("{}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                let payload = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("{location}: {payload}")));
            } else {
                previous(info);
            }
        }));
    });
}

/// What a case did.
enum Outcome {
    /// The loaders rejected it.
    Rejected(LoadError),
    /// It loaded; the mechanics or analyses ran (or declined) without panicking.
    Loaded,
    /// Something panicked: where and what.
    Panicked(String),
}

/// Loads `c` and, when it loads, builds the system and runs the analyses, catching panics.
fn run(c: &Case) -> Outcome {
    install_hook();
    QUIET.with(|q| q.set(true));
    LAST_PANIC.with(|p| *p.borrow_mut() = None);
    let result = catch_unwind(AssertUnwindSafe(|| {
        let model = Model::from_texts(&c.posture_path, &c.posture, &c.urdf)?;
        if let Ok(sys) = System::new(model) {
            let lin = linearise(&sys);
            let _ = modes(&lin);
            let inputs: Vec<usize> = (0..sys.model.inputs.len()).collect();
            let _ = frequency_response(&sys.model, &lin, &[0.5, 5.0, 50.0], &inputs, Method::Auto);
        }
        Ok::<(), LoadError>(())
    }));
    QUIET.with(|q| q.set(false));
    match result {
        Ok(Ok(())) => Outcome::Loaded,
        Ok(Err(e)) => Outcome::Rejected(e),
        Err(_) => Outcome::Panicked(
            LAST_PANIC
                .with(|p| p.borrow_mut().take())
                .unwrap_or_else(|| "(unknown panic)".into()),
        ),
    }
}

/// What is wrong with a rejection, if anything: it must name the file and the line and give a hint.
fn contract_violation(c: &Case, e: &LoadError) -> Option<String> {
    let shown = e.to_string();
    let file = e.location.file.display().to_string();
    let posture_dir = c.posture_path.parent().unwrap_or(Path::new(""));
    if e.location.file != c.posture_path && !e.location.file.starts_with(posture_dir) {
        return Some(format!("names neither the posture nor its model: {shown}"));
    }
    if !shown.starts_with(&file) || e.location.file.file_name().is_none() {
        return Some(format!("does not start with the file name: {shown}"));
    }
    if e.location.line.is_none() {
        return Some(format!("has no line: {shown}"));
    }
    if e.hint.as_deref().is_none_or(|h| h.trim().is_empty()) {
        return Some(format!("has no hint: {shown}"));
    }
    None
}

/// A short signature of a finding, to report each kind once.
fn signature(s: &str) -> String {
    // Panic locations are `file:line: msg`; contract violations are messages. Drop digits and quoted names.
    let mut out = String::new();
    let mut in_tick = false;
    for ch in s.chars().take(90) {
        match ch {
            '`' => in_tick = !in_tick,
            c if in_tick || c.is_ascii_digit() => {}
            c => out.push(c),
        }
    }
    out
}

/// Deletes lines (then single characters of short inputs) while the case still panics at the same place.
fn minimise(c: &Case, panic_site: &str) -> Case {
    let same = |x: &Case| matches!(run(x), Outcome::Panicked(p) if p.split(": ").next() == panic_site.split(": ").next());
    let mut best = c.clone();
    let deadline = Instant::now() + Duration::from_secs(20);
    for which in 0..2 {
        let mut i = 0;
        loop {
            let text = if which == 0 {
                &best.urdf
            } else {
                &best.posture
            };
            let l = lines(text);
            if i >= l.len() || Instant::now() > deadline {
                break;
            }
            let mut shorter = l.clone();
            shorter.remove(i);
            let mut trial = best.clone();
            if which == 0 {
                trial.urdf = shorter.concat();
            } else {
                trial.posture = shorter.concat();
            }
            if same(&trial) {
                best = trial;
            } else {
                i += 1;
            }
        }
    }
    best
}

fn describe(c: &Case) -> String {
    let cut = |s: &str| {
        if s.len() > 6000 {
            format!(
                "{}\n... ({} bytes in all)",
                &s[..char_boundary(s, 6000)],
                s.len()
            )
        } else {
            s.to_string()
        }
    };
    format!(
        "--- posture ({}) ---\n{}\n--- model ---\n{}\n---",
        c.posture_path.display(),
        cut(&c.posture),
        cut(&c.urdf)
    )
}

fn save(dir: &Path, n: usize, c: &Case) {
    let d = dir.join(format!("{n:03}"));
    let ok = std::fs::create_dir_all(&d).is_ok()
        && std::fs::write(d.join("posture.yaml"), &c.posture).is_ok()
        && std::fs::write(d.join("model.urdf"), &c.urdf).is_ok();
    eprintln!(
        "{} {}",
        if ok { "saved" } else { "could not save" },
        d.display()
    );
}

/// Findings of a campaign, by signature: (first message, count, the input).
type Findings = BTreeMap<String, (String, usize, Case)>;

/// Runs `iters` fuzz iterations from `seed`; returns panics and contract violations.
fn campaign(iters: u64, seed: u64, save_dir: Option<PathBuf>) -> (Findings, Findings, u64) {
    let current: Arc<Mutex<Option<Case>>> = Arc::new(Mutex::new(None));
    let progress = Arc::new(AtomicU64::new(0));
    let done = Arc::new(AtomicBool::new(false));
    let worker = {
        let (current, progress, done) = (current.clone(), progress.clone(), done.clone());
        let save_dir = save_dir.clone();
        std::thread::spawn(move || {
            let mut rng = Rng::new(seed);
            let base = seeds();
            let mut pool: Vec<Case> = base.clone();
            let mut panics = Findings::new();
            let mut violations = Findings::new();
            let mut saved = 0;
            for it in 0..iters {
                let parent = if rng.chance(40) {
                    rng.pick(&base).clone()
                } else {
                    rng.pick(&pool).clone()
                };
                let c = mutate_case(&mut rng, &parent);
                *current.lock().unwrap() = Some(c.clone());
                let t0 = Instant::now();
                let outcome = run(&c);
                let dt = t0.elapsed();
                if std::env::var_os("SEATDYN_FUZZ_SLOW").is_some() && dt > Duration::from_millis(50)
                {
                    let kind = match &outcome {
                        Outcome::Rejected(e) => e.to_string().chars().take(120).collect(),
                        Outcome::Loaded => "loaded".to_string(),
                        Outcome::Panicked(p) => p.clone(),
                    };
                    eprintln!(
                        "slow {:.0} ms ({} + {} bytes): {kind}",
                        dt.as_secs_f64() * 1e3,
                        c.posture.len(),
                        c.urdf.len()
                    );
                }
                match outcome {
                    Outcome::Panicked(p) => {
                        let sig = signature(&p);
                        let entry = panics
                            .entry(sig)
                            .or_insert_with(|| (p.clone(), 0, c.clone()));
                        entry.1 += 1;
                        if entry.1 == 1 {
                            eprintln!("iteration {it}: PANIC {p}");
                            if let Some(dir) = &save_dir {
                                let small = minimise(&c, &p);
                                entry.2 = small.clone();
                                saved += 1;
                                save(dir, saved, &small);
                            }
                        }
                    }
                    Outcome::Rejected(e) => {
                        if let Some(v) = contract_violation(&c, &e) {
                            let entry = violations
                                .entry(signature(&v))
                                .or_insert_with(|| (v.clone(), 0, c.clone()));
                            entry.1 += 1;
                        }
                    }
                    Outcome::Loaded => {
                        // Loading inputs go deep: keep them as parents (a bounded, rotating pool).
                        if pool.len() < 256 {
                            pool.push(c);
                        } else {
                            let i = base.len() + rng.below(pool.len() - base.len());
                            pool[i] = c;
                        }
                    }
                }
                progress.fetch_add(1, Ordering::Relaxed);
            }
            done.store(true, Ordering::Relaxed);
            (panics, violations)
        })
    };
    // Watchdog: a case that does not finish is a hang; report its input.
    let mut last = (0, Instant::now());
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(Duration::from_millis(20));
        let p = progress.load(Ordering::Relaxed);
        if p != last.0 {
            last = (p, Instant::now());
        } else if last.1.elapsed() > HANG_LIMIT {
            let c = current.lock().unwrap().clone();
            // Re-run the case alone: on a loaded machine the worker can stall without any input being slow.
            if let Some(c) = &c {
                if let Some(o) = run_with_timeout(c, HANG_LIMIT) {
                    if !matches!(o, Outcome::Panicked(_)) {
                        eprintln!(
                            "fuzz: the worker stalled, but its case runs fast alone; waiting on"
                        );
                        last = (p, Instant::now());
                        continue;
                    }
                }
            }
            if let (Some(dir), Some(c)) = (&save_dir, &c) {
                save(dir, 900, c);
            }
            panic!(
                "a case ran for more than {HANG_LIMIT:?} (hang):\n{}",
                c.map(|c| describe(&c)).unwrap_or_default()
            );
        }
    }
    let (panics, violations) = worker.join().expect("the fuzz worker itself failed");
    (panics, violations, progress.load(Ordering::Relaxed))
}

fn report(kind: &str, f: &Findings) -> String {
    f.values()
        .map(|(msg, n, c)| format!("{kind} ({n}×): {msg}\n{}\n", describe(c)))
        .collect()
}

// ---------------------------------------------------------------------------------------------------------
// The campaign and the corpus

#[test]
fn fuzz() {
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    let iters = env("SEATDYN_FUZZ_ITERS").unwrap_or(DEFAULT_ITERS);
    let seed = env("SEATDYN_FUZZ_SEED").unwrap_or(0x5EA7_D1A9);
    let save_dir = std::env::var_os("SEATDYN_FUZZ_SAVE").map(PathBuf::from);
    let t = Instant::now();
    let (panics, violations, done) = campaign(iters, seed, save_dir);
    eprintln!(
        "fuzz: {done} iterations (seed {seed}) in {:.2} s: {} panic kinds, {} contract-violation kinds",
        t.elapsed().as_secs_f64(),
        panics.len(),
        violations.len()
    );
    let mut msg = report("PANIC", &panics);
    msg.push_str(&report("BAD ERROR", &violations));
    assert!(msg.is_empty(), "{msg}");
}

/// `run`, on another thread, giving up after `limit` (None: it hangs).
fn run_with_timeout(c: &Case, limit: Duration) -> Option<Outcome> {
    let (tx, rx) = std::sync::mpsc::channel();
    let c = c.clone();
    std::thread::spawn(move || {
        let _ = tx.send(run(&c));
    });
    rx.recv_timeout(limit).ok()
}

/// The case folders of a corpus folder (each holds `posture.yaml` and, usually, `model.urdf`), sorted. An
/// error when the folder cannot be read, holds no case, or holds a folder that is not a case: a corpus that
/// was moved, emptied or mislaid must fail its test, not pass it with nothing replayed.
fn corpus_cases(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| format!("the fuzz corpus {} cannot be read: {e}", dir.display()))?;
    let mut cases = Vec::new();
    for entry in entries {
        let path = entry
            .map_err(|e| format!("the fuzz corpus {} cannot be read: {e}", dir.display()))?
            .path();
        if path.join("posture.yaml").is_file() {
            cases.push(path);
        } else if path.is_dir() {
            return Err(format!(
                "{} is not a corpus case: it holds no posture.yaml",
                path.display()
            ));
        }
    }
    if cases.is_empty() {
        return Err(format!(
            "the fuzz corpus {} holds no cases (folders with a posture.yaml)",
            dir.display()
        ));
    }
    cases.sort();
    Ok(cases)
}

#[test]
fn corpus_of_former_crashers_stays_fixed() {
    // SEATDYN_FUZZ_CORPUS replays another folder of the same layout (e.g. new crashers before adding them).
    let dir = std::env::var_os("SEATDYN_FUZZ_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| crate::common::repo("tests/data/fuzz-corpus"));
    let cases = corpus_cases(&dir).unwrap_or_else(|e| panic!("{e}"));
    let mut failures = String::new();
    for d in &cases {
        let c = Case {
            posture_path: d.join("posture.yaml"),
            posture: String::from_utf8_lossy(&std::fs::read(d.join("posture.yaml")).unwrap())
                .into_owned(),
            urdf: String::from_utf8_lossy(&std::fs::read(d.join("model.urdf")).unwrap_or_default())
                .into_owned(),
        };
        let t = Instant::now();
        let outcome = run_with_timeout(&c, HANG_LIMIT);
        let took = t.elapsed();
        match outcome {
            None => failures.push_str(&format!("{}: HANG (> {HANG_LIMIT:?})\n", d.display())),
            Some(Outcome::Panicked(p)) => {
                failures.push_str(&format!("{}: PANIC {p}\n", d.display()))
            }
            Some(Outcome::Rejected(e)) => {
                if let Some(v) = contract_violation(&c, &e) {
                    failures.push_str(&format!("{}: {v}\n", d.display()));
                }
            }
            Some(Outcome::Loaded) => {}
        }
        if took > Duration::from_secs(1) {
            failures.push_str(&format!("{}: SLOW ({took:?})\n", d.display()));
        }
    }
    assert!(failures.is_empty(), "{failures}");
}

#[test]
fn a_missing_empty_or_stray_corpus_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let e = corpus_cases(&tmp.path().join("absent")).unwrap_err();
    assert!(e.contains("cannot be read"), "{e}");
    let e = corpus_cases(tmp.path()).unwrap_err();
    assert!(e.contains("holds no cases"), "{e}");
    // Files beside the cases (the README) are fine; a folder without a posture is not.
    crate::common::write(tmp.path(), "README.md", "# corpus\n");
    assert!(corpus_cases(tmp.path())
        .unwrap_err()
        .contains("holds no cases"));
    crate::common::write(tmp.path(), "002-b/posture.yaml", "schema: 1\n");
    crate::common::write(tmp.path(), "001-a/posture.yaml", "schema: 1\n");
    let cases = corpus_cases(tmp.path()).unwrap();
    assert_eq!(cases, [tmp.path().join("001-a"), tmp.path().join("002-b")]);
    crate::common::write(tmp.path(), "003-c/model.urdf", "<robot/>\n");
    let e = corpus_cases(tmp.path()).unwrap_err();
    assert!(e.contains("003-c") && e.contains("no posture.yaml"), "{e}");
}

#[test]
fn seeds_load() {
    for c in seeds() {
        if let Outcome::Panicked(p) = run(&c) {
            panic!("{}: {p}", c.posture_path.display());
        }
    }
}

// ---------------------------------------------------------------------------------------------------------
// Targeted rejections: each names the right file and line and gives a useful hint.
//
// One table: a row edits the branched test pair and says where the rejection must point and what it must
// say. `targeted_rejections` runs every row and reports every row that fails, by name.

const POSTURE: &str = BRANCHED;
const URDF_FILE: &str = "branched.urdf";

/// The text a row edits, and the file its rejection must name.
#[derive(Clone, Copy)]
enum File {
    Posture,
    Urdf,
}

/// Makes a row's (posture, URDF) texts from the base pair's, or says why it cannot.
type CustomEdit = fn(&str, &str) -> Result<(String, String), String>;

/// How a row makes its input from the base pair.
enum Edit {
    /// The first `from` in the row's file replaced by `to`.
    Replace(&'static str, String),
    /// Any other change: (posture, URDF) to (posture, URDF).
    Custom(CustomEdit),
}

/// The 1-based line the rejection must point at.
enum Line {
    /// The first line of the edited file that contains this.
    Of(&'static str),
    /// The `n`th (0-based) line of the edited file that contains this.
    Nth(&'static str, usize),
    /// The line above the first line of the edited file that contains this.
    Above(&'static str),
    /// The first line of the unedited file that contains this.
    OfBase(&'static str),
    /// The line after the unedited file's last line.
    AfterBase,
    /// This line.
    At(usize),
}

/// What a row checks beyond the file, the line and the words.
enum Extra {
    /// The message proper (without the hint) mentions this.
    MessageHas(&'static str),
    /// The rejection points at a column too.
    Column,
    /// The rejection comes within this time.
    Within(Duration),
}

struct Row {
    name: String,
    file: File,
    edit: Edit,
    line: Line,
    /// The message and hint together mention every one of these.
    words: Vec<&'static str>,
    extra: Vec<Extra>,
}

impl Row {
    fn and(mut self, extra: Extra) -> Self {
        self.extra.push(extra);
        self
    }
}

/// A row whose input is `file` with its first `from` replaced by `to`.
fn row(
    file: File,
    name: &str,
    from: &'static str,
    to: impl Into<String>,
    line: Line,
    words: &[&'static str],
) -> Row {
    custom(file, name, Edit::Replace(from, to.into()), line, words)
}

/// A row whose input is made by `edit`.
fn custom(file: File, name: &str, edit: Edit, line: Line, words: &[&'static str]) -> Row {
    Row {
        name: name.to_string(),
        file,
        edit,
        line,
        words: words.to_vec(),
        extra: Vec::new(),
    }
}

#[rustfmt::skip] // a table: one row a line
fn rows() -> Vec<Row> {
    use File::*;
    use Line::*;
    let mut rows = vec![
        // Unknown keys.
        row(Posture, "unknown key", "  pitch_deg: -7.0", "  pitch_dg: -7.0", Of("pitch_dg"), &["pitch_dg", "case-sensitive"])
            .and(Extra::MessageHas("`pitch_deg`")), // the valid keys are listed
        row(Posture, "unknown key in a flow mapping", "{ stiffness: 4.13e2", "{ stifness: 4.13e2", Of("stifness"), &["stifness", "case-sensitive"]),
        row(Posture, "missing spring", "  neck:          { stiffness: 4.13e2, damping: 7.3 }\n", "", Of("joints:"), &["`neck`", "stiffness"]),
        // Unknown names list the valid ones.
        row(Posture, "unknown joint", "  hip:           {", "  hipp:          {", Of("hipp"), &["`hipp`", "movable joints", "`hip`"]),
        row(Posture, "unknown joint coordinate", "  neck: -9.0", "  nek: -9.0", Of("nek:"), &["`nek`", "`neck`"]),
        row(Posture, "a fixed joint has no coordinate", "  hip: 5.0", "  pad_mount: 5.0", Of("pad_mount"), &["fixed", "`hip`"]),
        row(Posture, "unknown sensor link", "head:   { link: head,", "head:   { link: hed,", Of("link: hed"), &["`hed`", "links:", "`head`"]),
        row(Posture, "unknown coupling link", "a: { link: viscera,", "a: { link: visceral,", Of("visceral"), &["`visceral`", "`viscera`"]),
        row(Posture, "root link that is not the URDF root", "  link: pelvis\n", "  link: torso\n", Of("  link: torso"), &["root", "`pelvis`"]),
        row(Posture, "unknown support", "b: { support: backrest }", "b: { support: backrst }", Of("backrst"), &["`backrst`", "supports:", "`backrest`"]),
        row(Posture, "unknown channel", "floor:    { input: floor,", "floor:    { input: flor,", Of("input: flor"), &["`flor`", "channels:", "`floor`"]),
        row(Posture, "a declared channel that moves nothing", "  floor: [z]\n", "  floor: [z]\n  wheel: [x]\n", Of("wheel:"), &["`wheel`", "input:"]),
        // Springs and dampers.
        row(Posture, "non-positive coupling stiffness", "normal: { stiffness: 3.3e4", "normal: { stiffness: -1", Of("stiffness: -1"), &["couplings.2.normal", "> 0"]),
        row(Posture, "negative damping", "damping: 23.7", "damping: -23.7", Of("damping: -23.7"), &["damping", "≥ 0", "N·s/m"]),
    ];
    for v in ["0", "-2.21e4", "0.0"] {
        rows.push(row(Posture, &format!("non-positive joint stiffness {v}"), "stiffness: 2.21e4", format!("stiffness: {v}"), Of("viscera_slide: {"), &["stiffness", "> 0", "N/m"]));
    }
    rows.extend([
        // Non-finite and huge numbers.
        row(Posture, "NaN gravity", "gravity: 9.80665", "gravity: .nan", Of("gravity:"), &["plain number"]),
        row(Posture, "infinite joint coordinate", "  neck: -9.0", "  neck: .inf", Of("neck: .inf"), &["plain number"]),
        row(Posture, "NaN root position", "position: [0.03,", "position: [.nan,", Of("position:"), &["plain number"]),
        row(Posture, "infinite support origin", "origin: [0.45, 0.0, -0.42]", "origin: [0.45, -.inf, -0.42]", Of("-.inf"), &["plain number"]),
        row(Posture, "infinite joint stiffness", "stiffness: 1.37e3", "stiffness: .inf", Of("lumbar:        {"), &["N·m/rad"]),
        row(Posture, "NaN joint damping", "damping: 7.3", "damping: .nan", Of("neck:  "), &["N·s/m"]),
        row(Posture, "huge root pitch", "pitch_deg: 72.0", "pitch_deg: 1e308", Of("pitch_deg: 1e308"), &["units"]),
        row(Posture, "huge coupling point", "point: [0.0, 0.0, 0.1]", "point: [0.0, 0.0, 1e300]", Of("1e300"), &["units"]),
        row(Posture, "huge prismatic coordinate", "viscera_slide: 0.004", "viscera_slide: 1e9", Of("viscera_slide: 1e9"), &["units"]),
        row(Urdf, "NaN mass", "<mass value=\"4.6\"/>", "<mass value=\"nan\"/>", Of("value=\"nan\""), &["not finite", "plain decimal"]),
        // This one made the equilibrium solve spin forever (NaN inertia): fuzz-corpus/001.
        row(Urdf, "infinite inertial rpy", "<origin xyz=\"0.018 0 0.092\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.018 0 0.092\" rpy=\"infinity 0 0\"/>", Of("infinity"), &["not finite", "plain decimal"]),
        row(Urdf, "huge inertia", "iyy=\"0.943\"", "iyy=\"1e308\"", Of("1e308"), &["implausibly large", "plain decimal"]),
        row(Urdf, "infinite axis", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 1 inf\"/>", Of("inf\""), &["not finite", "plain decimal"]),
        row(Urdf, "two numbers for a box size", "<box size=\"0.20 0.32 0.14\"/>", "<box size=\"0.20 0.32\"/>", Of("0.20 0.32\""), &["3 number", "plain decimal"]),
        row(Urdf, "decimal comma", "<mass value=\"6.1\"/>", "<mass value=\"6,1\"/>", Of("6,1"), &["not a number", "plain decimal"]),
    ]);
    rows.extend([
        // Duplicate names: the second one is named.
        row(Urdf, "duplicate link", "<link name=\"head\">", "<link name=\"torso\">", Nth("<link name=\"torso\">", 1), &["duplicate link", "`torso`", "unique"]),
        row(Urdf, "duplicate joint", "<joint name=\"neck\"", "<joint name=\"lumbar\"", Nth("<joint name=\"lumbar\"", 1), &["`lumbar`", "duplicate joint", "unique"]),
        row(Posture, "duplicate coupling", "  - name: back\n", "  - name: ischial\n", Nth("name: ischial", 1), &["duplicate coupling", "`ischial`", "unique"]),
        row(Posture, "duplicate joint key", "  neck:          {", "  lumbar:        {", Nth("  lumbar:        {", 1), &["duplicate", "lumbar", "once"]),
        // Dangling links, loops and disconnected trees.
        row(Urdf, "dangling child link", "<child link=\"head\"/>", "<child link=\"nowhere\"/>", Of("<joint name=\"neck\""), &["`nowhere`", "does not exist", "`head`"]),
        row(Urdf, "dangling parent link", "<parent link=\"thigh\"/>", "<parent link=\"thighs\"/>", Of("<joint name=\"pad_mount\""), &["`thighs`", "`thigh`"]),
        // lumbar: head -> torso, neck: torso -> head: a loop beside the root.
        row(Urdf, "closed loop", "<parent link=\"pelvis\"/>\n    <child link=\"torso\"/>", "<parent link=\"head\"/>\n    <child link=\"torso\"/>", Of("<link name=\"torso\">"), &["closed loop", "tree"]),
        row(Urdf, "two parents", "<child link=\"thigh_pad\"/>", "<child link=\"head\"/>", Of("<joint name=\"pad_mount\""), &["already has a parent", "tree"]),
        row(Urdf, "a link no joint reaches", "<link name=\"thigh_pad\">", "<link name=\"spare\"/>\n  <link name=\"thigh_pad\">", Of("spare"), &["not connected", "`spare`"]),
        // Unknown URDF elements and attributes, missing ones.
        row(Urdf, "unknown element", "<link name=\"head\">\n", "<link name=\"head\">\n    <sensor name=\"imu\"/>\n", Of("<sensor"), &["<sensor>", "may contain", "`visual`"]),
        row(Urdf, "unknown attribute of <origin>", "<origin xyz=\"0 0 0.45\"", "<origin xzy=\"0 0 0.45\"", Of("xzy"), &["`xzy`", "takes", "`xyz`"]),
        row(Urdf, "unknown attribute of <mass>", "<mass value=\"9.4\"/>", "<mass valeu=\"9.4\"/>", Of("valeu"), &["`valeu`", "`value`"]),
        row(Urdf, "no <mass>", "    <mass value=\"9.4\"/>\n", "", Above("<origin xyz=\"0.009 0 0.187\""), &["no <mass>", "needs"]),
        row(Urdf, "no <child>", "    <child link=\"head\"/>\n", "", Of("<joint name=\"neck\""), &["no <child>", "needs"]),
        // Out-of-plane axes and origins.
        row(Urdf, "out-of-plane revolute axis", "<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"1 0 0\"/>", Of("<joint name=\"neck\""), &["`neck`", "sagittal", "0 1 0"]),
        row(Urdf, "out-of-plane prismatic axis", "<axis xyz=\"0.6 0 0.8\"/>", "<axis xyz=\"0.6 0.1 0.8\"/>", Of("<joint name=\"viscera_slide\""), &["`viscera_slide`", "x–z plane"]),
        row(Urdf, "out-of-plane joint origin", "rpy=\"0 0.1 0\"", "rpy=\"0.1 0.1 0\"", Of("<joint name=\"lumbar\""), &["`lumbar`", "sagittal"]),
        // Joint types.
        row(Urdf, "unknown joint type", "<joint name=\"neck\" type=\"revolute\">", "<joint name=\"neck\" type=\"hinge\">", Of("<joint name=\"neck\""), &["`hinge`", "prismatic"]),
    ]);
    for t in ["floating", "planar", "spherical"] {
        rows.push(row(Urdf, &format!("unsupported joint type {t}"), "<joint name=\"neck\" type=\"revolute\">", format!("<joint name=\"neck\" type=\"{t}\">"), Of("<joint name=\"neck\""), &["`neck`", "planar subset", "prismatic"]));
    }
    // The schema version.
    for v in ["2", "0", "1.5", "\"1\"", "one"] {
        rows.push(row(Posture, &format!("schema {v}"), "schema: 1\n", format!("schema: {v}\n"), At(1), &["schema", "schema 1"]));
    }
    rows.extend([
        row(Posture, "no schema", "schema: 1\n", "", At(1), &["no `schema:`", "schema: 1"]),
        // Nothing can move.
        custom(Posture, "no degrees of freedom", Edit::Custom(|p, u| {
            let mut bad = edit(p, "  free: [x, z, pitch]", "  free: []")?;
            for j in ["lumbar", "neck", "viscera_slide", "hip"] {
                bad = bad.lines().filter(|l| !l.trim_start().starts_with(&format!("{j}:"))).map(|l| format!("{l}\n")).collect();
            }
            let fixed = u.replace("type=\"revolute\"", "type=\"fixed\"").replace("type=\"prismatic\"", "type=\"fixed\"");
            Ok((bad, fixed))
        }), Of("free: []"), &["no degrees of freedom", "root.free"]),
        // Deep flow nesting is refused at once (libyaml is quadratic in it).
        custom(Posture, "deep flow nesting", Edit::Custom(|p, u| {
            let deep = format!("extra: {}\ndescription: >-", "[".repeat(200_000));
            Ok((edit(p, "description: >-", &deep)?, u.to_string()))
        }), Of("extra:"), &["nest", "close the brackets"])
            .and(Extra::Within(Duration::from_secs(1))),
        // Old Mac line endings: the line index counts lines as the YAML parser does.
        custom(Posture, "old Mac line endings", Edit::Custom(|p, u| {
            Ok((edit(p, "  hip:           {", "  hipp:          {")?.replace('\n', "\r"), u.to_string()))
        }), OfBase("  hip:           {"), &["`hipp`"]),
        custom(Posture, "several documents", Edit::Custom(|p, u| Ok((format!("{p}---\nschema: 1\n"), u.to_string()))),
            AfterBase, &["more than one document", "`---`"]),
        row(Urdf, "XML that is not well formed", "<child link=\"torso\"/>", "<child link=\"torso\">", Of("</joint>"), &["not well-formed", "closed"])
            .and(Extra::Column),
    ]);
    rows
}

/// `text` with the first `from` replaced by `to` (which must be there: the test data must not drift).
fn edit(text: &str, from: &str, to: &str) -> Result<String, String> {
    if !text.contains(from) {
        return Err(format!("test data changed: `{from}` not found"));
    }
    Ok(text.replacen(from, to, 1))
}

/// 1-based line of the `nth` (0-based) line containing `needle`.
fn line_of_nth(text: &str, needle: &str, nth: usize) -> Result<usize, String> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(nth)
        .map(|(i, _)| i + 1)
        .ok_or_else(|| format!("`{needle}` not in the text"))
}

fn line_of(text: &str, needle: &str) -> Result<usize, String> {
    line_of_nth(text, needle, 0)
}

/// Loads the row's input and checks that it is rejected keeping the contract (file, line, hint), in the
/// row's file at the row's line, with every one of its words and extras; all that is wrong, when anything.
fn check(row: &Row, base_posture: &str, base_urdf: &str) -> Result<(), String> {
    let (posture, urdf) = match &row.edit {
        Edit::Replace(from, to) => match row.file {
            File::Posture => (edit(base_posture, from, to)?, base_urdf.to_string()),
            File::Urdf => (base_posture.to_string(), edit(base_urdf, from, to)?),
        },
        Edit::Custom(f) => f(base_posture, base_urdf)?,
    };
    let (file, text, base) = match row.file {
        File::Posture => (POSTURE, &posture, base_posture),
        File::Urdf => (URDF_FILE, &urdf, base_urdf),
    };
    let line = match row.line {
        Line::Of(needle) => line_of(text, needle)?,
        Line::Nth(needle, n) => line_of_nth(text, needle, n)?,
        Line::Above(needle) => line_of(text, needle)? - 1,
        Line::OfBase(needle) => line_of(base, needle)?,
        Line::AfterBase => base.lines().count() + 1,
        Line::At(line) => line,
    };
    let c = Case {
        posture_path: PathBuf::from(POSTURE),
        posture,
        urdf,
    };
    let t = Instant::now();
    let outcome = run(&c);
    let took = t.elapsed();
    let e = match outcome {
        Outcome::Rejected(e) => e,
        Outcome::Loaded => {
            return Err(format!(
                "loaded, but should have been rejected:\n{}",
                describe(&c)
            ))
        }
        Outcome::Panicked(p) => return Err(format!("panicked: {p}\n{}", describe(&c))),
    };
    let shown = e.to_string();
    let mut wrong = Vec::new();
    if let Some(v) = contract_violation(&c, &e) {
        wrong.push(format!("the error {v}"));
    }
    if !e.location.file.to_string_lossy().ends_with(file) {
        wrong.push(format!("wrong file (not …{file})"));
    }
    if e.location.line != Some(line) {
        wrong.push(format!("wrong line {:?} (not {line})", e.location.line));
    }
    for w in &row.words {
        if !shown.contains(w) {
            wrong.push(format!("{w:?} not in it"));
        }
    }
    for x in &row.extra {
        match *x {
            Extra::MessageHas(w) if !e.message.contains(w) => {
                wrong.push(format!("{w:?} not in the message proper"))
            }
            Extra::Column if e.location.column.is_none() => wrong.push("no column".into()),
            Extra::Within(limit) if took >= limit => {
                wrong.push(format!("took {took:?} (limit {limit:?})"))
            }
            _ => {}
        }
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!("{}: {shown}", wrong.join("; ")))
    }
}

/// Every failing row of `rows`: its name and what is wrong.
fn failures(rows: &[Row]) -> Vec<String> {
    let (p, u) = (read(POSTURE), read(BRANCHED_URDF));
    rows.iter()
        .filter_map(|row| {
            check(row, &p, &u)
                .err()
                .map(|why| format!("{}: {why}", row.name))
        })
        .collect()
}

#[test]
fn targeted_rejections() {
    let rows = rows();
    let mut names = HashSet::new();
    for r in &rows {
        assert!(names.insert(&r.name), "two rows are called `{}`", r.name);
    }
    let failed = failures(&rows);
    assert!(
        failed.is_empty(),
        "{} of {} rows failed:\n{}",
        failed.len(),
        rows.len(),
        failed.join("\n")
    );
}

/// The table cannot pass by accident: wrong expectations, inputs that load and edits whose text is gone each
/// fail, every one is reported, and by its row's name.
#[test]
fn wrong_rows_fail_and_are_named() {
    use File::*;
    use Line::*;
    let schema_2 = "schema: 2\n";
    let rows = vec![
        row(
            Posture,
            "wrong line",
            "schema: 1\n",
            schema_2,
            At(2),
            &["schema"],
        ),
        row(
            Posture,
            "wrong word",
            "schema: 1\n",
            schema_2,
            At(1),
            &["no such word"],
        ),
        custom(
            Urdf,
            "wrong file",
            Edit::Custom(|p, u| Ok((edit(p, "schema: 1\n", "schema: 2\n")?, u.to_string()))),
            At(1),
            &[],
        ),
        row(Posture, "loads", "schema: 1\n", "schema: 1\n", At(1), &[]),
        row(Posture, "edit not found", "no such text", "", At(1), &[]),
        row(
            Posture,
            "wrong message",
            "  pitch_deg: -7.0",
            "  pitch_dg: -7.0",
            Of("pitch_dg"),
            &[],
        )
        .and(Extra::MessageHas("no such word")),
        row(Posture, "too slow", "schema: 1\n", schema_2, At(1), &[])
            .and(Extra::Within(Duration::ZERO)),
    ];
    let failed = failures(&rows);
    assert_eq!(failed.len(), rows.len(), "{failed:#?}");
    for (r, f) in rows.iter().zip(&failed) {
        assert!(f.starts_with(&format!("{}: ", r.name)), "{f}");
    }
}
