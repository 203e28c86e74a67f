//! `seatdyn export`: write a posture (at its static equilibrium) in another engine's format.

use std::path::PathBuf;

use anyhow::Context;
use seatdyn::output::atomic::write_atomic;
use seatdyn::output::guard::ReadFiles;
use seatdyn::output::mjcf::{to_mjcf, MjcfOptions};

/// Export a posture for another engine (MuJoCo MJCF), at its static equilibrium.
///
/// Couplings become pairs of spatial tendons and supports heavy platform bodies; see
/// src/output/mjcf.rs and docs/performance.md for what is approximate.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The posture file (YAML, schema 1).
    pub posture: PathBuf,
    /// Write MuJoCo MJCF to this file.
    #[arg(long)]
    pub mjcf: PathBuf,
    /// MJCF time step (s).
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
}

/// Runs `seatdyn export`.
pub fn run(args: &ExportArgs) -> anyhow::Result<()> {
    let sys = super::load_system(&args.posture)?;
    super::refuse_inputs(&ReadFiles::of_model(&sys.model), [args.mjcf.as_path()])?;
    let text = to_mjcf(&sys, &MjcfOptions { timestep: args.dt })
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.posture.display()))?;
    write_atomic(&args.mjcf, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("cannot write {}", args.mjcf.display()))
}
