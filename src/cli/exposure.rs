//! `seatdyn exposure`: ISO 2631-1 evaluation of a record. Parses arguments, calls
//! `seatdyn::exposure::evaluate_record`, prints the summary and writes the requested files.

use std::path::PathBuf;

use anyhow::Context;
use seatdyn::exposure::{evaluate_record, ExposureReport, ExposureRequest, SeatSpec, SignalSpec};
use seatdyn::output::atomic::write_atomic;
use seatdyn::output::guard::ReadFiles;
use seatdyn::output::plots::{third_octave_figure, write_svg};
use seatdyn::output::third_octave_csv;

/// Arguments of `seatdyn exposure`.
#[derive(clap::Args, Debug)]
pub struct ExposureArgs {
    /// The record (CSV with a `time_s` column, uniformly sampled, and signal columns in m/s²).
    pub record: PathBuf,
    /// A signal to evaluate: COLUMN:WEIGHTING[:K] (weighting Wk, Wd, Wc, We, Wj, Wf or Wb; k the ISO 2631-1
    /// multiplying factor, default 1). Repeat for several axes.
    #[arg(long = "signal", value_name = "COLUMN:WEIGHTING[:K]", required = true)]
    pub signals: Vec<SignalSpec>,
    /// A daily exposure period in hours (repeat for several periods): adds A(8) and the daily VDV.
    #[arg(long = "exposure-h", value_name = "H")]
    pub exposure_h: Vec<f64>,
    /// SEAT value from a seat and a floor column (weighting Wk unless given).
    #[arg(long, value_name = "SEATCOL/FLOORCOL[:WEIGHTING]")]
    pub seat: Option<SeatSpec>,
    /// Write the results as JSON.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Write one-third-octave band r.m.s. (0.1–400 Hz, unweighted) of the signals as CSV.
    #[arg(long = "third-octave", value_name = "OUT.csv")]
    pub third_octave: Option<PathBuf>,
    /// Plot the one-third-octave spectra as SVG.
    #[arg(long, value_name = "OUT.svg")]
    pub plot: Option<PathBuf>,
}

/// Runs `seatdyn exposure`.
pub fn run(args: &ExposureArgs) -> anyhow::Result<()> {
    for &h in &args.exposure_h {
        super::check_exposure_h(h)?;
    }
    let mut read = ReadFiles::new();
    read.add_as(&args.record, "the record");
    let outputs = [&args.json, &args.third_octave, &args.plot];
    super::refuse_inputs(&read, outputs.iter().filter_map(|p| p.as_deref()))?;
    let request = ExposureRequest {
        signals: args.signals.clone(),
        exposure_h: args.exposure_h.clone(),
        seat: args.seat.clone(),
        third_octave: args.third_octave.is_some() || args.plot.is_some(),
    };
    let report = evaluate_record(&args.record, &request)?;
    seatdyn::output::finite::ensure_finite(
        &report,
        &args.record.display().to_string(),
        "a record of zeros (or a floor at rest under a SEAT value) has no crest factor or ratio; values far out of range are a unit error",
    )?;
    print_summary(&report)?;
    if let Some(path) = &args.json {
        write_atomic(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &report)?;
            writeln!(w)
        })
        .with_context(|| format!("writing {}", path.display()))?;
    }
    let names: Vec<String> = report.signals.iter().map(|s| s.column.clone()).collect();
    if let Some(spectra) = &report.third_octave {
        if let Some(path) = &args.third_octave {
            write_atomic(path, |w| third_octave_csv::write_csv(w, &names, spectra))
                .with_context(|| format!("writing {}", path.display()))?;
        }
        if let Some(path) = &args.plot {
            write_svg(path, &third_octave_figure(&names, spectra))
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(())
}

fn print_summary(r: &ExposureReport) -> anyhow::Result<()> {
    say!(
        "record: {:.1} s at {:.3} Hz",
        r.duration_s,
        r.sampling_rate_hz
    )?;
    say!(
        "{:<20} {:>3} {:>5} {:>10} {:>10} {:>10} {:>10} {:>7}",
        "signal",
        "W",
        "k",
        "a_w m/s²",
        "MTVV",
        "VDV",
        "eVDV",
        "crest"
    )?;
    for s in &r.signals {
        say!(
            "{:<20} {:>3} {:>5.2} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>7.2}",
            s.column,
            s.weighting,
            s.k,
            s.a_w,
            s.mtvv,
            s.vdv,
            s.evdv,
            s.crest_factor
        )?;
        if let Some(msdv) = s.msdv {
            say!("{:<20} MSDV {msdv:.4} m/s^1.5", "")?;
        }
        for advice in s.metrics.basic_method_advice() {
            say!(
                "{:<20} note: {}: use MTVV/VDV besides a_w (ISO 2631-1 6.3)",
                "",
                advice.describe()
            )?;
        }
    }
    say!(
        "vector sum: a_v = {:.4} m/s², VDV = {:.4} m/s^1.75; comfort: {}",
        r.vector_sum.a_v,
        r.vector_sum.vdv,
        r.comfort
    )?;
    if let Some(d) = &r.daily {
        say!("daily {}", daily_line(d))?;
    }
    if let Some(s) = &r.seat {
        say!(
            "SEAT ({}): {:.3} ({:.1} %), from VDV {:.3}",
            s.weighting,
            s.value,
            100.0 * s.value,
            s.vdv_value
        )?;
    }
    Ok(())
}

/// A daily assessment in one line: `(8.00 h): A(8) = …, VDV = …; action value …; limit value …; guidance`.
pub fn daily_line(d: &seatdyn::exposure::daily::DailyAssessment) -> String {
    let exceeded = |x: bool| if x { "EXCEEDED" } else { "not exceeded" };
    format!(
        "({:.2} h): A(8) = {:.4} m/s², VDV = {:.3} m/s^1.75; action value {}; limit value {}; {}",
        d.exposure_h,
        d.a8,
        d.vdv,
        exceeded(d.action_value_exceeded),
        exceeded(d.limit_value_exceeded),
        d.health_guidance.describe()
    )
}
