//! Assemblies: an occupant posture mounted on a vehicle posture, loaded as one [`Model`].
//!
//! The assembly file names the two postures and where the occupant's seat frame sits on a vehicle link
//! (`mount:`); each part is loaded and checked by itself (its errors keep its own file and line), then
//! the two models are merged: bodies, coordinates, springs and sensors side by side (several roots), the
//! occupant's supports turned into frames fixed on vehicle links, so the couplings that sat on them
//! (seat pan, backrest, floor) now push on the vehicle, and the occupant's input channels are gone:
//! the vehicle's road inputs drive everything. An optional seat suspension puts a seat body on a
//! vertical slide (a prismatic joint with a spring and damper) between the vehicle link and the
//! occupant. docs/ride.md, "Assemblies".

use std::path::Path;

use indexmap::IndexMap;
use serde::Deserialize;

use super::build::{key_error, yaml_error};
use super::error::{name_list, LoadError};
use super::posture::{SpringSpec, SCHEMA_VERSION};
use super::yaml_index::YamlIndex;
use super::*;
use crate::model::kinematics::{forward, Coordinates, FrameMotion};

/// An assembly file (schema 1).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssemblyFile {
    /// Schema version (must be 1).
    pub schema: u32,
    /// Name (used in reports).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The vehicle posture, relative to this file.
    pub vehicle: String,
    /// The occupant posture, relative to this file.
    pub occupant: String,
    /// Where the occupant's seat frame goes.
    pub mount: MountSpec,
    /// A seat on a spring and damper between the mount link and the occupant.
    pub seat_suspension: Option<SuspensionSpec>,
    /// Points on the vehicle whose motion is reported (`seat_pan` and `floor` give SEAT).
    #[serde(default)]
    pub sensors: IndexMap<String, SensorSpec>,
}

/// `mount:`: the occupant's seat frame on a vehicle link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MountSpec {
    /// The vehicle link.
    pub link: String,
    /// The seat frame's origin on the link, m (y ignored).
    #[serde(default)]
    pub point: [f64; 3],
    /// The seat frame's pitch on the link, degrees.
    #[serde(default)]
    pub pitch_deg: f64,
    /// Occupant supports carried by another vehicle link (the floor on the body under a suspended seat).
    #[serde(default)]
    pub supports: IndexMap<String, CarrierSpec>,
}

/// An occupant support carried by a vehicle link.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarrierSpec {
    /// The vehicle link.
    pub link: String,
    /// The support frame's origin on that link, m; where the posture puts it when omitted.
    pub point: Option<[f64; 3]>,
}

/// `seat_suspension:`: a seat body on a vertical slide of the mount frame.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// The seat body's link name (default `seat`).
    #[serde(default = "seat_name")]
    pub name: String,
    /// Its mass, kg.
    pub mass: f64,
    /// The spring and damper along the slide.
    pub spring: SpringSpec,
}

fn seat_name() -> String {
    "seat".into()
}

/// An assembly sensor: at an occupant support's origin (on the link that carries it) or a link point.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// An occupant support.
    pub support: Option<String>,
    /// A vehicle link (or the seat suspension's).
    pub link: Option<String>,
    /// The point on the link, m.
    #[serde(default)]
    pub point: [f64; 3],
}

/// True when `text` is an assembly (it has a top-level `vehicle:` key, which no posture has).
pub fn is_assembly(text: &str) -> bool {
    serde_yaml::from_str::<serde_yaml::Value>(text)
        .ok()
        .and_then(|v| v.get("vehicle").map(|_| ()))
        .is_some()
}

/// The assembly file being read: its errors carry its line.
struct Source<'a> {
    path: &'a Path,
    text: &'a str,
    index: YamlIndex,
}

impl Source<'_> {
    fn err(&self, key: &str, msg: impl Into<String>) -> LoadError {
        key_error(self.path, self.text, &self.index, key, msg)
    }

    fn finite(&self, key: &str, v: f64, max: f64) -> Result<f64, LoadError> {
        if v.is_finite() && v.abs() <= max {
            Ok(v)
        } else {
            Err(self
                .err(
                    key,
                    format!("`{key}` is {v}: a finite number up to {max:e}"),
                )
                .hint("metres, degrees, kg, N/m, N·s/m"))
        }
    }

    fn point(&self, key: &str, p: [f64; 3]) -> Result<[f64; 2], LoadError> {
        for v in p {
            self.finite(key, v, 1e3)?;
        }
        Ok([p[0], p[2]])
    }
}

/// Loads the assembly at `path` whose text is `text`.
pub fn load(path: &Path, text: &str) -> Result<Model, LoadError> {
    let src = Source {
        path,
        text,
        index: YamlIndex::new(text),
    };
    let file: AssemblyFile = serde_yaml::from_str(text).map_err(|e| yaml_error(path, text, &e))?;
    if file.schema != SCHEMA_VERSION {
        return Err(src
            .err("schema", format!("schema {} is not supported", file.schema))
            .hint(format!("this build reads `schema: {SCHEMA_VERSION}`")));
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let part = |key: &str, rel: &str| -> Result<Model, LoadError> {
        let p = dir.join(rel);
        if !p.is_file() {
            return Err(src
                .err(key, format!("`{key}: {rel}`: no such file {}", p.display()))
                .hint("the path is relative to the assembly file"));
        }
        let text = read_input(&p, "posture")?;
        if is_assembly(&text) {
            return Err(src
                .err(key, format!("`{key}: {rel}` is itself an assembly"))
                .hint("name a vehicle or an occupant posture"));
        }
        Model::load(&p)
    };
    let vehicle = part("vehicle", &file.vehicle)?;
    let occupant = part("occupant", &file.occupant)?;
    Merge::new(&src, &file, vehicle, occupant)?.model()
}

/// Where each part's coordinates go in the merged order: roots, joints (the seat slide between the
/// vehicle's and the occupant's), nodes.
struct DofOrder {
    vehicle: Vec<usize>,
    occupant: Vec<usize>,
    slide: Option<usize>,
    len: usize,
}

fn group(d: &Dof) -> usize {
    match d.kind {
        DofKind::RootX | DofKind::RootZ | DofKind::RootPitch => 0,
        DofKind::Revolute { .. } | DofKind::Prismatic { .. } => 1,
        DofKind::Node { .. } | DofKind::Control { .. } => 2,
    }
}

impl DofOrder {
    fn new(vehicle: &Model, occupant: &Model, slide: bool) -> DofOrder {
        let mut order = DofOrder {
            vehicle: vec![0; vehicle.ndof()],
            occupant: vec![0; occupant.ndof()],
            slide: None,
            len: 0,
        };
        let mut next = 0;
        for g in 0..3 {
            for (i, d) in vehicle.dofs.iter().enumerate() {
                if group(d) == g {
                    order.vehicle[i] = next;
                    next += 1;
                }
            }
            if g == 1 && slide {
                order.slide = Some(next);
                next += 1;
            }
            for (i, d) in occupant.dofs.iter().enumerate() {
                if group(d) == g {
                    order.occupant[i] = next;
                    next += 1;
                }
            }
        }
        order.len = next;
        order
    }
}

/// Body, coordinate, coupling and table offsets of one part in the merged model.
/// Coordinates by slot (`None` until filled), their posture values and joint limits.
type MergedDofs = (Vec<Option<Dof>>, Vec<f64>, Vec<Option<JointLimit>>);

#[derive(Clone, Copy)]

struct Shift<'a> {
    body: usize,
    coupling: usize,
    table: usize,
    dofs: &'a [usize],
}

impl Shift<'_> {
    fn dof_kind(&self, k: DofKind) -> DofKind {
        match k {
            DofKind::Revolute { body, sign } => DofKind::Revolute {
                body: body + self.body,
                sign,
            },
            DofKind::Prismatic { body, axis } => DofKind::Prismatic {
                body: body + self.body,
                axis,
            },
            DofKind::Node {
                coupling,
                direction,
            } => DofKind::Node {
                coupling: coupling + self.coupling,
                direction,
            },
            other => other,
        }
    }

    fn attachment(&self, a: Attachment) -> Attachment {
        match a {
            Attachment::Root(r) => Attachment::Root(r.map(|c| match c {
                RootCoordinate::Free(i) => RootCoordinate::Free(self.dofs[i]),
                fixed => fixed,
            })),
            Attachment::Joint {
                parent,
                origin,
                dof,
            } => Attachment::Joint {
                parent: parent + self.body,
                origin,
                dof: self.dofs[dof],
            },
        }
    }

    fn spring(&self, s: Spring) -> Spring {
        Spring {
            table: s.table.map(|t| t + self.table),
            ..s
        }
    }

    fn point(&self, p: BodyPoint) -> BodyPoint {
        BodyPoint {
            body: p.body + self.body,
            ..p
        }
    }

    fn coupling(&self, c: &Coupling) -> Coupling {
        Coupling {
            a: self.point(c.a),
            b: match c.b {
                CouplingEnd::Body { body, point } => CouplingEnd::Body {
                    body: body + self.body,
                    point,
                },
                end => end,
            },
            normal: self.spring(c.normal),
            shear: self.spring(c.shear),
            pitch: self.spring(c.pitch),
            series: c.series.map(|s| {
                s.map(|s| Series {
                    dof: self.dofs[s.dof],
                    ..s
                })
            }),
            ..c.clone()
        }
    }
}

/// A frame fixed on a body of the merged model: (body, pose in the body frame).
type Carrier = (usize, Pose2);

/// The two parts, checked against each other, and where the occupant goes.
struct Merge<'a> {
    src: &'a Source<'a>,
    file: &'a AssemblyFile,
    vehicle: Model,
    occupant: Model,
    /// Vehicle body frames at its posture (seat frame).
    frames: Vec<FrameMotion<f64>>,
    /// The occupant's seat frame in the vehicle's frame at rest.
    seat: Pose2,
    /// The body the seat frame is fixed on (the seat suspension's, or the mount link's), and the seat
    /// frame in that body's frame.
    seat_carrier: Carrier,
    /// The mount link's body and the seat frame at rest in that body's frame.
    mount: Carrier,
    order: DofOrder,
}

impl<'a> Merge<'a> {
    fn new(
        src: &'a Source<'a>,
        file: &'a AssemblyFile,
        vehicle: Model,
        occupant: Model,
    ) -> Result<Merge<'a>, LoadError> {
        let both = format!(
            "{} and {}",
            vehicle.posture_file.display(),
            occupant.posture_file.display()
        );
        if (vehicle.gravity - occupant.gravity).abs() > 1e-9 * vehicle.gravity.abs().max(1.0) {
            return Err(src
                .err(
                    "occupant",
                    format!(
                        "the parts' gravity differs: {} m/s² in {} and {} m/s² in {}",
                        vehicle.gravity,
                        vehicle.posture_file.display(),
                        occupant.posture_file.display(),
                        occupant.gravity
                    ),
                )
                .hint("one assembly has one gravity: write the same `gravity:` in both"));
        }
        if vehicle.preload != occupant.preload {
            return Err(src
                .err(
                    "occupant",
                    format!("the parts' `preload:` differs ({both})"),
                )
                .hint(
                    "write the same `preload:` in both (`hold`: each posture is its equilibrium)",
                ));
        }
        check_names(src, &vehicle, &occupant, file)?;
        let z = vec![0.0; vehicle.ndof()];
        let mut frames = Vec::new();
        forward(
            &vehicle,
            Coordinates {
                q: &vehicle.posture,
                qd: &z,
                qdd: &z,
            },
            &mut frames,
        );
        let m = &file.mount;
        let (body, link_frame) = link_frame(src, &vehicle, "mount.link", &m.link)?;
        let point = src.point("mount.point", m.point)?;
        let pitch = src
            .finite("mount.pitch_deg", m.pitch_deg, 360.0)?
            .to_radians();
        let in_body = link_frame.compose(&Pose2 {
            x: point[0],
            z: point[1],
            pitch,
        });
        let seat = frames[body].pose().compose(&in_body);
        let slide = file.seat_suspension.is_some();
        let seat_carrier = if slide {
            (vehicle.bodies.len(), Pose2::IDENTITY)
        } else {
            (body, in_body)
        };
        let order = DofOrder::new(&vehicle, &occupant, slide);
        Ok(Merge {
            src,
            file,
            frames,
            seat,
            seat_carrier,
            mount: (body, in_body),
            order,
            vehicle,
            occupant,
        })
    }

    fn occupant_shift(&self) -> Shift<'_> {
        Shift {
            body: self.vehicle.bodies.len() + usize::from(self.file.seat_suspension.is_some()),
            coupling: self.vehicle.couplings.len(),
            table: self.vehicle.tables.len(),
            dofs: &self.order.occupant,
        }
    }

    fn vehicle_shift(&self) -> Shift<'_> {
        Shift {
            body: 0,
            coupling: 0,
            table: 0,
            dofs: &self.order.vehicle,
        }
    }

    /// Where occupant support `s` is carried: its frame on a body of the merged model.
    fn carrier_of(&self, s: &Support) -> Result<Carrier, LoadError> {
        let Some(c) = self.file.mount.supports.get(&s.name) else {
            let (body, seat_in_body) = self.seat_carrier;
            return Ok((body, seat_in_body.compose(&s.frame)));
        };
        let key = format!("mount.supports.{}", s.name);
        let (body, link) = self.link_or_seat(&format!("{key}.link"), &c.link)?;
        let world = self.seat.compose(&s.frame);
        let body_pose = self.rest_pose(body);
        let mut frame = Pose2 {
            pitch: world.pitch - body_pose.pitch,
            ..Pose2::IDENTITY
        };
        [frame.x, frame.z] = body_pose.apply_inverse([world.x, world.z]);
        if let Some(p) = c.point {
            [frame.x, frame.z] = link.apply(self.src.point(&format!("{key}.point"), p)?);
        }
        Ok((body, frame))
    }

    /// A vehicle link, or the seat suspension's body: (merged body, link frame in the body frame).
    fn link_or_seat(&self, key: &str, name: &str) -> Result<(usize, Pose2), LoadError> {
        match &self.file.seat_suspension {
            Some(s) if s.name == name => Ok((self.vehicle.bodies.len(), Pose2::IDENTITY)),
            _ => link_frame(self.src, &self.vehicle, key, name),
        }
    }

    /// A body's pose at rest (the seat suspension's is the seat frame).
    fn rest_pose(&self, body: usize) -> Pose2 {
        if body < self.frames.len() {
            self.frames[body].pose()
        } else {
            self.seat
        }
    }

    fn model(self) -> Result<Model, LoadError> {
        self.check_mountable()?;
        let (v, o) = (&self.vehicle, &self.occupant);
        let (vs, os) = (self.vehicle_shift(), self.occupant_shift());
        let carriers: Vec<Carrier> = o
            .supports
            .iter()
            .map(|s| self.carrier_of(s))
            .collect::<Result<_, _>>()?;
        let (mut dofs, mut posture, limits) = self.merged_dofs(&vs, &os);
        let mut bodies: Vec<Body> = v.bodies.clone();
        let mut joint_springs: Vec<JointSpring> = v
            .joint_springs
            .iter()
            .map(|s| JointSpring {
                dof: vs.dofs[s.dof],
                spring: s.spring,
            })
            .collect();
        let mut links = v.links.clone();
        let mut tables = v.tables.clone();
        let mut adjusted = v.adjusted_springs.clone();
        if let (Some(s), Some(j)) = (&self.file.seat_suspension, self.order.slide) {
            bodies.push(self.seat_body(s, j)?);
            dofs[j] = Some(Dof {
                name: s.name.clone(),
                kind: DofKind::Prismatic {
                    body: v.bodies.len(),
                    axis: [0.0, 1.0],
                },
            });
            let spring = self.slide_spring(&s.spring)?;
            joint_springs.push(JointSpring { dof: j, spring });
            adjusted.push(joint_springs.len() - 1);
            links.push((
                s.name.clone(),
                BodyPoint {
                    body: v.bodies.len(),
                    point: [0.0, 0.0],
                },
                0.0,
            ));
        }
        for b in &o.bodies {
            let mut body = b.clone();
            body.attachment = os.attachment(b.attachment);
            bodies.push(body);
        }
        self.place_occupant_root(&os, &mut posture, &mut bodies);
        let first = joint_springs.len();
        adjusted.extend(o.adjusted_springs.iter().map(|s| s + first));
        joint_springs.extend(o.joint_springs.iter().map(|s| JointSpring {
            dof: os.dofs[s.dof],
            spring: os.spring(s.spring),
        }));
        tables.extend(o.tables.iter().cloned());
        links.extend(
            o.links
                .iter()
                .map(|(n, p, pitch)| (n.clone(), os.point(*p), *pitch)),
        );
        let (couplings, surfaces) = self.merged_couplings(&vs, &os, &carriers);
        let sensors = self.merged_sensors(&os, &carriers)?;
        Ok(Model {
            name: self.file.name.clone(),
            description: self.file.description.clone(),
            posture_file: self.src.path.to_path_buf(),
            urdf_file: v.urdf_file.clone(),
            gravity: v.gravity,
            bodies,
            dofs: dofs.into_iter().map(|d| d.expect("every slot")).collect(),
            posture,
            joint_limits: limits,
            joint_springs,
            supports: v.supports.clone(),
            couplings,
            actuators: Vec::new(),
            channels: v.channels.clone(),
            inputs: v.inputs.clone(),
            sensors,
            preload: v.preload,
            tables,
            links,
            adjusted_springs: adjusted,
            mounting: Some(Mounting {
                vehicle_bodies: v.bodies.len(),
                surfaces,
            }),
        })
    }

    /// Refuses parts with actuators (not merged yet) and `mount.supports` the occupant lacks.
    fn check_mountable(&self) -> Result<(), LoadError> {
        let (v, o) = (&self.vehicle, &self.occupant);
        // Actuators and their controller states are not merged yet: refuse rather than drop them.
        if let Some(part) = [v, o].into_iter().find(|m| !m.actuators.is_empty()) {
            return Err(self
                .src
                .err(
                    "vehicle",
                    format!(
                        "{} has actuators; an assembly cannot mount a part with actuators yet",
                        part.posture_file.display()
                    ),
                )
                .hint(
                    "mount the passive vehicle posture, or ride the actuated vehicle on its own",
                ));
        }
        for name in self.file.mount.supports.keys() {
            if o.find_support(name).is_none() {
                return Err(self
                    .src
                    .err(
                        &format!("mount.supports.{name}"),
                        format!(
                            "the occupant ({}) has no support `{name}`",
                            o.posture_file.display()
                        ),
                    )
                    .hint(format!(
                        "supports: {}",
                        name_list(o.supports.iter().map(|s| s.name.as_str()))
                    )));
            }
        }
        Ok(())
    }

    /// Both parts' coordinates in the assembly's order (a slot per coordinate), with their posture values and joint limits
    /// (the seat suspension's slide, if any, is filled in by the caller).
    fn merged_dofs(&self, vs: &Shift, os: &Shift) -> MergedDofs {
        let (v, o) = (&self.vehicle, &self.occupant);
        let mut dofs: Vec<Option<Dof>> = vec![None; self.order.len];
        let mut posture = vec![0.0; self.order.len];
        let mut limits = vec![None; self.order.len];
        for (part, shift) in [(v, vs), (o, os)] {
            for (i, d) in part.dofs.iter().enumerate() {
                let j = shift.dofs[i];
                dofs[j] = Some(Dof {
                    name: d.name.clone(),
                    kind: shift.dof_kind(d.kind),
                });
                posture[j] = part.posture[i];
                limits[j] = part.joint_limits[i];
            }
        }
        (dofs, posture, limits)
    }

    /// The vehicle's couplings, then the occupant's with their support ends carried by the vehicle; and
    /// the occupant's supports as surfaces on the bodies that carry them.
    fn merged_couplings(
        &self,
        vs: &Shift,
        os: &Shift,
        carriers: &[Carrier],
    ) -> (Vec<Coupling>, Vec<MountedSurface>) {
        let (v, o) = (&self.vehicle, &self.occupant);
        let mut couplings: Vec<Coupling> = v.couplings.iter().map(|c| vs.coupling(c)).collect();
        let mut surfaces: Vec<MountedSurface> = o
            .supports
            .iter()
            .zip(carriers)
            .map(|(s, &(body, frame))| MountedSurface {
                name: s.name.clone(),
                body,
                frame,
                couplings: Vec::new(),
            })
            .collect();
        for c in &o.couplings {
            let mut c = os.coupling(c);
            if let CouplingEnd::Support { support, point } = c.b {
                let (body, frame) = carriers[support];
                c.b = CouplingEnd::Body {
                    body,
                    point: point.map(|p| frame.apply(p)),
                };
                c.b_pitch = frame.pitch;
                surfaces[support].couplings.push(couplings.len());
            }
            couplings.push(c);
        }
        (couplings, surfaces)
    }

    /// The vehicle's sensors, the occupant's, and the assembly's own.
    fn merged_sensors(&self, os: &Shift, carriers: &[Carrier]) -> Result<Vec<Sensor>, LoadError> {
        let (v, o) = (&self.vehicle, &self.occupant);
        let mut sensors = v.sensors.clone();
        sensors.extend(o.sensors.iter().map(|s| Sensor {
            name: s.name.clone(),
            at: os.point(s.at),
        }));
        for (name, spec) in &self.file.sensors {
            let at = self.sensor_point(name, spec, carriers)?;
            sensors.push(Sensor {
                name: name.clone(),
                at,
            });
        }
        Ok(sensors)
    }

    /// The occupant's root poses, given in its seat frame, put where the seat frame is on the vehicle.
    fn place_occupant_root(&self, os: &Shift, posture: &mut [f64], bodies: &mut [Body]) {
        for b in bodies.iter_mut().skip(os.body) {
            let Attachment::Root(mut root) = b.attachment else {
                continue;
            };
            let value = |c: RootCoordinate| match c {
                RootCoordinate::Free(i) => posture[i],
                RootCoordinate::Fixed(v) => v,
            };
            let local = Pose2 {
                x: value(root[0]),
                z: value(root[1]),
                pitch: value(root[2]),
            };
            let world = self.seat.compose(&local);
            for (c, v) in root.iter_mut().zip([world.x, world.z, world.pitch]) {
                match c {
                    RootCoordinate::Free(i) => posture[*i] = v,
                    RootCoordinate::Fixed(f) => *f = v,
                }
            }
            b.attachment = Attachment::Root(root);
        }
    }

    /// The seat body on its slide: a joint on the mount link's body at the seat frame.
    fn seat_body(&self, s: &SuspensionSpec, dof: usize) -> Result<Body, LoadError> {
        let mass = self.src.finite("seat_suspension.mass", s.mass, 1e4)?;
        if mass <= 0.0 {
            return Err(self
                .src
                .err("seat_suspension.mass", "the seat's mass must be > 0 kg")
                .hint("a suspended seat frame weighs some kilograms"));
        }
        let (parent, origin) = self.mount;
        Ok(Body {
            name: s.name.clone(),
            attachment: Attachment::Joint {
                parent,
                origin,
                dof,
            },
            mass,
            com: [0.0, 0.0],
            iyy: 0.0,
            // Drawing only: the seat frame under the seat pan (its size ASSUMED, a generic seat).
            visuals: vec![Visual {
                origin: Pose2 {
                    x: 0.12,
                    z: -0.08,
                    pitch: 0.0,
                },
                y: 0.0,
                roll: 0.0,
                geometry: Geometry::Box([0.46, 0.46, 0.06]),
                rgba: Some([0.25, 0.25, 0.28, 1.0]),
            }],
        })
    }

    /// The slide's spring: a linear spring–damper (stiffness > 0).
    fn slide_spring(&self, s: &SpringSpec) -> Result<Spring, LoadError> {
        let key = "seat_suspension.spring";
        let k = s.stiffness.unwrap_or(f64::NAN);
        if !(k.is_finite() && k > 0.0 && k <= 1e12) || s.table.is_some() || s.series.is_some() {
            return Err(self
                .src
                .err(key, "the seat suspension needs a linear `stiffness` > 0 (N/m)")
                .hint("e.g. `spring: { stiffness: 1.5e4, damping: 800 }` (tables and series are not read here)"));
        }
        let c = self
            .src
            .finite(&format!("{key}.damping"), s.damping, 1e12)?;
        let cubic = self
            .src
            .finite(&format!("{key}.cubic"), s.cubic.unwrap_or(0.0), 1e20)?;
        Ok(Spring {
            stiffness: k,
            damping: c.max(0.0),
            cubic,
            table: None,
            preload: s.preload,
        })
    }

    fn sensor_point(
        &self,
        name: &str,
        spec: &SensorSpec,
        carriers: &[Carrier],
    ) -> Result<BodyPoint, LoadError> {
        let key = format!("sensors.{name}");
        match (&spec.support, &spec.link) {
            (Some(s), None) => {
                let i = self.occupant.find_support(s).ok_or_else(|| {
                    self.src
                        .err(&format!("{key}.support"), format!("the occupant has no support `{s}`"))
                        .hint(format!(
                            "supports of {}: {}",
                            self.occupant.posture_file.display(),
                            name_list(self.occupant.supports.iter().map(|x| x.name.as_str()))
                        ))
                })?;
                let (body, frame) = carriers[i];
                Ok(BodyPoint {
                    body,
                    point: [frame.x, frame.z],
                })
            }
            (None, Some(l)) => {
                let (body, link) = self.link_or_seat(&format!("{key}.link"), l)?;
                let p = self.src.point(&format!("{key}.point"), spec.point)?;
                Ok(BodyPoint {
                    body,
                    point: link.apply(p),
                })
            }
            _ => Err(self
                .src
                .err(&key, format!("sensor `{name}` needs exactly one of `support` or `link`"))
                .hint("e.g. `seat_pan: { support: seat_pan }` or `floor: { link: body, point: [0.8, 0, 0] }`")),
        }
    }
}

/// A vehicle link: its body and the link frame in the body frame.
fn link_frame(
    src: &Source,
    vehicle: &Model,
    key: &str,
    name: &str,
) -> Result<(usize, Pose2), LoadError> {
    let (_, p, pitch) = vehicle
        .links
        .iter()
        .find(|(n, _, _)| n == name)
        .ok_or_else(|| {
            src.err(
                key,
                format!(
                    "the vehicle ({}) has no link `{name}`",
                    vehicle.posture_file.display()
                ),
            )
            .hint(format!(
                "links: {}",
                name_list(vehicle.links.iter().map(|(n, _, _)| n.as_str()))
            ))
        })?;
    Ok((
        p.body,
        Pose2 {
            x: p.point[0],
            z: p.point[1],
            pitch: *pitch,
        },
    ))
}

/// Names the user sees must stay unique: sensors, couplings, links and coordinates of both parts.
fn names<'m, T: 'm>(items: &'m [T], name: impl Fn(&'m T) -> &'m str) -> Vec<&'m str> {
    items.iter().map(name).collect()
}

fn check_names<'a>(
    src: &Source,
    vehicle: &'a Model,
    occupant: &'a Model,
    file: &AssemblyFile,
) -> Result<(), LoadError> {
    let (vf, of) = (
        vehicle.posture_file.display(),
        occupant.posture_file.display(),
    );
    let clash = |what: &str, a: Vec<&str>, b: Vec<&str>, key: &str| -> Result<(), LoadError> {
        match a.iter().find(|n| b.contains(n)) {
            Some(n) => Err(src
                .err(key, format!("{what} `{n}` is in both {vf} and {of}"))
                .hint(format!(
                    "rename one of them: an assembly keeps every {what} name of its parts"
                ))),
            None => Ok(()),
        }
    };
    let sensors = |m: &'a Model| names(&m.sensors, |s| s.name.as_str());
    let links = |m: &'a Model| names(&m.links, |s| s.0.as_str());
    let dofs = |m: &'a Model| names(&m.dofs, |s| s.name.as_str());
    clash("sensor", sensors(vehicle), sensors(occupant), "occupant")?;
    let couplings = |m: &'a Model| names(&m.couplings, |s| s.name.as_str());
    clash(
        "coupling",
        couplings(vehicle),
        couplings(occupant),
        "occupant",
    )?;
    clash("link", links(vehicle), links(occupant), "occupant")?;
    clash("coordinate", dofs(vehicle), dofs(occupant), "occupant")?;
    let mut parts = sensors(vehicle);
    parts.extend(sensors(occupant));
    for name in file.sensors.keys() {
        if parts.contains(&name.as_str()) {
            return Err(src
                .err(
                    &format!("sensors.{name}"),
                    format!("sensor `{name}` is already in {vf} or {of}"),
                )
                .hint("give the assembly's sensor another name"));
        }
    }
    if let Some(s) = &file.seat_suspension {
        let mut taken = links(vehicle);
        taken.extend(links(occupant));
        taken.extend(dofs(vehicle));
        taken.extend(dofs(occupant));
        if taken.contains(&s.name.as_str()) {
            return Err(src
                .err(
                    "seat_suspension.name",
                    format!(
                        "`{}` is already a link or coordinate of {vf} or {of}",
                        s.name
                    ),
                )
                .hint("name the seat suspension's body e.g. `seat`"));
        }
    }
    Ok(())
}
