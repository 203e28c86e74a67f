//! `seatdyn frf`: frequency-response functions of the linearised posture.

use std::path::PathBuf;

use seatdyn::analysis::linear::frequencies;
use seatdyn::analysis::linear::stability::check_stability;
use seatdyn::analysis::{frequency_response, linearise};
use seatdyn::output::frf_csv::write_frf_csv;
use seatdyn::output::guard::ReadFiles;

use super::choices::MethodArg;

/// Default grid: 0.5–20 Hz, the band of whole-body vibration studies, 200 points per log spacing.
pub const DEFAULT_GRID: &str = "0.5:20:200";

/// Frequency responses of the posture linearised about its static equilibrium.
///
/// For each input (`channel:direction`, e.g. `seat:z`) writes transmissibility to every sensor
/// (`T_<sensor>_<x|z|pitch>`), apparent mass (`AM_<support>_<x|z>`, kg: force the support exerts on the
/// body per input acceleration) and driving-point impedance (`DPMI_<support>_<x|z>`, N·s/m) as long-form
/// CSV: `input,frequency_hz,quantity,magnitude,phase_deg,real,imag`.
///
/// Example: `seatdyn frf postures/example-upright.yaml --freq-log 0.5:20:100 --input seat:z -o frf.csv`
#[derive(clap::Args, Debug)]
pub struct FrfArgs {
    /// The posture file (YAML, schema 1).
    pub posture: PathBuf,
    /// Explicit frequencies, Hz, comma-separated: `0.5,1,2,4`.
    #[arg(long, group = "grid")]
    pub freqs: Option<String>,
    /// Linear grid `A:B:STEP` in Hz: `0.5:20:0.25`.
    #[arg(long, group = "grid")]
    pub freq_lin: Option<String>,
    /// Logarithmic grid `A:B:N` in Hz: `0.5:20:200` (the default).
    #[arg(long, group = "grid")]
    pub freq_log: Option<String>,
    /// Inputs to evaluate, `channel:direction` (repeatable); all the posture's inputs when omitted.
    #[arg(long = "input")]
    pub inputs: Vec<String>,
    /// Evaluation method of the linear FRF.
    #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
    pub method: MethodArg,
    /// Estimate the FRF from a nonlinear time simulation instead (H1, Welch, with a `coherence` column),
    /// as a laboratory measures it: needs one `--excitation`, e.g. `seat:z=random(band=0.5:20,rms=1,seed=1)`.
    #[arg(long, requires = "excitation")]
    pub nonlinear: bool,
    /// The excitation of a `--nonlinear` estimate (one input).
    #[arg(long, requires = "nonlinear")]
    pub excitation: Option<String>,
    /// Simulated time of a `--nonlinear` estimate (s).
    #[arg(long, default_value_t = 120.0)]
    pub duration: f64,
    /// Time step of a `--nonlinear` estimate (s).
    #[arg(long, default_value_t = 2e-3)]
    pub dt: f64,
    /// Welch segment length (s): the frequency resolution is its inverse.
    #[arg(long, default_value_t = 8.0)]
    pub segment: f64,
    /// Initial time discarded as transient (s).
    #[arg(long, default_value_t = 4.0)]
    pub settle: f64,
    /// Output CSV (written atomically); stdout when omitted.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `seatdyn frf`.
pub fn run(args: &FrfArgs) -> anyhow::Result<()> {
    let sys = super::load_system(&args.posture)?;
    super::refuse_inputs(&ReadFiles::of_model(&sys.model), args.output.as_deref())?;
    let freqs = grid(args)?;
    let inputs = sys.model.input_indices(&args.inputs)?;
    if args.nonlinear {
        return measured(&sys, args, &freqs);
    }
    let lin = linearise(&sys);
    check_stability(&sys.model, &lin)?;
    let frf = frequency_response(&sys.model, &lin, &freqs, &inputs, args.method.into())?;
    super::write_output(args.output.as_deref(), |w| write_frf_csv(&frf, w))
}

fn grid(args: &FrfArgs) -> anyhow::Result<Vec<f64>> {
    Ok(match (&args.freqs, &args.freq_lin, &args.freq_log) {
        (Some(s), _, _) => {
            let list = frequencies::list(s)?;
            if let Some(f) = list
                .iter()
                .enumerate()
                .find_map(|(i, f)| list[..i].contains(f).then_some(f))
            {
                anyhow::bail!("--freqs {s}: {f} Hz is given twice\n  hint: name each frequency once (each is a row)");
            }
            list
        }
        (_, Some(s), _) => frequencies::linear(s)?,
        (_, _, Some(s)) => frequencies::logarithmic(s)?,
        _ => frequencies::logarithmic(DEFAULT_GRID)?,
    })
}

/// `--nonlinear`: simulate under the excitation and estimate H1 in the band of the frequency grid.
fn measured(sys: &seatdyn::mechanics::System, args: &FrfArgs, freqs: &[f64]) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.settle >= 0.0 && args.settle < args.duration && args.segment > 0.0,
        "--settle {} s, --segment {} s, --duration {} s: the settling time must be at least 0 and shorter than the duration, and the segment positive",
        args.settle,
        args.segment,
        args.duration
    );
    use seatdyn::analysis::estimation::measured_frf::{measure, MeasureOptions};
    use seatdyn::excitation::Excitations;
    let spec = args.excitation.clone().unwrap_or_default();
    let exc = Excitations::parse(
        std::slice::from_ref(&spec),
        &sys.model,
        std::path::Path::new("."),
    )?;
    for w in exc.warnings() {
        eprintln!("warning: {w}");
    }
    // The output may not replace the measured record either.
    super::refuse_inputs(&super::read_files(&sys.model, &exc), args.output.as_deref())?;
    // An excitation above the step's Nyquist frequency would be measured at its alias, with coherence 1.
    exc.check_nyquist(args.dt)?;
    let opts = MeasureOptions {
        duration: args.duration,
        dt: args.dt,
        settle: args.settle,
        segment: args.segment,
        band: (
            freqs.iter().copied().fold(f64::INFINITY, f64::min),
            freqs.iter().copied().fold(0.0, f64::max),
        ),
    };
    let bar = super::progress_bar(args.duration);
    let est = measure(sys, &exc, &opts, &mut |t| {
        bar.set_position((t * 1000.0) as u64)
    })?;
    bar.finish_and_clear();
    super::write_output(args.output.as_deref(), |w| {
        seatdyn::output::frf_csv::write_measured_csv(&est, w)
    })
}
