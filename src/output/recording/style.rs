//! How recordings draw: sizes, colours and colour scales, the timelines and application ids, and the
//! small helpers every part of a recording shares (entity paths, rotations).

use rerun::{Color, EntityPath, EntityPathPart, Quaternion};

/// The timeline every recording is on (seconds of simulated time).
pub const SIM_TIME: &str = "sim_time";
/// The frame-number timeline of mode recordings (equal playback time per mode).
pub const FRAME: &str = "frame";
/// Rerun application id of trajectory recordings (the viewer keeps one blueprint per application).
pub const SIMULATION_APP_ID: &str = "seatdyn-simulation";
/// Rerun application id of mode recordings.
pub const MODES_APP_ID: &str = "seatdyn-modes";
/// The state a one-sided contact is labelled with where a linear mode puts it in tension.
pub const TENSION_LABEL: &str = "in tension (lift-off in the nonlinear body)";
/// The most frames per simulated second a trajectory recording keeps by default (`--record-rate`):
/// a viewer plays no more, and a recording at the step rate is larger than the simulation's CSV.
pub const DEFAULT_FRAME_RATE_HZ: f64 = 100.0;

/// Length (m) at which the largest force of a recording (trajectories) or of a mode (modes) is drawn.
pub(super) const ARROW_LENGTH: f64 = 0.25;
/// Thickness of the support slabs (m).
pub(super) const SLAB: f64 = 0.02;
/// Radius of the spring lines (m).
pub(super) const LINE_RADIUS: f32 = 0.004;
/// Radius of the sensor points (m).
pub(super) const SENSOR_RADIUS: f32 = 0.012;
/// Drawn length of a coupling's spring: from this far behind its `b` surface to the body point (m).
pub(super) const SPRING_LENGTH: f64 = 0.09;
/// Half the width of the spring's zig-zag (m).
pub(super) const SPRING_WIDTH: f64 = 0.022;
/// Zig-zag teeth per spring.
pub(super) const SPRING_TEETH: usize = 4;
/// Radius of the colour-scale swatches (m) and their spacing (m).
pub(super) const SWATCH_RADIUS: f32 = 0.02;
pub(super) const SWATCH_STEP: f64 = 0.09;
/// Height of one legend row of a time-series view (points, rerun 0.36 default font).
pub(super) const LEGEND_ROW: f64 = 22.0;
/// Colour of a one-sided contact lifted off (trajectories) or in tension (modes).
pub(super) const GREY: [u8; 3] = [150, 150, 150];
/// Colour of the arrows of a modes recording (the mode's force change on the body).
pub(super) const MODE_ARROW: [u8; 3] = [250, 200, 40];
/// Colour of springs that carry no force in the samples (a seat suspension's joint spring).
pub(super) const JOINT_SPRING: [u8; 3] = [90, 90, 90];
/// Colour of the road profile line.
pub(super) const ROAD: [u8; 3] = [110, 80, 50];
/// Series colours of one plot, in order (Tableau 10: distinct on a dark background).
pub(super) const PALETTE: [[u8; 3]; 10] = [
    [78, 121, 167],
    [242, 142, 43],
    [225, 87, 89],
    [118, 183, 178],
    [89, 161, 79],
    [237, 201, 72],
    [176, 122, 161],
    [255, 157, 167],
    [156, 117, 95],
    [186, 176, 172],
];

const BLUE: [f64; 3] = [40.0, 90.0, 230.0];
const RED: [f64; 3] = [230.0, 40.0, 40.0];
const PALE: [f64; 3] = [225.0, 225.0, 225.0];

pub(super) fn rgb([r, g, b]: [u8; 3]) -> Color {
    Color::from_rgb(r, g, b)
}

fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> Color {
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

/// The rotation of a URDF visual or a body: roll about x, then pitch about +y (URDF's rpy with no yaw:
/// R = R_y(pitch)·R_x(roll); positive pitch tips +z towards +x).
pub(super) fn rotation(roll: f64, pitch: f64) -> Quaternion {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    Quaternion::from_xyzw([
        (cp * sr) as f32,
        (sp * cr) as f32,
        (-sp * sr) as f32,
        (cp * cr) as f32,
    ])
}

/// An entity path from unescaped parts (names from the model files may hold any character).
pub(super) fn entity(parts: &[&str]) -> EntityPath {
    EntityPath::new(parts.iter().map(|p| EntityPathPart::new(*p)).collect())
}

/// A colour scale drawn in the 3-D view: a title and (colour, label) entries.
pub(super) struct ColourScale {
    pub(super) title: String,
    pub(super) entries: Vec<(Color, String)>,
}

/// |normal force| from 0 (blue) to `max` (red) in five steps, and grey for `grey`; `what` names the
/// couplings it colours (e.g. "occupant contacts"), empty for all.
pub(super) fn magnitude_scale(max: f64, grey: &str, what: &str) -> ColourScale {
    let mut entries: Vec<(Color, String)> = (0..5)
        .rev()
        .map(|i| {
            let f = max * i as f64 / 4.0;
            (magnitude_colour(f, max), format!("{f:.0} N"))
        })
        .collect();
    entries.push((rgb(GREY), grey.to_string()));
    let title = if what.is_empty() {
        "|normal force|".to_string()
    } else {
        format!("{what}: |normal force|")
    };
    ColourScale { title, entries }
}

/// Δ normal force of a mode from −`max` (presses harder, red) to +`max` (unloads, blue), grey in tension.
pub(super) fn change_scale(max: f64, max_arrow: f64) -> ColourScale {
    let entries = vec![
        (
            change_colour(-max, max),
            format!("{max:.1} N more pressure"),
        ),
        (
            change_colour(-0.5 * max, max),
            format!("{:.1} N", 0.5 * max),
        ),
        (change_colour(0.0, max), "0 N".to_string()),
        (change_colour(0.5 * max, max), format!("{:.1} N", 0.5 * max)),
        (change_colour(max, max), format!("{max:.1} N unloads")),
        (rgb(GREY), TENSION_LABEL.to_string()),
    ];
    ColourScale {
        title: format!(
            "spring: Δ normal force in this mode (arrow {ARROW_LENGTH} m = {max_arrow:.0} N)"
        ),
        entries,
    }
}

/// How one coupling is drawn at one instant.
#[derive(Debug, Clone, Copy)]
pub(super) struct Look {
    /// Colour of the spring and its arrow.
    pub(super) colour: Color,
    /// The arrow on the body (seat-frame x, z, m as drawn), if any.
    pub(super) arrow: Option<[f64; 2]>,
    /// Colour of the arrow.
    pub(super) arrow_colour: Color,
    /// A one-sided contact the linear mode puts in tension (labelled).
    pub(super) tension: bool,
}

impl Look {
    /// An arrow `force` (N) drawn so that `largest` is ARROW_LENGTH long.
    pub(super) fn new(colour: Color, force: Option<[f64; 2]>, largest: f64, tension: bool) -> Look {
        let k = ARROW_LENGTH / largest.max(1e-12);
        Look {
            colour,
            arrow: force.map(|f| f.map(|x| x * k)),
            arrow_colour: colour,
            tension,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_run_from_blue_to_red_and_changes_diverge_from_pale() {
        assert_eq!(magnitude_colour(0.0, 10.0), Color::from_rgb(40, 90, 230));
        assert_eq!(magnitude_colour(10.0, 10.0), Color::from_rgb(230, 40, 40));
        assert_eq!(magnitude_colour(5.0, 0.0), Color::from_rgb(40, 90, 230));
        assert_eq!(change_colour(-2.0, 2.0), Color::from_rgb(230, 40, 40));
        assert_eq!(change_colour(2.0, 2.0), Color::from_rgb(40, 90, 230));
        assert_eq!(change_colour(0.0, 2.0), Color::from_rgb(225, 225, 225));
        assert_eq!(change_colour(1.0, 0.0), Color::from_rgb(225, 225, 225));
    }

    #[test]
    fn a_rotation_is_roll_then_pitch() {
        // Pitch alone: about +y; roll π/2 turns z onto −y (a wheel's axis).
        let q = rotation(0.0, 0.3);
        assert!((q.0[1] - (0.15f32).sin()).abs() < 1e-6 && q.0[0] == 0.0 && q.0[2] == 0.0);
        let q = rotation(std::f64::consts::FRAC_PI_2, 0.0);
        assert!((q.0[0] - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
    }
}
