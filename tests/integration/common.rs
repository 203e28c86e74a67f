//! Fixtures shared by the test modules: paths in the repository, the shipped and test postures, systems
//! built from a posture file or from inline texts, and temporary copies or edits of the example posture.
//! One version of each, so that the modules cannot drift apart in how they load.

use std::path::{Path, PathBuf};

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
