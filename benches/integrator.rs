//! Time-integration benchmarks (issue 3, "Peers and performance"): seatdyn's generalised-α `simulate` on the
//! 14-DoF-sized benchmark posture (benches/data/chain14.yaml, synthetic numbers) and the shipped example
//! (postures/example-upright.yaml) under a vertical seat sine (4 Hz, 1 m/s²), bilateral contact (as in the
//! MJCF export), ρ∞ = 0.9, default Newton tolerance.
//!
//! Run: `cargo bench --bench integrator` (divan: 1 s of simulated time per iteration, dt = 1 ms). With
//! `SEATDYN_INTEGRATOR_REPORT=1` set, main first runs 60 s at each dt in `REPORT_DTS` and prints one JSON line
//! per (model, dt) to stdout — steps/s (wall clock, one run) and the steady-state head-z transmissibility
//! amplitude (fit over the last 10 s) — for benches/peers/run_mujoco_comparison.sh.

use std::path::PathBuf;
use std::time::Instant;

use divan::{black_box, Bencher};
use seatdyn::analysis::time::integrator::{simulate, SimulationOptions};
use seatdyn::mechanics::{ContactLaw, System};
use seatdyn::model::Model;

/// Excitation frequency (Hz) and acceleration amplitude (m/s²).
const FREQ: f64 = 4.0;
const ACCEL: f64 = 1.0;
const REPORT_DTS: [f64; 4] = [4e-3, 2e-3, 1e-3, 5e-4];
const MODELS: [(&str, &str); 2] = [
    ("chain14", "benches/data/chain14.yaml"),
    ("upright", "postures/example-upright.yaml"),
];

fn system(rel: &str) -> System {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    System::new(Model::load(&path).expect("posture loads")).expect("equilibrium")
}

fn options(duration: f64, dt: f64, output_every: usize) -> SimulationOptions {
    SimulationOptions {
        duration,
        dt,
        output_every,
        contact: ContactLaw::Bilateral,
        ..SimulationOptions::default()
    }
}

/// Runs `duration` s of the seat-z sine; returns (steps/s, head-z transmissibility amplitude over the last 10 s).
fn run(sys: &System, duration: f64, dt: f64) -> (f64, f64) {
    let iz = sys
        .model
        .find_input(&seatdyn::model::InputId::SEAT_Z)
        .expect("seat:z input");
    let head = sys
        .model
        .sensors
        .iter()
        .position(|s| s.name == "head")
        .expect("head sensor");
    let w = 2.0 * std::f64::consts::PI * FREQ;
    let amp = ACCEL / (w * w);
    let input = move |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
        u.fill(0.0);
        ud.fill(0.0);
        udd.fill(0.0);
        u[iz] = amp * (w * t).sin();
        ud[iz] = amp * w * (w * t).cos();
        udd[iz] = -ACCEL * (w * t).sin();
    };
    let opts = options(duration, dt, 1);
    let start = Instant::now();
    let traj = simulate(sys, &input, &opts, &mut |_| {}).expect("simulation runs");
    let rate = (duration / dt).round() / start.elapsed().as_secs_f64();
    // Least-squares fit of a·sin + b·cos + c to the head z acceleration over the last 10 s.
    let mut ata = [[0.0f64; 3]; 3];
    let mut atb = [0.0f64; 3];
    for s in traj.samples.iter().filter(|s| s.t > duration - 10.0) {
        let row = [(w * s.t).sin(), (w * s.t).cos(), 1.0];
        let y = s.sensor_accelerations[head][1];
        for i in 0..3 {
            atb[i] += row[i] * y;
            for j in 0..3 {
                ata[i][j] += row[i] * row[j];
            }
        }
    }
    let a = nalgebra::Matrix3::from_fn(|i, j| ata[i][j]);
    let x = a.lu().solve(&nalgebra::Vector3::from(atb)).expect("fit");
    (rate, x[0].hypot(x[1]) / ACCEL)
}

fn main() {
    if std::env::var_os("SEATDYN_INTEGRATOR_REPORT").is_some() {
        for (label, rel) in MODELS {
            let sys = system(rel);
            for dt in REPORT_DTS {
                let (rate, amplitude) = run(&sys, 60.0, dt);
                println!(
                    "{{\"engine\": \"seatdyn\", \"model\": \"{label}\", \"dt\": {dt}, \"steps_per_s\": {rate}, \"amplitude\": {amplitude}}}"
                );
            }
        }
    }
    divan::main();
}

/// 1 s of simulated time at dt = 1 ms (1000 steps), all samples kept.
#[divan::bench(args = ["chain14", "upright"], sample_count = 10)]
fn simulate_1s_dt_1ms(bencher: Bencher, label: &str) {
    let rel = MODELS.iter().find(|(l, _)| *l == label).expect("model").1;
    let sys = system(rel);
    bencher.bench_local(|| black_box(run(&sys, 1.0, 1e-3)));
}
