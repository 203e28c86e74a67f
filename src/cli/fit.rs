//! `seatdyn fit`: fit spring parameters of a posture to biodynamic targets; write a new posture.

use std::path::PathBuf;

use seatdyn::model::Model;
use seatdyn::output::fitted_posture::write_fitted;
use seatdyn::output::guard::ReadFiles;
use seatdyn::validation::fit::{
    fit, parse_param, FitOptions, FitProblem, FitReport, Target, TargetKind,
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
#[derive(clap::Args, Debug)]
pub struct FitArgs {
    /// The posture to fit (YAML); it is never overwritten.
    pub posture: PathBuf,
    /// A target, repeatable: `am_normalised_1dof`, `am_peak_hz=5.0`, `stht_peak_hz=5.0@2`, `am_static`,
    /// `dataset:curves/x.csv`.
    #[arg(long = "target", required = true)]
    pub targets: Vec<String>,
    /// A parameter and its bounds, repeatable: `couplings.ischial.normal.stiffness=1e4:2e5`; tie
    /// others to it with commas: `couplings.ischial.normal.stiffness,couplings.thigh.normal.stiffness=1e4:2e5`.
    #[arg(long = "param", required = true)]
    pub params: Vec<String>,
    /// The fitted posture (a new file; relative `model:` paths are rewritten for its directory).
    #[arg(short, long)]
    pub output: PathBuf,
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
    let model = Model::load(&args.posture)?;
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
    anyhow::ensure!(args.starts >= 1, "--starts must be at least 1");
    let mut read = ReadFiles::of_model(&model);
    for t in &targets {
        if let TargetKind::Dataset(d) = &t.kind {
            read.add_as(&d.path, "a dataset");
        }
    }
    // Refused before minutes of fitting, not after.
    super::refuse_inputs(&read, [args.output.as_path()])?;
    let dir = match args.output.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => std::path::Path::new("."),
    };
    anyhow::ensure!(
        dir.is_dir(),
        "-o {}: the directory {} does not exist\n  hint: create it first (the fit is written there when it ends)",
        args.output.display(),
        dir.display()
    );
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
    write_fitted(&problem, &report, &command, &args.output)?;
    print_summary(&report)?;
    eprintln!(
        "fitted posture written to {} (reloaded: reproduces cost {:.6e})",
        args.output.display(),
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
    for (i, s) in r.starts.iter().enumerate() {
        say!(
            "start {i}: cost {:.6e} ({} evaluations){}",
            s.cost,
            s.evaluations,
            if i == r.best { "  best" } else { "" }
        )?;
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
