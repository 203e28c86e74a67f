//! Excitation signals against closed forms: exact sine after the ramp, d/v/a consistency by central
//! differences, start from rest, random reproducibility / rms / Gaussianity / band, sweep frequency law,
//! pulse closed forms, a CSV record of a sine integrated back to the sine, and error messages.

use seatdyn::excitation::{ExcitationError, Excitations, Signal, RANDOM_DEFAULT_PERIOD};
use std::f64::consts::PI;
use std::path::Path;

use crate::common::{model, write, BRANCHED};

fn signal(spec: &str) -> Signal {
    Signal::parse(spec, Path::new(".")).unwrap_or_else(|e| panic!("{spec}: {e}"))
}

/// Largest |v − ḋ| and |a − v̇| (central differences, step h) over `n` times in [t0, t1], each relative to
/// the largest |v| and |a| seen.
fn consistency(s: &Signal, t0: f64, t1: f64, n: usize, h: f64) -> [f64; 2] {
    let (mut ev, mut ea, mut vmax, mut amax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..n {
        let t = t0 + (t1 - t0) * (i as f64 + 0.37) / n as f64;
        let [_, v, a] = s.at(t);
        let (p, m) = (s.at(t + h), s.at(t - h));
        ev = ev.max((v - (p[0] - m[0]) / (2.0 * h)).abs());
        ea = ea.max((a - (p[1] - m[1]) / (2.0 * h)).abs());
        vmax = vmax.max(v.abs());
        amax = amax.max(a.abs());
    }
    [ev / vmax, ea / amax]
}

#[test]
fn sine_is_exact_after_the_ramp_and_consistent() {
    let (f, amp, phase) = (4.0, 1.5, 30.0f64.to_radians());
    let s = signal("sine(freq=4,accel=1.5,phase_deg=30)");
    assert_eq!(s.ramp(), 0.5); // default: 2 periods
    assert_eq!(s.natural_duration(), None);
    let w = 2.0 * PI * f;
    let mut worst = 0.0f64;
    for i in 0..2000 {
        let t = 0.5 + i as f64 * 0.00377;
        let [d, v, a] = s.at(t);
        let (sn, cs) = (w * t + phase).sin_cos();
        worst = worst
            .max((a - amp * sn).abs() / amp)
            .max((v + amp / w * cs).abs() / (amp / w))
            .max((d + amp / (w * w) * sn).abs() / (amp / (w * w)));
    }
    assert!(
        worst < 1e-12,
        "sine after the ramp: relative error {worst:e}"
    );
    // Ramp included: v = ḋ, a = v̇.
    let [ev, ea] = consistency(&s, 0.0, 2.0, 3000, 1e-5);
    eprintln!("sine: after the ramp {worst:.1e}; central differences v {ev:.1e}, a {ea:.1e}");
    assert!(ev < 1e-7 && ea < 1e-7, "sine consistency {ev:e} {ea:e}");
    // During the ramp the acceleration stays near the nominal amplitude (no overshoot beyond a few %).
    let peak = (0..1000)
        .map(|i| s.at(i as f64 * 5e-4)[2].abs())
        .fold(0.0, f64::max);
    assert!(peak < 1.1 * amp, "ramp overshoot {peak}");
}

/// Every kind: zero at and before t = 0, continuous acceleration out of rest, consistent d, v, a.
#[test]
fn every_kind_starts_from_rest_and_is_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("time_s,a\n");
    for i in 0..=1000 {
        let t = i as f64 * 0.005;
        csv += &format!(
            "{t},{}\n",
            0.3 + (2.0 * PI * 3.0 * t).sin() + 0.5 * (2.0 * PI * 7.3 * t).cos()
        );
    }
    write(dir.path(), "rec.csv", &csv);
    let specs = [
        ("sine(freq=2,accel=1,phase_deg=90)", 6.0),
        ("sine(freq=10,accel=3,ramp=0.05)", 1.0),
        ("sweep(f0=1,f1=20,accel=2,duration=10,law=log)", 10.0),
        ("sweep(f0=30,f1=2,accel=2,duration=8,law=lin)", 8.0),
        ("random(band=1:20,rms=1,seed=5,duration=12)", 12.0),
        ("pulse(peak=30,duration=0.02,start=0.01)", 0.1),
        ("pulse(peak=-15,duration=0.1,shape=bump)", 0.2),
        ("file(path=rec.csv,column=a,scale=2)", 5.0),
    ];
    for (spec, span) in specs {
        let s = Signal::parse(spec, dir.path()).unwrap();
        assert_eq!(s.at(0.0), [0.0; 3], "{spec} at 0");
        assert_eq!(s.at(-1.0), [0.0; 3], "{spec} before 0");
        // Continuity out of rest: at 1e-6 of the span everything is still tiny.
        let early = s.at(1e-6 * span);
        let scale = (0..2000)
            .map(|i| s.at(span * i as f64 / 2000.0)[2].abs())
            .fold(0.0, f64::max);
        assert!(
            early[2].abs() < 1e-3 * scale,
            "{spec}: a jumps at the start: {early:?}"
        );
        assert!(
            early[1].abs() < 1e-6 * scale * span && early[0].abs() < 1e-6 * scale * span * span
        );
        let [ev, ea] = consistency(&s, 0.0, span * 1.1, 4000, 1e-6 * span);
        eprintln!("{spec}: central differences v {ev:.1e}, a {ea:.1e}");
        assert!(
            ev < 1e-6 && ea < 1e-5,
            "{spec}: v vs ḋ {ev:e}, a vs v̇ {ea:e}"
        );
        // Signals with an end come back to rest there (a half-sine keeps its velocity change).
        if let Some(end) = s.natural_duration() {
            let after = s.at(end + 0.01);
            if spec.contains("peak=30") {
                assert!((after[1] - 2.0 * 30.0 * 0.02 / PI).abs() < 1e-12 && after[2] == 0.0);
            } else {
                assert_eq!(after, [0.0; 3], "{spec} after its end");
                let near = s.at(end - 1e-6 * span);
                assert!(
                    near[2].abs() < 1e-3 * scale,
                    "{spec}: a jumps at the end {near:?}"
                );
            }
        }
    }
}

fn random_samples(spec: &str, t0: f64, duration: f64, fs: f64) -> Vec<f64> {
    let s = signal(spec);
    let n = (duration * fs).round() as usize;
    (0..n).map(|i| s.at(t0 + i as f64 / fs)[2]).collect()
}

#[test]
fn random_is_reproducible_gaussian_and_has_its_rms() {
    let spec = "random(band=2:20,rms=1.5,seed=42)";
    let s = signal(spec);
    assert_eq!(s.random_period(), Some(RANDOM_DEFAULT_PERIOD));
    assert_eq!(s.ramp(), 1.0); // 2/A
                               // Reproducibility on short records (small tables).
    let short = "random(band=2:20,rms=1.5,seed=42,duration=20)";
    let (a, same) = (signal(short), signal(short));
    let other = signal("random(band=2:20,rms=1.5,seed=43,duration=20)");
    let (mut diff_same, mut diff_other) = (0.0f64, 0.0f64);
    for i in 0..500 {
        let t = 1.0 + i as f64 * 0.0173;
        diff_same = diff_same.max((a.at(t)[2] - same.at(t)[2]).abs());
        diff_other = diff_other.max((a.at(t)[2] - other.at(t)[2]).abs());
    }
    assert_eq!(diff_same, 0.0, "same seed, same signal");
    assert!(
        diff_other > 1.0,
        "another seed gives another signal ({diff_other})"
    );

    // One full period sampled at 100 Hz (> 4× the band edge): the rms is exact.
    let x: Vec<f64> = (0..(RANDOM_DEFAULT_PERIOD * 100.0) as usize)
        .map(|i| s.at(1.0 + i as f64 / 100.0)[2])
        .collect();
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    let full = rms(&x);
    assert!((full / 1.5 - 1.0).abs() < 1e-4, "rms over a period {full}");
    // A 300 s window (half a period): within 2 %.
    let half = rms(&x[..30_000]);
    assert!((half / 1.5 - 1.0).abs() < 0.02, "rms over 300 s {half}");
    // Gaussian: zero mean, skewness 0, kurtosis 3, 4.55 % beyond 2σ.
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let m2 = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let skew = x.iter().map(|v| (v - mean).powi(3)).sum::<f64>() / n / m2.powf(1.5);
    let kurt = x.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n / (m2 * m2);
    let beyond = x.iter().filter(|v| v.abs() > 2.0 * 1.5).count() as f64 / n;
    eprintln!("random: rms(period) {full:.6}, rms(300 s) {half:.5}, mean {mean:.2e}, skew {skew:.4}, kurtosis {kurt:.4}, P(|x|>2σ) {beyond:.4}");
    assert!(
        mean.abs() < 1e-3 && skew.abs() < 0.05 && (kurt - 3.0).abs() < 0.15,
        "{skew} {kurt}"
    );
    assert!((beyond - 0.0455).abs() < 0.005, "{beyond}");
}

/// Radix-2 FFT (forward), for the spectrum check.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    if n <= 1 {
        return;
    }
    let (mut er, mut ei): (Vec<f64>, Vec<f64>) = (
        re.iter().step_by(2).copied().collect(),
        im.iter().step_by(2).copied().collect(),
    );
    let (mut or, mut oi): (Vec<f64>, Vec<f64>) = (
        re.iter().skip(1).step_by(2).copied().collect(),
        im.iter().skip(1).step_by(2).copied().collect(),
    );
    fft(&mut er, &mut ei);
    fft(&mut or, &mut oi);
    for k in 0..n / 2 {
        let (s, c) = (-2.0 * PI * k as f64 / n as f64).sin_cos();
        let (tr, ti) = (or[k] * c - oi[k] * s, or[k] * s + oi[k] * c);
        re[k] = er[k] + tr;
        im[k] = ei[k] + ti;
        re[k + n / 2] = er[k] - tr;
        im[k + n / 2] = ei[k] - ti;
    }
}

#[test]
fn random_spectrum_is_confined_to_the_band() {
    let (lo, hi, fs, n) = (2.0, 20.0, 128.0, 1usize << 14);
    let x = random_samples("random(band=2:20,rms=1,seed=7)", 1.0, n as f64 / fs, fs);
    // Hann window, then the periodogram.
    let mut re: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| v * (0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos()))
        .collect();
    let mut im = vec![0.0; n];
    fft(&mut re, &mut im);
    let (mut inside, mut outside) = (0.0, 0.0);
    for k in 0..=n / 2 {
        let p = re[k] * re[k] + im[k] * im[k];
        let f = k as f64 * fs / n as f64;
        if (lo..=hi).contains(&f) {
            inside += p;
        } else {
            outside += p;
        }
    }
    let fraction = outside / (inside + outside);
    eprintln!("random: fraction of the power outside [2, 20] Hz: {fraction:.2e}");
    assert!(fraction < 0.01, "{fraction}");
}

/// φ(t) of the documented laws.
fn sweep_phase(f0: f64, f1: f64, duration: f64, log: bool, t: f64) -> f64 {
    if log {
        let k = (f1 / f0).ln() / duration;
        2.0 * PI * f0 * ((k * t).exp() - 1.0) / k
    } else {
        2.0 * PI * (f0 * t + 0.5 * (f1 - f0) / duration * t * t)
    }
}

#[test]
fn sweep_follows_its_frequency_law() {
    for (f0, f1, duration, log) in [
        (1.0f64, 20.0f64, 20.0, true),
        (25.0, 2.0, 10.0, true),
        (2.0, 15.0, 10.0, false),
        (15.0, 3.0, 6.0, false),
    ] {
        let amp = 2.0;
        let spec = format!(
            "sweep(f0={f0},f1={f1},accel={amp},duration={duration},law={})",
            if log { "log" } else { "lin" }
        );
        let s = signal(&spec);
        assert_eq!(s.natural_duration(), Some(duration));
        // The law f(t) and the sweep rate ε = ω'/ω² = (df/dt)/(2πf²).
        let law = |t: f64| -> (f64, f64) {
            let (f, dfdt) = if log {
                let f = f0 * (f1 / f0).powf(t / duration);
                (f, f * (f1 / f0).ln() / duration)
            } else {
                (f0 + (f1 - f0) * t / duration, (f1 - f0) / duration)
            };
            (f, (dfdt / (2.0 * PI * f * f)).abs())
        };
        let (t0, t1) = (2.0 / f0, duration - 2.0 / f1);
        // Zero crossings of the acceleration lie where φ(t) = kπ, up to O(ε³).
        let step = 0.05 / f0.max(f1);
        let acc = |t: f64| s.at(t)[2];
        let (mut t, mut prev) = (t0, acc(t0));
        let (mut crossings, mut worst_phase, mut worst_freq, mut last) =
            (0, 0.0f64, 0.0f64, None::<f64>);
        while t + step < t1 {
            let next = acc(t + step);
            if prev * next < 0.0 {
                let (mut a, mut b) = (t, t + step);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if acc(m) * acc(a) <= 0.0 {
                        b = m
                    } else {
                        a = m
                    }
                }
                let tc = 0.5 * (a + b);
                let k = sweep_phase(f0, f1, duration, log, tc) / PI;
                let eps = law(tc).1;
                let err = (k - k.round()).abs() * PI;
                assert!(
                    err < 60.0 * eps.powi(3) + 1e-9,
                    "{spec}: crossing at {tc}: φ − kπ = {err:e} (ε = {eps})"
                );
                worst_phase = worst_phase.max(err);
                if let Some(tp) = last {
                    // Half a cycle between crossings: the instantaneous frequency at the midpoint.
                    let f = law(0.5 * (tc + tp)).0;
                    worst_freq = worst_freq.max((0.5 / (tc - tp) / f - 1.0).abs());
                }
                last = Some(tc);
                crossings += 1;
            }
            prev = next;
            t += step;
        }
        let expected =
            (sweep_phase(f0, f1, duration, log, t1) - sweep_phase(f0, f1, duration, log, t0)) / PI;
        assert!(
            (crossings as f64 - expected).abs() <= 1.0,
            "{spec}: {crossings} crossings, expected {expected}"
        );
        // Acceleration: A sin φ up to the documented |a − A sin φ| ≤ A(15ε² + 60ε³).
        let (mut worst_amp, mut eps_max) = (0.0f64, 0.0f64);
        for i in 0..5000 {
            let t = t0 + (t1 - t0) * i as f64 / 5000.0;
            let eps = law(t).1;
            let err = (acc(t) - amp * sweep_phase(f0, f1, duration, log, t).sin()).abs() / amp;
            assert!(
                err <= 15.0 * eps * eps + 60.0 * eps.powi(3) + 1e-12,
                "{spec} at {t}: {err} > bound (ε = {eps})"
            );
            worst_amp = worst_amp.max(err);
            eps_max = eps_max.max(eps);
        }
        eprintln!("{spec}: {crossings} crossings of a, max ε {eps_max:.1e}, φ − kπ ≤ {worst_phase:.1e} rad, frequency error {worst_freq:.1e}, |a − A sin φ|/A ≤ {worst_amp:.1e}");
        assert!(
            worst_freq < 2e-3,
            "{spec}: instantaneous frequency error {worst_freq:e}"
        );
    }
}

#[test]
fn pulses_have_their_closed_forms() {
    let s = signal("pulse(peak=20,duration=0.05,start=0.1)");
    assert_eq!(s.natural_duration(), Some(0.15000000000000002));
    assert_eq!(s.at(0.099), [0.0; 3]);
    assert!((s.at(0.125)[2] - 20.0).abs() < 1e-12);
    let dv = 2.0 * 20.0 * 0.05 / PI;
    let [d1, v1, a1] = s.at(0.2);
    let [d2, v2, _] = s.at(0.3);
    assert!((v1 - dv).abs() < 1e-12 && (v2 - dv).abs() < 1e-12 && a1 == 0.0);
    assert!(
        ((d2 - d1) - dv * 0.1).abs() < 1e-12,
        "constant velocity after the half-sine"
    );
    assert!(
        (s.at(0.15 - 1e-9)[0] - 20.0 * 0.05 * 0.05 / PI).abs() < 1e-9,
        "d at the end = peak·T²/π"
    );

    let b = signal("pulse(peak=40,duration=0.2,shape=bump)");
    let (mut amax, mut dmax) = (0.0f64, 0.0f64);
    for i in 0..=2000 {
        let [d, _, a] = b.at(i as f64 * 1e-4);
        amax = amax.max(a.abs());
        dmax = dmax.max(d);
    }
    assert!((amax - 40.0).abs() < 1e-9, "bump peak |a| {amax}");
    assert!(
        (b.at(0.1)[2] + 40.0).abs() < 1e-9,
        "−peak at the top of the bump"
    );
    assert!(
        (dmax - 40.0 * 0.04 / (4.0 * PI * PI)).abs() < 1e-12,
        "bump height {dmax}"
    );
    assert_eq!(b.at(0.2), [0.0; 3]);
}

#[test]
fn file_record_of_a_sine_integrates_to_the_sine() {
    let dir = tempfile::tempdir().unwrap();
    let (f, amp, fs, t_first) = (2.0, 1.2, 200.0, 5.0);
    let w = 2.0 * PI * f;
    let mut csv = String::from("# a 2 Hz sine in g, starting at 5 s\n\"time_s\",a_seat_z,other\n");
    for i in 0..=2000 {
        let t = i as f64 / fs;
        csv += &format!("{},{:.17e},1\n", t_first + t, amp / 9.80665 * (w * t).sin());
    }
    write(dir.path(), "sine.csv", &csv);
    let s = Signal::parse(
        "file(path=sine.csv,column=a_seat_z,scale=9.80665)",
        dir.path(),
    )
    .unwrap();
    assert_eq!(s.natural_duration(), Some(10.0));
    assert_eq!(s.ramp(), 1.0);
    let mut worst = [0.0f64; 3];
    for i in 0..4000 {
        let t = 1.0 + 8.0 * i as f64 / 4000.0 + 1.3e-4; // between samples
        let [d, v, a] = s.at(t);
        let (sn, cs) = (w * t).sin_cos();
        worst[0] = worst[0].max((d + amp / (w * w) * sn).abs() / (amp / (w * w)));
        worst[1] = worst[1].max((v + amp / w * cs).abs() / (amp / w));
        worst[2] = worst[2].max((a - amp * sn).abs() / amp);
    }
    eprintln!("file: relative error of (d, v, a) against the analytic sine: {worst:?}");
    assert!(worst.iter().all(|e| *e < 1e-6), "{worst:?}");
}

#[test]
fn file_errors_name_the_file_line_and_columns() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| write(dir.path(), name, text);
    write("bad.csv", "time_s,a\n0,0\n0.01,1\n0.02,abc\n0.03,0\n");
    write("back.csv", "time_s,a\n0,0\n0.01,1\n0.01,2\n0.03,0\n");
    write("short.csv", "time_s,a\n0,0\n0.01\n");
    write("few.csv", "time_s,a\n0,0\n0.01,1\n");
    let err = |spec: &str| Signal::parse(spec, dir.path()).unwrap_err().to_string();
    let e = err("file(path=bad.csv,column=a)");
    assert!(e.contains("bad.csv:4") && e.contains("`abc`"), "{e}");
    let e = err("file(path=back.csv,column=a)");
    assert!(
        e.contains("back.csv:4") && e.contains("does not increase"),
        "{e}"
    );
    let e = err("file(path=short.csv,column=a)");
    assert!(e.contains("short.csv:3") && e.contains("1 fields"), "{e}");
    let e = err("file(path=few.csv,column=a)");
    assert!(e.contains("at least 4"), "{e}");
    let e = err("file(path=bad.csv,column=acc)");
    assert!(
        e.contains("bad.csv:1") && e.contains("`acc`") && e.contains("time_s, a"),
        "{e}"
    );
    let e = err("file(path=bad.csv,column=a,time=t)");
    assert!(e.contains("no time column `t`"), "{e}");
    let e = err("file(path=missing.csv,column=a)");
    assert!(
        e.contains("missing.csv") && e.contains("cannot read"),
        "{e}"
    );
    let e = err("file(column=a)");
    assert!(e.contains("needs `path`"), "{e}");
}

#[test]
fn bad_specs_name_the_problem_and_the_options() {
    let m = model(BRANCHED);
    let err = |specs: &[&str]| -> ExcitationError {
        let specs: Vec<String> = specs.iter().map(|s| s.to_string()).collect();
        Excitations::parse(&specs, &m, Path::new(".")).unwrap_err()
    };
    let check = |specs: &[&str], needles: &[&str]| {
        let e = err(specs).to_string();
        for n in needles {
            assert!(
                e.contains(n),
                "`{}` should mention `{n}`:\n{e}",
                specs.join(" ")
            );
        }
    };
    let inputs = "seat:z, seat:x, seat:pitch, floor:z";
    check(
        &["seet:z=sine(freq=4,accel=1)"],
        &["no input `seet:z`", inputs],
    );
    check(
        &["seat:y=sine(freq=4,accel=1)"],
        &["no input `seat:y`", inputs],
    );
    check(
        &["seat=sine(freq=4,accel=1)"],
        &["`seat` is not CHANNEL:DIR", "CHANNEL:DIR=KIND"],
    );
    check(&["seat:z sine(freq=4)"], &["no `=`"]);
    check(
        &["seat:z=sin(freq=4,accel=1)"],
        &["unknown kind `sin`", "sine, sweep, random, pulse, file"],
    );
    check(&["seat:z=sine"], &["parentheses", "freq=Hz"]);
    check(&["seat:z=sine(freq=4,accel=1"], &["does not end with `)`"]);
    check(
        &["seat:z=sine(freq=4)"],
        &["sine needs `accel`", "accel=m/s²"],
    );
    check(
        &["seat:z=sine(freq=four,accel=1)"],
        &["`freq=four`", "a number > 0 (Hz)"],
    );
    check(&["seat:z=sine(freq=-4,accel=1)"], &["`freq=-4`", "> 0"]);
    check(&["seat:z=sine(freq=inf,accel=1)"], &["`freq=inf`"]);
    check(
        &["seat:z=sine(frq=4,accel=1)"],
        &["does not take `frq`", "freq, accel, phase_deg, ramp"],
    );
    check(
        &["seat:z=sine(freq=4,freq=5,accel=1)"],
        &["`freq` is given twice"],
    );
    check(
        &["seat:z=sine(freq=4,accel)"],
        &["`accel` is not key=value"],
    );
    check(
        &["seat:z=sweep(f0=1,f1=10,accel=1,duration=10,law=exp)"],
        &["`law=exp`", "one of log, lin"],
    );
    check(
        &["seat:z=sweep(f0=1,f1=10,accel=1,duration=2)"],
        &["ramps", "longer than the sweep duration"],
    );
    check(
        &["seat:z=random(band=20:2,rms=1,seed=1)"],
        &["`band=20:2`", "0 < A < B"],
    );
    check(
        &["seat:z=random(band=2:20,rms=1,seed=-1)"],
        &["`seed=-1`", "integer"],
    );
    check(
        &["seat:z=pulse(peak=1,duration=0.1,shape=square)"],
        &["one of halfsine, bump"],
    );
    check(
        &["seat:z=sine(freq=4,accel=1)", "seat:z=sine(freq=5,accel=1)"],
        &["`seat:z` is already excited by `seat:z=sine(freq=4,accel=1)`"],
    );
    assert!(
        matches!(err(&["seat:z=sine(freq=4)"]), ExcitationError::MissingKey { ref key, .. } if key == "accel")
    );
}

#[test]
fn excitations_fill_the_inputs_in_model_order() {
    let m = model(BRANCHED);
    let specs: Vec<String> = [
        "floor:z=pulse(peak=5,duration=0.5,start=1)",
        " seat:x = sine(freq=2,accel=0.5) ",
        "seat:pitch=sweep(f0=1,f1=4,accel=0.2,duration=12)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let ex = Excitations::parse(&specs, &m, Path::new(".")).unwrap();
    assert_eq!(ex.natural_duration(), Some(12.0));
    let n = m.inputs.len();
    let (mut u, mut ud, mut udd) = (vec![9.0; n], vec![9.0; n], vec![9.0; n]);
    let t = 3.3;
    ex.at(t, &mut u, &mut ud, &mut udd);
    let order = ["seat:z", "seat:x", "seat:pitch", "floor:z"];
    let expect = [
        None,
        Some(signal("sine(freq=2,accel=0.5)")),
        Some(signal("sweep(f0=1,f1=4,accel=0.2,duration=12)")),
        Some(signal("pulse(peak=5,duration=0.5,start=1)")),
    ];
    for (name, e) in order.iter().zip(&expect) {
        let i = m.find_input(&name.parse().unwrap()).unwrap();
        let want = e.as_ref().map_or([0.0; 3], |s| s.at(t));
        assert_eq!([u[i], ud[i], udd[i]], want, "{name}");
    }
    let none = Excitations::parse(&[], &m, Path::new(".")).unwrap();
    assert_eq!(none.natural_duration(), None);
    none.at(t, &mut u, &mut ud, &mut udd);
    assert!(u.iter().chain(&ud).chain(&udd).all(|x| *x == 0.0));
}
