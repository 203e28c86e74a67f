//! The joint fit's specification file (`seatdyn fit --spec FILE.yaml`, docs/fit.md "Joint fits"): the
//! postures, the shared and posture-specific parameters with their bounds and the bounds' sources, the
//! fitted terms and the held-out ones, the search settings and the output folder. Paths are relative to
//! the spec file. Every error names the file and line.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::model::yaml_index::YamlIndex;
use crate::model::LoadError;

/// One name or a list of names (`path: a` or `path: [a, b]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParam {
    path: OneOrMany,
    bounds: [f64; 2],
    source: String,
    posture: Option<String>,
    scale: Option<RawScale>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScale {
    factor: f64,
    postures: Vec<String>,
    source: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTerm {
    posture: String,
    dataset: Option<String>,
    target: Option<String>,
    #[serde(default = "one")]
    weight: f64,
    range: Option<f64>,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    dir: String,
    suffix: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    postures: Vec<String>,
    #[serde(default)]
    shared: Vec<RawParam>,
    #[serde(default)]
    specific: Vec<RawParam>,
    terms: Vec<RawTerm>,
    #[serde(default)]
    held_out: Vec<RawTerm>,
    #[serde(default = "default_starts")]
    starts: usize,
    #[serde(default = "default_seed")]
    seed: u64,
    #[serde(default = "default_max_iters")]
    max_iters: u64,
    output: RawOutput,
}

fn default_starts() -> usize {
    4
}
fn default_seed() -> u64 {
    1
}
fn default_max_iters() -> u64 {
    400
}

/// Where a spec entry is: the spec file and the 1-based line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpecLine {
    /// The spec file.
    pub file: PathBuf,
    /// The line (1-based), when found.
    pub line: Option<usize>,
}

impl SpecLine {
    /// An error at this line.
    pub fn error(&self, message: impl Into<String>, hint: impl Into<String>) -> LoadError {
        LoadError::at(&self.file, self.line, None, message).hint(hint)
    }
}

/// A fitted parameter as the spec states it.
#[derive(Debug, Clone)]
pub struct ParamSpec {
    /// The paths (one value for all: the first's is the starting value).
    pub paths: Vec<String>,
    /// Lower bound (SI).
    pub lo: f64,
    /// Upper bound (SI).
    pub hi: f64,
    /// Where the bounds come from (a reference, or `ASSUMED ...`).
    pub source: String,
    /// The posture it is specific to (None: shared by every posture that has it).
    pub posture: Option<String>,
    /// A fixed ratio between postures of a shared parameter (None: the same value in all).
    pub scale: Option<ScaleSpec>,
    /// Where in the spec.
    pub at: SpecLine,
}

/// A shared parameter's fixed ratio: in the named postures the value set is the fitted one times
/// `factor` (Liang & Chiang's kv2, stiffer with a backrest than without, is one such published ratio).
/// The bounds and the reported value are those of the unscaled postures.
#[derive(Debug, Clone)]
pub struct ScaleSpec {
    /// The ratio (finite, > 0).
    pub factor: f64,
    /// The postures (their `name:`) that take it.
    pub postures: Vec<String>,
    /// Where the ratio comes from.
    pub source: String,
}

/// What a term compares.
#[derive(Debug, Clone)]
pub enum TermSource {
    /// A curve dataset (CSV with its sidecar), resolved from the spec's folder; `range` weighs the
    /// penalty on points outside its [lower, upper] columns.
    Dataset {
        /// The CSV file.
        path: PathBuf,
        /// Weight of the range penalty (None: no range term).
        range: Option<f64>,
    },
    /// A scalar target of the single-posture fit (`am_static`, `am_peak_hz=5.0`, ...).
    Target(String),
}

/// A term (fitted or held out) as the spec states it.
#[derive(Debug, Clone)]
pub struct TermSpec {
    /// The posture's `name`.
    pub posture: String,
    /// What it compares.
    pub source: TermSource,
    /// Weight of its squared relative r.m.s. (or of its squared residuals, for a target).
    pub weight: f64,
    /// Where in the spec.
    pub at: SpecLine,
}

/// Where the fitted postures go.
#[derive(Debug, Clone)]
pub struct OutputSpec {
    /// The folder (resolved from the spec's folder).
    pub dir: PathBuf,
    /// Appended to each fitted posture's file stem and `name:` (None: the names are kept).
    pub suffix: Option<String>,
}

/// A loaded fit specification.
#[derive(Debug, Clone)]
pub struct FitSpec {
    /// The spec file.
    pub file: PathBuf,
    /// Posture files (resolved from the spec's folder), with their lines.
    pub postures: Vec<(PathBuf, SpecLine)>,
    /// Parameters shared by every posture that has them.
    pub shared: Vec<ParamSpec>,
    /// Posture-specific parameters.
    pub specific: Vec<ParamSpec>,
    /// Terms in the cost.
    pub terms: Vec<TermSpec>,
    /// Terms evaluated before and after, never in the cost.
    pub held_out: Vec<TermSpec>,
    /// Number of starts.
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Nelder–Mead iterations per start.
    pub max_iters: u64,
    /// Output folder and names.
    pub output: OutputSpec,
}

const HINT: &str = "a fit spec has `postures:` (files), `shared:` and `specific:` parameters \
    ({path: couplings.ischial.normal.stiffness, bounds: [2e4, 1.5e5], source: \"...\"}, `posture: NAME` for a \
    specific one), `terms:` and `held_out:` ({posture: NAME, dataset: curve.csv, weight: 1, range: 0.5} or \
    {posture: NAME, target: am_static}), `starts`, `seed`, `max_iters` and `output: {dir: ..., suffix: ...}`; \
    see docs/fit.md, \"Joint fits\"";

impl FitSpec {
    /// Loads and checks a spec file (the postures and datasets are loaded by [`super::JointProblem`]).
    pub fn load(path: impl AsRef<Path>) -> Result<FitSpec, LoadError> {
        let file = path.as_ref().to_path_buf();
        let text = crate::model::input::read_bounded(
            &file,
            "the fit spec",
            crate::model::input::MAX_TEXT_BYTES,
        )
        .map_err(|e| LoadError::at(&file, None, None, e.to_string()).hint(HINT))?;
        let raw: RawSpec = serde_yaml::from_str(&text).map_err(|e| {
            let msg = e.to_string();
            let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
            let (line, col) = e
                .location()
                .map_or((Some(1), None), |l| (Some(l.line()), Some(l.column())));
            LoadError::at(&file, line, col, msg).hint(HINT)
        })?;
        let index = YamlIndex::new(&text);
        let dir = file
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let at = |key: String| SpecLine {
            file: file.clone(),
            line: index.find(&key).map(|p| p.0),
        };
        if raw.postures.is_empty() {
            return Err(at("postures".into()).error("`postures` is empty", HINT));
        }
        if raw.terms.is_empty() {
            return Err(at("terms".into()).error(
                "`terms` is empty: there is nothing to fit",
                "give at least one term: {posture: NAME, dataset: curve.csv}",
            ));
        }
        if raw.starts == 0 || raw.starts > super::MAX_STARTS {
            return Err(at("starts".into()).error(
                format!(
                    "`starts` must be 1 to {} (each start is a whole search)",
                    super::MAX_STARTS
                ),
                "starts: 4",
            ));
        }
        let postures = raw
            .postures
            .iter()
            .enumerate()
            .map(|(i, p)| (clean(&dir.join(p)), at(format!("postures.{i}"))))
            .collect();
        let params = |list: &[RawParam], key: &str, specific: bool| {
            list.iter()
                .enumerate()
                .map(|(i, p)| param(p, at(format!("{key}.{i}")), specific))
                .collect::<Result<Vec<_>, _>>()
        };
        let terms = |list: &[RawTerm], key: &str| {
            list.iter()
                .enumerate()
                .map(|(i, t)| term(t, at(format!("{key}.{i}")), &dir))
                .collect::<Result<Vec<_>, _>>()
        };
        if raw.output.dir.trim().is_empty() {
            return Err(at("output.dir".into()).error(
                "`output.dir` is empty",
                "output: {dir: ../../target/fits/NAME} (relative to the spec file)",
            ));
        }
        Ok(FitSpec {
            postures,
            shared: params(&raw.shared, "shared", false)?,
            specific: params(&raw.specific, "specific", true)?,
            terms: terms(&raw.terms, "terms")?,
            held_out: terms(&raw.held_out, "held_out")?,
            starts: raw.starts,
            seed: raw.seed,
            max_iters: raw.max_iters,
            output: OutputSpec {
                dir: clean(&dir.join(&raw.output.dir)),
                suffix: raw.output.suffix.filter(|s| !s.is_empty()),
            },
            file,
        })
    }
}

fn param(p: &RawParam, at: SpecLine, specific: bool) -> Result<ParamSpec, LoadError> {
    let paths = match &p.path {
        OneOrMany::One(s) => vec![s.clone()],
        OneOrMany::Many(v) => v.clone(),
    };
    if paths.is_empty() || paths.iter().any(|s| s.trim().is_empty()) {
        return Err(at.error(
            "`path` is empty",
            "path: couplings.ischial.normal.stiffness, or a list of paths tied to one value",
        ));
    }
    let [lo, hi] = p.bounds;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
        return Err(at.error(
            format!("`{}`: bounds must satisfy 0 < lower < upper (got [{lo}, {hi}])", paths[0]),
            "bounds: [LO, HI] in SI units; values are fitted on a log scale, so damping needs a positive lower bound too",
        ));
    }
    if p.source.trim().is_empty() {
        return Err(at.error(
            format!("`{}`: `source` is empty", paths[0]),
            "source: the reference the bounds come from, or `ASSUMED range (why)` when there is none",
        ));
    }
    if specific != p.posture.is_some() {
        return Err(at.error(
            format!(
                "`{}`: {}",
                paths[0],
                if specific {
                    "a `specific` parameter needs `posture: NAME`"
                } else {
                    "a `shared` parameter has no `posture` (move it to `specific`)"
                }
            ),
            HINT,
        ));
    }
    let scale = p
        .scale
        .as_ref()
        .map(|sc| scale(sc, &paths[0], specific, &at))
        .transpose()?;
    Ok(ParamSpec {
        paths: paths.into_iter().map(|s| s.trim().to_string()).collect(),
        lo,
        hi,
        source: p.source.trim().to_string(),
        posture: p.posture.clone(),
        scale,
        at,
    })
}

const SCALE_HINT: &str =
    "scale: {factor: 1.4, postures: [NAME, ...], source: \"the reference of the ratio\"} \
    on a shared parameter: in those postures the value set is the fitted one times the factor";

fn scale(sc: &RawScale, path: &str, specific: bool, at: &SpecLine) -> Result<ScaleSpec, LoadError> {
    let fail = |why: String| Err(at.error(format!("`{path}`: {why}"), SCALE_HINT));
    if specific {
        return fail(
            "`scale` applies to a shared parameter (a specific one has one posture)".into(),
        );
    }
    if !(sc.factor.is_finite() && sc.factor > 0.0) {
        return fail(format!(
            "the scale factor must be finite and > 0 (got {})",
            sc.factor
        ));
    }
    if sc.postures.is_empty() || sc.postures.iter().any(|s| s.trim().is_empty()) {
        return fail("`scale.postures` names no posture".into());
    }
    if sc.source.trim().is_empty() {
        return fail("`scale.source` is empty".into());
    }
    Ok(ScaleSpec {
        factor: sc.factor,
        postures: sc.postures.iter().map(|s| s.trim().to_string()).collect(),
        source: sc.source.trim().to_string(),
    })
}

fn term(t: &RawTerm, at: SpecLine, dir: &Path) -> Result<TermSpec, LoadError> {
    let source = match (&t.dataset, &t.target, t.range) {
        (Some(d), None, range) => TermSource::Dataset {
            path: clean(&dir.join(d)),
            range,
        },
        (None, Some(x), None) => TermSource::Target(x.clone()),
        (None, Some(_), Some(_)) => {
            return Err(at.error(
                "`range` applies to a dataset term, not to a `target`",
                "remove `range`, or compare a dataset with lower/upper columns",
            ))
        }
        _ => return Err(at.error(
            "a term needs exactly one of `dataset` and `target`",
            "{posture: NAME, dataset: curve.csv, weight: 1} or {posture: NAME, target: am_static}",
        )),
    };
    for (what, w) in [("weight", Some(t.weight)), ("range", t.range)] {
        if let Some(w) = w.filter(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(at.error(
                format!("`{what}` = {w} is not a number >= 0"),
                "weights are >= 0 (0 switches a term off)",
            ));
        }
    }
    Ok(TermSpec {
        posture: t.posture.clone(),
        source,
        weight: t.weight,
        at,
    })
}

/// `path` with `a/..` pairs removed lexically (`models/fits/../../data/x.csv` is `data/x.csv`), so reports
/// and provenance name files as a reader would; a leading `..` stays.
fn clean(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            c => out.push(c),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}
