//! Curve datasets: both CSV layouts (seatdyn's and WebPlotDigitizer's) parse; malformed files give errors
//! naming file and line; the metrics are exact on curves made from the model itself (zero error, R² = 1)
//! and on a known offset (closed-form r.m.s. error); `seatdyn validate --dataset --report` writes the plots
//! with the expected series.

use std::path::{Path, PathBuf};
use std::process::Command;

use seatdyn::analysis::eigen::C64;
use seatdyn::validation::checks::{dataset_checks, posture_response, status, PostureResponse};
use seatdyn::validation::datasets::{compare, CsvLayout, Dataset, ModelCurve};

use crate::common::{self, read, repo, system, BRANCHED, EXAMPLE};

fn response(posture: &str) -> PostureResponse {
    posture_response(&system(posture))
}

/// Writes `<dir>/<stem>.csv` and its sidecar, returns the CSV path.
fn write(dir: &Path, stem: &str, csv: &str, yaml: &str) -> PathBuf {
    common::write(dir, &format!("{stem}.yaml"), yaml);
    common::write(dir, &format!("{stem}.csv"), csv)
}

const SIDECAR: &str = "quantity: AM_seat_pan_z\nposture: example-upright\nsource: test\n";

/// The error text of a dataset that must not load.
fn load_error(dir: &Path, stem: &str, csv: &str, yaml: &str) -> String {
    let p = write(dir, stem, csv, yaml);
    Dataset::load(&p).unwrap_err().to_string()
}

#[test]
fn seatdyn_layout_with_phase_parses() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = "quantity: T_head_z\nposture: p\ninput: seat:z\nmagnitude_ms2_rms: 1.0\n\
                source: a paper, fig. 3\nnote: digitised by hand\n";
    let csv = "# a comment\nfrequency_hz,magnitude,phase_deg\n1,1.0,-2\n2,1.5,-20\n4.5,2.1,-80\n\n8,0.7,-150\n";
    let d = Dataset::load(write(dir.path(), "stht", csv, yaml)).unwrap();
    assert_eq!(d.layout, CsvLayout::Seatdyn);
    assert_eq!(d.freqs, [1.0, 2.0, 4.5, 8.0]);
    assert_eq!(d.magnitude, [1.0, 1.5, 2.1, 0.7]);
    assert_eq!(
        d.phase_deg.as_deref(),
        Some(&[-2.0, -20.0, -80.0, -150.0][..])
    );
    assert_eq!(
        (d.quantity.as_str(), d.input.as_str(), d.stem().as_str()),
        ("T_head_z", "seat:z", "stht")
    );
    assert_eq!(d.magnitude_ms2_rms, Some(1.0));
    assert!(!d.normalised && d.acceptance.is_empty());
}

#[test]
fn webplotdigitizer_single_dataset_exports_parse() {
    let dir = tempfile::tempdir().unwrap();
    // "Download .CSV" of one dataset: no header, `, ` between columns, full-precision numbers.
    let csv = "0.5012345, 1.01\n2.00007, 1.2\n4.98, 1.6\n10.1, 0.6\n";
    let d = Dataset::load(write(dir.path(), "wpd", csv, SIDECAR)).unwrap();
    assert_eq!(d.layout, CsvLayout::WpdSingle);
    assert_eq!(d.freqs, [0.5012345, 2.00007, 4.98, 10.1]);
    assert!(d.phase_deg.is_none() && d.input == "seat:z");
    // In a decimal-comma locale WebPlotDigitizer writes `; ` between columns.
    let d = Dataset::load(write(
        dir.path(),
        "wpd-de",
        "1,5; 1,01\n3; 1,3\n5,25; 1,7\n",
        SIDECAR,
    ))
    .unwrap();
    assert_eq!(d.freqs, [1.5, 3.0, 5.25]);
    assert_eq!(d.magnitude, [1.01, 1.3, 1.7]);
}

#[test]
fn webplotdigitizer_export_all_data_parses_and_picks_a_dataset() {
    let dir = tempfile::tempdir().unwrap();
    // "Export All Data": names row (each followed by an empty cell), axis labels, values; the shorter
    // dataset is padded with empty cells.
    let csv = "erect,,slouched,\nX,Y,X,Y\n1,1.0,1,1.1\n3,1.4,2.5,1.3\n5,2.0,4,1.9\n8,0.8,,\n";
    let yaml = format!("{SIDECAR}wpd_dataset: slouched\n");
    let d = Dataset::load(write(dir.path(), "all", csv, &yaml)).unwrap();
    assert_eq!(d.layout, CsvLayout::WpdMulti);
    assert_eq!(
        (d.freqs.clone(), d.magnitude.clone()),
        (vec![1.0, 2.5, 4.0], vec![1.1, 1.3, 1.9])
    );
    let yaml = format!("{SIDECAR}wpd_dataset: erect\n");
    let d = Dataset::load(write(dir.path(), "all", csv, &yaml)).unwrap();
    assert_eq!(d.freqs, [1.0, 3.0, 5.0, 8.0]);
    // Two datasets and no choice: an error at line 1 that lists the names.
    let e = load_error(dir.path(), "all", csv, SIDECAR);
    assert!(
        e.contains("all.csv:1") && e.contains("`erect`, `slouched`") && e.contains("wpd_dataset"),
        "{e}"
    );
    let e = load_error(
        dir.path(),
        "all",
        csv,
        &format!("{SIDECAR}wpd_dataset: upright\n"),
    );
    assert!(e.contains("no dataset named `upright`"), "{e}");
}

#[test]
fn malformed_datasets_name_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = "frequency_hz,magnitude\n1,50\n4,90\n8,30\n";

    // Missing sidecar.
    let p = common::write(d, "lonely.csv", good);
    let e = Dataset::load(&p).unwrap_err().to_string();
    assert!(e.contains("lonely.yaml") && e.contains("sidecar"), "{e}");

    // Unknown sidecar key: the line of the key.
    let e = load_error(
        d,
        "key",
        good,
        "quantity: AM_seat_pan_z\nposture: p\nsource: s\nfreqency: 3\n",
    );
    assert!(
        e.contains("key.yaml:4") && e.contains("unknown field `freqency`"),
        "{e}"
    );

    // A quantity seatdyn does not report.
    let e = load_error(
        d,
        "q",
        good,
        "quantity: apparent_mass\nposture: p\nsource: s\n",
    );
    assert!(
        e.contains("q.yaml:1") && e.contains("AM_<support>_<x|z>"),
        "{e}"
    );

    // Non-numeric cell.
    let e = load_error(
        d,
        "cell",
        "frequency_hz,magnitude\n1,50\n4,ninety\n8,30\n",
        SIDECAR,
    );
    assert!(
        e.contains("cell.csv:3") && e.contains("`ninety`") && e.contains("magnitude"),
        "{e}"
    );

    // Non-increasing frequency, with the WebPlotDigitizer hint.
    let e = load_error(d, "order", "1, 50\n4, 90\n3, 80\n8, 30\n", SIDECAR);
    assert!(
        e.contains("order.csv:3") && e.contains("does not increase") && e.contains("sort by X"),
        "{e}"
    );

    // Too few points.
    let e = load_error(d, "few", "frequency_hz,magnitude\n1,50\n4,90\n", SIDECAR);
    assert!(e.contains("few.csv:3") && e.contains("at least 3"), "{e}");

    // A row with a missing cell.
    let e = load_error(
        d,
        "short",
        "frequency_hz,magnitude,phase_deg\n1,50,0\n4,90\n8,30,-90\n",
        SIDECAR,
    );
    assert!(e.contains("short.csv:3") && e.contains("2 cells"), "{e}");
}

/// The model's own AM_seat_pan_z at every `step`-th grid point, as a seatdyn-layout CSV (full precision:
/// Rust prints the shortest text that reads back to the same f64, so the frequencies are grid nodes).
fn own_curve_csv(resp: &PostureResponse, step: usize, offset: f64, normalise: bool) -> String {
    let f = &resp.frequencies_hz;
    let am = resp.get("seat:z", "AM_seat_pan_z").unwrap();
    let n = if normalise { am[0] } else { C64::new(1.0, 0.0) };
    let mut csv = String::from("frequency_hz,magnitude,phase_deg\n");
    for i in (0..f.len()).step_by(step) {
        let h = am[i] / n;
        csv += &format!("{},{},{}\n", f[i], h.norm() + offset, h.arg().to_degrees());
    }
    csv
}

#[test]
fn the_models_own_curve_gives_zero_error_and_r2_of_one() {
    let resp = response(EXAMPLE);
    let dir = tempfile::tempdir().unwrap();
    for (stem, normalised) in [("own", false), ("own-normalised", true)] {
        let yaml = format!("{SIDECAR}normalised: {normalised}\n");
        let d = Dataset::load(write(
            dir.path(),
            stem,
            &own_curve_csv(&resp, 7, 0.0, normalised),
            &yaml,
        ))
        .unwrap();
        let c = &dataset_checks(std::slice::from_ref(&resp), std::slice::from_ref(&d))[0];
        let m = c.metrics.as_ref().unwrap();
        assert!(m.rms_error < 1e-12, "{m:?}");
        assert!((m.goodness_of_fit - 1.0).abs() < 1e-12, "{m:?}");
        assert!(
            m.peak_frequency_error_hz.abs() < 1e-12 && m.peak_magnitude_error.abs() < 1e-12,
            "{m:?}"
        );
        assert!(m.phase_rms_error_deg.unwrap() < 1e-9, "{m:?}");
        assert_eq!((m.points, m.excluded), (d.freqs.len(), 0));
        assert_eq!(c.check.id, format!("curve:{stem}"));
        assert_eq!(status(&c.check), "passed", "{:?}", c.check);
    }
}

#[test]
fn a_known_offset_gives_the_closed_form_rms_error() {
    // Data = |AM| + c at every data point: every residual is −c, so the r.m.s. error is c exactly, the
    // peak moves up by c at the same frequency and R² = 1 − n c² / Σ(m_i − m̄)².
    let resp = response(EXAMPLE);
    let c = 3.25;
    let dir = tempfile::tempdir().unwrap();
    let d = Dataset::load(write(
        dir.path(),
        "offset",
        &own_curve_csv(&resp, 13, c, false),
        SIDECAR,
    ))
    .unwrap();
    let model = ModelCurve::for_dataset(resp.frf.as_ref().unwrap(), &d).unwrap();
    let m = compare(&d, &model).unwrap();
    let n = d.magnitude.len() as f64;
    let mean = d.magnitude.iter().sum::<f64>() / n;
    let ss_tot: f64 = d.magnitude.iter().map(|x| (x - mean).powi(2)).sum();
    assert!((m.rms_error - c).abs() < 1e-9, "{m:?}");
    assert!((m.peak_magnitude_error + c).abs() < 1e-9, "{m:?}");
    assert!(m.peak_frequency_error_hz.abs() < 1e-9, "{m:?}");
    assert!(
        (m.goodness_of_fit - (1.0 - n * c * c / ss_tot)).abs() < 1e-12,
        "{m:?}"
    );
}

#[test]
fn datasets_for_other_postures_are_not_applicable_and_missing_quantities_fail() {
    let resp = response(BRANCHED);
    let dir = tempfile::tempdir().unwrap();
    let csv = "frequency_hz,magnitude\n1,1.0\n4,1.8\n8,0.6\n";
    let other = Dataset::load(write(
        dir.path(),
        "other",
        csv,
        "quantity: T_head_z\nposture: normal-no-backrest\nsource: s\n",
    ))
    .unwrap();
    let missing = Dataset::load(write(
        dir.path(),
        "missing",
        csv,
        "quantity: T_t1_z\nposture: branched-test\nsource: s\n",
    ))
    .unwrap();
    let r = dataset_checks(&[resp], &[other, missing]);
    assert_eq!(status(&r[0].check), "n/a");
    assert!(
        r[0].check.note.contains("branched-test"),
        "{:?}",
        r[0].check
    );
    assert_eq!(status(&r[1].check), "FAILED");
    assert!(r[1].check.note.contains("no `T_t1_z`"), "{:?}", r[1].check);
}

#[test]
fn an_acceptance_criterion_decides_pass_or_fail() {
    let resp = response(EXAMPLE);
    let dir = tempfile::tempdir().unwrap();
    let csv = own_curve_csv(&resp, 11, 2.0, false);
    let strict = format!("{SIDECAR}acceptance: {{ max_rms_error: 1.0 }}\n");
    let loose =
        format!("{SIDECAR}acceptance: {{ max_rms_error: 2.5, min_goodness_of_fit: 0.9 }}\n");
    let a = Dataset::load(write(dir.path(), "strict", &csv, &strict)).unwrap();
    let b = Dataset::load(write(dir.path(), "loose", &csv, &loose)).unwrap();
    let r = dataset_checks(&[resp], &[a, b]);
    assert_eq!(
        (status(&r[0].check), status(&r[1].check)),
        ("FAILED", "passed")
    );
}

#[test]
fn validate_writes_the_report_with_plots() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("curves");
    std::fs::create_dir(&data).unwrap();
    // The shipped Fairley & Griffin curve, retargeted at the example posture.
    let shipped = repo("data/biodynamics/curves/fairley-griffin-1989-1dof-normalised-am");
    std::fs::copy(shipped.with_extension("csv"), data.join("fg.csv")).unwrap();
    let yaml = read(shipped.with_extension("yaml"))
        .replace("posture: normal-no-backrest", "posture: example-upright");
    common::write(&data, "fg.yaml", &yaml);
    let report = dir.path().join("report");
    let out = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .arg("validate")
        .arg(repo(EXAMPLE))
        .arg("--dataset")
        .arg(&data)
        .arg("--dataset")
        .arg(repo("data/biodynamics/curves"))
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    // 0 or 1 depending on the example body's checks, never 2 (an error).
    let expected = if stdout.contains("FAILED") { 1 } else { 0 };
    assert_eq!(
        out.status.code(),
        Some(expected),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("curve:fg")
            && stdout.contains("curve:fairley-griffin-1989-1dof-normalised-am")
    );
    let plots = report.join("plots");
    for (file, names) in [
        (
            "example-upright-am_seat_pan_z.svg",
            &[
                "model (example-upright)",
                "|AM_seat_pan_z| (kg)",
                "phase (deg)",
            ][..],
        ),
        (
            "example-upright-am_normalised.svg",
            &[
                "model (example-upright)",
                "Fairley &amp; Griffin (1989) 1-DoF",
            ],
        ),
        (
            "example-upright-t_head_z.svg",
            &["model (example-upright)", "|T_head_z| (-)"],
        ),
        (
            "curve-fg.svg",
            &["model (example-upright)", "data: fg", "frequency (Hz)"],
        ),
    ] {
        let svg =
            std::fs::read_to_string(plots.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(svg.starts_with("<svg"), "{file}");
        for n in names {
            assert!(svg.contains(n), "{file} lacks {n}");
        }
    }
    // The shipped curve names a posture that is not loaded: reported, no plot.
    assert!(!plots
        .join("curve-fairley-griffin-1989-1dof-normalised-am.svg")
        .exists());
    let index = std::fs::read_to_string(report.join("index.md")).unwrap();
    assert!(
        index.contains("plots/curve-fg.svg")
            && index.contains("plots/example-upright-t_head_z.svg")
    );
    let curves: serde_json::Value =
        serde_json::from_slice(&std::fs::read(report.join("curves.json")).unwrap()).unwrap();
    let fg = curves
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "curve:fg")
        .unwrap();
    assert_eq!(fg["metrics"]["points"], 79);
    assert!(fg["metrics"]["rms_error"].as_f64().unwrap() > 0.0);
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(report.join("results.json")).unwrap()).unwrap();
    assert_eq!(results.as_array().unwrap().len(), 10);
    assert!(report.join("curves.csv").is_file() && report.join("results.csv").is_file());
}

#[test]
fn a_malformed_dataset_makes_validate_exit_2_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "bad",
        "frequency_hz,magnitude\n1,50\n4,x\n8,30\n",
        SIDECAR,
    );
    let out = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .arg("validate")
        .arg(repo(EXAMPLE))
        .arg("--dataset")
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("bad.csv:3") && stderr.contains("hint:"),
        "{stderr}"
    );
}
