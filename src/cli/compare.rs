//! `seatdyn compare`: a table of features, one row per posture, and an optional SVG of the curves.

use std::path::PathBuf;

use anyhow::Context;
use seatdyn::output::compare_csv::write_csv;
use seatdyn::output::guard::ReadFiles;
use seatdyn::validation::compare::{compare_posture, CompareOptions, Spectrum};

/// Compare postures: one CSV row each, with the apparent-mass and seat-to-head peaks, the 1-DoF fit of
/// the normalised apparent mass, the first three modes, static support loads and, with `--spectrum`, a
/// Wk-weighted SEAT value. Columns and the spectrum format are described in docs/compare.md.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// Posture files (YAML).
    #[arg(required = true)]
    pub postures: Vec<PathBuf>,
    /// The table (CSV); stdout when omitted.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also plot |AM_seat_pan_z| and |T_head_z| of every posture into this SVG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Input acceleration spectrum for the SEAT column: CSV `frequency_hz,psd_m2s4_per_hz`.
    #[arg(long)]
    pub spectrum: Option<PathBuf>,
    /// The transmissibility (under seat:z) the SEAT value weights, e.g. `T_head_z`; default the seat
    /// pan (`T_seat_pan_z` when the posture has such a sensor, else the rigid seat pan, SEAT = 1).
    #[arg(long, requires = "spectrum")]
    pub seat_response: Option<seatdyn::model::QuantityId>,
}

/// Runs `seatdyn compare`.
pub fn run(args: &CompareArgs) -> anyhow::Result<()> {
    let options = CompareOptions {
        spectrum: args.spectrum.as_ref().map(Spectrum::load).transpose()?,
        seat_response: args.seat_response.clone(),
    };
    let bar = super::count_bar(args.postures.len() as u64, "comparing postures");
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    let mut read = ReadFiles::new();
    if let Some(s) = &args.spectrum {
        read.add_as(s, "the spectrum");
    }
    let outputs = || {
        args.output
            .iter()
            .chain(args.plot.iter())
            .map(PathBuf::as_path)
    };
    for p in &args.postures {
        let sys = super::load_system(p)?;
        // Its peaks, 1-DoF fit and modes are those of a linear model: meaningless if it grows away.
        seatdyn::analysis::linear::stability::check_stability(
            &sys.model,
            &seatdyn::analysis::linearise(&sys),
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
        read.extend(&ReadFiles::of_model(&sys.model));
        super::refuse_inputs(&read, outputs())?;
        let (row, c) =
            compare_posture(&sys, &options).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
        rows.push(row);
        curves.push(c);
        bar.inc(1);
    }
    bar.finish_and_clear();
    // Every output's directory is checked before anything is written, so a bad --plot path does not
    // leave a table without its plot.
    for p in args.output.iter().chain(args.plot.iter()) {
        if let Some(d) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            anyhow::ensure!(
                d.is_dir(),
                "{}: the directory {} does not exist",
                p.display(),
                d.display()
            );
        }
    }
    super::write_output(args.output.as_deref(), |w| write_csv(w, &rows))?;
    if let Some(path) = &args.plot {
        let svg =
            seatdyn::output::plots::render_svg(&seatdyn::output::plots::compare_figure(&curves))
                .map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", path.display()))?;
        seatdyn::output::atomic::write_atomic(path, |w| w.write_all(svg.as_bytes()))
            .with_context(|| format!("cannot write {}", path.display()))?;
        // The page beside the plot: the plot inline, the table, links to the files beside it.
        let mut csv = Vec::new();
        write_csv(&mut csv, &rows)?;
        let name = |p: &std::path::Path| p.file_name().map(|n| n.to_string_lossy().into_owned());
        let beside = args
            .output
            .as_deref()
            .filter(|o| o.parent() == path.parent())
            .and_then(name);
        let page = seatdyn::output::compare_csv::compare_page(
            &String::from_utf8_lossy(&csv),
            &svg,
            &name(path).unwrap_or_default(),
            beside.as_deref(),
        );
        let html = path.with_extension("html");
        seatdyn::output::atomic::write_atomic(&html, |w| w.write_all(page.as_bytes()))
            .with_context(|| format!("cannot write {}", html.display()))?;
        eprintln!("plot written to {} and {}", path.display(), html.display());
    }
    Ok(())
}
