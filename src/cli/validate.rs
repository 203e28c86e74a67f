//! `seatdyn validate`: every validation check on every posture, headless.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use seatdyn::validation::datasets::{load_dir, Dataset};
use seatdyn::validation::softening::{softening_check, SOFTENING_POSTURE};
use seatdyn::validation::checks::{
    all_passed, cross_posture_checks, dataset_checks, posture_checks, posture_response, status,
    CheckResult, CurveComparison, PostureResponse,
};
use seatdyn::output::atomic::write_atomic;
use seatdyn::output::plots::{curve_figure, posture_figures, write_svg};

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
    let bar = progress_bar(paths.len());
    let mut responses = Vec::new();
    let mut softening_posture = None;
    for p in &paths {
        bar.set_message(p.display().to_string());
        let sys = super::load_system(p)?;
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
    print_table(&results);
    if let Some(dir) = &args.report {
        write_report(dir, &results, &responses, &curves)?;
        eprintln!("report written to {}", dir.join("index.md").display());
    }
    if !all_passed(&results) {
        let _ = std::io::stdout().flush();
        std::process::exit(1);
    }
    Ok(())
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

fn print_table(results: &[CheckResult]) {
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
    println!(
        "{:<wid$} {:<wpo$} {:>10}  {:<7} {:<40} note",
        "check", "posture", "measured", "status", "target"
    );
    for r in results {
        println!(
            "{:<wid$} {:<wpo$} {:>10.4}  {:<7} {:<40} {}",
            r.id,
            r.posture,
            r.measured,
            status(r),
            r.target,
            r.note
        );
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
    println!(
        "\n{} checks: {} passed ({info} of them informational, which cannot fail), {failed} failed, {na} not applicable",
        results.len(),
        results.len() - failed - na
    );
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `name` with every character other than letters, digits, `.`, `-`, `_` replaced, for file names.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One row of `curves.csv` / `curves.json`.
#[derive(serde::Serialize)]
struct CurveRow<'a> {
    id: &'a str,
    posture: &'a str,
    quantity: &'a str,
    input: &'a str,
    normalised: bool,
    magnitude_ms2_rms: Option<f64>,
    source: &'a str,
    file: String,
    status: &'static str,
    note: &'a str,
    plot: Option<String>,
    metrics: Option<&'a seatdyn::validation::datasets::CurveMetrics>,
}

fn write_report(
    dir: &Path,
    results: &[CheckResult],
    responses: &[PostureResponse],
    curves: &[CurveComparison],
) -> anyhow::Result<()> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots)
        .with_context(|| format!("cannot create {}", plots.display()))?;
    let write = |name: &str, f: &dyn Fn(&mut dyn Write) -> std::io::Result<()>| {
        let path = dir.join(name);
        write_atomic(&path, f).with_context(|| format!("cannot write {}", path.display()))
    };
    let svg = |stem: &str, fig: &seatdyn::output::plots::Figure| {
        let rel = format!("plots/{}.svg", file_safe(stem));
        let path = dir.join(&rel);
        write_svg(&path, fig)
            .with_context(|| format!("cannot write {}", path.display()))
            .map(|_| rel)
    };
    let mut posture_plots: Vec<(String, Vec<String>)> = Vec::new();
    for r in responses {
        let files = posture_figures(r)
            .iter()
            .map(|(stem, fig)| svg(stem, fig))
            .collect::<anyhow::Result<Vec<_>>>()?;
        posture_plots.push((r.name.clone(), files));
    }
    let mut rows = Vec::new();
    for c in curves {
        let plot = match curve_figure(c) {
            Some(fig) => Some(svg(&format!("curve-{}", c.dataset.stem()), &fig)?),
            None => None,
        };
        rows.push(CurveRow {
            id: &c.check.id,
            posture: &c.dataset.posture,
            quantity: &c.dataset.quantity,
            input: &c.dataset.input,
            normalised: c.dataset.normalised,
            magnitude_ms2_rms: c.dataset.magnitude_ms2_rms,
            source: &c.dataset.source,
            file: c.dataset.path.display().to_string(),
            status: status(&c.check),
            note: &c.check.note,
            plot,
            metrics: c.metrics.as_ref(),
        });
    }
    write("results.csv", &|w| {
        writeln!(
            w,
            "id,posture,quantity,measured,target,applicable,passed,note"
        )?;
        for r in results {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{}",
                csv_field(&r.id),
                csv_field(&r.posture),
                csv_field(&r.quantity),
                r.measured,
                csv_field(&r.target),
                r.applicable,
                r.passed,
                csv_field(&r.note)
            )?;
        }
        Ok(())
    })?;
    write("results.json", &|w| {
        serde_json::to_writer_pretty(&mut *w, results)?;
        writeln!(w)
    })?;
    write("curves.csv", &|w| {
        writeln!(
            w,
            "id,posture,quantity,input,normalised,magnitude_ms2_rms,status,points,excluded,rms_error,\
             relative_rms_error,goodness_of_fit,data_peak_hz,data_peak_magnitude,model_peak_hz,\
             model_peak_magnitude,peak_frequency_error_hz,peak_magnitude_error,phase_rms_error_deg,source,file"
        )?;
        let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
        for r in &rows {
            write!(
                w,
                "{},{},{},{},{},{},{},",
                csv_field(r.id),
                csv_field(r.posture),
                r.quantity,
                r.input,
                r.normalised,
                opt(r.magnitude_ms2_rms),
                r.status
            )?;
            match r.metrics {
                Some(m) => write!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{},{},{}",
                    m.points,
                    m.excluded,
                    m.rms_error,
                    m.relative_rms_error,
                    m.goodness_of_fit,
                    m.data_peak_hz,
                    m.data_peak_magnitude,
                    m.model_peak_hz,
                    m.model_peak_magnitude,
                    m.peak_frequency_error_hz,
                    m.peak_magnitude_error,
                    opt(m.phase_rms_error_deg)
                )?,
                None => write!(w, ",,,,,,,,,,,")?,
            }
            writeln!(w, ",{},{}", csv_field(r.source), csv_field(&r.file))?;
        }
        Ok(())
    })?;
    write("curves.json", &|w| {
        serde_json::to_writer_pretty(&mut *w, &rows)?;
        writeln!(w)
    })?;
    write("index.md", &|w| {
        let cell = |s: &str| s.replace('|', "\\|");
        writeln!(w, "# seatdyn validate\n")?;
        writeln!(
            w,
            "Every applicable check passed: **{}**. Details: [results.csv](results.csv), \
             [results.json](results.json), [curves.csv](curves.csv), [curves.json](curves.json); the \
             checks, dataset formats and metrics are described in docs/validation.md.\n",
            if all_passed(results) { "yes" } else { "no" }
        )?;
        writeln!(w, "## Checks\n")?;
        writeln!(
            w,
            "| check | posture | quantity | measured | target | status | note |"
        )?;
        writeln!(w, "|---|---|---|---|---|---|---|")?;
        for r in results {
            writeln!(
                w,
                "| {} | {} | {} | {:.4} | {} | {} | {} |",
                r.id,
                r.posture,
                cell(&r.quantity),
                r.measured,
                cell(&r.target),
                status(r),
                cell(&r.note)
            )?;
        }
        if !rows.is_empty() {
            writeln!(w, "\n## Curve datasets\n")?;
            writeln!(
                w,
                "Errors are model minus data. R2: coefficient of determination of the magnitude.\n"
            )?;
            writeln!(
                w,
                "| dataset | posture | quantity | status | rms error | R2 | peak f error (Hz) | peak magnitude error | source |"
            )?;
            writeln!(w, "|---|---|---|---|---|---|---|---|---|")?;
            for r in &rows {
                let (rms, r2, pf, pm) = r.metrics.map_or_else(
                    || ("-".into(), "-".into(), "-".into(), "-".into()),
                    |m| {
                        (
                            format!("{:.4}", m.rms_error),
                            format!("{:.3}", m.goodness_of_fit),
                            format!("{:+.2}", m.peak_frequency_error_hz),
                            format!("{:+.3}", m.peak_magnitude_error),
                        )
                    },
                );
                let name = match &r.plot {
                    Some(p) => format!("[{}]({p})", r.id),
                    None => r.id.to_string(),
                };
                writeln!(
                    w,
                    "| {name} | {} | {} | {} | {rms} | {r2} | {pf} | {pm} | {} |",
                    r.posture,
                    r.quantity,
                    r.status,
                    cell(r.source)
                )?;
            }
            for r in &rows {
                if let Some(p) = &r.plot {
                    writeln!(w, "\n### {}\n\n![{}]({p})", r.id, r.id)?;
                }
            }
        }
        writeln!(w, "\n## Model plots\n")?;
        for (name, files) in &posture_plots {
            writeln!(w, "### {name}\n")?;
            if files.is_empty() {
                writeln!(
                    w,
                    "(no seat_pan apparent mass or head transmissibility to plot)\n"
                )?;
            }
            for f in files {
                writeln!(w, "![{f}]({f})\n")?;
            }
        }
        Ok(())
    })
}
