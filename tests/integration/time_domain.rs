//! The time integrator against independent truth: the linear FRF's steady state, its convergence order,
//! energy conservation and dissipation, and lift-off under large acceleration.

use std::path::Path;

use nalgebra::Complex;
use seatdyn::analysis::time::integrator::{simulate, SimulationOptions};
use seatdyn::analysis::time::trajectory::Trajectory;
use seatdyn::analysis::{frequency_response, linearise, Method};
use seatdyn::mechanics::{ContactLaw, System};

use crate::common::{inline_system, phasor, sensor, sine, system, EXAMPLE};

#[test]
fn sine_steady_state_matches_the_linear_frf() {
    let sys = system(EXAMPLE);
    let lin = linearise(&sys);
    let amp = 0.05; // small: the linear regime
    for f in [2.0, 4.5, 8.0] {
        let frf = frequency_response(&sys.model, &lin, &[f], &[0], Method::Auto).unwrap();
        let opts = SimulationOptions {
            duration: 6.0,
            dt: 1.0 / 2000.0,
            rho_inf: 1.0,
            ..Default::default()
        };
        let traj = simulate(&sys, &sine(0, f, amp, 0.5), &opts, &mut |_| {}).unwrap();
        let head = sensor(&sys.model, "head");
        // The input acceleration is amp·sin ωt = Re(−j·amp e^{jωt}).
        let input = Complex::new(0.0, -amp);
        let t = phasor(&traj, f, 3.0, |s| s.sensor_accelerations[head][1]) / input;
        let seat = sys.model.find_support("seat_pan").unwrap();
        let f0 = lin.static_forces[seat][1];
        let am = phasor(&traj, f, 3.0, |s| s.support_forces[seat][1] - f0) / input;
        for (name, sim, lin) in [
            (
                "T_head_z",
                t,
                frf.find_named("seat:z", "T_head_z").unwrap()[0],
            ),
            (
                "AM_seat_pan_z",
                am,
                frf.find_named("seat:z", "AM_seat_pan_z").unwrap()[0],
            ),
        ] {
            let mag = (sim.norm() / lin.norm() - 1.0).abs();
            let phase = (sim / lin).arg().to_degrees().abs();
            eprintln!(
                "{name} at {f} Hz: |H| error {:.4} %, phase error {phase:.4}°",
                100.0 * mag
            );
            assert!(
                mag < 0.005 && phase < 1.0,
                "{name} at {f} Hz: time domain {sim:.5}, FRF {lin:.5} ({:.3} %, {phase:.3}°)",
                100.0 * mag
            );
        }
    }
}

#[test]
fn the_integrator_is_second_order_accurate() {
    // Error of the head acceleration at t = 1 s against a fine reference, for dt, dt/2, dt/4.
    let sys = system(EXAMPLE);
    let run = |dt: f64| {
        let opts = SimulationOptions {
            duration: 1.0,
            dt,
            rho_inf: 0.8,
            ..Default::default()
        };
        let traj = simulate(&sys, &sine(0, 3.0, 0.5, 0.3), &opts, &mut |_| {}).unwrap();
        traj.samples.last().unwrap().q.clone()
    };
    let reference = run(1.0 / 32000.0);
    let err = |dt: f64| {
        run(dt)
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2, e3) = (err(1.0 / 500.0), err(1.0 / 1000.0), err(1.0 / 2000.0));
    let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
    eprintln!("errors {e1:.3e}, {e2:.3e}, {e3:.3e}: observed orders {o1:.3}, {o2:.3}");
    assert!(
        o1 > 1.8 && o2 > 1.8,
        "observed orders {o1:.2}, {o2:.2} (errors {e1:.2e}, {e2:.2e}, {e3:.2e})"
    );
}

const OSCILLATOR_URDF: &str = r#"<robot name="osc">
  <link name="pelvis"><inertial><mass value="30.0"/><inertia ixx="1" iyy="0.5" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="torso"><inertial><origin xyz="0.02 0 0.25"/><mass value="25.0"/><inertia ixx="1" iyy="0.8" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="lumbar" type="revolute"><parent link="pelvis"/><child link="torso"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
</robot>"#;

fn oscillator(damping: f64) -> System {
    let posture = format!("schema: 1\nname: osc\nmodel: o.urdf\nroot: {{ link: pelvis, position: [0, 0, 0.1], free: [x, z, pitch] }}\npose: {{ lumbar: 10 }}\njoints:\n  lumbar: {{ stiffness: 900.0, damping: {damping} }}\nsupports:\n  seat_pan: {{ input: seat }}\ncouplings:\n  - name: front\n    a: {{ link: pelvis, point: [0.08, 0, -0.08] }}\n    b: {{ support: seat_pan }}\n    normal: {{ stiffness: 3.0e4, damping: {c} }}\n    shear: {{ stiffness: 1.0e4, damping: {c} }}\n  - name: back\n    a: {{ link: pelvis, point: [-0.08, 0, -0.08] }}\n    b: {{ support: seat_pan }}\n    normal: {{ stiffness: 3.0e4, damping: {c} }}\ninputs:\n  seat: [z]\nsensors:\n  torso: {{ link: torso }}\npreload: hold\n", c = 20.0 * damping);
    inline_system(&posture, OSCILLATOR_URDF)
}

/// Free vibration from a displaced state: `simulate` starts at equilibrium, so kick it with a pulse.
fn kick() -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    sine(0, 2.0, 3.0, 0.25)
}

#[test]
fn an_undamped_body_conserves_energy_and_a_damped_one_loses_what_its_dampers_dissipate() {
    for damping in [0.0, 3.0] {
        let sys = oscillator(damping);
        let opts = SimulationOptions {
            duration: 3.0,
            dt: 1.0 / 4000.0,
            rho_inf: 1.0,
            contact: ContactLaw::Bilateral,
            ..Default::default()
        };
        // Excite for 0.5 s, then hold the seat still (the input's displacement frozen) and watch the energy.
        let excite = kick();
        let input = |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
            excite(t.min(0.5), u, ud, udd);
            if t > 0.5 {
                ud.iter_mut().chain(udd.iter_mut()).for_each(|x| *x = 0.0);
            }
        };
        let _ = &input;
        let traj = simulate(&sys, &input, &opts, &mut |_| {}).unwrap();
        let after: Vec<_> = traj.samples.iter().filter(|s| s.t >= 1.0).collect();
        let energy =
            |s: &seatdyn::analysis::time::trajectory::Sample| sys.energy(&s.q, &s.qd, &s.u, &s.ud);
        let (e0, _) = energy(after[0]);
        let (mut dissipated, mut prev_power) = (0.0, energy(after[0]).1);
        let mut worst: f64 = 0.0;
        for w in after.windows(2) {
            let (e, p) = energy(w[1]);
            dissipated += 0.5 * (prev_power + p) * (w[1].t - w[0].t);
            prev_power = p;
            worst = worst.max((e0.total() - e.total() - dissipated).abs());
        }
        eprintln!("damping {damping}: worst energy balance error {worst:.3e} J of {:.3e} J, dissipated {dissipated:.3e} J", e0.kinetic + e0.elastic);
        assert!(
            e0.kinetic > 1e-3,
            "the body must be moving: kinetic {}",
            e0.kinetic
        );
        assert!(
            worst < 1e-4 * (e0.kinetic + e0.elastic),
            "damping {damping}: energy balance off by {worst:.3e} J"
        );
        if damping > 0.0 {
            assert!(
                dissipated > 0.1 * e0.kinetic,
                "the dampers dissipate: {dissipated}"
            );
        }
    }
}

#[test]
fn under_more_than_one_g_the_seat_lets_go_and_never_pulls() {
    let sys = system(EXAMPLE);
    let opts = SimulationOptions {
        duration: 3.0,
        dt: 1.0 / 2000.0,
        ..Default::default()
    };
    // 4 Hz at 1.6 g: the body must leave the seat for part of every cycle.
    let traj = simulate(&sys, &sine(0, 4.0, 1.6 * 9.80665, 0.5), &opts, &mut |_| {}).unwrap();
    let seat = sys.model.find_support("seat_pan").unwrap();
    let min = traj
        .samples
        .iter()
        .map(|s| s.support_forces[seat][1])
        .fold(f64::INFINITY, f64::min);
    let lifted = traj
        .samples
        .iter()
        .filter(|s| s.t > 1.0 && s.support_forces[seat][1] == 0.0)
        .count();
    assert!(min >= 0.0, "the seat pulled the body: {min} N");
    assert!(lifted > 0, "no lift-off at 1.6 g");
    // Shear on a unilateral contact is bounded by the normal force (μ = 1), so it fades out with it.
    for s in &traj.samples {
        let [fx, fz] = [s.support_forces[seat][0], s.support_forces[seat][1]];
        assert!(
            fx.abs() <= fz + 1e-9,
            "t = {}: shear {fx} N over normal {fz} N",
            s.t
        );
    }
}

#[test]
fn under_random_input_the_h1_estimate_of_a_linear_body_converges_to_its_frf() {
    use seatdyn::excitation::Excitations;
    let sys = system(EXAMPLE);
    let exc = Excitations::parse(
        &["seat:z=random(band=1:20,rms=0.3,seed=7)".to_string()],
        &sys.model,
        Path::new("."),
    )
    .unwrap();
    let opts = SimulationOptions {
        duration: 200.0,
        dt: 1.0 / 200.0,
        contact: ContactLaw::Bilateral,
        rho_inf: 1.0,
        ..Default::default()
    };
    let traj = simulate(
        &sys,
        &|t, u, ud, udd| exc.at(t, u, ud, udd),
        &opts,
        &mut |_| {},
    )
    .unwrap();
    let est = seatdyn::analysis::estimation::measured_frf::estimate(
        &sys.model,
        &traj,
        0,
        4.0,
        8.0,
        (2.0, 15.0),
    )
    .unwrap();
    let lin = linearise(&sys);
    let frf =
        frequency_response(&sys.model, &lin, &est.frequencies_hz, &[0], Method::Auto).unwrap();
    for name in ["T_head_z", "AM_seat_pan_z"] {
        let q = est.names.iter().position(|n| n == name).unwrap();
        let exact = frf.find_named("seat:z", name).unwrap();
        let worst = est.values[q]
            .iter()
            .zip(exact)
            .map(|(h, e)| (h / e - 1.0).norm())
            .fold(0.0, f64::max);
        let coh = est.coherence[q].iter().copied().fold(1.0, f64::min);
        eprintln!(
            "{name}: worst |H1/H − 1| {:.3} %, least coherence {coh:.5} over {} segments",
            100.0 * worst,
            est.segments
        );
        assert!(
            worst < 0.02 && coh > 0.99,
            "{name}: H1 off by {:.2} %, coherence {coh}",
            100.0 * worst
        );
    }
}

#[test]
fn error_controlled_stepping_keeps_the_steady_state_on_the_frf() {
    let sys = system(EXAMPLE);
    let lin = linearise(&sys);
    let (f, amp) = (4.5, 0.05);
    let frf = frequency_response(&sys.model, &lin, &[f], &[0], Method::Auto).unwrap();
    // Outputs every 1/200 s; the error control picks the internal steps.
    let opts = SimulationOptions {
        duration: 6.0,
        dt: 1.0 / 200.0,
        rho_inf: 1.0,
        adaptive: Some(1e-9),
        ..Default::default()
    };
    let traj = simulate(&sys, &sine(0, f, amp, 0.5), &opts, &mut |_| {}).unwrap();
    assert!(
        traj.samples
            .windows(2)
            .all(|w| ((w[1].t - w[0].t) - 1.0 / 200.0).abs() < 1e-9),
        "uniform outputs"
    );
    let head = sensor(&sys.model, "head");
    let t = phasor(&traj, f, 3.0, |s| s.sensor_accelerations[head][1]) / Complex::new(0.0, -amp);
    let want = frf.find_named("seat:z", "T_head_z").unwrap()[0];
    let (mag, phase) = (
        (t.norm() / want.norm() - 1.0).abs(),
        (t / want).arg().to_degrees().abs(),
    );
    eprintln!(
        "adaptive: |H| error {:.4} %, phase {phase:.4}°",
        100.0 * mag
    );
    assert!(mag < 0.005 && phase < 1.0, "{t} vs {want}");
}

/// The occupant at 2 m/s² r.m.s. random vibration: the hands bounce on the thighs (a light unilateral
/// contact). Newton could cycle on that kink at t = 35.5 s and stop the run; such a step is now split.
#[test]
fn a_contact_event_inside_a_step_does_not_stop_a_long_run() {
    let sys = system("postures/normal-no-backrest.yaml");
    let traj = random_seat_z(&sys, 2.0, 40.0, 1).unwrap();
    assert_eq!(traj.samples.len(), 10_001);
    assert!(
        (traj.samples.last().unwrap().t - 40.0).abs() < 1e-9,
        "the run ends at 40 s"
    );
    // The run did not stop at the kink (35.5 s once): every state on the way is finite.
    assert!(traj
        .samples
        .iter()
        .all(|s| s.q.iter().chain(&s.qd).all(|x| x.is_finite())));
}

/// How many times a unilateral contact of `sys` lifts off (normal force from pressing to 0) in `traj`.
fn lift_offs(sys: &System, traj: &Trajectory) -> usize {
    let mut count = 0;
    for (c, coupling) in sys.model.couplings.iter().enumerate() {
        if !coupling.unilateral {
            continue;
        }
        count += traj
            .samples
            .windows(2)
            .filter(|w| w[0].coupling_forces[c][0] < 0.0 && w[1].coupling_forces[c][0] == 0.0)
            .count();
    }
    count
}

/// With the fit's literature start values (tests/data/occupant-literature-start.yaml) the shear of a
/// contact used to vanish at lift-off: a force jump that left the step at t = 59.07 s without a solution
/// at any step size. The shear now fades with the normal force (the friction limit in mechanics/forces.rs).
#[test]
fn contact_shear_fades_with_the_normal_force_so_every_step_has_a_solution() {
    let sys = system("tests/data/occupant-literature-start.yaml");
    let traj = random_seat_z(&sys, 2.0, 62.0, 1).unwrap();
    assert!(
        (traj.samples.last().unwrap().t - 62.0).abs() < 1e-9,
        "the run ends at 62 s"
    );
    assert!(
        lift_offs(&sys, &traj) > 0,
        "no contact lifted off: the run did not meet the event"
    );
    // Where a contact has lifted off, its shear carries nothing either: the shear fades with the normal.
    for s in &traj.samples {
        for (c, coupling) in sys.model.couplings.iter().enumerate() {
            let [normal, shear] = s.coupling_forces[c];
            if coupling.unilateral && normal == 0.0 {
                assert!(
                    shear.abs() < 1e-9,
                    "{} at {} s: shear {shear} N off contact",
                    coupling.name,
                    s.t
                );
            }
        }
    }
}

/// `sys` under Gaussian random vertical seat vibration of `rms` m/s² (0.5–20 Hz, seed 1) for `duration`
/// seconds at a 4 ms step, keeping every `output_every`-th sample.
fn random_seat_z(
    sys: &System,
    rms: f64,
    duration: f64,
    output_every: usize,
) -> Result<Trajectory, seatdyn::analysis::time::integrator::SimulationError> {
    use seatdyn::excitation::Excitations;
    let spec = format!("seat:z=random(band=0.5:20,rms={rms},seed=1)");
    let exc = Excitations::parse(&[spec], &sys.model, Path::new(".")).unwrap();
    let opts = SimulationOptions {
        duration,
        dt: 4e-3,
        output_every,
        ..Default::default()
    };
    simulate(
        sys,
        &|t, u, ud, udd| exc.at(t, u, ud, udd),
        &opts,
        &mut |_| {},
    )
}
