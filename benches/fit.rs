//! Joint fit benchmarks (issue 10, item 2): one cost evaluation and one whole joint fit of the shipped
//! spec models/fits/occupant-joint.yaml (10 parameters, 8 shared and 2 specific, over the occupant's four
//! postures erect-no-backrest, normal-no-backrest, normal-backrest-vertical and normal-backrest-20, and
//! the 5 curve datasets of data/biodynamics/curves), with the spec's starts and iterations. The target is
//! at most 2 minutes for the whole fit on 2 cores (docs/fit.md, "Joint fits").
//!
//! Run: `cargo bench --bench fit`. The whole fit takes seconds per sample, so it takes 2 samples of 1.
//! (divan, like the other benches of this crate.)

use std::path::PathBuf;

use divan::{black_box, Bencher};
use seatdyn::validation::fit::{fit_joint, FitSpec, JointProblem};

fn main() {
    divan::main();
}

fn problem() -> JointProblem {
    let spec = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/fits/occupant-joint.yaml");
    JointProblem::from_spec(FitSpec::load(&spec).expect("shipped spec")).expect("joint problem")
}

/// One evaluation of the cost: every posture with a term, on the frequencies its datasets need.
#[divan::bench]
fn cost_evaluation(bencher: Bencher) {
    let p = problem();
    let v = p.initial_values();
    bencher.bench(|| black_box(p.cost(&v).expect("cost")));
}

/// The whole joint fit: the spec's starts in parallel, Nelder-Mead to its tolerance or max_iters.
#[divan::bench(sample_count = 2, sample_size = 1)]
fn joint_fit_occupant(bencher: Bencher) {
    let p = problem();
    bencher.bench(|| black_box(fit_joint(&p, None).expect("fit")));
}
