//! What an assembly's recording (a vehicle with its occupant, `seatdyn ride`) draws beyond a posture's:
//! two views, the whole ride and the occupant on its seat framed close, each with the colour scale of its
//! own part, and the occupant's sensor labels as a column behind its back joined to the sensors by leader
//! lines, shown in the occupant's view only. Framed on the whole vehicle, an occupant is a few centimetres
//! on screen and its sensors' labels, drawn at a fixed size, would cover each other.

use rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D;
use rerun::log::TimeColumn;
use rerun::{LineStrips3D, Points3D, RecordingStream, RecordingStreamError};

use super::framing::{pixels_per_metre, side_eye, spread};
use super::scene::{Part, Scene, Swatches};
use super::style::{entity, rgb, ColourScale, LINE_RADIUS, SWATCH_STEP};
use crate::mechanics::Placement;

/// The occupant's view in a 1600×1000 window (px), as the blueprint shares the window out (its title bar,
/// the viewer's top bar and time panel taken off).
pub(super) const OCCUPANT_VIEW_PX: [f64; 2] = [670.0, 480.0];
/// The whole ride's view in that window (px).
pub(super) const RIDE_VIEW_PX: [f64; 2] = [960.0, 310.0];
/// A label's size on screen (rerun 0.36's default font, seen in screenshots): per character and the
/// padding of its box, and a row (its box's height and a little).
const LABEL_CHAR_PX: f64 = 11.0;
const LABEL_PAD_PX: f64 = 16.0;
const LABEL_ROW_PX: f64 = 32.0;
/// Room between the occupant (and its backrest) and its label column, and between it and its colour
/// scale's widest label (px).
const GAP_PX: f64 = 24.0;
/// The widest line of a colour scale (`|normal force|`, `lifted off`), characters.
const SCALE_CHARS: f64 = 14.0;
/// The colour of the sensors and their labels and leader lines (as `world/sensors`).
const SENSOR_GREEN: [u8; 3] = [20, 170, 60];

/// Where each label of the occupant's column is: (sensor, its name, the label's offset from the sensor
/// at equilibrium (x, z, m), where its leader line ends: the label's near edge, as an offset too).
pub(super) struct LabelColumn(Vec<(usize, String, [f64; 2], [f64; 2])>);

/// The occupant's view laid out at its scale: the label column, the colour scale's start and size, and
/// the box its eye frames.
pub(super) struct OccupantView {
    pub(super) column: LabelColumn,
    scale_origin: [f64; 2],
    scale_size: f64,
    framed: [f64; 4],
}

impl Scene<'_> {
    /// The occupant's view: labels and colour scale sized for the pixels per metre its framing gives
    /// (which depends on how wide they are: a few rounds of laying out and framing agree to well under a
    /// pixel).
    pub(super) fn occupant_view(&self) -> OccupantView {
        let body = self.bounds_of(Some(Part::Occupant));
        let mut px = pixels_per_metre([body[2] - body[0], body[3] - body[1]], OCCUPANT_VIEW_PX);
        for _ in 0..6 {
            let [x0, z0, x1, z1] = self.occupant_layout(body, px).framed;
            px = pixels_per_metre([x1 - x0, z1 - z0], OCCUPANT_VIEW_PX);
        }
        self.occupant_layout(body, px)
    }

    /// The occupant's view at `px` pixels per metre around the occupant's box `body`: the label column
    /// behind it, the colour scale in front of its bodies (over the floor's slab, which reaches further
    /// forward low down), the box around all three.
    fn occupant_layout(&self, body: [f64; 4], px: f64) -> OccupantView {
        let m = 1.0 / px;
        let half_width = |chars: f64| 0.5 * (chars * LABEL_CHAR_PX + LABEL_PAD_PX) * m;
        let column = self.occupant_label_column(body[0] - GAP_PX * m, half_width, LABEL_ROW_PX * m);
        let scale_size = LABEL_ROW_PX * m / SWATCH_STEP;
        let step = SWATCH_STEP * scale_size;
        let scale_half = half_width(SCALE_CHARS);
        let front = self.bodies_front(Part::Occupant).min(body[2]);
        let scale_origin = [front + GAP_PX * m + scale_half, body[3]];
        // Labels are written below their points: the scale's title from one step above its origin, its
        // last label a row below the sixth swatch.
        let mut framed = [
            body[0],
            body[1].min(scale_origin[1] - 7.5 * step),
            body[2].max(scale_origin[0] + scale_half),
            body[3].max(scale_origin[1] + 1.25 * step),
        ];
        let p = self.equilibrium_placement();
        let sensors = &self.model().sensors;
        for (s, name, label, _) in &column.0 {
            let [x, z] = p.bodies[sensors[*s].at.body].apply(sensors[*s].at.point);
            framed[0] = framed[0].min(x + label[0] - half_width(name.chars().count() as f64));
            framed[1] = framed[1].min(z + label[1] - 1.25 * LABEL_ROW_PX * m);
            framed[3] = framed[3].max(z + label[1]);
        }
        OccupantView {
            column,
            scale_origin,
            scale_size,
            framed,
        }
    }

    /// The labels of the sensors in the occupant's view (its own and those on the surfaces it sits on): a
    /// column whose right edge is at `right`, each at its sensor's height unless that would bring it
    /// closer than `row` to another (then spread); `half_width(characters)` is a label's half width.
    fn occupant_label_column(
        &self,
        right: f64,
        half_width: impl Fn(f64) -> f64,
        row: f64,
    ) -> LabelColumn {
        let sensors = &self.model().sensors;
        let p = self.equilibrium_placement();
        let chosen: Vec<usize> = (0..sensors.len())
            .filter(|&s| self.sensor_part(s) == Part::Occupant || self.on_mounted_surface(s))
            .collect();
        let at: Vec<[f64; 2]> = chosen
            .iter()
            .map(|&s| p.bodies[sensors[s].at.body].apply(sensors[s].at.point))
            .collect();
        let heights = spread(&at.iter().map(|a| a[1]).collect::<Vec<_>>(), row);
        let chars = |s: usize| sensors[s].name.chars().count() as f64;
        let widest = chosen
            .iter()
            .map(|&s| half_width(chars(s)))
            .fold(0.0, f64::max);
        let x = right - widest;
        LabelColumn(
            chosen
                .iter()
                .zip(at.iter().zip(heights))
                .map(|(&s, (a, z))| {
                    // rerun writes a point's label below the point: the anchor half a row above the
                    // label's middle, where the leader line ends.
                    let label = [x - a[0], z + 0.5 * row - a[1]];
                    let edge = [label[0] + half_width(chars(s)), z - a[1]];
                    (s, sensors[s].name.clone(), label, edge)
                })
                .collect(),
        )
    }

    /// Whether sensor `s` is at the origin of a surface the occupant sits or rests its feet on (the floor
    /// sensor of an assembly, on the vehicle body): in the occupant's view, so labelled in its column.
    fn on_mounted_surface(&self, s: usize) -> bool {
        let at = &self.model().sensors[s].at;
        self.model().mounting.as_ref().is_some_and(|m| {
            m.surfaces.iter().any(|f| {
                f.body == at.body && (f.frame.x - at.point[0]).hypot(f.frame.z - at.point[1]) < 1e-9
            })
        })
    }

    /// The label column's static part: `world/sensor_labels` (the names) and its leader lines' look.
    pub(super) fn log_label_column(
        &self,
        rec: &RecordingStream,
        column: &LabelColumn,
    ) -> Result<(), RecordingStreamError> {
        rec.log_static(
            "world/sensor_labels",
            &Points3D::update_fields()
                .with_labels(column.0.iter().map(|c| c.1.clone()))
                .with_radii([0.001f32])
                .with_colors([rgb(SENSOR_GREEN)])
                .with_show_labels(true),
        )?;
        rec.log_static(
            "world/sensor_labels/leaders",
            &LineStrips3D::update_fields()
                .with_radii([0.4 * LINE_RADIUS])
                .with_colors([rgb(SENSOR_GREEN)])
                .with_show_labels(false),
        )
    }

    /// The labels and their leader lines, moving with their sensors, one row per instant.
    pub(super) fn log_label_column_motion(
        &self,
        rec: &RecordingStream,
        index: &dyn Fn() -> Vec<TimeColumn>,
        placements: &[Placement],
        column: &LabelColumn,
    ) -> Result<(), RecordingStreamError> {
        let sensors = &self.model().sensors;
        let y = self.side_y as f32;
        let point = |[x, z]: [f64; 2]| [x as f32, y, z as f32];
        let (mut labels, mut leaders) = (Vec::new(), Vec::new());
        for p in placements {
            for (s, _, label, edge) in &column.0 {
                let [x, z] = p.bodies[sensors[*s].at.body].apply(sensors[*s].at.point);
                labels.push(point([x + label[0], z + label[1]]));
                leaders.push(vec![point([x, z]), point([x + edge[0], z + edge[1]])]);
            }
        }
        let n = column.0.len();
        let columns: Vec<_> = Points3D::update_fields()
            .with_positions(labels)
            .columns(std::iter::repeat_n(n, placements.len()))?
            .collect();
        rec.send_columns("world/sensor_labels", index(), columns)?;
        let columns: Vec<_> = LineStrips3D::update_fields()
            .with_strips(leaders)
            .columns(std::iter::repeat_n(n, placements.len()))?
            .collect();
        rec.send_columns("world/sensor_labels/leaders", index(), columns)
    }

    /// Each part's colour scale (`scales[k]` of `parts[k]`), static, at `world/colour_scale/<part>`: the
    /// vehicle's right of the whole drawing at the whole view's scale, the occupant's in front of the
    /// occupant at its view's.
    pub(super) fn log_part_colour_scales(
        &self,
        rec: &RecordingStream,
        (parts, scales): (&[Part], &[ColourScale]),
        occupant: &OccupantView,
    ) -> Result<(), RecordingStreamError> {
        for (part, scale) in parts.iter().zip(scales) {
            let (origin, size) = match part {
                Part::Occupant => (occupant.scale_origin, occupant.scale_size),
                Part::Vehicle | Part::Whole => self.vehicle_scale_origin(),
            };
            let mut swatches = Swatches::default();
            swatches.add(origin, self.side_y, size, scale);
            rec.log_static(
                entity(&["world", "colour_scale", part.label()]),
                &swatches.points(),
            )?;
        }
        Ok(())
    }

    /// Where the vehicle's colour scale starts (its title above) and how large it is drawn: right of the
    /// whole drawing, at the size a posture's scale has in a scene as wide (`label_scale`).
    fn vehicle_scale_origin(&self) -> ([f64; 2], f64) {
        let size = self.label_scale();
        ([self.bounds[2] + 0.25 * size, self.bounds[3]], size)
    }

    /// The eye of the whole ride's view: the vehicle, its road and the vehicle's colour scale (its title
    /// above, its last label below; labels are written below their points).
    pub(super) fn ride_eye(&self) -> EyeControls3D {
        let (origin, size) = self.vehicle_scale_origin();
        let step = SWATCH_STEP * size;
        let [x0, z0, x1, z1] = self.bounds;
        let framed = [
            x0,
            z0.min(origin[1] - 7.5 * step),
            x1.max(origin[0] + 0.45 * size),
            z1.max(origin[1] + 1.25 * step),
        ];
        side_eye(framed, self.side_y, RIDE_VIEW_PX[0] / RIDE_VIEW_PX[1])
    }

    /// The eye of the occupant's view.
    pub(super) fn occupant_eye(&self, view: &OccupantView) -> EyeControls3D {
        side_eye(
            view.framed,
            self.side_y,
            OCCUPANT_VIEW_PX[0] / OCCUPANT_VIEW_PX[1],
        )
    }
}
