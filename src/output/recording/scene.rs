//! The static drawing of a model in a recording (bodies, supports, couplings drawn as springs, sensors,
//! the colour scale) and how its motion is logged.

use super::*;

/// The static drawing of a model and how to log its motion.
pub(super) struct Scene<'a> {
    pub(super) sys: &'a System,
    /// y of the plane the couplings, sensors and colour scale are drawn in: beside the body on its right
    /// (−y), between the body and the side camera.
    pub(super) side_y: f64,
    /// Half the width of the support slabs (m): the body's half width and a little.
    pub(super) slab_half_width: f64,
    /// Bounding box of the drawing at equilibrium in the sagittal plane: [x_min, z_min, x_max, z_max].
    pub(super) bounds: [f64; 4],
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
        };
        scene.bounds = scene.equilibrium_bounds();
        scene
    }

    pub(super) fn model(&self) -> &Model {
        &self.sys.model
    }

    /// The sagittal-plane box around the body visuals and the support slabs at equilibrium.
    pub(super) fn equilibrium_bounds(&self) -> [f64; 4] {
        let u = vec![0.0; self.model().inputs.len()];
        let p = self.sys.placement(&self.sys.equilibrium, &u);
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut add = |[x, z]: [f64; 2], r: f64| {
            b = [
                b[0].min(x - r),
                b[1].min(z - r),
                b[2].max(x + r),
                b[3].max(z + r),
            ];
        };
        for (body, pose) in self.model().bodies.iter().zip(&p.bodies) {
            for v in &body.visuals {
                let r = match v.geometry {
                    Geometry::Box(s) => 0.5 * s[0].hypot(s[2]),
                    Geometry::Cylinder { radius, length } => radius.hypot(0.5 * length),
                    Geometry::Sphere(r) => r,
                };
                add(pose.apply([v.origin.x, v.origin.z]), r);
            }
        }
        for (s, pose) in p.supports.iter().enumerate() {
            let (x0, x1) = self.support_extent(s);
            add(pose.apply([x0, 0.0]), SLAB);
            add(pose.apply([x1, 0.0]), SLAB);
        }
        if !b[0].is_finite() {
            return [-0.5, 0.0, 0.5, 1.0];
        }
        b
    }

    /// Where the colour scale is drawn: a column in front of the body (+x), from its top down.
    pub(super) fn scale_origin(&self) -> [f64; 2] {
        [self.bounds[2] + 0.25, self.bounds[3]]
    }

    /// An orbit eye on the −y side looking at the sagittal plane (+y into the screen, z up), far enough
    /// to frame the body, its supports and the colour scale.
    pub(super) fn side_camera(&self) -> EyeControls3D {
        let [x0, z0, x1, z1] = self.bounds;
        let x1 = x1 + 0.5; // the colour scale and its labels
        let (cx, cz) = (0.5 * (x0 + x1), 0.5 * (z0 + z1));
        let distance = 1.05 * (x1 - x0).max(z1 - z0) + 0.2;
        EyeControls3D::new()
            .with_kind(Eye3DKind::Orbital)
            .with_position([cx as f32, (self.side_y - distance) as f32, cz as f32])
            .with_look_target([cx as f32, 0.0, cz as f32])
            .with_eye_up([0.0f32, 0.0, 1.0])
    }

    /// View coordinates, body visuals, support slabs, sensor labels, coupling names.
    pub(super) fn log_static(
        &self,
        rec: &RecordingStream,
    ) -> Result<(), rerun::RecordingStreamError> {
        rec.log_static("world", &ViewCoordinates::FLU())?;
        for body in &self.model().bodies {
            let mut boxes = Shapes::default();
            let mut cylinders = Shapes::default();
            let mut spheres = Shapes::default();
            for v in &body.visuals {
                let centre = [v.origin.x as f32, v.y as f32, v.origin.z as f32];
                let rot = pitch(v.origin.pitch);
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
                    entity(&["world", "body", &body.name, "boxes"]),
                    &Boxes3D::from_centers_and_half_sizes(boxes.centre, half)
                        .with_rotation_axis_angles(boxes.rot)
                        .with_colors(boxes.colour)
                        .with_fill_mode(FillMode::Solid),
                )?;
            }
            if !cylinders.is_empty() {
                rec.log_static(
                    entity(&["world", "body", &body.name, "cylinders"]),
                    &Cylinders3D::from_lengths_and_radii(
                        cylinders.size.iter().map(|s| s[2]),
                        cylinders.size.iter().map(|s| s[0]),
                    )
                    .with_centers(cylinders.centre)
                    .with_rotation_axis_angles(cylinders.rot)
                    .with_colors(cylinders.colour)
                    .with_fill_mode(FillMode::Solid),
                )?;
            }
            if !spheres.is_empty() {
                rec.log_static(
                    entity(&["world", "body", &body.name, "spheres"]),
                    &Ellipsoids3D::from_centers_and_half_sizes(spheres.centre, spheres.size)
                        .with_rotation_axis_angles(spheres.rot)
                        .with_colors(spheres.colour)
                        .with_fill_mode(FillMode::Solid),
                )?;
            }
        }
        for (s, support) in self.model().supports.iter().enumerate() {
            let (x0, x1) = self.support_extent(s);
            rec.log_static(
                entity(&["world", "supports", &support.name, "surface"]),
                &Boxes3D::from_centers_and_half_sizes(
                    [[(0.5 * (x0 + x1)) as f32, 0.0, (-0.5 * SLAB) as f32]],
                    [[
                        (0.5 * (x1 - x0)) as f32,
                        self.slab_half_width as f32,
                        (0.5 * SLAB) as f32,
                    ]],
                )
                // translucent, so a backrest or wheel does not hide the body when the view is turned
                .with_colors([Color::from_unmultiplied_rgba(150, 140, 125, 110)])
                .with_fill_mode(FillMode::Solid)
                .with_labels([support.name.clone()])
                .with_show_labels(false),
            )?;
        }
        let sensors = &self.model().sensors;
        if !sensors.is_empty() {
            rec.log_static(
                "world/sensors",
                &Points3D::update_fields()
                    .with_labels(sensors.iter().map(|s| s.name.clone()))
                    .with_radii([SENSOR_RADIUS])
                    .with_colors([Color::from_rgb(20, 170, 60)])
                    .with_show_labels(true),
            )?;
        }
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

    /// The colour scale (at the current time, or static when no time is set): labelled swatches in a
    /// column beside the body, the title on top.
    pub(super) fn log_colour_scale(
        &self,
        rec: &RecordingStream,
        scale: &ColourScale,
    ) -> Result<(), rerun::RecordingStreamError> {
        let [x, z] = self.scale_origin();
        let y = self.side_y as f32;
        let at = |i: usize| [x as f32, y, (z - SWATCH_STEP * i as f64) as f32];
        let mut positions = vec![at(0)];
        let mut colours = vec![Color::from_rgb(235, 235, 235)];
        let mut radii = vec![0.001f32];
        let mut labels = vec![scale.title.clone()];
        for (i, (colour, label)) in scale.entries.iter().enumerate() {
            positions.push(at(i + 1));
            colours.push(*colour);
            radii.push(SWATCH_RADIUS);
            labels.push(label.clone());
        }
        let points = Points3D::new(positions)
            .with_colors(colours)
            .with_radii(radii)
            .with_labels(labels)
            .with_show_labels(true);
        if rec.now().is_empty() {
            rec.log_static("world/colour_scale", &points)
        } else {
            rec.log("world/colour_scale", &points)
        }
    }

    /// x range (support frame) of a support's slab: the coupling points on it ± 0.15 m, at least 0.4 m.
    pub(super) fn support_extent(&self, s: usize) -> (f64, f64) {
        let xs: Vec<f64> = self
            .sys
            .couplings
            .iter()
            .filter_map(|c| match c.end {
                ResolvedEnd::Support { support, point } if support == s => Some(point[0]),
                _ => None,
            })
            .collect();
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

    /// A point above the highest body frame at equilibrium, for labels.
    pub(super) fn label_point(&self) -> [f32; 3] {
        let x = 0.5 * (self.bounds[0] + self.bounds[2]);
        [x as f32, self.side_y as f32, (self.bounds[3] + 0.08) as f32]
    }

    /// The pitch of coupling `c`'s `b` frame (its z axis is the contact normal n).
    pub(super) fn end_pitch(&self, p: &Placement, c: usize) -> f64 {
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
    pub(super) fn spring(&self, p: &Placement, c: usize) -> Vec<[f32; 3]> {
        let (a, b) = p.couplings[c];
        let n = Rot2::new(self.end_pitch(p, c)).z_axis();
        let start = [b[0] - SPRING_LENGTH * n.x(), b[1] - SPRING_LENGTH * n.z()];
        let axis = [a[0] - start[0], a[1] - start[1]];
        let len = axis[0].hypot(axis[1]).max(1e-9);
        let side = [-axis[1] / len * SPRING_WIDTH, axis[0] / len * SPRING_WIDTH];
        let y = self.side_y as f32;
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

    /// Body and support transforms, springs, force arrows, tension labels and sensor points, one row per
    /// instant.
    pub(super) fn log_motion(
        &self,
        rec: &RecordingStream,
        index: &dyn Fn() -> Vec<TimeColumn>,
        placements: &[Placement],
        looks: &[Vec<Look>],
    ) -> Result<(), rerun::RecordingStreamError> {
        let model = self.model();
        let transforms = |poses: Vec<Pose2>| -> Result<Vec<SerializedComponentColumn>, _> {
            Transform3D::update_fields()
                .with_many_translation(poses.iter().map(|p| [p.x as f32, 0.0, p.z as f32]))
                .with_many_rotation_axis_angle(poses.iter().map(|p| pitch(p.pitch)))
                .columns_of_unit_batches()
                .map(|c| c.collect::<Vec<_>>())
        };
        for (b, body) in model.bodies.iter().enumerate() {
            let columns = transforms(placements.iter().map(|p| p.bodies[b]).collect())?;
            rec.send_columns(entity(&["world", "body", &body.name]), index(), columns)?;
        }
        for (s, support) in model.supports.iter().enumerate() {
            let columns = transforms(placements.iter().map(|p| p.supports[s]).collect())?;
            rec.send_columns(
                entity(&["world", "supports", &support.name]),
                index(),
                columns,
            )?;
        }

        let y = self.side_y as f32;
        for (c, coupling) in model.couplings.iter().enumerate() {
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
                let at = [a[0] as f32, y, a[1] as f32];
                arrows.push(usize::from(look.arrow.is_some()));
                if let Some(v) = look.arrow {
                    origins.push(at);
                    vectors.push([v[0] as f32, 0.0, v[1] as f32]);
                    arrow_colours.push(look.arrow_colour);
                }
                tensions.push(usize::from(look.tension));
                if look.tension {
                    tension_at.push(at);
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
            rec.send_columns(
                path.join(&EntityPath::from_single_string("force")),
                index(),
                columns,
            )?;
            if !tension_at.is_empty() {
                let n = tension_at.len();
                let label = format!("{}: {TENSION_LABEL}", coupling.name);
                let columns: Vec<_> = Points3D::update_fields()
                    .with_positions(tension_at)
                    .with_labels(std::iter::repeat_n(label, n))
                    .columns(tensions)?
                    .collect();
                rec.send_columns(
                    path.join(&EntityPath::from_single_string("tension")),
                    index(),
                    columns,
                )?;
            }
        }

        let sensors = &model.sensors;
        if !sensors.is_empty() {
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
            rec.send_columns("world/sensors", index(), columns)?;
        }
        Ok(())
    }

    pub(super) fn legend(&self, modes: bool) -> String {
        let colours = if modes {
            format!(
                "Couplings in the linear mode: static preload plus the change linearised about the \
                 equilibrium (stiffness and damping, contacts kept closed). Arrows (yellow): that force on \
                 the body, the largest of each mode {ARROW_LENGTH} m long. Spring colour: the change of the \
                 normal force, red where the contact presses harder, blue where it unloads (scale per mode, \
                 drawn beside the body). A one-sided contact whose linear force would pull is grey and \
                 labelled \"{TENSION_LABEL}\", with no arrow: the linear mode keeps it closed, the \
                 nonlinear body would lift off."
            )
        } else {
            format!(
                "Arrows: the forces of the couplings on the body (the largest of the recording \
                 {ARROW_LENGTH} m long). Colour of springs and arrows: |normal force| from blue (0) to red \
                 (the largest of the recording), grey: a one-sided contact lifted off; the scale is drawn \
                 beside the body."
            )
        };
        format!(
            "**Drawing.** Seen from the body's right (−y). Bodies are the URDF visuals; supports are thin \
             translucent slabs under their surfaces. Each coupling is a spring from {SPRING_LENGTH} m behind \
             its support surface to its body point, drawn with the sensors (green) in the plane \
             y = {:.2} m beside the body (x and z exact). {colours}\n",
            self.side_y
        )
    }
}

/// Shapes of one kind on one body.
#[derive(Default)]
pub(super) struct Shapes {
    pub(super) centre: Vec<[f32; 3]>,
    pub(super) rot: Vec<RotationAxisAngle>,
    pub(super) colour: Vec<Color>,
    pub(super) size: Vec<[f32; 3]>,
}

impl Shapes {
    pub(super) fn push(
        &mut self,
        centre: [f32; 3],
        rot: RotationAxisAngle,
        colour: Color,
        size: [f64; 3],
    ) {
        self.centre.push(centre);
        self.rot.push(rot);
        self.colour.push(colour);
        self.size.push(size.map(|x| x as f32));
    }

    pub(super) fn is_empty(&self) -> bool {
        self.centre.is_empty()
    }
}

/// A pitch about +y (positive tips +z towards +x, the right-handed rotation about +y).
pub(super) fn pitch(theta: f64) -> RotationAxisAngle {
    RotationAxisAngle::new([0.0f32, 1.0, 0.0], Angle::from_radians(theta as f32))
}

pub(super) const BLUE: [f64; 3] = [40.0, 90.0, 230.0];
pub(super) const RED: [f64; 3] = [230.0, 40.0, 40.0];
pub(super) const PALE: [f64; 3] = [225.0, 225.0, 225.0];

pub(super) fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> Color {
    let m = |i: usize| (a[i] + (b[i] - a[i]) * t.clamp(0.0, 1.0)).round() as u8;
    Color::from_rgb(m(0), m(1), m(2))
}

/// Blue (no force) to red (`max`).
pub(super) fn magnitude_colour(magnitude: f64, max: f64) -> Color {
    mix(BLUE, RED, if max > 0.0 { magnitude / max } else { 0.0 })
}

/// A change of normal force: red (−`max`, presses harder) through pale (0) to blue (+`max`, unloads).
pub(super) fn change_colour(change: f64, max: f64) -> Color {
    let t = if max > 0.0 { change / max } else { 0.0 };
    if t < 0.0 {
        mix(PALE, RED, -t)
    } else {
        mix(PALE, BLUE, t)
    }
}
