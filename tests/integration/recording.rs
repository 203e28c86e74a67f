//! Rerun recordings, read back with rerun's own `.rrd` decoder (rerun 0.36.3, `rrd` feature): the entity
//! paths, the number of time points per entity and the blueprint must be what was written.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use seatdyn::analysis::time::trajectory::{Sample, Trajectory};
use seatdyn::analysis::{linearise, modes};
use seatdyn::mechanics::System;
use seatdyn::model::Model;
use seatdyn::output::recording::{
    record_modes, record_trajectory, resolve_path, RecordingError, TENSION_LABEL,
};

fn example_system() -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("postures/example-upright.yaml");
    System::new(Model::load(path).unwrap()).unwrap()
}

/// What one entity holds in the recording store.
#[derive(Debug, Default)]
struct EntityData {
    /// Distinct time points per timeline.
    times: BTreeMap<String, BTreeSet<i64>>,
    /// Component identifiers (e.g. `Transform3D:translation`).
    components: BTreeSet<String>,
    /// Rows logged statically.
    static_rows: usize,
    /// Per component: the number of instances at each time point (`frame` where there is one, else
    /// `sim_time`).
    instances: BTreeMap<String, BTreeMap<i64, usize>>,
    /// Every label, text and state logged.
    labels: Vec<String>,
}

#[derive(Debug, Default)]
struct ReadBack {
    entities: BTreeMap<String, EntityData>,
    blueprint_chunks: usize,
    /// Entity paths of the blueprint store.
    blueprint_paths: BTreeSet<String>,
    /// Every timeline of the recording store.
    timelines: BTreeSet<String>,
    recording_names: usize,
}

impl ReadBack {
    fn entity(&self, path: &str) -> &EntityData {
        self.entities.get(path).unwrap_or_else(|| {
            panic!(
                "no entity {path} in the recording; it has {:?}",
                self.entities.keys().collect::<Vec<_>>()
            )
        })
    }

    fn time_points(&self, path: &str, timeline: &str) -> Vec<i64> {
        self.entity(path)
            .times
            .get(timeline)
            .map(|t| t.iter().copied().collect())
            .unwrap_or_default()
    }
}

/// Decodes an `.rrd` file with rerun's decoder and collects what each entity of the recording store holds.
fn read_back(path: &Path) -> ReadBack {
    let reader = BufReader::new(File::open(path).unwrap());
    let mut out = ReadBack::default();
    for msg in DecoderApp::decode_lazy(reader) {
        match msg.expect("rerun decodes the file") {
            LogMsg::SetStoreInfo(info) => {
                out.recording_names += info.info.store_id.is_recording() as usize;
            }
            LogMsg::ArrowMsg(store, arrow) => {
                let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
                if store.is_blueprint() {
                    out.blueprint_chunks += 1;
                    out.blueprint_paths.insert(chunk.entity_path().to_string());
                    continue;
                }
                out.timelines
                    .extend(chunk.timelines().keys().map(|t| t.to_string()));
                let e = out
                    .entities
                    .entry(chunk.entity_path().to_string())
                    .or_default();
                e.components
                    .extend(chunk.components_identifiers().map(|c| c.to_string()));
                if chunk.is_static() {
                    e.static_rows += chunk.num_rows();
                }
                let rows: Vec<i64> = chunk
                    .timelines()
                    .iter()
                    .find(|(name, _)| name.as_str() == "frame")
                    .or_else(|| chunk.timelines().iter().next())
                    .map(|(_, col)| col.times_raw().to_vec())
                    .unwrap_or_default();
                for component in chunk.components_identifiers() {
                    let spans: Vec<usize> = chunk
                        .iter_component_offsets(component)
                        .map(|s| s.len)
                        .collect();
                    if spans.len() == rows.len() {
                        let per_time = e.instances.entry(component.to_string()).or_default();
                        for (t, n) in rows.iter().zip(spans) {
                            *per_time.entry(*t).or_default() += n;
                        }
                    }
                    let name = component.to_string();
                    if name.ends_with(":labels")
                        || name.ends_with(":text")
                        || name.ends_with(":state")
                    {
                        for batch in chunk.iter_slices::<String>(component) {
                            e.labels.extend(batch.iter().map(|l| l.to_string()));
                        }
                    }
                }
                for (name, col) in chunk.timelines() {
                    e.times
                        .entry(name.to_string())
                        .or_default()
                        .extend(col.times_raw().iter().copied());
                }
            }
            LogMsg::BlueprintActivationCommand(_) => {}
        }
    }
    out
}

/// Samples at equilibrium and perturbed about it (no integrator needed): forces from the static evaluation.
fn hand_made_trajectory(sys: &System, n: usize, dt: f64) -> Trajectory {
    let model = &sys.model;
    let samples = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let mut q = sys.equilibrium.clone();
            let w = (2.0 * std::f64::consts::PI * 5.0 * t).sin();
            for (j, qj) in q.iter_mut().enumerate() {
                *qj += 0.01 * w * (j as f64 + 1.0) / model.ndof() as f64;
            }
            let ev = sys.static_evaluation(&q);
            let mut coupling_forces: Vec<[f64; 2]> = ev
                .couplings
                .iter()
                .map(|c| [c.normal_force, c.shear_force])
                .collect();
            if i == n - 1 {
                coupling_forces[0] = [0.0, 0.0]; // lifted off
            }
            Sample {
                t,
                qd: vec![0.0; model.ndof()],
                qdd: vec![0.0; model.ndof()],
                u: vec![0.0; model.inputs.len()],
                ud: vec![0.0; model.inputs.len()],
                udd: (0..model.inputs.len())
                    .map(|k| w * (k + 1) as f64)
                    .collect(),
                support_forces: ev.support_forces.iter().map(|f| [f.x, f.y]).collect(),
                coupling_forces,
                // Each sensor its own values: a series identical to another in its plot is drawn once.
                sensor_accelerations: (0..model.sensors.len())
                    .map(|k| {
                        let s = 1.0 + k as f64;
                        [s * w, 2.0 * s * w, 0.1 * s * w]
                    })
                    .collect(),
                q,
            }
        })
        .collect();
    Trajectory { samples }
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

#[test]
fn trajectory_recording_reads_back_with_its_entities_and_time_points() {
    let sys = example_system();
    let model = &sys.model;
    let n = 12;
    let traj = hand_made_trajectory(&sys, n, 0.01);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.rrd");
    record_trajectory(&sys, &traj, &path, "hand-made").unwrap();
    assert_eq!(
        files_in(dir.path()),
        vec![path.clone()],
        "no temporary file left"
    );

    let rb = read_back(&path);
    assert_eq!(rb.recording_names, 1, "one recording store");
    assert!(rb.blueprint_chunks > 0, "a blueprint is sent");

    let expected_times: Vec<i64> = traj
        .samples
        .iter()
        .map(|s| (s.t * 1e9).round() as i64)
        .collect();
    let mut moving: Vec<String> = Vec::new();
    for body in &model.bodies {
        moving.push(format!("/world/body/{}", body.name));
        let shapes: Vec<String> = ["boxes", "cylinders", "spheres"]
            .iter()
            .map(|k| format!("/world/body/{}/{k}", body.name))
            .filter(|p| rb.entities.contains_key(p))
            .collect();
        assert!(!shapes.is_empty(), "body {} is drawn", body.name);
        for s in &shapes {
            assert!(rb.entity(s).static_rows > 0, "{s} is static");
        }
    }
    assert!(rb
        .entity("/world/body/head/spheres")
        .components
        .contains("Ellipsoids3D:half_sizes"));
    assert!(rb
        .entity("/world/body/torso/boxes")
        .components
        .contains("Boxes3D:half_sizes"));
    for s in &model.supports {
        moving.push(format!("/world/supports/{}", s.name));
        assert!(
            rb.entity(&format!("/world/supports/{}/surface", s.name))
                .static_rows
                > 0
        );
    }
    for c in &model.couplings {
        moving.push(format!("/world/couplings/{}", c.name));
        moving.push(format!("/world/couplings/{}/force", c.name));
    }
    moving.push("/world/sensors".into());
    for i in 0..model.inputs.len() {
        moving.push(format!(
            "/plots/inputs/u_{}",
            model.input_name(i).replace(':', "_")
        ));
    }
    for s in &model.sensors {
        for d in ["x", "z", "pitch"] {
            moving.push(format!("/plots/sensors/a_{}_{d}", s.name));
        }
    }
    for s in &model.supports {
        for d in ["x", "z"] {
            moving.push(format!("/plots/supports/F_{}_{d}", s.name));
        }
    }
    for c in &model.couplings {
        moving.push(format!("/plots/couplings/{}_normal", c.name));
        moving.push(format!("/plots/couplings/{}_shear", c.name));
    }
    for p in &moving {
        assert_eq!(
            rb.time_points(p, "sim_time"),
            expected_times,
            "{p}: one row per sample, at the sample times"
        );
    }
    assert!(rb
        .entity("/world/body/pelvis")
        .components
        .contains("Transform3D:translation"));
    assert!(rb
        .entity("/plots/sensors/a_head_z")
        .components
        .contains("Scalars:scalars"));
    assert!(rb
        .entity("/world/couplings/ischial")
        .components
        .contains("LineStrips3D:colors"));
    assert!(rb.entity("/info").static_rows > 0);
    assert!(rb.entity("/world").static_rows > 0, "view coordinates");
    assert!(!rb.timelines.contains("log_time"), "{:?}", rb.timelines);
    // The lifted-off contact of the last sample has no arrow; the others have one.
    let arrows = &rb.entity("/world/couplings/ischial/force").instances["Arrows3D:vectors"];
    assert_eq!(arrows.values().next(), Some(&1));
    assert_eq!(arrows.values().last(), Some(&0));
    // The colour scale is drawn in the 3-D view, in newtons.
    let scale = rb.entity("/world/colour_scale");
    assert!(scale.static_rows > 0);
    assert!(
        scale.labels.iter().any(|l| l.ends_with(" N")),
        "{:?}",
        scale.labels
    );
    assert!(scale.labels.iter().any(|l| l == "lifted off"));
    assert_blueprint_properties(&rb);
    // Nothing else moves on sim_time.
    let on_sim_time: BTreeSet<&String> = rb
        .entities
        .iter()
        .filter(|(_, e)| e.times.contains_key("sim_time"))
        .map(|(p, _)| p)
        .collect();
    let expected: BTreeSet<&String> = moving.iter().collect();
    assert_eq!(on_sim_time, expected);
}

/// The example body's modes recorded into `dir/name` (`cycles` of `fpc` frames, amplitude `scale`).
fn record_example_modes(
    dir: &Path,
    name: &str,
    (cycles, fpc, scale): (usize, usize, f64),
) -> (System, Vec<seatdyn::analysis::Mode>, PathBuf) {
    let sys = example_system();
    let ms = modes(&linearise(&sys)).unwrap();
    let path = dir.join(name);
    record_modes(&sys, &ms, &path, cycles, fpc, scale).unwrap();
    (sys, ms, path)
}

#[test]
fn modes_recording_animates_every_mode() {
    let (cycles, fpc) = (2, 6);
    let dir = tempfile::tempdir().unwrap();
    let (sys, ms, path) = record_example_modes(dir.path(), "modes.rrd", (cycles, fpc, 0.05));
    assert_eq!(files_in(dir.path()), vec![path.clone()]);

    let rb = read_back(&path);
    assert!(rb.blueprint_chunks > 0);
    let frames = ms.len() * cycles * fpc;
    let expected: Vec<i64> = (0..frames as i64).collect();
    for body in &sys.model.bodies {
        let p = format!("/world/body/{}", body.name);
        assert_eq!(rb.time_points(&p, "frame"), expected, "{p}");
        assert_eq!(rb.time_points(&p, "sim_time").len(), frames, "{p}");
    }
    for dof in &sys.model.dofs {
        let p = format!("/plots/coordinates/q_{}", dof.name);
        assert_eq!(rb.time_points(&p, "frame").len(), frames, "{p}");
    }
    // One annotation per mode, at the mode's first frame.
    let starts: Vec<i64> = (0..ms.len()).map(|k| (k * cycles * fpc) as i64).collect();
    assert_eq!(rb.time_points("/modes/current", "frame"), starts);
    assert_eq!(rb.time_points("/world/mode_label", "frame"), starts);
    assert_eq!(
        rb.time_points("/modes/timeline", "frame"),
        starts,
        "one segment per mode"
    );
    assert_eq!(
        rb.time_points("/world/colour_scale", "frame"),
        starts,
        "a scale per mode"
    );
    let segments = &rb.entity("/modes/timeline").labels;
    assert_eq!(segments.len(), ms.len());
    assert!(segments[0].starts_with("1: "), "{segments:?}");
    assert!(rb.entity("/info").static_rows > 0);
    assert!(!rb.timelines.contains("log_time"), "{:?}", rb.timelines);
    assert_blueprint_properties(&rb);
    // sim_time: every mode lasts `cycles` periods of its own frequency.
    let t = rb.time_points("/world/body/pelvis", "sim_time");
    let span_of_first = t[starts[1] as usize] - t[0];
    let f = if ms[0].frequency_hz > 0.0 {
        ms[0].frequency_hz
    } else {
        ms[0].undamped_frequency_hz
    };
    let period_ns = 1e9 / f;
    assert!((span_of_first as f64 - cycles as f64 * period_ns).abs() < 2.0);
}

#[test]
fn a_failed_recording_leaves_the_destination_untouched() {
    let sys = example_system();
    let mut traj = hand_made_trajectory(&sys, 3, 0.01);
    traj.samples[1].q.pop();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.rrd");
    std::fs::write(&path, "old").unwrap();
    let err = record_trajectory(&sys, &traj, &path, "broken").unwrap_err();
    assert!(matches!(err, RecordingError::Invalid { .. }), "{err}");
    assert!(err.to_string().contains("sample 1"), "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(files_in(dir.path()), vec![path.clone()]);

    let missing = dir.path().join("no-such-dir/run.rrd");
    let good = hand_made_trajectory(&sys, 3, 0.01);
    let err = record_trajectory(&sys, &good, &missing, "nowhere").unwrap_err();
    assert!(err.to_string().contains("no-such-dir"), "{err}");
    assert_eq!(files_in(dir.path()), vec![path]);
}

/// The blueprint carries the side camera, the plot legends and the value axes.
fn assert_blueprint_properties(rb: &ReadBack) {
    for property in ["EyeControls3D", "PlotLegend", "ScalarAxis"] {
        assert!(
            rb.blueprint_paths
                .iter()
                .any(|p| p.starts_with("/view/") && p.ends_with(&format!("/{property}"))),
            "no {property} in the blueprint: {:?}",
            rb.blueprint_paths
        );
    }
}

#[test]
fn identically_zero_series_are_left_out_and_named() {
    let sys = example_system();
    let model = &sys.model;
    let x = (0..model.inputs.len())
        .find(|&i| model.input_name(i) == "seat:x")
        .expect("the example has a seat:x input");
    let mut traj = hand_made_trajectory(&sys, 5, 0.01);
    for s in &mut traj.samples {
        s.udd[x] = 0.0;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.rrd");
    record_trajectory(&sys, &traj, &path, "zero x").unwrap();
    let rb = read_back(&path);
    assert!(!rb.entities.contains_key("/plots/inputs/u_seat_x"));
    assert_eq!(
        rb.time_points("/plots/inputs/u_seat_z", "sim_time").len(),
        5
    );
    let info = rb.entity("/info").labels.join("\n");
    assert!(
        info.contains("Not plotted (identically zero over the recording): `u_seat_x`"),
        "{info}"
    );
}

#[test]
fn a_one_sided_contact_in_tension_in_a_mode_is_labelled_and_has_no_arrow() {
    let dir = tempfile::tempdir().unwrap();
    // A large amplitude, so that the linear modes unload some contact past its preload.
    let (sys, _, path) = record_example_modes(dir.path(), "modes.rrd", (1, 8, 0.5));
    let rb = read_back(&path);
    let mut labelled = 0;
    for c in sys.model.couplings.iter().filter(|c| c.unilateral) {
        let tension = format!("/world/couplings/{}/tension", c.name);
        let Some(e) = rb.entities.get(&tension) else {
            continue;
        };
        let Some(labels) = e.instances.get("Points3D:labels") else {
            continue;
        };
        let arrows = &rb
            .entity(&format!("/world/couplings/{}/force", c.name))
            .instances["Arrows3D:vectors"];
        for (frame, n) in labels {
            assert!(*n <= 1);
            // a label exactly where there is no arrow
            assert_eq!(arrows[frame], 1 - n, "{} frame {frame}", c.name);
            labelled += n;
        }
        assert!(e
            .labels
            .iter()
            .all(|l| l == &format!("{}: {TENSION_LABEL}", c.name)));
    }
    assert!(labelled > 0, "some contact is in tension at amplitude 0.5");
    // At the default amplitude the contacts stay compressed and every frame has its arrows.
    let (_, _, quiet) = record_example_modes(dir.path(), "quiet.rrd", (1, 8, 0.001));
    let rb = read_back(&quiet);
    for c in &sys.model.couplings {
        let arrows = &rb
            .entity(&format!("/world/couplings/{}/force", c.name))
            .instances["Arrows3D:vectors"];
        assert!(arrows.values().all(|n| *n == 1), "{}", c.name);
    }
}

#[test]
fn a_bare_recording_name_goes_into_recordings_and_a_path_is_written_where_it_says() {
    let base = tempfile::tempdir().unwrap();
    // A bare name: under recordings/, created when missing.
    let p = resolve_path(Path::new("run.rrd"), base.path()).unwrap();
    assert_eq!(p, base.path().join("recordings/run.rrd"));
    assert!(base.path().join("recordings").is_dir());
    assert_eq!(
        resolve_path(Path::new("run.rrd"), base.path()).unwrap(),
        p,
        "and again when it exists"
    );
    // A path with a directory part: exactly there.
    std::fs::create_dir(base.path().join("out")).unwrap();
    let p = resolve_path(Path::new("out/run.rrd"), base.path()).unwrap();
    assert_eq!(p, base.path().join("out/run.rrd"));
    let abs = base.path().join("run.rrd");
    assert_eq!(resolve_path(&abs, Path::new("")).unwrap(), abs);
    assert!(!base.path().join("out/recordings").exists());
    // A missing directory is an error that names the file once and creates nothing.
    let err = resolve_path(Path::new("nowhere/run.rrd"), base.path()).unwrap_err();
    assert!(matches!(err, RecordingError::Io { .. }), "{err}");
    let msg = format!("{:#}", anyhow::Error::from(err)); // as the CLI prints it, with its cause
    assert_eq!(msg.matches("no directory").count(), 1, "{msg}");
    assert_eq!(msg.matches("run.rrd").count(), 1, "{msg}");
    assert_eq!(msg.matches("cannot write").count(), 1, "{msg}");
    assert!(!base.path().join("nowhere").exists());
    // The recording is written to the resolved path.
    let sys = example_system();
    let traj = hand_made_trajectory(&sys, 3, 0.01);
    let p = resolve_path(Path::new("bare.rrd"), base.path()).unwrap();
    record_trajectory(&sys, &traj, &p, "bare").unwrap();
    assert!(base.path().join("recordings/bare.rrd").is_file());
}

#[test]
fn a_published_model_of_free_bodies_bushings_and_series_cushions_is_recorded() {
    // Cho & Yoon (2001): three free bodies, two bushings and six series nodes.
    let sys = crate::common::system("postures/published/cho-yoon-2001-backrest-21.yaml");
    let model = &sys.model;
    let opts = seatdyn::analysis::time::integrator::SimulationOptions {
        duration: 0.2,
        dt: 0.01,
        ..Default::default()
    };
    let input = crate::common::sine(0, 4.0, 1.0, 0.05);
    let traj =
        seatdyn::analysis::time::integrator::simulate(&sys, &input, &opts, &mut |_| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.rrd");
    record_trajectory(&sys, &traj, &path, "cho-yoon").unwrap();
    let rb = read_back(&path);
    let times = traj.samples.len();
    for p in model
        .bodies
        .iter()
        .map(|b| format!("/world/body/{}", b.name))
        .chain(
            model
                .couplings
                .iter()
                .map(|c| format!("/world/couplings/{}", c.name)),
        )
    {
        assert_eq!(rb.time_points(&p, "sim_time").len(), times, "{p}");
    }
    let ms = modes(&linearise(&sys)).unwrap();
    let mpath = dir.path().join("modes.rrd");
    record_modes(&sys, &ms, &mpath, 1, 4, 0.05).unwrap();
    let rb = read_back(&mpath);
    for b in &model.bodies {
        let p = format!("/world/body/{}", b.name);
        assert_eq!(rb.time_points(&p, "frame").len(), ms.len() * 4, "{p}");
    }
}

#[test]
fn a_ride_recording_has_an_occupant_view_with_its_own_labels_and_scale() {
    let sys =
        crate::common::system("postures/vehicles/half-car-suspended-seat-normal-backrest-20.yaml");
    let model = &sys.model;
    let traj = hand_made_trajectory(&sys, 5, 0.01);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ride.rrd");
    record_trajectory(&sys, &traj, &path, "ride").unwrap();
    let rb = read_back(&path);
    let vehicle_bodies = model.mounting.as_ref().unwrap().vehicle_bodies;
    let (occupant, vehicle): (Vec<_>, Vec<_>) = model
        .sensors
        .iter()
        .partition(|s| s.at.body >= vehicle_bodies);
    assert!(occupant.len() >= 5 && !vehicle.is_empty());
    // The occupant's sensors are labelled once each, in the label column, and not on the points.
    let column = rb.entity("/world/sensor_labels");
    let mut names: Vec<&str> = column.labels.iter().map(|l| l.as_str()).collect();
    names.sort();
    // With the floor's: on the vehicle body, at the surface the occupant's feet are on.
    let mut want: Vec<&str> = occupant.iter().map(|s| s.name.as_str()).collect();
    want.push("floor");
    want.sort();
    assert_eq!(names, want);
    let points = rb.entity("/world/sensors");
    for s in &occupant {
        assert!(
            !points
                .labels
                .iter()
                .any(|l| l.split(", ").any(|n| n == s.name)),
            "{} labelled on the points: {:?}",
            s.name,
            points.labels
        );
    }
    for s in &vehicle {
        assert!(points
            .labels
            .iter()
            .any(|l| l.split(", ").any(|n| n == s.name)));
    }
    // The labels and their leader lines move with the sensors: one row per sample.
    let times = traj.samples.len();
    for p in ["/world/sensor_labels", "/world/sensor_labels/leaders"] {
        assert_eq!(rb.time_points(p, "sim_time").len(), times, "{p}");
    }
    // A colour scale per part, and two 3-D views, each with its eye.
    for part in ["vehicle", "occupant"] {
        let scale = rb.entity(&format!("/world/colour_scale/{part}"));
        assert!(scale
            .labels
            .iter()
            .any(|l| l.starts_with(&format!("{part}:"))));
    }
    let eyes = rb
        .blueprint_paths
        .iter()
        .filter(|p| p.ends_with("/EyeControls3D"))
        .count();
    assert_eq!(eyes, 2, "{:?}", rb.blueprint_paths);
}
