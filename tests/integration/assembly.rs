//! Assemblies (an occupant posture on a vehicle posture) against independent truth: the parts' masses and
//! weights (conservation), the tyre loads by the lever rule written here, the occupant's contact forces
//! against the standalone posture's, SEAT's limit 1 on a rigid seat of a platform moving in z only, and
//! the errors of bad files.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;
use std::process::Command;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use seatdyn::mechanics::System;
use seatdyn::model::{DofKind, Model};
use seatdyn::ride::road::RoadSpec;
use seatdyn::ride::sweep::{evaluate, RideMethod, Vehicle};

use crate::common::{model, repo, system, write};

const ASSEMBLY: &str = "postures/vehicles/half-car-normal-backrest-20.yaml";
const HALF: &str = "postures/vehicles/half-car.yaml";
const OCCUPANT: &str = "postures/normal-backrest-20.yaml";
const QUARTER: &str = "postures/vehicles/quarter-car.yaml";

/// An assembly file in `dir` of the shipped occupant on the vehicle `vehicle`, with `extra` appended.
fn assembly(dir: &Path, vehicle: &str, mount: &str, extra: &str) -> std::path::PathBuf {
    let text = format!(
        "schema: 1\nname: test-assembly\nvehicle: {}\noccupant: {}\nmount:\n{mount}\nsensors:\n  seat_pan: {{ support: seat_pan }}\n  floor: {{ support: floor }}\n{extra}",
        repo(vehicle).display(),
        repo(OCCUPANT).display()
    );
    write(dir, "assembly.yaml", &text)
}

/// The system of [`assembly`]'s file, written in a temporary folder.
fn mounted(vehicle: &str, mount: &str, extra: &str) -> System {
    let dir = tempfile::tempdir().unwrap();
    System::new(Model::load(assembly(dir.path(), vehicle, mount, extra)).unwrap()).unwrap()
}

/// SEAT of the spectral ride on class C at 20 m/s.
fn class_c_seat(sys: &System) -> seatdyn::ride::Seat {
    let road = RoadSpec::parse("iso8608:C").unwrap();
    let method = RideMethod::Spectral { points: 2001 };
    let r = evaluate(&Vehicle::new(sys).unwrap(), &road, 20.0, method, None).unwrap();
    r.seat.unwrap()
}

/// Static force (z, N) of every support on the body at equilibrium.
fn static_z(sys: &System) -> Vec<f64> {
    sys.static_evaluation(&sys.equilibrium)
        .support_forces
        .iter()
        .map(|f| f.y)
        .collect()
}

#[test]
fn an_assembly_weighs_what_its_parts_weigh_and_keeps_their_names() {
    let (a, v, o) = (model(ASSEMBLY), model(HALF), model(OCCUPANT));
    assert!((a.total_mass() - v.total_mass() - o.total_mass()).abs() < 1e-9);
    assert_eq!(a.bodies.len(), v.bodies.len() + o.bodies.len());
    assert_eq!(a.body_dofs(), v.body_dofs() + o.body_dofs());
    let names: Vec<&str> = a.sensors.iter().map(|s| s.name.as_str()).collect();
    for s in v.sensors.iter().chain(&o.sensors) {
        assert!(names.contains(&s.name.as_str()), "sensor {} kept", s.name);
    }
    assert!(names.contains(&"seat_pan") && names.contains(&"floor"));
    // The road drives everything: the occupant's `seat` channel and supports are gone.
    assert_eq!(a.channels.len(), v.channels.len());
    assert_eq!(a.supports.len(), v.supports.len());
    // Roots, then joints, then nodes.
    let group = |k: DofKind| match k {
        DofKind::RootX | DofKind::RootZ | DofKind::RootPitch => 0,
        DofKind::Node { .. } => 2,
        _ => 1,
    };
    assert!(a
        .dofs
        .windows(2)
        .all(|w| group(w[0].kind) <= group(w[1].kind)));
}

#[test]
fn the_tyres_carry_the_total_weight_split_by_the_lever_rule() {
    let sys = system(ASSEMBLY);
    let m = &sys.model;
    let g = m.gravity;
    let placement = sys.placement(&sys.equilibrium, &vec![0.0; m.inputs.len()]);
    let (xf, xr) = (1.2, -1.4); // the half car's axles (postures/vehicles/half-car.yaml)
                                // Each wheel stands on its own tyre; every other body (the sprung body and the occupant) hangs on
                                // the two suspensions, whose loads the lever rule splits by its centre of mass's x.
    let (mut front, mut rear) = (0.0, 0.0);
    for (b, pose) in m.bodies.iter().zip(&placement.bodies) {
        let w = b.mass * g;
        match b.name.as_str() {
            "front_wheel" => front += w,
            "rear_wheel" => rear += w,
            _ => {
                let x = pose.apply(b.com)[0];
                front += w * (x - xr) / (xf - xr);
                rear += w * (xf - x) / (xf - xr);
            }
        }
    }
    let loads = static_z(&sys);
    let f = m.find_support("front_road").unwrap();
    let r = m.find_support("rear_road").unwrap();
    let total = m.total_mass() * g;
    assert!((loads[f] + loads[r] - total).abs() < 1e-6 * total);
    assert!(
        (loads[f] - front).abs() < 1e-6 * total,
        "{} vs {front}",
        loads[f]
    );
    assert!(
        (loads[r] - rear).abs() < 1e-6 * total,
        "{} vs {rear}",
        loads[r]
    );
    // The occupant moves the load forward of the empty car's (it sits ahead of the centre of mass).
    let empty = static_z(&system(HALF));
    assert!(loads[f] - empty[f] > loads[r] - empty[r]);
}

#[test]
fn the_occupant_rests_on_the_seat_as_it_does_on_the_laboratory_platform() {
    let (a, o) = (system(ASSEMBLY), system(OCCUPANT));
    let ea = contacts_as_standalone(&a, &o);
    // The standalone seat pan's load is what the seat pan's couplings carry in the car.
    let eo = o.static_evaluation(&o.equilibrium);
    let offset = a.model.couplings.len() - o.model.couplings.len();
    let scale = o.model.total_mass() * o.model.gravity;
    let pan = o.model.find_support("seat_pan").unwrap();
    let on_pan: f64 = o
        .model
        .couplings
        .iter()
        .enumerate()
        .filter(|(_, c)| matches!(c.b, seatdyn::model::CouplingEnd::Support { support, .. } if support == pan))
        .map(|(i, _)| -ea.couplings[offset + i].normal_force)
        .sum();
    assert!((on_pan - eo.support_forces[pan].y).abs() < 1e-9 * scale);
}

/// Asserts that every occupant coupling of the assembly `a` carries the static forces it carries in the
/// standalone posture `o`; returns the assembly's static evaluation.
fn contacts_as_standalone(a: &System, o: &System) -> seatdyn::mechanics::Evaluation<f64> {
    let (ea, eo) = (
        a.static_evaluation(&a.equilibrium),
        o.static_evaluation(&o.equilibrium),
    );
    let offset = a.model.couplings.len() - o.model.couplings.len();
    let scale = o.model.total_mass() * o.model.gravity;
    for (i, c) in o.model.couplings.iter().enumerate() {
        let (x, y) = (&ea.couplings[offset + i], &eo.couplings[i]);
        assert_eq!(a.model.couplings[offset + i].name, c.name);
        assert!(
            (x.normal_force - y.normal_force).abs() < 1e-9 * scale
                && (x.shear_force - y.shear_force).abs() < 1e-9 * scale,
            "{}: {} / {} N in the car, {} / {} N on the platform",
            c.name,
            x.normal_force,
            x.shear_force,
            y.normal_force,
            y.shear_force
        );
    }
    ea
}

#[test]
fn seat_of_a_rigid_seat_on_a_platform_moving_in_z_is_one() {
    // The quarter car's body moves in z only: the seat pan and the floor, both fixed on it, have the
    // same vertical acceleration, so SEAT = 1 whatever the road (the closed-form limit).
    let sys = mounted(QUARTER, "  link: body\n  point: [0, 0, 0.2]", "");
    let vehicle = Vehicle::new(&sys).unwrap();
    let spectral = class_c_seat(&sys);
    assert!((spectral.seat - 1.0).abs() < 1e-6, "{spectral:?}");
    let bump = RoadSpec::parse("bump:height=0.03,length=0.5").unwrap();
    let time = RideMethod::Time {
        duration: Some(4.0),
        seed: 1,
        dt: 1e-3,
    };
    let timed = evaluate(&vehicle, &bump, 10.0, time, None)
        .unwrap()
        .seat
        .unwrap();
    assert!((timed.seat - 1.0).abs() < 1e-6, "{timed:?}");
    // On the pitching half car the floor, 0.45 m ahead of the seat pan, moves more: SEAT is not 1.
    let s = class_c_seat(&system(ASSEMBLY));
    assert!((s.seat - s.seat_pan_a_w / s.floor_a_w).abs() < 1e-12 && s.seat < 1.0);
}

#[test]
fn a_seat_suspension_carries_the_occupant_and_the_seat() {
    // Every occupant support on the suspended seat: the slide's spring carries the occupant's and the
    // seat's weight, and the tyres the whole.
    let sys = mounted(
        HALF,
        "  link: body\n  point: [0.2, 0, 0]",
        "seat_suspension: { mass: 15, spring: { stiffness: 1.5e4, damping: 800 } }\n",
    );
    let m = &sys.model;
    let slide = m.dofs.iter().position(|d| d.name == "seat").unwrap();
    let s = m.joint_springs.iter().position(|s| s.dof == slide).unwrap();
    let force = -m.joint_springs[s].spring.stiffness * (sys.equilibrium[slide] - sys.joint_rest[s]);
    let occupant = model(OCCUPANT).total_mass();
    let expected = (occupant + 15.0) * m.gravity;
    assert!(
        (force - expected).abs() < 1e-6 * expected,
        "{force} vs {expected}"
    );
    let total: f64 = static_z(&sys).iter().sum();
    assert!((total - m.total_mass() * m.gravity).abs() < 1e-6 * total);
}

/// `seatdyn ride ASSEMBLY args…`.
fn ride_cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args(["ride", repo(ASSEMBLY).to_str().unwrap()])
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn ride_record_writes_a_recording_rerun_reads() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("run.rrd");
    let json = dir.path().join("ride.json");
    let out = ride_cli(&[
        "--road",
        "bump:height=0.03,length=0.5",
        "--speed",
        "10",
        "--duration",
        "2",
        "--record",
        rrd.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (mut chunks, mut head) = (0, false);
    for msg in DecoderApp::decode_lazy(BufReader::new(File::open(&rrd).unwrap())) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("rerun decodes the file") {
            let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
            if !store.is_blueprint() {
                chunks += 1;
                head |= chunk.entity_path().to_string().contains("head");
            }
        }
    }
    assert!(
        chunks > 0 && head,
        "{chunks} chunks, the occupant's head: {head}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(v["seat"]["seat"].as_f64().unwrap() > 0.0);
    // Only one ride has a recording.
    let sweep = ride_cli(&[
        "--road",
        "A,B",
        "--speed",
        "10",
        "--record",
        rrd.to_str().unwrap(),
    ]);
    assert!(!sweep.status.success());
}

#[test]
fn bad_assemblies_are_refused_naming_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = assembly(dir.path(), HALF, "  link: chassis\n  point: [0, 0, 0]", "");
    let e = Model::load(&path).unwrap_err();
    let text = e.to_string();
    assert_eq!(e.location.file, path);
    assert_eq!(e.location.line, Some(6), "{text}");
    assert!(
        text.contains("no link `chassis`") && text.contains("`body`"),
        "{text}"
    );
    // A sensor of the assembly named like an occupant's.
    let path = assembly(dir.path(), HALF, "  link: body", "  head: { link: body }\n");
    let text = Model::load(&path).unwrap_err().to_string();
    assert!(
        text.contains("sensor `head`") && text.contains("normal-backrest-20.yaml"),
        "{text}"
    );
    // An error inside a part keeps that part's file and line.
    let broken = write(
        dir.path(),
        "occupant.yaml",
        &crate::common::read(OCCUPANT)
            .replace(
                "model: ../models/",
                &format!("model: {}/models/", repo("").display()),
            )
            .replace(
                "  neck:          { stiffness: ",
                "  neck:          { stiffness: -",
            ),
    );
    let text = format!(
        "schema: 1\nname: t\nvehicle: {}\noccupant: {}\nmount: {{ link: body }}\n",
        repo(HALF).display(),
        broken.display()
    );
    let path = write(dir.path(), "broken.yaml", &text);
    let e = Model::load(&path).unwrap_err();
    assert_eq!(e.location.file, broken, "{e}");
    assert!(e.location.line.is_some());
    // The same vehicle twice: every name clashes.
    let text = format!(
        "schema: 1\nname: t\nvehicle: {0}\noccupant: {0}\nmount: {{ link: body }}\n",
        repo(HALF).display()
    );
    let e = Model::load(write(dir.path(), "twice.yaml", &text)).unwrap_err();
    assert!(e.to_string().contains("in both"), "{e}");
}

#[test]
fn a_suspended_seat_is_in_equilibrium_between_its_spring_and_the_occupant() {
    // The shipped suspended seat (floor on the body): the slide's spring carries the seat's weight and
    // the vertical forces of the couplings on the seat (seat pan and backrest), and the feet the rest of
    // the occupant's weight, shared as on the platform (the seat is adjusted to its occupant).
    let sys = system("postures/vehicles/half-car-suspended-seat-normal-backrest-20.yaml");
    let m = &sys.model;
    let seat = m.bodies.iter().position(|b| b.name == "seat").unwrap();
    let slide = m.dofs.iter().position(|d| d.name == "seat").unwrap();
    let s = m.joint_springs.iter().position(|s| s.dof == slide).unwrap();
    let spring =
        -m.joint_springs[s].spring.stiffness * (sys.equilibrium[slide] - sys.joint_rest[s]);
    let eval = sys.static_evaluation(&sys.equilibrium);
    // A coupling's force on its b end is +(f_n n + f_t t), n and t b's axes (here on a level seat).
    let vertical = |c: usize| {
        let pitch = m.couplings[c].b_pitch;
        let (f_n, f_t) = (
            eval.couplings[c].normal_force,
            eval.couplings[c].shear_force,
        );
        f_n * pitch.cos() - f_t * pitch.sin()
    };
    let on = |body: usize| -> f64 {
        (0..m.couplings.len())
            .filter(|&c| matches!(m.couplings[c].b, seatdyn::model::CouplingEnd::Body { body: b, .. } if b == body))
            .map(vertical)
            .sum()
    };
    let g = m.gravity;
    let weight = 15.0 * g;
    assert!(
        (spring - weight + on(seat)).abs() < 1e-6 * spring,
        "spring {spring} N, seat {weight} N, couplings {} N",
        on(seat)
    );
    let occupant = model(OCCUPANT).total_mass() * g;
    let feet = m.couplings.iter().position(|c| c.name == "feet").unwrap();
    assert!((-on(seat) - vertical(feet) - occupant).abs() < 1e-6 * occupant);
    // The suspension is adjusted to the occupant: it sits on it as on the laboratory platform.
    contacts_as_standalone(&sys, &system(OCCUPANT));
}
