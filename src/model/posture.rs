//! The posture file (schema 1) as it is written: serde structures that reject unknown keys. Meaning and
//! cross-references are checked when the [`super::Model`] is built.

use indexmap::IndexMap;
use serde::Deserialize;

/// The schema version this build reads.
pub const SCHEMA_VERSION: u32 = 1;

/// A posture file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostureFile {
    /// Schema version (must be 1).
    pub schema: u32,
    /// Posture name (used in reports).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The URDF, relative to the posture file.
    pub model: String,
    /// Gravitational acceleration (m/s², acting along −z).
    pub gravity: Option<f64>,
    /// Where the root link sits and which of its planar DoFs are free (a model with one tree).
    pub root: Option<RootSpec>,
    /// Several free bodies: one entry per parentless URDF link (instead of `root`).
    pub roots: Option<Vec<RootSpec>>,
    /// Joint coordinates of the posture: deg (revolute) or m (prismatic). Omitted joints are 0.
    #[serde(default)]
    pub pose: IndexMap<String, f64>,
    /// A spring–damper on every non-fixed joint.
    pub joints: IndexMap<String, SpringSpec>,
    /// Rigid support surfaces, each moved by one input channel.
    pub supports: IndexMap<String, SupportSpec>,
    /// Spring–dampers between link points and supports or other links.
    #[serde(default)]
    pub couplings: Vec<CouplingSpec>,
    /// Input channels and the directions each can move in.
    pub inputs: IndexMap<String, Vec<DirectionSpec>>,
    /// Points whose motion is reported.
    #[serde(default)]
    pub sensors: IndexMap<String, PointSpec>,
    /// How spring preloads are set.
    #[serde(default)]
    pub preload: PreloadSpec,
    /// Actuators with their controllers (docs/control.md).
    #[serde(default)]
    pub actuators: Vec<ActuatorSpec>,
}

/// `root:` block.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RootSpec {
    /// The root link (must be the URDF tree's root).
    pub link: String,
    /// Position of the root link frame in the seat frame, m (y is ignored).
    pub position: [f64; 3],
    /// Pitch of the root link frame, degrees.
    #[serde(default)]
    pub pitch_deg: f64,
    /// Free planar DoFs of the root; the others are held fixed in the seat frame.
    #[serde(default)]
    pub free: Vec<DirectionSpec>,
}

/// A planar direction: `x`, `z` or `pitch`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DirectionSpec {
    /// Fore-aft (ISO 2631 x).
    X,
    /// Vertical (ISO 2631 z).
    Z,
    /// Rotation about +y.
    Pitch,
}

/// A linear spring–damper.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    /// Stiffness: N/m (translational) or N·m/rad (rotational). Required unless `table` is given.
    pub stiffness: Option<f64>,
    /// Damping: N·s/m or N·m·s/rad.
    #[serde(default)]
    pub damping: f64,
    /// Cubic coefficient: f_e = stiffness·δ + cubic·δ³ (N/m³ or N·m/rad³; negative softens).
    pub cubic: Option<f64>,
    /// Piecewise-linear force–deflection table `[[deflection, force], ...]` instead of `stiffness`.
    pub table: Option<Vec<[f64; 2]>>,
    /// `false`: the spring takes no share of the weight under `preload: hold` (default true).
    #[serde(default = "yes")]
    pub preload: bool,
    /// A second, linear Kelvin–Voigt element in series through a massless node (e.g. the seat cushion
    /// under the buttock tissue); couplings' `normal` and `shear` only.
    pub series: Option<SeriesSpec>,
}

/// `series:` block: a linear spring–damper in series with its parent element.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// N/m.
    pub stiffness: f64,
    /// N·s/m.
    #[serde(default)]
    pub damping: f64,
    /// N: a slip (regularised Coulomb) law for the damper, f = F·tanh(c·v/F): viscous (c) at small rates,
    /// saturating at ±F once the element slips. With `stiffness: 0` it is a Jenkins-like slider.
    pub slip_force: Option<f64>,
    /// A friction law for the damper (a coupling's `shear` only): its slip force is this coefficient times
    /// the coupling's normal force, f = μ·N·tanh(v/v_s), so a contact pressed harder holds more.
    pub friction: Option<f64>,
    /// m/s: the friction law's slip velocity v_s (its regularisation), with `friction`.
    pub slip_velocity: Option<f64>,
}

fn yes() -> bool {
    true
}

/// A support surface frame in the seat frame.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportSpec {
    /// The input channel that moves it.
    pub input: String,
    /// Origin in the seat frame, m (y ignored).
    #[serde(default)]
    pub origin: [f64; 3],
    /// Pitch of the frame, degrees; its z axis is the surface normal towards the body.
    #[serde(default)]
    pub pitch_deg: f64,
}

/// A point on a link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// Link name.
    pub link: String,
    /// Point in the link frame, m (y ignored); the link origin when omitted.
    #[serde(default)]
    pub point: [f64; 3],
}

/// The `b` end of a coupling: a support or a link, with an optional point.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// A support name.
    pub support: Option<String>,
    /// A link name.
    pub link: Option<String>,
    /// The point in b's frame; where a's point is in the posture when omitted.
    pub point: Option<[f64; 3]>,
    /// With `link`: the pitch (degrees) of b's axes on the link, so the coupling's normal is the z axis
    /// of an inclined frame fixed on it (a backrest on a vehicle's seat); 0 = the link's own axes.
    pub pitch_deg: Option<f64>,
}

/// A coupling between a link point and a support or another link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingSpec {
    /// Name (unique).
    pub name: String,
    /// The body end.
    pub a: PointSpec,
    /// The other end; its frame gives the directions (normal = z, shear = x).
    pub b: TargetSpec,
    /// Along b's z axis.
    pub normal: Option<SpringSpec>,
    /// Along b's x axis.
    pub shear: Option<SpringSpec>,
    /// On the relative pitch θa − θb (a bushing's rotational spring, N·m/rad).
    pub pitch: Option<SpringSpec>,
    /// The normal force cannot pull (time domain only).
    #[serde(default)]
    pub unilateral: bool,
}

/// `preload:` value.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PreloadSpec {
    /// The posture is the static equilibrium; preloads are solved for.
    #[default]
    Hold,
    /// Springs are relaxed in the posture; the body settles.
    Free,
}

// The `actuators:` list as it is written (the validated form is `super::actuator::Actuator`).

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
