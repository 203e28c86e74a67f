//! The fitted posture file: the input posture's text with each fitted value replaced in place and marked,
//! the `model:` path rewritten to resolve from the output's folder, and the fit's provenance on top; written
//! atomically and reloaded to check that it reproduces the fit.

use std::path::{Path, PathBuf};

use super::atomic::{resolve_links, write_atomic, Temporary};
use super::guard::{OverwritesInput, ReadFiles};
use super::table::CsvOut;
use crate::model::parameters::{self, Edit, Parameter};
use crate::model::yaml_index::YamlIndex;
use crate::model::{LoadError, Model};
use crate::validation::fit::{
    held_out_is_fitted, EvaluationError, FitProblem, FitReport, JointProblem, JointReport,
    JointTermKind, StartResult, Target, Term, TermValue,
};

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
    /// A written posture of a joint fit does not evaluate.
    #[error("{}: the written postures do not evaluate: {message}", path.display())]
    JointDoesNotEvaluate {
        /// The first output.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The fitted posture is statically unstable: its FRFs, which the fit matched, describe nothing.
    #[error("{}: not written: {source}", path.display())]
    Unstable {
        /// The output.
        path: PathBuf,
        /// The growing motion.
        source: crate::analysis::linear::stability::Unstable,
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
    let search = Search {
        seed: report.options.seed,
        max_iters: report.options.max_iters,
        tolerance: report.options.tolerance,
        start0: "the input's values",
    };
    h.extend(search.lines(&report.starts, report.best));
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

/// How the starts searched, for a provenance header.
struct Search {
    seed: u64,
    max_iters: u64,
    tolerance: f64,
    /// What start 0 is.
    start0: &'static str,
}

impl Search {
    /// The settings, then one indented line per start.
    fn lines(&self, starts: &[StartResult], best: usize) -> Vec<String> {
        let mut h = vec![format!(
            "starts: {} (seed {}; start 0 = {}), Nelder-Mead on log parameters, max {} iterations, tolerance {:e}",
            starts.len(),
            self.seed,
            self.start0,
            self.max_iters,
            self.tolerance
        )];
        h.extend(start_lines(starts, best).iter().map(|l| format!("  {l}")));
        h
    }
}

/// One line per start: `start K: cost C after N evaluations`, the best one marked `(best)`.
pub fn start_lines(starts: &[StartResult], best: usize) -> Vec<String> {
    starts
        .iter()
        .enumerate()
        .map(|(i, s)| {
            format!(
                "start {i}: cost {:.6e} after {} evaluations{}",
                s.cost,
                s.evaluations,
                if i == best { " (best)" } else { "" }
            )
        })
        .collect()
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
    let targets: Vec<String> = report.targets.iter().map(Target::label).collect();
    let values: Vec<(&Parameter, f64)> = report
        .params
        .iter()
        .zip(&report.values)
        .flat_map(|(p, v)| p.all().map(move |q| (q, *v)))
        .collect();
    let rewrite = Rewrite {
        values: &values,
        against: &targets.join(", "),
        name: report.options.name.as_deref(),
    };
    rewritten_posture(model, &rewrite, &provenance(report, command_line), out)
}

/// What to write into a posture: the fitted values, what they were fitted against (for each value's
/// note) and a new `name:`.
struct Rewrite<'a> {
    values: &'a [(&'a Parameter, f64)],
    against: &'a str,
    name: Option<&'a str>,
}

/// The posture's text with the values of `rewrite` replaced in place and noted, `model:` rewritten for
/// `out`'s directory, and `header` on top as comments.
fn rewritten_posture(
    model: &Model,
    rewrite: &Rewrite,
    header: &[String],
    out: &Path,
) -> Result<String, FittedPostureError> {
    let path = &model.posture_file;
    let text = std::fs::read_to_string(path).map_err(|source| FittedPostureError::Read {
        path: path.clone(),
        source,
    })?;
    let targets = rewrite.against;
    let mut edits: Vec<Edit> = rewrite
        .values
        .iter()
        .map(|(q, v)| Edit {
            key: q.yaml_key(model),
            value: format!("{v:e}"),
            note: String::new(),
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
    if let Some(name) = rewrite.name {
        edits.push(Edit {
            key: "name".into(),
            value: name.to_string(),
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
    for l in header {
        out_text.push_str("# ");
        out_text.push_str(l);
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
    check_fitted_stability(&reloaded.model, out)?;
    tmp.rename_to(&target)
        .map_err(|source| write_error(out, source))
}

/// Refuses a fitted posture that is statically unstable (a fit can drive a stiffness to its lower bound
/// and the trunk over): a model without an equilibrium is left to the evaluation, which reports it.
fn check_fitted_stability(model: &Model, out: &Path) -> Result<(), FittedPostureError> {
    let Ok(sys) = crate::mechanics::System::new(model.clone()) else {
        return Ok(());
    };
    crate::analysis::linear::stability::check_stability(
        &sys.model,
        &crate::analysis::linearise(&sys),
    )
    .map_err(|source| FittedPostureError::Unstable {
        path: out.to_path_buf(),
        source,
    })
}

fn write_error(out: &Path, source: std::io::Error) -> FittedPostureError {
    FittedPostureError::Write {
        path: out.to_path_buf(),
        source,
    }
}

/// Where the joint fit writes posture `p`: `<output dir>/<file stem><suffix>.yaml`.
pub fn joint_output_path(problem: &JointProblem, p: usize) -> PathBuf {
    let m = &problem.models[p];
    let stem = m
        .posture_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| m.name.clone());
    let suffix = problem.spec.output.suffix.as_deref().unwrap_or("");
    problem.spec.output.dir.join(format!("{stem}{suffix}.yaml"))
}

fn term_line(t: &Term, names: &[&str], before: &TermValue, after: &TermValue) -> String {
    let range = match &t.kind {
        JointTermKind::Dataset { range: Some(w), .. } => format!(", range {w}"),
        _ => String::new(),
    };
    let values = if before.relative_rms.is_nan() {
        format!(
            "residuals {} -> {}",
            before.residual_text(4),
            after.residual_text(4)
        )
    } else {
        let within = TermValue::within_change(before, after)
            .map(|w| format!(", within range {w}"))
            .unwrap_or_default();
        format!(
            "relative rms {:.4} -> {:.4}{within} ({} points)",
            before.relative_rms, after.relative_rms, after.points
        )
    };
    format!(
        "{} [posture {}] (weight {}{range}): {values}",
        t.label(),
        names[t.posture],
        t.weight
    )
}

/// The header of joint-fitted posture `p`: the spec, the postures fitted together, the terms that shaped
/// its values (as `dataset:PATH`, so that `seatdyn validate` marks those comparisons `fitted`), its
/// held-out terms (never written as `dataset:`), its parameters with bounds and sources, the starts.
pub fn joint_provenance(
    problem: &JointProblem,
    report: &JointReport,
    p: usize,
    command_line: &str,
) -> Vec<String> {
    let names = problem.posture_names();
    let coupled = problem.coupled_postures(p);
    let mut h = vec![
        "Fitted jointly by `seatdyn fit --spec` (docs/fit.md, \"Joint fits\"). Values marked `fitted by seatdyn fit`".to_string(),
        "below were fitted; everything else is the input posture, unchanged.".to_string(),
        format!("spec: {}", problem.spec.file.display()),
        format!("command: {command_line}"),
        format!(
            "postures fitted together: {} (this one: {})",
            names.join(", "),
            names[p]
        ),
        "fitted terms that shaped this posture's values (its own, and those of postures sharing a parameter".to_string(),
        "with it; cost = sum of weight * r^2, r the relative rms of |H|, mass-scaled where the sidecar states".to_string(),
        "body_mass_kg; before -> after):".to_string(),
    ];
    for (k, t) in problem.terms.iter().enumerate() {
        if coupled.contains(&t.posture) {
            h.push(format!(
                "  {}",
                term_line(t, &names, &report.before.terms[k], &report.after.terms[k])
            ));
        }
    }
    let held: Vec<usize> = (0..problem.held_out.len())
        .filter(|&k| problem.held_out[k].posture == p)
        .collect();
    if !held.is_empty() {
        h.push("held out (validation only, never in the cost; before -> after):".to_string());
        for k in held {
            let t = &problem.held_out[k];
            // Not as `dataset:PATH`: validate would read that as fitted.
            let line = term_line(
                t,
                &names,
                &report.before.held_out[k],
                &report.after.held_out[k],
            );
            let note = if held_out_is_fitted(problem, t) {
                " NOT INDEPENDENT: the dataset is also fitted above"
            } else {
                ""
            };
            h.push(format!(
                "  held out: {}{note}",
                line.trim_start_matches("dataset:")
            ));
        }
    }
    h.push(
        "parameters of this posture [lower, upper] (SI; bound source): before -> fitted"
            .to_string(),
    );
    for (j, jp) in problem.params.iter().enumerate() {
        if !jp.applies.iter().any(|(i, _)| *i == p) {
            continue;
        }
        let with: Vec<&str> = jp.applies.iter().map(|(i, _)| names[*i]).collect();
        let mut scope = match &jp.spec.posture {
            Some(_) => "specific to this posture".to_string(),
            None => format!("shared by {}", with.join(", ")),
        };
        let (v0, v) = (report.initial[j], report.values[j]);
        if let Some(sc) = jp.spec.scale.as_ref().filter(|_| jp.scaled.contains(&p)) {
            let here = v * sc.factor;
            scope.push_str(&format!(
                "; here x{} = {here:.6e} ({})",
                sc.factor, sc.source
            ));
        }
        h.push(format!(
            "  {} [{:e}, {:e}] ({}; {scope}): {v0:e} -> {v:.6e}{}",
            jp.label(),
            jp.spec.lo,
            jp.spec.hi,
            jp.spec.source,
            jp.at_bound(v)
        ));
    }
    let search = Search {
        seed: problem.spec.seed,
        max_iters: problem.spec.max_iters,
        tolerance: report.tolerance,
        start0: "the postures' values",
    };
    h.extend(search.lines(&report.starts, report.best));
    h.push(format!(
        "cost (all postures): {:.6e} before, {:.6e} fitted",
        report.before.cost, report.after.cost
    ));
    h
}

/// Writes every joint-fitted posture into the spec's output folder, atomically and all or none: each is
/// written to a temporary file beside its destination, the set is reloaded and must reproduce the fitted
/// cost (to 1e-9 relative), and only then are they renamed into place. Refuses to write over any file
/// the fit read. Returns the paths written.
pub fn write_joint_fitted(
    problem: &JointProblem,
    report: &JointReport,
    command_line: &str,
) -> Result<Vec<PathBuf>, FittedPostureError> {
    let read = joint_read_files(problem);
    let outs: Vec<PathBuf> = (0..problem.models.len())
        .map(|p| joint_output_path(problem, p))
        .collect();
    for out in &outs {
        read.check(out)?;
    }
    let mut temporaries = Vec::new();
    let mut reloaded = Vec::new();
    let spec_name = problem.spec.file.display().to_string();
    let against = format!("the terms of {spec_name} (header)");
    for (p, out) in outs.iter().enumerate() {
        let model = &problem.models[p];
        let values: Vec<(&Parameter, f64)> = problem
            .params
            .iter()
            .zip(&report.values)
            .flat_map(|(jp, v)| {
                jp.applies
                    .iter()
                    .filter(|(i, _)| *i == p)
                    .flat_map(move |(_, qs)| qs.iter().map(move |q| (q, *v * jp.factor(p))))
            })
            .collect();
        let name = problem
            .spec
            .output
            .suffix
            .as_ref()
            .map(|s| format!("{}{s}", model.name));
        let rewrite = Rewrite {
            values: &values,
            against: &against,
            name: name.as_deref(),
        };
        let header = joint_provenance(problem, report, p, command_line);
        let text = rewritten_posture(model, &rewrite, &header, out)?;
        let target = resolve_links(out).map_err(|source| write_error(out, source))?;
        let tmp = Temporary::new(&target);
        std::fs::write(tmp.path(), &text)
            .and_then(|()| std::fs::File::open(tmp.path())?.sync_all())
            .map_err(|source| write_error(out, source))?;
        reloaded.push(Model::load(tmp.path())?);
        temporaries.push((tmp, target));
    }
    let again = problem.with_models(reloaded);
    let first = outs.first().cloned().unwrap_or_default();
    let cost = again
        .evaluate(&again.initial_values())
        .map_err(|e| FittedPostureError::JointDoesNotEvaluate {
            path: first.clone(),
            message: e.to_string(),
        })?
        .cost;
    let c = report.after.cost;
    if (cost - c).abs() > 1e-9 * c.abs().max(1e-12) {
        return Err(FittedPostureError::NotReproduced {
            path: first,
            written: cost,
            fitted: c,
        });
    }
    for ((tmp, target), out) in temporaries.into_iter().zip(&outs) {
        tmp.rename_to(&target)
            .map_err(|source| write_error(out, source))?;
    }
    Ok(outs)
}

/// Every file the joint fit read: the spec, the postures and their URDFs, the datasets.
pub fn joint_read_files(problem: &JointProblem) -> ReadFiles {
    let mut read = ReadFiles::new();
    read.add_as(&problem.spec.file, "the fit spec");
    for m in &problem.models {
        read.extend(&ReadFiles::of_model(m));
    }
    for t in problem.terms.iter().chain(&problem.held_out) {
        if let Some(d) = t.dataset() {
            read.add_as(&d.path, "a dataset");
            read.add_as(&d.path.with_extension("yaml"), "a dataset sidecar");
        }
    }
    read
}

/// One parameter in the joint fit's report.
#[derive(Debug, serde::Serialize)]
struct ParamRow<'a> {
    paths: &'a [String],
    postures: Vec<&'a str>,
    specific_to: Option<&'a str>,
    lower: f64,
    upper: f64,
    bound_source: &'a str,
    start: f64,
    fitted: f64,
    at_bound: &'static str,
    /// `x1.4 in a;b` for a scaled shared parameter, empty otherwise.
    scale: String,
}

/// One term in the joint fit's report.
#[derive(Debug, serde::Serialize)]
struct TermRow<'a> {
    role: &'static str,
    posture: &'a str,
    term: String,
    weight: f64,
    range_weight: Option<f64>,
    before: &'a TermValue,
    after: &'a TermValue,
}

fn term_rows<'a>(problem: &'a JointProblem, report: &'a JointReport) -> Vec<TermRow<'a>> {
    let names = problem.posture_names();
    let row = |role, t: &'a Term, before, after| TermRow {
        role,
        posture: names[t.posture],
        term: t.label(),
        weight: t.weight,
        range_weight: match &t.kind {
            JointTermKind::Dataset { range, .. } => *range,
            JointTermKind::Target(_) => None,
        },
        before,
        after,
    };
    let fitted = problem
        .terms
        .iter()
        .enumerate()
        .map(|(k, t)| row("fitted", t, &report.before.terms[k], &report.after.terms[k]));
    let held = problem.held_out.iter().enumerate().map(|(k, t)| {
        row(
            "held_out",
            t,
            &report.before.held_out[k],
            &report.after.held_out[k],
        )
    });
    fitted.chain(held).collect()
}

fn param_rows<'a>(problem: &'a JointProblem, report: &JointReport) -> Vec<ParamRow<'a>> {
    let names = problem.posture_names();
    problem
        .params
        .iter()
        .enumerate()
        .map(|(j, p)| ParamRow {
            paths: &p.spec.paths,
            postures: p.applies.iter().map(|(i, _)| names[*i]).collect(),
            specific_to: p.spec.posture.as_deref(),
            lower: p.spec.lo,
            upper: p.spec.hi,
            bound_source: &p.spec.source,
            start: report.initial[j],
            fitted: report.values[j],
            at_bound: p.at_bound(report.values[j]).trim().trim_matches(['(', ')']),
            scale: p.spec.scale.as_ref().map_or(String::new(), |sc| {
                let on: Vec<&str> = p.scaled.iter().map(|i| names[*i]).collect();
                format!("x{} in {}", sc.factor, on.join(";"))
            }),
        })
        .collect()
}

/// A table written to text through the csv crate.
fn csv_text(header: &str, rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut text = Vec::new();
    let header: Vec<&str> = header.split(',').collect();
    let written = CsvOut::new(&mut text, &header).and_then(|mut out| {
        rows.into_iter().try_for_each(|r| out.record(r))?;
        out.finish()
    });
    // Writing to memory cannot fail.
    debug_assert!(written.is_ok());
    String::from_utf8(text).unwrap_or_default()
}

/// fit-parameters.csv: each fitted parameter, its bounds with their source, start, result, bound hit.
fn parameters_csv(params: &[ParamRow]) -> String {
    let header = "paths,postures,specific_to,lower,upper,bound_source,start,fitted,at_bound,scale";
    csv_text(
        header,
        params.iter().map(|p| {
            vec![
                p.paths.join(";"),
                p.postures.join(";"),
                p.specific_to.unwrap_or("").to_string(),
                format!("{:e}", p.lower),
                format!("{:e}", p.upper),
                p.bound_source.to_string(),
                format!("{:e}", p.start),
                format!("{:e}", p.fitted),
                p.at_bound.to_string(),
                p.scale.clone(),
            ]
        }),
    )
}

/// fit-terms.csv: each term of the cost before and after the fit.
fn terms_csv(terms: &[TermRow]) -> String {
    let header = "role,posture,term,weight,range_weight,relative_rms_before,relative_rms_after,within_range_before,within_range_after,cost_before,cost_after";
    let rel = |v: &TermValue| {
        if v.relative_rms.is_nan() {
            String::new()
        } else {
            format!("{:e}", v.relative_rms)
        }
    };
    csv_text(
        header,
        terms.iter().map(|t| {
            vec![
                t.role.to_string(),
                t.posture.to_string(),
                t.term.to_string(),
                t.weight.to_string(),
                opt(t.range_weight),
                rel(t.before),
                rel(t.after),
                opt(t.before.within_range),
                opt(t.after.within_range),
                format!("{:e}", t.before.cost),
                format!("{:e}", t.after.cost),
            ]
        }),
    )
}

fn opt(v: Option<f64>) -> String {
    v.map(|v| format!("{v:e}")).unwrap_or_default()
}

/// Writes the joint fit's report beside the fitted postures, atomically: `fit-report.json` (everything),
/// `fit-parameters.csv` and `fit-terms.csv`. Returns the three paths.
pub fn write_joint_report(
    problem: &JointProblem,
    report: &JointReport,
    outputs: &[PathBuf],
    command_line: &str,
) -> Result<Vec<PathBuf>, FittedPostureError> {
    let dir = &problem.spec.output.dir;
    let params = param_rows(problem, report);
    let terms = term_rows(problem, report);
    let json = serde_json::json!({
        "spec": problem.spec.file,
        "command": command_line,
        "postures": problem.posture_names(),
        "outputs": outputs,
        "parameters": params,
        "terms": terms,
        "starts": report.starts,
        "best": report.best,
        "cost_before": report.before.cost,
        "cost_after": report.after.cost,
        "evaluations": report.evaluations,
        "seconds": report.seconds,
        "seed": problem.spec.seed,
        "max_iters": problem.spec.max_iters,
    });
    let files = [
        (
            "fit-report.json",
            serde_json::to_string_pretty(&json).unwrap_or_default() + "\n",
        ),
        ("fit-parameters.csv", parameters_csv(&params)),
        ("fit-terms.csv", terms_csv(&terms)),
    ];
    let mut written = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        write_atomic(&path, |w| w.write_all(text.as_bytes()))
            .map_err(|source| write_error(&path, source))?;
        written.push(path);
    }
    Ok(written)
}
