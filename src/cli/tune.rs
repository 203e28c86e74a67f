//! `seatdyn tune`: Ziegler–Nichols gains of a PID actuator from the ultimate gain and period of its
//! linear closed loop (docs/control.md).

use std::path::PathBuf;

use anyhow::Context;
use seatdyn::analysis::linear::tune::{
    find_actuator, is_pid, retuned_text, ultimate, Rule, TuneError,
};
use seatdyn::model::Model;
use seatdyn::output::guard::ReadFiles;

/// A Ziegler–Nichols rule.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum RuleArg {
    /// K_P = 0.6 K_u, T_i = T_u/2, T_d = T_u/8.
    Classic,
    /// K_P = 0.7 K_u, T_i = 0.4 T_u, T_d = 0.15 T_u.
    Pessen,
    /// K_P = 0.2 K_u, T_i = T_u/2, T_d = T_u/3.
    NoOvershoot,
}

/// Ziegler–Nichols PID gains of one actuator: the ultimate gain K_u (the smallest P gain at which the
/// linear closed loop's rightmost pole reaches the imaginary axis) and period T_u, then the rule's gains.
#[derive(clap::Args, Debug)]
pub struct TuneArgs {
    /// The posture file (YAML, schema 1) with the actuator.
    pub posture: PathBuf,
    /// The actuator to tune (a `pid` controller).
    #[arg(long)]
    pub actuator: String,
    /// The tuning rule.
    #[arg(long, value_enum, default_value = "classic")]
    pub rule: RuleArg,
    /// Write the posture with the tuned gains here (atomically; never the input file).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Runs `seatdyn tune`.
pub fn run(args: &TuneArgs) -> anyhow::Result<()> {
    let model = Model::load(&args.posture)?;
    super::refuse_inputs(&ReadFiles::of_model(&model), args.output.as_deref())?;
    if let Some(out) = &args.output {
        same_folder(&args.posture, out)?;
    }
    let index = find_actuator(&model, &args.actuator)?;
    if !is_pid(&model, index) {
        return Err(TuneError::NotPid(args.actuator.clone()).into());
    }
    let rule = match args.rule {
        RuleArg::Classic => Rule::Classic,
        RuleArg::Pessen => Rule::Pessen,
        RuleArg::NoOvershoot => Rule::NoOvershoot,
    };
    let u = ultimate(&model, index)
        .with_context(|| format!("{}: actuator `{}`", args.posture.display(), args.actuator))?;
    let g = rule.gains(u.gain, u.period);
    say!("actuator,rule,ku,omega_u_rad_s,tu_s,kp,ti_s,td_s")?;
    say!(
        "{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
        args.actuator,
        rule.as_str(),
        u.gain,
        u.omega,
        u.period,
        g.kp,
        g.ti,
        g.td
    )?;
    if let Some(out) = &args.output {
        let text = std::fs::read_to_string(&args.posture)
            .with_context(|| format!("cannot read {}", args.posture.display()))?;
        let provenance = format!(
            "kp, ti, td tuned by seatdyn tune (Ziegler–Nichols {} rule on the linear closed loop: K_u = {:.6e}, T_u = {:.6e} s)",
            rule.as_str(),
            u.gain,
            u.period
        );
        let tuned = retuned_text(&text, index, g, &provenance)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.posture.display()))?;
        super::write_output(Some(out), |w| w.write_all(tuned.as_bytes()))?;
        eprintln!("tuned posture written to {}", out.display());
    }
    Ok(())
}

/// The posture's `model:` path is relative to it, and is copied as written: the tuned posture must sit in
/// the same folder to find its URDF.
fn same_folder(input: &std::path::Path, output: &std::path::Path) -> anyhow::Result<()> {
    let folder = |p: &std::path::Path| {
        let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
        std::fs::canonicalize(parent.unwrap_or(std::path::Path::new(".")))
    };
    let (a, b) = (
        folder(input)?,
        folder(output).with_context(|| format!("cannot write {}", output.display()))?,
    );
    anyhow::ensure!(
        a == b,
        "-o {}: write the tuned posture next to {} (its `model:` path is relative to the posture's folder and is copied as it is)",
        output.display(),
        input.display()
    );
    Ok(())
}
