//! Active and semi-active suspension control: actuators between two bodies (or a body and a support)
//! whose force comes from a controller (docs/control.md).
//!
//! An actuator pushes its `a` point along the `b` frame's z axis with force F and its `b` end the other
//! way. F comes from a PID controller (parallel form, on a sensor's displacement, velocity or
//! acceleration), an ideal skyhook, or a semi-active damper bounded between c_min and c_max (clipped
//! skyhook). The controller's internal states (the PID integral, the actuator lag τ Ḟ + F = u) are
//! first-order generalised coordinates ([`crate::model::DofKind::Control`]), exactly like the massless
//! node of a series cushion, so the residual carries their equations and the linearisation, FRFs, modes
//! and the implicit stepper see the closed loop with no special case.

use crate::model::{BodyPoint, CouplingEnd, Direction};

/// What a controller measures of its sensor (absolute motion, seat frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// Position less its value in the posture (m).
    Displacement,
    /// Velocity (m/s).
    Velocity,
    /// Acceleration (m/s²).
    Acceleration,
}

impl Measure {
    /// `displacement`, `velocity`, `acceleration`.
    pub fn as_str(self) -> &'static str {
        match self {
            Measure::Displacement => "displacement",
            Measure::Velocity => "velocity",
            Measure::Acceleration => "acceleration",
        }
    }
}

/// A sensor signal: which sensor, which component, and its posture position (the displacement's zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Signal {
    /// Sensor index.
    pub sensor: usize,
    /// [`Direction::X`] or [`Direction::Z`].
    pub direction: Direction,
    /// What is measured.
    pub measure: Measure,
    /// The sensor's coordinate along `direction` in the posture (m): the displacement's zero, so the
    /// controller is silent in the posture.
    pub reference: f64,
}

/// A controller law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller {
    /// Parallel PID on the error e = −y (reference 0): u = K_P (e + ∫e/T_i + T_d ė).
    Pid {
        /// The measured signal y.
        signal: Signal,
        /// Proportional gain K_P (N per unit of the signal).
        kp: f64,
        /// Integral time T_i (s); `None`: no integral action.
        ti: Option<f64>,
        /// Derivative time T_d (s).
        td: f64,
        /// The integral state's coordinate (only for displacement feedback: for velocity or
        /// acceleration the integral is the displacement or velocity itself).
        integral_dof: Option<usize>,
    },
    /// Ideal (active) skyhook: u = −c_sky · v of the sensor.
    Skyhook {
        /// Sensor velocity signal.
        signal: Signal,
        /// N·s/m.
        c_sky: f64,
    },
    /// Semi-active damper, clipped skyhook: the damper force f = c·v_rel with c in [c_min, c_max],
    /// following c_sky·v_abs when v_abs·v_rel > 0, else c_min. The force on `a` is −f.
    SemiActive {
        /// Sensor velocity signal (v_abs).
        signal: Signal,
        /// N·s/m.
        c_sky: f64,
        /// N·s/m, ≥ 0.
        c_min: f64,
        /// N·s/m, ≥ c_min.
        c_max: f64,
    },
}

/// A first-order actuator lag τ Ḟ + F = u.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lag {
    /// τ (s), > 0.
    pub tau: f64,
    /// The force state's coordinate.
    pub dof: usize,
}

/// An actuator: a force between two points along b's z axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// Name (unique).
    pub name: String,
    /// The body end, pushed along +n by a positive force.
    pub a: BodyPoint,
    /// The other end (a support or another body; its point in its frame is always given).
    pub b: CouplingEnd,
    /// The law.
    pub controller: Controller,
    /// The actuator lag (PID and skyhook only).
    pub lag: Option<Lag>,
    /// |u| ≤ limit (N): the command saturates (PID and skyhook only).
    pub limit: Option<f64>,
}

impl Actuator {
    /// The same actuator under P-only control with gain `kp` (for `seatdyn tune`); `None` for a
    /// semi-active damper or a skyhook.
    pub fn proportional(&self, kp: f64) -> Option<Actuator> {
        let Controller::Pid {
            signal,
            integral_dof,
            ..
        } = self.controller
        else {
            return None;
        };
        Some(Actuator {
            controller: Controller::Pid {
                signal,
                kp,
                ti: None,
                td: 0.0,
                integral_dof,
            },
            limit: None,
            ..self.clone()
        })
    }
}
