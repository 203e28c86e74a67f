//! `seatdyn`: the command-line tool. Thin: parses arguments, calls the library, renders errors.

#[macro_use]
mod cli;

use clap::{Parser, Subcommand};

/// Simulate the seated human body under whole-body vibration.
///
/// A posture file (YAML) names an occupant body (URDF), its posture, springs, supports, inputs and
/// sensors. Start with `seatdyn check POSTURE`, then `seatdyn frf POSTURE -o frf.csv` and
/// `seatdyn modes POSTURE`. Axes are ISO 2631-1 basicentric (x forward, z up), units SI, frequencies Hz.
#[derive(Parser, Debug)]
#[command(name = "seatdyn", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Load and validate a posture; print coordinates, masses and static support loads.
    Check(cli::check::CheckArgs),
    /// Frequency responses: transmissibility, apparent mass and impedance for every input.
    Frf(cli::frf::FrfArgs),
    /// Vibration modes (damped natural frequencies, damping ratios).
    Modes(cli::modes::ModesArgs),
    /// Step the nonlinear body in time under seat, backrest and floor excitation.
    Simulate(cli::simulate::SimulateArgs),
    /// ISO 2631-1 evaluation of a measured or simulated record.
    Exposure(cli::exposure::ExposureArgs),
    /// Export a posture to MuJoCo MJCF (`--mjcf OUT.xml`) at its static equilibrium.
    Export(cli::export::ExportArgs),
    /// Check the postures against the biodynamic targets (exit 0 all pass, 1 some fail, 2 error).
    #[command(after_help = "Examples:
  seatdyn validate                                   # every postures/*.yaml, table on stdout
  seatdyn validate --dataset data/biodynamics/curves --report report   # + curves, report/index.md, SVGs
  seatdyn validate postures/normal-no-backrest.yaml --variants 10000 \\
      --vary 'joints.*=±20' --vary 'couplings.*=±20' --seed 1 --report mc  # Monte Carlo sensitivity
  seatdyn validate ... --variants 10000 --shard 3/16 --report part3   # one array job; then `seatdyn merge`
Checks and formats: docs/validation.md, docs/batches.md.")]
    Validate(cli::validate::ValidateArgs),
    /// Fit stiffness/damping values to biodynamic targets; write a new, annotated posture.
    #[command(
        after_help = "Example (the fit of the shipped occupant, models/README.md):
  seatdyn fit postures/normal-no-backrest.yaml --target am_normalised_1dof --target stht_peak_hz=5.0 \\
      --param couplings.ischial.normal.stiffness=1e4:3e5 --param couplings.ischial.normal.damping=100:5000 \\
      --param joints.visc_z.stiffness=1e3:1e5 --starts 6 -o fitted.yaml
Targets, cost and output: docs/fit.md."
    )]
    Fit(cli::fit::FitArgs),
    /// Compare postures: one CSV row of features each, optionally an SVG of AM and STHT.
    #[command(after_help = "Example:
  seatdyn compare postures/normal-*.yaml postures/driving-hands-wheel.yaml -o compare.csv --plot compare.svg
Columns and the spectrum format: docs/compare.md.")]
    Compare(cli::compare::CompareArgs),
    /// A vehicle on a road at a speed, every sensor judged by ISO 2631-1; roads × speeds sweep.
    #[command(after_help = "Examples:
  seatdyn ride postures/vehicles/quarter-car.yaml --road iso8608:C --speed 20 --spectral
  seatdyn ride postures/vehicles/half-car.yaml --road iso8608:D --speed 25 --duration 600 --seed 1 \\
      --exposure-h 8 --json ride.json
  seatdyn ride postures/vehicles/half-car.yaml --road bump:height=0.05,length=0.5 --speed 5
  seatdyn ride postures/vehicles/half-car.yaml --road A,B,C,D --speed 10:40:5 --spectral --report sweep
  seatdyn ride ... --shard 2/4 --report part2      # one array task; then `seatdyn merge part* -o sweep`
Roads, methods and outputs: docs/ride.md.")]
    Ride(cli::ride::RideArgs),
    /// Merge the shards of a `validate --variants … --shard K/N` study or a `ride` sweep into one.
    #[command(after_help = "Example:
  seatdyn merge part1 part2 part3 -o study    # the --report directories of shards 1/3, 2/3, 3/3
Files: docs/batches.md, docs/ride.md.")]
    Merge(cli::batch::MergeArgs),
    /// Ziegler–Nichols PID gains of an actuator from its linear closed loop's ultimate gain and period.
    #[command(after_help = "Example:
  seatdyn tune postures/vehicles/quarter-car-active.yaml --actuator active --rule classic -o tuned.yaml
Controllers and the rules: docs/control.md.")]
    Tune(cli::tune::TuneArgs),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    // SIGINT, SIGTERM, SIGHUP: remove the hidden temporary files of the writes in flight, so an
    // interrupted run leaves no half-written file behind (the destinations are untouched), then exit as
    // a shell expects of an interrupted command.
    let _ = ctrlc::set_handler(|| {
        seatdyn::output::atomic::remove_temporaries();
        std::process::exit(130);
    });
    let result = match &cli.command {
        Command::Check(a) => cli::check::run(a),
        Command::Frf(a) => cli::frf::run(a),
        Command::Modes(a) => cli::modes::run(a),
        Command::Simulate(a) => cli::simulate::run(a),
        Command::Exposure(a) => cli::exposure::run(a),
        Command::Export(a) => cli::export::run(a),
        Command::Validate(a) => cli::validate::run(a),
        Command::Fit(a) => cli::fit::run(a),
        Command::Compare(a) => cli::compare::run(a),
        Command::Ride(a) => cli::ride::run(a),
        Command::Merge(a) => cli::batch::merge(a),
        Command::Tune(a) => cli::tune::run(a),
    };
    // Output still buffered goes now, so that a full device is reported rather than lost.
    let result = result.and_then(|()| {
        use std::io::Write as _;
        std::io::stdout().flush().map_err(cli::stdout_error)
    });
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // As Unix tools that die of SIGPIPE: silent, status 128 + 13.
        Err(e) if cli::is_broken_pipe(&e) => std::process::ExitCode::from(141),
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
