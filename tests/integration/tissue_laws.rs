//! The tissue laws of the occupant's contacts: the slip damper in series (f = F·tanh(c·v/F)), whose
//! small-amplitude limit is the linear model and which only dissipates, and the Maxwell branch (a damper
//! in series), which carries no static load.

use nalgebra::Complex;
use seatdyn::analysis::time::integrator::{simulate, SimulationOptions};
use seatdyn::analysis::{frequency_response, linearise, Method};
use seatdyn::mechanics::System;

use crate::common::{inline_system, system};
use crate::common::{phasor, sine};

const ONE_MASS_URDF: &str = r#"<robot name="one">
  <link name="mass"><inertial><mass value="62.5"/><inertia ixx="1" iyy="1.3" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"#;

/// A standard-linear-solid contact: the tissue (k1, c1) in series with a spring ks parallel to a slip
/// damper (cs, slip force `slip`; none: linear).
fn sls_posture(slip: Option<f64>) -> String {
    let slip = slip.map_or(String::new(), |f| format!(", slip_force: {f}"));
    format!(
        "schema: 1\nname: sls\nmodel: one.urdf\nroot: {{ link: mass, position: [0, 0, 0.1], free: [z] }}\njoints: {{}}\n\
         supports:\n  seat_pan: {{ input: seat }}\ncouplings:\n  - name: buttock\n    a: {{ link: mass }}\n    b: {{ support: seat_pan }}\n    \
         normal: {{ stiffness: 60000, damping: 300, series: {{ stiffness: 40000, damping: 20000{slip} }} }}\n\
         inputs:\n  seat: [z]\nsensors:\n  body: {{ link: mass }}\n"
    )
}

/// Steady-state AM phasor of a seat sine of acceleration amplitude `amp` at `f` Hz.
fn stepped_am(sys: &System, f: f64, amp: f64) -> Complex<f64> {
    let seat = sys.model.find_support("seat_pan").unwrap();
    let f0 = linearise(sys).static_forces[seat][1];
    let opts = SimulationOptions {
        duration: 4.0,
        dt: 1.0 / 4000.0,
        ..Default::default()
    };
    let traj = simulate(sys, &sine(0, f, amp, 0.5), &opts, &mut |_| {}).unwrap();
    phasor(&traj, f, 2.0, |s| s.support_forces[seat][1] - f0) / Complex::new(0.0, -amp)
}

#[test]
fn a_slip_damper_at_small_amplitude_is_the_linear_model() {
    let slip = inline_system(&sls_posture(Some(40.0)), ONE_MASS_URDF);
    let linear = inline_system(&sls_posture(None), ONE_MASS_URDF);
    let freqs = [2.0, 5.0, 9.0];
    let frf = |s: &System| {
        let lin = linearise(s);
        let r = frequency_response(&s.model, &lin, &freqs, &[0], Method::Auto).unwrap();
        r.find_named("seat:z", "AM_seat_pan_z").unwrap().to_vec()
    };
    let (a, b) = (frf(&slip), frf(&linear));
    for i in 0..freqs.len() {
        // The law's slope at zero rate is c: the linearisation is the linear element's, to rounding.
        assert!(
            (a[i] - b[i]).norm() <= 1e-12 * b[i].norm(),
            "{} Hz",
            freqs[i]
        );
    }
    // Stepped at 0.002 m/s² the slider moves at micrometres per second, far below F/c = 2 mm/s: the
    // nonlinear body rides on the linear FRF. At 3 m/s² it slips and the response leaves it.
    for (i, &f) in freqs.iter().enumerate() {
        let small = stepped_am(&slip, f, 0.002);
        let err = (small - a[i]).norm() / a[i].norm();
        assert!(err < 0.005, "{f} Hz: stepped {small:.4}, FRF {:.4}", a[i]);
    }
    let large = stepped_am(&slip, 5.0, 3.0);
    assert!(
        (large - a[1]).norm() / a[1].norm() > 0.05,
        "at 3 m/s² the slip damper should change the response: {large:.3} vs {:.3}",
        a[1]
    );
}

#[test]
fn a_slip_damper_dissipates_what_the_seat_puts_in_and_never_generates_energy() {
    let sys = inline_system(&sls_posture(Some(40.0)), ONE_MASS_URDF);
    let seat = sys.model.find_support("seat_pan").unwrap();
    let f = 5.0;
    let opts = SimulationOptions {
        duration: 4.0,
        dt: 1.0 / 8000.0,
        ..Default::default()
    };
    let traj = simulate(&sys, &sine(0, f, 3.0, 0.5), &opts, &mut |_| {}).unwrap();
    // Over whole periods in the steady state the stored energy returns to its value, so the work the seat
    // does on the body (its force times its velocity, from the dynamics) equals what the dampers
    // dissipate (from their laws). Every instant dissipates (never a negative power).
    let (t0, periods) = (2.0, 10.0);
    let t1 = t0 + periods / f;
    let (mut work, mut dissipated) = (0.0, 0.0);
    let window: Vec<_> = traj
        .samples
        .iter()
        .filter(|s| s.t >= t0 - 1e-12 && s.t <= t1 + 1e-12)
        .collect();
    let power = |s: &seatdyn::analysis::time::trajectory::Sample| {
        let (_, p) = sys.energy(&s.q, &s.qd, &s.u, &s.ud);
        assert!(p >= 0.0, "negative dissipation {p} W at t = {}", s.t);
        // The seat moves the body through the support: force on the body times the seat's velocity.
        (s.support_forces[seat][1] * s.ud[0], p)
    };
    for pair in window.windows(2) {
        let dt = pair[1].t - pair[0].t;
        let (w0, d0) = power(pair[0]);
        let (w1, d1) = power(pair[1]);
        work += 0.5 * (w0 + w1) * dt;
        dissipated += 0.5 * (d0 + d1) * dt;
    }
    assert!(
        dissipated > 0.0 && work > 0.0,
        "work {work} J, dissipated {dissipated} J"
    );
    assert!(
        (work - dissipated).abs() < 0.02 * dissipated,
        "work in {work:.5} J vs dissipated {dissipated:.5} J over {periods} periods"
    );
}

#[test]
fn a_damper_in_series_carries_no_static_load() {
    // The occupant's backrest shear is back tissue on a viscous slip interface: statically the interface
    // has crept, so the whole weight goes to the other contacts, and the supports still balance gravity.
    let sys = system("postures/normal-backrest-20.yaml");
    let lin = linearise(&sys);
    let weight = sys.model.total_mass() * sys.model.gravity;
    let total: [f64; 2] = lin
        .static_forces
        .iter()
        .fold([0.0, 0.0], |a, f| [a[0] + f[0], a[1] + f[1]]);
    assert!(total[0].abs() < 1e-9 * weight, "x: {} N", total[0]);
    assert!(
        (total[1] - weight).abs() < 1e-9 * weight,
        "z: {} N vs {weight} N",
        total[1]
    );
    let e = sys.static_evaluation(&sys.equilibrium);
    for name in ["lumbar_back", "thoracic_back"] {
        let c = sys
            .model
            .couplings
            .iter()
            .position(|c| c.name == name)
            .unwrap();
        let shear = e.couplings[c].shear_force;
        assert!(shear.abs() < 1e-6, "{name}: static shear {shear} N");
    }
}

#[test]
fn bad_slip_laws_are_refused_with_the_line() {
    let no_damping = sls_posture(Some(40.0)).replace("damping: 20000", "damping: 0");
    let e = crate::common::load_error(&no_damping, ONE_MASS_URDF);
    assert!(
        e.contains("posture.yaml:12") && e.contains("needs `damping`"),
        "{e}"
    );
    let negative = sls_posture(Some(-1.0));
    let e = crate::common::load_error(&negative, ONE_MASS_URDF);
    assert!(e.contains("slip_force -1 must be finite and > 0"), "{e}");
    let nothing = sls_posture(None).replace("stiffness: 40000, damping: 20000", "stiffness: 0");
    let e = crate::common::load_error(&nothing, ONE_MASS_URDF);
    assert!(e.contains("passes no force"), "{e}");
}

#[test]
fn modal_superposition_over_the_reduced_state_is_the_direct_solve() {
    // The occupant's tissue chains add massless nodes: the modal FRF runs over [δq; δq̇ of the massive
    // coordinates] with the nodes' force map, and must agree with the direct complex solve.
    crate::common::assert_modal_matches_direct(&system("postures/normal-backrest-20.yaml"), 80);
}
