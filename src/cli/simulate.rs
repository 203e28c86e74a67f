//! `seatdyn simulate`: step the nonlinear body in time under seat, backrest and floor excitation.

use std::path::{Path, PathBuf};

use seatdyn::analysis::linear::stability::check_stability;
use seatdyn::analysis::linearise;
use seatdyn::analysis::time::integrator::{simulate_excited, SimulationError, SimulationOptions};
use seatdyn::analysis::time::monitor::Monitor;
use seatdyn::analysis::time::trajectory::{Sample, Trajectory};
use seatdyn::excitation::Excitations;
use seatdyn::mechanics::System;
use seatdyn::output::recording::{record_trajectory_with, FrameCap, TrajectoryOptions};
use seatdyn::output::trajectory_csv::TrajectoryCsv;

use super::choices::{ContactArg, Engine};

/// Simulate the nonlinear body in time (generalised-α, Newton with the exact Jacobian).
///
/// The body starts at rest in its static equilibrium. Each `--excitation` prescribes the acceleration of
/// one input, `CHANNEL:DIR=KIND(key=value,...)`, e.g. `seat:z=sine(freq=4,accel=1.0)`,
/// `seat:z=random(band=0.5:20,rms=1.0,seed=1)`, `seat:z=sweep(f0=1,f1=20,accel=1,duration=30,law=log)`,
/// `seat:z=pulse(peak=10,duration=0.05)`, `seat:z=file(path=rec.csv,column=a_z)` (see docs/excitation.md).
/// Unilateral contacts lift off. Writes `time_s` and the signals `a_<sensor>_<x|z|pitch>`,
/// `F_<support>_<x|z>` (force on the body, N), `q_<joint>`, `u_<channel>_<dir>` (input acceleration).
///
/// Example: `seatdyn simulate postures/example-upright.yaml --excitation 'seat:z=sine(freq=4,accel=1)'
/// --duration 10 -o run.csv --record recordings/run.rrd`
#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// The posture file (YAML, schema 1).
    pub posture: PathBuf,
    /// Input excitation `CHANNEL:DIR=KIND(...)` (repeatable, one per input).
    #[arg(long = "excitation", required = true)]
    pub excitations: Vec<String>,
    /// Simulated time (s); defaults to the excitation's own length (sweep, file, pulse) or 10 s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Time step (s).
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Write every n-th step.
    #[arg(long, default_value_t = 1)]
    pub output_every: usize,
    /// Error control: adapt internal steps so the local displacement error stays below this (m or rad);
    /// `--dt` is then the output interval and the largest step.
    #[arg(long)]
    pub adaptive: Option<f64>,
    /// Numerical dissipation: spectral radius at infinity ρ∞ of the generalised-α method (1 = none;
    /// default 0.9).
    #[arg(long)]
    pub rho_inf: Option<f64>,
    /// Let unilateral contacts lift off (`unilateral`, the default), or keep them closed.
    #[arg(long, value_enum)]
    pub contact: Option<ContactArg>,
    /// The time integrator.
    #[arg(long, value_enum, default_value_t = Engine::Seatdyn)]
    pub engine: Engine,
    /// Output CSV (written atomically); stdout when omitted.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Write a Rerun recording (`.rrd`, atomically): a bare file name goes into `recordings/` (created when
    /// missing), a path with a directory part is written exactly there.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// The recording's frame cap: at most this many frames per simulated second (the CSV keeps every
    /// step).
    #[arg(long, value_name = "HZ", default_value_t = seatdyn::output::recording::DEFAULT_FRAME_RATE_HZ, requires = "record")]
    pub record_rate: f64,
}

/// Runs `seatdyn simulate`.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let sys = super::load_system(&args.posture)?;
    let exc = Excitations::parse(&args.excitations, &sys.model, Path::new("."))?;
    for w in exc.warnings() {
        eprintln!("warning: {w}");
    }
    let read = super::read_files(&sys.model, &exc);
    // Where the recording goes is settled, and every output checked, before the run.
    let record = args.record.as_deref().map(recording_path).transpose()?;
    let outputs = args
        .output
        .iter()
        .chain(record.iter())
        .map(PathBuf::as_path);
    super::refuse_inputs(&read, outputs)?;
    if let Err(e) = check_stability(&sys.model, &linearise(&sys)) {
        eprintln!(
            "warning: {e}\n  (the simulation runs, but the body will move away from the posture)"
        );
    }
    // The CSV is written as the samples are made, so memory stays constant however long the run; only
    // a recording, which needs every sample, keeps them.
    let mut kept = Trajectory {
        samples: Vec::new(),
    };
    super::check_record_rate(args.record_rate)?;
    let mut cap = FrameCap::new(Some(args.record_rate));
    // Joint limits left and flights above the seat, watched as the samples pass.
    let mut monitor = Monitor::new(&sys.model);
    let mut failed = None;
    let written = super::write_output(args.output.as_deref(), |w| {
        let mut csv = TrajectoryCsv::start(&sys.model, w)?;
        let mut write_error = None;
        let result = run_simulation(&sys, &exc, args, &mut |s: Sample| {
            monitor.observe(&s);
            csv.row(&s).map_err(|e| {
                let stop = SimulationError::Output(e.to_string());
                write_error = Some(e);
                stop
            })?;
            if record.is_some() && cap.keep(s.t) {
                kept.samples.push(s);
            }
            Ok(())
        });
        match (result, write_error) {
            (_, Some(e)) => Err(e),
            (Err(e), None) => {
                failed = Some(e);
                Err(std::io::Error::other("the simulation stopped"))
            }
            (Ok(()), None) => csv.finish(),
        }
    })
    .map_err(|e| failed.take().unwrap_or(e));
    // Also after a failed run: a body thrown off the seat may explain why it failed.
    for finding in monitor.findings().messages() {
        eprintln!("warning: {finding}");
    }
    written?;
    if let Some(path) = &record {
        super::write_recording(path, |p| {
            let opts = TrajectoryOptions {
                max_frame_rate_hz: Some(args.record_rate),
                ..TrajectoryOptions::new(&sys.model.name)
            };
            record_trajectory_with(&sys, &kept, p, &opts)
        })?;
    }
    Ok(())
}

/// Integrates under the excitations, handing each output sample to `sink`, with a progress bar on long
/// runs.
pub fn run_simulation(
    sys: &System,
    exc: &Excitations,
    args: &SimulateArgs,
    sink: &mut dyn FnMut(Sample) -> Result<(), SimulationError>,
) -> anyhow::Result<()> {
    let duration = exc.duration_or_default(args.duration);
    anyhow::ensure!(
        args.dt > 0.0 && args.dt <= duration,
        "--dt {:e}: a time step is positive and at most the duration ({duration} s): the run would have no step\n  hint: --dt 0.001 (the default)",
        args.dt
    );
    // Refused before the output warning: an aliased run is an error, not a warning about its rows.
    exc.check_nyquist(args.dt)?;
    warn_output_aliasing(exc, args.dt, args.output_every);
    let defaults = SimulationOptions::default();
    let opts = SimulationOptions {
        duration,
        dt: args.dt,
        output_every: args.output_every,
        rho_inf: args.rho_inf.unwrap_or(defaults.rho_inf),
        contact: args.contact.unwrap_or(ContactArg::Unilateral).into(),
        adaptive: args.adaptive,
        ..defaults
    };
    if args.engine == Engine::Rapier {
        refuse_integrator_options(args)?;
        let input = |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| exc.at(t, u, ud, udd);
        let traj =
            seatdyn::analysis::time::rapier::simulate_rapier(sys, &input, duration, args.dt, 8);
        // A measured record that could not be read again explains the run's failure (or voids its success).
        exc.check_read()?;
        for s in traj?.samples {
            sink(s)?;
        }
        return Ok(());
    }
    let bar = super::progress_bar(duration);
    let mut progress = |t: f64| bar.set_position((t * 1000.0) as u64);
    let run = simulate_excited(sys, exc, &opts, &mut progress, sink);
    bar.finish_and_clear();
    Ok(run?)
}

/// rapier has its own contact model and fixed substeps: options of seatdyn's integrator would be
/// ignored, so they are refused.
fn refuse_integrator_options(args: &SimulateArgs) -> anyhow::Result<()> {
    let ignored: Vec<&str> = [
        ("--contact", args.contact.is_some()),
        ("--adaptive", args.adaptive.is_some()),
        ("--rho-inf", args.rho_inf.is_some()),
        ("--output-every", args.output_every != 1),
    ]
    .iter()
    .filter(|(_, given)| *given)
    .map(|(name, _)| *name)
    .collect();
    anyhow::ensure!(
        ignored.is_empty(),
        "--engine rapier does not take {}: they are options of seatdyn's own integrator\n  hint: leave them out, or use --engine seatdyn",
        ignored.join(", ")
    );
    Ok(())
}

/// Warns when keeping every `every`-th step samples the output below twice the excitation's highest
/// frequency: the run itself is resolved, but the rows written alias it.
fn warn_output_aliasing(exc: &Excitations, dt: f64, every: usize) {
    let rate = 1.0 / (dt * every.max(1) as f64);
    if let Some(f) = exc
        .signals()
        .iter()
        .flatten()
        .filter_map(|s| s.highest_frequency_hz())
        .reduce(f64::max)
        .filter(|f| *f > 0.5 * rate)
    {
        eprintln!(
            "warning: --output-every {every}: the rows are written at {rate} Hz, below twice the excitation's {f} Hz: the written history aliases it (the run itself is resolved)\n  hint: --output-every {} or less",
            ((0.5 / (f * dt)).floor() as usize).max(1)
        );
    }
}

/// Where `--record PATH` is written: a bare file name goes into `recordings/` (created when missing), a
/// path with a directory part exactly there (see `seatdyn::output::recording::resolve_path`).
/// A device or FIFO is refused here, before the run: a recording is made whole and renamed into place.
pub fn recording_path(path: &Path) -> anyhow::Result<PathBuf> {
    let placed = seatdyn::output::recording::resolve_path(path, Path::new(""))?;
    seatdyn::output::atomic::ensure_replaceable(&placed)
        .map_err(|e| anyhow::anyhow!("--record: {e}"))?;
    Ok(placed)
}
