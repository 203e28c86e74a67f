//! Recording a simulated trajectory ([`record_trajectory`]): the body moving in 3-D with its couplings
//! coloured by force, the road under a vehicle, and the time series of inputs, sensors and forces.

use std::fmt::Write as _;
use std::path::Path;

use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, Tabs, TextDocumentView, Vertical,
};
use rerun::log::TimeColumn;
use rerun::{
    LineStrips3D, Points3D, RecordingStream, RecordingStreamError, TextDocument, Transform3D,
};

use super::assembly::OccupantView;
use super::blueprint::{with_panels, Plots, ViewProperties};
use super::error::RecordingError;
use super::file::write_atomically;
use super::scene::{Part, Scene};
use super::style::{
    magnitude_colour, magnitude_scale, rgb, ColourScale, Look, DEFAULT_FRAME_RATE_HZ, GREY,
    LINE_RADIUS, ROAD, SIMULATION_APP_ID, SIM_TIME,
};
use crate::analysis::time::trajectory::{Sample, Trajectory};
use crate::mechanics::{Placement, System};
use crate::model::{Direction, Model};

/// How a trajectory is recorded.
#[derive(Debug, Clone)]
pub struct TrajectoryOptions {
    /// The recording's name in the viewer.
    pub name: String,
    /// At most this many frames per simulated second (`--record-rate`); `None` keeps every sample.
    pub max_frame_rate_hz: Option<f64>,
    /// The road under a vehicle (rides): drawn as a line under the wheels, inputs plotted as elevation.
    pub road: Option<RoadLine>,
    /// Said in the `about` panel (how the samples were taken, e.g. thinned while the ride ran).
    pub note: String,
}

impl TrajectoryOptions {
    /// A recording named `name` at the default frame cap (DEFAULT_FRAME_RATE_HZ), no road.
    pub fn new(name: &str) -> TrajectoryOptions {
        TrajectoryOptions {
            name: name.to_string(),
            max_frame_rate_hz: Some(DEFAULT_FRAME_RATE_HZ),
            road: None,
            note: String::new(),
        }
    }
}

/// The road a vehicle rides on, as its front axle met it.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadLine {
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Seat-frame x of the front axle (m): where the road under it is drawn.
    pub front_x: f64,
    /// (s, elevation), m, ascending in s: the elevation the front axle met after travelling s = v·t
    /// (its input channel's displacement, so a fade-in is included).
    pub profile: Vec<[f64; 2]>,
    /// What the road is (`iso8608:C`).
    pub label: String,
}

/// Keeps at most one sample per 1/rate seconds of simulated time (the first always).
#[derive(Debug, Clone, Copy)]
pub struct FrameCap {
    interval: f64,
    last: Option<f64>,
}

impl FrameCap {
    /// A cap of `rate_hz` frames per simulated second (`None`: keep every sample).
    pub fn new(rate_hz: Option<f64>) -> FrameCap {
        FrameCap {
            interval: rate_hz.map_or(0.0, |r| 1.0 / r),
            last: None,
        }
    }

    /// Whether the sample at `t` is kept.
    pub fn keep(&mut self, t: f64) -> bool {
        // A relative tolerance, so that samples every 1/rate s exactly are all kept despite rounding.
        let keep = self
            .last
            .is_none_or(|last| t - last >= self.interval * (1.0 - 1e-6));
        if keep {
            self.last = Some(t);
        }
        keep
    }
}

/// Writes a simulated trajectory of `sys` to the `.rrd` file `path` (atomically), named `name` in the
/// viewer, at most DEFAULT_FRAME_RATE_HZ frames per simulated second. See the module documentation.
pub fn record_trajectory(
    sys: &System,
    traj: &Trajectory,
    path: &Path,
    name: &str,
) -> Result<(), RecordingError> {
    record_trajectory_with(sys, traj, path, &TrajectoryOptions::new(name))
}

/// [`record_trajectory`] with its options: the frame cap, a road, a note.
pub fn record_trajectory_with(
    sys: &System,
    traj: &Trajectory,
    path: &Path,
    opts: &TrajectoryOptions,
) -> Result<(), RecordingError> {
    check_samples(&sys.model, traj, opts, path)?;
    let mut cap = FrameCap::new(opts.max_frame_rate_hz);
    let s: Vec<&Sample> = traj.samples.iter().filter(|x| cap.keep(x.t)).collect();
    let times: Vec<f64> = s.iter().map(|x| x.t).collect();
    let placements: Vec<Placement> = s.iter().map(|x| sys.placement(&x.q, &x.u)).collect();
    let parts = parts_of(sys);
    // An assembly: the occupant in a view of its own, its sensors labelled in a column beside it.
    let assembly = sys.model.mounting.is_some();
    let scene = Scene::new(sys)
        .with_scale_columns(parts.len())
        .with_occupant_label_column(assembly);
    let (looks, scales) = coupling_looks(&scene, &s, &placements, &parts);
    let plots = trajectory_plots(&scene, &s, opts.road.is_some());
    let occupant = assembly.then(|| scene.occupant_view());

    let mut props = ViewProperties::default();
    let views = match &occupant {
        Some(view) => assembly_views(&scene, view, &mut props),
        None => posture_view(&scene, &mut props),
    };
    let blueprint = trajectory_blueprint(views, &plots, &mut props);
    let app = (SIMULATION_APP_ID, opts.name.as_str());
    write_atomically(path, app, &blueprint, &props, |rec| {
        let index = || vec![TimeColumn::new_duration_secs(SIM_TIME, times.clone())];
        scene.log_static(rec)?;
        match &occupant {
            Some(view) => {
                scene.log_part_colour_scales(rec, (&parts, &scales), view)?;
                scene.log_label_column(rec, &view.column)?;
                scene.log_label_column_motion(rec, &index, &placements, &view.column)?;
            }
            None => scene.log_colour_scales(rec, &scales)?,
        }
        scene.log_motion(rec, &index, &placements, &looks)?;
        if let Some(road) = &opts.road {
            log_road(rec, &scene, road, &index, &times)?;
        }
        plots.log(rec, &index)?;
        let info = trajectory_info(&scene, opts, (traj.samples.len(), &times), &plots);
        rec.log_static("info", &TextDocument::from_markdown(info))?;
        Ok(())
    })
}

/// The samples must fit the model and ascend in time, and the options make sense.
fn check_samples(
    model: &Model,
    traj: &Trajectory,
    opts: &TrajectoryOptions,
    path: &Path,
) -> Result<(), RecordingError> {
    let invalid = |message: String| RecordingError::Invalid {
        path: path.to_path_buf(),
        message,
    };
    if traj.samples.is_empty() {
        return Err(invalid("the trajectory has no samples".into()));
    }
    if let Some(r) = opts
        .max_frame_rate_hz
        .filter(|r| !(r.is_finite() && *r > 0.0))
    {
        return Err(invalid(format!(
            "the frame rate must be a positive number of frames per second (got {r})"
        )));
    }
    for (i, s) in traj.samples.iter().enumerate() {
        check_sample(model, s).map_err(|m| invalid(format!("sample {i} (t = {} s): {m}", s.t)))?;
        if !s.t.is_finite() || (i > 0 && s.t < traj.samples[i - 1].t) {
            return Err(invalid(format!(
                "sample {i}: times must be finite and ascending (t = {})",
                s.t
            )));
        }
    }
    Ok(())
}

/// The parts whose couplings get a colour scale each (one for a posture, vehicle and occupant for an
/// assembly), in drawing order.
fn parts_of(sys: &System) -> Vec<Part> {
    let scene = Scene::new(sys);
    let mut parts: Vec<Part> = (0..sys.model.couplings.len())
        .map(|c| scene.coupling_part(c))
        .collect();
    parts.sort();
    parts.dedup();
    parts
}

/// Couplings: colour by |normal force| up to the largest of the recording in the coupling's part, arrows
/// so that the part's largest force is ARROW_LENGTH long; a one-sided contact with no compression is
/// lifted off (grey, no arrow). Returns the looks per sample and the colour scale of each part.
fn coupling_looks(
    scene: &Scene,
    s: &[&Sample],
    placements: &[Placement],
    parts: &[Part],
) -> (Vec<Vec<Look>>, Vec<ColourScale>) {
    let model = scene.model();
    let largest = |part: Part, f: &dyn Fn([f64; 2]) -> f64| {
        s.iter()
            .flat_map(|x| x.coupling_forces.iter().enumerate())
            .filter(|(c, _)| scene.coupling_part(*c) == part)
            .map(|(_, v)| f(*v))
            .fold(0.0, f64::max)
    };
    let max_normal: Vec<f64> = parts.iter().map(|p| largest(*p, &|f| f[0].abs())).collect();
    let max_force: Vec<f64> = parts
        .iter()
        .map(|p| largest(*p, &|f| f[0].hypot(f[1])))
        .collect();
    let k_of = |c: usize| {
        parts
            .iter()
            .position(|p| *p == scene.coupling_part(c))
            .unwrap_or(0)
    };
    let looks = s
        .iter()
        .zip(placements)
        .map(|(x, p)| {
            x.coupling_forces
                .iter()
                .enumerate()
                .map(|(c, &[fnorm, fshear])| {
                    let k = k_of(c);
                    let lifted =
                        model.couplings[c].unilateral && fnorm >= -1e-9 * max_normal[k].max(1.0);
                    let colour = if lifted {
                        rgb(GREY)
                    } else {
                        magnitude_colour(fnorm.abs(), max_normal[k])
                    };
                    let arrow = (!lifted).then(|| scene.force_on_body(p, c, [fnorm, fshear]));
                    Look::new(colour, arrow, max_force[k], false)
                })
                .collect()
        })
        .collect();
    let scales = parts
        .iter()
        .zip(&max_normal)
        .map(|(p, m)| magnitude_scale(*m, "lifted off", p.label()))
        .collect();
    (looks, scales)
}

/// "occupant " or "vehicle " (a title's prefix), "" for a posture.
fn prefix(part: Part) -> String {
    match part.label() {
        "" => String::new(),
        l => format!("{l} "),
    }
}

/// The time series: inputs (or the road's elevation), sensors, couplings and supports, one plot per
/// part, quantity family and unit.
fn trajectory_plots(scene: &Scene, s: &[&Sample], road: bool) -> Plots {
    let model = scene.model();
    let mut plots = Plots::default();
    for i in 0..model.inputs.len() {
        let d = model.inputs[i].direction;
        if road {
            let col = format!("{}_elevation", model.channels[model.inputs[i].channel].name);
            let values = s.iter().map(|x| x.u[i]).collect();
            plots.add(
                "road elevation under each axle (m)",
                &["plots", "inputs", &col],
                &col,
                "m",
                values,
            );
            continue;
        }
        let col = format!("u_{}", model.input_name(i).replace(':', "_"));
        let title = match d {
            Direction::Pitch => "input angular acceleration (rad/s²)",
            _ => "input acceleration (m/s²)",
        };
        let values = s.iter().map(|x| x.udd[i]).collect();
        plots.add(title, &["plots", "inputs", &col], &col, unit_of(d), values);
    }
    for (k, sensor) in model.sensors.iter().enumerate() {
        let p = prefix(scene.sensor_part(k));
        for d in [Direction::X, Direction::Z, Direction::Pitch] {
            let col = format!("a_{}_{}", sensor.name, d.as_str());
            let title = match d {
                Direction::Pitch => format!("{p}sensor angular accelerations (rad/s²)"),
                _ => format!("{p}sensor accelerations, {} (m/s²)", d.as_str()),
            };
            let values = s.iter().map(|x| x.sensor_accelerations[k][d.index()]);
            plots.add(
                &title,
                &["plots", "sensors", &col],
                &col,
                unit_of(d),
                values.collect(),
            );
        }
    }
    for (k, coupling) in model.couplings.iter().enumerate() {
        let p = prefix(scene.coupling_part(k));
        for (j, d) in ["normal", "shear"].into_iter().enumerate() {
            let col = format!("{}_{d}", coupling.name);
            let title = format!("{p}coupling {d} forces (N{})", ["; < 0 presses", ""][j]);
            let values = s.iter().map(|x| x.coupling_forces[k][j]);
            plots.add(
                &title,
                &["plots", "couplings", &col],
                &col,
                "N",
                values.collect(),
            );
        }
    }
    for (k, support) in model.supports.iter().enumerate() {
        for (j, d) in ["x", "z"].into_iter().enumerate() {
            let col = format!("F_{}_{d}", support.name);
            // On a vehicle the supports are the road under the tyres.
            let title = if road {
                format!("road forces on the tyres, {d} (N)")
            } else {
                format!("support forces on the body, {d} (N)")
            };
            let values = s.iter().map(|x| x.support_forces[k][j]);
            plots.add(
                &title,
                &["plots", "supports", &col],
                &col,
                "N",
                values.collect(),
            );
        }
    }
    plots
}

/// A posture's 3-D view above the `about` text.
fn posture_view(scene: &Scene, props: &mut ViewProperties) -> ContainerLike {
    let body = props.view(
        Spatial3DView::new("seen from the right (−y)").with_origin("/world"),
        &[("EyeControls3D", &scene.side_camera())],
    );
    Vertical::new([
        body,
        TextDocumentView::new("about").with_origin("/info").into(),
    ])
    .with_row_shares([5.0, 1.0])
    .into()
}

/// An assembly's views: the whole ride above, the occupant on its seat framed close beside the `about`
/// text below. Each shows the colour scale of its own part; the occupant's sensor labels are in its view
/// only (in the whole view they would cover each other).
/// The shares are what `assembly::RIDE_VIEW_PX` and `OCCUPANT_VIEW_PX` assume.
fn assembly_views(scene: &Scene, view: &OccupantView, props: &mut ViewProperties) -> ContainerLike {
    let ride = props.view(
        Spatial3DView::new("the ride, seen from the right (−y)")
            .with_origin("/world")
            .with_contents([
                "+ $origin/**",
                "- /world/sensor_labels/**",
                "- /world/colour_scale/occupant",
            ]),
        &[("EyeControls3D", &scene.ride_eye())],
    );
    // The vehicle's sensor labels (`body`, `front`) would stand among the occupant's column: hidden here
    // (the floor's is in the column).
    let occupant = props.view(
        Spatial3DView::new("occupant and seat, seen from the right (−y)")
            .with_origin("/world")
            .with_contents(["+ $origin/**", "- /world/colour_scale/vehicle"])
            .with_override(
                "/world/sensors",
                &Points3D::update_fields().with_show_labels(false),
            ),
        &[("EyeControls3D", &scene.occupant_eye(view))],
    );
    Vertical::new([
        ride,
        Horizontal::new([
            occupant,
            TextDocumentView::new("about").with_origin("/info").into(),
        ])
        .with_column_shares([7.0, 3.0])
        .into(),
    ])
    .with_row_shares([2.0, 3.0])
    .into()
}

/// Left, the 3-D `views`; right, two tab groups of plots (inputs and sensors above, forces below).
fn trajectory_blueprint(
    views: ContainerLike,
    plots: &Plots,
    props: &mut ViewProperties,
) -> Blueprint {
    let (first, second): (Vec<_>, Vec<_>) = plots.plots.iter().partition(|p| {
        p.title.contains("sensor")
            || p.title.starts_with("input")
            || p.title.starts_with("road elev")
    });
    let blueprint = Blueprint::new(
        Horizontal::new([
            views,
            Vertical::new([
                Tabs::new(first.iter().map(|p| p.view(props, 420.0))).into(),
                Tabs::new(second.iter().map(|p| p.view(props, 420.0))).into(),
            ])
            .into(),
        ])
        .with_column_shares([3.0, 2.0]),
    );
    with_panels(blueprint, SIM_TIME)
}

/// The road: a static line of the profile (`world/road/profile`) in a frame (`world/road`) that moves
/// back under the vehicle at its speed, so the front axle is always over the elevation it meets.
fn log_road(
    rec: &RecordingStream,
    scene: &Scene,
    road: &RoadLine,
    index: &dyn Fn() -> Vec<TimeColumn>,
    times: &[f64],
) -> Result<(), RecordingStreamError> {
    let y = scene.side_y as f32;
    let line: Vec<[f32; 3]> = road
        .profile
        .iter()
        .map(|[s, z]| [*s as f32, y, *z as f32])
        .collect();
    rec.log_static(
        "world/road/profile",
        &LineStrips3D::new([line])
            .with_colors([rgb(ROAD)])
            .with_radii([1.5 * LINE_RADIUS])
            .with_labels([format!("road {}", road.label)])
            .with_show_labels(false),
    )?;
    let columns: Vec<_> = Transform3D::update_fields()
        .with_many_translation(
            times
                .iter()
                .map(|t| [(road.front_x - road.speed_m_s * t) as f32, 0.0, 0.0]),
        )
        .columns_of_unit_batches()?
        .collect();
    rec.send_columns("world/road", index(), columns)
}

/// The `about` text: the posture, the frames kept, the road, the series left out and the drawing legend.
fn trajectory_info(
    scene: &Scene,
    opts: &TrajectoryOptions,
    (given, times): (usize, &[f64]),
    plots: &Plots,
) -> String {
    let model = scene.model();
    let mut info = String::new();
    let _ = writeln!(info, "# {}\n", opts.name);
    let _ = writeln!(info, "Posture **{}**: {}\n", model.name, model.description);
    let (t0, t1) = (times[0], times[times.len() - 1]);
    let cap = opts.max_frame_rate_hz.map_or_else(
        || "every sample kept".to_string(),
        |r| format!("at most {r} frames per simulated second (`--record-rate {r}`)"),
    );
    let _ = writeln!(
        info,
        "{} frames of the {given} samples given ({cap}), {t0:.6} s to {t1:.6} s ({:.6} s) on the \
         `{SIM_TIME}` timeline; the plots have the same samples.\n",
        times.len(),
        t1 - t0
    );
    if !opts.note.is_empty() {
        let _ = writeln!(info, "{}\n", opts.note);
    }
    if let Some(r) = &opts.road {
        let _ = writeln!(
            info,
            "Road **{}** at {} m/s: the brown line is the elevation the front axle met (its input, a \
             fade-in included), moving back under the vehicle; a rear axle meets it later.\n",
            r.label, r.speed_m_s
        );
    }
    info.push_str(&plots.dropped_note());
    info.push_str(&scene.legend(false));
    info
}

fn unit_of(d: Direction) -> &'static str {
    match d {
        Direction::Pitch => "rad/s²",
        _ => "m/s²",
    }
}

/// A sample whose lengths do not fit the model: which field, how many values, how many the model needs.
struct MisfitSample(&'static str, usize, usize);

impl std::fmt::Display for MisfitSample {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} has {} values, the model needs {}",
            self.0, self.1, self.2
        )
    }
}

fn check_sample(model: &Model, s: &Sample) -> Result<(), MisfitSample> {
    let checks = [
        ("q", s.q.len(), model.ndof()),
        ("u", s.u.len(), model.inputs.len()),
        ("udd", s.udd.len(), model.inputs.len()),
        (
            "support_forces",
            s.support_forces.len(),
            model.supports.len(),
        ),
        (
            "coupling_forces",
            s.coupling_forces.len(),
            model.couplings.len(),
        ),
        (
            "sensor_accelerations",
            s.sensor_accelerations.len(),
            model.sensors.len(),
        ),
    ];
    for (what, got, want) in checks {
        if got != want {
            return Err(MisfitSample(what, got, want));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frame_cap_keeps_one_sample_per_interval() {
        let mut cap = FrameCap::new(Some(100.0));
        let kept = (0..1000).filter(|i| cap.keep(*i as f64 * 1e-3)).count();
        assert_eq!(kept, 100, "1 s at 1 ms: 100 frames");
        let mut cap = FrameCap::new(Some(100.0));
        let kept = (0..100).filter(|i| cap.keep(*i as f64 * 0.01)).count();
        assert_eq!(kept, 100, "samples exactly 1/rate apart are all kept");
        let mut all = FrameCap::new(None);
        assert!((0..10).all(|i| all.keep(i as f64 * 1e-6)));
    }
}
