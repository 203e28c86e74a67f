//! Building a [`Model`] from a posture file and its URDF: every cross-reference and value is checked,
//! and every error points at the offending line.

use std::path::Path;

use super::context::*;
use super::located::yaml_error;
use super::schema::{check_schema, MAX_FLOW_DEPTH, STANDARD_GRAVITY};
use super::tree::*;
use crate::model::error::LoadError;
use crate::model::posture::{PostureFile, PreloadSpec};
use crate::model::urdf::UrdfTree;
use crate::model::yaml_index::YamlIndex;
use crate::model::*;

/// Parses `text` (the posture at `path`), reads its URDF with `read_urdf` and builds the model.
pub(in crate::model) fn build(
    path: &Path,
    text: &str,
    read_urdf: impl FnOnce(&Path) -> Result<UrdfTree, LoadError>,
) -> Result<Model, LoadError> {
    let posture = Posture {
        path,
        text,
        index: YamlIndex::new(text),
        tables: Default::default(),
    };
    let (file, gravity) = read_file(&posture)?;
    let urdf_file = resolve(path, &file.model);
    let tree = read_urdf(&urdf_file)?;
    let mut b = Builder {
        p: &posture,
        f: &file,
        tree: &tree,
        urdf_file: &urdf_file,
    };
    let (bodies, dofs, links, root_pose) = b.bodies()?;
    if dofs.is_empty() {
        // Nothing moves: there is no equilibrium to solve and nothing to analyse (the mechanics would
        // otherwise be handed empty matrices).
        return Err(posture
            .err(if file.roots.is_some() { "roots" } else { "root.free" }, "the model has no degrees of freedom")
            .hint("free some root coordinates (`root.free: [x, z, pitch]`) or give the URDF a non-fixed joint"));
    }
    let mut posture_q = b.posture_coordinates(&dofs, &root_pose)?;
    let mut dofs = dofs;
    let joint_springs = b.joint_springs(&dofs)?;
    let (channels, inputs) = b.inputs()?;
    let supports = b.supports(&channels)?;
    let find = |name: &str| {
        links
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, bp, pitch)| (*bp, *pitch))
    };
    let couplings = b.couplings(&find, &supports, &mut dofs)?;
    let sensors = b.sensors(&find)?;
    let actuators = crate::model::actuators::actuators(
        &ActuatorContext {
            b: &b,
            find: &find,
            supports: &supports,
        },
        &file.actuators,
        &sensors,
        &mut dofs,
    )?;
    // Series nodes and controller states start at 0; `preload` places the series rests so the posture
    // is the equilibrium.
    posture_q.resize(dofs.len(), 0.0);
    let joint_limits = crate::model::limits::of_dofs(&tree, &dofs);
    b.check_channels_used(&channels, &supports)?;
    let mut model = Model {
        name: file.name.clone(),
        description: file.description.clone(),
        posture_file: path.to_path_buf(),
        urdf_file,
        gravity,
        bodies,
        dofs,
        posture: posture_q,
        joint_limits,
        joint_springs,
        supports,
        couplings,
        channels,
        inputs,
        sensors,
        preload: match file.preload {
            PreloadSpec::Hold => Preload::Hold,
            PreloadSpec::Free => Preload::Free,
        },
        links,
        adjusted_springs: Vec::new(),
        mounting: None,
        tables: posture.tables.take(),
        actuators,
    };
    crate::model::actuators::place_references(&mut model);
    Ok(model)
}

/// The posture file parsed and its top-level scalars checked: flow nesting bounded, keys known, a name
/// given, gravity ≥ 0.
fn read_file(posture: &Posture) -> Result<(PostureFile, f64), LoadError> {
    let (path, text) = (posture.path, posture.text);
    if let Some((line, column)) = crate::model::yaml_index::deep_flow_nesting(text, MAX_FLOW_DEPTH)
    {
        return Err(LoadError::at(
            path,
            Some(line),
            Some(column),
            format!("`[` / `{{` nest more than {MAX_FLOW_DEPTH} deep"),
        )
        .hint("a posture nests at most three levels (e.g. `a: { point: [0, 0, 0] }`): close the brackets"));
    }
    check_schema(posture, text)?;
    let file: PostureFile = serde_yaml::from_str(text).map_err(|e| yaml_error(path, text, &e))?;
    let gravity = posture.number(
        "gravity",
        file.gravity.unwrap_or(STANDARD_GRAVITY),
        Quantity::Acceleration,
    )?;
    if file.name.trim().is_empty() {
        return Err(posture
            .err("name", "the posture's `name` is empty")
            .hint("name the posture (e.g. `name: normal-backrest-20`): reports and batches tell postures apart by it"));
    }
    if gravity < 0.0 {
        return Err(posture
            .err("gravity", "gravity must be ≥ 0 (it acts along −z)")
            .hint("m/s², e.g. 9.80665; omit the key for standard gravity"));
    }
    Ok((file, gravity))
}

/// What the actuator checks borrow from the loader.
pub(super) struct ActuatorContext<'a, 'b> {
    pub(super) b: &'a Builder<'b>,
    pub(super) find: &'a dyn Fn(&str) -> Option<(BodyPoint, f64)>,
    pub(super) supports: &'a [Support],
}

impl crate::model::actuators::Context for ActuatorContext<'_, '_> {
    fn err(&self, key: &str, msg: String) -> LoadError {
        self.b.p.err(key, msg)
    }

    fn body_point(
        &self,
        key: &str,
        spec: &crate::model::posture::PointSpec,
    ) -> Result<BodyPoint, LoadError> {
        self.b.body_point(key, &spec.link, spec.point, self.find)
    }

    fn end(
        &self,
        key: &str,
        name: &str,
        target: &crate::model::posture::TargetSpec,
    ) -> Result<CouplingEnd, LoadError> {
        let label = format!("actuator `{name}`");
        self.b.end(key, &label, target, self.find, self.supports)
    }
}
