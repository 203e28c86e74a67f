//! Fixtures shared by the test modules: paths in the repository, the shipped and test postures, systems
//! built from a posture file or from inline texts, and temporary copies or edits of the example posture.
//! One version of each, so that the modules cannot drift apart in how they load. Also the helpers more than
//! one module uses: a ramped sine input and its phasor, the two-body bushing model, a load error's text,
//! the modal-versus-direct FRF check. Modules share fixtures only through here.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use nalgebra::Complex;
use seatdyn::analysis::time::trajectory::Trajectory;
use seatdyn::analysis::{frequency_response, linearise, Method};
use seatdyn::mechanics::System;
use seatdyn::model::Model;

/// The shipped example posture and its model (repository-relative).
pub const EXAMPLE: &str = "postures/example-upright.yaml";
pub const EXAMPLE_URDF: &str = "models/example-seated-5seg.urdf";
/// The branched test body (tests/data): every joint type, a prismatic joint, three couplings.
pub const BRANCHED: &str = "tests/data/branched.yaml";
pub const BRANCHED_URDF: &str = "tests/data/branched.urdf";

/// `rel` in the repository (an absolute `rel` stays as it is).
pub fn repo(rel: impl AsRef<Path>) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The text of a file (repository-relative or absolute); panics naming it.
pub fn read(path: impl AsRef<Path>) -> String {
    let path = repo(path);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Writes `text` to `dir/name` (creating the folders on the way) and returns that path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap_or_else(|e| panic!("{}: {e}", parent.display()));
    }
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    path
}

/// The files of `dir` (repository-relative or absolute) ending in `.ext`, sorted; none when `dir` is absent.
pub fn files_in(dir: impl AsRef<Path>, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(repo(dir))
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == ext))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The model of a posture file (repository-relative or absolute); panics with the load error.
pub fn model(posture: impl AsRef<Path>) -> Model {
    let path = repo(posture);
    Model::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The system of a posture file (repository-relative or absolute); panics with the error.
pub fn system(posture: impl AsRef<Path>) -> System {
    let path = repo(posture);
    System::new(model(&path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The model of a posture and URDF given as texts (the posture is called `inline/posture.yaml`).
pub fn inline_model(posture: &str, urdf: &str) -> Model {
    Model::from_texts(Path::new("inline/posture.yaml"), posture, urdf)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The system of a posture and URDF given as texts.
pub fn inline_system(posture: &str, urdf: &str) -> System {
    System::new(inline_model(posture, urdf)).unwrap_or_else(|e| panic!("{e}"))
}

/// Two masses in series on the seat: the pelvis on a cushion (a coupling: an external force in rapier), the
/// torso on a prismatic spine spring (a force-based joint motor in rapier).
pub const TWO_MASS_URDF: &str = r#"<robot name="two">
  <link name="pelvis"><inertial><mass value="31.1"/><inertia ixx="1" iyy="0.8" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="torso"><inertial><origin xyz="0.03 0 0.2"/><mass value="24.3"/><inertia ixx="1" iyy="0.9" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="spine" type="prismatic"><parent link="pelvis"/><child link="torso"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/></joint>
</robot>"#;
pub const TWO_MASS_POSTURE: &str = "schema: 1\nname: two-dof\nmodel: two.urdf\nroot: { link: pelvis, position: [0, 0, 0.1], free: [z] }\njoints:\n  spine: { stiffness: 3.7e4, damping: 410.0 }\nsupports:\n  seat_pan: { input: seat }\ncouplings:\n  - name: cushion\n    a: { link: pelvis }\n    b: { support: seat_pan }\n    normal: { stiffness: 4.29e4, damping: 721.0 }\ninputs:\n  seat: [z]\nsensors:\n  pelvis: { link: pelvis }\n  torso: { link: torso, point: [0.03, 0, 0.2] }\npreload: hold\n";

/// The system of [`TWO_MASS_POSTURE`] and [`TWO_MASS_URDF`].
pub fn two_mass() -> System {
    inline_system(TWO_MASS_POSTURE, TWO_MASS_URDF)
}

/// The index of the sensor called `name`; panics naming it.
pub fn sensor(model: &Model, name: &str) -> usize {
    index_of(
        "sensor",
        model.sensors.iter().map(|s| s.name.as_str()),
        name,
    )
}

/// The index of the body called `name`; panics naming it.
pub fn body(model: &Model, name: &str) -> usize {
    index_of("body", model.bodies.iter().map(|b| b.name.as_str()), name)
}

fn index_of<'a>(kind: &str, mut names: impl Iterator<Item = &'a str>, name: &str) -> usize {
    names
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no {kind} `{name}`"))
}

/// A copy of the example posture and its URDF in `dir` (`dir/postures`, `dir/models`, the same layout as
/// the repository), so nothing a test writes can touch the shipped files; returns the posture's path.
pub fn example_copy(dir: &Path) -> PathBuf {
    write(dir, EXAMPLE_URDF, &read(EXAMPLE_URDF));
    write(dir, EXAMPLE, &read(EXAMPLE))
}

/// The example posture with each `(from, to)` of `edits` replaced (every occurrence; each must be there, so
/// the test data cannot drift from the test) and its model named by absolute path, written to `dir/name`;
/// returns that path.
pub fn edited_example(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let model_line = format!("model: ../{EXAMPLE_URDF}");
    let mut text = read(EXAMPLE);
    for (from, to) in [(
        model_line.as_str(),
        format!("model: {}", repo(EXAMPLE_URDF).display()),
    )]
    .into_iter()
    .chain(edits.iter().map(|&(f, t)| (f, t.to_string())))
    {
        assert!(text.contains(from), "{EXAMPLE} changed: `{from}` not found");
        text = text.replace(from, &to);
    }
    write(dir, name, &text)
}

/// A sine of acceleration amplitude `amp` at `f` Hz on input `k`, started smoothly: the displacement is
/// w(t)·(−amp/ω²) sin ωt with a C² ramp w over `ramp` s, differentiated exactly.
pub fn sine(
    k: usize,
    f: f64,
    amp: f64,
    ramp: f64,
) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    move |t, u, ud, udd| {
        u.iter_mut()
            .chain(ud.iter_mut())
            .chain(udd.iter_mut())
            .for_each(|x| *x = 0.0);
        let w = 2.0 * PI * f;
        let x = (t / ramp).min(1.0);
        // w(x) = 10x³ − 15x⁴ + 6x⁵ (smoothstep, C²), derivatives with respect to t.
        let (r, r1, r2) = if t < ramp {
            (
                x * x * x * (10.0 - 15.0 * x + 6.0 * x * x),
                30.0 * x * x * (1.0 - x).powi(2) / ramp,
                60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (ramp * ramp),
            )
        } else {
            (1.0, 0.0, 0.0)
        };
        let (s, c) = (w * t).sin_cos();
        let (d, d1, d2) = (-amp / (w * w) * s, -amp / w * c, amp * s);
        u[k] = r * d;
        ud[k] = r1 * d + r * d1;
        udd[k] = r2 * d + 2.0 * r1 * d1 + r * d2;
    }
}

/// Complex amplitude of `x(t)` at `f` Hz over the samples with t ≥ t0 (a whole number of periods).
pub fn phasor(
    traj: &Trajectory,
    f: f64,
    t0: f64,
    value: impl Fn(&seatdyn::analysis::time::trajectory::Sample) -> f64,
) -> Complex<f64> {
    let period = 1.0 / f;
    let t_end = traj.samples.last().unwrap().t;
    let periods = ((t_end - t0) / period).floor();
    let t1 = t_end - periods * period;
    let (mut acc, mut n) = (Complex::new(0.0, 0.0), 0.0);
    let pts: Vec<_> = traj.samples.iter().filter(|s| s.t >= t1 - 1e-12).collect();
    for (i, s) in pts.iter().enumerate() {
        let wgt = if i == 0 || i == pts.len() - 1 {
            0.5
        } else {
            1.0
        }; // trapezoid over whole periods
        acc += Complex::from_polar(1.0, 2.0 * PI * f * s.t) * value(s) * wgt;
        n += wgt;
    }
    // x = Re(X e^{jωt}) → X = (2/N) Σ x e^{−jωt}; we accumulated e^{+jωt}, so conjugate.
    (acc * (2.0 / (n - 1.0))).conj()
}

pub const KN: f64 = 4.0e4;
pub const KT: f64 = 1.5e4;
pub const KP: f64 = 300.0;
pub const SEAT: [f64; 3] = [2.0e4, 5.0e4, 800.0]; // shear (x), normal (z), pitch

/// Two free bodies joined by a bushing at P; body B also sits on the seat through a coupling at its
/// origin with normal, shear and pitch springs. Gravity 0, so the posture is the unloaded equilibrium.
pub const TWO_BODY_URDF: &str = r#"<robot name="two">
  <link name="a"><inertial><mass value="10"/><inertia ixx="1" iyy="0.4" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><mass value="20"/><inertia ixx="1" iyy="0.9" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"#;

pub fn two_body_posture() -> String {
    two_bodies(0.0, 0.0)
}

/// The two bodies under `gravity` (m/s², preloads held) with dampers of `c` s times each stiffness.
pub fn two_bodies(gravity: f64, c: f64) -> String {
    format!(
        "schema: 1\nname: bushing\nmodel: two.urdf\ngravity: {gravity}\nroots:\n  - {{ link: a, position: [0.1, 0, 0.6], free: [x, z, pitch] }}\n  \
         - {{ link: b, position: [0.0, 0, 0.3], free: [x, z, pitch] }}\njoints: {{}}\nsupports:\n  seat_pan: {{ input: seat }}\n\
         couplings:\n  - name: joint\n    a: {{ link: a, point: [-0.05, 0, -0.15] }}\n    b: {{ link: b }}\n    \
         normal: {{ stiffness: {KN}, damping: {} }}\n    shear: {{ stiffness: {KT}, damping: {} }}\n    pitch: {{ stiffness: {KP}, damping: {} }}\n  \
         - name: seat\n    a: {{ link: b }}\n    b: {{ support: seat_pan }}\n    shear: {{ stiffness: {}, damping: {} }}\n    normal: {{ stiffness: {}, damping: {} }}\n    \
         pitch: {{ stiffness: {}, damping: {} }}\ninputs:\n  seat: [z, x]\nsensors:\n  a: {{ link: a }}\n",
        c * KN, c * KT, c * KP, SEAT[0], c * SEAT[0], SEAT[1], c * SEAT[1], SEAT[2], c * SEAT[2]
    )
}

/// The loaded, damped two-body bushing model: the bushing carries body a's weight on b's turning axes.
pub fn loaded_bushing() -> seatdyn::mechanics::System {
    inline_system(&two_bodies(9.80665, 0.004), TWO_BODY_URDF)
}

pub fn load_error(posture: &str, urdf: &str) -> String {
    match Model::from_texts(std::path::Path::new("inline/posture.yaml"), posture, urdf) {
        Ok(_) => panic!("accepted:\n{posture}"),
        Err(e) => e.to_string(),
    }
}

/// The modal and the direct FRF of `sys` agree to 1e-9 of each quantity's largest magnitude, on `n`
/// frequencies 0.25 Hz apart.
pub fn assert_modal_matches_direct(sys: &seatdyn::mechanics::System, n: usize) {
    let lin = linearise(sys);
    let freqs: Vec<f64> = (1..=n).map(|i| 0.25 * i as f64).collect();
    let inputs: Vec<usize> = (0..sys.model.inputs.len()).collect();
    let a = frequency_response(&sys.model, &lin, &freqs, &inputs, Method::Modal).unwrap();
    let b = frequency_response(&sys.model, &lin, &freqs, &inputs, Method::Direct).unwrap();
    for i in 0..inputs.len() {
        for q in 0..a.quantities.len() {
            let scale = b.get(i, q).iter().fold(1e-12f64, |m, v| m.max(v.norm()));
            for (x, y) in a.get(i, q).iter().zip(b.get(i, q)) {
                assert!(
                    (x - y).norm() < 1e-9 * scale,
                    "{} {}: {x} vs {y}",
                    a.input_ids[i],
                    a.quantities[q].name
                );
            }
        }
    }
}
