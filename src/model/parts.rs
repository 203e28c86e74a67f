//! The parts of a validated model: coordinates, bodies, springs and their laws, supports, couplings,
//! input channels and sensors (SI units, seat frame).

use super::urdf::Visual;
use crate::planar::Pose2;

/// A planar direction in the seat frame (ISO 2631-1 basicentric axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Fore-aft, +x forward (back to chest).
    X,
    /// Vertical, +z up.
    Z,
    /// Pitch about +y; positive tips +z towards +x.
    Pitch,
}

impl Direction {
    /// `x`, `z` or `pitch`, as in file formats and column names.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::X => "x",
            Direction::Z => "z",
            Direction::Pitch => "pitch",
        }
    }

    /// Index in an (x, z, pitch) triple.
    pub fn index(self) -> usize {
        match self {
            Direction::X => 0,
            Direction::Z => 1,
            Direction::Pitch => 2,
        }
    }
}

/// What a generalised coordinate is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DofKind {
    /// Root link origin x in the seat frame (m).
    RootX,
    /// Root link origin z in the seat frame (m).
    RootZ,
    /// Root link absolute pitch (rad).
    RootPitch,
    /// Revolute joint angle (rad) of the joint into `body`; the body turns by `sign`·q about +y.
    Revolute {
        /// The child body.
        body: usize,
        /// Axis sign (±1).
        sign: f64,
    },
    /// Prismatic joint displacement (m) of the joint into `body`, along `axis` (unit, joint frame).
    Prismatic {
        /// The child body.
        body: usize,
        /// Unit axis (x, z) in the joint frame.
        axis: [f64; 2],
    },
    /// The deflection (m) of a coupling's series element: the internal state of the massless node between
    /// the element and its series partner. It has no mass; its equation is first order.
    Node {
        /// The coupling.
        coupling: usize,
        /// [`Direction::Z`] (normal) or [`Direction::X`] (shear).
        direction: Direction,
    },
    /// A controller's internal state (a PID integral or an actuator's lagged force,
    /// [`crate::model::actuator`]): first order, no mass, like a series node.
    Control {
        /// The actuator.
        actuator: usize,
    },
}

/// A generalised coordinate.
#[derive(Debug, Clone)]
pub struct Dof {
    /// `root_x`, `root_z`, `root_pitch` or the joint name.
    pub name: String,
    /// What it is.
    pub kind: DofKind,
}

impl Dof {
    /// True for angles (rad), false for lengths (m).
    pub fn is_angle(&self) -> bool {
        matches!(self.kind, DofKind::RootPitch | DofKind::Revolute { .. })
    }

    /// True for a joint coordinate (revolute or prismatic), which has a joint spring.
    pub fn is_joint(&self) -> bool {
        matches!(
            self.kind,
            DofKind::Revolute { .. } | DofKind::Prismatic { .. }
        )
    }

    /// True for a first-order coordinate without mass (a series element's node, a controller state):
    /// not a body coordinate.
    pub fn is_node(&self) -> bool {
        matches!(self.kind, DofKind::Node { .. } | DofKind::Control { .. })
    }
}

/// One coordinate of the root pose: a generalised coordinate, or held fixed in the seat frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootCoordinate {
    /// Free: the index of its generalised coordinate.
    Free(usize),
    /// Held at this value (m or rad).
    Fixed(f64),
}

/// How a body hangs on its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attachment {
    /// The root body: pose (x, z, pitch) in the seat frame.
    Root([RootCoordinate; 3]),
    /// A joint on `parent` with frame `origin` (in the parent body frame) and coordinate `dof`.
    Joint {
        /// Parent body index (always smaller than the child's).
        parent: usize,
        /// Joint frame in the parent body frame.
        origin: Pose2,
        /// The joint's generalised coordinate.
        dof: usize,
    },
}

/// A rigid body: one moving URDF link with the links fixed to it merged in.
#[derive(Debug, Clone)]
pub struct Body {
    /// The moving link's name.
    pub name: String,
    /// How it is attached.
    pub attachment: Attachment,
    /// Mass (kg), including merged links.
    pub mass: f64,
    /// Centre of mass (x, z) in the body frame (m).
    pub com: [f64; 2],
    /// Moment of inertia about y through the centre of mass (kg·m²).
    pub iyy: f64,
    /// Visual geometry, in the body frame.
    pub visuals: Vec<Visual>,
}

/// A point fixed in a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPoint {
    /// Body index.
    pub body: usize,
    /// Point (x, z) in the body frame (m).
    pub point: [f64; 2],
}

/// A spring–damper law: force = f_e(δ) + damping·δ̇ (SI), with the elastic force f_e linear
/// (stiffness·δ), cubic (stiffness·δ + cubic·δ³; cubic < 0 softens) or a piecewise-linear table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// N/m or N·m/rad: the stiffness at zero deflection (for a table, the slope through 0).
    pub stiffness: f64,
    /// N·s/m or N·m·s/rad.
    pub damping: f64,
    /// Cubic coefficient, N/m³ or N·m/rad³ (0 for a linear spring).
    pub cubic: f64,
    /// Index into [`Model::tables`] when the elastic force is a force–deflection table.
    pub table: Option<usize>,
    /// Whether `preload: hold` gives it a share of the weight (false: its rest position is the posture,
    /// e.g. the back's shear on a backrest, a contact made after the body settled on the seat).
    pub preload: bool,
}

/// A piecewise-linear force–deflection law: deflections ascending (m or rad), forces ascending (N or N·m),
/// passing through (0, 0); extrapolated with the end segments' slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTable {
    /// Deflections, ascending.
    pub deflection: Vec<f64>,
    /// Forces at those deflections, ascending.
    pub force: Vec<f64>,
}

impl Spring {
    /// No spring.
    pub const NONE: Spring = Spring {
        stiffness: 0.0,
        damping: 0.0,
        cubic: 0.0,
        table: None,
        preload: true,
    };
}

/// A joint spring–damper on a joint coordinate.
#[derive(Debug, Clone)]
pub struct JointSpring {
    /// The joint's generalised coordinate.
    pub dof: usize,
    /// The law.
    pub spring: Spring,
}

/// A rigid support surface moved by one input channel.
#[derive(Debug, Clone)]
pub struct Support {
    /// Name (`seat_pan`, `backrest`, `floor`, …).
    pub name: String,
    /// Frame in the seat frame at rest; its z axis is the surface normal towards the body.
    pub frame: Pose2,
    /// The channel that moves it.
    pub channel: usize,
}

/// The `b` end of a coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CouplingEnd {
    /// A support; the point is in the support frame (`None`: where a's point is in the posture).
    Support {
        /// Support index.
        support: usize,
        /// Point in the support frame.
        point: Option<[f64; 2]>,
    },
    /// A body; the point is in the body frame (`None`: where a's point is in the posture).
    Body {
        /// Body index.
        body: usize,
        /// Point in the body frame.
        point: Option<[f64; 2]>,
    },
}

/// A linear Kelvin–Voigt element in series with a coupling component (Liang & Chiang 2008 eq. 1: the
/// seat cushion under the tissue), joined to it through a massless node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Series {
    /// N/m.
    pub stiffness: f64,
    /// N·s/m: the damper's slope at zero rate (its linearisation).
    pub damping: f64,
    /// N: with a slip law the damper's force is F·tanh(c·v/F), viscous at small rates and bounded by ±F.
    pub slip_force: Option<f64>,
    /// A friction law instead of the viscous one: the damper slips at μ times the normal force.
    pub friction: Option<Friction>,
    /// The node's coordinate: the series element's deflection.
    pub dof: usize,
}

/// Regularised Coulomb friction along a contact, f = μ·N·tanh(v/v_s): bounded by μ·N, with the slope
/// μ·N/v_s at zero rate, so the linear model's friction stiffens with the normal load the contact carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// μ (dimensionless).
    pub coefficient: f64,
    /// v_s (m/s).
    pub slip_velocity: f64,
}

impl Series {
    /// The damper's force at rate `v` (N): c·v, or F·tanh(c·v/F) with a slip law, or μ·N·tanh(v/v_s) with
    /// friction, N the normal force pressing the contact (`normal`, N; never below 0). Each law dissipates
    /// at every rate (f·v ≥ 0); the linear model sees its slope at v = 0 (c, or μ·N/v_s, whose change with
    /// N is multiplied by tanh(0) = 0 there).
    pub fn damper_force<T: crate::planar::Real>(&self, v: T, normal: T) -> T {
        if let Some(fr) = self.friction {
            let n = if normal.value() > 0.0 {
                normal
            } else {
                T::zero()
            };
            return n * T::cst(fr.coefficient) * (v * T::cst(1.0 / fr.slip_velocity)).tanh();
        }
        match self.slip_force {
            None => T::cst(self.damping) * v,
            Some(f) => T::cst(f) * (T::cst(self.damping / f) * v).tanh(),
        }
    }

    /// The damper's (slope at zero rate, slip force) when the normal force is `normal` (N): what the
    /// linear model and the dissipation see.
    pub fn damper_slope(&self, normal: f64) -> (f64, Option<f64>) {
        match self.friction {
            Some(fr) if normal > 0.0 => {
                let f = fr.coefficient * normal;
                (f / fr.slip_velocity, Some(f))
            }
            Some(_) => (0.0, None),
            None => (self.damping, self.slip_force),
        }
    }
}

/// A spring–damper between a body point and a support or another body, acting along b's axes; with a
/// `pitch` component between two bodies it is the bushing element of the multibody literature.
#[derive(Debug, Clone)]
pub struct Coupling {
    /// Name.
    pub name: String,
    /// The body end.
    pub a: BodyPoint,
    /// The other end; its frame's z axis is the normal, its x axis the shear direction.
    pub b: CouplingEnd,
    /// Along b's z axis.
    pub normal: Spring,
    /// Along b's x axis.
    pub shear: Spring,
    /// On the relative pitch θa − θb (N·m/rad).
    pub pitch: Spring,
    /// Series elements of the normal and the shear component.
    pub series: [Option<Series>; 2],
    /// The normal force cannot pull (time domain only; linear analyses assume contact).
    pub unilateral: bool,
    /// When `b` is a body: the pitch (rad) of b's axes relative to that body's frame, an inclined frame
    /// fixed on it (a backrest on a vehicle); 0 for the body's own axes and for a support (whose frame
    /// has its own pitch).
    pub b_pitch: f64,
}

/// An input channel: a rigid motion of the seat frame (x, z, pitch about its origin) applied to its supports.
#[derive(Debug, Clone)]
pub struct Channel {
    /// Name (`seat`, `floor`).
    pub name: String,
    /// Directions it can move in.
    pub directions: Vec<Direction>,
}

/// One excitation input: a (channel, direction) pair. The model's inputs are in file order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// Channel index.
    pub channel: usize,
    /// Direction.
    pub direction: Direction,
}

/// A point whose motion is reported.
#[derive(Debug, Clone)]
pub struct Sensor {
    /// Name (`head`, `pelvis`, …).
    pub name: String,
    /// Where it is.
    pub at: BodyPoint,
}

/// How preloads are set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preload {
    /// The posture is the static equilibrium; the springs' rest positions are placed so that it is.
    Hold,
    /// Springs are relaxed in the posture; the body settles under gravity.
    Free,
}

#[cfg(test)]
mod friction_tests {
    use super::{Friction, Series};

    fn contact() -> Series {
        Series {
            stiffness: 0.0,
            damping: 0.0,
            slip_force: None,
            friction: Some(Friction {
                coefficient: 0.4,
                slip_velocity: 0.01,
            }),
            dof: 0,
        }
    }

    #[test]
    fn friction_slips_at_mu_n_and_its_slope_grows_with_the_normal_force() {
        let s = contact();
        for n in [10.0, 70.0] {
            // Slope at zero rate μN/v_s (central difference; the linearisation differentiates it exactly).
            let h = 1e-7;
            let slope = (s.damper_force(h, n) - s.damper_force(-h, n)) / (2.0 * h);
            assert!((slope - 0.4 * n / 0.01).abs() < 1e-6 * n, "{slope}");
            assert_eq!(s.damper_slope(n), (0.4 * n / 0.01, Some(0.4 * n)));
            // Bounded by μN, dissipating at every rate.
            for v in [-3.0, -1e-3, 2e-4, 0.5, 40.0] {
                let f: f64 = s.damper_force(v, n);
                assert!(
                    f.abs() <= 0.4 * n * (1.0 + 1e-12) && f * v > 0.0,
                    "{v}: {f}"
                );
            }
        }
        // A contact that pulls (N < 0) or has lifted off (N = 0) passes no friction.
        assert_eq!(s.damper_force(0.3, -5.0), 0.0);
        assert_eq!(s.damper_slope(0.0), (0.0, None));
    }
}
