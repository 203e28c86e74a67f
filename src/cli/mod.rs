//! The thin shell: arguments, progress, rendering errors. No physics.
//!
//! The command-line shell: each subcommand parses its arguments and calls the library.

/// `println!` that returns an error instead of panicking when stdout is a closed pipe or a full device;
/// `main` stays silent on a broken pipe and reports any other failure as "cannot write stdout".
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*).map_err($crate::cli::stdout_error)
    }};
}

pub mod batch;
pub mod check;
pub mod choices;
pub mod compare;
pub mod export;
pub mod exposure;
pub mod fit;
pub mod frf;
pub mod modes;
pub mod ride;
pub mod simulate;
pub mod tune;
pub mod validate;

use std::path::Path;

use anyhow::Context;
use seatdyn::mechanics::System;
use seatdyn::model::Model;
use seatdyn::output::guard::ReadFiles;

/// Loads, validates and prepares (equilibrium) the posture at `path`; warns of springs stretched beyond
/// what a body can (a far too soft spring carrying weight under `preload: hold`).
pub fn load_system(path: &Path) -> anyhow::Result<System> {
    let sys = System::load(path)?;
    for w in seatdyn::analysis::time::monitor::rest_warnings(&sys) {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(sys)
}

/// The files a command that simulates under `exc` reads: the posture, its URDF and the measured records.
pub fn read_files(model: &Model, exc: &seatdyn::excitation::Excitations) -> ReadFiles {
    let mut read = ReadFiles::of_model(model);
    for f in exc.files() {
        read.add_as(f, "the measured excitation");
    }
    read
}

/// Refuses a daily exposure period (`--exposure-h`) that is not a positive number of hours up to 24.
pub fn check_exposure_h(h: f64) -> anyhow::Result<()> {
    Ok(seatdyn::exposure::daily::check_exposure_h(h)?)
}

/// The files a command wrote, as one comma-separated list for its closing message.
pub fn list_paths(paths: &[std::path::PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The error of a failed write to stdout.
pub fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(e).context("cannot write stdout")
}

/// Whether `e` is a write into a pipe whose reader has gone (`seatdyn ... | head -1`).
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Refuses, before any work, every output in `outputs` that is one of the files the command read, and
/// two outputs that name one file.
pub fn refuse_inputs<'a>(
    read: &ReadFiles,
    outputs: impl IntoIterator<Item = &'a Path>,
) -> anyhow::Result<()> {
    let outputs: Vec<&Path> = outputs.into_iter().collect();
    for out in &outputs {
        read.check(out)?;
    }
    seatdyn::output::guard::distinct_outputs(&outputs)?;
    Ok(())
}

/// Refuses a report folder `dir` whose files `names` (written there) would replace a file the command
/// read, or that is itself a folder the command reads from (`--dataset DIR`: the report's CSV files
/// would become datasets of the next run).
pub fn refuse_report_dir(
    read: &ReadFiles,
    dir: &Path,
    names: &[&str],
    read_dirs: &[&Path],
) -> anyhow::Result<()> {
    let same = |a: &Path, b: &Path| matches!((std::fs::canonicalize(a), std::fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y);
    if let Some(d) = read_dirs.iter().find(|d| same(dir, d)) {
        anyhow::bail!(
            "--report {}: it is the folder {} this command reads its inputs from\n  hint: write the report into a folder of its own: inputs are never overwritten",
            dir.display(),
            d.display()
        );
    }
    for name in names {
        read.check(&dir.join(name))?;
    }
    Ok(())
}

/// Writes to `-o PATH` atomically or to stdout, naming the file in errors.
pub fn write_output(
    path: Option<&Path>,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    seatdyn::output::table::write_to(path, write).with_context(|| {
        format!(
            "cannot write {}",
            path.map(|p| p.display().to_string())
                .unwrap_or("stdout".into())
        )
    })
}

/// A progress bar over simulated seconds, drawn on stderr only when it is a terminal and the run is long.
pub fn progress_bar(duration_s: f64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() || duration_s < 5.0 {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new((duration_s * 1000.0) as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{spinner} simulating [{bar:40}] {msg} eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Writes a recording with `record` at `path` (already placed by [`simulate::recording_path`], before the
/// run) and says where it went. The library's errors name the file, so they are passed on as they are.
pub fn write_recording<E: std::error::Error + Send + Sync + 'static>(
    path: &Path,
    record: impl FnOnce(&Path) -> Result<(), E>,
) -> anyhow::Result<()> {
    record(path)?;
    eprintln!("recording written to {}", path.display());
    Ok(())
}

/// `--record-rate HZ` must be a positive, finite number of frames per second.
pub fn check_record_rate(rate: f64) -> anyhow::Result<()> {
    anyhow::ensure!(
        rate.is_finite() && rate > 0.0,
        "--record-rate {rate}: a positive number of frames per simulated second\n  hint: the default is {}",
        seatdyn::output::recording::DEFAULT_FRAME_RATE_HZ
    );
    Ok(())
}

/// A progress bar over `n` items (fit starts, postures), drawn on stderr only when it is a terminal.
pub fn count_bar(n: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{{spinner}} {what} [{{bar:40}}] {{pos}}/{{len}} eta {{eta}}"
    )) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}
