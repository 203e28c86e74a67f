//! Limits and invariants that hold for any body: rigid-body motion at low frequency, the apparent masses
//! adding up to the body mass, passivity, modal = direct, and the exact tangent = central differences.

use nalgebra::Complex;
use seatdyn::analysis::{frequency_response, linearise, Method};
use seatdyn::mechanics::tangent::State;
use seatdyn::mechanics::{ContactLaw, Coordinates, Evaluation, InputMotion, Tangent};

use crate::common::{assert_modal_matches_direct, system, BRANCHED, EXAMPLE};

#[test]
fn at_low_frequency_the_body_moves_with_the_seat() {
    for path in [EXAMPLE, BRANCHED] {
        let sys = system(path);
        let lin = linearise(&sys);
        let frf = frequency_response(&sys.model, &lin, &[1e-3], &[0, 1], Method::Auto).unwrap();
        for s in &sys.model.sensors {
            for (input, along, across) in [("seat:z", "z", "x"), ("seat:x", "x", "z")] {
                let t = frf
                    .find_named(input, &format!("T_{}_{along}", s.name))
                    .unwrap()[0];
                let c = frf
                    .find_named(input, &format!("T_{}_{across}", s.name))
                    .unwrap()[0];
                assert!(
                    (t - Complex::new(1.0, 0.0)).norm() < 1e-4,
                    "{path} {input} {}: T = {t}",
                    s.name
                );
                assert!(c.norm() < 1e-4, "{path} {input} {}: cross T = {c}", s.name);
            }
        }
    }
}

#[test]
fn apparent_masses_add_up_to_the_body_mass_at_low_frequency() {
    for path in [EXAMPLE, BRANCHED] {
        let sys = system(path);
        let lin = linearise(&sys);
        // 1e-4 Hz: the O(ω²) approach to the limit and the round-off of the 1/ω² input scaling are both
        // below 1e-6 of the mass there.
        let frf = frequency_response(&sys.model, &lin, &[1e-4], &[0], Method::Auto).unwrap();
        let total: f64 = sys
            .model
            .supports
            .iter()
            .map(|s| {
                frf.find_named("seat:z", &format!("AM_{}_z", s.name))
                    .unwrap()[0]
                    .re
            })
            .sum();
        let m = sys.model.total_mass();
        assert!(
            (total - m).abs() < 1e-6 * m,
            "{path}: Σ AM = {total} kg, body mass {m} kg"
        );
    }
}

#[test]
fn each_low_frequency_apparent_mass_is_the_static_load_sensitivity_to_gravity() {
    // A quasi-static vertical acceleration a of all supports is gravity g + a: AM_p(0) = ∂F_p/∂g exactly,
    // which equals F_p/g to first order in the sag (the posture's elastic load sharing).
    let sys = system(EXAMPLE);
    let g = sys.model.gravity;
    let lin = linearise(&sys);
    let frf = frequency_response(&sys.model, &lin, &[1e-3], &[0], Method::Auto).unwrap();
    let dg = 1e-3;
    let (up, down) = (
        sys.with_gravity(g + dg).unwrap(),
        sys.with_gravity(g - dg).unwrap(),
    );
    let (fu, fd) = (
        up.static_evaluation(&up.equilibrium),
        down.static_evaluation(&down.equilibrium),
    );
    for (p, s) in sys.model.supports.iter().enumerate() {
        let am = frf
            .find_named("seat:z", &format!("AM_{}_z", s.name))
            .unwrap()[0]
            .re;
        let sensitivity = (fu.support_forces[p].y - fd.support_forces[p].y) / (2.0 * dg);
        assert!(
            (am - sensitivity).abs() < 1e-5 * sys.model.total_mass(),
            "{}: AM(0) {am} vs dF/dg {sensitivity}",
            s.name
        );
        let share = lin.static_forces[p][1] / g;
        assert!(
            (am - share).abs() < 0.03 * sys.model.total_mass(),
            "{}: AM(0) {am} vs static load/g {share}",
            s.name
        );
    }
}

#[test]
fn the_body_is_passive_the_seat_impedance_has_a_non_negative_real_part() {
    let sys = system(EXAMPLE);
    let lin = linearise(&sys);
    let freqs: Vec<f64> = (1..=400).map(|i| 0.1 * i as f64).collect();
    let frf = frequency_response(&sys.model, &lin, &freqs, &[0, 1], Method::Auto).unwrap();
    for (input, axis) in [("seat:z", "z"), ("seat:x", "x")] {
        // Every support moves with the seat channel: the power it delivers is Σ_p Re(DPMI_p)·|v|²/2.
        for (f, freq) in freqs.iter().enumerate() {
            let re: f64 = sys
                .model
                .supports
                .iter()
                .map(|s| {
                    frf.find_named(input, &format!("DPMI_{}_{axis}", s.name))
                        .unwrap()[f]
                        .re
                })
                .sum();
            assert!(re >= -1e-9, "{input} at {freq} Hz: Re ΣDPMI = {re}");
        }
    }
}

#[test]
fn modal_and_direct_evaluations_agree() {
    assert_modal_matches_direct(&system(BRANCHED), 120);
}

#[test]
fn the_exact_tangent_matches_central_differences_in_motion() {
    // A moving state (velocities, accelerations, input motion): Coriolis and damper terms are differentiated too.
    let sys = system(BRANCHED);
    let n = sys.model.ndof();
    let m = sys.model.inputs.len();
    let wave = |k: usize, a: f64| {
        (0..k)
            .map(|i| a * (1.3 + i as f64).sin())
            .collect::<Vec<f64>>()
    };
    let q: Vec<f64> = sys
        .equilibrium
        .iter()
        .zip(wave(n, 0.02))
        .map(|(a, b)| a + b)
        .collect();
    let (qd, qdd, u, ud) = (wave(n, 0.4), wave(n, 3.0), wave(m, 0.004), wave(m, 0.05));
    let t = Tangent::at(
        &sys,
        State {
            q: &q,
            qd: &qd,
            qdd: &qdd,
            u: &u,
            ud: &ud,
        },
        ContactLaw::Bilateral,
    );
    let residual = |q: &[f64], qd: &[f64], qdd: &[f64], u: &[f64], ud: &[f64]| {
        let mut e = Evaluation::default();
        sys.evaluate(
            Coordinates { q, qd, qdd },
            InputMotion { u, ud },
            ContactLaw::Bilateral,
            &mut e,
        );
        e.residual
    };
    let h = 1e-6;
    let check = |name: &str, exact: &nalgebra::DMatrix<f64>, which: usize| {
        for j in 0..exact.ncols() {
            let mut args = [q.clone(), qd.clone(), qdd.clone(), u.clone(), ud.clone()];
            args[which][j] += h;
            let plus = residual(&args[0], &args[1], &args[2], &args[3], &args[4]);
            args[which][j] -= 2.0 * h;
            let minus = residual(&args[0], &args[1], &args[2], &args[3], &args[4]);
            for i in 0..n {
                let fd = (plus[i] - minus[i]) / (2.0 * h);
                let scale = exact.amax().max(1.0);
                assert!(
                    (exact[(i, j)] - fd).abs() < 1e-6 * scale,
                    "{name}[{i},{j}]: exact {} vs central difference {fd}",
                    exact[(i, j)]
                );
            }
        }
    };
    check("K", &t.k, 0);
    check("C", &t.c, 1);
    check("M", &t.m, 2);
    check("R_u", &t.r_u, 3);
    check("R_ud", &t.r_ud, 4);
}
