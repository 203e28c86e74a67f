//! The published multibody models (`postures/published/`: Liang & Chiang 2008, Cho & Yoon 2001) against
//! `tests/reference/published.py`, an independent sympy derivation of the same files (several free roots,
//! bushings with a pitch component, series cushions, `preload: hold`) that shares nothing with the engine but
//! the files: `tests/data/published_reference.json` (layout in tests/reference/README.md). Each posture is
//! checked as it ships (gravity 0, the papers' linear models) and with gravity 9.80665 (the same file, preload:
//! hold; statically unstable for two of them, which the engine must reproduce too).

use nalgebra::{Complex, DMatrix};
use seatdyn::analysis::{frequency_response, linearise, modes, Method};
use seatdyn::mechanics::System;
use serde_json::Value;

use crate::common::{model, read};

/// Posture, degrees of freedom, total mass (kg) as the papers give it.
const POSTURES: [(&str, usize, f64); 5] = [
    ("liang-chiang-2008-no-backrest", 14, 71.32),
    ("liang-chiang-2008-backrest-12", 14, 71.32),
    ("liang-chiang-2008-backrest-21", 14, 71.32),
    ("liang-chiang-2008-no-backrest-damping-swapped", 14, 71.32),
    ("cho-yoon-2001-backrest-21", 9, 56.8),
];
const CASES: [&str; 2] = ["as_shipped", "gravity_9.80665"];
const TOL: f64 = 1e-6;

fn reference() -> Value {
    serde_json::from_str(&read("tests/data/published_reference.json")).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(floats).collect()
}

fn system(name: &str, case: &str) -> System {
    let mut m = model(format!("postures/published/{name}.yaml"));
    if case == "gravity_9.80665" {
        m.gravity = 9.80665;
    }
    System::new(m).unwrap_or_else(|e| panic!("{name} ({case}): {e}"))
}

/// eig(K, M) over the body coordinates (the first `nb`), ascending: the series elements' massless nodes
/// (the last coordinates) are condensed out of K statically (undamped, a series pair is one spring of
/// combined stiffness), K_aa − K_ab K_bb⁻¹ K_ba, then through the Cholesky factor of M.
fn undamped_w2(m: &DMatrix<f64>, k: &DMatrix<f64>, nb: usize) -> Vec<f64> {
    let n = k.nrows();
    let kaa = k.view((0, 0), (nb, nb)).into_owned();
    let k = if nb == n {
        kaa
    } else {
        let kab = k.view((0, nb), (nb, n - nb)).into_owned();
        let kbb = k.view((nb, nb), (n - nb, n - nb)).into_owned();
        kaa - &kab
            * kbb
                .lu()
                .solve(&kab.transpose())
                .expect("node stiffness invertible")
    };
    let m = m.view((0, 0), (nb, nb)).into_owned();
    let l = m.cholesky().expect("M positive definite").l();
    let li = l.try_inverse().unwrap();
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut w2: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
    w2.sort_by(f64::total_cmp);
    w2
}

#[test]
fn published_postures_load_with_their_dofs_and_masses() {
    let r = reference();
    for (name, ndof, mass) in POSTURES {
        let m = model(format!("postures/published/{name}.yaml"));
        assert_eq!(m.body_dofs(), ndof, "{name}");
        let nodes = m.dofs.iter().filter(|d| d.is_node()).count();
        let series = r["postures"][name]["as_shipped"]["series"]
            .as_array()
            .unwrap()
            .len();
        assert_eq!(nodes, series, "{name}: one node per series element");
        assert!(
            (m.total_mass() - mass).abs() < 1e-9,
            "{name}: {} kg",
            m.total_mass()
        );
        let names: Vec<String> = m
            .dofs
            .iter()
            .filter(|d| !d.is_node())
            .map(|d| d.name.clone())
            .collect();
        let want: Vec<String> = r["postures"][name]["dof_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_str().unwrap().to_string())
            .collect();
        assert_eq!(names, want, "{name}: coordinates");
    }
}

#[test]
fn published_mass_matrix_and_undamped_frequencies_match_the_reference() {
    let r = reference();
    for (name, _, _) in POSTURES {
        for case in CASES {
            let st = &r["postures"][name][case];
            let sys = system(name, case);
            let nb = sys.model.body_dofs();
            let lin = linearise(&sys);
            let want_m = matrix(&st["M"]);
            for (i, row) in want_m.iter().enumerate() {
                for (j, w) in row.iter().enumerate() {
                    assert!(
                        (lin.m[(i, j)] - w).abs() <= 1e-12 * (1.0 + w.abs()),
                        "{name} {case} M[{i},{j}]"
                    );
                }
            }
            if nb == sys.model.ndof() {
                // without series nodes the engine's K and C are the reference's (with nodes, K is checked
                // through the condensed undamped problem below and C through the damped eigenvalues)
                for (key, got) in [("K", &lin.k), ("C", &lin.c)] {
                    let want = matrix(&st[key]);
                    let scale = want.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
                    for (i, row) in want.iter().enumerate() {
                        for (j, w) in row.iter().enumerate() {
                            assert!(
                                (got[(i, j)] - w).abs() <= 1e-9 * scale,
                                "{name} {case} {key}[{i},{j}]: engine {}, sympy {w}",
                                got[(i, j)]
                            );
                        }
                    }
                }
            }
            let want = floats(&st["undamped_eigenvalues_w2"]);
            let got = undamped_w2(&lin.m, &lin.k, nb);
            assert_eq!(got.len(), want.len(), "{name} {case}");
            let scale = want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= TOL * w.abs().max(1e-3 * scale),
                    "{name} {case}: undamped w² engine {g}, sympy {w}"
                );
            }
        }
    }
}

#[test]
fn published_damped_eigenvalues_match_the_reference() {
    let r = reference();
    for (name, _, _) in POSTURES {
        for case in CASES {
            let want: Vec<Complex<f64>> = r["postures"][name][case]["damped_eigenvalues"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| Complex::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                .filter(|l| l.im >= 0.0)
                .collect();
            let got = modes(&linearise(&system(name, case))).expect("modes");
            assert_eq!(got.len(), want.len(), "{name} {case}: number of modes");
            for m in &got {
                let l = m.eigenvalue;
                let near = want
                    .iter()
                    .map(|w| (w - l).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    near <= TOL * l.norm().max(1.0),
                    "{name} {case}: eigenvalue {l} not in the reference"
                );
            }
        }
    }
}

#[test]
fn published_seat_to_head_transmissibility_and_apparent_masses_match_the_reference() {
    let r = reference();
    let freqs = floats(&r["frequencies_hz"]);
    for (name, _, _) in POSTURES {
        for case in CASES {
            let st = &r["postures"][name][case]["frf_seat_z"];
            let sys = system(name, case);
            let lin = linearise(&sys);
            let input = sys
                .model
                .find_input(&seatdyn::model::InputId::SEAT_Z)
                .unwrap();
            let mut quantities = vec!["T_head_z".to_string(), "T_head_x".to_string()];
            for s in r["postures"][name]["support_names"].as_array().unwrap() {
                quantities.push(format!("AM_{}_z", s.as_str().unwrap()));
                quantities.push(format!("AM_{}_x", s.as_str().unwrap()));
            }
            for method in [Method::Direct, Method::Auto] {
                let frf = frequency_response(&sys.model, &lin, &freqs, &[input], method).unwrap();
                for q in &quantities {
                    let got = frf
                        .find_named("seat:z", q)
                        .unwrap_or_else(|| panic!("{name}: no {q}"));
                    let (re, im) = (floats(&st[q]["re"]), floats(&st[q]["im"]));
                    let scale = re
                        .iter()
                        .zip(&im)
                        .fold(0.0f64, |a, (x, y)| a.max(x.hypot(*y)));
                    for (k, f) in freqs.iter().enumerate() {
                        let w = Complex::new(re[k], im[k]);
                        assert!(
                            (got[k] - w).norm() <= TOL * w.norm().max(1e-3 * scale),
                            "{name} {case} {q} at {f} Hz ({method:?}): engine {}, sympy {w}",
                            got[k]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn undamped_modes_match_the_reference_and_are_mass_normalised() {
    use seatdyn::analysis::linear::modes::undamped_modes;
    let r = reference();
    for (name, nb, _) in POSTURES {
        for case in CASES {
            let st = &r["postures"][name][case];
            let sys = system(name, case);
            let lin = linearise(&sys);
            let got = undamped_modes(&lin).expect("undamped modes");
            let want = floats(&st["undamped_frequencies_hz"]);
            assert_eq!(got.len(), want.len(), "{name} {case}");
            for (g, w) in got.iter().zip(&want) {
                let scale = want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                assert!(
                    (g.frequency_hz - w).abs() <= TOL * w.abs().max(1e-3 * scale),
                    "{name} {case}: {} Hz, sympy {w} Hz",
                    g.frequency_hz
                );
                // φᵀ M φ = 1 over the body coordinates (the first nb).
                let m = lin.m.view((0, 0), (nb, nb));
                let phi = g.shape.rows(0, nb);
                let norm = (phi.transpose() * m * phi)[(0, 0)];
                assert!((norm - 1.0).abs() < 1e-9, "{name} {case}: φᵀMφ = {norm}");
            }
        }
    }
}

#[test]
fn modes_undamped_gives_the_frequencies_of_the_published_readme() {
    // models/published/README.md, "Modes of the shipped postures": the undamped column of the no-backrest
    // posture as printed there (two decimals).
    let readme = read("models/published/README.md");
    let row = readme
        .lines()
        .filter(|l| l.starts_with("| `liang-chiang-2008-no-backrest` |"))
        // The modes table's row: its second column is the list of frequencies.
        .find(|l| {
            l.split('|')
                .nth(2)
                .is_some_and(|c| c.trim().starts_with(|ch: char| ch.is_ascii_digit()))
        })
        .expect("the README's row");
    let want: Vec<f64> = row
        .split('|')
        .nth(2)
        .unwrap()
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args([
            "modes",
            "--undamped",
            "postures/published/liang-chiang-2008-no-backrest.yaml",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("mode,frequency_hz,omega_squared_per_s2"));
    let got: Vec<f64> = lines
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(got.len(), want.len(), "{text}");
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g - w).abs() <= 0.005 + 1e-9,
            "{g} Hz against the README's {w} Hz"
        );
    }
}
