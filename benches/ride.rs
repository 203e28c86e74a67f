//! Ride benchmarks (issue 11, "Performance"): `ride --spectral` of the quarter and the half car on an
//! ISO 8608 class C road at 20 m/s over 2001 frequencies (FRF of every sensor to every axle, the axle
//! cross-spectra, the weighted integrals), a spectral sweep of 8 classes × 7 speeds of the half car, and
//! the half car's time domain over a bump, exactly 10 s simulated at dt = 1 ms (a profile has no fade-in:
//! the ratio to real time is 10 s / the time shown).
//!
//! The same three on the shipped assembly (issue 11's performance rows): the half car with the 14-DoF
//! normal-backrest-20 occupant on its seat (postures/vehicles/half-car-normal-backrest-20.yaml,
//! 18 DoF): `ride --spectral` over 2001 frequencies (target ≤ 5 ms), the time domain over exactly 10 s at
//! dt = 1 ms on one thread (target ≥ 200× real time: ≤ 50 ms), and the 8 classes × 7 speeds spectral
//! sweep on a pool of 2 threads (target ≤ 2 s).
//!
//! Run: `cargo bench --bench ride`. The vehicle is prepared (equilibrium, linearisation, axles) outside
//! the timed part, as a sweep does once for all its cells. With `SEATDYN_DUMP=1` the assembly's linear
//! model, its axles, the road and seatdyn's spectral results are first written to
//! `target/bench-ride-assembly-linear.json` for benches/peers/ride_scipy.py (the same r.m.s. with numpy and
//! scipy.signal); `bash benches/peers/run_ride_comparison.sh` runs both and prints the ratio.

use std::path::PathBuf;

use divan::{black_box, Bencher};
use seatdyn::analysis::road::RoadSpec;
use seatdyn::mechanics::System;
use seatdyn::model::Model;
use seatdyn::ride::sweep::{evaluate, sweep, RideMethod, Vehicle};
use seatdyn::validation::sensitivity::Shard;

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

const ASSEMBLY: &str = "half-car-normal-backrest-20";

fn system(name: &str) -> System {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("postures/vehicles/{name}.yaml"));
    System::new(Model::load(&path).expect("shipped vehicle")).expect("equilibrium")
}

const SPECTRAL: RideMethod = RideMethod::Spectral { points: 2001 };

#[divan::bench(args = ["quarter-car", "half-car"])]
fn spectral(bencher: Bencher, name: &str) {
    let sys = system(name);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("iso8608:C").expect("a road");
    bencher.bench(|| black_box(evaluate(&vehicle, &road, 20.0, SPECTRAL, None).expect("ride")));
}

#[divan::bench(sample_count = 5)]
fn spectral_sweep_8_classes_7_speeds(bencher: Bencher) {
    let sys = system("half-car");
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let roads = RoadSpec::parse_list("A,B,C,D,E,F,G,H").expect("roads");
    let speeds: Vec<f64> = (0..7).map(|i| 10.0 + 5.0 * i as f64).collect();
    bencher.bench(|| {
        black_box(sweep(&vehicle, &roads, &speeds, SPECTRAL, None, Shard::ALL).expect("sweep"))
    });
}

#[divan::bench(sample_count = 3)]
fn time_domain_half_car_10s(bencher: Bencher) {
    let sys = system("half-car");
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("bump:height=0.05,length=0.5").expect("a road");
    let method = RideMethod::Time {
        duration: Some(10.0),
        seed: 1,
        dt: 1e-3,
    };
    bencher.bench(|| black_box(evaluate(&vehicle, &road, 20.0, method, None).expect("ride")));
}

#[divan::bench]
fn assembly_spectral_2001_points(bencher: Bencher) {
    let sys = system(ASSEMBLY);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("iso8608:C").expect("a road");
    bencher.bench(|| black_box(evaluate(&vehicle, &road, 20.0, SPECTRAL, None).expect("ride")));
}

#[divan::bench(sample_count = 5)]
fn assembly_time_domain_10s(bencher: Bencher) {
    let sys = system(ASSEMBLY);
    let vehicle = Vehicle::new(&sys).expect("a vehicle");
    let road = RoadSpec::parse("bump:height=0.03,length=0.5").expect("a road");
    let method = RideMethod::Time {
        duration: Some(10.0),
        seed: 1,
        dt: 1e-3,
    };
    bencher.bench(|| black_box(evaluate(&vehicle, &road, 20.0, method, None).expect("ride")));
}

#[divan::bench(sample_count = 3)]
fn assembly_sweep_8_classes_7_speeds_2_threads(bencher: Bencher) {
    let sys = system(ASSEMBLY);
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
