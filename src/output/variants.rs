//! The files of a Monte Carlo batch (`seatdyn validate --variants`) and their merge (`seatdyn merge`).
//!
//! A shard `K/N` writes `variants-K-of-N.csv`, `parameters-K-of-N.csv` and `plan-K-of-N.json`; an
//! unsharded run, or the merge of all N shards, writes `variants.csv`, `parameters.csv`, `summary.csv`,
//! `sensitivity.csv` and `plan.json`. Every file is written atomically; the CSVs open in a spreadsheet.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::atomic::write_atomic;
use super::table::CsvOut;
use crate::batch::{Plan, Shard};
use crate::model::csv_rows::{CsvError, CsvRows};
use crate::model::input::{read_bounded, ReadError, MAX_TABLE_BYTES};
use crate::validation::sensitivity::{summarise, CheckRow, ParameterRow, Summary};

/// A shard's plan file: the study's plan and which shard this is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardPlan {
    /// The study.
    pub plan: Plan,
    /// This shard.
    pub shard: Shard,
    /// FNV-1a digests of the shard's two CSV files as written, so that `seatdyn merge` refuses a file
    /// edited or cut afterwards (a plan without them, from an older version or edited, is refused).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digests: Option<Digests>,
}

/// FNV-1a (64 bit, hex) of a shard's files.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Digests {
    /// Of `variants-K-of-N.csv`.
    pub variants: String,
    /// Of `parameters-K-of-N.csv`.
    pub parameters: String,
}

/// FNV-1a (64 bit) of `bytes`, as 16 hex digits: a digest against accidents and edits, not an attacker.
pub(crate) fn fnv1a(bytes: &[u8]) -> String {
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{h:016x}")
}

pub(crate) fn digest_of(path: &Path) -> Result<String, BatchError> {
    Ok(fnv1a(read_shard_file(path)?.as_bytes()))
}

/// A shard's file read whole, refused when it is not a regular file (a FIFO planted in a shard folder
/// would block `merge`) or larger than a table may be.
pub(crate) fn read_shard_file(path: &Path) -> Result<String, BatchError> {
    let what = format!("shard file {}", path.display());
    Ok(read_bounded(path, &what, MAX_TABLE_BYTES)?)
}

/// Errors reading or merging batch files.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// A file could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why (not a `source`: the message already says it, once).
        cause: std::io::Error,
    },
    /// A file that cannot be read to its end (not a regular file, or too large).
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A file is not what a batch writes.
    #[error("{path}:{line}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line (0 for the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The shards do not make one study.
    #[error("{0}")]
    Mismatch(String),
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BatchError + '_ {
    move |cause| BatchError::Io {
        path: path.to_path_buf(),
        cause,
    }
}

pub(crate) fn suffix(shard: Option<Shard>) -> String {
    match shard {
        Some(s) => format!("-{}-of-{}", s.k, s.n),
        None => String::new(),
    }
}

/// What [`write`] wrote: its files and, for a whole study, the summaries in summary.csv (empty for a shard).
pub struct Written {
    /// The files, in the order written.
    pub paths: Vec<PathBuf>,
    /// The per-check summaries.
    pub summaries: Vec<Summary>,
}

/// Writes the rows (and, for a whole study, the summaries) into `dir`.
pub fn write(
    dir: &Path,
    plan: &Plan,
    shard: Option<Shard>,
    checks: &[CheckRow],
    params: &[ParameterRow],
) -> Result<Written, BatchError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let sfx = suffix(shard);
    let vpath = dir.join(format!("variants{sfx}.csv"));
    let ppath = dir.join(format!("parameters{sfx}.csv"));
    // The two row files (400 000 lines for 10 000 variants of the occupant) and the summaries do not
    // depend on each other: on the worker threads, instead of one after the other on one.
    let ((v, p), summaries) = rayon::join(
        || {
            rayon::join(
                || put_file(&vpath, |w| variant_rows(w, checks)),
                || put_file(&ppath, |w| parameter_rows(w, params)),
            )
        },
        || match shard {
            None => summarise(checks, params),
            Some(_) => Vec::new(),
        },
    );
    v?;
    p?;
    let mut written = vec![vpath, ppath];
    let mut put = |name: String, f: &dyn Fn(&mut dyn Write) -> std::io::Result<()>| {
        let path = dir.join(name);
        put_file(&path, f)?;
        written.push(path);
        Ok::<(), BatchError>(())
    };
    match shard {
        Some(s) => {
            let digests = Digests {
                variants: digest_of(&dir.join(format!("variants{sfx}.csv")))?,
                parameters: digest_of(&dir.join(format!("parameters{sfx}.csv")))?,
            };
            put(format!("plan{sfx}.json"), &|w| {
                let sp = ShardPlan {
                    plan: plan.clone(),
                    shard: s,
                    digests: Some(digests.clone()),
                };
                serde_json::to_writer_pretty(&mut *w, &sp)?;
                writeln!(w)
            })?
        }
        None => {
            put("plan.json".into(), &|w| {
                serde_json::to_writer_pretty(&mut *w, plan)?;
                writeln!(w)
            })?;
            write_summaries(&mut put, &summaries)?;
        }
    }
    Ok(Written {
        paths: written,
        summaries,
    })
}

/// Writes `path` atomically with `body`.
fn put_file(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), BatchError> {
    write_atomic(path, body).map_err(io(path))
}

/// variants.csv: one row per variant, posture and check.
fn variant_rows(w: &mut dyn Write, checks: &[CheckRow]) -> std::io::Result<()> {
    let header = [
        "variant",
        "posture",
        "check",
        "measured",
        "applicable",
        "passed",
    ];
    let mut out = CsvOut::new(w, &header)?;
    for c in checks {
        // Only finite numbers leave the tool: a value that is not defined (the equilibrium of an
        // unstable variant) is an empty cell, read back as undefined by `merge`.
        let measured = if c.measured.is_finite() {
            c.measured.to_string()
        } else {
            String::new()
        };
        out.row(&[
            &c.variant,
            &c.posture,
            &c.id,
            &measured,
            &c.applicable,
            &c.passed,
        ])?;
    }
    out.finish()
}

/// parameters.csv: one row per variant, posture and varied parameter.
fn parameter_rows(w: &mut dyn Write, params: &[ParameterRow]) -> std::io::Result<()> {
    let mut out = CsvOut::new(w, &["variant", "posture", "parameter", "value"])?;
    for p in params {
        out.row(&[&p.variant, &p.posture, &p.path, &p.value])?;
    }
    out.finish()
}

/// Writes one named file of the batch with the given body.
type Put<'a> = dyn FnMut(String, &dyn Fn(&mut dyn Write) -> std::io::Result<()>) -> Result<(), BatchError>
    + 'a;

/// A statistic's cell: empty where it is undefined (no finite measured value, or one value for a standard
/// deviation), so no `NaN` leaves the tool as if it were a number.
fn statistic(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        String::new()
    }
}

fn write_summaries(put: &mut Put<'_>, summaries: &[Summary]) -> Result<(), BatchError> {
    put("summary.csv".into(), &|w| {
        let header = [
            "check",
            "posture",
            "n",
            "pass_rate",
            "mean",
            "std",
            "p05",
            "p50",
            "p95",
        ];
        let mut out = CsvOut::new(w, &header)?;
        for s in summaries {
            out.row(&[
                &s.id,
                &s.posture,
                &s.n,
                &s.pass_rate,
                &statistic(s.mean),
                &statistic(s.std),
                &statistic(s.p05),
                &statistic(s.p50),
                &statistic(s.p95),
            ])?;
        }
        out.finish()
    })?;
    put("sensitivity.csv".into(), &|w| {
        let mut out = CsvOut::new(w, &["check", "posture", "parameter", "correlation"])?;
        for s in summaries {
            for (p, r) in &s.correlations {
                out.row(&[&s.id, &s.posture, p, &statistic(*r)])?;
            }
        }
        out.finish()
    })
}

/// What kind of shard files [`gather`] looks for, and how its messages name them.
pub(crate) struct ShardKind {
    /// The plan files' name prefix (`plan-` for `plan-K-of-N.json`).
    pub prefix: &'static str,
    /// What differs between two studies, for the message.
    pub differs: &'static str,
    /// The command that writes such shards.
    pub first_run: &'static str,
}

/// Every shard plan (`<prefix>K-of-N.json`) in `dirs`, parsed.
fn read_plans<P: serde::de::DeserializeOwned>(
    dirs: &[PathBuf],
    kind: &ShardKind,
) -> Result<Vec<(PathBuf, P)>, BatchError> {
    let mut shards: Vec<(PathBuf, P)> = Vec::new();
    for dir in dirs {
        for entry in std::fs::read_dir(dir).map_err(io(dir))? {
            let path = entry.map_err(io(dir))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if name.starts_with(kind.prefix) && name.ends_with(".json") {
                let text = read_shard_file(&path)?;
                let sp: P = serde_json::from_str(&text).map_err(|e| BatchError::Format {
                    path: path.clone(),
                    line: e.line(),
                    message: format!("not a shard plan: {e}"),
                })?;
                shards.push((path, sp));
            }
        }
    }
    Ok(shards)
}

/// Reads the shard plans `<prefix>K-of-N.json` in `dirs` and checks that they are the N shards of one
/// study (the same key, none missing or twice); returns them sorted by path, the study's plan first.
pub(crate) fn gather<P: serde::de::DeserializeOwned + Clone>(
    dirs: &[PathBuf],
    kind: &ShardKind,
    shard_of: impl Fn(&P) -> Shard,
    key_of: impl Fn(&P) -> String,
) -> Result<Vec<(PathBuf, P)>, BatchError> {
    let mut shards: Vec<(PathBuf, P)> = read_plans(dirs, kind)?;
    // The study is the plan most shards carry, so that a task re-run with other settings is the one
    // named, whichever task it was (ties: the first path).
    shards.sort_by(|a, b| a.0.cmp(&b.0));
    let mut votes: HashMap<String, usize> = HashMap::new();
    for (_, sp) in &shards {
        *votes.entry(key_of(sp)).or_default() += 1;
    }
    let Some((first_path, first)) = shards
        .iter()
        .min_by_key(|(_, sp)| std::cmp::Reverse(votes[&key_of(sp)]))
        .cloned()
    else {
        return Err(BatchError::Mismatch(format!(
            "no shard plans ({}K-of-N.json) in {}; run `{}` first",
            kind.prefix,
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            kind.first_run
        )));
    };
    let n = shard_of(&first).n;
    for (path, sp) in &shards {
        let shard = shard_of(sp);
        if key_of(sp) != key_of(&first) {
            let k = shard.k;
            let fix = if shard.n == n {
                format!("rerun array task {k} (`--shard {k}/{n}`) with the study's settings, or leave the file out")
            } else {
                format!(
                    "leave the file out (a shard of {} shards, the study has {n})",
                    shard.n
                )
            };
            return Err(BatchError::Mismatch(format!(
                "{} belongs to another study than {} ({}): {fix}",
                path.display(),
                first_path.display(),
                kind.differs
            )));
        }
    }
    let mut have: Vec<usize> = shards.iter().map(|(_, s)| shard_of(s).k).collect();
    have.sort_unstable();
    if let Some(w) = have.windows(2).find(|w| w[0] == w[1]) {
        let files: Vec<String> = shards
            .iter()
            .filter(|(_, s)| shard_of(s).k == w[0])
            .map(|(p, _)| p.display().to_string())
            .collect();
        return Err(BatchError::Mismatch(format!(
            "shard {} of {n} appears twice: {}",
            w[0],
            files.join(" and ")
        )));
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| !have.contains(k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        let (noun, verb, task, k) = if missing.len() == 1 {
            ("shard", "is", "task", missing[0].as_str())
        } else {
            ("shards", "are", "tasks", "K")
        };
        return Err(BatchError::Mismatch(format!(
            "{noun} {} of {n} {verb} missing (expected {}K-of-{n}.json for K = 1..{n}): rerun array {task} {} (`--shard {k}/{n}`)",
            missing.join(", "),
            kind.prefix,
            missing.join(",")
        )));
    }
    let at = shards
        .iter()
        .position(|(p, _)| *p == first_path)
        .unwrap_or(0);
    shards.swap(0, at);
    Ok(shards)
}

/// Reads the shards `plan-K-of-N.json` (+ their CSVs) found in `dirs`, checks that they are the N
/// shards of one study, and writes the whole study's files into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>, BatchError> {
    let kind = ShardKind {
        prefix: "plan-",
        differs: "variants, --vary, --seed, postures or shard count differ",
        first_run: "seatdyn validate --variants N --shard K/N --report DIR",
    };
    let key = |sp: &ShardPlan| serde_json::to_string(&(&sp.plan, sp.shard.n)).unwrap_or_default();
    let shards = gather(dirs, &kind, |sp: &ShardPlan| sp.shard, key)?;
    let first = shards[0].1.clone();
    let mut checks = Vec::new();
    let mut params = Vec::new();
    for (path, sp) in &shards {
        let dir = path.parent().unwrap_or(Path::new("."));
        let sfx = suffix(Some(sp.shard));
        let (cpath, ppath) = (
            dir.join(format!("variants{sfx}.csv")),
            dir.join(format!("parameters{sfx}.csv")),
        );
        let (c, p) = (read_checks(&cpath)?, read_params(&ppath)?);
        // A job killed while writing leaves a file cut at a line end: every variant of the shard must
        // be there, in both files (a study varies at least one parameter, so each variant has one).
        let expected: Vec<usize> = sp.shard.indices(sp.plan.variants).collect();
        complete(&cpath, sp.shard, c.iter().map(|r| r.variant), &expected)?;
        complete(&ppath, sp.shard, p.iter().map(|r| r.variant), &expected)?;
        // What the rows cannot show (an edited value, a duplicated row) the digest does; a plan without
        // digests (deleted, or of a version before them) cannot vouch for its files.
        let Some(d) = &sp.digests else {
            return Err(BatchError::Mismatch(format!(
                "{} holds no digests of its files: they cannot be checked for edits; rerun array task {k} (`--shard {k}/{n}`)",
                path.display(),
                k = sp.shard.k,
                n = sp.shard.n
            )));
        };
        {
            for (file, want) in [(&cpath, &d.variants), (&ppath, &d.parameters)] {
                if &digest_of(file)? != want {
                    return Err(BatchError::Mismatch(format!(
                        "{} is not the file its shard wrote (its digest differs from {}'s): it was edited or cut afterwards; rerun array task {k} (`--shard {k}/{n}`)",
                        file.display(),
                        path.display(),
                        k = sp.shard.k,
                        n = sp.shard.n
                    )));
                }
            }
        }
        checks.extend(c);
        params.extend(p);
    }
    checks.sort_by_key(|c| c.variant);
    params.sort_by_key(|p| p.variant);
    Ok(write(out, &first.plan, None, &checks, &params)?.paths)
}

/// Refuses a shard file that does not hold every variant of its shard (or holds others).
fn complete(
    path: &Path,
    shard: Shard,
    found: impl Iterator<Item = usize>,
    expected: &[usize],
) -> Result<(), BatchError> {
    let mut found: Vec<usize> = found.collect();
    found.sort_unstable();
    found.dedup();
    if found == expected {
        return Ok(());
    }
    let missing = expected
        .iter()
        .filter(|v| found.binary_search(v).is_err())
        .count();
    Err(BatchError::Mismatch(format!(
        "{}: holds {} of the shard's {} variants ({missing} missing{}): the job was cut short or the file was edited; rerun array task {k} (`--shard {k}/{n}`)",
        path.display(),
        found.len(),
        expected.len(),
        if found.len() + missing > expected.len() { ", some foreign" } else { "" },
        k = shard.k,
        n = shard.n,
    )))
}

fn read_rows(path: &Path, header: &str) -> Result<Vec<(usize, Vec<String>)>, BatchError> {
    let text = read_shard_file(path)?;
    let malformed = |line: u64, message: String| BatchError::Format {
        path: path.into(),
        line: line as usize,
        message,
    };
    let table = |e: CsvError| malformed(e.line.unwrap_or(1), e.message);
    let mut rows = match CsvRows::new(text.as_bytes(), 1 << 16).map_err(table)? {
        Some(r) if r.columns().join(",") == header => r,
        _ => return Err(malformed(1, format!("expected the header `{header}`"))),
    };
    let cols = header.split(',').count();
    let mut out = Vec::new();
    while let Some(row) = rows.next().map_err(table)? {
        if row.len() != cols {
            return Err(malformed(
                row.line,
                format!("{} fields, expected {cols}", row.len()),
            ));
        }
        out.push((row.line as usize, row.cells().map(str::to_string).collect()));
    }
    Ok(out)
}

fn parse<T: std::str::FromStr>(path: &Path, line: usize, s: &str) -> Result<T, BatchError> {
    s.parse().map_err(|_| BatchError::Format {
        path: path.into(),
        line,
        message: format!("`{s}` is not a valid value"),
    })
}

fn read_checks(path: &Path) -> Result<Vec<CheckRow>, BatchError> {
    read_rows(path, "variant,posture,check,measured,applicable,passed")?
        .into_iter()
        .map(|(line, f)| {
            Ok(CheckRow {
                variant: parse(path, line, &f[0])?,
                posture: f[1].clone(),
                id: f[2].clone(),
                measured: match f[3].as_str() {
                    "" => f64::NAN,
                    cell => parse(path, line, cell)?,
                },
                applicable: parse(path, line, &f[4])?,
                passed: parse(path, line, &f[5])?,
            })
        })
        .collect()
}

fn read_params(path: &Path) -> Result<Vec<ParameterRow>, BatchError> {
    read_rows(path, "variant,posture,parameter,value")?
        .into_iter()
        .map(|(line, f)| {
            Ok(ParameterRow {
                variant: parse(path, line, &f[0])?,
                posture: f[1].clone(),
                path: f[2].clone(),
                value: parse(path, line, &f[3])?,
            })
        })
        .collect()
}
