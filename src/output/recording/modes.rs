//! Recording the vibration modes ([`record_modes`]): each mode animated in turn, its couplings showing
//! what the linear mode does to them, with one labelled timeline segment per mode.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rerun::blueprint::{
    Blueprint, Horizontal, Spatial3DView, StateTimelineView, Tabs, TextDocumentView, Vertical,
};
use rerun::log::TimeColumn;
use rerun::{Points3D, RecordingStream, RecordingStreamError, StateChange, TextDocument};

use super::blueprint::{with_panels, Plots, ViewProperties};
use super::error::RecordingError;
use super::file::write_atomically;
use super::scene::Scene;
use super::style::{
    change_colour, change_scale, rgb, ColourScale, Look, FRAME, GREY, MODES_APP_ID, MODE_ARROW,
    SIM_TIME,
};
use crate::analysis::linear::modes::Mode;
use crate::mechanics::{ContactLaw, Coordinates, Evaluation, InputMotion, Placement, System};
use crate::model::Model;

/// How the modes are animated: cycles per mode, frames per cycle, amplitude (m or rad).
#[derive(Debug, Clone, Copy)]
struct Layout {
    cycles: usize,
    frames_per_cycle: usize,
    scale: f64,
}

impl Layout {
    fn per_mode(&self) -> usize {
        self.cycles * self.frames_per_cycle
    }
}

/// Every frame of the animation.
#[derive(Default)]
struct Animation {
    times: Vec<f64>,
    frames: Vec<i64>,
    placements: Vec<Placement>,
    looks: Vec<Vec<Look>>,
    /// One colour scale per mode.
    scales: Vec<ColourScale>,
    /// Per coordinate, its deviation from equilibrium at every frame.
    deviations: Vec<Vec<f64>>,
}

/// Writes an animation of the vibration `modes` of `sys` to the `.rrd` file `path` (atomically): one mode
/// after another, each for `cycles` periods of `frames_per_cycle` frames, with
/// q = q_eq + `scale`·Re(shape·e^{jωt}) (the shape's largest component is 1, so `scale` is the largest
/// coordinate amplitude in m or rad). ω is the damped frequency; an overdamped mode (frequency 0) is
/// animated at |λ|/2π. Damping is not animated (the amplitude stays constant).
/// On `sim_time` the modes follow one another in physical time; on `frame` every mode gets the same number
/// of frames.
///
/// The couplings show what the linear mode means: each coupling's force is its static preload plus the
/// change linearised about the equilibrium (stiffness and damping, contacts kept closed). The change of the
/// normal force colours the spring (red presses harder, blue unloads, on a scale per mode); the force on
/// the body is an arrow (the largest of each mode ARROW_LENGTH long). A one-sided contact whose linear force
/// would pull is not drawn pulling: it is grey, has no arrow and is labelled [`super::TENSION_LABEL`].
pub fn record_modes(
    sys: &System,
    modes: &[Mode],
    path: &Path,
    cycles: usize,
    frames_per_cycle: usize,
    scale: f64,
) -> Result<(), RecordingError> {
    let layout = Layout {
        cycles,
        frames_per_cycle,
        scale,
    };
    check_modes(sys.model.ndof(), modes, layout, path)?;
    let scene = Scene::new(sys);
    let anim = animate(sys, &scene, modes, layout);
    let plots = coordinate_plots(&sys.model, anim.deviations.clone());
    let mut props = ViewProperties::default();
    let blueprint = modes_blueprint(&scene, &plots, &mut props);
    let name = format!("{} modes", sys.model.name);
    write_atomically(path, (MODES_APP_ID, &name), &blueprint, &props, |rec| {
        scene.log_static(rec)?;
        let index = || {
            vec![
                TimeColumn::new_duration_secs(SIM_TIME, anim.times.clone()),
                TimeColumn::new_sequence(FRAME, anim.frames.clone()),
            ]
        };
        scene.log_motion(rec, &index, &anim.placements, &anim.looks)?;
        plots.log(rec, &index)?;
        log_annotations(rec, &scene, modes, layout, &anim)?;
        let info = modes_info(&name, &sys.model, modes, layout, &plots, &scene);
        rec.log_static("info", &TextDocument::from_markdown(info))?;
        Ok(())
    })
}

/// The modes must fit the model's `n` coordinates and the layout must draw something.
fn check_modes(n: usize, modes: &[Mode], l: Layout, path: &Path) -> Result<(), RecordingError> {
    let invalid = |message: String| RecordingError::Invalid {
        path: path.to_path_buf(),
        message,
    };
    if modes.is_empty() {
        return Err(invalid("there are no modes".into()));
    }
    if l.cycles == 0 || l.frames_per_cycle < 2 {
        return Err(invalid(format!(
            "need at least 1 cycle and 2 frames per cycle (got {} and {})",
            l.cycles, l.frames_per_cycle
        )));
    }
    if !l.scale.is_finite() {
        return Err(invalid(format!(
            "the scale must be finite (got {})",
            l.scale
        )));
    }
    if let Some((k, m)) = modes.iter().enumerate().find(|(_, m)| m.shape.len() != n) {
        return Err(invalid(format!(
            "mode {} has {} components, the model {n} coordinates",
            k + 1,
            m.shape.len()
        )));
    }
    Ok(())
}

/// Every frame of every mode: placements, coordinate deviations and how the couplings look.
fn animate(sys: &System, scene: &Scene, modes: &[Mode], l: Layout) -> Animation {
    let n = sys.model.ndof();
    let u = vec![0.0; sys.model.inputs.len()];
    let eq = &sys.equilibrium;
    let preload = linear_coupling_forces(sys, &vec![0.0; n], &vec![0.0; n], 0.0);
    let mut a = Animation {
        deviations: vec![Vec::new(); n],
        ..Animation::default()
    };
    let mut segment_start = 0.0;
    for (k, mode) in modes.iter().enumerate() {
        let f = animation_frequency(mode);
        let omega = 2.0 * PI * f;
        let first = a.placements.len();
        let mut changes = Vec::with_capacity(l.per_mode());
        for i in 0..l.per_mode() {
            let phi = 2.0 * PI * i as f64 / l.frames_per_cycle as f64;
            let (s, c) = phi.sin_cos();
            let shape = &mode.shape;
            let d: Vec<f64> = (0..n)
                .map(|j| l.scale * (shape[j].re * c - shape[j].im * s))
                .collect();
            let dd: Vec<f64> = (0..n)
                .map(|j| -l.scale * omega * (shape[j].re * s + shape[j].im * c))
                .collect();
            let q: Vec<f64> = (0..n).map(|j| eq[j] + d[j]).collect();
            for (dev, x) in a.deviations.iter_mut().zip(&d) {
                dev.push(*x);
            }
            a.times.push(segment_start + phi / omega);
            a.frames.push((k * l.per_mode() + i) as i64);
            changes.push(linear_coupling_forces(sys, &d, &dd, 1e-3));
            a.placements.push(sys.placement(&q, &u));
        }
        let (looks, scale) = mode_looks(scene, &preload, &changes, &a.placements[first..]);
        a.looks.extend(looks);
        a.scales.push(scale);
        segment_start += l.cycles as f64 / f;
    }
    a
}

/// Per mode: colours by the change of normal force up to the largest |Δ normal force| of the mode;
/// arrows for the linear force on the body (preload + change), the largest of the mode ARROW_LENGTH long;
/// a one-sided contact whose linear force pulls is in tension (grey, no arrow).
fn mode_looks(
    scene: &Scene,
    preload: &[[f64; 2]],
    changes: &[Vec<[f64; 2]>],
    placements: &[Placement],
) -> (Vec<Vec<Look>>, ColourScale) {
    let model = scene.model();
    let raw: Vec<Vec<(bool, [f64; 2], f64)>> = changes
        .iter()
        .zip(placements)
        .map(|(df, p)| {
            df.iter()
                .enumerate()
                .map(|(c, &d)| {
                    let total = [preload[c][0] + d[0], preload[c][1] + d[1]];
                    let tension = model.couplings[c].unilateral && total[0] > 0.0;
                    (tension, scene.force_on_body(p, c, total), d[0])
                })
                .collect()
        })
        .collect();
    let max_dn = raw.iter().flatten().map(|r| r.2.abs()).fold(0.0, f64::max);
    let max_arrow = raw
        .iter()
        .flatten()
        .filter(|r| !r.0)
        .map(|r| r.1[0].hypot(r.1[1]))
        .fold(0.0, f64::max);
    let look = |&(tension, v, dn): &(bool, [f64; 2], f64)| {
        let colour = if tension {
            rgb(GREY)
        } else {
            change_colour(dn, max_dn)
        };
        Look {
            arrow_colour: rgb(MODE_ARROW),
            ..Look::new(colour, (!tension).then_some(v), max_arrow, tension)
        }
    };
    let looks = raw
        .iter()
        .map(|row| row.iter().map(look).collect())
        .collect();
    (looks, change_scale(max_dn, max_arrow))
}

/// The coordinates minus equilibrium, rotations and translations apart, the plot with more series first.
fn coordinate_plots(model: &Model, mut deviations: Vec<Vec<f64>>) -> Plots {
    let mut plots = Plots::default();
    for (j, dof) in model.dofs.iter().enumerate() {
        let col = format!("q_{}", dof.name);
        let (title, unit) = if dof.is_angle() {
            ("rotations − equilibrium (rad)", "rad")
        } else {
            ("translations − equilibrium (m)", "m")
        };
        let values = std::mem::take(&mut deviations[j]);
        plots.add(title, &["plots", "coordinates", &col], &col, unit, values);
    }
    plots
        .plots
        .sort_by_key(|p| std::cmp::Reverse(p.series.len()));
    plots
}

/// One annotation per mode, at its first frame: the text panel, a label above the head, the mode's
/// segment of the state timeline and its colour scale.
fn log_annotations(
    rec: &RecordingStream,
    scene: &Scene,
    modes: &[Mode],
    l: Layout,
    a: &Animation,
) -> Result<(), RecordingStreamError> {
    let label_at = scene.label_point();
    for (k, mode) in modes.iter().enumerate() {
        let first = k * l.per_mode();
        rec.set_duration_secs(SIM_TIME, a.times[first]);
        rec.set_time_sequence(FRAME, a.frames[first]);
        let text = mode_text(k, modes.len(), mode);
        rec.log(
            "modes/current",
            &TextDocument::from_markdown(format!(
                "## {text}\n\n|λ|/2π = {:.3} Hz, eigenvalue λ = {:.4} {:+.4}j rad/s; animated at {:.3} Hz, \
                 amplitude {} (m or rad) on the largest coordinate; frames {}–{}.",
                mode.undamped_frequency_hz,
                mode.eigenvalue.re,
                mode.eigenvalue.im,
                animation_frequency(mode),
                l.scale,
                first,
                first + l.per_mode() - 1
            )),
        )?;
        rec.log(
            "world/mode_label",
            &Points3D::new([label_at])
                .with_labels([text])
                .with_radii([0.001f32])
                .with_show_labels(true),
        )?;
        rec.log(
            "modes/timeline",
            &StateChange::single(segment_label(k, mode)),
        )?;
        scene.log_colour_scales(rec, std::slice::from_ref(&a.scales[k]))?;
    }
    rec.reset_time();
    Ok(())
}

/// A mode's timeline segment, short enough to be read with 20+ modes across the window: `k: f` (Hz, two
/// decimals), `k: od f` for an overdamped mode (f = |λ|/2π).
fn segment_label(k: usize, m: &Mode) -> String {
    if m.frequency_hz > 0.0 {
        format!("{}: {:.2}", k + 1, m.frequency_hz)
    } else {
        format!("{}: od {:.2}", k + 1, m.undamped_frequency_hz)
    }
}

/// The modes recording's layout: the mode segments across the whole window on top (wide enough for
/// 20+ labels); below, the mode shape from the side with the current mode's text under it, and the
/// coordinate plots and the mode table beside it.
fn modes_blueprint(scene: &Scene, plots: &Plots, props: &mut ViewProperties) -> Blueprint {
    let shape_view = props.view(
        Spatial3DView::new("mode shape (seen from the right, −y)").with_origin("/world"),
        &[("EyeControls3D", &scene.side_camera())],
    );
    let timeline = StateTimelineView::new("modes: number: Hz (od = overdamped, |λ|/2π)")
        .with_origin("/modes/timeline");
    let blueprint = Blueprint::new(
        Vertical::new([
            timeline.into(),
            Horizontal::new([
                Vertical::new([
                    shape_view,
                    TextDocumentView::new("current mode")
                        .with_origin("/modes/current")
                        .into(),
                ])
                .with_row_shares([5.0, 1.0])
                .into(),
                Vertical::new([
                    Tabs::new(plots.plots.iter().map(|p| p.view(props, 360.0))).into(),
                    TextDocumentView::new("modes").with_origin("/info").into(),
                ])
                .with_row_shares([1.0, 1.0])
                .into(),
            ])
            .with_column_shares([3.0, 2.0])
            .into(),
        ])
        .with_row_shares([1.0, 9.0]),
    );
    with_panels(blueprint, FRAME)
}

/// The modes recording's table: what is animated and how, and every mode with its frame range.
fn modes_info(
    name: &str,
    model: &Model,
    modes: &[Mode],
    l: Layout,
    plots: &Plots,
    scene: &Scene,
) -> String {
    let per_mode = l.per_mode();
    let mut info = String::new();
    let _ = writeln!(info, "# {name}\n");
    let _ = writeln!(info, "Posture **{}**: {}\n", model.name, model.description);
    let _ = writeln!(
        info,
        "The damped modes (eigenvalues λ of the state space). Each mode is shown for {} cycle(s) of {} \
         frames (`{FRAME}` timeline: {per_mode} frames per mode, one segment per mode in the timeline \
         above; `{SIM_TIME}`: the modes one after another in physical time), q = q_eq + \
         {}·Re(shape·e^(jωt)). od: overdamped (real λ), animated at |λ|/2π. The papers' undamped natural \
         frequencies √eig(K, M)/2π are `seatdyn modes --undamped`.\n",
        l.cycles, l.frames_per_cycle, l.scale
    );
    info.push_str(
        "| mode | damped Im λ/2π (Hz) | damping ratio −Re λ/|λ| | |λ|/2π (Hz) | frames |\n",
    );
    info.push_str("|---:|---:|---:|---:|---|\n");
    for (k, m) in modes.iter().enumerate() {
        let damped = if m.frequency_hz > 0.0 {
            format!("{:.3}", m.frequency_hz)
        } else {
            "overdamped".to_string()
        };
        let _ = writeln!(
            info,
            "| {} | {damped} | {:.3} | {:.3} | {}–{} |",
            k + 1,
            m.damping_ratio,
            m.undamped_frequency_hz,
            k * per_mode,
            (k + 1) * per_mode - 1
        );
    }
    info.push('\n');
    info.push_str(&plots.dropped_note());
    info.push_str(&scene.legend(true));
    info
}

/// The coupling forces [normal, shear] (N) of the linear model at deviation `d` from the equilibrium with
/// rate `dd`: for `h` > 0 the change from the static preload, (f(q_eq + h·d, h·ḋ) − f(q_eq − h·d, −h·ḋ))/2h
/// with contacts kept closed (exact for the linearisation up to O(h²)); for `h` = 0 the preload itself.
fn linear_coupling_forces(sys: &System, d: &[f64], dd: &[f64], h: f64) -> Vec<[f64; 2]> {
    let n = sys.model.ndof();
    let zu = vec![0.0; sys.model.inputs.len()];
    let zero = vec![0.0; n];
    let at = |sign: f64| -> Vec<[f64; 2]> {
        let q: Vec<f64> = (0..n)
            .map(|j| sys.equilibrium[j] + sign * h * d[j])
            .collect();
        let qd: Vec<f64> = dd.iter().map(|v| sign * h * v).collect();
        let mut out = Evaluation::default();
        sys.evaluate(
            Coordinates {
                q: &q,
                qd: &qd,
                qdd: &zero,
            },
            InputMotion { u: &zu, ud: &zu },
            ContactLaw::Bilateral,
            &mut out,
        );
        out.couplings
            .iter()
            .map(|c| [c.normal_force, c.shear_force])
            .collect()
    };
    if h == 0.0 {
        return at(0.0);
    }
    at(1.0)
        .iter()
        .zip(at(-1.0))
        .map(|(p, m)| [(p[0] - m[0]) / (2.0 * h), (p[1] - m[1]) / (2.0 * h)])
        .collect()
}

/// The frequency a mode is animated at (Hz): damped, else |λ|/2π, else 1 Hz (a rigid-body mode).
fn animation_frequency(mode: &Mode) -> f64 {
    [mode.frequency_hz, mode.undamped_frequency_hz, 1.0]
        .into_iter()
        .find(|f| f.is_finite() && *f > 0.0)
        .unwrap_or(1.0)
}

fn mode_text(k: usize, total: usize, m: &Mode) -> String {
    if m.frequency_hz > 0.0 {
        format!(
            "mode {} of {total}: {:.3} Hz, ζ = {:.3}",
            k + 1,
            m.frequency_hz,
            m.damping_ratio
        )
    } else {
        format!(
            "mode {} of {total}: overdamped (real λ), |λ|/2π = {:.3} Hz, ζ = 1",
            k + 1,
            m.undamped_frequency_hz
        )
    }
}
