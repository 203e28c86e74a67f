//! Ride benchmarks (issue 11, "Performance"), each on the quarter car, the half car and the shipped
//! assembly (the half car with the 14-DoF normal-backrest-20 occupant on its seat,
//! postures/vehicles/half-car-normal-backrest-20.yaml, 18 DoF), whose targets the issue gives:
//! `ride --spectral` on an ISO 8608 class C road at 20 m/s over 2001 frequencies (FRF of every sensor to
//! every axle, the axle cross-spectra, the weighted integrals; target ≤ 5 ms), a spectral sweep of 8
//! classes × 7 speeds on a pool of 2 threads (target ≤ 2 s), and the time domain over a bump, exactly 10 s
//! simulated at dt = 1 ms on one thread (a profile has no fade-in: the ratio to real time is 10 s / the
//! time shown; target ≥ 200×, i.e. ≤ 50 ms).
//!
//! Run: `cargo bench --bench ride`. The vehicle is prepared (equilibrium, linearisation, axles) outside
//! the timed part, as a sweep does once for all its cells. With `SEATDYN_DUMP=1` the assembly's linear
//! model, its axles, the road and seatdyn's spectral results are first written to
//! `target/bench-ride-assembly-linear.json` for benches/peers/ride_scipy.py (the same r.m.s. with numpy and
//! scipy.signal); `bash benches/peers/run_ride_comparison.sh` runs both and prints the ratio.

use std::path::PathBuf;

use divan::{black_box, Bencher};
use seatdyn::batch::Shard;
use seatdyn::mechanics::System;
use seatdyn::model::Model;
use seatdyn::ride::road::RoadSpec;
use seatdyn::ride::sweep::{evaluate, sweep, RideMethod, Vehicle};

const ASSEMBLY: &str = "half-car-normal-backrest-20";

fn main() {
    if std::env::var_os("SEATDYN_DUMP").is_some() {
        let path = dump();
        eprintln!(
            "seatdyn bench: the assembly's linear model and ride written to {}",
            path.display()
        );
    }
    divan::main();
}

fn system(name: &str) -> System {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("postures/vehicles/{name}.yaml"));
    System::new(Model::load(&path).expect("shipped vehicle")).expect("equilibrium")
}

const SPECTRAL: RideMethod = RideMethod::Spectral { points: 2001 };

/// The vehicles: the quarter and half car alone, and the half car with the seat and the occupant.
const VEHICLES: [&str; 3] = ["quarter-car", "half-car", ASSEMBLY];

#[divan::bench(args = VEHICLES)]
fn ride_spectral(bencher: Bencher, name: &str) {
    let sys = system(name);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("iso8608:C").expect("a road");
    bencher.bench(|| black_box(evaluate(&vehicle, &road, 20.0, SPECTRAL, None).expect("ride")));
}

#[divan::bench(args = &VEHICLES[1..], sample_count = 3)]
fn sweep_8_classes_7_speeds_2_threads(bencher: Bencher, name: &str) {
    let sys = system(name);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let roads = RoadSpec::parse_list("A,B,C,D,E,F,G,H").expect("roads");
    let speeds: Vec<f64> = (0..7).map(|i| 10.0 + 5.0 * i as f64).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("2 threads");
    bencher.bench(|| {
        pool.install(|| {
            black_box(sweep(&vehicle, &roads, &speeds, SPECTRAL, None, Shard::ALL).expect("sweep"))
        })
    });
}

#[divan::bench(args = &VEHICLES[1..], sample_count = 5)]
fn time_domain_bump_10s(bencher: Bencher, name: &str) {
    let sys = system(name);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("bump:height=0.05,length=0.5").expect("a road");
    let method = RideMethod::Time {
        duration: Some(10.0),
        seed: 1,
        dt: 1e-3,
    };
    bencher.bench(|| black_box(evaluate(&vehicle, &road, 20.0, method, None).expect("ride")));
}

/// Writes the assembly's linear model, axles, road and spectral ride (class C, 20 m/s) for the peer.
fn dump() -> PathBuf {
    let sys = system(ASSEMBLY);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("iso8608:C").expect("a road");
    let RoadSpec::Iso8608(psd) = &road else {
        unreachable!("a class is a random road")
    };
    let speed = 20.0;
    let ride = evaluate(&vehicle, &road, speed, SPECTRAL, None).expect("ride");
    let matrix = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| m.row(i).iter().copied().collect())
            .collect()
    };
    let lin = &vehicle.lin;
    let rows: Vec<serde_json::Value> = ride
        .sensors
        .iter()
        .map(|r| {
            let s = sys
                .model
                .sensors
                .iter()
                .position(|x| x.name == r.sensor)
                .expect("a sensor");
            serde_json::json!({
                "sensor": r.sensor, "direction": r.direction, "row": 3 * s + r.direction.index(),
                "weighting": r.weighting.name(), "rms": r.rms, "a_w": r.a_w,
            })
        })
        .collect();
    let doc = serde_json::json!({
        "posture": format!("postures/vehicles/{ASSEMBLY}.yaml"),
        "ndof": lin.m.nrows(),
        "m": matrix(&lin.m), "c": matrix(&lin.c), "k": matrix(&lin.k),
        "b_d": matrix(&lin.b_d), "b_v": matrix(&lin.b_v), "sensors": matrix(&lin.sensors),
        "axles": vehicle.axles.iter().map(|a| serde_json::json!({"input": a.input, "lag_m": a.lag_m})).collect::<Vec<_>>(),
        "road": {"gd_n0": psd.gd_n0, "n0": 0.1, "waviness": psd.waviness, "band": [psd.band.0, psd.band.1]},
        "speed_m_s": speed,
        "points": 2001,
        "results": rows,
        "seat": ride.seat,
    });
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench-ride-assembly-linear.json");
    std::fs::write(&path, serde_json::to_string(&doc).expect("json")).expect("write the dump");
    path
}
