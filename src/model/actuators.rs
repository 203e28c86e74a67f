//! Checking an `actuators:` list against the model: every error points at its line.

use crate::model::actuator::{Actuator, Controller, Lag, Measure, Signal};
use crate::model::error::name_list;
use crate::model::kinematics::{forward, Coordinates};
use crate::model::posture::{ActuatorSpec, ControllerKind, MeasureSpec};
use crate::model::posture::{DirectionSpec, PointSpec, TargetSpec};
use crate::model::{BodyPoint, CouplingEnd, Direction, Dof, DofKind, LoadError, Model, Sensor};

/// What the posture loader lends the actuator checks: located errors and resolved points.
pub trait Context {
    /// An error at the line of the dotted `key`.
    fn err(&self, key: &str, msg: String) -> LoadError;
    /// A link point.
    fn body_point(&self, key: &str, spec: &PointSpec) -> Result<BodyPoint, LoadError>;
    /// A coupling-like `b` end (`name` is the actuator's, for messages).
    fn end(&self, key: &str, name: &str, target: &TargetSpec) -> Result<CouplingEnd, LoadError>;
}

/// The model's actuators; their controller states are appended to `dofs`.
pub fn actuators(
    ctx: &dyn Context,
    specs: &[ActuatorSpec],
    sensors: &[Sensor],
    dofs: &mut Vec<Dof>,
) -> Result<Vec<Actuator>, LoadError> {
    let mut out: Vec<Actuator> = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let key = format!("actuators.{i}");
        if out.iter().any(|o| o.name == spec.name) {
            return Err(ctx
                .err(
                    &format!("{key}.name"),
                    format!("duplicate actuator name `{}`", spec.name),
                )
                .hint("actuator names must be unique (`seatdyn tune --actuator` names one)"));
        }
        let actuator = one(ctx, &key, spec, sensors, dofs, out.len())?;
        out.push(actuator);
    }
    Ok(out)
}

fn one(
    ctx: &dyn Context,
    key: &str,
    spec: &ActuatorSpec,
    sensors: &[Sensor],
    dofs: &mut Vec<Dof>,
    index: usize,
) -> Result<Actuator, LoadError> {
    let check = Check {
        ctx,
        key,
        ckey: format!("{key}.controller"),
        spec,
    };
    let (a, b) = check.ends()?;
    let (sensor, direction, measure) = check.signal(sensors)?;
    let signal = |measure| Signal {
        sensor,
        direction,
        measure,
        reference: 0.0,
    };
    let controller = match spec.controller.kind {
        ControllerKind::Pid => check.pid(signal(measure), dofs, index)?,
        ControllerKind::Skyhook | ControllerKind::SemiActive => {
            check.damper(signal(Measure::Velocity))?
        }
    };
    let (lag, limit) = check.lag_and_limit(&controller, dofs, index)?;
    Ok(Actuator {
        name: spec.name.clone(),
        a,
        b,
        controller,
        lag,
        limit,
    })
}

/// One actuator's checks: its keys (`actuators.N`, `actuators.N.controller`) locate the errors.
struct Check<'a> {
    ctx: &'a dyn Context,
    key: &'a str,
    ckey: String,
    spec: &'a ActuatorSpec,
}

impl Check<'_> {
    /// The `a` point and the `b` end (a body end without a point acts at the link's origin).
    fn ends(&self) -> Result<(BodyPoint, CouplingEnd), LoadError> {
        let (ctx, key, spec) = (self.ctx, self.key, self.spec);
        let a = ctx.body_point(&format!("{key}.a"), &spec.a)?;
        let b = match ctx.end(&format!("{key}.b"), &spec.name, &spec.b)? {
            CouplingEnd::Support { support, point } => CouplingEnd::Support {
                support,
                point: Some(point.unwrap_or([0.0; 2])),
            },
            CouplingEnd::Body {
                point: Some(p),
                body,
            } => CouplingEnd::Body {
                body,
                point: Some(p),
            },
            CouplingEnd::Body { point: None, .. } => {
                let link = spec.b.link.clone().unwrap_or_default();
                let bp = ctx.body_point(
                    &format!("{key}.b"),
                    &PointSpec {
                        link,
                        point: [0.0; 3],
                    },
                )?;
                CouplingEnd::Body {
                    body: bp.body,
                    point: Some(bp.point),
                }
            }
        };
        if let CouplingEnd::Body { body, .. } = b {
            if body == a.body {
                return Err(ctx
                    .err(
                        &format!("{key}.b"),
                        format!("actuator `{}` acts between a body and itself", spec.name),
                    )
                    .hint("`b` must be a support or a link of another rigid body"));
            }
        }
        Ok((a, b))
    }

    /// The controller's sensor, direction (x or z) and measure.
    fn signal(&self, sensors: &[Sensor]) -> Result<(usize, Direction, Measure), LoadError> {
        let (ctx, ckey, c) = (self.ctx, &self.ckey, &self.spec.controller);
        let sensor = sensors
            .iter()
            .position(|s| s.name == c.sensor)
            .ok_or_else(|| {
                ctx.err(
                    &format!("{ckey}.sensor"),
                    format!("sensor `{}` does not exist", c.sensor),
                )
                .hint(format!(
                    "sensors: {}",
                    name_list(sensors.iter().map(|s| s.name.as_str()))
                ))
            })?;
        let direction = match c.direction {
            DirectionSpec::X => Direction::X,
            DirectionSpec::Z => Direction::Z,
            DirectionSpec::Pitch => {
                return Err(ctx
                    .err(
                        &format!("{ckey}.direction"),
                        format!(
                            "actuator `{}`: a controller measures `x` or `z`, not `pitch`",
                            self.spec.name
                        ),
                    )
                    .hint("a sensor's translation along the seat frame's x or z axis"))
            }
        };
        let measure = match c.measure {
            None | Some(MeasureSpec::Velocity) => Measure::Velocity,
            Some(MeasureSpec::Displacement) => Measure::Displacement,
            Some(MeasureSpec::Acceleration) => Measure::Acceleration,
        };
        Ok((sensor, direction, measure))
    }

    /// A controller number that must be finite and > 0 (≥ 0 with `allow_zero`); `what` explains it.
    fn positive(
        &self,
        k: &str,
        v: Option<f64>,
        what: &str,
        allow_zero: bool,
    ) -> Result<f64, LoadError> {
        let (ctx, ckey, name) = (self.ctx, &self.ckey, &self.spec.name);
        let full = format!("{ckey}.{k}");
        let v = v.ok_or_else(|| {
            ctx.err(ckey, format!("actuator `{name}`: `{k}` is missing"))
                .hint(format!("{what}; e.g. `{k}: 1000`"))
        })?;
        if !v.is_finite() || v < 0.0 || (!allow_zero && v == 0.0) || v > 1e12 {
            let bound = if allow_zero { "≥ 0" } else { "> 0" };
            return Err(ctx
                .err(
                    &full,
                    format!("actuator `{name}`: `{k}` is {v}, it must be a finite number {bound}"),
                )
                .hint(what.to_string()));
        }
        Ok(v)
    }

    /// Refuses a controller key given to a kind that does not take it.
    fn unused(&self, k: &str, present: bool, kind: &str) -> Result<(), LoadError> {
        if present {
            return Err(self
                .ctx
                .err(
                    &format!("{}.{k}", self.ckey),
                    format!(
                        "actuator `{}`: `{k}` does not apply to a `{kind}` controller",
                        self.spec.name
                    ),
                )
                .hint(
                    "pid: kp, ti, td, measure; skyhook: c_sky; semi-active: c_sky, c_min, c_max",
                ));
        }
        Ok(())
    }

    /// A PID controller; displacement feedback with integral action gets an integral state.
    fn pid(
        &self,
        signal: Signal,
        dofs: &mut Vec<Dof>,
        index: usize,
    ) -> Result<Controller, LoadError> {
        let c = &self.spec.controller;
        self.unused("c_sky", c.c_sky.is_some(), "pid")?;
        self.unused("c_min", c.c_min.is_some(), "pid")?;
        self.unused("c_max", c.c_max.is_some(), "pid")?;
        let kp = self.positive(
            "kp",
            c.kp,
            "the proportional gain K_P (N per m, m/s or m/s² of the signal)",
            true,
        )?;
        let ti =
            c.ti.map(|t| {
                self.positive(
                    "ti",
                    Some(t),
                    "the integral time T_i (s); omit it for no integral action",
                    false,
                )
            })
            .transpose()?;
        let td = self.positive(
            "td",
            Some(c.td.unwrap_or(0.0)),
            "the derivative time T_d (s)",
            true,
        )?;
        if signal.measure == Measure::Acceleration && td > 0.0 {
            return Err(self.ctx
                .err(&format!("{}.td", self.ckey), format!("actuator `{}`: derivative action on an acceleration needs the jerk, which the model does not have", self.spec.name))
                .hint("use `td: 0` with `measure: acceleration`, or measure the velocity (its derivative is the acceleration)"));
        }
        let integral_dof = match (signal.measure, ti) {
            (Measure::Displacement, Some(_)) => {
                dofs.push(Dof {
                    name: format!("{}.integral", self.spec.name),
                    kind: DofKind::Control { actuator: index },
                });
                Some(dofs.len() - 1)
            }
            _ => None,
        };
        Ok(Controller::Pid {
            signal,
            kp,
            ti,
            td,
            integral_dof,
        })
    }

    /// An ideal skyhook or a semi-active (clipped skyhook) damper, on the sensor's velocity.
    fn damper(&self, signal: Signal) -> Result<Controller, LoadError> {
        let c = &self.spec.controller;
        let skyhook = c.kind == ControllerKind::Skyhook;
        let kind = if skyhook { "skyhook" } else { "semi-active" };
        for (k, present) in [
            ("kp", c.kp.is_some()),
            ("ti", c.ti.is_some()),
            ("td", c.td.is_some()),
            ("measure", c.measure.is_some()),
        ] {
            self.unused(k, present, kind)?;
        }
        let c_sky = self.positive(
            "c_sky",
            c.c_sky,
            "the skyhook damping coefficient (N·s/m)",
            true,
        )?;
        if skyhook {
            self.unused("c_min", c.c_min.is_some(), kind)?;
            self.unused("c_max", c.c_max.is_some(), kind)?;
            return Ok(Controller::Skyhook { signal, c_sky });
        }
        let c_min = self.positive(
            "c_min",
            c.c_min,
            "the damper's softest setting (N·s/m)",
            true,
        )?;
        let c_max = self.positive(
            "c_max",
            c.c_max,
            "the damper's hardest setting (N·s/m)",
            true,
        )?;
        if c_max < c_min {
            return Err(self
                .ctx
                .err(
                    &format!("{}.c_max", self.ckey),
                    format!(
                        "actuator `{}`: c_max = {c_max} is below c_min = {c_min}",
                        self.spec.name
                    ),
                )
                .hint("the damper's coefficient lies in [c_min, c_max]"));
        }
        Ok(Controller::SemiActive {
            signal,
            c_sky,
            c_min,
            c_max,
        })
    }

    /// The actuator lag (a force state) and the force limit; a semi-active damper has neither.
    fn lag_and_limit(
        &self,
        controller: &Controller,
        dofs: &mut Vec<Dof>,
        index: usize,
    ) -> Result<(Option<Lag>, Option<f64>), LoadError> {
        let (ctx, key, spec) = (self.ctx, self.key, self.spec);
        if matches!(controller, Controller::SemiActive { .. }) {
            for (k, present) in [("tau", spec.tau.is_some()), ("limit", spec.limit.is_some())] {
                if present {
                    return Err(ctx
                        .err(&format!("{key}.{k}"), format!("actuator `{}`: a semi-active damper has no `{k}`", spec.name))
                        .hint("its force is bounded by c_min·v and c_max·v; `tau` and `limit` are for pid and skyhook"));
                }
            }
        }
        let scalar = |k: &str, v: Option<f64>, what: &str| -> Result<Option<f64>, LoadError> {
            match v {
                None => Ok(None),
                Some(v) if v.is_finite() && v > 0.0 && v < 1e12 => Ok(Some(v)),
                Some(v) => Err(ctx
                    .err(
                        &format!("{key}.{k}"),
                        format!(
                            "actuator `{}`: `{k}` is {v}, it must be a finite number > 0",
                            spec.name
                        ),
                    )
                    .hint(what.to_string())),
            }
        };
        let tau = scalar(
            "tau",
            spec.tau,
            "the actuator lag τ (s) of τ·Ḟ + F = u; omit it for an ideal actuator",
        )?;
        let limit = scalar(
            "limit",
            spec.limit,
            "the force limit (N): |F| ≤ limit; omit it for none",
        )?;
        let lag = tau.map(|tau| {
            dofs.push(Dof {
                name: format!("{}.force", spec.name),
                kind: DofKind::Control { actuator: index },
            });
            Lag {
                tau,
                dof: dofs.len() - 1,
            }
        });
        Ok((lag, limit))
    }
}

/// Sets every signal's reference to its sensor's position in the posture (the controllers are silent
/// there, so `preload: hold` keeps the posture as the equilibrium).
pub fn place_references(model: &mut Model) {
    let z = vec![0.0; model.ndof()];
    let mut frames = Vec::new();
    forward(
        model,
        Coordinates {
            q: &model.posture,
            qd: &z,
            qdd: &z,
        },
        &mut frames,
    );
    let sensors = model.sensors.clone();
    for act in &mut model.actuators {
        let signal = match &mut act.controller {
            Controller::Pid { signal, .. }
            | Controller::Skyhook { signal, .. }
            | Controller::SemiActive { signal, .. } => signal,
        };
        let at = sensors[signal.sensor].at;
        let (p, _, _) = frames[at.body].point(at.point);
        signal.reference = match signal.direction {
            Direction::X => p.x,
            _ => p.y,
        };
    }
}
