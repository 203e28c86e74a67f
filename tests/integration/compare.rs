//! `seatdyn compare`: every cell agrees with what the FRF and modes give for the same posture, and SEAT
//! for a flat spectrum agrees with a direct trapezoidal integral.

use std::path::Path;

use seatdyn::analysis::{frequency_response, linearise, modes, Method};
use seatdyn::exposure::weighting::Weighting;
use seatdyn::output::compare_csv::{csv_row, header};
use seatdyn::validation::checks::grid;
use seatdyn::validation::compare::{compare_posture, CompareOptions, Spectrum};

use crate::common::{repo, system, BRANCHED, EXAMPLE};

#[test]
fn rows_agree_with_the_frf_and_the_modes() {
    for rel in [EXAMPLE, BRANCHED] {
        let sys = system(rel);
        let (row, curves) = compare_posture(&sys, &CompareOptions::default()).unwrap();
        let lin = linearise(&sys);
        let freqs = grid();
        let input = sys
            .model
            .find_input(&seatdyn::model::InputId::SEAT_Z)
            .unwrap();
        let frf = frequency_response(&sys.model, &lin, &freqs, &[input], Method::Direct).unwrap();
        for (q, peak_hz, peak) in [
            (
                "AM_seat_pan_z",
                row.features.am_peak_hz,
                row.features.am_peak_kg,
            ),
            (
                "T_head_z",
                row.features.stht_peak_hz,
                row.features.stht_peak,
            ),
        ] {
            let mag: Vec<f64> = frf
                .find_named("seat:z", q)
                .unwrap()
                .iter()
                .map(|z| z.norm())
                .collect();
            let i = (0..mag.len())
                .max_by(|&a, &b| mag[a].total_cmp(&mag[b]))
                .unwrap();
            // The interpolated peak lies within a grid step of the grid maximum, and not below it.
            assert!(
                (peak_hz - freqs[i]).abs() <= 0.01,
                "{rel} {q}: {peak_hz} vs {}",
                freqs[i]
            );
            assert!(peak >= mag[i] && peak < mag[i] * (1.0 + 1e-4), "{rel} {q}");
            let curve = if q == "T_head_z" {
                &curves.stht
            } else {
                &curves.am
            };
            for (a, b) in curve.iter().zip(&mag) {
                assert!((a - b).abs() <= 1e-9 * b, "{rel} {q}: modal vs direct");
            }
        }
        let am0 = frf.find_named("seat:z", "AM_seat_pan_z").unwrap()[0].norm();
        assert!((row.features.am_low_kg - am0).abs() < 1e-9 * am0);
        let m = modes(&lin).unwrap();
        assert_eq!(row.modes.len(), 3);
        for (r, m) in row.modes.iter().zip(&m) {
            assert_eq!(*r, (m.undamped_frequency_hz, m.damping_ratio));
        }
        assert_eq!(row.dofs, sys.model.ndof());
        assert_eq!(row.mass_kg, sys.model.total_mass());
        for (name, load) in ["seat_pan", "backrest", "floor", "steering_wheel"]
            .iter()
            .zip(&row.loads)
        {
            let expect = sys.model.find_support(name).map(|i| lin.static_forces[i]);
            assert_eq!(*load, expect, "{rel} {name}");
        }
        // One cell per header column; the missing steering wheel is blank.
        let cells = csv_row(&row);
        assert_eq!(cells.len(), header().len(), "{cells:?}");
        assert!(
            cells.windows(2).any(|w| w[0].is_empty() && w[1].is_empty()),
            "{cells:?}"
        );
    }
}

#[test]
fn seat_for_a_flat_spectrum_matches_a_direct_integral() {
    let sys = system(EXAMPLE);
    let f: Vec<f64> = (1..=160).map(|i| 0.5 * i as f64).collect(); // 0.5–80 Hz
    let text: String = std::iter::once("frequency_hz,psd_m2s4_per_hz\n".to_string())
        .chain(f.iter().map(|f| format!("{f},0.02\n")))
        .collect();
    let spectrum = Spectrum::parse(Path::new("flat.csv"), &text).unwrap();
    let options = CompareOptions {
        spectrum: Some(spectrum),
        seat_response: Some("T_head_z".parse().unwrap()),
    };
    let (row, _) = compare_posture(&sys, &options).unwrap();
    let (seat, what) = row.seat.unwrap();
    assert_eq!(what, "T_head_z under seat:z");
    // Direct: [∫ |H|² |W|² df / ∫ |W|² df]^½ by the trapezoidal rule (a flat PSD cancels).
    let lin = linearise(&sys);
    let frf = frequency_response(&sys.model, &lin, &f, &[0], Method::Direct).unwrap();
    let h = frf.find_named("seat:z", "T_head_z").unwrap();
    let (mut num, mut den) = (0.0, 0.0);
    for i in 1..f.len() {
        let w = |k: usize| Weighting::Wk.magnitude(f[k]).powi(2);
        let df = f[i] - f[i - 1];
        num += 0.5 * df * (w(i) * h[i].norm_sqr() + w(i - 1) * h[i - 1].norm_sqr());
        den += 0.5 * df * (w(i) + w(i - 1));
    }
    let direct = (num / den).sqrt();
    // The row's FRF is modal, this one direct: they agree to ~1e-9 (docs/model-format.md).
    assert!((seat - direct).abs() < 1e-9 * direct, "{seat} vs {direct}");
    assert!(seat > 0.5 && seat < 2.0, "{seat}");

    // Without a response the seat pan is the rigid support moving with the input: SEAT = 1 exactly.
    let rigid = CompareOptions {
        seat_response: None,
        ..options
    };
    let (row, _) = compare_posture(&sys, &rigid).unwrap();
    assert_eq!(row.seat.unwrap().0, 1.0);
}

#[test]
fn spectrum_errors_name_the_line_and_the_plot_has_every_posture() {
    let p = Path::new("s.csv");
    let e = Spectrum::parse(p, "f,psd\n1,1\n").unwrap_err();
    assert_eq!(e.location.line, Some(1));
    assert!(e
        .hint
        .as_deref()
        .unwrap()
        .contains("frequency_hz,psd_m2s4_per_hz"));
    let e = Spectrum::parse(p, "frequency_hz,psd_m2s4_per_hz\n2,1\n# note\n1,1\n").unwrap_err();
    assert_eq!(e.location.line, Some(4), "{e}");
    let e = Spectrum::parse(p, "frequency_hz,psd_m2s4_per_hz\n1,1\n2,-1\n").unwrap_err();
    assert_eq!(e.location.line, Some(3), "{e}");

    let curves: Vec<_> = [EXAMPLE, BRANCHED]
        .iter()
        .map(|r| {
            compare_posture(&system(r), &CompareOptions::default())
                .unwrap()
                .1
        })
        .collect();
    let svg = seatdyn::output::plots::render_svg(&seatdyn::output::plots::compare_figure(&curves))
        .unwrap();
    for s in [
        "<svg",
        "example-upright",
        "branched-test",
        "frequency (Hz)",
        "|AM_seat_pan_z| (kg)",
        "|T_head_z| (-)",
    ] {
        assert!(svg.contains(s), "{s} missing");
    }
}

#[test]
fn the_command_writes_one_row_per_posture_and_the_plot() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("t.csv"), dir.path().join("p.svg"));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .arg("compare")
        .arg(repo(EXAMPLE))
        .arg(repo(BRANCHED))
        .arg("-o")
        .arg(&csv)
        .arg("--plot")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0], header().join(","));
    assert!(lines[1].starts_with("example-upright,") && lines[2].starts_with("branched-test,"));
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains("branched-test"));
}
