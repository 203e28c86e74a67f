//! Small models whose responses are known in closed form: the FRFs must agree to round-off.

use std::f64::consts::PI;

use nalgebra::Complex;
use seatdyn::analysis::linear::modes::undamped_modes;
use seatdyn::analysis::{frequency_response, linearise, modes, Method};
use seatdyn::mechanics::System;

use crate::common::{inline_model, inline_system, two_mass};

type C = Complex<f64>;

const ONE_MASS_URDF: &str = r#"<robot name="one">
  <link name="mass"><inertial><mass value="62.5"/><inertia ixx="1" iyy="1.3" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"#;

const ONE_MASS_POSTURE: &str = "schema: 1\nname: one-dof\nmodel: one.urdf\nroot: { link: mass, position: [0, 0, 0.1], free: [z] }\njoints: {}\nsupports:\n  seat_pan: { input: seat }\ncouplings:\n  - name: cushion\n    a: { link: mass }\n    b: { support: seat_pan }\n    normal: { stiffness: 6.0e4, damping: 1.1e3 }\ninputs:\n  seat: [z]\nsensors:\n  body: { link: mass }\n";

fn grid() -> Vec<f64> {
    (1..=200).map(|i| 0.1 * i as f64).collect()
}

fn rel_err(a: C, b: C) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

#[test]
fn base_excited_mass_spring_damper_matches_the_closed_form() {
    let (m, k, c) = (62.5, 6.0e4, 1.1e3);
    let sys = inline_system(ONE_MASS_POSTURE, ONE_MASS_URDF);
    let lin = linearise(&sys);
    let freqs = grid();
    for method in [Method::Modal, Method::Direct] {
        let frf = frequency_response(&sys.model, &lin, &freqs, &[0], method).unwrap();
        let t = frf.find_named("seat:z", "T_body_z").unwrap();
        let am = frf.find_named("seat:z", "AM_seat_pan_z").unwrap();
        let dpmi = frf.find_named("seat:z", "DPMI_seat_pan_z").unwrap();
        for (i, f) in freqs.iter().enumerate() {
            let w = 2.0 * PI * f;
            let num = C::new(k, w * c);
            let t_exact = num / C::new(k - w * w * m, w * c);
            assert!(
                rel_err(t[i], t_exact) < 1e-12,
                "{method:?} T at {f} Hz: {} vs {t_exact}",
                t[i]
            );
            assert!(
                rel_err(am[i], t_exact * m) < 1e-11,
                "{method:?} AM at {f} Hz"
            );
            assert!(
                rel_err(dpmi[i], t_exact * m * C::new(0.0, w)) < 1e-11,
                "{method:?} DPMI at {f} Hz"
            );
        }
    }
}

#[test]
fn the_static_seat_load_of_a_held_posture_is_the_weight() {
    let sys = inline_system(ONE_MASS_POSTURE, ONE_MASS_URDF);
    let lin = linearise(&sys);
    assert!((lin.static_forces[0][1] - 62.5 * 9.80665).abs() < 1e-9);
    assert!(lin.static_forces[0][0].abs() < 1e-12);
}

#[test]
fn two_masses_in_series_match_cramers_rule() {
    let (m1, m2, k1, c1, k2, c2) = (31.1, 24.3, 4.29e4, 721.0, 3.7e4, 410.0);
    let sys = two_mass();
    let lin = linearise(&sys);
    let freqs = grid();
    let frf = frequency_response(&sys.model, &lin, &freqs, &[0], Method::Auto).unwrap();
    assert_eq!(frf.method, Method::Modal);
    let (t1, t2) = (
        frf.find_named("seat:z", "T_pelvis_z").unwrap(),
        frf.find_named("seat:z", "T_torso_z").unwrap(),
    );
    let am = frf.find_named("seat:z", "AM_seat_pan_z").unwrap();
    for (i, f) in freqs.iter().enumerate() {
        let w = 2.0 * PI * f;
        let s1 = C::new(k1, w * c1);
        let s2 = C::new(k2, w * c2);
        let a11 = s1 + s2 - w * w * m1;
        let a22 = s2 - w * w * m2;
        let det = a11 * a22 - s2 * s2;
        let (z1, z2) = (s1 * a22 / det, s1 * s2 / det);
        assert!(rel_err(t1[i], z1) < 1e-11, "T1 at {f} Hz");
        assert!(rel_err(t2[i], z2) < 1e-11, "T2 at {f} Hz");
        // The seat force accelerates both masses: AM = m1 T1 + m2 T2.
        assert!(rel_err(am[i], z1 * m1 + z2 * m2) < 1e-10, "AM at {f} Hz");
    }
}

#[test]
fn two_masses_in_series_have_the_closed_form_natural_frequencies() {
    // Absolute displacements z1, z2: det([[k1 + k2 − ω²m1, −k2], [−k2, k2 − ω²m2]]) = 0, a quadratic in
    // ω²; the model's coordinates (pelvis z, spine extension) are another basis of the same problem.
    let (m1, m2, k1, k2): (f64, f64, f64, f64) = (31.1, 24.3, 4.29e4, 3.7e4);
    let lin = linearise(&two_mass());
    let found = undamped_modes(&lin).unwrap();
    let b = m1 * k2 + m2 * (k1 + k2);
    let disc = (b * b - 4.0 * m1 * m2 * k1 * k2).sqrt();
    let w2 = [(b - disc) / (2.0 * m1 * m2), (b + disc) / (2.0 * m1 * m2)];
    assert_eq!(found.len(), 2);
    for (m, w2) in found.iter().zip(w2) {
        let f = w2.sqrt() / (2.0 * PI);
        assert!(
            (m.frequency_hz - f).abs() < 1e-12 * f,
            "{} Hz, closed form {f} Hz",
            m.frequency_hz
        );
        let phi = &m.shape;
        let generalised_mass = (phi.transpose() * &lin.m * phi)[(0, 0)];
        assert!(
            (generalised_mass - 1.0).abs() < 1e-12,
            "φᵀMφ = {generalised_mass}"
        );
        let residual = (&lin.k * phi - &lin.m * phi * w2).amax();
        assert!(residual < 1e-9 * lin.k.amax(), "K φ − ω² M φ = {residual}");
    }
}

const PENDULUM_URDF: &str = r#"<robot name="pendulum">
  <link name="base"/>
  <link name="rod"><inertial><origin xyz="0 0 0.31"/><mass value="18.7"/><inertia ixx="1" iyy="0.41" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="rod"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/></joint>
</robot>"#;

fn pendulum_posture(lean_deg: f64, preload: &str) -> String {
    format!("schema: 1\nname: pendulum\nmodel: p.urdf\nroot: {{ link: base, position: [0, 0, 0] }}\npose: {{ hinge: {lean_deg} }}\njoints:\n  hinge: {{ stiffness: 420.0, damping: 0.0 }}\nsupports:\n  seat_pan: {{ input: seat }}\ninputs:\n  seat: [z]\npreload: {preload}\n")
}

#[test]
fn an_inverted_pendulum_is_softened_by_gravity() {
    // Upright rod on a torsion spring, leaning by θ₀: K = k − m g l cos θ₀ about the pivot.
    let (m, l, ic, k, g) = (18.7, 0.31, 0.41, 420.0, 9.80665);
    for lean in [0.0f64, 15.0, 40.0] {
        let sys = inline_system(&pendulum_posture(lean, "hold"), PENDULUM_URDF);
        let lin = linearise(&sys);
        let kg = k - m * g * l * lean.to_radians().cos();
        assert!(
            (lin.k[(0, 0)] - kg).abs() < 1e-10 * k,
            "lean {lean}: K = {} vs {kg}",
            lin.k[(0, 0)]
        );
        let f = (kg / (ic + m * l * l)).sqrt() / (2.0 * PI);
        let modes = modes(&lin).unwrap();
        assert!(
            (modes[0].undamped_frequency_hz - f).abs() < 1e-10 * f,
            "lean {lean}: {} vs {f}",
            modes[0].undamped_frequency_hz
        );
        assert!(modes[0].damping_ratio.abs() < 1e-12);
    }
}

#[test]
fn a_relaxed_pendulum_settles_where_spring_and_gravity_balance() {
    // preload free: k θ = m g l sin(θ₀ + θ) ... solved by the engine; check the balance it found.
    let (m, l, k, g) = (18.7, 0.31, 420.0, 9.80665);
    let sys = inline_system(&pendulum_posture(10.0, "free"), PENDULUM_URDF);
    let theta = sys.equilibrium[0];
    let spring = k * (theta - 10f64.to_radians());
    assert!(
        (spring - m * g * l * theta.sin()).abs() < 1e-8,
        "settled at {theta} rad"
    );
    assert!(theta > 10f64.to_radians(), "gravity tips it further");
}

#[test]
fn an_unsupported_body_is_reported_by_coordinate() {
    let posture = ONE_MASS_POSTURE.replace("free: [z]", "free: [x, z]");
    let model = inline_model(&posture, ONE_MASS_URDF);
    let err = System::new(model).unwrap_err().to_string();
    assert!(err.contains("root_x") && !err.contains("root_z"), "{err}");
}

#[test]
fn a_preloaded_cubic_spring_is_linearised_with_its_tangent() {
    // Softening cushion f = kδ + k₃δ³ carrying the weight: δ* solves kδ + k₃δ³ = −mg, and the linear model's
    // stiffness is the tangent k + 3k₃δ*².
    let (m, k, k3, g) = (62.5, 6.0e4, -5.0e7, 9.80665);
    let posture = ONE_MASS_POSTURE.replace(
        "normal: { stiffness: 6.0e4, damping: 1.1e3 }",
        "normal: { stiffness: 6.0e4, cubic: -5.0e7, damping: 1.1e3 }",
    );
    let sys = inline_system(&posture, ONE_MASS_URDF);
    let mut d: f64 = -m * g / k;
    for _ in 0..50 {
        d -= (k * d + k3 * d.powi(3) + m * g) / (k + 3.0 * k3 * d * d);
    }
    let tangent = k + 3.0 * k3 * d * d;
    let lin = linearise(&sys);
    assert!(
        (lin.k[(0, 0)] - tangent).abs() < 1e-8 * k,
        "K = {} vs tangent {tangent}",
        lin.k[(0, 0)]
    );
    assert!(
        (lin.static_forces[0][1] - m * g).abs() < 1e-8,
        "the cushion carries the weight"
    );
}

#[test]
fn a_force_deflection_table_carries_the_weight_on_its_own_segment() {
    // Piecewise-linear cushion: 40 kN/m up to 5 mm of compression, 120 kN/m beyond. 613 N compresses it
    // past the knee, so the linear model uses the stiff segment's slope.
    let posture = ONE_MASS_POSTURE.replace("normal: { stiffness: 6.0e4, damping: 1.1e3 }", "normal: { table: [[-0.05, -5400.0], [-0.005, -200.0], [0.0, 0.0], [0.01, 400.0]], damping: 1.1e3 }");
    let sys = inline_system(&posture, ONE_MASS_URDF);
    let lin = linearise(&sys);
    let slope = (5400.0 - 200.0) / 0.045;
    assert!(
        (lin.k[(0, 0)] - slope).abs() < 1e-6 * slope,
        "K = {} vs slope {slope}",
        lin.k[(0, 0)]
    );
}
