//! Batch benchmark (issue 5, "Batches"): Monte Carlo variants of the 14-DoF occupant
//! (postures/normal-no-backrest.yaml), every joint and contact stiffness and damping varied by ±20 %,
//! each variant judged by every validation check on the batch grid (300 log-spaced frequencies,
//! 0.5–20 Hz). The same 200 variants run on all cores (rayon) and on one thread, in one run, so the ratio
//! is measured, not assumed. Target: 10 000 variants in ≤ 10 s on 2 cores, i.e. ≤ 1 ms per variant.
//!
//! Run: `cargo bench --bench batch` (docs/performance.md gives the results).

use std::path::PathBuf;

use divan::{black_box, Bencher};
use seatdyn::analysis::Linearised;
use seatdyn::batch::{Plan, Shard, Vary};
use seatdyn::model::Model;
use seatdyn::validation::sensitivity::{self, batch_checks, batch_grid};

const VARIANTS: usize = 200;

fn main() {
    divan::main();
}

fn setup() -> (Vec<Model>, Plan) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("postures/normal-no-backrest.yaml");
    // As `seatdyn validate --variants` runs it: with only the sensors the checks read.
    let model = sensitivity::batch_model(&Model::load(&path).expect("the shipped posture loads"));
    let vary = ["joints.*", "couplings.*"]
        .iter()
        .map(|p| Vary {
            path: p.to_string(),
            pct: 20.0,
        })
        .collect();
    let plan = Plan {
        variants: VARIANTS,
        vary,
        seed: 1,
        postures: vec![model.name.clone()],
    };
    (vec![model], plan)
}

fn run_batch(bencher: Bencher, threads: usize) {
    let (models, plan) = setup();
    let freqs = batch_grid();
    let check = |s: &[&Linearised]| batch_checks(s, &freqs);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    bencher.bench_local(|| {
        pool.install(|| {
            black_box(sensitivity::run(&models, &plan, Shard::ALL, &check, &|| {}).expect("runs"))
        })
    });
}

/// 200 variants on all cores.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn variants_200_all_cores(bencher: Bencher) {
    run_batch(bencher, 0);
}

/// The same 200 variants on one thread.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn variants_200_one_thread(bencher: Bencher) {
    run_batch(bencher, 1);
}
