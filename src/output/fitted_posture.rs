//! The fitted posture file: the input posture's text with each fitted value replaced in place and marked,
//! the `model:` path rewritten to resolve from the output's folder, and the fit's provenance on top; written
//! atomically and reloaded to check that it reproduces the fit.

use std::path::{Path, PathBuf};

use super::atomic::{resolve_links, Temporary};
use super::guard::{OverwritesInput, ReadFiles};
use crate::model::parameters::{self, Edit};
use crate::model::yaml_index::YamlIndex;
use crate::model::{LoadError, Model};
use crate::validation::fit::{EvaluationError, FitProblem, FitReport, Target};

/// Why a fitted posture cannot be written, or does not reproduce the fit.
#[derive(Debug, thiserror::Error)]
pub enum FittedPostureError {
    /// The output is a file the fit read (the posture or its URDF).
    #[error(transparent)]
    Overwrites(#[from] OverwritesInput),
    /// The input posture cannot be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The input posture.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The input posture cannot be rewritten (a fitted key is not in its text).
    #[error(transparent)]
    Rewrite(#[from] LoadError),
    /// The output cannot be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The output.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The written posture does not evaluate.
    #[error("{}: the written posture does not evaluate: {source}", path.display())]
    DoesNotEvaluate {
        /// The output.
        path: PathBuf,
        /// Why.
        source: EvaluationError,
    },
    /// The written posture gives another cost.
    #[error("{}: the written posture gives cost {written:e}, the fit {fitted:e}", path.display())]
    NotReproduced {
        /// The output.
        path: PathBuf,
        /// Its cost.
        written: f64,
        /// The fit's.
        fitted: f64,
    },
}

/// The header comment block of a fitted posture: command, targets, parameters, starts, residuals and
/// the achieved features.
pub fn provenance(report: &FitReport, command_line: &str) -> Vec<String> {
    let f = &report.fitted.features;
    let mut h = vec![
        "Fitted by `seatdyn fit` (docs/fit.md). Values marked `fitted by seatdyn fit` below were fitted;".to_string(),
        "everything else is the input posture, unchanged.".to_string(),
        format!("command: {command_line}"),
        "targets (cost = sum of weight * residual^2, residuals relative to the target):".to_string(),
    ];
    for (t, r) in report.targets.iter().zip(&report.fitted.residuals) {
        let r: Vec<String> = r.iter().map(|x| format!("{x:+.4e}")).collect();
        h.push(format!(
            "  {} (weight {}): residuals {}",
            t.label(),
            t.weight,
            r.join(", ")
        ));
    }
    h.push("parameters [lower, upper] (SI): before -> fitted".to_string());
    for ((p, v0), v) in report
        .params
        .iter()
        .zip(&report.initial)
        .zip(&report.values)
    {
        h.push(format!(
            "  {} [{:e}, {:e}]: {v0:e} -> {v:.6e}{}",
            p.label(),
            p.lo,
            p.hi,
            p.at_bound(*v)
        ));
    }
    h.push(format!(
        "starts: {} (seed {}; start 0 = the input's values), Nelder-Mead on log parameters, max {} iterations, tolerance {:e}",
        report.starts.len(),
        report.options.seed,
        report.options.max_iters,
        report.options.tolerance
    ));
    for (i, s) in report.starts.iter().enumerate() {
        h.push(format!(
            "  start {i}: cost {:.6e} after {} evaluations{}",
            s.cost,
            s.evaluations,
            if i == report.best { " (best)" } else { "" }
        ));
    }
    h.push(format!(
        "cost: {:.6e} before, {:.6e} fitted",
        report.initial_cost, report.fitted.cost
    ));
    h.push(format!(
        "achieved (seat:z, 0.5-20 Hz in 0.1 Hz steps): AM peak {:.3} Hz ({:.2} kg), STHT peak {:.3} Hz ({:.3}), 1-DoF f0 {:.3} Hz, zeta {:.4}, |AM(0.5 Hz)| {:.2} kg vs static seat load/g {:.2} kg",
        f.am_peak_hz, f.am_peak_kg, f.stht_peak_hz, f.stht_peak, f.f0_hz, f.zeta, f.am_low_kg, f.am_static_kg
    ));
    h
}

/// The fitted posture's text: the input's text with each fitted value replaced in place (with a trailing
/// comment naming the targets and the old value), the `model:` path rewritten to resolve from `out`'s
/// directory, and the provenance header on top.
pub fn fitted_text(
    model: &Model,
    report: &FitReport,
    command_line: &str,
    out: &Path,
) -> Result<String, FittedPostureError> {
    let path = &model.posture_file;
    let text = std::fs::read_to_string(path).map_err(|source| FittedPostureError::Read {
        path: path.clone(),
        source,
    })?;
    let targets: Vec<String> = report.targets.iter().map(Target::label).collect();
    let targets = targets.join(", ");
    let mut edits: Vec<Edit> = report
        .params
        .iter()
        .zip(&report.values)
        .flat_map(|(p, v)| {
            p.all().map(move |q| Edit {
                key: q.yaml_key(model),
                value: format!("{v:e}"),
                note: String::new(),
            })
        })
        .collect();
    let n = edits.len();
    let original = serde_yaml::from_str::<serde_yaml::Value>(&text)
        .ok()
        .and_then(|v| v.get("model")?.as_str().map(str::to_string))
        .unwrap_or_default();
    if let Some(rel) = model_path_from(out, &model.urdf_file, &original) {
        edits.push(Edit {
            key: "model".into(),
            value: rel,
            note: String::new(),
        });
    }
    if let Some(name) = &report.options.name {
        edits.push(Edit {
            key: "name".into(),
            value: name.clone(),
            note: format!("renamed by seatdyn fit (was {})", model.name),
        });
    }
    // First pass for the old values' text, second with the notes that quote them: one note per line,
    // naming every value fitted on it (`stiffness, damping fitted by ... (was 4.29e4, 721.0)`).
    let (_, old) = parameters::rewrite_posture(path, &text, &edits)?;
    let index = YamlIndex::new(&text);
    let lines: Vec<Option<usize>> = edits
        .iter()
        .map(|e| index.find(&e.key).map(|p| p.0))
        .collect();
    let line = |k: usize| lines[k];
    for k in 0..n {
        if (0..k).any(|j| line(j) == line(k)) {
            continue; // noted with the first value of its line
        }
        let same: Vec<usize> = (k..n).filter(|&j| line(j) == line(k)).collect();
        let fields: Vec<&str> = same
            .iter()
            .map(|&j| edits[j].key.rsplit('.').next().unwrap_or(""))
            .collect();
        let was: Vec<&str> = same.iter().map(|&j| old[j].as_str()).collect();
        edits[k].note = format!(
            "{} fitted by seatdyn fit against {targets} (was {})",
            fields.join(", "),
            was.join(", ")
        );
    }
    let (body, _) = parameters::rewrite_posture(path, &text, &edits)?;
    let mut out_text = String::new();
    for l in provenance(report, command_line) {
        out_text.push_str("# ");
        out_text.push_str(&l);
        out_text.push('\n');
    }
    out_text.push_str("#\n");
    out_text.push_str(&body);
    Ok(out_text)
}

/// The URDF path the fitted posture at `out` must write, when `original` (the input's `model:`) does not
/// resolve to the same file from `out`'s directory: relative to that directory, or absolute when the two
/// share nothing below the root.
fn model_path_from(out: &Path, urdf: &Path, original: &str) -> Option<String> {
    let urdf = std::fs::canonicalize(urdf).ok()?;
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let dir = std::fs::canonicalize(dir).ok()?;
    if std::fs::canonicalize(dir.join(original)).ok().as_ref() == Some(&urdf) {
        return None;
    }
    let common = dir
        .components()
        .zip(urdf.components())
        .take_while(|(a, b)| a == b)
        .count();
    if common <= 1 {
        return Some(quote_path(&urdf.to_string_lossy()));
    }
    let mut rel = PathBuf::new();
    for _ in dir.components().skip(common) {
        rel.push("..");
    }
    for c in urdf.components().skip(common) {
        rel.push(c);
    }
    Some(quote_path(&rel.to_string_lossy()))
}

/// A path as a YAML scalar: double-quoted when plain style would misread it.
fn quote_path(s: &str) -> String {
    if s.contains([':', '#', '\'', '"'])
        || s.starts_with(['-', '*', '&', '!', '[', '{', '?', '|', '>'])
    {
        format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
    } else {
        s.to_string()
    }
}

/// Writes the fitted posture to `out` atomically, after reloading it from the temporary file: it must parse
/// and reproduce the fitted cost (to 1e-9 relative), or nothing is written and an existing `out` is left
/// as it was. Refuses to write over the input posture or its URDF.
pub fn write_fitted(
    problem: &FitProblem,
    report: &FitReport,
    command_line: &str,
    out: &Path,
) -> Result<(), FittedPostureError> {
    ReadFiles::of_model(&problem.model).check(out)?;
    let text = fitted_text(&problem.model, report, command_line, out)?;
    let target = resolve_links(out).map_err(|source| write_error(out, source))?;
    // The temporary file sits beside the destination, so the `model:` path resolves from it as from `out`.
    let tmp = Temporary::new(&target);
    std::fs::write(tmp.path(), &text)
        .and_then(|()| std::fs::File::open(tmp.path())?.sync_all())
        .map_err(|source| write_error(out, source))?;
    let reloaded = FitProblem {
        model: Model::load(tmp.path())?,
        ..problem.clone()
    };
    let again = reloaded
        .evaluate(&reloaded.initial_values())
        .map_err(|source| FittedPostureError::DoesNotEvaluate {
            path: out.to_path_buf(),
            source,
        })?;
    let c = report.fitted.cost;
    if (again.cost - c).abs() > 1e-9 * c.abs().max(1e-12) {
        return Err(FittedPostureError::NotReproduced {
            path: out.to_path_buf(),
            written: again.cost,
            fitted: c,
        });
    }
    tmp.rename_to(&target)
        .map_err(|source| write_error(out, source))
}

fn write_error(out: &Path, source: std::io::Error) -> FittedPostureError {
    FittedPostureError::Write {
        path: out.to_path_buf(),
        source,
    }
}
