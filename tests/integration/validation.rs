//! `seatdyn validate`: the 1-DoF fit against a synthetic apparent mass, every check on the example
//! posture, and the exit status of the command when a check fails.

use std::f64::consts::PI;
use std::process::Command;

use seatdyn::analysis::linear::eigen::C64;
use seatdyn::validation::checks::{grid, validate_posture};
use seatdyn::validation::one_dof::fit_1dof;
use seatdyn::validation::validate_postures;

use crate::common::{edited_example, system, EXAMPLE};

#[test]
fn the_1dof_fit_recovers_a_synthetic_1dof_apparent_mass() {
    // m0 = 8 kg with the seat, m1 = 45 kg on k, c: f0 = 5.3 Hz, ζ = 0.41.
    let (m0, m1, f0, zeta) = (8.0, 45.0, 5.3, 0.41);
    let k = m1 * (2.0 * PI * f0).powi(2);
    let c = 2.0 * zeta * (k * m1).sqrt();
    let freqs = grid();
    let am = |f: f64| {
        let w = 2.0 * PI * f;
        let kc = C64::new(k, w * c);
        C64::new(m0, 0.0) + kc * m1 / C64::new(k - w * w * m1, w * c)
    };
    let data: Vec<C64> = freqs.iter().map(|&f| am(f) / am(0.5)).collect();
    let fit = fit_1dof(&freqs, &data);
    assert!((fit.f0_hz - f0).abs() < 1e-3, "{fit:?}");
    assert!((fit.zeta - zeta).abs() < 1e-3, "{fit:?}");
    assert!(
        (fit.suspended_share - m1 / (m0 + m1)).abs() < 1e-3,
        "{fit:?}"
    );
}

#[test]
fn every_check_on_the_example_posture_has_a_finite_value() {
    let sys = system(EXAMPLE);
    let r = validate_posture(&sys);
    let ids: Vec<&str> = r.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "am_principal_resonance",
            "stht_principal_resonance",
            "static_apparent_mass",
            "no_low_frequency_am_peak",
            "am_normalised_1dof",
            "cross_axis_am_reported",
        ]
    );
    for c in &r {
        assert!(c.measured.is_finite() && c.applicable, "{c:?}");
        assert_eq!(c.posture, "example-upright");
    }
    // The comparisons need postures that are not shipped yet: reported, not applicable, never passed.
    let all = validate_postures(&[&sys]);
    for id in [
        "backrest_raises_resonance",
        "backrest_angle_effect",
        "erect_raises_resonance",
        "magnitude_softening",
    ] {
        let c = all.iter().find(|c| c.id == id).unwrap();
        assert!(!c.applicable && !c.passed, "{c:?}");
        assert!(c.note.starts_with("not applicable"), "{c:?}");
    }
}

#[test]
fn a_failing_check_makes_validate_exit_1() {
    // The example with seat tissue 1000 times stiffer: the apparent-mass resonance leaves 4–6 Hz. The band is
    // judged on the postures of its data's condition (targets.yaml `judged_on`), so the edited example takes
    // the name of one of them.
    let dir = tempfile::tempdir().unwrap();
    let posture = edited_example(
        dir.path(),
        "stiff.yaml",
        &[
            ("normal: { stiffness: 4.29e4", "normal: { stiffness: 4.29e7"),
            ("name: example-upright", "name: normal-no-backrest"),
        ],
    );
    let report = dir.path().join("report");
    let out = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .arg("validate")
        .arg(&posture)
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("FAILED"), "{stdout}");
    for f in ["results.csv", "results.json", "index.md"] {
        assert!(report.join(f).is_file(), "{f}");
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(report.join("results.json")).unwrap()).unwrap();
    assert_eq!(json.as_array().unwrap().len(), 11);
}
