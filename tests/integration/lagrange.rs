//! The engine's equations against an independent derivation: tests/reference/lagrange.py builds T, V and
//! the Rayleigh function of the branched test body symbolically (sympy) from the same URDF and posture, and
//! differentiates them. Nothing is shared with the Rust code but the files.

use seatdyn::mechanics::tangent::State;
use seatdyn::mechanics::{ContactLaw, Tangent};
use serde_json::Value;

use crate::common::{read, system, BRANCHED};

fn reference() -> Value {
    serde_json::from_str(&read("tests/data/branched_linear.json")).unwrap()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Largest |a − b| relative to the largest |b| of the whole matrix.
fn assert_close(name: &str, got: &nalgebra::DMatrix<f64>, want: &[Vec<f64>], sign: f64, tol: f64) {
    let scale = want
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(1e-300);
    for (i, row) in want.iter().enumerate() {
        for (j, w) in row.iter().enumerate() {
            let g = sign * got[(i, j)];
            assert!(
                (g - w).abs() <= tol * scale,
                "{name}[{i},{j}]: engine {g:.15e}, sympy {w:.15e}"
            );
        }
    }
}

fn check_state(key: &str) {
    let r = reference();
    let sys = system(BRANCHED);
    let st = &r[key];
    let q = vector(&st["q"]);
    let n = q.len();
    assert_eq!(n, sys.model.ndof());
    let z = vec![0.0; n];
    let zu = vec![0.0; sys.model.inputs.len()];
    let t = Tangent::at(
        &sys,
        State {
            q: &q,
            qd: &z,
            qdd: &z,
            u: &zu,
            ud: &zu,
        },
        ContactLaw::Bilateral,
    );
    assert_close("M", &t.m, &matrix(&st["M"]), 1.0, 1e-12);
    assert_close("K", &t.k, &matrix(&st["K"]), 1.0, 1e-11);
    assert_close("C", &t.c, &matrix(&st["C"]), 1.0, 1e-12);
    assert_close("Bd", &t.r_u, &matrix(&st["Bd"]), -1.0, 1e-11);
    assert_close("Bv", &t.r_ud, &matrix(&st["Bv"]), -1.0, 1e-12);
    let eval = sys.static_evaluation(&q);
    let qref = vector(&st["Q"]);
    let scale = qref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (i, w) in qref.iter().enumerate() {
        assert!(
            (-eval.residual[i] - w).abs() < 1e-11 * scale,
            "Q[{i}]: {} vs {w}",
            -eval.residual[i]
        );
    }
    for (s, support) in sys.model.supports.iter().enumerate() {
        let fs = &st["support_forces_n"][&support.name];
        let f = [fs["x"].as_f64().unwrap(), fs["z"].as_f64().unwrap()];
        let got = eval.support_forces[s];
        assert!(
            (got.x - f[0]).abs() < 1e-9 && (got.y - f[1]).abs() < 1e-9,
            "{}: {got:?} vs {f:?}",
            support.name
        );
    }
}

#[test]
fn linearisation_at_a_stretched_state_matches_the_symbolic_lagrangian() {
    check_state("eval");
}

#[test]
fn linearisation_at_the_posture_matches_the_symbolic_lagrangian() {
    check_state("posture_state");
}

#[test]
fn settled_equilibrium_matches_the_symbolic_solution() {
    let r = reference();
    let sys = system(BRANCHED);
    let want = vector(&r["equilibrium"]["q"]);
    for (i, w) in want.iter().enumerate() {
        assert!(
            (sys.equilibrium[i] - w).abs() < 1e-9,
            "{}: {} vs {w}",
            sys.model.dofs[i].name,
            sys.equilibrium[i]
        );
    }
}
