//! The `actuators:` list of a posture file as it is written (serde; unknown keys are refused).

use serde::Deserialize;

use crate::model::posture::{DirectionSpec, PointSpec, TargetSpec};

/// One actuator.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Name (unique).
    pub name: String,
    /// The body end (pushed along b's z axis by a positive force).
    pub a: PointSpec,
    /// A support or a link; its frame's z axis is the line of action.
    pub b: TargetSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// Actuator lag τ (s): τ Ḟ + F = u. PID and skyhook only.
    pub tau: Option<f64>,
    /// Force limit (N): |u| ≤ limit. PID and skyhook only.
    pub limit: Option<f64>,
}

/// `controller:` block.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `pid`, `skyhook` or `semi-active`.
    #[serde(rename = "type")]
    pub kind: ControllerKind,
    /// The sensor measured.
    pub sensor: String,
    /// Its component: `x` or `z` (default z).
    #[serde(default = "z")]
    pub direction: DirectionSpec,
    /// `displacement`, `velocity` or `acceleration` (PID only; default velocity).
    pub measure: Option<MeasureSpec>,
    /// PID proportional gain.
    pub kp: Option<f64>,
    /// PID integral time (s); omitted: no integral action.
    pub ti: Option<f64>,
    /// PID derivative time (s).
    pub td: Option<f64>,
    /// Skyhook coefficient (N·s/m).
    pub c_sky: Option<f64>,
    /// Semi-active lower bound (N·s/m).
    pub c_min: Option<f64>,
    /// Semi-active upper bound (N·s/m).
    pub c_max: Option<f64>,
}

fn z() -> DirectionSpec {
    DirectionSpec::Z
}

/// Controller kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Parallel PID.
    Pid,
    /// Ideal active skyhook.
    Skyhook,
    /// Semi-active clipped skyhook damper.
    SemiActive,
}

/// `measure:` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeasureSpec {
    /// m.
    Displacement,
    /// m/s.
    Velocity,
    /// m/s².
    Acceleration,
}
