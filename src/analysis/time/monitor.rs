//! Watching a time run for what its equations allow but a seated body cannot do: a joint beyond its URDF
//! limit (the mechanics has no joint stops), and the body leaving every support (it flies above the seat).
//! A [`Monitor`] is fed the output samples as they are made (what `integrator::simulate_streaming` hands
//! its sink) and keeps a few numbers per joint, whatever the length of the run. It sees the output
//! samples only: an excursion shorter than the output interval can pass unseen.

use std::path::PathBuf;

use crate::analysis::time::trajectory::Sample;
use crate::mechanics::System;
use crate::model::limits::coordinate;
use crate::model::{CouplingEnd, JointLimit, Model, OutsideLimit};

/// What a prepared posture deserves to be warned of before any analysis (the CLI prints each as
/// `warning: <file>: ...`, the Python bindings issue them as warnings): springs deflected beyond what a body
/// can (a far too soft spring carrying weight under `preload: hold`) and joints outside their limits.
pub fn rest_warnings(sys: &System) -> Vec<String> {
    let mut out: Vec<String> = sys
        .implausible_deflections()
        .into_iter()
        .map(|(spring, d, unit)| {
            format!("spring `{spring}` is deflected {d:.3e} {unit} at the equilibrium, beyond any body (its stiffness is far too low for the load it carries)")
        })
        .collect();
    out.extend(
        limits_at_rest(sys)
            .into_iter()
            .map(|(pose, outside)| format!("{pose}, {outside}")),
    );
    out
}

/// The joints that the posture, or the static equilibrium it settles to (`preload: free`), puts outside
/// their URDF limit, each with where: `in the posture`, `at the static equilibrium`.
pub fn limits_at_rest(sys: &System) -> Vec<(&'static str, OutsideLimit)> {
    let m = &sys.model;
    let mut found: Vec<(&'static str, OutsideLimit)> = m
        .outside_limits(&m.posture)
        .into_iter()
        .map(|o| ("in the posture", o))
        .collect();
    for o in m.outside_limits(&sys.equilibrium) {
        if found.iter().all(|(_, p)| p.dof != o.dof) {
            found.push(("at the static equilibrium", o));
        }
    }
    found
}

/// A joint that left its URDF limit during a run: when first, and how far out it went.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitCrossing {
    /// The joint.
    pub joint: String,
    /// Its limit.
    pub limit: JointLimit,
    /// Whether its coordinate is an angle (rad) rather than a length (m).
    pub angle: bool,
    /// The URDF that sets the limit.
    pub urdf: PathBuf,
    /// The first sample outside the limit: (time s, value).
    pub first: (f64, f64),
    /// The sample furthest outside it: (time s, value).
    pub furthest: (f64, f64),
}

impl std::fmt::Display for LimitCrossing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let value = |v: f64| coordinate(v, self.angle);
        write!(
            f,
            "at t = {:.4} s joint `{}` left its URDF limit {} at {}; furthest out {} at t = {:.4} s (the model has no joint stops: beyond the limit the pose is one the body cannot take)",
            self.first.0,
            self.joint,
            self.limit.describe(self.angle, &self.urdf),
            value(self.first.1),
            value(self.furthest.1),
            self.furthest.0,
        )
    }
}

/// The intervals in which the body touched no support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flights {
    /// When the first began (s).
    pub first: f64,
    /// How many there were.
    pub count: usize,
    /// Their total duration (s), between the first sample without contact and the first with it again
    /// (or the end of the run).
    pub total_s: f64,
    /// The longest of them (s).
    pub longest_s: f64,
}

impl std::fmt::Display for Flights {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let times = if self.count == 1 {
            "once".to_string()
        } else {
            format!("{} times", self.count)
        };
        write!(
            f,
            "at t = {:.4} s the body lost contact with every support (it left the seat: the excitation exceeds what gravity holds down); {times}, {:.4} s in all, the longest {:.4} s",
            self.first, self.total_s, self.longest_s
        )
    }
}

/// What a run did that it should not have.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Findings {
    /// The joints that left their limit, in model order.
    pub limits: Vec<LimitCrossing>,
    /// When the body flew free, if it did.
    pub flights: Option<Flights>,
}

impl Findings {
    /// One line per finding, for warnings.
    pub fn messages(&self) -> Vec<String> {
        let limits = self.limits.iter().map(ToString::to_string);
        limits.chain(self.flights.map(|f| f.to_string())).collect()
    }
}

/// One joint limit watched: whether the joint was within it at the last sample, and its crossing.
#[derive(Debug, Clone)]
struct Watch {
    dof: usize,
    limit: JointLimit,
    inside: Option<bool>,
    crossing: Option<LimitCrossing>,
}

/// Watches the samples of one run (see the module comment).
#[derive(Debug, Clone)]
pub struct Monitor {
    watches: Vec<Watch>,
    /// The joints' names and whether each coordinate is an angle (model order), and the URDF.
    dofs: Vec<(String, bool)>,
    urdf: PathBuf,
    /// The couplings to a support; empty when the body cannot leave them (none, or one that holds on).
    contacts: Vec<usize>,
    /// When the current flight began, the flights that ended, and the last sample's time.
    flying_since: Option<f64>,
    flights: Option<Flights>,
    last_t: f64,
}

impl Monitor {
    /// A monitor for runs of `model`.
    pub fn new(model: &Model) -> Monitor {
        let watches = model
            .joint_limits
            .iter()
            .enumerate()
            .filter_map(|(dof, limit)| {
                limit.map(|limit| Watch {
                    dof,
                    limit,
                    inside: None,
                    crossing: None,
                })
            })
            .collect();
        let to_support: Vec<usize> = model
            .couplings
            .iter()
            .enumerate()
            .filter(|(_, c)| matches!(c.b, CouplingEnd::Support { .. }))
            .map(|(i, _)| i)
            .collect();
        // A coupling to a support that cannot lift off holds the body: it never leaves.
        let holds = to_support.iter().any(|&i| !model.couplings[i].unilateral);
        Monitor {
            watches,
            dofs: model
                .dofs
                .iter()
                .map(|d| (d.name.clone(), d.is_angle()))
                .collect(),
            urdf: model.urdf_file.clone(),
            contacts: if holds { Vec::new() } else { to_support },
            flying_since: None,
            flights: None,
            last_t: 0.0,
        }
    }

    /// Takes the next sample (in increasing time).
    pub fn observe(&mut self, s: &Sample) {
        for w in &mut self.watches {
            let q = s.q[w.dof];
            let inside = w.limit.contains(q);
            match &mut w.crossing {
                Some(c) if distance(&w.limit, q) > distance(&w.limit, c.furthest.1) => {
                    c.furthest = (s.t, q);
                }
                // A joint outside its limit from the start was warned of with its posture; it is
                // reported here once it has been inside and leaves.
                None if !inside && w.inside == Some(true) => {
                    let (joint, angle) = self.dofs[w.dof].clone();
                    w.crossing = Some(LimitCrossing {
                        joint,
                        limit: w.limit,
                        angle,
                        urdf: self.urdf.clone(),
                        first: (s.t, q),
                        furthest: (s.t, q),
                    });
                }
                _ => {}
            }
            w.inside = Some(inside);
        }
        // Pressing is a negative normal force; a lifted contact carries none.
        let flying = !self.contacts.is_empty()
            && self
                .contacts
                .iter()
                .all(|&i| s.coupling_forces[i][0] >= 0.0);
        match (flying, self.flying_since) {
            (true, None) => self.flying_since = Some(s.t),
            (false, Some(start)) => {
                add_flight(&mut self.flights, start, s.t);
                self.flying_since = None;
            }
            _ => {}
        }
        self.last_t = s.t;
    }

    /// What the run did up to the last sample (a flight still going ends there).
    pub fn findings(&self) -> Findings {
        let mut flights = self.flights;
        if let Some(start) = self.flying_since {
            add_flight(&mut flights, start, self.last_t);
        }
        Findings {
            limits: self
                .watches
                .iter()
                .filter_map(|w| w.crossing.clone())
                .collect(),
            flights,
        }
    }
}

/// Adds the flight from `start` to `end` (s).
fn add_flight(flights: &mut Option<Flights>, start: f64, end: f64) {
    let f = flights.get_or_insert(Flights {
        first: start,
        count: 0,
        total_s: 0.0,
        longest_s: 0.0,
    });
    f.count += 1;
    f.total_s += end - start;
    f.longest_s = f.longest_s.max(end - start);
}

/// How far `q` is outside `limit` (0 inside).
fn distance(limit: &JointLimit, q: f64) -> f64 {
    (limit.lower - q).max(q - limit.upper).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Joint crossings once per joint with the furthest excursion; flights counted, a last one ended by
    /// the end of the run.
    #[test]
    fn crossings_and_flights_are_summarised() {
        let model = Model::load("postures/example-upright.yaml").unwrap();
        let lumbar = model.dofs.iter().position(|d| d.name == "lumbar").unwrap();
        let mut monitor = Monitor::new(&model);
        let pressing = vec![[-100.0, 0.0]; model.couplings.len()];
        let lifted = vec![[0.0, 0.0]; model.couplings.len()];
        // (t, lumbar angle, whether the body is off every support)
        let run = [
            (0.0, 0.0, false),
            (0.1, 1.6, true),
            (0.2, 1.0, true),
            (0.3, 1.9, false),
            (0.4, 0.0, false),
            (0.5, -1.7, true),
            (0.6, 0.0, true),
        ];
        for (t, angle, flying) in run {
            let mut q = model.posture.clone();
            q[lumbar] = angle;
            let coupling_forces = if flying { &lifted } else { &pressing }.clone();
            monitor.observe(&Sample {
                t,
                q,
                coupling_forces,
                ..Default::default()
            });
        }
        let found = monitor.findings();
        assert_eq!(found.limits.len(), 1);
        let c = &found.limits[0];
        assert_eq!(
            (c.joint.as_str(), c.first, c.furthest),
            ("lumbar", (0.1, 1.6), (0.3, 1.9))
        );
        let f = found.flights.unwrap();
        assert_eq!((f.first, f.count), (0.1, 2));
        assert!(
            (f.total_s - 0.3).abs() < 1e-12 && (f.longest_s - 0.2).abs() < 1e-12,
            "{f:?}"
        );
        assert_eq!(found.messages().len(), 2);
    }
}
