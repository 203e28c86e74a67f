//! `seatdyn validate`: every validation check on every posture, headless.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use seatdyn::output::report::write_report;
use seatdyn::validation::checks::{
    all_passed, cross_posture_checks, dataset_checks, posture_checks, posture_response, status,
    CheckResult,
};
use seatdyn::validation::datasets::{load_dir, Dataset};
use seatdyn::validation::softening::{softening_check, SOFTENING_POSTURE};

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
    let mut responses = Vec::new();
    let mut softening_posture = None;
    for p in &paths {
        bar.set_message(p.display().to_string());
        let sys = super::load_system(p)?;
        // Every check judges the linear model's FRF, which an unstable posture does not have.
        seatdyn::analysis::stability::check_stability(
            &sys.model,
            &seatdyn::analysis::linearise(&sys),
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
        responses.push(posture_response(&sys));
        if sys.model.name == SOFTENING_POSTURE {
            softening_posture = Some(sys);
        }
        bar.inc(1);
    }
    // Postures are told apart by their `name`: two files with one name would share rows and plots.
    for (i, r) in responses.iter().enumerate() {
        if let Some(j) = responses[..i].iter().position(|q| q.name == r.name) {
            anyhow::bail!(
                "{} and {} are both named `{}`: give one of them another `name:` (e.g. a fitted copy)",
                paths[j].display(),
                paths[i].display(),
                r.name
            );
        }
    }
    bar.set_message("magnitude softening (two nonlinear simulations)");
    let softening = softening_check(&softening_posture.iter().collect::<Vec<_>>());
    bar.finish_and_clear();
    let mut results: Vec<CheckResult> = responses.iter().flat_map(posture_checks).collect();
    results.extend(cross_posture_checks(&results));
    results.push(softening);
    let curves = dataset_checks(&responses, &datasets);
    results.extend(curves.iter().map(|c| c.check.clone()));
    print_table(&results)?;
    if let Some(dir) = &args.report {
        write_report(dir, &results, &responses, &curves)?;
        eprintln!("report written to {}", dir.join("index.md").display());
    }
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
    let mut names: Vec<String> = ["results.csv", "results.json", "curves.csv", "curves.json", "index.md"]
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
        .map(|d| if d.is_dir() { d.as_path() } else { d.parent().unwrap_or(Path::new(".")) })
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

/// Every dataset under the `--dataset` arguments (folders or CSV files); file stems must be unique, since
/// they name the result rows and the plots.
fn load_datasets(args: &[PathBuf]) -> anyhow::Result<Vec<Dataset>> {
    let mut all = Vec::new();
    for a in args {
        anyhow::ensure!(
            a.exists(),
            "--dataset {}: no such file or directory\n  hint: give a folder of `*.csv` files with their `<stem>.yaml` sidecars, or one CSV file",
            a.display()
        );
        if a.is_dir() {
            all.extend(load_dir(a)?);
        } else {
            all.push(Dataset::load(a)?);
        }
    }
    for (i, d) in all.iter().enumerate() {
        if let Some(e) = all[..i].iter().find(|e| e.stem() == d.stem()) {
            anyhow::bail!(
                "{} and {}: two datasets named `{}`\n  hint: the file stem names the result row \
                 `curve:<stem>` and its plot; rename one of the files (and its sidecar)",
                e.path.display(),
                d.path.display(),
                d.stem()
            );
        }
    }
    Ok(all)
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
    let failed = results.iter().filter(|r| status(r) == "FAILED").count();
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
        "\n{} checks: {} passed ({info} of them informational, which cannot fail), {failed} failed, {na} not applicable",
        results.len(),
        results.len() - failed - na
    )?;
    Ok(())
}
