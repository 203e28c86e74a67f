//! rapier3d cross-check: the steady-state sine response of the same model in rapier (impulse joints with
//! force-based motors, couplings as external forces, kinematic seat) against seatdyn's linear FRF.
//! The measured tables of docs/rapier.md came from a longer sweep of the same comparison (about a minute
//! in --release; kept in the history of this file, commit aecc26c, rather than as an ignored test).

use std::f64::consts::PI;

use nalgebra::Complex;
use seatdyn::analysis::time::rapier::{simulate_rapier, RapierError};
use seatdyn::analysis::time::trajectory::Trajectory;
use seatdyn::analysis::{frequency_response, linearise, Method};
use seatdyn::mechanics::System;

use crate::common::{sensor as sensor_index, system, two_mass, EXAMPLE};

type C = Complex<f64>;

/// Seat acceleration amplitude (m/s²): small, so the response stays linear.
const ACCEL: f64 = 0.05;

fn upright() -> System {
    system(EXAMPLE)
}

/// A sine seat acceleration `ACCEL sin ωt` on input `input` (displacement and velocity consistent with it).
fn sine(n_inputs: usize, input: usize, f: f64) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    let w = 2.0 * PI * f;
    move |t, u, ud, udd| {
        for v in u.iter_mut().chain(ud.iter_mut()).chain(udd.iter_mut()) {
            *v = 0.0;
        }
        debug_assert_eq!(u.len(), n_inputs);
        u[input] = -ACCEL / (w * w) * (w * t).sin();
        ud[input] = -ACCEL / w * (w * t).cos();
        udd[input] = ACCEL * (w * t).sin();
    }
}

/// The steady-state transmissibility of sensor `sensor`, direction `dir` (0 x, 1 z, 2 pitch): a least-squares
/// fit of cos, sin and a constant over the whole periods of the last `window` seconds, over `ACCEL sin ωt`.
fn steady(traj: &Trajectory, sensor: usize, dir: usize, f: f64, window: f64) -> C {
    let w = 2.0 * PI * f;
    let end = traj.samples.last().unwrap().t;
    let periods = (window * f).floor().max(1.0);
    let start = end - periods / f;
    let (mut a, mut b) = (
        nalgebra::Matrix3::<f64>::zeros(),
        nalgebra::Vector3::<f64>::zeros(),
    );
    for s in traj.samples.iter().filter(|s| s.t > start - 1e-9) {
        let phi = nalgebra::Vector3::new((w * s.t).cos(), (w * s.t).sin(), 1.0);
        a += phi * phi.transpose();
        b += phi * s.sensor_accelerations[sensor][dir];
    }
    let x = a.lu().solve(&b).unwrap();
    // response = Re[(c − i s) e^{iωt}], input = Re[−i A e^{iωt}]
    C::new(x[0], -x[1]) / C::new(0.0, -ACCEL)
}

pub(crate) struct Row {
    f: f64,
    frf: C,
    rapier: C,
}

impl Row {
    pub(crate) fn magnitude_error(&self) -> f64 {
        self.rapier.norm() / self.frf.norm() - 1.0
    }
    fn phase_error_deg(&self) -> f64 {
        (self.rapier / self.frf).arg().to_degrees()
    }
}

/// FRF and rapier steady state of `quantity` (`T_<sensor>_z`) at `freqs`.
pub(crate) fn compare(
    sys: &System,
    sensor: &str,
    freqs: &[f64],
    duration: f64,
    window: f64,
    dt: f64,
    substeps: usize,
) -> Result<Vec<Row>, RapierError> {
    let model = &sys.model;
    let input = model.find_input(&seatdyn::model::InputId::SEAT_Z).unwrap();
    let s = sensor_index(model, sensor);
    let lin = linearise(sys);
    let frf = frequency_response(model, &lin, freqs, &[input], Method::Auto).unwrap();
    let t = frf.find_named("seat:z", &format!("T_{sensor}_z")).unwrap();
    let mut rows = Vec::new();
    for (i, &f) in freqs.iter().enumerate() {
        let excitation = sine(model.inputs.len(), input, f);
        let traj = simulate_rapier(sys, &excitation, duration, dt, substeps)?;
        rows.push(Row {
            f,
            frf: t[i],
            rapier: steady(&traj, s, 1, f, window),
        });
    }
    Ok(rows)
}

#[test]
fn rapier_holds_the_static_equilibrium() {
    for sys in [two_mass(), upright()] {
        let zero = |_: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
            for v in u.iter_mut().chain(ud.iter_mut()).chain(udd.iter_mut()) {
                *v = 0.0;
            }
        };
        let traj = simulate_rapier(&sys, &zero, 0.5, 1.0 / 1000.0, 1).unwrap();
        assert_eq!(traj.samples.len(), 501);
        let last = traj.samples.last().unwrap();
        // rapier's soft joint constraints settle a little away from the equilibrium (an O(h²) sag: measured
        // 6e-5 rad at h = 1 ms for the example body, 4e-6 rad at 0.25 ms; below 1e-12 for the two-mass body).
        let drift = last
            .q
            .iter()
            .zip(&sys.equilibrium)
            .map(|(q, q0)| (q - q0).abs())
            .fold(0.0, f64::max);
        assert!(
            drift < 2e-4,
            "{}: q {:?} vs {:?}",
            sys.model.name,
            last.q,
            sys.equilibrium
        );
        // The supports carry the weight.
        let weight = sys.model.total_mass() * sys.model.gravity;
        let fz: f64 = last.support_forces.iter().map(|f| f[1]).sum();
        assert!((fz - weight).abs() < 1e-4 * weight, "{fz} vs {weight}");
    }
}

#[test]
fn rapier_agrees_with_the_linear_frf_of_a_two_mass_body() {
    // dt = 1/1000 s, 4 rapier steps per sample (h = 0.25 ms): within 1 % in magnitude and 1° in phase
    // (measured: ≤ 0.4 %, ≤ 0.3°; the error is first order in h, see docs/rapier.md).
    let sys = two_mass();
    for sensor in ["pelvis", "torso"] {
        let rows = compare(&sys, sensor, &[2.0, 5.0, 9.0], 2.5, 1.0, 1.0 / 1000.0, 4).unwrap();
        for r in &rows {
            assert!(
                r.magnitude_error().abs() < 0.01 && r.phase_error_deg().abs() < 1.0,
                "T_{sensor}_z at {} Hz: FRF {:.5} rapier {:.5} ({:+.3} %, {:+.2}°)",
                r.f,
                r.frf.norm(),
                r.rapier.norm(),
                100.0 * r.magnitude_error(),
                r.phase_error_deg()
            );
        }
    }
}

#[test]
fn rapier_agrees_with_the_linear_frf_of_the_example_body() {
    // Five bodies, revolute joints on force-based motors, three unilateral couplings with shear; same steps
    // (measured: ≤ 0.4 %).
    let sys = upright();
    let rows = compare(&sys, "head", &[3.0, 5.0, 8.0], 3.0, 1.0, 1.0 / 1000.0, 4).unwrap();
    for r in &rows {
        assert!(
            r.magnitude_error().abs() < 0.02,
            "T_head_z at {} Hz: FRF {:.5} rapier {:.5} ({:+.3} %)",
            r.f,
            r.frf.norm(),
            r.rapier.norm(),
            100.0 * r.magnitude_error()
        );
    }
}

#[test]
fn rapier_agrees_with_the_linear_frf_of_a_loaded_bushing() {
    // Two free bodies on a bushing whose axes turn with b and carry a's weight (geometric stiffness).
    let sys = crate::common::loaded_bushing();
    let rows = compare(&sys, "a", &[3.0, 7.0], 3.0, 1.0, 1.0 / 1000.0, 4).unwrap();
    for r in &rows {
        assert!(
            r.magnitude_error().abs() < 0.01,
            "T_a_z at {} Hz: FRF {:.5} rapier {:.5} ({:+.3} %)",
            r.f,
            r.frf.norm(),
            r.rapier.norm(),
            100.0 * r.magnitude_error()
        );
    }
}

#[test]
fn bad_steps_are_errors() {
    let sys = two_mass();
    let zero = |_: f64, _: &mut [f64], _: &mut [f64], _: &mut [f64]| {};
    for (dt, substeps) in [(0.0, 1), (-1.0, 1), (f64::NAN, 1), (1e-3, 0)] {
        assert!(matches!(
            simulate_rapier(&sys, &zero, 1.0, dt, substeps),
            Err(RapierError::InvalidStep(_))
        ));
    }
}
