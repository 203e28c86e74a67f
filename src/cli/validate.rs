//! `seatdyn validate`: every validation check on every posture, headless.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use seatdyn::output::report::write_report;
use seatdyn::validation::checks::{all_passed, status, CheckResult};
use seatdyn::validation::datasets::{load_datasets, Dataset};
use seatdyn::validation::run::{validate_postures, Stage, Validation};

/// Checks the postures' linear models against the biodynamic targets (data/biodynamics/targets.yaml)
/// and against curve datasets.
///
/// Prints one row per check: passed, FAILED or n/a (not applicable: the check needs postures or a model
/// that do not exist yet). Each dataset (`--dataset`) is one more row, `curve:<file stem>`, compared with
/// the posture its sidecar names. Exit status: 0 when every applicable check passes, 1 when some fail, 2
/// on an error. See docs/validation.md.
#[derive(clap::Args, Debug)]
pub struct ValidateArgs {
    /// Posture files (YAML); all `postures/*.yaml` when none are given.
    pub postures: Vec<PathBuf>,
    /// Curve datasets: a folder of `*.csv` files with their `<stem>.yaml` sidecars, or one CSV file;
    /// repeat for more (e.g. `--dataset data/biodynamics/curves`).
    #[arg(long = "dataset", value_name = "DIR")]
    pub datasets: Vec<PathBuf>,
    /// Write `index.md`, `results.csv`, `results.json`, `curves.csv`, `curves.json` and SVG plots
    /// (`plots/`) into this directory (created if missing).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print the table of every check after the summary.
    #[arg(short, long)]
    pub verbose: bool,
    /// Monte Carlo batch instead of the nominal checks (docs/batches.md).
    #[command(flatten)]
    pub batch: super::batch::BatchArgs,
}

/// Runs `seatdyn validate`; exits the process with status 1 itself when an applicable check fails.
pub fn run(args: &ValidateArgs) -> anyhow::Result<()> {
    let paths = if args.postures.is_empty() {
        shipped_postures(Path::new("postures"))?
    } else {
        args.postures.clone()
    };
    if args.batch.variants.is_some() {
        anyhow::ensure!(
            args.datasets.is_empty(),
            "--dataset is not part of a --variants batch (batches judge the feature checks only; docs/batches.md)"
        );
        return super::batch::run(&paths, &args.batch, args.report.as_deref());
    }
    anyhow::ensure!(
        args.batch.vary.is_empty() && args.batch.shard.is_none() && args.batch.seed == 1,
        "--vary, --seed and --shard need --variants N (a Monte Carlo batch; docs/batches.md)"
    );
    // Datasets first: a malformed file is an error (exit 2) before minutes of analysis.
    let datasets = load_datasets(&args.datasets)?;
    if let Some(dir) = &args.report {
        refuse_report_over_inputs(dir, &paths, &datasets, &args.datasets)?;
    }
    let bar = progress_bar(paths.len());
    let run = validate_postures(&paths, &datasets, &mut |stage| match stage {
        Stage::Posture(p) => bar.set_message(p.display().to_string()),
        Stage::Warning(w) => bar.suspend(|| eprintln!("warning: {w}")),
        Stage::PostureDone => bar.inc(1),
        Stage::Softening => bar.set_message("magnitude softening (two nonlinear simulations)"),
    });
    bar.finish_and_clear();
    let Validation {
        results,
        responses,
        curves,
    } = run?;
    if let Some(dir) = &args.report {
        write_report(dir, &results, &responses, &curves)?;
    }
    print_results(&results, args.verbose, args.report.as_deref())?;
    if !all_passed(&results) {
        std::io::stdout().flush().map_err(super::stdout_error)?;
        std::process::exit(1);
    }
    Ok(())
}

/// Refuses a report folder whose files would replace a posture, a URDF, a dataset or its sidecar, or
/// that is a `--dataset` folder (its report CSVs would be read as datasets by the next run).
fn refuse_report_over_inputs(
    dir: &Path,
    postures: &[PathBuf],
    datasets: &[Dataset],
    dataset_args: &[PathBuf],
) -> anyhow::Result<()> {
    let mut read = seatdyn::output::guard::ReadFiles::new();
    for p in postures {
        read.add_as(p, "a posture");
        if let Ok(m) = seatdyn::model::Model::load(p) {
            read.add_as(&m.urdf_file, "the model (URDF)");
        }
    }
    for d in datasets {
        read.add_as(&d.path, "a dataset");
        read.add_as(&d.path.with_extension("yaml"), "a dataset's sidecar");
    }
    let mut names: Vec<String> = [
        "results.csv",
        "results.json",
        "curves.csv",
        "curves.json",
        "index.md",
    ]
    .map(String::from)
    .to_vec();
    if let Ok(entries) = std::fs::read_dir(dir.join("plots")) {
        names.extend(
            entries
                .flatten()
                .map(|e| format!("plots/{}", e.file_name().to_string_lossy())),
        );
    }
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let dirs: Vec<&Path> = dataset_args
        .iter()
        .map(|d| {
            if d.is_dir() {
                d.as_path()
            } else {
                d.parent().unwrap_or(Path::new("."))
            }
        })
        .collect();
    super::refuse_report_dir(&read, dir, &names, &dirs)
}

/// A bar over postures on stderr, drawn only when stderr is a terminal (batch logs stay clean).
fn progress_bar(n: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("validating [{bar:30}] {pos}/{len} {wide_msg}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn shipped_postures(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| {
            format!(
                "cannot list {} (run from the repository root, or give posture files)",
                dir.display()
            )
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    v.sort();
    anyhow::ensure!(!v.is_empty(), "no posture files in {}", dir.display());
    Ok(v)
}

fn print_table(results: &[CheckResult]) -> anyhow::Result<()> {
    // Curve ids (`curve:<file stem>`) can be long: the first columns fit the longest entry.
    let wid = results
        .iter()
        .map(|r| r.id.len())
        .max()
        .unwrap_or(0)
        .max(26);
    let wpo = results
        .iter()
        .map(|r| r.posture.len())
        .max()
        .unwrap_or(0)
        .max(20);
    say!(
        "{:<wid$} {:<wpo$} {:>10}  {:<7} {:<40} note",
        "check",
        "posture",
        "measured",
        "status",
        "target"
    )?;
    for r in results {
        say!(
            "{:<wid$} {:<wpo$} {:>10.4}  {:<7} {:<40} {}",
            r.id,
            r.posture,
            r.measured,
            status(r),
            r.target,
            r.note
        )?;
    }
    Ok(())
}

/// The terminal's account: a short summary first (how many checks, which failed and why in one line
/// each, where the report is), then the full table with `--verbose`.
fn print_results(
    results: &[CheckResult],
    verbose: bool,
    report: Option<&Path>,
) -> anyhow::Result<()> {
    let failed: Vec<&CheckResult> = results.iter().filter(|r| status(r) == "FAILED").collect();
    let na = results.iter().filter(|r| !r.applicable).count();
    // Rows that report a value and cannot fail (cross-axis AM, curves without an acceptance criterion).
    let info = results
        .iter()
        .filter(|r| {
            r.applicable
                && (r.target.contains("informational") || r.note.starts_with("informational"))
        })
        .count();
    say!(
        "{} checks: {} passed ({info} of them informational, which cannot fail), {} failed, {na} not applicable",
        results.len(),
        results.len() - failed.len() - na,
        failed.len()
    )?;
    for r in &failed {
        say!(
            "  FAILED {} ({}): measured {:.4}, target {}{}",
            r.id,
            r.posture,
            r.measured,
            r.target,
            if r.note.is_empty() {
                String::new()
            } else {
                format!("; {}", r.note)
            }
        )?;
    }
    match report {
        Some(dir) => say!(
            "report: {} (every check with its plots)",
            dir.join("index.html").display()
        )?,
        None => say!("the report with plots: --report DIR")?,
    }
    if verbose {
        say!("")?;
        print_table(results)?;
    } else {
        say!("every check: --verbose")?;
    }
    Ok(())
}
