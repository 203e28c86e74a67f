//! `seatdyn modes`: vibration modes of the linearised posture, damped (the state space's eigenvalues) or
//! undamped (`--undamped`: √eig(K, M)/2π, the natural frequencies the papers quote).

use std::path::PathBuf;

use anyhow::Context;
use seatdyn::analysis::linear::modes::{stiffness_asymmetry, undamped_modes};
use seatdyn::analysis::{linearise, modes};
use seatdyn::output::guard::ReadFiles;
use seatdyn::output::modes_csv::{
    write_modes_csv, write_shapes_csv, write_undamped_csv, write_undamped_shapes_csv,
};

/// Vibration modes of the posture linearised about its static equilibrium.
///
/// Damped (the default): the eigenvalues λ of the state space (damping and series nodes included), one
/// row per mode, `mode,frequency_hz,damping_ratio,undamped_frequency_hz`, ascending by |λ|:
/// `frequency_hz` = Im λ/2π (the damped frequency; 0 for an overdamped, real λ), `damping_ratio` =
/// −Re λ/|λ| (1 when overdamped), `undamped_frequency_hz` = |λ|/2π (for an overdamped λ not a natural
/// frequency but its decay rate over 2π).
///
/// `--undamped`: the conservative modes K φ = ω² M φ (damping left out, series nodes condensed out
/// statically), `mode,frequency_hz,omega_squared_per_s2` with `frequency_hz` = √ω²/2π (negative,
/// −√|ω²|/2π, where ω² < 0: statically unstable), the natural frequencies the published models quote.
#[derive(clap::Args, Debug)]
pub struct ModesArgs {
    /// The posture file (YAML, schema 1).
    pub posture: PathBuf,
    /// Output CSV (written atomically); stdout when omitted.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// List the undamped modes √eig(K, M)/2π instead of the damped eigenvalues.
    #[arg(long)]
    pub undamped: bool,
    /// Also write mode shapes to this CSV: damped `mode,dof,magnitude,phase_deg,real,imag` (largest
    /// component 1); undamped `mode,dof,amplitude`, mass-normalised (φᵀMφ = 1).
    #[arg(long)]
    pub shapes: Option<PathBuf>,
    /// Write a Rerun recording animating each damped mode shape (`.rrd`): a bare file name goes into
    /// `recordings/` (created when missing), a path with a directory part is written exactly there.
    #[arg(long, conflicts_with = "undamped")]
    pub record: Option<PathBuf>,
    /// Mode-shape amplitude in the recording: the largest coordinate's excursion (m or rad).
    #[arg(long, default_value_t = 0.05)]
    pub scale: f64,
}

/// Runs `seatdyn modes`.
pub fn run(args: &ModesArgs) -> anyhow::Result<()> {
    let sys = super::load_system(&args.posture)?;
    let record = args
        .record
        .as_deref()
        .map(super::simulate::recording_path)
        .transpose()?;
    let outputs = [&args.output, &args.shapes, &record];
    super::refuse_inputs(
        &ReadFiles::of_model(&sys.model),
        outputs.iter().filter_map(|p| p.as_deref()),
    )?;
    let lin = linearise(&sys);
    if args.undamped {
        return run_undamped(args, &sys, &lin);
    }
    seatdyn::analysis::linear::stability::check_stability(&sys.model, &lin)?;
    let modes =
        modes(&lin).context("the mass matrix is singular or the eigenvalue iteration failed")?;
    super::write_output(args.output.as_deref(), |w| write_modes_csv(&modes, w))?;
    if let Some(path) = &args.shapes {
        super::write_output(Some(path), |w| write_shapes_csv(&sys.model, &modes, w))?;
    }
    if let Some(path) = &record {
        // Two cycles of 24 frames per mode: smooth enough to read, small enough to share.
        super::write_recording(path, |p| {
            seatdyn::output::recording::record_modes(&sys, &modes, p, 2, 24, args.scale)
        })?;
    }
    Ok(())
}

/// `--undamped`: the conservative modes; an unstable posture is reported (negative frequencies), not
/// refused, since that is what its stiffness says.
fn run_undamped(
    args: &ModesArgs,
    sys: &seatdyn::mechanics::System,
    lin: &seatdyn::analysis::LinearModel,
) -> anyhow::Result<()> {
    let modes = undamped_modes(lin)
        .with_context(|| format!("{}: no undamped modes", args.posture.display()))?;
    let asym = stiffness_asymmetry(lin);
    if asym > 1e-9 {
        eprintln!(
            "note: the linearised stiffness is not symmetric (‖K − Kᵀ‖/‖K‖ = {asym:.2e}: non-conservative \
             forces); the undamped modes use its symmetric part"
        );
    }
    if let Some(m) = modes.iter().find(|m| m.omega_squared < 0.0) {
        eprintln!(
            "note: ω² < 0 ({:.3} Hz is negative): the posture is statically unstable in that shape",
            m.frequency_hz
        );
    }
    super::write_output(args.output.as_deref(), |w| write_undamped_csv(&modes, w))?;
    if let Some(path) = &args.shapes {
        super::write_output(Some(path), |w| {
            write_undamped_shapes_csv(&sys.model, &modes, w)
        })?;
    }
    Ok(())
}
