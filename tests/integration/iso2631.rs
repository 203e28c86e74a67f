//! ISO 2631-1 evaluation tests (closed forms and the ISO 8041 check values).

use std::f64::consts::{PI, SQRT_2};
use std::io::Write;

use seatdyn::exposure::comfort::{
    comfort_reactions, vector_sum_rms, vector_sum_vdv, ComfortReaction,
};
use seatdyn::exposure::daily::{a8, daily_vdv, vdv_for_duration, DailyAssessment, Exposure};
use seatdyn::exposure::metrics::MetricsAccumulator;
use seatdyn::exposure::third_octave::{band_centre_hz, ThirdOctaveAnalyser};
use seatdyn::exposure::{
    evaluate_record, seat_from_frf, seat_from_frf_bands, ExposureRequest, SeatSpec, SignalSpec,
    Weighting, WeightingFilter, ALL_WEIGHTINGS,
};

/// The ISO 8041-1 check values as shipped with the crate: (weighting, band n, |H|, phase in degrees).
fn check_values() -> Vec<(Weighting, i32, String, Option<String>)> {
    include_str!("../../data/iso8041/weighting_check_values.csv")
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let phase = (!c[4].trim().is_empty()).then(|| c[4].trim().to_string());
            (
                c[0].parse().unwrap(),
                c[1].parse().unwrap(),
                c[3].to_string(),
                phase,
            )
        })
        .collect()
}

/// Half a unit in the last printed digit of `printed` (a decimal string, no exponent).
fn half_last_digit(printed: &str) -> f64 {
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
    0.5 * 10f64.powi(-(decimals as i32))
}

#[test]
fn analytic_weightings_reproduce_every_iso8041_check_value_to_the_printed_precision() {
    let values = check_values();
    assert!(values.len() >= 40, "all check values are tested");
    for (w, n, magnitude, phase) in values {
        let f = 10f64.powf(n as f64 / 10.0);
        let h = w.response(f);
        let m: f64 = magnitude.parse().unwrap();
        // "To four significant figures": the printed digits carry the precision.
        let tolerance = half_last_digit(&magnitude) * (1.0 + 1e-9);
        assert!(
            (h.norm() - m).abs() <= tolerance,
            "{w} at {f:.4} Hz: |H| = {:.6}, ISO prints {m}",
            h.norm()
        );
        if let Some(p) = phase {
            let printed: f64 = p.parse().unwrap();
            let diff = (h.arg().to_degrees() - printed).rem_euclid(360.0);
            let diff = diff.min(360.0 - diff);
            assert!(
                diff <= half_last_digit(&p) * 1.0001,
                "{w} at {f:.4} Hz: phase off by {diff}° from {p}"
            );
        }
    }
}

/// Steady-state r.m.s. of a unit-amplitude sine at `f` through the digital weighting at `fs`, over whole periods
/// after `settle_s` seconds.
fn sine_rms_through(w: Weighting, f: f64, fs: f64, settle_s: f64) -> f64 {
    let mut filter = WeightingFilter::new(w, fs);
    let periods = (2.0 * f).ceil().max(4.0);
    let n_settle = (settle_s * fs) as usize;
    let n_measure = (periods / f * fs).round() as usize;
    let mut sum = 0.0;
    for i in 0..n_settle + n_measure {
        let y = filter.process((2.0 * PI * f * i as f64 / fs).sin());
        if i >= n_settle {
            sum += y * y;
        }
    }
    (sum / n_measure as f64).sqrt()
}

#[test]
fn a_sine_through_each_digital_weighting_keeps_amplitude_times_w_of_f() {
    // A sine of amplitude 1 has r.m.s. 1/√2; weighted, |W(f)|/√2 — within 1.5 % for f ≤ fs/10 (the digital
    // filter's measured error there is 1.2 %, at fs/10; 0.5 % below fs/20).
    for w in ALL_WEIGHTINGS {
        let (fs, settle, freqs): (f64, f64, &[f64]) = if w == Weighting::Wf {
            (50.0, 80.0, &[0.1, 0.2, 0.5, 1.0])
        } else {
            (1000.0, 10.0, &[0.5, 1.0, 4.0, 8.0, 16.0, 31.5, 63.0, 100.0])
        };
        for &f in freqs {
            let expected = w.magnitude(f) / SQRT_2;
            let got = sine_rms_through(w, f, fs, settle);
            let tolerance = if f <= fs / 20.0 { 5e-3 } else { 1.5e-2 };
            assert!(
                (got / expected - 1.0).abs() < tolerance,
                "{w} at {f} Hz: {got} vs |W|/√2 = {expected}"
            );
        }
    }
}

#[test]
fn the_digital_wk_reproduces_the_check_values_with_sines_at_4_khz() {
    // Band n from 0.4 Hz to 100 Hz: the ISO 8041 table through the time-domain filter, to 0.1 %.
    for (w, n, magnitude, _) in check_values()
        .into_iter()
        .filter(|(_, n, _, _)| (-4..=20).contains(n))
    {
        let f = 10f64.powf(n as f64 / 10.0);
        let m: f64 = magnitude.parse().unwrap();
        let got = sine_rms_through(w, f, 4000.0, 8.0) * SQRT_2;
        assert!((got / m - 1.0).abs() < 1e-3, "{w} band {n}: {got} vs {m}");
    }
}

#[test]
fn the_digital_filter_follows_the_analytic_response_at_several_sampling_rates() {
    // Up to fs/10, for fs ≥ 500 Hz (measured, docs/iso2631.md): |H| within 1.5 % of the analytic magnitude, and
    // the complex error |H_d − H_a| within 2 % of the weighting's peak gain (this bounds the error of the
    // weighted signal; phase errors where |W| is tiny, e.g. Wf above 10 Hz, do not matter).
    for fs in [500.0, 1000.0, 2000.0, 4096.0] {
        for w in ALL_WEIGHTINGS {
            let filter = WeightingFilter::new(w, fs);
            let grid: Vec<f64> = (0..=200)
                .map(|i| 0.1 * (fs / 10.0 / 0.1f64).powf(i as f64 / 200.0))
                .collect();
            let peak = grid.iter().map(|&f| w.magnitude(f)).fold(0.0, f64::max);
            for &f in &grid {
                let (a, d) = (w.response(f), filter.response(f));
                let mag_err = (d.norm() / a.norm() - 1.0).abs();
                let complex_err = (d - a).norm() / peak;
                assert!(mag_err < 0.015, "{w} fs {fs} f {f:.2}: |H| error {mag_err}");
                assert!(
                    complex_err < 0.02,
                    "{w} fs {fs} f {f:.2}: complex error {complex_err} of the peak"
                );
            }
        }
    }
}

/// Metrics of `a sin(2πft)` sampled at `fs` for `t_s` seconds, unweighted.
fn sine_metrics(a: f64, f: f64, fs: f64, t_s: f64) -> seatdyn::exposure::SignalMetrics {
    let mut acc = MetricsAccumulator::new(fs);
    for i in 0..(t_s * fs).round() as usize {
        acc.push(a * (2.0 * PI * f * i as f64 / fs).sin());
    }
    acc.metrics()
}

#[test]
fn a_sine_has_rms_a_over_root_2_crest_root_2_and_vdv_a_times_three_t_over_8_to_the_quarter() {
    let (a, f, fs, t) = (2.0, 4.0, 2000.0, 20.0);
    let m = sine_metrics(a, f, fs, t);
    assert!((m.a_w - a / SQRT_2).abs() < 1e-6);
    assert!((m.crest_factor - SQRT_2).abs() < 1e-5);
    // ∫ a⁴ sin⁴ dt = 3 a⁴ T / 8
    assert!((m.vdv / (a * (3.0 * t / 8.0).powf(0.25)) - 1.0).abs() < 1e-6);
    assert!((m.evdv - 1.4 * a / SQRT_2 * t.powf(0.25)).abs() < 1e-6);
    assert!((m.msdv - a / SQRT_2 * t.sqrt()).abs() < 1e-5);
    // VDV/(a_w T^¼) of a sine is (3/8)^¼ √2 ≈ 1.107: no need for the additional methods.
    assert!((m.vdv_ratio() - (3.0f64 / 8.0).powf(0.25) * SQRT_2).abs() < 1e-5);
    assert!(m.basic_method_advice().is_empty());
}

#[test]
fn mtvv_of_a_sine_is_its_running_rms_maximum_in_closed_form() {
    // Linear window τ: max mean square = a²/2 (1 + |sin ωτ|/(ωτ)). With f = 1.25 Hz, τ = 1 s: sin(2.5π) = 1.
    let (a, f, fs) = (1.0, 1.25, 2000.0);
    let m = sine_metrics(a, f, fs, 10.0);
    let wt = 2.0 * PI * f;
    assert!(
        (m.mtvv - a / SQRT_2 * (1.0 + 1.0 / wt).sqrt()).abs() < 1e-4,
        "{}",
        m.mtvv
    );
    // Exponential, steady state: max = a²/2 (1 + 1/√(1 + (2ωτ)²)).
    let expected_exp = a / SQRT_2 * (1.0 + 1.0 / (1.0 + (2.0 * wt).powi(2)).sqrt()).sqrt();
    assert!(
        (m.mtvv_exponential - expected_exp).abs() < 1e-3,
        "{}",
        m.mtvv_exponential
    );
}

#[test]
fn a_single_shock_trips_the_crest_factor_and_mtvv_advice() {
    let fs = 1000.0;
    let mut acc = MetricsAccumulator::new(fs);
    for i in 0..60_000 {
        acc.push(if i == 30_000 {
            50.0
        } else {
            0.1 * (2.0 * PI * 5.0 * i as f64 / fs).sin()
        });
    }
    let m = acc.metrics();
    assert!(m.crest_factor > 9.0 && m.mtvv_ratio() > 1.5 && m.vdv_ratio() > 1.75);
    assert_eq!(m.basic_method_advice().len(), 3);
}

#[test]
fn vector_sum_and_daily_exposure_follow_the_iso_and_directive_arithmetic() {
    // a_v = √((1.4·0.3)² + (1.4·0.4)² + 0.5²) = √(0.1764 + 0.3136 + 0.25) = √0.74
    let a_v = vector_sum_rms(&[(1.4, 0.3), (1.4, 0.4), (1.0, 0.5)]);
    assert!((a_v - 0.74f64.sqrt()).abs() < 1e-12);
    assert!((vector_sum_vdv(&[(1.0, 2.0), (1.0, 2.0)]) - 2.0 * 2f64.powf(0.25)).abs() < 1e-12);
    // 0.8 m/s² for 2 h: A(8) = 0.8 √(2/8) = 0.4; plus 0.6 m/s² for 4 h: √((0.64·2 + 0.36·4)/8) = √0.34
    assert!(
        (a8(&[Exposure {
            a_w: 0.8,
            duration_h: 2.0
        }]) - 0.4)
            .abs()
            < 1e-12
    );
    let two = [
        Exposure {
            a_w: 0.8,
            duration_h: 2.0,
        },
        Exposure {
            a_w: 0.6,
            duration_h: 4.0,
        },
    ];
    assert!((a8(&two) - 0.34f64.sqrt()).abs() < 1e-12);
    // A VDV grows with the fourth root of time: 16× the duration doubles it.
    assert!((vdv_for_duration(3.0, 1800.0, 8.0) - 6.0).abs() < 1e-12);
    assert!((daily_vdv(&[3.0, 3.0]) - 3.0 * 2f64.powf(0.25)).abs() < 1e-12);
    // 0.6 m/s² for 8 h: above the 0.5 action value, below the 1.15 limit, in the 0.45–0.9 caution zone.
    let d = DailyAssessment::new(0.6, 5.0, 3600.0, &[8.0]);
    assert!(d.action_value_exceeded && !d.limit_value_exceeded);
    assert!((d.vdv - 5.0 * 8f64.powf(0.25)).abs() < 1e-12);
}

#[test]
fn comfort_reactions_overlap_as_iso_2631_annex_c_prints_them() {
    assert_eq!(
        comfort_reactions(0.2),
        vec![ComfortReaction::NotUncomfortable]
    );
    assert_eq!(
        comfort_reactions(0.4),
        vec![ComfortReaction::ALittleUncomfortable]
    );
    assert_eq!(
        comfort_reactions(0.9),
        vec![
            ComfortReaction::FairlyUncomfortable,
            ComfortReaction::Uncomfortable
        ]
    );
    assert_eq!(
        comfort_reactions(2.2),
        vec![
            ComfortReaction::VeryUncomfortable,
            ComfortReaction::ExtremelyUncomfortable
        ]
    );
    assert_eq!(
        comfort_reactions(3.0),
        vec![ComfortReaction::ExtremelyUncomfortable]
    );
}

#[test]
fn seat_of_a_frf_is_the_weighted_energy_average_of_the_transmissibility() {
    // Worked example: floor spectrum with two one-third-octave bands, 4 Hz (0.5 m/s²) and 16 Hz (0.5 m/s²);
    // the seat transmits |H| = 2 at 4 Hz and 0.5 at 16 Hz.
    // SEAT = √((4·W4²·0.25 + 0.25·W16²·0.25) / (W4²·0.25 + W16²·0.25)).
    let (f4, f16) = (band_centre_hz(6), band_centre_hz(12));
    let frf_f = [1.0, f4, f16, 100.0];
    let frf_h = [1.0, 2.0, 0.5, 0.1];
    let (w4, w16) = (
        Weighting::Wk.magnitude(f4).powi(2),
        Weighting::Wk.magnitude(f16).powi(2),
    );
    let expected = ((4.0 * w4 + 0.25 * w16) / (w4 + w16)).sqrt();
    let got = seat_from_frf_bands(&frf_f, &frf_h, &[f4, f16], &[0.5, 0.5], Weighting::Wk).unwrap();
    assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
    // A flat transmissibility gives SEAT = that value whatever the PSD.
    let psd_f: Vec<f64> = (1..=200).map(|i| 0.5 * i as f64).collect();
    let psd: Vec<f64> = psd_f.iter().map(|f| 1.0 / (1.0 + f)).collect();
    let flat = seat_from_frf(&[0.1, 200.0], &[0.7, 0.7], &psd_f, &psd, Weighting::Wk).unwrap();
    assert!((flat - 0.7).abs() < 1e-12);
    // An input spectrum outside the FRF is an error, not an extrapolation.
    assert!(seat_from_frf(&[1.0, 50.0], &[1.0, 1.0], &psd_f, &psd, Weighting::Wk).is_err());
}

#[test]
fn a_band_filter_passes_a_sine_at_its_centre_and_rejects_it_two_bands_away() {
    let fs = 1000.0;
    for (n, f) in [(0, band_centre_hz(0)), (18, band_centre_hz(18))] {
        let mut bank = ThirdOctaveAnalyser::new(fs);
        // 200 s: the 1 Hz band (0.23 Hz wide) takes a few seconds to ring up, which costs < 1 % over 200 s.
        for i in 0..(200.0 * fs) as usize {
            bank.push((2.0 * PI * f * i as f64 / fs).sin());
        }
        let levels = bank.levels();
        let at = |k: i32| levels.iter().find(|l| l.band == k).unwrap().rms;
        assert!((at(n) * SQRT_2 - 1.0).abs() < 0.01, "band {n}: {}", at(n));
        assert!(at(n + 2) < 0.05 * at(n) && at(n - 2) < 0.05 * at(n));
    }
}

fn write_record(rows: impl Iterator<Item = String>, header: &str) -> tempfile::NamedTempFile {
    let mut file = tempfile::NamedTempFile::new().unwrap();
    writeln!(file, "{header}").unwrap();
    for row in rows {
        writeln!(file, "{row}").unwrap();
    }
    file.flush().unwrap();
    file
}

#[test]
fn a_seat_that_halves_the_floor_motion_has_a_seat_value_of_one_half() {
    let fs = 500.0;
    let rows = (0..(30.0 * fs) as usize).map(|i| {
        let t = i as f64 / fs;
        let floor = (2.0 * PI * 4.0 * t).sin() + 0.5 * (2.0 * PI * 11.0 * t).sin();
        format!("{t:.4},{},{}", 0.5 * floor, floor)
    });
    let record = write_record(rows, "time_s,a_seat_z,a_floor_z");
    let request = ExposureRequest {
        signals: vec!["a_seat_z:Wk".parse().unwrap()],
        exposure_h: vec![8.0],
        seat: Some("a_seat_z/a_floor_z".parse::<SeatSpec>().unwrap()),
        third_octave: false,
    };
    let report = evaluate_record(record.path(), &request).unwrap();
    assert!((report.seat.unwrap().value - 0.5).abs() < 1e-9);
    // The seat signal's a_w: 0.5·√(W(4)² + 0.25 W(11)²)/√2, up to the start-up transient.
    let expected = 0.5
        * (Weighting::Wk.magnitude(4.0).powi(2) + 0.25 * Weighting::Wk.magnitude(11.0).powi(2))
            .sqrt()
        / SQRT_2;
    assert!((report.signals[0].a_w / expected - 1.0).abs() < 5e-3);
    assert!(
        (report.daily.unwrap().a8 - report.signals[0].a_w).abs() < 1e-12,
        "8 h of exposure: A(8) = a_w"
    );
}

fn error_of(csv: &str, column: &str) -> String {
    let record = write_record(
        csv.lines().skip(1).map(str::to_string),
        csv.lines().next().unwrap(),
    );
    let request = ExposureRequest {
        signals: vec![SignalSpec {
            column: column.into(),
            weighting: Weighting::Wk,
            k: 1.0,
        }],
        ..Default::default()
    };
    evaluate_record(record.path(), &request)
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_records_are_errors_naming_the_line() {
    let good = "time_s,a\n0.0,1\n0.1,2\n0.2,3\n";
    assert!(error_of(good, "b").contains(":1: no column `b`"));
    assert!(error_of("t,a\n0,1\n", "a").contains("no `time_s` column"));
    assert!(error_of("time_s,a\n0.0,1\n0.1,x\n0.2,3\n", "a")
        .contains(":3: column `a`: `x` is not a number"));
    assert!(error_of("time_s,a\n0.0,1\n0.1\n0.2,3\n", "a").contains(":3: 1 cells"));
    assert!(error_of(
        "time_s,a\n0.0,1\n0.001,1\n0.002,1\n0.0015,1\n0.003,1\n",
        "a"
    )
    .contains(":5: time goes from"));
    assert!(error_of(
        "time_s,a\n0.0,1\n0.001,1\n0.002,1\n0.003,1\n0.005,1\n0.006,1\n",
        "a"
    )
    .contains(":6: time step"));
}

#[test]
fn signal_specs_parse_column_weighting_and_factor() {
    let s: SignalSpec = "a_head_z:Wk:1.4".parse().unwrap();
    assert_eq!(
        (s.column.as_str(), s.weighting, s.k),
        ("a_head_z", Weighting::Wk, 1.4)
    );
    assert_eq!("a_x:wd".parse::<SignalSpec>().unwrap().k, 1.0);
    assert!("a_x".parse::<SignalSpec>().is_err());
    assert!("a_x:Wq".parse::<SignalSpec>().is_err());
    assert!("a_x:Wd:-1".parse::<SignalSpec>().is_err());
}
