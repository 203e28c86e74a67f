//! What connects the tree to the world: input channels, supports, couplings (with series elements and
//! their ends), sensors.

use std::collections::HashSet;

use super::context::*;
use super::tree::*;
use crate::model::error::{name_list, shown, LoadError};
use crate::model::posture::{CouplingSpec, SpringSpec};
use crate::model::*;
use crate::planar::Pose2;

impl Builder<'_> {
    pub(super) fn inputs(&self) -> Result<(Vec<Channel>, Vec<Input>), LoadError> {
        let mut channels = Vec::new();
        let mut inputs = Vec::new();
        for (name, dirs) in &self.f.inputs {
            let key = format!("inputs.{name}");
            if dirs.is_empty() {
                return Err(self
                    .p
                    .err(&key, format!("input channel `{name}` lists no direction"))
                    .hint("e.g. `seat: [z, x]`"));
            }
            let mut seen = HashSet::new();
            let mut directions = Vec::new();
            for d in dirs {
                if !seen.insert(*d) {
                    return Err(self
                        .p
                        .err(&key, format!("channel `{name}` lists `{:?}` twice", d))
                        .hint("list each of `x`, `z`, `pitch` at most once"));
                }
                directions.push(direction(*d));
                inputs.push(Input {
                    channel: channels.len(),
                    direction: direction(*d),
                });
            }
            channels.push(Channel {
                name: name.clone(),
                directions,
            });
        }
        Ok((channels, inputs))
    }

    pub(super) fn supports(&self, channels: &[Channel]) -> Result<Vec<Support>, LoadError> {
        let mut out = Vec::new();
        for (name, s) in &self.f.supports {
            let key = format!("supports.{name}");
            let channel = channels.iter().position(|c| c.name == s.input).ok_or_else(|| {
                self.p
                    .err(&format!("{key}.input"), format!("support `{name}`: input channel `{}` is not declared under `inputs:`", s.input))
                    .hint(format!("channels: {}", name_list(channels.iter().map(|c| c.name.as_str()))))
            })?;
            let [x, z] = self.p.point(&format!("{key}.origin"), s.origin)?;
            let pitch = self
                .p
                .number(&format!("{key}.pitch_deg"), s.pitch_deg, Quantity::Angle)?
                .to_radians();
            out.push(Support {
                name: name.clone(),
                frame: Pose2 { x, z, pitch },
                channel,
            });
        }
        Ok(out)
    }

    pub(super) fn body_point(
        &self,
        key: &str,
        link: &str,
        point: [f64; 3],
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
    ) -> Result<BodyPoint, LoadError> {
        let (frame, pitch) = find(link).ok_or_else(|| {
            self.p
                .err(
                    &format!("{key}.link"),
                    format!("link `{link}` does not exist in the model"),
                )
                .hint(format!(
                    "links: {}",
                    name_list(self.tree.links.iter().map(|l| l.name.as_str()))
                ))
        })?;
        let [x, z] = self.p.point(&format!("{key}.point"), point)?;
        let pose = Pose2 {
            x: frame.point[0],
            z: frame.point[1],
            pitch,
        };
        Ok(BodyPoint {
            body: frame.body,
            point: pose.apply([x, z]),
        })
    }

    pub(super) fn couplings(
        &self,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
        supports: &[Support],
        dofs: &mut Vec<Dof>,
    ) -> Result<Vec<Coupling>, LoadError> {
        let mut out: Vec<Coupling> = Vec::new();
        for (i, c) in self.f.couplings.iter().enumerate() {
            let key = format!("couplings.{i}");
            if out.iter().any(|o| o.name == c.name) {
                return Err(self
                    .p
                    .err(
                        &format!("{key}.name"),
                        format!("duplicate coupling name `{}`", c.name),
                    )
                    .hint("coupling names must be unique (they name outputs and records)"));
            }
            let a = self.body_point(&format!("{key}.a"), &c.a.link, c.a.point, find)?;
            let b = self.coupling_end(&key, c, find, supports)?;
            if let CouplingEnd::Body { body, .. } = b {
                if body == a.body {
                    return Err(self.p.err(
                        &format!("{key}.b"),
                        format!("coupling `{}` joins body `{}` to itself", c.name, c.a.link),
                    )
                    .hint("`b` must be a support or a link of another rigid body (links joined by fixed joints are one body)"));
                }
            }
            if c.normal.is_none() && c.shear.is_none() && c.pitch.is_none() {
                return Err(self
                    .p
                    .err(
                        &key,
                        format!(
                            "coupling `{}` has none of `normal`, `shear` or `pitch`",
                            c.name
                        ),
                    )
                    .hint("add `normal: { stiffness: .., damping: .. }`"));
            }
            let component = |name: &str, spec: &Option<SpringSpec>| {
                spec.as_ref()
                    .map(|s| self.p.component(&format!("{key}.{name}"), s))
                    .transpose()
                    .map(|s| s.unwrap_or(Spring::NONE))
            };
            let (normal, shear, pitch) = (
                component("normal", &c.normal)?,
                component("shear", &c.shear)?,
                component("pitch", &c.pitch)?,
            );
            if c.pitch.as_ref().is_some_and(|s| s.series.is_some()) {
                return Err(self
                    .p
                    .err(
                        &format!("{key}.pitch.series"),
                        format!(
                            "coupling `{}`: `series` is for `normal` and `shear` only",
                            c.name
                        ),
                    )
                    .hint("a series cushion acts on a translation; remove `series` from `pitch`"));
            }
            let series = self.series_nodes(&key, c, [&normal, &shear], out.len(), dofs)?;
            out.push(Coupling {
                name: c.name.clone(),
                a,
                b,
                normal,
                shear,
                pitch,
                series,
                unilateral: c.unilateral,
                b_pitch: self.end_pitch(&key, c)?,
            });
        }
        Ok(out)
    }

    /// The series cushions of a coupling's `normal` and `shear` springs, each a massless node appended
    /// to `dofs` (the coupling is the `coupling`-th).
    fn series_nodes(
        &self,
        key: &str,
        c: &CouplingSpec,
        [normal, shear]: [&Spring; 2],
        coupling: usize,
        dofs: &mut Vec<Dof>,
    ) -> Result<[Option<Series>; 2], LoadError> {
        let mut series = [None, None];
        for (slot, (name, direction, spec, spring)) in [
            ("normal", Direction::Z, &c.normal, normal),
            ("shear", Direction::X, &c.shear, shear),
        ]
        .into_iter()
        .enumerate()
        {
            let Some(s) = spec.as_ref().and_then(|s| s.series.as_ref()) else {
                continue;
            };
            let skey = format!("{key}.{name}.series");
            let (stiffness, damping, slip_force) = self.series(&skey, &c.name, s, spring)?;
            let friction = self.friction(&skey, slot, s)?;
            dofs.push(Dof {
                name: format!("{}.{name}.node", c.name),
                kind: DofKind::Node {
                    coupling,
                    direction,
                },
            });
            series[slot] = Some(Series {
                stiffness,
                damping,
                slip_force,
                friction,
                dof: dofs.len() - 1,
            });
        }
        Ok(series)
    }

    /// Checks a `series:` block against its parent element `primary`: (stiffness, damping, slip force).
    /// `stiffness: 0` is a damper (or, with `slip_force`, a slider) in series: a Maxwell branch that
    /// carries no static load.
    pub(super) fn series(
        &self,
        key: &str,
        coupling: &str,
        s: &crate::model::posture::SeriesSpec,
        primary: &Spring,
    ) -> Result<(f64, f64, Option<f64>), LoadError> {
        let p = self.p;
        if !(s.stiffness.is_finite() && s.stiffness >= 0.0 && s.stiffness <= MAX_SPRING) {
            return Err(p
                .err(
                    &format!("{key}.stiffness"),
                    format!(
                        "`{key}`: stiffness {} must be finite and ≥ 0 (at most {MAX_SPRING:e})",
                        shown(s.stiffness)
                    ),
                )
                .hint("N/m; 0 makes the series element a damper (a Maxwell branch), which then needs `damping`"));
        }
        if s.stiffness == 0.0 && s.damping == 0.0 && s.friction.is_none() {
            return Err(p
                .err(key, format!("`{key}`: neither stiffness nor damping: the element in series passes no force"))
                .hint("give the series element a stiffness, a damping, or both"));
        }
        if let Some(f) = s.slip_force {
            if !(f.is_finite() && f > 0.0 && f <= MAX_SPRING) {
                return Err(p
                    .err(
                        &format!("{key}.slip_force"),
                        format!("`{key}`: slip_force {} must be finite and > 0", shown(f)),
                    )
                    .hint("N: the force at which the series damper slips, f = F·tanh(c·v/F)"));
            }
            if s.damping == 0.0 {
                return Err(p
                    .err(
                        &format!("{key}.slip_force"),
                        format!("`{key}`: a slip law needs `damping` (its slope at zero rate)"),
                    )
                    .hint("give the series block a damping c > 0: f = F·tanh(c·v/F)"));
            }
        }
        if !(s.damping.is_finite() && s.damping >= 0.0 && s.damping <= MAX_SPRING) {
            return Err(p
                .err(
                    &format!("{key}.damping"),
                    format!(
                        "`{key}`: damping {} must be finite and ≥ 0 (at most {MAX_SPRING:e})",
                        shown(s.damping)
                    ),
                )
                .hint("N·s/m"));
        }
        if s.damping == 0.0 && s.friction.is_none() && primary.damping == 0.0 {
            // The massless node's equation is c ḋ + k d = f: with no damping on either side it has no
            // dynamics (the node jumps), and neither the stepper nor the modes can treat it.
            return Err(p
                .err(key, format!("coupling `{coupling}`: neither the element nor its `series` partner has damping, so the massless node between them has no dynamics"))
                .hint("give `damping` to the element or to its `series` block (an undamped pair in series is one spring of stiffness k1·k2/(k1+k2))"));
        }
        Ok((s.stiffness, s.damping, s.slip_force))
    }

    /// A series block's friction law (`friction: μ, slip_velocity: v_s`): along a contact (`shear`) only,
    /// instead of `damping` and `slip_force`, both numbers finite and > 0.
    pub(super) fn friction(
        &self,
        key: &str,
        slot: usize,
        s: &crate::model::posture::SeriesSpec,
    ) -> Result<Option<crate::model::Friction>, LoadError> {
        let p = self.p;
        let hint = "friction along a contact: `series: { stiffness: 0, friction: 0.4, slip_velocity: 0.001 }` \
                    (f = μ·N·tanh(v/v_s), N the coupling's normal force)";
        let (mu, vs) = match (s.friction, s.slip_velocity) {
            (None, None) => return Ok(None),
            (Some(mu), Some(vs)) => (mu, vs),
            (Some(_), None) => {
                return Err(p
                    .err(
                        &format!("{key}.friction"),
                        format!("`{key}`: `friction` needs `slip_velocity`"),
                    )
                    .hint(hint))
            }
            (None, Some(_)) => {
                return Err(p
                    .err(
                        &format!("{key}.slip_velocity"),
                        format!("`{key}`: `slip_velocity` belongs to a `friction` law"),
                    )
                    .hint(hint))
            }
        };
        let bad = |field: &str, v: f64| {
            p.err(
                &format!("{key}.{field}"),
                format!("`{key}`: {field} {} must be finite and > 0", shown(v)),
            )
            .hint(hint)
        };
        if slot != 1 {
            return Err(p
                .err(
                    &format!("{key}.friction"),
                    format!("`{key}`: friction acts along a contact, on `shear` only"),
                )
                .hint(hint));
        }
        if s.damping != 0.0 || s.slip_force.is_some() {
            return Err(p
                .err(
                    &format!("{key}.friction"),
                    format!("`{key}`: a friction law replaces `damping` and `slip_force`"),
                )
                .hint(hint));
        }
        if !(mu.is_finite() && mu > 0.0 && mu <= 10.0) {
            return Err(bad("friction", mu));
        }
        if !(vs.is_finite() && vs > 0.0) {
            return Err(bad("slip_velocity", vs));
        }
        Ok(Some(crate::model::Friction {
            coefficient: mu,
            slip_velocity: vs,
        }))
    }

    /// `b.pitch_deg` in radians: only on a link (a support's frame has its own pitch).
    pub(super) fn end_pitch(&self, key: &str, c: &CouplingSpec) -> Result<f64, LoadError> {
        let Some(deg) = c.b.pitch_deg else {
            return Ok(0.0);
        };
        let pkey = format!("{key}.b.pitch_deg");
        if c.b.link.is_none() {
            return Err(self
                .p
                .err(
                    &pkey,
                    format!(
                        "coupling `{}`: `pitch_deg` is for a `b: {{ link: .. }}` end",
                        c.name
                    ),
                )
                .hint("a support's inclination is its own `pitch_deg` under `supports:`"));
        }
        Ok(self.p.number(&pkey, deg, Quantity::Angle)?.to_radians())
    }

    pub(super) fn coupling_end(
        &self,
        key: &str,
        c: &CouplingSpec,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
        supports: &[Support],
    ) -> Result<CouplingEnd, LoadError> {
        let label = format!("coupling `{}`", c.name);
        self.end(&format!("{key}.b"), &label, &c.b, find, supports)
    }

    /// A `b` end at `bkey` of the element `name` (`coupling `x``, `actuator `y``).
    pub(super) fn end(
        &self,
        bkey: &str,
        name: &str,
        target: &crate::model::posture::TargetSpec,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
        supports: &[Support],
    ) -> Result<CouplingEnd, LoadError> {
        let c = CouplingView { name, b: target };
        match (&c.b.support, &c.b.link) {
            (Some(s), None) => {
                let support = supports.iter().position(|x| &x.name == s).ok_or_else(|| {
                    self.p
                        .err(
                            &format!("{bkey}.support"),
                            format!("support `{s}` does not exist"),
                        )
                        .hint(format!(
                            "supports: {}",
                            name_list(supports.iter().map(|x| x.name.as_str()))
                        ))
                })?;
                let point =
                    c.b.point
                        .map(|p| self.p.point(&format!("{bkey}.point"), p))
                        .transpose()?;
                Ok(CouplingEnd::Support { support, point })
            }
            (None, Some(l)) => {
                let bp = self.body_point(bkey, l, c.b.point.unwrap_or([0.0; 3]), find)?;
                Ok(CouplingEnd::Body {
                    body: bp.body,
                    point: c.b.point.map(|_| bp.point),
                })
            }
            _ => Err(self
                .p
                .err(
                    bkey,
                    format!("{}: `b` needs exactly one of `support` or `link`", c.name),
                )
                .hint(
                    "e.g. `b: { support: seat_pan }` or `b: { link: thorax, point: [0, 0, 0.1] }`",
                )),
        }
    }

    pub(super) fn sensors(
        &self,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
    ) -> Result<Vec<Sensor>, LoadError> {
        self.f
            .sensors
            .iter()
            .map(|(name, s)| {
                Ok(Sensor {
                    name: name.clone(),
                    at: self.body_point(&format!("sensors.{name}"), &s.link, s.point, find)?,
                })
            })
            .collect()
    }

    pub(super) fn check_channels_used(
        &self,
        channels: &[Channel],
        supports: &[Support],
    ) -> Result<(), LoadError> {
        for (i, c) in channels.iter().enumerate() {
            if !supports.iter().any(|s| s.channel == i) {
                return Err(self
                    .p
                    .err(
                        &format!("inputs.{}", c.name),
                        format!("input channel `{}` moves no support", c.name),
                    )
                    .hint("name it as `input:` of a support, or remove it"));
            }
        }
        Ok(())
    }
}

/// A coupling's or actuator's name and `b` end, as [`Builder::end`] reads them.
pub(super) struct CouplingView<'a> {
    pub(super) name: &'a str,
    pub(super) b: &'a crate::model::posture::TargetSpec,
}
