//! Curve datasets: both CSV layouts (seatdyn's and WebPlotDigitizer's) parse, with ranges (`lower`,
//! `upper`) too; malformed files give errors naming file and line; the metrics are exact on curves made
//! from the model itself (zero error, R² = 1), on a known offset (closed-form r.m.s. error), on ranges built
//! around the model (a known within-range share) and on a curve of a heavier body (the mass-scaled error
//! is zero); a sidecar pairs a curve with several postures and says which were fitted to it, and so does a
//! posture's fit provenance; `seatdyn validate --dataset --report` writes the plots with the expected
//! series.

use std::path::{Path, PathBuf};
use std::process::Command;

use seatdyn::analysis::linear::eigen::C64;
use seatdyn::validation::checks::{
    dataset_checks, posture_response, status, FitUse, PostureResponse,
};
use seatdyn::validation::datasets::{
    compare, compare_mass_scaled, fitted_dataset_stems, CsvLayout, DataRange, Dataset, ModelCurve,
};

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
        (
            d.quantity.to_string().as_str(),
            d.input.to_string().as_str(),
            d.stem().as_str()
        ),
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
    assert!(d.phase_deg.is_none() && d.input == seatdyn::model::InputId::SEAT_Z);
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
    let am = resp
        .get(
            &seatdyn::model::InputId::SEAT_Z,
            &seatdyn::model::QuantityId::AM_SEAT_PAN_Z,
        )
        .unwrap();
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
        r[0].check.note.starts_with("not compared") && r[0].check.note.contains("branched-test"),
        "{:?}",
        r[0].check
    );
    assert!(!r[0].compared() && r[0].fit_use.is_none());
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
        .arg("--verbose")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout
            .lines()
            .next()
            .is_some_and(|l| l.contains(" checks: ")),
        "the summary comes first: {stdout}"
    );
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
    // The page to open: self-contained, what failed first, then the datasets, then every posture.
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    let at = |s: &str| {
        html.find(s)
            .unwrap_or_else(|| panic!("index.html lacks {s}"))
    };
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<svg"));
    assert!(at("What failed and why") < at("Datasets against their range bands"));
    assert!(at("Datasets against their range bands") < at("Every posture"));
    assert!(!html.contains("<script") && !html.contains("src=\"http"));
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
    // 11 checks of one posture (6 of its own, 4 across postures, the softening), then one row per dataset: fg, and each shipped one (none pairs the
    // example, so each is one row "not compared").
    let shipped = common::files_in("data/biodynamics/curves", "csv").len();
    assert_eq!(results.as_array().unwrap().len(), 11 + 1 + shipped);
    assert!(index.contains("not compared"), "{index}");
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

#[test]
fn ranges_load_in_any_column_order_and_the_mean_may_lie_outside() {
    let dir = tempfile::tempdir().unwrap();
    let csv = "# idealised range\nfrequency_hz,magnitude,lower,upper\n1,1.0,0.9,1.1\n4,1.6,1.3,1.8\n8,0.7,0.75,0.9\n";
    let d = Dataset::load(write(dir.path(), "range", csv, SIDECAR)).unwrap();
    assert_eq!(
        d.range,
        Some(DataRange {
            lower: vec![0.9, 1.3, 0.75],
            upper: vec![1.1, 1.8, 0.9],
        })
    );
    assert!(d.phase_deg.is_none());
    // Phase and range together, the optional columns in another order.
    let csv = "frequency_hz,magnitude,upper,phase_deg,lower\n1,1.0,1.1,-5,0.9\n4,1.6,1.8,-60,1.3\n8,0.7,0.9,-140,0.5\n";
    let d = Dataset::load(write(dir.path(), "both", csv, SIDECAR)).unwrap();
    assert_eq!(d.phase_deg.as_deref(), Some(&[-5.0, -60.0, -140.0][..]));
    assert_eq!(d.range.as_ref().unwrap().lower, [0.9, 1.3, 0.5]);
    assert_eq!(d.range.as_ref().unwrap().upper, [1.1, 1.8, 0.9]);
    // Without range columns there is no range.
    let d = Dataset::load(write(
        dir.path(),
        "plain",
        "frequency_hz,magnitude\n1,1\n2,2\n3,1\n",
        SIDECAR,
    ))
    .unwrap();
    assert!(d.range.is_none());
}

#[test]
fn a_range_with_lower_above_upper_and_bad_posture_lists_are_refused_at_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let good = "frequency_hz,magnitude\n1,1.0\n4,1.8\n8,0.6\n";
    // (stem, CSV, sidecar, where, what). Ranges: lower > upper at its row; one range column without the
    // other and an unknown column at the header; a negative limit at its row. Sidecars: a fitted posture
    // the sidecar does not pair, an empty list, a posture listed twice, at the key's line.
    for (stem, csv, yaml, at, what) in [
        (
            "swapped",
            "# comment\nfrequency_hz,magnitude,lower,upper\n1,1.0,0.9,1.1\n4,1.6,1.8,1.3\n8,0.7,0.6,0.9\n",
            SIDECAR,
            "swapped.csv:4",
            "lower 1.8 is above upper 1.3",
        ),
        (
            "half",
            "frequency_hz,magnitude,lower\n1,1.0,0.9\n4,1.6,1.3\n8,0.7,0.6\n",
            SIDECAR,
            "half.csv:1",
            "`lower` without `upper`",
        ),
        (
            "unknown",
            "frequency_hz,magnitude,sd\n1,1.0,0.1\n4,1.6,0.1\n8,0.7,0.1\n",
            SIDECAR,
            "unknown.csv:1",
            "unknown column `sd`",
        ),
        (
            "negative",
            "frequency_hz,magnitude,lower,upper\n1,1.0,0.9,1.1\n4,1.6,-1.3,1.8\n8,0.7,0.6,0.9\n",
            SIDECAR,
            "negative.csv:3",
            ">= 0",
        ),
        (
            "fitted",
            good,
            "quantity: T_head_z\nposture: [a, b]\nfitted: [c]\nsource: s\n",
            "fitted.yaml:3",
            "`c`",
        ),
        (
            "empty",
            good,
            "quantity: T_head_z\nposture: []\nsource: s\n",
            "empty.yaml:2",
            "at least one posture",
        ),
        (
            "twice",
            good,
            "quantity: T_head_z\nposture: [a, a]\nsource: s\n",
            "twice.yaml:2",
            "`a` is listed twice",
        ),
    ] {
        let e = load_error(dir.path(), stem, csv, yaml);
        assert!(
            e.contains(at) && e.contains(what) && e.contains("hint:"),
            "{e}"
        );
    }
}

/// The model's own |AM_seat_pan_z| at every `step`-th grid point with a range from `range(k, |AM|)` (k the
/// row), as a seatdyn-layout CSV.
fn own_curve_with_range(
    resp: &PostureResponse,
    step: usize,
    range: impl Fn(usize, f64) -> (f64, f64),
) -> String {
    let f = &resp.frequencies_hz;
    let am = resp
        .get(
            &seatdyn::model::InputId::SEAT_Z,
            &seatdyn::model::QuantityId::AM_SEAT_PAN_Z,
        )
        .unwrap();
    let mut csv = String::from("frequency_hz,magnitude,lower,upper\n");
    for (k, i) in (0..f.len()).step_by(step).enumerate() {
        let h = am[i].norm();
        let (lo, hi) = range(k, h);
        csv += &format!("{},{h},{lo},{hi}\n", f[i]);
    }
    csv
}

#[test]
fn within_range_fraction_counts_the_points_inside_the_range_bounds_included() {
    // Around the model's own curve: row k mod 4 = 0 has the range above the model, 1 below it, 2 has the
    // model exactly on the lower limit, 3 a range about it. Inside: rows 2 and 3 of every four.
    let resp = response(EXAMPLE);
    let dir = tempfile::tempdir().unwrap();
    let csv = own_curve_with_range(&resp, 10, |k, h| match k % 4 {
        0 => (h + 1.0, h + 2.0),
        1 => (h - 2.0, h - 1.0),
        2 => (h, h + 1.0),
        _ => (h - 1.0, h + 1.0),
    });
    let d = Dataset::load(write(dir.path(), "band", &csv, SIDECAR)).unwrap();
    let n = d.freqs.len();
    let inside = (0..n).filter(|k| k % 4 >= 2).count();
    let model = ModelCurve::for_dataset(resp.frf.as_ref().unwrap(), &d).unwrap();
    let m = compare(&d, &model).unwrap();
    assert_eq!(m.points, n);
    assert_eq!(
        m.within_range_fraction,
        Some(inside as f64 / n as f64),
        "{m:?}"
    );
    // No range, no fraction.
    let plain = own_curve_csv(&resp, 10, 0.0, false);
    let d = Dataset::load(write(dir.path(), "plain", &plain, SIDECAR)).unwrap();
    let m = compare(
        &d,
        &ModelCurve::for_dataset(resp.frf.as_ref().unwrap(), &d).unwrap(),
    )
    .unwrap();
    assert_eq!(m.within_range_fraction, None);
}

#[test]
fn the_mass_scaled_error_vanishes_for_a_heavier_copy_of_the_model() {
    // Data = s |AM| with s = body mass / model mass = 1.25: the raw residuals are (1 − s)|AM|, so the raw
    // r.m.s. error is (s − 1) √(mean |AM|²) and the relative one (s − 1)/s; scaled by s, the model is
    // the data (error 0, R² = 1).
    let resp = response(EXAMPLE);
    let s = 1.25;
    let body = s * resp.total_mass_kg;
    let f = &resp.frequencies_hz;
    let am = resp
        .get(
            &seatdyn::model::InputId::SEAT_Z,
            &seatdyn::model::QuantityId::AM_SEAT_PAN_Z,
        )
        .unwrap();
    let mut csv = String::from("frequency_hz,magnitude\n");
    for i in (0..f.len()).step_by(9) {
        csv += &format!("{},{}\n", f[i], s * am[i].norm());
    }
    let dir = tempfile::tempdir().unwrap();
    let yaml = format!("{SIDECAR}body_mass_kg: {body}\n");
    let d = Dataset::load(write(dir.path(), "heavy", &csv, &yaml)).unwrap();
    assert_eq!(d.body_mass_kg, Some(body));
    let c = &dataset_checks(std::slice::from_ref(&resp), std::slice::from_ref(&d))[0];
    let raw = c.metrics.as_ref().unwrap();
    let scaled = c.scaled.as_ref().unwrap();
    let mean_sq = (0..f.len())
        .step_by(9)
        .map(|i| am[i].norm_sqr())
        .sum::<f64>()
        / raw.points as f64;
    assert!(
        (raw.rms_error - (s - 1.0) * mean_sq.sqrt()).abs() < 1e-9,
        "{raw:?}"
    );
    assert!(
        (raw.relative_rms_error - (s - 1.0) / s).abs() < 1e-12,
        "{raw:?}"
    );
    assert!((scaled.factor - s).abs() < 1e-12 && scaled.model_mass_kg == resp.total_mass_kg);
    assert!(scaled.metrics.rms_error < 1e-9, "{scaled:?}");
    assert!(
        (scaled.metrics.goodness_of_fit - 1.0).abs() < 1e-12,
        "{scaled:?}"
    );
    assert!(
        scaled.metrics.peak_magnitude_error.abs() < 1e-9,
        "{scaled:?}"
    );
    assert!(
        c.check.note.contains("scaled to the subjects'"),
        "{}",
        c.check.note
    );
    // Not for a transmissibility, nor for a normalised apparent mass (the factor cancels).
    let model = ModelCurve::for_dataset(resp.frf.as_ref().unwrap(), &d).unwrap();
    for extra in ["normalised: true\n", ""] {
        let q = if extra.is_empty() {
            "T_head_z"
        } else {
            "AM_seat_pan_z"
        };
        let yaml = format!(
            "quantity: {q}\nposture: example-upright\nsource: t\nbody_mass_kg: 80\n{extra}"
        );
        let d = Dataset::load(write(dir.path(), "other", &csv, &yaml)).unwrap();
        assert!(compare_mass_scaled(&d, &model, resp.total_mass_kg)
            .unwrap()
            .is_none());
    }
    let e = load_error(
        dir.path(),
        "zero",
        &csv,
        &format!("{SIDECAR}body_mass_kg: 0\n"),
    );
    assert!(
        e.contains("zero.yaml:4") && e.contains("body_mass_kg"),
        "{e}"
    );
}

#[test]
fn one_sidecar_pairs_several_postures_and_says_which_were_fitted() {
    let example = response(EXAMPLE);
    let branched = response(BRANCHED);
    let dir = tempfile::tempdir().unwrap();
    let csv = "frequency_hz,magnitude\n1,1.0\n4,1.8\n8,0.6\n";
    let yaml = "quantity: T_head_z\nposture: [branched-test, not-loaded, example-upright]\n\
                fitted: [example-upright]\nsource: s\n";
    let d = Dataset::load(write(dir.path(), "multi", csv, yaml)).unwrap();
    assert_eq!(
        d.postures,
        ["branched-test", "not-loaded", "example-upright"]
    );
    let r = dataset_checks(
        &[example.clone(), branched.clone()],
        std::slice::from_ref(&d),
    );
    // One row per loaded posture, in the sidecar's order; the posture not loaded is skipped.
    let rows: Vec<(&str, &str, Option<FitUse>)> = r
        .iter()
        .map(|c| (c.check.id.as_str(), c.check.posture.as_str(), c.fit_use))
        .collect();
    assert_eq!(
        rows,
        [
            ("curve:multi", "branched-test", Some(FitUse::HeldOut)),
            ("curve:multi", "example-upright", Some(FitUse::Sidecar)),
        ]
    );
    assert!(
        r[1].check.note.starts_with("fitted (sidecar)"),
        "{}",
        r[1].check.note
    );
    // `fitted: true` is every posture of the sidecar; the single form still works.
    let d = Dataset::load(write(
        dir.path(),
        "all",
        csv,
        "quantity: T_head_z\nposture: [branched-test, example-upright]\nfitted: true\nsource: s\n",
    ))
    .unwrap();
    assert_eq!(d.fitted, d.postures);
    let d = Dataset::load(write(dir.path(), "one", csv, SIDECAR)).unwrap();
    assert_eq!(
        (d.postures.as_slice(), d.fitted.len()),
        (&["example-upright".to_string()][..], 0)
    );
}

/// Runs `seatdyn validate POSTURES --dataset DATA --report REPORT` (which must not fail with an error) and
/// returns the report's curves.json.
fn validate_curves(postures: &[PathBuf], data: &Path, report: &Path) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .arg("validate")
        .args(postures)
        .arg("--dataset")
        .arg(data)
        .arg("--report")
        .arg(report)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{stderr}");
    serde_json::from_slice(&std::fs::read(report.join("curves.json")).unwrap()).unwrap()
}

#[test]
fn a_posture_fitted_to_a_dataset_by_seatdyn_fit_is_reported_as_fitted() {
    // `seatdyn fit` against a dataset writes `dataset:<path>` into the fitted posture's provenance;
    // `seatdyn validate` then marks that dataset `fitted` for the fitted posture and held out for the
    // original, without a word in the sidecar.
    let dir = tempfile::tempdir().unwrap();
    let input = common::example_copy(dir.path());
    let data = dir.path().join("curves");
    let resp = response(EXAMPLE);
    write(
        &data,
        "own-am",
        &own_curve_csv(&resp, 25, 0.0, true),
        "quantity: AM_seat_pan_z\nposture: [example-upright, example-fitted]\nnormalised: true\nsource: the model (test)\n",
    );
    let fitted = dir.path().join("fitted.yaml");
    let target = format!("--target=dataset:{}", data.join("own-am.csv").display());
    let out = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .arg("fit")
        .args([input.as_os_str(), target.as_ref()])
        .args(
            "--param couplings.ischial.normal.stiffness=1e4:2e5 --starts 1 --max-iters 3"
                .split(' '),
        )
        .args(["--name", "example-fitted", "-o"])
        .arg(&fitted)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_eq!(fitted_dataset_stems(&read(&fitted)), ["own-am"]);
    let report = dir.path().join("report");
    let curves = validate_curves(&[input, fitted], &data, &report);
    let rows: Vec<(&str, bool, &str)> = curves
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["posture"].as_str().unwrap(),
                c["fitted"].as_bool().unwrap(),
                c["fit_use"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        rows,
        [
            ("example-upright", false, "held_out"),
            ("example-fitted", true, "fit_provenance"),
        ]
    );
    let csv = read(report.join("curves.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for col in [
        "fitted",
        "within_range_fraction",
        "rms_error_scaled",
        "relative_rms_error_scaled",
    ] {
        assert!(header.contains(&col), "{col} missing from {header:?}");
    }
    // Both postures' model lines in the dataset's one figure.
    let svg = read(report.join("plots/curve-own-am.svg"));
    for posture in ["example-upright", "example-fitted"] {
        assert!(svg.contains(&format!("model ({posture})")), "{posture}");
    }
}

#[test]
fn the_shipped_datasets_compare_with_their_postures() {
    // The measured curves ship with ranges and body masses; each compares with the postures of the run its
    // sidecar pairs: our occupant and, beside it, the published Liang & Chiang model (the other published
    // postures the sidecars name are not loaded here and are skipped without an error).
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report");
    let postures = [
        "erect-no-backrest",
        "normal-backrest-vertical",
        "published/liang-chiang-2008-no-backrest",
    ]
    .map(|p| repo(format!("postures/{p}.yaml")));
    let curves = validate_curves(&postures, &repo("data/biodynamics/curves"), &report);
    let rows = |id: &str| -> Vec<serde_json::Value> {
        let id = format!("curve:{id}");
        let v = curves.as_array().unwrap();
        v.iter().filter(|c| c["id"] == id).cloned().collect()
    };
    // The occupant's joint fit used the STHT curve (its postures' headers name it) and held the AM out.
    for (id, erect_fitted) in [
        ("boileau-wu-rakheja-1998-idealised-am", false),
        ("boileau-wu-rakheja-1998-idealised-stht", true),
    ] {
        let r = rows(id);
        let who: Vec<(&str, bool)> = r
            .iter()
            .map(|c| {
                (
                    c["posture"].as_str().unwrap(),
                    c["fitted"].as_bool().unwrap(),
                )
            })
            .collect();
        // The published model presents its fit to these data: not held out.
        assert_eq!(
            who,
            [
                ("erect-no-backrest", erect_fitted),
                ("liang-chiang-2008-no-backrest", true)
            ]
        );
        for c in &r {
            assert_eq!(c["metrics"]["points"], 17);
            let w = c["metrics"]["within_range_fraction"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&w), "{c}");
            // No mean body mass in the source: no mass-scaled comparison.
            assert!(c["body_mass_kg"].is_null() && c["scaled"].is_null(), "{c}");
        }
        // One figure with both models, the range as a band; the printed model's undamped resonance
        // (STHT 8.9, apparent mass 612 kg) runs off the axis, and its legend says so.
        let svg = read(report.join(format!("plots/curve-{id}.svg")));
        for text in [
            "<polygon",
            "range of the data",
            "model (erect-no-backrest)",
            "above the axis",
        ] {
            assert!(svg.contains(text), "{id} lacks {text}");
        }
    }
    let bvf = &rows("wang-rakheja-boileau-2004-bvf-am")[0];
    assert_eq!(bvf["posture"], "normal-backrest-vertical");
    assert_eq!(bvf["body_mass_kg"], 70.8);
    // 44 points from 0.25 to 40 Hz, of which 28 lie in the model's 0.5-20 Hz.
    let m = &bvf["metrics"];
    assert!(m["points"] == 28 && m["excluded"] == 16, "{m}");
    let f = bvf["scaled"]["factor"].as_f64().unwrap();
    assert!((f - 70.8 / bvf["scaled"]["model_mass_kg"].as_f64().unwrap()).abs() < 1e-12);
    for id in [
        "wang-rakheja-boileau-2004-nvf-am",
        "fairley-griffin-1989-1dof-normalised-am",
    ] {
        let r = &rows(id)[0];
        assert!(r["compared"] == false && r["status"] == "n/a", "{r}");
    }
}
