//! The bushing element (a coupling's `pitch` component between free bodies) and series elements (a
//! second Kelvin–Voigt element through a massless node), against closed forms and hand-derived matrices.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};
use seatdyn::analysis::time::integrator::{simulate, SimulationOptions};
use seatdyn::analysis::{frequency_response, linearise, modes, Method};

use crate::common::{
    inline_model, inline_system, load_error, sensor, two_bodies, two_body_posture, KN, KP, KT,
    SEAT, TWO_BODY_URDF,
};
use crate::common::{phasor, sine};

type C = Complex<f64>;

const ONE_MASS_URDF: &str = r#"<robot name="one">
  <link name="mass"><inertial><mass value="62.5"/><inertia ixx="1" iyy="1.3" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"#;

/// Tissue (k1, c1) on the mass, a cushion (ks, cs) in series under it.
const TISSUE: (f64, f64) = (6.0e4, 400.0);
const CUSHION: (f64, f64) = (3.6e4, 900.0);

fn series_posture(unilateral: bool) -> String {
    format!(
        "schema: 1\nname: series\nmodel: one.urdf\nroot: {{ link: mass, position: [0, 0, 0.1], free: [z] }}\njoints: {{}}\n\
         supports:\n  seat_pan: {{ input: seat }}\ncouplings:\n  - name: buttock\n    a: {{ link: mass }}\n    b: {{ support: seat_pan }}\n    \
         normal: {{ stiffness: {}, damping: {}, series: {{ stiffness: {}, damping: {} }} }}\n    unilateral: {unilateral}\n\
         inputs:\n  seat: [z]\nsensors:\n  body: {{ link: mass }}\n",
        TISSUE.0, TISSUE.1, CUSHION.0, CUSHION.1
    )
}

/// AM = m Z/(Z + m s²), Z = Z1 Zs/(Z1 + Zs): the closed form of a mass on two Kelvin–Voigt elements in
/// series (Liang & Chiang 2008 eq. 1).
fn series_am(f: f64) -> C {
    let (m, s) = (62.5, C::new(0.0, 2.0 * PI * f));
    let z1 = C::new(TISSUE.0, 0.0) + s * TISSUE.1;
    let zs = C::new(CUSHION.0, 0.0) + s * CUSHION.1;
    let z = z1 * zs / (z1 + zs);
    z * m / (z + s * s * m)
}

#[test]
fn a_series_cushion_matches_its_closed_form() {
    let sys = inline_system(&series_posture(false), ONE_MASS_URDF);
    assert_eq!(sys.model.body_dofs(), 1);
    assert_eq!(sys.model.ndof(), 2, "one body coordinate and one node");
    let lin = linearise(&sys);
    let freqs: Vec<f64> = (1..=300).map(|i| 0.1 * i as f64).collect();
    let frf = frequency_response(&sys.model, &lin, &freqs, &[0], Method::Auto).unwrap();
    let am = frf.find_named("seat:z", "AM_seat_pan_z").unwrap();
    let t = frf.find_named("seat:z", "T_body_z").unwrap();
    for (i, &f) in freqs.iter().enumerate() {
        let exact = series_am(f);
        assert!(
            (am[i] - exact).norm() <= 1e-9 * exact.norm(),
            "AM at {f} Hz: {} vs {exact}",
            am[i]
        );
        let t_exact = exact / 62.5;
        assert!(
            (t[i] - t_exact).norm() <= 1e-9 * t_exact.norm(),
            "T at {f} Hz"
        );
    }
    // The static load is carried through both elements: the weight, with the node at its equilibrium.
    let seat = sys.model.find_support("seat_pan").unwrap();
    assert!((lin.static_forces[seat][1] - 62.5 * 9.80665).abs() < 1e-9);
    // The modes: one underdamped pair and the node's real root, all stable, from the reduced state.
    let m = modes(&lin).expect("modes of a model with a massless node");
    assert_eq!(m.len(), 2, "{m:?}");
    assert!(m.iter().all(|m| m.eigenvalue.re < 0.0));
}

#[test]
fn a_series_cushion_steps_onto_its_frf() {
    let sys = inline_system(&series_posture(false), ONE_MASS_URDF);
    let lin = linearise(&sys);
    let body = sensor(&sys.model, "body");
    let seat = sys.model.find_support("seat_pan").unwrap();
    let f0 = lin.static_forces[seat][1];
    for (f, rho) in [(3.0, 1.0), (6.5, 0.8), (15.0, 1.0)] {
        let frf = frequency_response(&sys.model, &lin, &[f], &[0], Method::Auto).unwrap();
        let opts = SimulationOptions {
            duration: 4.0,
            dt: 1.0 / 4000.0,
            rho_inf: rho,
            ..Default::default()
        };
        let traj = simulate(&sys, &sine(0, f, 0.5, 0.5), &opts, &mut |_| {}).unwrap();
        let input = C::new(0.0, -0.5);
        let am = phasor(&traj, f, 2.0, |s| s.support_forces[seat][1] - f0) / input;
        let t = phasor(&traj, f, 2.0, |s| s.sensor_accelerations[body][1]) / input;
        for (name, sim, lin) in [
            (
                "AM",
                am,
                frf.find_named("seat:z", "AM_seat_pan_z").unwrap()[0],
            ),
            ("T", t, frf.find_named("seat:z", "T_body_z").unwrap()[0]),
        ] {
            let err = (sim - lin).norm() / lin.norm();
            assert!(
                err < 0.005,
                "{name} at {f} Hz (ρ∞ {rho}): stepped {sim:.5}, FRF {lin:.5} ({:.3} %)",
                100.0 * err
            );
        }
    }
}

#[test]
fn a_unilateral_series_contact_lets_go_and_never_pulls() {
    let sys = inline_system(&series_posture(true), ONE_MASS_URDF);
    let opts = SimulationOptions {
        duration: 3.0,
        dt: 1.0 / 2000.0,
        ..Default::default()
    };
    // 1.5 g at 4 Hz: the body leaves the seat for part of every cycle.
    let traj = simulate(&sys, &sine(0, 4.0, 1.5 * 9.80665, 0.5), &opts, &mut |_| {}).unwrap();
    let seat = sys.model.find_support("seat_pan").unwrap();
    let forces: Vec<f64> = traj
        .samples
        .iter()
        .map(|s| s.support_forces[seat][1])
        .collect();
    assert!(
        forces.iter().all(|f| *f >= 0.0),
        "the seat pulled: {:?}",
        forces.iter().cloned().fold(f64::INFINITY, f64::min)
    );
    let lifted = traj
        .samples
        .iter()
        .filter(|s| s.t > 1.0 && s.support_forces[seat][1] == 0.0)
        .count();
    assert!(lifted > 0, "no lift-off at 1.5 g");
    assert!(traj
        .samples
        .iter()
        .all(|s| s.q.iter().all(|x| x.is_finite())));
}

#[test]
fn an_undamped_bushing_conserves_energy() {
    let sys = inline_system(&two_bodies(9.80665, 0.0), TWO_BODY_URDF);
    let opts = SimulationOptions {
        duration: 1.5,
        dt: 1.0 / 4000.0,
        rho_inf: 1.0,
        ..Default::default()
    };
    // Shake for 0.3 s, then hold the seat still and watch the energy.
    let excite = sine(0, 6.0, 4.0, 0.1);
    let input = |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
        excite(t.min(0.3), u, ud, udd);
        if t > 0.3 {
            ud.iter_mut().chain(udd.iter_mut()).for_each(|x| *x = 0.0);
        }
    };
    let traj = simulate(&sys, &input, &opts, &mut |_| {}).unwrap();
    let energy =
        |s: &seatdyn::analysis::time::trajectory::Sample| sys.energy(&s.q, &s.qd, &s.u, &s.ud).0;
    let after: Vec<_> = traj.samples.iter().filter(|s| s.t >= 0.5).collect();
    let e0 = energy(after[0]);
    assert!(e0.kinetic > 1e-3, "the bodies must move: {e0:?}");
    let worst = after
        .iter()
        .map(|s| (energy(s).total() - e0.total()).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-6 * (e0.kinetic + e0.elastic).max(1.0),
        "energy drifts by {worst:e} J of {e0:?}"
    );
}

#[test]
fn a_bushing_between_two_free_bodies_has_the_hand_derived_stiffness() {
    let sys = inline_system(&two_body_posture(), TWO_BODY_URDF);
    let names: Vec<&str> = sys.model.dofs.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["a_x", "a_z", "a_pitch", "b_x", "b_z", "b_pitch"]);
    assert!((sys.model.total_mass() - 30.0).abs() < 1e-12);
    let lin = linearise(&sys);
    // P − a0 = (−0.05, −0.15), P − b0 = (0.05, 0.15); R(θ)[x, z] = [cx + sz, −sx + cz] turns r by
    // ∂/∂θ = (r_z, −r_x) at θ = 0. d = P_a − P_b; shear along x, normal along z (b's axes, unturned).
    let (ra, rb) = ([-0.05, -0.15], [0.05, 0.15]);
    let jx = [1.0, 0.0, ra[1], -1.0, 0.0, -rb[1]];
    let jz = [0.0, 1.0, -ra[0], 0.0, -1.0, rb[0]];
    let jp = [0.0, 0.0, 1.0, 0.0, 0.0, -1.0];
    let mut k = DMatrix::from_fn(6, 6, |i, j| {
        KT * jx[i] * jx[j] + KN * jz[i] * jz[j] + KP * jp[i] * jp[j]
    });
    for (d, ks) in SEAT.iter().enumerate() {
        k[(3 + d, 3 + d)] += ks;
    }
    let err = (&lin.k - &k).amax() / k.amax();
    assert!(
        err < 1e-12,
        "K differs by {err:e}:\nengine {}\nhand {}",
        lin.k,
        k
    );
    // The mass matrix is the two bodies' own, uncoupled (frames at the centres of mass).
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        10.0, 10.0, 0.4, 20.0, 20.0, 0.9,
    ]));
    assert!((&lin.m - &m).amax() < 1e-12);
}

#[test]
fn a_pitch_only_bushing_is_a_torsional_spring() {
    let posture = "schema: 1\nname: torsion\nmodel: one.urdf\ngravity: 0\nroot: { link: mass, position: [0, 0, 0.3], free: [pitch] }\n\
                   joints: {}\nsupports:\n  seat_pan: { input: seat }\ncouplings:\n  - name: bushing\n    a: { link: mass }\n    \
                   b: { support: seat_pan }\n    pitch: { stiffness: 250, damping: 0.5 }\ninputs:\n  seat: [pitch]\nsensors:\n  body: { link: mass }\n";
    let sys = inline_system(posture, ONE_MASS_URDF);
    let m = modes(&linearise(&sys)).unwrap();
    let (k, c, i) = (250.0_f64, 0.5, 1.3);
    let f0 = (k / i).sqrt() / (2.0 * PI);
    assert!(
        (m[0].undamped_frequency_hz - f0).abs() < 1e-9 * f0,
        "{} vs {f0}",
        m[0].undamped_frequency_hz
    );
    let zeta = c / (2.0 * (k * i).sqrt());
    assert!((m[0].damping_ratio - zeta).abs() < 1e-9);
}

#[test]
fn bad_bushings_series_and_roots_are_refused_with_the_line() {
    let undamped = series_posture(false)
        .replace("damping: 400", "damping: 0")
        .replace("damping: 900", "damping: 0");
    let e = load_error(&undamped, ONE_MASS_URDF);
    assert!(
        e.contains("posture.yaml:12") && e.contains("no dynamics"),
        "{e}"
    );
    let on_pitch = two_body_posture().replace(
        "pitch: { stiffness: 300, damping: 0 }",
        "pitch: { stiffness: 300, series: { stiffness: 1, damping: 1 } }",
    );
    let e = load_error(&on_pitch, TWO_BODY_URDF);
    assert!(e.contains("normal` and `shear` only"), "{e}");
    let unlisted = two_body_posture().replace(
        "  - { link: b, position: [0.0, 0, 0.3], free: [x, z, pitch] }\n",
        "",
    );
    let e = load_error(&unlisted, TWO_BODY_URDF);
    assert!(
        e.contains("`b` has no parent joint and is not placed"),
        "{e}"
    );
    let twice = two_body_posture().replace("link: b, position", "link: a, position");
    assert!(load_error(&twice, TWO_BODY_URDF).contains("listed twice"));
    let both =
        two_body_posture().replace("roots:", "root: { link: a, position: [0, 0, 0] }\nroots:");
    assert!(load_error(&both, TWO_BODY_URDF).contains("both `root` and `roots`"));
    let single = series_posture(false).replace("root: {", "roots:\n  - {");
    let m = inline_model(&single, ONE_MASS_URDF);
    assert_eq!(
        m.dofs[0].name, "mass_z",
        "free bodies are named by their link"
    );
}
