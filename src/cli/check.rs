//! `seatdyn check`: load and validate a posture, print its coordinates, masses and static support loads.

use std::path::PathBuf;

use seatdyn::analysis::linear::linearisation::LinearModel;
use seatdyn::analysis::linearise;
use seatdyn::mechanics::System;
use seatdyn::model::DofKind;

/// Load a posture, validate it, and show what the engine sees.
///
/// Prints the generalised coordinates, body masses, the static equilibrium and the static force each
/// support exerts on the body (seat frame, N: x forward, z up). Exits with status 2 and a message naming
/// the file and line when the posture or its URDF is invalid.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The posture file (YAML, schema 1).
    pub posture: PathBuf,
    /// Print `{"dofs", "total_mass_kg", "support_loads_n": {support: {"x", "z"}}, "joints_outside_limits":
    /// [{"joint", "where", "value", "lower", "upper"}]}` as JSON instead (values in rad or m).
    #[arg(long)]
    pub json: bool,
}

/// Runs `seatdyn check`.
pub fn run(args: &CheckArgs) -> anyhow::Result<()> {
    let sys = super::load_system(&args.posture)?;
    let lin = linearise(&sys);
    // `check` describes the posture: an unstable one is still described, and said to be unstable.
    if let Err(e) = seatdyn::analysis::linear::stability::check_stability(&sys.model, &lin) {
        eprintln!("warning: {e}");
    }
    seatdyn::output::finite::ensure_finite(
        &(&lin.static_forces, sys.model.total_mass(), &sys.equilibrium),
        &args.posture.display().to_string(),
        "the posture's masses, lengths or stiffnesses are far out of range",
    )?;
    if args.json {
        let json = seatdyn::output::check::check_json(&sys, &lin);
        say!("{}", serde_json::to_string_pretty(&json)?)?;
    } else {
        print_report(&sys, &lin)?;
    }
    Ok(())
}

fn print_report(sys: &System, lin: &LinearModel) -> anyhow::Result<()> {
    let m = &sys.model;
    let weight = m.total_mass() * m.gravity;
    say!("posture   {} ({})", m.name, m.posture_file.display())?;
    let is_control = |d: &seatdyn::model::Dof| matches!(d.kind, DofKind::Control { .. });
    let states = m.dofs.iter().filter(|d| is_control(d)).count();
    let nodes = m.ndof() - m.body_dofs() - states;
    let plural = |k: usize| if k == 1 { "" } else { "s" };
    let mut nodes = match nodes {
        0 => String::new(),
        k => format!(" + {k} series node{}", plural(k)),
    };
    if states > 0 {
        nodes += &format!(" + {states} controller state{}", plural(states));
    }
    say!(
        "model     {} — {} bodies, {} degrees of freedom{nodes}, {:.2} kg",
        m.urdf_file.display(),
        m.bodies.len(),
        m.body_dofs(),
        m.total_mass()
    )?;
    say!("preload   {:?}", m.preload)?;
    say!("\ncoordinates (equilibrium; posture)")?;
    for (i, d) in m.dofs.iter().enumerate() {
        let (eq, p, unit) = if is_control(d) {
            // A lagged force (N) or a displacement's integral (m·s).
            let unit = if d.name.ends_with(".force") {
                "N"
            } else {
                "m·s"
            };
            (sys.equilibrium[i], m.posture[i], unit)
        } else if d.is_angle() {
            (
                sys.equilibrium[i].to_degrees(),
                m.posture[i].to_degrees(),
                "deg",
            )
        } else {
            (sys.equilibrium[i], m.posture[i], "m")
        };
        say!("  {:<16} {:>10.4} {unit:<3} ({p:.4})", d.name, eq)?;
    }
    say!("\nbodies")?;
    for b in &m.bodies {
        say!(
            "  {:<16} {:>8.3} kg   iyy {:.4} kg·m²",
            b.name,
            b.mass,
            b.iyy
        )?;
    }
    say!("\nstatic support loads (force on the body, seat frame)")?;
    for (s, f) in m.supports.iter().zip(&lin.static_forces) {
        let share = if weight > 0.0 {
            100.0 * f[1] / weight
        } else {
            0.0
        };
        say!(
            "  {:<16} x {:>9.2} N   z {:>9.2} N   ({share:.1} % of the weight)",
            s.name,
            f[0],
            f[1]
        )?;
    }
    say!(
        "\nequilibrium residual {:.2e} N",
        LinearModel::equilibrium_residual(sys)
    )?;
    Ok(())
}
