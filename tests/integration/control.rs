//! Active and semi-active control (docs/control.md) against independent truth: the closed-loop poles of a
//! PID quarter car against its characteristic polynomial derived here, Ziegler–Nichols on a plant whose
//! ultimate point is known in closed form, the closed-loop FRF against the time-domain steady state,
//! saturation and the semi-active bounds in the time domain, and refused specs.

use std::path::Path;

use nalgebra::{Complex, DMatrix};
use seatdyn::analysis::linear::eigen::state_matrix;
use seatdyn::analysis::linear::tune::{find_actuator, retuned_text, ultimate, Rule};
use seatdyn::analysis::time::integrator::{simulate, SimulationOptions};
use seatdyn::analysis::{frequency_response, linearise, Method};
use seatdyn::mechanics::{ContactLaw, System};
use seatdyn::model::Model;

use super::common::read;

const QUARTER_URDF: &str = "models/vehicles/quarter-car.urdf";
const ACTIVE: &str = "postures/vehicles/quarter-car-active.yaml";

// The shipped quarter car (quarter-car.yaml).
const MB: f64 = 300.0;
const MW: f64 = 40.0;
const KS: f64 = 2.0e4;
const CS: f64 = 1.5e3;
const KT: f64 = 1.8e5;

/// A quarter car (the shipped one's numbers) with the actuator block `actuator` (YAML, indented as a
/// list item under `actuators:`).
fn quarter_car(actuator: &str) -> String {
    format!(
        "schema: 1
name: qc-control
model: quarter-car.urdf
roots:
  - {{ link: body, position: [0.0, 0.0, 0.6], free: [z] }}
  - {{ link: wheel, position: [0.0, 0.0, 0.3], free: [z] }}
joints: {{}}
supports:
  road: {{ input: road }}
couplings:
  - name: suspension
    a: {{ link: body }}
    b: {{ link: wheel }}
    normal: {{ stiffness: {KS}, damping: {CS} }}
  - name: tyre
    a: {{ link: wheel, point: [0.0, 0.0, -0.3] }}
    b: {{ support: road }}
    normal: {{ stiffness: {KT}, damping: 0.0 }}
inputs:
  road: [z]
sensors:
  body: {{ link: body }}
  wheel: {{ link: wheel }}
actuators:
{actuator}
preload: hold
"
    )
}

/// An actuator block between the quarter car's body and wheel: `extra` lines at the actuator's level
/// (`tau`, `limit`), then the controller's lines after `type:` and `sensor: body`.
fn actuator(name: &str, extra: &str, kind: &str, controller: &str) -> String {
    let extra: String = extra.lines().map(|l| format!("    {l}\n")).collect();
    let controller: String = controller.lines().map(|l| format!("\n      {l}")).collect();
    format!(
        "  - name: {name}\n    a: {{ link: body }}\n    b: {{ link: wheel }}\n{extra}    controller:\n      type: {kind}\n      sensor: body{controller}"
    )
}

fn load(text: &str) -> Result<Model, seatdyn::model::LoadError> {
    Model::from_texts(Path::new("qc-control.yaml"), text, &read(QUARTER_URDF))
}

fn system(text: &str) -> System {
    System::new(load(text).unwrap_or_else(|e| panic!("{e}"))).expect("equilibrium")
}

/// Polynomials, lowest power first.
type Poly = Vec<f64>;

fn mul(a: &Poly, b: &Poly) -> Poly {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn add(a: &Poly, b: &Poly, sign: f64) -> Poly {
    let mut out = vec![0.0; a.len().max(b.len())];
    for (i, x) in a.iter().enumerate() {
        out[i] += x;
    }
    for (i, y) in b.iter().enumerate() {
        out[i] += sign * y;
    }
    out
}

/// The roots of `p` as the eigenvalues of its companion matrix.
fn roots(p: &Poly) -> Vec<Complex<f64>> {
    let n = p.len() - 1;
    let lead = p[n];
    let comp = DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -p[n - 1 - j] / lead
        } else if j + 1 == i {
            1.0
        } else {
            0.0
        }
    });
    comp.complex_eigenvalues().iter().copied().collect()
}

fn eigenvalues(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    a.complex_eigenvalues().iter().copied().collect()
}

/// Every expected root has a computed one within `tol` relative to its size, and the counts agree.
fn assert_same_roots(expected: &[Complex<f64>], got: &[Complex<f64>], tol: f64) {
    assert_eq!(expected.len(), got.len(), "{expected:?} vs {got:?}");
    for e in expected {
        let nearest = got
            .iter()
            .map(|g| (g - e).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= tol * e.norm().max(1.0),
            "root {e} has no match within {tol} (nearest {nearest:e}); computed {got:?}"
        );
    }
}

#[test]
fn pid_quarter_car_closed_loop_poles_are_the_roots_of_its_characteristic_polynomial() {
    let (kp, ti, td, tau) = (3000.0, 0.5, 0.01, 0.02);
    let text = quarter_car(&actuator(
        "active",
        &format!("tau: {tau}"),
        "pid",
        &format!("measure: velocity\nkp: {kp}\nti: {ti}\ntd: {td}"),
    ));
    let sys = system(&text);
    let a = state_matrix(&linearise(&sys)).expect("state matrix");
    // Body, wheel and the lagged force F (on the body along +z, on the wheel along −z), road at rest:
    //   (m_b s² + c s + k) Z_b − (c s + k) Z_w − F = 0
    //   −(c s + k) Z_b + (m_w s² + c s + k + k_t) Z_w + F = 0
    //   K_P (T_d s² + s + 1/T_i) Z_b + (τ s + 1) F = 0       (u = K_P(e + ∫e/T_i + T_d ė), e = −ż_b)
    let a11 = vec![KS, CS, MB];
    let a12 = vec![-KS, -CS];
    let a22 = vec![KS + KT, CS, MW];
    let a31 = vec![kp / ti, kp, kp * td];
    let a33 = vec![1.0, tau];
    let (a13, a23, a32) = (vec![-1.0], vec![1.0], vec![0.0]);
    let minor = |p: &Poly, q: &Poly, r: &Poly, s: &Poly| add(&mul(p, q), &mul(r, s), -1.0);
    let det = add(
        &add(
            &mul(&a11, &minor(&a22, &a33, &a23, &a32)),
            &mul(&a12, &minor(&a12, &a33, &a23, &a31)),
            -1.0,
        ),
        &mul(&a13, &minor(&a12, &a32, &a22, &a31)),
        1.0,
    );
    assert_eq!(det.len(), 6, "a quintic: two masses and a lag");
    assert_same_roots(&roots(&det), &eigenvalues(&a), 1e-8);
    // And the loop is stable, as a gentle PID on a quarter car should be.
    assert!(eigenvalues(&a).iter().all(|l| l.re < 0.0));
}

/// One body of mass m on a spring k and damper c to a support, with an actuator to the support under P
/// control of its displacement through a lag τ.
fn mass_with_lag(m: f64, k: f64, c: f64, tau: f64) -> String {
    let urdf = format!(
        "<robot name=\"m\"><link name=\"mass\"><inertial><origin xyz=\"0 0 0\"/><mass value=\"{m}\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link></robot>"
    );
    let posture = format!(
        "schema: 1\nname: mass-with-lag\nmodel: m.urdf\n\
         root: {{ link: mass, position: [0.0, 0.0, 0.5], free: [z] }}\njoints: {{}}\n\
         supports: {{ ground: {{ input: ground }} }}\ninputs: {{ ground: [z] }}\n\
         couplings: [{{ name: mount, a: {{ link: mass }}, b: {{ support: ground }}, normal: {{ stiffness: {k}, damping: {c} }} }}]\n\
         sensors: {{ mass: {{ link: mass }} }}\n\
         actuators:\n  - name: push\n    a: {{ link: mass }}\n    b: {{ support: ground }}\n    tau: {tau}\n\
         \x20   controller:\n      type: pid\n      sensor: mass\n      measure: displacement\n      kp: 1.0\n      ti: 0.3\n"
    );
    format!("{urdf}\n---SPLIT---\n{posture}")
}

#[test]
fn ziegler_nichols_on_a_mass_with_a_lag_gives_the_textbook_gains() {
    let (m, k, c, tau) = (2.0, 800.0, 6.0, 0.05);
    let both = mass_with_lag(m, k, c, tau);
    let (urdf, posture) = both.split_once("\n---SPLIT---\n").unwrap();
    let model = Model::from_texts(Path::new("mass.yaml"), posture, urdf).expect("loads");
    let index = find_actuator(&model, "push").unwrap();
    // Loop K/((τs + 1)(m s² + c s + k)): characteristic τm s³ + (m + τc) s² + (c + τk) s + k + K. Routh's
    // array has a zero in its first column when (m + τc)(c + τk) = τm(k + K): that K is K_u, and the
    // poles on the axis are ±jω_u with ω_u² = (c + τk)/(τm).
    let ku = (m + tau * c) * (c + tau * k) / (tau * m) - k;
    let wu = ((c + tau * k) / (tau * m)).sqrt();
    let tu = 2.0 * std::f64::consts::PI / wu;
    let u = ultimate(&model, index).expect("an ultimate point");
    assert!((u.gain - ku).abs() <= 1e-8 * ku, "K_u {} vs {ku}", u.gain);
    assert!((u.omega - wu).abs() <= 1e-6 * wu, "ω_u {} vs {wu}", u.omega);
    // Ziegler & Nichols (1942), ultimate-sensitivity PID: K_P = 0.6 K_u, T_i = T_u/2, T_d = T_u/8.
    let g = Rule::Classic.gains(u.gain, u.period);
    for (got, want) in [(g.kp, 0.6 * ku), (g.ti, tu / 2.0), (g.td, tu / 8.0)] {
        assert!((got - want).abs() <= 1e-6 * want, "{got} vs {want}");
    }
    // The written posture carries the gains and the provenance, and loads with them.
    let text = retuned_text(posture, index, g, "tuned by seatdyn tune (test)").unwrap();
    assert!(text.contains("# tuned by seatdyn tune (test)"));
    let tuned =
        Model::from_texts(Path::new("mass.yaml"), &text, urdf).expect("the tuned posture loads");
    match tuned.actuators[0].controller {
        seatdyn::model::actuator::Controller::Pid { kp, ti, td, .. } => {
            assert!((kp - g.kp).abs() <= 1e-6 * g.kp);
            assert!((ti.unwrap() - g.ti).abs() <= 1e-6 * g.ti);
            assert!((td - g.td).abs() <= 1e-6 * g.td);
        }
        _ => panic!("not a PID"),
    }
}

/// The steady-state response of the body's acceleration to a road sine of `amp` m at `f` Hz, as a complex
/// amplitude per unit road acceleration, and the largest |F| of the run.
fn sine_response(
    sys: &System,
    f: f64,
    amp: f64,
    contact: ContactLaw,
) -> (Complex<f64>, f64, Vec<f64>) {
    let w = 2.0 * std::f64::consts::PI * f;
    let input = move |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
        u[0] = amp * (w * t).sin();
        ud[0] = amp * w * (w * t).cos();
        udd[0] = -amp * w * w * (w * t).sin();
    };
    let opts = SimulationOptions {
        duration: 12.0,
        dt: 5e-4,
        contact,
        ..Default::default()
    };
    let traj = simulate(sys, &input, &opts, &mut |_| {}).expect("runs");
    let start = traj.samples.len() - (2.0 / opts.dt) as usize;
    let (mut re, mut im, mut count) = (0.0, 0.0, 0.0);
    let mut forces = Vec::new();
    for s in &traj.samples {
        let f = sys.actuator_forces_at(&s.q, &s.qd, &s.qdd, &s.u, &s.ud);
        forces.push(f[0]);
    }
    for s in &traj.samples[start..] {
        let a = s.sensor_accelerations[0][1];
        re += a * (w * s.t).sin();
        im += a * (w * s.t).cos();
        count += 1.0;
    }
    // a(t) = Re(A e^{jωt}) with A = (2/N)(Σ a cos − j Σ a sin)… written for the input's sine phase:
    // the input acceleration is −amp ω² sin ωt = Re(amp ω² j e^{jωt}).
    let resp = Complex::new(2.0 * im / count, -2.0 * re / count);
    let input_acc = Complex::new(0.0, amp * w * w);
    let fmax = forces.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (resp / input_acc, fmax, forces)
}

#[test]
fn the_closed_loop_frf_is_the_time_domain_steady_state_of_a_sine() {
    let sys = super::common::system(ACTIVE);
    let lin = linearise(&sys);
    let f = 2.0;
    let frf = frequency_response(&sys.model, &lin, &[f], &[0], Method::Auto).unwrap();
    let h = frf.find_named("road:z", "T_body_z").unwrap()[0];
    // 1 mm at 2 Hz: the actuator stays far below its limit, the loop is linear.
    let (got, fmax, _) = sine_response(&sys, f, 1e-3, ContactLaw::Bilateral);
    assert!(fmax < 0.5 * 3000.0, "unsaturated run ({fmax} N)");
    assert!((got - h).norm() <= 0.01 * h.norm(), "time {got} vs FRF {h}");
}

#[test]
fn a_saturated_actuator_never_exceeds_its_limit() {
    let mut model = super::common::model(ACTIVE);
    // 3 cm at the body bounce asks ~800 N of the shipped loop: a 300 N actuator saturates.
    let limit = 300.0;
    model.actuators[0].limit = Some(limit);
    let sys = System::new(model).unwrap();
    let (_, fmax, _) = sine_response(&sys, 1.5, 0.03, ContactLaw::Bilateral);
    assert!(fmax <= limit * (1.0 + 1e-12), "{fmax} N > {limit} N");
    assert!(fmax > 0.99 * limit, "the run saturates ({fmax} N)");
}

#[test]
fn the_semi_active_damper_stays_between_its_bounds_and_only_dissipates() {
    let (c_min, c_max) = (300.0, 4000.0);
    let text = quarter_car(&actuator(
        "damper",
        "",
        "semi-active",
        &format!("c_sky: 3000.0\nc_min: {c_min}\nc_max: {c_max}"),
    ));
    let sys = system(&text);
    let w = 2.0 * std::f64::consts::PI * 3.0;
    let input = move |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
        // Two tones so the body and the wheel move out of phase part of the time.
        u[0] = 0.01 * (w * t).sin() + 0.005 * (0.4 * w * t).sin();
        ud[0] = 0.01 * w * (w * t).cos() + 0.002 * w * (0.4 * w * t).cos();
        udd[0] = -0.01 * w * w * (w * t).sin() - 0.0008 * w * w * (0.4 * w * t).sin();
    };
    let opts = SimulationOptions {
        duration: 4.0,
        dt: 5e-4,
        contact: ContactLaw::Bilateral,
        ..Default::default()
    };
    let traj = simulate(&sys, &input, &opts, &mut |_| {}).unwrap();
    let (mut soft, mut hard) = (0, 0);
    for s in &traj.samples {
        let force = sys.actuator_forces_at(&s.q, &s.qd, &s.qdd, &s.u, &s.ud)[0];
        // The damper's force f = −F resists v_rel = ż_body − ż_wheel.
        let (f, v) = (-force, s.qd[0] - s.qd[1]);
        let tol = 1e-9 * (c_max * v.abs()).max(1e-9);
        assert!(f * v >= c_min * v * v - tol, "below c_min at t = {}", s.t);
        assert!(f * v <= c_max * v * v + tol, "above c_max at t = {}", s.t);
        // The power the actuator puts in, F·v_rel, is never positive.
        assert!(force * v <= tol);
        if (f - c_min * v).abs() <= tol {
            soft += 1;
        } else if (f - c_max * v).abs() <= tol {
            hard += 1;
        }
    }
    assert!(soft > 0 && hard > 0, "both bounds are met ({soft}, {hard})");
}

#[test]
fn bad_actuator_specs_are_refused_at_their_line() {
    let pid = |extra: &str| actuator("active", "", "pid", extra);
    let semi = |extra: &str, controller: &str| actuator("d", extra, "semi-active", controller);
    let cases = [
        (pid("kp: -5.0"), "kp", "      kp: -5.0"),
        (
            pid("kp: 1.0\nmeasure: acceleration\ntd: 0.1"),
            "jerk",
            "      td: 0.1",
        ),
        (
            pid("kp: 1.0\nc_min: 3.0"),
            "does not apply",
            "      c_min: 3.0",
        ),
        (
            pid("kp: 1.0").replace("sensor: body", "sensor: head"),
            "sensor `head` does not exist",
            "      sensor: head",
        ),
        (
            semi("tau: 0.1", "c_sky: 1.0\nc_min: 1.0\nc_max: 2.0"),
            "no `tau`",
            "    tau: 0.1",
        ),
        (
            semi("", "c_sky: 1.0\nc_min: 5.0\nc_max: 2.0"),
            "below c_min",
            "      c_max: 2.0",
        ),
    ];
    for (block, needle, line_text) in cases {
        let text = quarter_car(&block);
        let err = load(&text).expect_err(&block).to_string();
        assert!(err.contains(needle), "`{needle}` not in: {err}");
        let line = text.lines().position(|l| l == line_text).unwrap() + 1;
        assert!(
            err.contains(&format!(":{line}:")),
            "line {line} not in: {err}"
        );
    }
}

#[test]
fn acceleration_feedback_without_lag_enters_the_mass_matrix_and_its_poles_match() {
    // F = −K (a_b + v_b/T_i) on the body, −F on the wheel, no lag: q̈ feeds back into the wheel's row, so
    // M is unsymmetric (the state matrix takes its descriptor form and the FRF its direct solve).
    let (k, ti) = (60.0, 0.2);
    let text = quarter_car(&actuator(
        "active",
        "",
        "pid",
        &format!("measure: acceleration\nkp: {k}\nti: {ti}"),
    ));
    let sys = system(&text);
    let lin = linearise(&sys);
    assert!(
        lin.m != lin.m.transpose(),
        "acceleration feedback makes M unsymmetric"
    );
    let a = state_matrix(&lin).expect("state matrix");
    // (m_b s² + c s + k_s + K(s² + s/T_i)) Z_b − (c s + k_s) Z_w = 0
    // −(c s + k_s + K(s² + s/T_i)) Z_b + (m_w s² + c s + k_s + k_t) Z_w = 0
    let p = vec![0.0, k / ti, k];
    let a11 = add(&vec![KS, CS, MB], &p, 1.0);
    let a12 = vec![-KS, -CS];
    let a21 = add(&a12, &p, -1.0);
    let a22 = vec![KS + KT, CS, MW];
    let det = add(&mul(&a11, &a22), &mul(&a12, &a21), -1.0);
    assert_same_roots(&roots(&det), &eigenvalues(&a), 1e-8);
    // The closed-loop FRF (direct) against the time-domain steady state.
    let frf = frequency_response(&sys.model, &lin, &[3.0], &[0], Method::Auto).unwrap();
    let h = frf.find_named("road:z", "T_body_z").unwrap()[0];
    let (got, _, _) = sine_response(&sys, 3.0, 1e-3, ContactLaw::Bilateral);
    assert!((got - h).norm() <= 0.01 * h.norm(), "time {got} vs FRF {h}");
}

/// r.m.s. (spectral, linear model) of the suspension travel z_b − z_w, the passive suspension force and
/// the actuator force (its lag state) on ISO 8608 class `class` at `speed`. Printed for NOTES/docs by
/// `cargo test --release --test integration control::travel -- --ignored --nocapture`.
fn travel_and_force_rms(posture: &str, class: char, speed: f64) -> (f64, f64, f64) {
    use seatdyn::ride::road::iso8608::Iso8608;
    use seatdyn::ride::spectral::{grid, integrate_log};
    let sys = super::common::system(posture);
    let lin = linearise(&sys);
    let road = Iso8608::class(class).unwrap();
    let freqs = grid(&road, speed, 2001);
    let lag = sys
        .model
        .actuators
        .first()
        .and_then(|a| a.lag.map(|l| l.dof));
    let (mut travel, mut spring, mut act) = (Vec::new(), Vec::new(), Vec::new());
    for &f in &freqs {
        let w = 2.0 * std::f64::consts::PI * f;
        let j = Complex::new(0.0, w);
        let z = (lin.k.map(|x| Complex::new(x, 0.0)) + lin.c.map(|x| j * x)
            - lin.m.map(|x| Complex::new(w * w * x, 0.0)))
        .lu()
        .solve(&(lin.b_d.map(|x| Complex::new(x, 0.0)) + lin.b_v.map(|x| j * x)))
        .unwrap();
        let g = road.temporal(f, speed);
        let t = z[(0, 0)] - z[(1, 0)];
        let c = sys.model.couplings[0].normal.damping;
        travel.push(t.norm_sqr() * g);
        spring.push((t * (KS + j * c)).norm_sqr() * g);
        act.push(lag.map_or(0.0, |d| z[(d, 0)].norm_sqr() * g));
    }
    (
        integrate_log(&freqs, &travel).sqrt(),
        integrate_log(&freqs, &spring).sqrt(),
        integrate_log(&freqs, &act).sqrt(),
    )
}

/// The travel and force table of docs/control.md, and what it shows: the skyhook holds the body with less
/// suspension travel than the passive car, and the velocity PID's integral (a spring to the sky) lets the
/// suspension travel more. Run with `--nocapture` to print the table.
#[test]
fn skyhook_shortens_and_the_velocity_pid_lengthens_the_suspension_travel() {
    let rows: Vec<[f64; 3]> = [
        "postures/vehicles/quarter-car.yaml",
        ACTIVE,
        "postures/vehicles/quarter-car-active-skyhook.yaml",
    ]
    .iter()
    .map(|p| {
        let (t, s, a) = travel_and_force_rms(p, 'C', 20.0);
        println!(
            "{p} C: travel {:.2} mm, passive suspension {s:.0} N, actuator {a:.0} N",
            t * 1e3
        );
        [t, s, a]
    })
    .collect();
    let (passive, pid, skyhook) = (rows[0][0], rows[1][0], rows[2][0]);
    assert!(
        skyhook < passive,
        "skyhook {skyhook} m vs passive {passive} m"
    );
    assert!(pid > passive, "PID {pid} m vs passive {passive} m");
    assert!(
        rows[0][2] == 0.0 && rows[1][2] > 0.0 && rows[2][2] > 0.0,
        "{rows:?}"
    );
}

#[test]
fn the_shipped_gains_are_what_seatdyn_tune_gives() {
    let model = super::common::model(ACTIVE);
    let index = find_actuator(&model, "active").unwrap();
    let u = ultimate(&model, index).unwrap();
    let g = Rule::NoOvershoot.gains(u.gain, u.period);
    let seatdyn::model::actuator::Controller::Pid { kp, ti, td, .. } =
        model.actuators[index].controller
    else {
        panic!("not a PID");
    };
    // The posture holds them to 7 significant digits.
    for (shipped, tuned) in [(kp, g.kp), (ti.unwrap(), g.ti), (td, g.td)] {
        assert!(
            (shipped - tuned).abs() <= 1e-6 * tuned,
            "{shipped} vs {tuned}"
        );
    }
    // The CLI refuses to write over its input, and leaves it as it was.
    let before = read(ACTIVE);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args(["tune", ACTIVE, "--actuator", "active", "-o", ACTIVE])
        .current_dir(super::common::repo("."))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert_eq!(before, read(ACTIVE));
}
