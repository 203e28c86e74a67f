//! Where a 3-D view's eye is put so that a box of the sagittal plane fills the view, and where labels go
//! so that they do not overlap: rerun draws a label at a fixed size on screen, so two anchors closer than a
//! label's height (in metres at the view's scale) write one label over the other.

use rerun::blueprint::components::Eye3DKind;
use rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D;

/// The vertical field of view of rerun 0.36's 3-D eye (`Eye::DEFAULT_FOV_Y` of the viewer, 55°).
const FOV_Y_DEG: f64 = 55.0;
/// Room left around the framed box, as a fraction of its larger side on screen.
const MARGIN: f64 = 1.08;

/// An orbit eye on the −y side of the drawing plane y = `plane_y`, looking at it square on (z up), as
/// far away as fits the sagittal box `[x0, z0, x1, z1]` (m) in a view `aspect` times wider than high.
pub(super) fn side_eye([x0, z0, x1, z1]: [f64; 4], plane_y: f64, aspect: f64) -> EyeControls3D {
    let (cx, cz) = (0.5 * (x0 + x1), 0.5 * (z0 + z1));
    let distance = eye_distance([x1 - x0, z1 - z0], aspect);
    EyeControls3D::new()
        .with_kind(Eye3DKind::Orbital)
        .with_position([cx as f32, (plane_y - distance) as f32, cz as f32])
        .with_look_target([cx as f32, plane_y as f32, cz as f32])
        .with_eye_up([0.0f32, 0.0, 1.0])
}

/// Pixels per metre of the drawing plane in a view `[width, height]` px whose eye (`side_eye`) frames a
/// `[width, height]` m box.
pub(super) fn pixels_per_metre([width, height]: [f64; 2], view_px: [f64; 2]) -> f64 {
    view_px[1] / (height.max(width * view_px[1] / view_px[0]) * MARGIN)
}

/// How far from the drawing plane an eye with rerun's field of view sees a `[width, height]` box whole,
/// with MARGIN, in a view `aspect` times wider than high.
fn eye_distance([width, height]: [f64; 2], aspect: f64) -> f64 {
    let seen = height.max(width / aspect) * MARGIN;
    0.5 * seen / (0.5 * FOV_Y_DEG.to_radians()).tan()
}

/// Heights for a column of labels whose anchors want the heights `want`: each label as near its own
/// height as it can be with every two at least `gap` apart, in the order of `want` (highest first keeps
/// the highest on top). Labels that would crowd form a group centred on the mean of what they want.
pub(super) fn spread(want: &[f64], gap: f64) -> Vec<f64> {
    let mut order: Vec<usize> = (0..want.len()).collect();
    order.sort_by(|&a, &b| want[b].total_cmp(&want[a]));
    // Groups of consecutive labels (top down): (first index into `order`, count, top height).
    let mut groups: Vec<(usize, usize, f64)> = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        groups.push((k, 1, want[i]));
        // Merge with the group above while the new bottom group reaches into it.
        while groups.len() > 1 {
            let (below, above) = (groups[groups.len() - 1], groups[groups.len() - 2]);
            if above.2 - gap * above.1 as f64 >= below.2 {
                break;
            }
            groups.pop();
            let (first, count) = (above.0, above.1 + below.1);
            let mean = order[first..first + count]
                .iter()
                .map(|&j| want[j])
                .sum::<f64>()
                / count as f64;
            // The group's top so that its members, `gap` apart, are centred on their mean.
            let top = mean + 0.5 * gap * (count - 1) as f64;
            *groups.last_mut().expect("the group above") = (first, count, top);
        }
    }
    let mut out = vec![0.0; want.len()];
    for (first, count, top) in groups {
        for (j, &i) in order[first..first + count].iter().enumerate() {
            out[i] = top - gap * j as f64;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_apart_stay_and_crowded_ones_spread_about_their_mean() {
        // Apart already: unchanged.
        assert_eq!(spread(&[1.0, 0.5, 0.0], 0.1), vec![1.0, 0.5, 0.0]);
        // Two at one height: gap apart, centred on it; the order of `want` is kept for ties.
        let z = spread(&[0.6, 1.0, 0.6], 0.1);
        assert!((z[1] - 1.0).abs() < 1e-12);
        assert!(
            (z[0] - 0.65).abs() < 1e-12 && (z[2] - 0.55).abs() < 1e-12,
            "{z:?}"
        );
        // A chain: each push merges into the group above.
        let want = [1.0, 0.97, 0.95, 0.5, 0.49];
        let z = spread(&want, 0.05);
        let mut sorted = z.clone();
        sorted.sort_by(|a, b| b.total_cmp(a));
        assert_eq!(z, sorted, "the order is kept");
        for w in z.windows(2) {
            assert!(w[0] - w[1] >= 0.05 - 1e-12, "{z:?}");
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        assert!((mean(&z[..3]) - mean(&want[..3])).abs() < 1e-12);
        assert!((mean(&z[3..]) - mean(&want[3..])).abs() < 1e-12);
    }

    #[test]
    fn the_eye_frames_the_larger_side_of_the_box_on_screen() {
        // At distance d the view is 2·d·tan(27.5°) high: a 2 m high box, with the margin, exactly.
        let seen = |d: f64| 2.0 * d * (0.5 * FOV_Y_DEG.to_radians()).tan();
        assert!((seen(eye_distance([1.0, 2.0], 1.0)) - 2.0 * MARGIN).abs() < 1e-12);
        // 4 m wide and 1 m high in a view twice as wide as high: its width decides, 4 / 2 = 2 m high.
        assert!((seen(eye_distance([4.0, 1.0], 2.0)) - 2.0 * MARGIN).abs() < 1e-12);
        // 600 × 300 px showing that box (2 m × MARGIN high): 300 / (2·MARGIN) px per metre.
        let px = pixels_per_metre([4.0, 1.0], [600.0, 300.0]);
        assert!((px - 300.0 / (2.0 * MARGIN)).abs() < 1e-9);
        // The same box in a square view needs twice the distance.
        let ratio = eye_distance([4.0, 1.0], 1.0) / eye_distance([4.0, 1.0], 2.0);
        assert!((ratio - 2.0).abs() < 1e-12);
    }
}
