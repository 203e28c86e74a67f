//! `seatdyn fit`: fit spring parameters of a posture to biodynamic targets; write a new posture.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use seatdyn::model::Model;
use seatdyn::output::fitted_posture::{
    joint_output_path, joint_read_files, start_lines, write_fitted, write_joint_fitted,
    write_joint_report,
};
use seatdyn::output::guard::ReadFiles;
use seatdyn::validation::fit::{
    fit, fit_joint, held_out_is_fitted, parse_param, total_iterations, FitOptions, FitProblem,
    FitReport, FitSpec, JointProblem, JointReport, Target, TargetKind, Term, TermValue,
};

/// Fit stiffness and damping values of a posture to targets, and write the fitted posture to a new file.
///
/// Parameters (`--param PATH=LO:HI`, SI units, fitted on a log scale): `joints.<joint>.stiffness`,
/// `joints.<joint>.damping`, `couplings.<coupling>.<normal|shear>.<stiffness|damping>`;
/// `--param A,B=LO:HI` fits one value for both.
/// Targets (`--target NAME[=VALUE][@WEIGHT]`): `am_normalised_1dof[=F0:ZETA]` (the 1-DoF fit of the
/// apparent mass normalised at 0.5 Hz, Fairley & Griffin 1989: 5.0:0.475), `am_peak_hz=F`,
/// `stht_peak_hz=F`, `am_static`, `dataset:PATH.csv`. The cost is the weighted sum of squared relative
/// residuals; Nelder–Mead runs from `--starts` points (the posture's values, then seeded random ones).
/// The output keeps every line and comment of the input, marks each fitted value, and starts with the
/// fit's provenance; it is reloaded to check it reproduces the fit. See docs/fit.md.
///
/// Joint fit of one body in several postures: `seatdyn fit --spec models/fits/occupant-joint.yaml
/// --output-dir target/fits/occupant`. The spec (YAML, paths relative to it) lists the postures, the
/// `shared:` parameters (set in every posture that has them) and the `specific:` ones (`posture: NAME`),
/// each with `bounds: [LO, HI]` and the bounds' `source`; the `terms:` of the cost
/// (`{posture: NAME, dataset: curve.csv, weight: 1, range: 0.5}` or `{posture: NAME, target: am_static}`)
/// and the `held_out:` ones (reported before -> after, never in the cost); `starts`, `seed`,
/// `max_iters` and `output: {dir: ..., suffix: -fitted}`. Every fitted posture is written with its
/// provenance, with fit-report.json, fit-parameters.csv and fit-terms.csv beside them. See docs/fit.md,
/// "Joint fits".
#[derive(clap::Args, Debug)]
pub struct FitArgs {
    /// The posture to fit (YAML); it is never overwritten. Not with --spec.
    #[arg(required_unless_present = "spec", conflicts_with = "spec")]
    pub posture: Option<PathBuf>,
    /// A joint fit specification (YAML): several postures, shared and posture-specific parameters,
    /// fitted and held-out terms, e.g. `seatdyn fit --spec models/fits/occupant-joint.yaml --output-dir
    /// target/fits/occupant-joint` (docs/fit.md, "Joint fits").
    ///
    /// The spec, paths relative to it:
    ///   postures: [../../postures/normal-no-backrest.yaml, ../../postures/normal-backrest-vertical.yaml]
    ///   shared:      # set in every posture that has the path; a list of paths is tied to one value
    ///     - {path: couplings.ischial.normal.stiffness, bounds: [2e4, 1.5e5], source: "where the bounds come from"}
    ///   specific:    # one posture's own
    ///     - {posture: normal-backrest-vertical, path: couplings.lumbar_back.normal.stiffness, bounds: [2e3, 1e5], source: "ASSUMED ..."}
    ///   terms:       # the cost: weight x (relative rms of |H| over the data in 0.5-20 Hz)^2 [+ range x (outside lower/upper)^2]
    ///     - {posture: normal-no-backrest, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-nvf-am.csv, weight: 1}
    ///     - {posture: normal-backrest-vertical, target: am_static}
    ///   held_out:    # reported before -> after, never in the cost
    ///     - {posture: normal-no-backrest, target: stht_peak_hz=5.0}
    ///   starts: 4
    ///   seed: 1
    ///   max_iters: 1000
    ///   output: {dir: ../../target/fits/my-fit}   # suffix: -joint renames files and `name:`
    ///
    /// Writes every posture with its provenance, and fit-report.json, fit-parameters.csv, fit-terms.csv.
    #[arg(long, verbatim_doc_comment, conflicts_with_all = ["targets", "params", "output", "name", "starts", "seed", "max_iters"])]
    pub spec: Option<PathBuf>,
    /// With --spec: the folder for the fitted postures and the report, instead of the spec's
    /// `output.dir` (created if missing).
    #[arg(long, requires = "spec")]
    pub output_dir: Option<PathBuf>,
    /// A target, repeatable: `am_normalised_1dof`, `am_peak_hz=5.0`, `stht_peak_hz=5.0@2`, `am_static`,
    /// `dataset:curves/x.csv`.
    #[arg(long = "target", required_unless_present = "spec")]
    pub targets: Vec<String>,
    /// A parameter and its bounds, repeatable: `couplings.ischial.normal.stiffness=1e4:2e5`; tie
    /// others to it with commas: `couplings.ischial.normal.stiffness,couplings.thigh.normal.stiffness=1e4:2e5`.
    #[arg(long = "param", required_unless_present = "spec")]
    pub params: Vec<String>,
    /// The fitted posture (a new file; relative `model:` paths are rewritten for its directory).
    #[arg(short, long, required_unless_present = "spec")]
    pub output: Option<PathBuf>,
    /// Number of starts (the first is the posture's own values).
    #[arg(long, default_value_t = 4)]
    pub starts: usize,
    /// Seed of the random starts (the same seed gives the same fit).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Nelder–Mead iterations per start.
    #[arg(long, default_value_t = 400)]
    pub max_iters: u64,
    /// A new `name:` for the fitted posture (default: the input's), e.g. `normal-no-backrest-fitted`, so
    /// that `seatdyn validate` can run it beside the original (it refuses two postures of one name).
    #[arg(long)]
    pub name: Option<String>,
}

/// Runs `seatdyn fit`.
pub fn run(args: &FitArgs) -> anyhow::Result<()> {
    if let Some(spec) = &args.spec {
        return run_joint(spec, args.output_dir.as_deref());
    }
    let (Some(posture), Some(output)) = (&args.posture, &args.output) else {
        anyhow::bail!("seatdyn fit needs a posture and -o, or --spec FILE.yaml");
    };
    let model = Model::load(posture)?;
    let params = args
        .params
        .iter()
        .map(|p| parse_param(&model, p))
        .collect::<Result<Vec<_>, _>>()?;
    let targets = args
        .targets
        .iter()
        .map(|t| Target::parse(t))
        .collect::<Result<Vec<_>, _>>()?;
    let max = seatdyn::validation::fit::MAX_STARTS;
    anyhow::ensure!(
        (1..=max).contains(&args.starts),
        "--starts {}: 1 to {max} (each start is a whole Nelder–Mead search)",
        args.starts
    );
    let mut read = ReadFiles::of_model(&model);
    for t in &targets {
        if let TargetKind::Dataset(d) = &t.kind {
            read.add_as(&d.path, "a dataset");
            read.add_as(&d.path.with_extension("yaml"), "a dataset's sidecar");
        }
    }
    // Refused before minutes of fitting, not after.
    super::refuse_inputs(&read, [output.as_path()])?;
    seatdyn::output::atomic::ensure_replaceable(output).map_err(|e| anyhow::anyhow!("-o: {e}"))?;
    let dir = match output.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => std::path::Path::new("."),
    };
    anyhow::ensure!(
        dir.is_dir(),
        "-o {}: the directory {} does not exist\n  hint: create it first (the fit is written there when it ends)",
        output.display(),
        dir.display()
    );
    // A fit matches the linear model's FRF, which an unstable posture does not have.
    if let Ok(sys) = seatdyn::mechanics::System::new(model.clone()) {
        seatdyn::analysis::linear::stability::check_stability(
            &sys.model,
            &seatdyn::analysis::linearise(&sys),
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", posture.display()))?;
    }
    let problem = FitProblem::new(model, params, targets)?;
    let options = FitOptions {
        starts: args.starts,
        seed: args.seed,
        max_iters: args.max_iters,
        name: args.name.clone(),
        ..FitOptions::default()
    };
    let bar = super::count_bar(args.starts as u64, "fitting starts");
    let report = fit(&problem, options, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let command = command_line();
    write_fitted(&problem, &report, &command, output)?;
    print_summary(&report)?;
    eprintln!(
        "fitted posture written to {} (reloaded: reproduces cost {:.6e})",
        output.display(),
        report.fitted.cost
    );
    Ok(())
}

fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if a.contains([' ', '\'', '"']) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn print_summary(r: &FitReport) -> anyhow::Result<()> {
    say!(
        "{:<44} {:>12} {:>12}  bounds",
        "parameter",
        "before",
        "fitted"
    )?;
    for ((p, v0), v) in r.params.iter().zip(&r.initial).zip(&r.values) {
        say!(
            "{:<44} {:>12.5e} {:>12.5e}  [{:e}, {:e}]{}",
            p.label(),
            v0,
            v,
            p.lo,
            p.hi,
            p.at_bound(*v)
        )?;
    }
    say!("\n{:<36} {:>8}  residuals", "target", "weight")?;
    for (t, res) in r.targets.iter().zip(&r.fitted.residuals) {
        let res: Vec<String> = res.iter().map(|x| format!("{x:+.3e}")).collect();
        say!("{:<36} {:>8}  {}", t.label(), t.weight, res.join(", "))?;
    }
    for l in start_lines(&r.starts, r.best) {
        say!("{l}")?;
    }
    let f = &r.fitted.features;
    say!(
        "\ncost {:.6e} -> {:.6e}; AM peak {:.3} Hz, STHT peak {:.3} Hz, 1-DoF f0 {:.3} Hz zeta {:.4}",
        r.initial_cost, r.fitted.cost, f.am_peak_hz, f.stht_peak_hz, f.f0_hz, f.zeta
    )?;
    say!(
        "{} evaluations in {:.2} s ({:.0} per second)",
        r.evaluations,
        r.seconds,
        r.evaluations as f64 / r.seconds.max(1e-9)
    )?;
    Ok(())
}

/// Runs `seatdyn fit --spec FILE.yaml`: the joint fit, its summary, the fitted postures and the report.
fn run_joint(spec: &Path, output_dir: Option<&Path>) -> anyhow::Result<()> {
    let mut spec = FitSpec::load(spec)?;
    if let Some(dir) = output_dir {
        spec.output.dir = dir.to_path_buf();
    }
    let problem = JointProblem::from_spec(spec)?;
    let read = joint_read_files(&problem);
    let outs: Vec<PathBuf> = (0..problem.models.len())
        .map(|p| joint_output_path(&problem, p))
        .collect();
    // Refused before minutes of fitting, not after: the postures and the report files beside them.
    let reports: Vec<PathBuf> = ["fit-report.json", "fit-parameters.csv", "fit-terms.csv"]
        .iter()
        .map(|n| problem.spec.output.dir.join(n))
        .collect();
    super::refuse_inputs(&read, outs.iter().chain(&reports).map(PathBuf::as_path))?;
    for m in &problem.models {
        if let Ok(sys) = seatdyn::mechanics::System::new(m.clone()) {
            seatdyn::analysis::linear::stability::check_stability(
                &sys.model,
                &seatdyn::analysis::linearise(&sys),
            )
            .map_err(|e| anyhow::anyhow!("{}: {e}", m.posture_file.display()))?;
        }
    }
    let dir = &problem.spec.output.dir;
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("cannot create the output folder {}: {e}", dir.display()))?;
    print_applies(&problem)?;
    let bar = super::count_bar(total_iterations(&problem), "fitting (iterations)");
    let tick = bar.clone();
    let report = fit_joint(&problem, Some(Arc::new(move |n| tick.inc(n))))?;
    bar.finish_and_clear();
    let command = command_line();
    let written = write_joint_fitted(&problem, &report, &command)?;
    let reports = write_joint_report(&problem, &report, &written, &command)?;
    print_joint_summary(&problem, &report)?;
    for p in written.iter().chain(&reports) {
        eprintln!("written: {}", p.display());
    }
    Ok(())
}

/// Which postures each parameter applies to (a shared one: every posture that has it).
fn print_applies(problem: &JointProblem) -> anyhow::Result<()> {
    let names = problem.posture_names();
    for p in &problem.params {
        let to: Vec<&str> = p.applies.iter().map(|(i, _)| names[*i]).collect();
        let kind = if p.spec.posture.is_some() {
            "specific"
        } else {
            "shared"
        };
        let scale = p.spec.scale.as_ref().map_or(String::new(), |sc| {
            let on: Vec<&str> = p.scaled.iter().map(|i| names[*i]).collect();
            format!(" (x{} in {})", sc.factor, on.join(", "))
        });
        say!("{kind} {} -> {}{scale}", p.label(), to.join(", "))?;
    }
    Ok(())
}

fn print_joint_summary(problem: &JointProblem, r: &JointReport) -> anyhow::Result<()> {
    say!(
        "\n{:<44} {:>11} {:>11}  {:<22} {:<10} source",
        "parameter",
        "start",
        "fitted",
        "bounds",
        "at bound"
    )?;
    for (j, p) in problem.params.iter().enumerate() {
        let flag = p.at_bound(r.values[j]).trim().trim_matches(['(', ')']);
        let flag = flag.strip_prefix("at the ").unwrap_or(flag);
        say!(
            "{:<44} {:>11.4e} {:>11.4e}  {:<22} {:<10} {}",
            p.label(),
            r.initial[j],
            r.values[j],
            format!("[{:.3e}, {:.3e}]", p.spec.lo, p.spec.hi),
            if flag.is_empty() { "-" } else { flag },
            p.spec.source
        )?;
    }
    let names = problem.posture_names();
    say!(
        "\n{:<9} {:<26} {:<48} {:>17}  within range",
        "role",
        "posture",
        "term",
        "rel. rms"
    )?;
    let line = |role: &str, t: &Term, b: &TermValue, a: &TermValue| {
        let label = t.label();
        let label = label.rsplit('/').next().unwrap_or(&label).to_string();
        let rms = if b.relative_rms.is_nan() {
            format!("{} -> {}", b.residual_text(2), a.residual_text(2))
        } else {
            format!("{:.4} -> {:.4}", b.relative_rms, a.relative_rms)
        };
        let within = TermValue::within_change(b, a).unwrap_or_else(|| "-".into());
        say!(
            "{role:<9} {:<26} {label:<48} {rms:>17}  {within}",
            names[t.posture]
        )
    };
    for (k, t) in problem.terms.iter().enumerate() {
        line("fitted", t, &r.before.terms[k], &r.after.terms[k])?;
    }
    for (k, t) in problem.held_out.iter().enumerate() {
        let role = if held_out_is_fitted(problem, t) {
            "held out*"
        } else {
            "held out"
        };
        line(role, t, &r.before.held_out[k], &r.after.held_out[k])?;
    }
    if problem
        .held_out
        .iter()
        .any(|t| held_out_is_fitted(problem, t))
    {
        say!("* not independent: the dataset is also fitted in this posture or one sharing a parameter with it")?;
    }
    for l in start_lines(&r.starts, r.best) {
        say!("{l}")?;
    }
    say!(
        "\ncost {:.6e} -> {:.6e}; {} evaluations in {:.2} s ({:.0} per second)",
        r.before.cost,
        r.after.cost,
        r.evaluations,
        r.seconds,
        r.evaluations as f64 / r.seconds.max(1e-9)
    )?;
    Ok(())
}
