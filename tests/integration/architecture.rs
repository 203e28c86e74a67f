//! The rooms of src/ and the rules that keep them apart (docs/architecture.md): imports run one way
//! through the rooms, no two files import each other, errors are types, functions stay short.
//!
//! The checks read the source text: a `use`, a `crate::`/`super::`/`self::` path, or (in a `mod.rs`) a
//! child module's path is an import of the file that defines the item, re-exports followed to it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The rooms, lowest first: a file may import only from its own room or a lower one. Rooms on one rank
/// (validation, ride) do not import each other; both judge by exposure's ISO 2631-1.
const ROOMS: &[&[&str]] = &[
    &["planar"],
    &["model"],
    &["mechanics"],
    &["excitation"],
    &["analysis"],
    &["batch"],
    &["exposure"],
    &["validation", "ride"],
    &["output"],
    &["cli", "main"],
];

/// The longest function allowed in src/ (lines from `fn` to its closing brace).
const MAX_FUNCTION_LINES: usize = 100;

struct Source {
    files: BTreeMap<PathBuf, String>,
}

impl Source {
    fn read() -> Source {
        let mut files = BTreeMap::new();
        let mut stack = vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).expect("src/ is readable") {
                let path = entry.expect("a directory entry").path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).expect("a source file");
                    files.insert(relative(&path), text);
                }
            }
        }
        Source { files }
    }
}

fn relative(path: &Path) -> PathBuf {
    path.strip_prefix(env!("CARGO_MANIFEST_DIR"))
        .expect("inside the crate")
        .to_path_buf()
}

/// The module path of a file (`src/analysis/linear/frf.rs` → `analysis::linear::frf`; `lib.rs` → root).
fn module_of(file: &Path) -> Vec<String> {
    let mut parts: Vec<String> = file
        .strip_prefix("src")
        .expect("under src")
        .with_extension("")
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    if parts == ["lib"] {
        parts.clear();
    }
    parts
}

/// The text without comments and string literals (so paths in docs and messages are not imports), and
/// without the inline test modules.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    let mut in_string = false;
    while let Some(c) = chars.next() {
        if in_string {
            match c {
                '\\' => {
                    chars.next();
                }
                '"' => {
                    in_string = false;
                    out.push('"');
                }
                '\n' => out.push('\n'),
                _ => {}
            }
            continue;
        }
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for d in chars.by_ref() {
                    if d == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '"' => {
                in_string = true;
                out.push('"');
            }
            '\'' => {
                // A char literal ('x', '\n', '{') is dropped; a lifetime ('a) is kept.
                let rest: String = chars.clone().take(3).collect();
                let len = if rest.starts_with('\\') {
                    rest.find('\'').map(|i| i + 1)
                } else if rest.chars().nth(1) == Some('\'') {
                    Some(2)
                } else {
                    None
                };
                match len {
                    Some(n) => {
                        for _ in 0..n {
                            chars.next();
                        }
                    }
                    None => out.push(c),
                }
            }
            _ => out.push(c),
        }
    }
    match out.find("#[cfg(test)]\nmod ") {
        Some(i) => out[..i].to_string(),
        None => out,
    }
}

/// Every path a `use` tree names: `a::{b, c::d}` → `a::b`, `a::c::d`.
fn use_paths(tree: &str) -> Vec<Vec<String>> {
    fn expand(prefix: &[String], tree: &str, out: &mut Vec<Vec<String>>) {
        let tree = tree.trim();
        if let Some(open) = tree.find('{') {
            let head: Vec<String> = tree[..open]
                .split("::")
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            let base: Vec<String> = prefix.iter().cloned().chain(head).collect();
            let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
            let (mut depth, mut start) = (0, 0);
            for (i, c) in inner.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        expand(&base, &inner[start..i], out);
                        start = i + 1;
                    }
                    _ => {}
                }
            }
            expand(&base, &inner[start..], out);
        } else {
            let item = tree.split(" as ").next().unwrap_or("").trim();
            if !item.is_empty() {
                let mut p = prefix.to_vec();
                p.extend(item.split("::").map(|s| s.trim().to_string()));
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    expand(&[], tree, &mut out);
    out
}

/// `use` trees of a file's code, with whether each is a `pub use` (a re-export).
fn use_trees(code: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = find_word(rest, "use") {
        let before = rest[..i].trim_end();
        let public = before.ends_with("pub") || before.ends_with(')') && before.contains("pub(");
        let after = &rest[i + 3..];
        let Some(end) = after.find(';') else { break };
        out.push((public, after[..end].to_string()));
        rest = &after[end..];
    }
    out
}

fn find_word(text: &str, word: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut from = 0;
    while let Some(i) = text[from..].find(word).map(|i| i + from) {
        let ok_before = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        let j = i + word.len();
        let ok_after = j < bytes.len() && bytes[j].is_ascii_whitespace();
        if ok_before && ok_after {
            return Some(i);
        }
        from = j;
    }
    None
}

/// Paths written in the code: `crate::a::b`, `super::x`, `self::y`, and in a `mod.rs` or `lib.rs` the
/// children's `child::z`.
fn written_paths(code: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut i = 0;
    while i < bytes.len() {
        if !ident(bytes[i]) || (i > 0 && (ident(bytes[i - 1]) || bytes[i - 1] == b':')) {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < bytes.len() && (ident(bytes[j]) || code[j..].starts_with("::")) {
            j += if bytes[j] == b':' { 2 } else { 1 };
        }
        let path: Vec<String> = code[i..j]
            .split("::")
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let head = path.first().map(String::as_str).unwrap_or("");
        if path.len() > 1 && (matches!(head, "crate" | "super" | "self") || children.contains(head))
        {
            out.push(path);
        }
        i = j.max(i + 1);
    }
    out
}

struct Graph {
    /// file → files it imports.
    edges: BTreeMap<PathBuf, BTreeSet<PathBuf>>,
}

impl Graph {
    fn build(src: &Source) -> Graph {
        let modules: BTreeMap<Vec<String>, PathBuf> = src
            .files
            .keys()
            .filter(|f| !f.ends_with("main.rs"))
            .map(|f| (module_of(f), f.clone()))
            .collect();
        let children = |m: &[String]| -> BTreeSet<String> {
            modules
                .keys()
                .filter(|k| k.len() == m.len() + 1 && k[..m.len()] == *m)
                .map(|k| k[m.len()].clone())
                .collect()
        };
        let absolute = |me: &[String], path: &[String]| -> Option<Vec<String>> {
            let (base, rest): (Vec<String>, &[String]) = match path[0].as_str() {
                "crate" => (vec![], &path[1..]),
                "super" => {
                    let mut base = me[..me.len().saturating_sub(1)].to_vec();
                    let mut rest = &path[1..];
                    while rest.first().is_some_and(|s| s == "super") {
                        base.pop();
                        rest = &rest[1..];
                    }
                    (base, rest)
                }
                "self" => (me.to_vec(), &path[1..]),
                c if children(me).contains(c) => (me.to_vec(), path),
                _ => return None,
            };
            Some(base.into_iter().chain(rest.iter().cloned()).collect())
        };
        let code: BTreeMap<&PathBuf, String> =
            src.files.iter().map(|(f, t)| (f, code_of(t))).collect();
        // Re-exports: module M's `pub use X::a` makes M::a stand for X::a.
        let mut reexports: BTreeMap<Vec<String>, Vec<String>> = BTreeMap::new();
        for (file, text) in &code {
            let me = module_of(file);
            for (public, tree) in use_trees(text) {
                for path in use_paths(&tree).into_iter().filter(|_| public) {
                    if let (Some(a), Some(last)) = (absolute(&me, &path), path.last()) {
                        if last != "*" && last != "self" {
                            let mut key = me.clone();
                            key.push(last.clone());
                            reexports.insert(key, a);
                        }
                    }
                }
            }
        }
        let resolve = |path: Vec<String>| -> Option<PathBuf> {
            let mut path = path;
            for _ in 0..8 {
                let found = (1..=path.len()).rev().find_map(|n| {
                    if let Some(to) = reexports.get(&path[..n]) {
                        Some(Err(to.iter().chain(&path[n..]).cloned().collect()))
                    } else {
                        modules.get(&path[..n]).map(|f| Ok(f.clone()))
                    }
                });
                match found? {
                    Ok(file) => return Some(file),
                    Err(next) => path = next,
                }
            }
            None
        };
        let mut edges: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
        for (file, text) in &code {
            let me = module_of(file);
            let is_dir_module = file.ends_with("mod.rs") || file.ends_with("lib.rs");
            let kids = if is_dir_module {
                children(&me)
            } else {
                BTreeSet::new()
            };
            let mut paths: Vec<Vec<String>> = use_trees(text)
                .iter()
                .flat_map(|(_, t)| use_paths(t))
                .collect();
            paths.extend(written_paths(text, &kids));
            for path in paths {
                if let Some(target) = absolute(&me, &path).and_then(&resolve) {
                    if target != **file {
                        edges.entry((*file).clone()).or_default().insert(target);
                    }
                }
            }
        }
        Graph { edges }
    }

    fn imports(&self, a: &Path, b: &Path) -> bool {
        self.edges.get(a).is_some_and(|s| s.contains(b))
    }
}

fn room_of(file: &Path) -> String {
    let m = module_of(file);
    match m.first() {
        Some(r) => r.clone(),
        None if file.ends_with("main.rs") => "main".into(),
        None => "lib".into(),
    }
}

fn rank(room: &str) -> Option<usize> {
    ROOMS.iter().position(|rank| rank.contains(&room))
}

#[test]
fn imports_run_one_way_through_the_rooms() {
    let src = Source::read();
    let graph = Graph::build(&src);
    let mut wrong = Vec::new();
    for (from, targets) in &graph.edges {
        let room = room_of(from);
        for to in targets {
            let other = room_of(to);
            if room == other || room == "lib" {
                continue;
            }
            match (rank(&room), rank(&other)) {
                (Some(a), Some(b)) if b < a => {}
                (a, b) => wrong.push(format!(
                    "{} ({room}, rank {a:?}) imports {} ({other}, rank {b:?})",
                    from.display(),
                    to.display()
                )),
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports against the rooms' order:\n{}",
        wrong.join("\n")
    );
    assert!(
        graph.edges.len() > 50,
        "the import graph was not read ({} files)",
        graph.edges.len()
    );
}

#[test]
fn no_two_files_import_each_other() {
    let src = Source::read();
    let graph = Graph::build(&src);
    let mut pairs = Vec::new();
    for (a, targets) in &graph.edges {
        for b in targets {
            if a < b && graph.imports(b, a) {
                pairs.push(format!("{} <-> {}", a.display(), b.display()));
            }
        }
    }
    assert!(
        pairs.is_empty(),
        "files that import each other:\n{}",
        pairs.join("\n")
    );
}

#[test]
fn the_checker_sees_a_cycle_and_a_wrong_way_import() {
    // The reader itself: a model file reaching up into analysis and two files importing each other.
    let mut files = BTreeMap::new();
    files.insert(
        PathBuf::from("src/lib.rs"),
        "pub mod model;\npub mod analysis;\n".into(),
    );
    files.insert(
        PathBuf::from("src/model/mod.rs"),
        "mod a;\nmod b;\npub use a::A;\n".into(),
    );
    files.insert(
        PathBuf::from("src/model/a.rs"),
        "use super::b::B;\nuse crate::analysis::Frf;\npub struct A;\n".into(),
    );
    files.insert(
        PathBuf::from("src/model/b.rs"),
        "use crate::model::A;\npub struct B;\n".into(),
    );
    files.insert(
        PathBuf::from("src/analysis/mod.rs"),
        "pub struct Frf;\n".into(),
    );
    let graph = Graph::build(&Source { files });
    let p = PathBuf::from;
    assert!(graph.imports(&p("src/model/a.rs"), &p("src/model/b.rs")));
    assert!(
        graph.imports(&p("src/model/b.rs"), &p("src/model/a.rs")),
        "re-export followed"
    );
    assert!(graph.imports(&p("src/model/a.rs"), &p("src/analysis/mod.rs")));
    assert!(graph.imports(&p("src/model/mod.rs"), &p("src/model/a.rs")));
}

#[test]
fn errors_are_types() {
    let src = Source::read();
    let mut wrong = Vec::new();
    for (file, text) in &src.files {
        let code = code_of(text);
        for (n, line) in code.lines().enumerate() {
            let squeezed: String = line.chars().filter(|c| !c.is_whitespace()).collect();
            let string_error = squeezed.contains(",String>") && squeezed.contains("Result<");
            if string_error
                || squeezed.contains("Box<dynstd::error::Error")
                || squeezed.contains("Box<dynError")
            {
                wrong.push(format!("{}:{}: {}", file.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "string or boxed errors in the library:\n{}",
        wrong.join("\n")
    );
}

/// Each `fn` item with a body: (file, line, name, length in lines).
fn functions(src: &Source) -> Vec<(PathBuf, usize, String, usize)> {
    let mut out = Vec::new();
    for (file, text) in &src.files {
        let code = code_of(text);
        let lines: Vec<&str> = code.lines().collect();
        for (n, line) in lines.iter().enumerate() {
            let Some(at) = find_word(line, "fn") else {
                continue;
            };
            let name: String = line[at + 2..]
                .trim_start()
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if name.is_empty() {
                continue;
            }
            // From the signature's first `{` (before any `;`, else it has no body) to its match.
            let mut depth = 0i32;
            let mut opened = false;
            let mut end = None;
            'scan: for (k, l) in lines.iter().enumerate().skip(n) {
                let start = if k == n { at } else { 0 };
                for c in l[start..].chars() {
                    match c {
                        ';' if !opened => break 'scan,
                        '{' => {
                            depth += 1;
                            opened = true;
                        }
                        '}' => {
                            depth -= 1;
                            if opened && depth == 0 {
                                end = Some(k);
                                break 'scan;
                            }
                        }
                        _ => {}
                    }
                }
            }
            if let Some(e) = end {
                out.push((file.clone(), n + 1, name, e - n + 1));
            }
        }
    }
    out
}

#[test]
fn functions_are_short() {
    let src = Source::read();
    let mut long: Vec<_> = functions(&src)
        .into_iter()
        .filter(|f| f.3 > MAX_FUNCTION_LINES)
        .map(|(f, l, name, len)| format!("{}:{l}: {name} ({len} lines)", f.display()))
        .collect();
    long.sort();
    assert!(
        long.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines:\n{}",
        long.join("\n")
    );
}

/// The first `//!` paragraph of a file, whitespace collapsed.
fn opening_paragraph(text: &str) -> String {
    let lines: Vec<&str> = text
        .lines()
        .map_while(|l| l.strip_prefix("//!"))
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .collect();
    lines.join(" ")
}

#[test]
fn each_room_opens_with_its_paragraph_of_the_architecture() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = fs::read_to_string(root.join("docs/architecture.md")).expect("docs/architecture.md");
    let mut rooms = 0;
    let mut differ = Vec::new();
    for para in doc.split("\n\n") {
        // `**room** (`src/room/` ...). The statement.`
        let Some(rest) = para.strip_prefix("**") else {
            continue;
        };
        let Some((_, after)) = rest.split_once("** (`") else {
            continue;
        };
        let Some((path, statement)) = after.split_once('`') else {
            continue;
        };
        let Some((_, statement)) = statement.split_once("). ") else {
            continue;
        };
        let file = if path.ends_with('/') {
            root.join(path).join("mod.rs")
        } else {
            root.join(path)
        };
        let text = fs::read_to_string(&file).unwrap_or_default();
        let want = statement.split_whitespace().collect::<Vec<_>>().join(" ");
        if opening_paragraph(&text) != want {
            differ.push(format!(
                "{path}: its first `//!` paragraph should read\n  {want}"
            ));
        }
        rooms += 1;
    }
    assert!(rooms >= 11, "docs/architecture.md describes {rooms} rooms");
    assert!(differ.is_empty(), "{}", differ.join("\n"));
}
