//! The static drawing of a model in a recording (bodies, supports and the surfaces an assembly mounts on
//! its vehicle, couplings and seat-suspension springs drawn as springs, sensors, colour scales) and how its
//! motion is logged.

use rerun::blueprint::components::Eye3DKind;
use rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D;
use rerun::log::TimeColumn;
use rerun::{
    Arrows3D, Boxes3D, Color, Cylinders3D, Ellipsoids3D, EntityPath, FillMode, LineStrips3D,
    Points3D, Quaternion, RecordingStream, RecordingStreamError, SerializedComponentColumn,
    Transform3D, ViewCoordinates,
};

use super::style::{
    entity, rgb, rotation, ColourScale, Look, ARROW_LENGTH, GREY, JOINT_SPRING, LINE_RADIUS,
    SENSOR_RADIUS, SLAB, SPRING_LENGTH, SPRING_TEETH, SPRING_WIDTH, SWATCH_RADIUS, SWATCH_STEP,
    TENSION_LABEL,
};
use crate::mechanics::{Placement, ResolvedEnd, System};
use crate::model::{Attachment, DofKind, Geometry, Model, MountedSurface};
use crate::planar::{Planar, Pose2, Rot2};

/// Sensors closer than this at equilibrium (m) share one label, so labels do not overlap.
const LABEL_MERGE: f64 = 0.07;
/// Vertical spacing of the tension labels (m), a column of rows below the colour scale.
const LABEL_ROW: f64 = 0.07;
/// Drawn length of a seat suspension's spring below the seat (m).
const SLIDE_SPRING: f64 = 0.15;

/// Which part of an assembly a coupling or sensor belongs to (all `Whole` for a single posture).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Part {
    /// A posture that is not an assembly.
    Whole,
    /// The vehicle: its bodies, suspensions and tyres.
    Vehicle,
    /// The occupant (and a suspension seat under it).
    Occupant,
}

impl Part {
    /// The prefix of plot titles and colour scales ("" for a whole posture).
    pub(super) fn label(self) -> &'static str {
        match self {
            Part::Whole => "",
            Part::Vehicle => "vehicle",
            Part::Occupant => "occupant",
        }
    }
}

/// The static drawing of a model and how to log its motion.
pub(super) struct Scene<'a> {
    pub(super) sys: &'a System,
    /// y of the plane the couplings, sensors and colour scale are drawn in: beside the body on its right
    /// (−y), between the body and the side camera.
    pub(super) side_y: f64,
    /// Half the width of the support slabs (m): the body's half width and a little.
    slab_half_width: f64,
    /// Bounding box of the drawing at equilibrium in the sagittal plane: [x_min, z_min, x_max, z_max].
    pub(super) bounds: [f64; 4],
    /// Columns of colour scales drawn beside the body (one per scale).
    scale_columns: usize,
    /// The occupant's sensors are labelled in a column of their own (an assembly's trajectory,
    /// `assembly.rs`), not on their points.
    label_column: bool,
}

impl<'a> Scene<'a> {
    pub(super) fn new(sys: &'a System) -> Self {
        let half_width = sys
            .model
            .bodies
            .iter()
            .flat_map(|b| &b.visuals)
            .map(|v| {
                v.y.abs()
                    + match v.geometry {
                        Geometry::Box(s) => 0.5 * s[1],
                        Geometry::Cylinder { radius, length } => radius.max(0.5 * length),
                        Geometry::Sphere(r) => r,
                    }
            })
            .fold(0.1, f64::max);
        let mut scene = Scene {
            sys,
            side_y: -(half_width + 0.06),
            slab_half_width: half_width + 0.02,
            bounds: [0.0; 4],
            scale_columns: 1,
            label_column: false,
        };
        scene.bounds = scene.bounds_of(None);
        scene
    }

    /// Leaves room for `n` colour scales side by side.
    pub(super) fn with_scale_columns(mut self, n: usize) -> Self {
        self.scale_columns = n.max(1);
        self
    }

    /// Labels the occupant's sensors in a column of their own (`world/sensor_labels`), not on the points.
    pub(super) fn with_occupant_label_column(mut self, yes: bool) -> Self {
        self.label_column = yes;
        self
    }

    pub(super) fn model(&self) -> &Model {
        &self.sys.model
    }

    /// The part coupling `c` belongs to: the part of its body end `a`.
    pub(super) fn coupling_part(&self, c: usize) -> Part {
        self.body_part(self.model().couplings[c].a.body)
    }

    /// The part sensor `s` belongs to.
    pub(super) fn sensor_part(&self, s: usize) -> Part {
        self.body_part(self.model().sensors[s].at.body)
    }

    pub(super) fn body_part(&self, body: usize) -> Part {
        match &self.model().mounting {
            None => Part::Whole,
            Some(m) if body < m.vehicle_bodies => Part::Vehicle,
            Some(_) => Part::Occupant,
        }
    }

    /// Where everything is at equilibrium with no input.
    pub(super) fn equilibrium_placement(&self) -> Placement {
        let u = vec![0.0; self.model().inputs.len()];
        self.sys.placement(&self.sys.equilibrium, &u)
    }

    /// The sagittal-plane box at equilibrium around the body visuals and the support slabs (`None`), or
    /// around one part's: the vehicle's bodies and its road supports, or the occupant's bodies (and a
    /// suspension seat) with the surfaces it sits on.
    pub(super) fn bounds_of(&self, part: Option<Part>) -> [f64; 4] {
        let p = self.equilibrium_placement();
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut add_box = |[x, z]: [f64; 2], [hx, hz]: [f64; 2]| {
            b = [
                b[0].min(x - hx),
                b[1].min(z - hz),
                b[2].max(x + hx),
                b[3].max(z + hz),
            ];
        };
        let bodies = self.model().bodies.iter().zip(&p.bodies).enumerate();
        let in_part = |i: usize| part.is_none_or(|x| self.body_part(i) == x);
        // A posture's box stays the circles around its visuals, which its recordings' labels (mode label,
        // colour scale, tension rows) were placed for; an assembly's vehicle body is 4 m long, whose
        // circle would add 2 m above and below it, so an assembly's box is the visuals' own extents.
        let tight = self.model().mounting.is_some();
        for (_, (body, pose)) in bodies.filter(|(i, _)| in_part(*i)) {
            for v in &body.visuals {
                let at = pose.apply([v.origin.x, v.origin.z]);
                let half = if tight {
                    half_extent(v, pose.pitch + v.origin.pitch)
                } else {
                    [circle_radius(v); 2]
                };
                add_box(at, half);
            }
        }
        let mut add = |at: [f64; 2], r: f64| add_box(at, [r, r]);
        if part != Some(Part::Occupant) {
            for (s, pose) in p.supports.iter().enumerate() {
                let (x0, x1) = self.support_extent(s);
                add(pose.apply([x0, 0.0]), SLAB);
                add(pose.apply([x1, 0.0]), SLAB);
            }
        }
        if part == Some(Part::Occupant) {
            for (s, (x0, x1)) in self.mounted_extents() {
                let on = |x: f64| p.bodies[s.body].apply(s.frame.apply([x, 0.0]));
                add(on(x0), SLAB);
                add(on(x1), SLAB);
            }
        }
        if !b[0].is_finite() {
            return [-0.5, 0.0, 0.5, 1.0];
        }
        b
    }

    /// The largest x of a part's body visuals at equilibrium (its surfaces' slabs left out).
    pub(super) fn bodies_front(&self, part: Part) -> f64 {
        let p = self.equilibrium_placement();
        let bodies = self.model().bodies.iter().zip(&p.bodies).enumerate();
        bodies
            .filter(|(i, _)| self.body_part(*i) == part)
            .flat_map(|(_, (body, pose))| {
                body.visuals.iter().map(move |v| {
                    pose.apply([v.origin.x, v.origin.z])[0]
                        + half_extent(v, pose.pitch + v.origin.pitch)[0]
                })
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Where colour scale `k` is drawn: a column in front of the body (+x), from near its top down.
    /// Its title is written two steps below the top of the drawing, clear of a modes recording's label
    /// above the head (`label_point`), which is as wide as the drawing and would be written over it.
    fn scale_origin(&self, k: usize) -> [f64; 2] {
        [
            self.bounds[2] + 0.25 + self.scale_spacing() * k as f64,
            self.bounds[3] - 2.0 * SWATCH_STEP * self.label_scale(),
        ]
    }

    /// The distance between two colour-scale columns (m). Their labels have a width on screen, not in the
    /// scene: a scene framed wider (a vehicle, 4 m) shows a metre smaller, so the columns move apart with
    /// the scene's width or the second scale's title would be written over the first's.
    fn scale_spacing(&self) -> f64 {
        0.75 * self.label_scale()
    }

    /// How much larger than in an occupant's scene (about 1.5 m wide) the colour scales are drawn, so that
    /// their labels, whose size is fixed on screen, keep apart in a wider scene.
    pub(super) fn label_scale(&self) -> f64 {
        ((self.bounds[2] - self.bounds[0]) / 1.5).max(1.0)
    }

    /// An orbit eye on the −y side looking at the sagittal plane (+y into the screen, z up), far enough
    /// to frame the body, its supports and the colour scales.
    pub(super) fn side_camera(&self) -> EyeControls3D {
        let [x0, z0, x1, z1] = self.bounds;
        // The colour scales and their labels.
        let x1 = x1 + 0.5 + self.scale_spacing() * (self.scale_columns - 1) as f64;
        let (cx, cz) = (0.5 * (x0 + x1), 0.5 * (z0 + z1));
        let distance = 1.05 * (x1 - x0).max(z1 - z0) + 0.2;
        EyeControls3D::new()
            .with_kind(Eye3DKind::Orbital)
            .with_position([cx as f32, (self.side_y - distance) as f32, cz as f32])
            .with_look_target([cx as f32, 0.0, cz as f32])
            .with_eye_up([0.0f32, 0.0, 1.0])
    }

    /// View coordinates, body visuals, support slabs, mounted surfaces, sensor labels, coupling names.
    pub(super) fn log_static(&self, rec: &RecordingStream) -> Result<(), RecordingStreamError> {
        rec.log_static("world", &ViewCoordinates::FLU())?;
        for body in &self.model().bodies {
            log_visuals(rec, &body.name, &body.visuals)?;
        }
        for (s, support) in self.model().supports.iter().enumerate() {
            let (x0, x1) = self.support_extent(s);
            rec.log_static(
                entity(&["world", "supports", &support.name, "surface"]),
                &self.slab(Pose2::IDENTITY, (x0, x1), &support.name),
            )?;
        }
        self.log_mounted_surfaces(rec)?;
        self.log_sensor_labels(rec)?;
        for c in &self.model().couplings {
            rec.log_static(
                entity(&["world", "couplings", &c.name]),
                &LineStrips3D::update_fields()
                    .with_labels([c.name.clone()])
                    .with_radii([LINE_RADIUS])
                    .with_show_labels(false),
            )?;
            rec.log_static(
                entity(&["world", "couplings", &c.name, "tension"]),
                &Points3D::update_fields()
                    .with_radii([0.01f32])
                    .with_colors([rgb(GREY)])
                    .with_show_labels(true),
            )?;
        }
        Ok(())
    }

    /// A thin translucent slab under a surface whose frame is `frame` (its z axis is the normal), spanning
    /// `(x0, x1)` of that frame; translucent so that a backrest or wheel does not hide the body when the
    /// view is turned.
    fn slab(&self, frame: Pose2, (x0, x1): (f64, f64), name: &str) -> Boxes3D {
        let [cx, cz] = frame.apply([0.5 * (x0 + x1), -0.5 * SLAB]);
        Boxes3D::from_centers_and_half_sizes(
            [[cx as f32, 0.0, cz as f32]],
            [[
                (0.5 * (x1 - x0)) as f32,
                self.slab_half_width as f32,
                (0.5 * SLAB) as f32,
            ]],
        )
        .with_quaternions([rotation(0.0, frame.pitch)])
        .with_colors([Color::from_unmultiplied_rgba(150, 140, 125, 110)])
        .with_fill_mode(FillMode::Solid)
        .with_labels([name.to_string()])
        .with_show_labels(false)
    }

    /// An assembly's occupant supports (seat pan, backrest, floor) as slabs fixed on the vehicle body (or
    /// the suspension seat) that carries them: `world/body/<body>/surfaces/<support>`.
    fn log_mounted_surfaces(&self, rec: &RecordingStream) -> Result<(), RecordingStreamError> {
        for (s, x) in self.mounted_extents() {
            let body = &self.model().bodies[s.body].name;
            rec.log_static(
                entity(&["world", "body", body, "surfaces", &s.name]),
                &self.slab(s.frame, x, &s.name),
            )?;
        }
        Ok(())
    }

    /// An assembly's mounted surfaces with the x range (surface frame) of their slabs: the coupling
    /// points on them ± 0.15 m, at least 0.4 m. None for a posture.
    fn mounted_extents(&self) -> Vec<(&MountedSurface, (f64, f64))> {
        let Some(m) = &self.model().mounting else {
            return Vec::new();
        };
        m.surfaces
            .iter()
            .map(|s| {
                let xs: Vec<f64> = s
                    .couplings
                    .iter()
                    .filter_map(|&c| match self.sys.couplings[c].end {
                        ResolvedEnd::Body { point, .. } => Some(s.frame.apply_inverse(point)[0]),
                        ResolvedEnd::Support { .. } => None,
                    })
                    .collect();
                (s, extent(&xs))
            })
            .collect()
    }

    /// The sensors' labels: sensors closer than LABEL_MERGE at equilibrium share one label ("a, b"), so
    /// that labels do not overlap. With an occupant label column (an assembly's trajectory) the occupant's
    /// sensors are not labelled here: their labels are that column (the occupant's view only).
    fn log_sensor_labels(&self, rec: &RecordingStream) -> Result<(), RecordingStreamError> {
        let sensors = &self.model().sensors;
        if sensors.is_empty() {
            return Ok(());
        }
        let p = self.equilibrium_placement();
        let at: Vec<[f64; 2]> = sensors
            .iter()
            .map(|s| p.bodies[s.at.body].apply(s.at.point))
            .collect();
        let labelled = |i: usize| !self.label_column || self.sensor_part(i) != Part::Occupant;
        let mut labels = vec![String::new(); sensors.len()];
        let mut owner: Vec<usize> = (0..sensors.len()).collect();
        for i in 0..sensors.len() {
            if let Some(j) = (0..i).find(|&j| {
                owner[j] == j
                    && labelled(j)
                    && (at[i][0] - at[j][0]).hypot(at[i][1] - at[j][1]) < LABEL_MERGE
            }) {
                owner[i] = j;
            }
        }
        for (i, s) in sensors.iter().enumerate().filter(|(i, _)| labelled(*i)) {
            let l = &mut labels[owner[i]];
            if !l.is_empty() {
                l.push_str(", ");
            }
            l.push_str(&s.name);
        }
        rec.log_static(
            "world/sensors",
            &Points3D::update_fields()
                .with_labels(labels)
                .with_radii([SENSOR_RADIUS])
                .with_colors([Color::from_rgb(20, 170, 60)])
                .with_show_labels(true),
        )
    }

    /// The colour scales (at the current time, or static when no time is set): labelled swatches in
    /// columns beside the body, each title on top.
    pub(super) fn log_colour_scales(
        &self,
        rec: &RecordingStream,
        scales: &[ColourScale],
    ) -> Result<(), RecordingStreamError> {
        let mut swatches = Swatches::default();
        for (k, scale) in scales.iter().enumerate() {
            swatches.add(self.scale_origin(k), self.side_y, self.label_scale(), scale);
        }
        let points = swatches.points();
        if rec.now().is_empty() {
            rec.log_static("world/colour_scale", &points)
        } else {
            rec.log("world/colour_scale", &points)
        }
    }

    /// x range (support frame) of a support's slab: the coupling points on it ± 0.15 m, at least 0.4 m.
    fn support_extent(&self, s: usize) -> (f64, f64) {
        let xs: Vec<f64> = self
            .sys
            .couplings
            .iter()
            .filter_map(|c| match c.end {
                ResolvedEnd::Support { support, point } if support == s => Some(point[0]),
                _ => None,
            })
            .collect();
        extent(&xs)
    }

    /// A point above the highest body frame at equilibrium, for labels.
    pub(super) fn label_point(&self) -> [f32; 3] {
        let x = 0.5 * (self.bounds[0] + self.bounds[2]);
        [x as f32, self.side_y as f32, (self.bounds[3] + 0.08) as f32]
    }

    /// Where the tension label of the `row`-th one-sided coupling is written: a column of rows under the
    /// colour scale, apart from each other and from the body.
    fn tension_label_point(&self, row: usize) -> [f32; 3] {
        let [x, z] = self.scale_origin(0);
        let z = z - (SWATCH_STEP * 8.0 + LABEL_ROW * row as f64) * self.label_scale();
        [x as f32, self.side_y as f32, z as f32]
    }

    /// The pitch of coupling `c`'s `b` frame (its z axis is the contact normal n).
    fn end_pitch(&self, p: &Placement, c: usize) -> f64 {
        match self.sys.couplings[c].end {
            ResolvedEnd::Support { support, .. } => p.supports[support].pitch,
            ResolvedEnd::Body { body, .. } => {
                p.bodies[body].pitch + self.sys.model.couplings[c].b_pitch
            }
        }
    }

    /// The force (seat-frame x, z; N) coupling `c` with forces [normal, shear] exerts on the body:
    /// −(f_n n + f_t t), n = b's z axis, t = b's x axis.
    pub(super) fn force_on_body(
        &self,
        p: &Placement,
        c: usize,
        [fnorm, fshear]: [f64; 2],
    ) -> [f64; 2] {
        let r = Rot2::new(self.end_pitch(p, c));
        let (n, t) = (r.z_axis(), r.x_axis());
        [
            -(fnorm * n.x() + fshear * t.x()),
            -(fnorm * n.z() + fshear * t.z()),
        ]
    }

    /// The spring of coupling `c`: a zig-zag from SPRING_LENGTH behind b's surface (fixed in b's frame) to
    /// the body point a, in the plane y = side_y.
    fn spring(&self, p: &Placement, c: usize) -> Vec<[f32; 3]> {
        let (a, b) = p.couplings[c];
        let n = Rot2::new(self.end_pitch(p, c)).z_axis();
        let start = [b[0] - SPRING_LENGTH * n.x(), b[1] - SPRING_LENGTH * n.z()];
        zig_zag(start, a, self.side_y)
    }

    /// The joint springs of prismatic joints (a suspension seat's slide): (name, parent body, the point
    /// fixed on the parent the spring starts at, in the parent frame, child body).
    fn slide_springs(&self) -> Vec<(String, usize, [f64; 2], usize)> {
        let model = self.model();
        model
            .joint_springs
            .iter()
            .filter_map(|s| match model.dofs[s.dof].kind {
                DofKind::Prismatic { body, axis } => match model.bodies[body].attachment {
                    Attachment::Joint { parent, origin, .. } => {
                        let a = Pose2 {
                            x: 0.0,
                            z: 0.0,
                            pitch: origin.pitch,
                        }
                        .apply(axis);
                        let start = [
                            origin.x - SLIDE_SPRING * a[0],
                            origin.z - SLIDE_SPRING * a[1],
                        ];
                        Some((model.dofs[s.dof].name.clone(), parent, start, body))
                    }
                    Attachment::Root(_) => None,
                },
                _ => None,
            })
            .collect()
    }

    /// Body and support transforms, springs, force arrows, tension labels and sensor points, one row per
    /// instant.
    pub(super) fn log_motion(
        &self,
        rec: &RecordingStream,
        index: &dyn Fn() -> Vec<TimeColumn>,
        placements: &[Placement],
        looks: &[Vec<Look>],
    ) -> Result<(), RecordingStreamError> {
        let model = self.model();
        for (b, body) in model.bodies.iter().enumerate() {
            let columns = transforms(placements.iter().map(|p| p.bodies[b]).collect())?;
            rec.send_columns(entity(&["world", "body", &body.name]), index(), columns)?;
        }
        for (s, support) in model.supports.iter().enumerate() {
            let columns = transforms(placements.iter().map(|p| p.supports[s]).collect())?;
            let path = entity(&["world", "supports", &support.name]);
            rec.send_columns(path, index(), columns)?;
        }
        let mut row = 0;
        for c in 0..model.couplings.len() {
            let label_at = self.tension_label_point(row);
            row += usize::from(model.couplings[c].unilateral);
            self.log_coupling(rec, index, placements, looks, c, label_at)?;
        }
        for (name, parent, start, child) in self.slide_springs() {
            let strips: Vec<Vec<[f32; 3]>> = placements
                .iter()
                .map(|p| {
                    let c = p.bodies[child];
                    zig_zag(p.bodies[parent].apply(start), [c.x, c.z], self.side_y)
                })
                .collect();
            let columns: Vec<_> = LineStrips3D::update_fields()
                .with_strips(strips)
                .columns_of_unit_batches()?
                .collect();
            let path = entity(&["world", "joint_springs", &name]);
            rec.log_static(
                path.clone(),
                &LineStrips3D::update_fields()
                    .with_colors([rgb(JOINT_SPRING)])
                    .with_radii([LINE_RADIUS])
                    .with_labels([name.clone()])
                    .with_show_labels(false),
            )?;
            rec.send_columns(path, index(), columns)?;
        }
        self.log_sensor_motion(rec, index, placements)
    }

    /// One coupling's spring, arrow and tension label over the instants.
    fn log_coupling(
        &self,
        rec: &RecordingStream,
        index: &dyn Fn() -> Vec<TimeColumn>,
        placements: &[Placement],
        looks: &[Vec<Look>],
        c: usize,
        label_at: [f32; 3],
    ) -> Result<(), RecordingStreamError> {
        let y = self.side_y as f32;
        let coupling = &self.model().couplings[c];
        let mut strips = Vec::with_capacity(placements.len());
        let mut colours = Vec::with_capacity(placements.len());
        let (mut origins, mut vectors, mut arrow_colours, mut arrows) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut tension_at, mut tensions) = (Vec::new(), Vec::new());
        for (p, look) in placements.iter().zip(looks) {
            let look = look[c];
            strips.push(self.spring(p, c));
            colours.push(look.colour);
            let a = p.couplings[c].0;
            arrows.push(usize::from(look.arrow.is_some()));
            if let Some(v) = look.arrow {
                origins.push([a[0] as f32, y, a[1] as f32]);
                vectors.push([v[0] as f32, 0.0, v[1] as f32]);
                arrow_colours.push(look.arrow_colour);
            }
            tensions.push(usize::from(look.tension));
            if look.tension {
                tension_at.push(label_at);
            }
        }
        let path = entity(&["world", "couplings", &coupling.name]);
        let columns: Vec<_> = LineStrips3D::update_fields()
            .with_strips(strips)
            .with_colors(colours)
            .columns_of_unit_batches()?
            .collect();
        rec.send_columns(path.clone(), index(), columns)?;
        let columns: Vec<_> = Arrows3D::update_fields()
            .with_origins(origins)
            .with_vectors(vectors)
            .with_colors(arrow_colours)
            .columns(arrows)?
            .collect();
        let force = path.join(&EntityPath::from_single_string("force"));
        rec.send_columns(force, index(), columns)?;
        if !tension_at.is_empty() {
            let n = tension_at.len();
            let label = format!("{}: {TENSION_LABEL}", coupling.name);
            let columns: Vec<_> = Points3D::update_fields()
                .with_positions(tension_at)
                .with_labels(std::iter::repeat_n(label, n))
                .columns(tensions)?
                .collect();
            let tension = path.join(&EntityPath::from_single_string("tension"));
            rec.send_columns(tension, index(), columns)?;
        }
        Ok(())
    }

    fn log_sensor_motion(
        &self,
        rec: &RecordingStream,
        index: &dyn Fn() -> Vec<TimeColumn>,
        placements: &[Placement],
    ) -> Result<(), RecordingStreamError> {
        let sensors = &self.model().sensors;
        if sensors.is_empty() {
            return Ok(());
        }
        let y = self.side_y as f32;
        let positions: Vec<[f32; 3]> = placements
            .iter()
            .flat_map(|p| {
                sensors.iter().map(move |s| {
                    let [x, z] = p.bodies[s.at.body].apply(s.at.point);
                    [x as f32, y, z as f32]
                })
            })
            .collect();
        let columns: Vec<_> = Points3D::update_fields()
            .with_positions(positions)
            .columns(std::iter::repeat_n(sensors.len(), placements.len()))?
            .collect();
        rec.send_columns("world/sensors", index(), columns)
    }

    pub(super) fn legend(&self, modes: bool) -> String {
        let colours = if modes {
            format!(
                "Couplings in the linear mode: static preload plus the change linearised about the \
                 equilibrium (stiffness and damping, contacts kept closed). Arrows (yellow): that force on \
                 the body, the largest of each mode {ARROW_LENGTH} m long. Spring colour: the change of the \
                 normal force, red where the contact presses harder, blue where it unloads (scale per mode, \
                 drawn beside the body). A one-sided contact whose linear force would pull is grey and \
                 labelled \"{TENSION_LABEL}\" (the labels in a column under the scale), with no arrow: the \
                 linear mode keeps it closed, the nonlinear body would lift off."
            )
        } else {
            let scales = if self.model().mounting.is_some() {
                "The vehicle's couplings (suspensions, tyres) and the occupant's have a scale each, \
                 drawn in the view of their part (the whole ride's, the occupant's): arrows and colours \
                 are relative to the largest force of their own part."
            } else {
                ""
            };
            format!(
                "Arrows: the forces of the couplings on the body (the largest of the recording \
                 {ARROW_LENGTH} m long). Colour of springs and arrows: |normal force| from blue (0) to red \
                 (the largest of the recording), grey: a one-sided contact lifted off; the scale is drawn \
                 beside the body. {scales}"
            )
        };
        let mounted = if self.model().mounting.is_some() {
            " Two views: the whole ride, and the occupant on its seat framed close. The occupant's seat \
             pan, backrest and floor are slabs fixed on the vehicle body (or the suspension seat) that \
             carries them; a seat suspension's spring is drawn dark grey from the body to the seat (its \
             force is not in the samples). The occupant's sensors are labelled in its view only, in a \
             column behind its back joined to each sensor by a green line."
        } else {
            ""
        };
        format!(
            "**Drawing.** Seen from the right (−y). Bodies are the URDF visuals; supports are thin \
             translucent slabs under their surfaces.{mounted} Each coupling is a spring from \
             {SPRING_LENGTH} m behind its support surface to its body point, drawn with the sensors (green) \
             in the plane y = {:.2} m beside the body (x and z exact; sensors closer than {LABEL_MERGE} m \
             share a label). {colours}\n",
            self.side_y
        )
    }
}

/// The radius of the circle around a visual in the sagittal plane.
fn circle_radius(v: &crate::model::Visual) -> f64 {
    match v.geometry {
        Geometry::Box(s) => 0.5 * s[0].hypot(s[2]),
        Geometry::Cylinder { radius, length } => radius.hypot(0.5 * length),
        Geometry::Sphere(r) => r,
    }
}

/// Half the x and z extent of a visual in the sagittal plane, turned by its roll and then `pitch` (its
/// body's and its own): a box's or a cylinder's own extents turned, not the circle around them, which
/// for a vehicle's 4 m body would add 2 m above and below it.
fn half_extent(v: &crate::model::Visual, pitch: f64) -> [f64; 2] {
    let (sr, cr) = v.roll.sin_cos();
    // In the visual's frame after its roll: x unchanged, z from its own z and y.
    let [hx, hz] = match v.geometry {
        Geometry::Box(s) => [0.5 * s[0], 0.5 * (cr.abs() * s[2] + sr.abs() * s[1])],
        Geometry::Cylinder { radius, length } => {
            [radius, cr.abs() * 0.5 * length + sr.abs() * radius]
        }
        Geometry::Sphere(r) => [r, r],
    };
    let (sp, cp) = pitch.sin_cos();
    [cp.abs() * hx + sp.abs() * hz, sp.abs() * hx + cp.abs() * hz]
}

/// x range of a slab: the points on it ± 0.15 m, at least 0.4 m.
fn extent(xs: &[f64]) -> (f64, f64) {
    let (lo, hi) = if xs.is_empty() {
        (0.0, 0.0)
    } else {
        (
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (mut lo, mut hi) = (lo - 0.15, hi + 0.15);
    if hi - lo < 0.4 {
        let mid = 0.5 * (lo + hi);
        (lo, hi) = (mid - 0.2, mid + 0.2);
    }
    (lo, hi)
}

/// A spring drawn as a zig-zag from `start` to `end` (seat frame x, z) in the plane y = `y`.
fn zig_zag(start: [f64; 2], end: [f64; 2], y: f64) -> Vec<[f32; 3]> {
    let axis = [end[0] - start[0], end[1] - start[1]];
    let len = axis[0].hypot(axis[1]).max(1e-9);
    let side = [-axis[1] / len * SPRING_WIDTH, axis[0] / len * SPRING_WIDTH];
    let y = y as f32;
    let point = |t: f64, w: f64| {
        [
            (start[0] + t * axis[0] + w * side[0]) as f32,
            y,
            (start[1] + t * axis[1] + w * side[1]) as f32,
        ]
    };
    let mut pts = vec![point(0.0, 0.0), point(0.15, 0.0)];
    let teeth = 2 * SPRING_TEETH;
    for i in 0..teeth {
        let t = 0.15 + 0.7 * (i as f64 + 0.5) / teeth as f64;
        pts.push(point(t, if i % 2 == 0 { 1.0 } else { -1.0 }));
    }
    pts.extend([point(0.85, 0.0), point(1.0, 0.0)]);
    pts
}

/// Transform3D columns of body or support frames: translation (x, 0, z), pitch about +y.
fn transforms(poses: Vec<Pose2>) -> Result<Vec<SerializedComponentColumn>, RecordingStreamError> {
    Ok(Transform3D::update_fields()
        .with_many_translation(poses.iter().map(|p| [p.x as f32, 0.0, p.z as f32]))
        .with_many_quaternion(poses.iter().map(|p| rotation(0.0, p.pitch)))
        .columns_of_unit_batches()?
        .collect())
}

/// One body's URDF visuals, static in its frame: boxes, cylinders (along the visual frame's z) and
/// spheres, with their roll and pitch.
fn log_visuals(
    rec: &RecordingStream,
    body: &str,
    visuals: &[crate::model::Visual],
) -> Result<(), RecordingStreamError> {
    let mut boxes = Shapes::default();
    let mut cylinders = Shapes::default();
    let mut spheres = Shapes::default();
    for v in visuals {
        let centre = [v.origin.x as f32, v.y as f32, v.origin.z as f32];
        let rot = rotation(v.roll, v.origin.pitch);
        let colour = v.rgba.map_or(Color::from_rgb(170, 170, 170), |c| {
            let b = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
            Color::from_unmultiplied_rgba(b(c[0]), b(c[1]), b(c[2]), b(c[3]))
        });
        match v.geometry {
            Geometry::Box(s) => boxes.push(centre, rot, colour, [s[0], s[1], s[2]]),
            Geometry::Cylinder { radius, length } => {
                cylinders.push(centre, rot, colour, [radius, radius, length])
            }
            Geometry::Sphere(r) => spheres.push(centre, rot, colour, [r, r, r]),
        }
    }
    if !boxes.is_empty() {
        let half: Vec<[f32; 3]> = boxes.size.iter().map(|s| s.map(|x| 0.5 * x)).collect();
        rec.log_static(
            entity(&["world", "body", body, "boxes"]),
            &Boxes3D::from_centers_and_half_sizes(boxes.centre, half)
                .with_quaternions(boxes.rot)
                .with_colors(boxes.colour)
                .with_fill_mode(FillMode::Solid),
        )?;
    }
    if !cylinders.is_empty() {
        rec.log_static(
            entity(&["world", "body", body, "cylinders"]),
            &Cylinders3D::from_lengths_and_radii(
                cylinders.size.iter().map(|s| s[2]),
                cylinders.size.iter().map(|s| s[0]),
            )
            .with_centers(cylinders.centre)
            .with_quaternions(cylinders.rot)
            .with_colors(cylinders.colour)
            .with_fill_mode(FillMode::Solid),
        )?;
    }
    if !spheres.is_empty() {
        rec.log_static(
            entity(&["world", "body", body, "spheres"]),
            &Ellipsoids3D::from_centers_and_half_sizes(spheres.centre, spheres.size)
                .with_quaternions(spheres.rot)
                .with_colors(spheres.colour)
                .with_fill_mode(FillMode::Solid),
        )?;
    }
    Ok(())
}

/// The points of colour scales: a title, then each (colour, label) entry one step lower.
#[derive(Default)]
pub(super) struct Swatches {
    positions: Vec<[f32; 3]>,
    colours: Vec<Color>,
    radii: Vec<f32>,
    labels: Vec<String>,
}

impl Swatches {
    /// `scale` as a column from `[x, z]` down in the plane y = `y`, its swatches and spacing `size`
    /// times SWATCH_RADIUS and SWATCH_STEP.
    pub(super) fn add(&mut self, [x, z]: [f64; 2], y: f64, size: f64, scale: &ColourScale) {
        let step = SWATCH_STEP * size;
        let at = |i: usize| [x as f32, y as f32, (z - step * i as f64) as f32];
        // The title (two lines) one step higher than a one-line label, clear of the first swatch.
        self.positions.push([x as f32, y as f32, (z + step) as f32]);
        self.colours.push(Color::from_rgb(235, 235, 235));
        self.radii.push(0.001f32);
        self.labels.push(scale.title.clone());
        for (i, (colour, label)) in scale.entries.iter().enumerate() {
            self.positions.push(at(i + 1));
            self.colours.push(*colour);
            self.radii.push(SWATCH_RADIUS * size as f32);
            self.labels.push(label.clone());
        }
    }

    pub(super) fn points(self) -> Points3D {
        Points3D::new(self.positions)
            .with_colors(self.colours)
            .with_radii(self.radii)
            .with_labels(self.labels)
            .with_show_labels(true)
    }
}

/// Shapes of one kind on one body.
#[derive(Default)]
struct Shapes {
    centre: Vec<[f32; 3]>,
    rot: Vec<Quaternion>,
    colour: Vec<Color>,
    size: Vec<[f32; 3]>,
}

impl Shapes {
    fn push(&mut self, centre: [f32; 3], rot: Quaternion, colour: Color, size: [f64; 3]) {
        self.centre.push(centre);
        self.rot.push(rot);
        self.colour.push(colour);
        self.size.push(size.map(|x| x as f32));
    }

    fn is_empty(&self) -> bool {
        self.centre.is_empty()
    }
}
