//! Engine benchmarks (issue 2, "Performance"): posture loading, equilibrium + linearisation, and the FRF of a
//! 14-DoF-sized model (benches/data/chain14.yaml, synthetic numbers) at 2000 log-spaced frequencies, one input
//! (`seat:z`), all outputs, by modal superposition (`Method::Auto`) and by a per-frequency solve
//! (`Method::Direct`).
//!
//! Run: `cargo bench --bench frf`. With `SEATDYN_DUMP=1` set, the linear model, the frequencies and seatdyn's
//! responses are first written to `target/bench-chain14-linear.json` for benches/peers/frf_numpy.py, which
//! computes the same FRF with numpy; `bash benches/peers/run_frf_comparison.sh` runs both pinned to one core
//! and prints the ratios (docs/performance.md).

use std::path::{Path, PathBuf};

use divan::{black_box, Bencher};
use seatdyn::analysis::linear::{eigen, frequencies};
use seatdyn::analysis::{frequency_response, linearise, Frf, LinearModel, Method, QuantityKind};
use seatdyn::mechanics::System;
use seatdyn::model::Model;

/// The FRF grid of the target: 2000 log-spaced frequencies.
const GRID: &str = "0.1:100:2000";
/// The one input of the FRF benchmarks.
const INPUT: &str = "seat:z";

fn main() {
    if std::env::var_os("SEATDYN_DUMP").is_some() {
        let path = dump();
        eprintln!(
            "seatdyn bench: linear model and reference FRF written to {}",
            path.display()
        );
    }
    divan::main();
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn chain14_path() -> PathBuf {
    root().join("benches/data/chain14.yaml")
}

/// The postures to load: the benchmark posture and every shipped one in postures/ (relative paths, for names).
fn postures() -> Vec<String> {
    let mut list = vec!["benches/data/chain14.yaml".to_string()];
    if let Ok(dir) = std::fs::read_dir(root().join("postures")) {
        let mut shipped: Vec<String> = dir
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml")))
            .filter_map(|p| {
                p.file_name()
                    .map(|n| format!("postures/{}", n.to_string_lossy()))
            })
            .collect();
        shipped.sort();
        list.extend(shipped);
    }
    list
}

struct Setup {
    sys: System,
    lin: LinearModel,
    freqs: Vec<f64>,
    input: usize,
}

fn setup() -> Setup {
    let model = Model::load(chain14_path()).expect("benches/data/chain14.yaml loads");
    let input = model
        .find_input(&INPUT.parse().expect("an input id"))
        .expect("chain14 has a seat:z input");
    let sys = System::new(model).expect("chain14 has a static equilibrium");
    let lin = linearise(&sys);
    let freqs = frequencies::logarithmic(GRID).expect("valid grid");
    assert_eq!(freqs.len(), 2000);
    Setup {
        sys,
        lin,
        freqs,
        input,
    }
}

/// 1. Load + validate a posture (URDF + YAML). Target ≤ 5 ms.
#[divan::bench(args = postures())]
fn load_posture(path: &str) -> Model {
    let full = root().join(path);
    Model::load(black_box(&full)).unwrap_or_else(|e| panic!("{path} does not load: {e}"))
}

/// 2. Static equilibrium (System::new, the preload distribution / Newton solve) + linearisation.
#[divan::bench]
fn equilibrium_and_linearise(bencher: Bencher) {
    let model = Model::load(chain14_path()).expect("chain14 loads");
    bencher
        .with_inputs(|| model.clone())
        .bench_values(|m| linearise(&System::new(m).expect("equilibrium")));
}

/// 3. Linearise + FRF, 2000 frequencies, seat:z, all outputs, Method::Auto (modal). Target ≤ 2 ms.
#[divan::bench]
fn linearise_and_frf_modal(bencher: Bencher) {
    let s = setup();
    let frf = frequency_response(&s.sys.model, &s.lin, &s.freqs, &[s.input], Method::Auto).unwrap();
    assert_eq!(
        frf.method,
        Method::Modal,
        "Auto must pick the modal evaluation on chain14"
    );
    bencher.bench(|| {
        let lin = linearise(black_box(&s.sys));
        frequency_response(
            &s.sys.model,
            &lin,
            black_box(&s.freqs),
            &[s.input],
            Method::Auto,
        )
        .unwrap()
    });
}

/// 4. The same with Method::Direct (a complex LU solve per frequency).
#[divan::bench]
fn linearise_and_frf_direct(bencher: Bencher) {
    let s = setup();
    bencher.bench(|| {
        let lin = linearise(black_box(&s.sys));
        frequency_response(
            &s.sys.model,
            &lin,
            black_box(&s.freqs),
            &[s.input],
            Method::Direct,
        )
        .unwrap()
    });
}

/// The FRF alone, from the linear model: the work the numpy peer does (it starts from the same matrices).
mod frf_only {
    use super::*;

    #[divan::bench]
    fn modal(bencher: Bencher) {
        let s = setup();
        bencher.bench(|| {
            frequency_response(
                &s.sys.model,
                black_box(&s.lin),
                black_box(&s.freqs),
                &[s.input],
                Method::Auto,
            )
            .unwrap()
        });
    }

    #[divan::bench]
    fn direct(bencher: Bencher) {
        let s = setup();
        bencher.bench(|| {
            frequency_response(
                &s.sys.model,
                black_box(&s.lin),
                black_box(&s.freqs),
                &[s.input],
                Method::Direct,
            )
            .unwrap()
        });
    }
}

/// Pieces of the modal path, to see where its time goes.
mod pieces {
    use super::*;

    /// Linearisation alone (exact tangent + sensor rows, at the equilibrium).
    #[divan::bench]
    fn linearise_only(bencher: Bencher) {
        let s = setup();
        bencher.bench(|| linearise(black_box(&s.sys)));
    }

    /// The state-space eigendecomposition (complex Schur, eigenvectors, V⁻¹).
    #[divan::bench]
    fn modal_decomposition(bencher: Bencher) {
        let s = setup();
        bencher.bench(|| eigen::decompose(black_box(&s.lin)).expect("decomposes"));
    }

    /// The state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] alone.
    #[divan::bench]
    fn state_matrix(bencher: Bencher) {
        let s = setup();
        bencher.bench(|| eigen::state_matrix(black_box(&s.lin)).expect("M is positive definite"));
    }

    /// The FRF at a single frequency (fixed costs of the modal path: decomposition + setup).
    #[divan::bench]
    fn frf_modal_one_frequency(bencher: Bencher) {
        let s = setup();
        let one = [5.0];
        bencher.bench(|| {
            frequency_response(
                &s.sys.model,
                black_box(&s.lin),
                black_box(&one),
                &[s.input],
                Method::Auto,
            )
            .unwrap()
        });
    }
}

fn matrix(m: &nalgebra::DMatrix<f64>) -> serde_json::Value {
    serde_json::Value::Array(
        m.row_iter()
            .map(|r| r.iter().copied().collect::<Vec<f64>>().into())
            .collect(),
    )
}

/// Writes the linear model, the grid and seatdyn's responses (modal and direct) for the numpy peer.
fn dump() -> PathBuf {
    let s = setup();
    let model = &s.sys.model;
    let modal = frequency_response(model, &s.lin, &s.freqs, &[s.input], Method::Auto).unwrap();
    let direct = frequency_response(model, &s.lin, &s.freqs, &[s.input], Method::Direct).unwrap();
    let responses = |frf: &Frf| -> serde_json::Value {
        frf.quantities
            .iter()
            .enumerate()
            .map(|(q, quantity)| {
                let v = frf.get(0, q);
                let re: Vec<f64> = v.iter().map(|c| c.re).collect();
                let im: Vec<f64> = v.iter().map(|c| c.im).collect();
                (
                    quantity.name.clone(),
                    serde_json::json!({ "re": re, "im": im }),
                )
            })
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    // Where each quantity comes from: sensor rows (3 per sensor, x z pitch) and support force rows (2 per
    // support, x z), as in LinearModel.
    let quantities: Vec<serde_json::Value> = modal
        .quantities
        .iter()
        .map(|q| match q.kind {
            QuantityKind::Transmissibility { sensor, direction } => serde_json::json!({
                "name": q.name, "kind": "T", "row": 3 * sensor + direction.index() }),
            QuantityKind::ApparentMass { support, direction } => serde_json::json!({
                "name": q.name, "kind": "AM", "row": 2 * support + direction.index() }),
            QuantityKind::Impedance { support, direction } => serde_json::json!({
                "name": q.name, "kind": "DPMI", "row": 2 * support + direction.index() }),
        })
        .collect();
    let lin = &s.lin;
    let doc = serde_json::json!({
        "posture": "benches/data/chain14.yaml",
        "note": "synthetic benchmark model, not a body model",
        "ndof": lin.ndof(),
        "input": s.input,
        "input_name": INPUT,
        "frequencies_hz": s.freqs,
        "m": matrix(&lin.m), "c": matrix(&lin.c), "k": matrix(&lin.k),
        "b_d": matrix(&lin.b_d), "b_v": matrix(&lin.b_v),
        "sensors": matrix(&lin.sensors),
        "f_q": matrix(&lin.f_q), "f_qd": matrix(&lin.f_qd),
        "f_u": matrix(&lin.f_u), "f_ud": matrix(&lin.f_ud),
        "quantities": quantities,
        "modal_condition": eigen::decompose(lin).map(|e| e.condition),
        "seatdyn_method": format!("{:?}", modal.method),
        "seatdyn": responses(&modal),
        "seatdyn_direct": responses(&direct),
    });
    let path = root().join("target").join("bench-chain14-linear.json");
    write_atomically(&path, &serde_json::to_vec(&doc).expect("serialisable"));
    path
}

fn write_atomically(path: &Path, bytes: &[u8]) {
    let dir = path.parent().expect("has a parent");
    std::fs::create_dir_all(dir).expect("target/ is writable");
    let tmp = dir.join(".bench-chain14-linear.json.tmp");
    std::fs::write(&tmp, bytes).expect("target/ is writable");
    std::fs::rename(&tmp, path).expect("rename in target/");
}
