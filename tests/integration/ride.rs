//! Roads, vehicles and rides against independent truth: the ISO 8608 spectrum of a generated road
//! (Welch), the half car's axle delay and modes (a hand-derived 4×4 eigenproblem), the quarter car's
//! spectral r.m.s. against the closed-form transfer function integrated here, and the time domain against
//! the spectral result.

use std::f64::consts::PI;
use std::process::Command;

use nalgebra::{Complex, DMatrix};
use seatdyn::exposure::Weighting;
use seatdyn::model::Direction;
use seatdyn::ride::road::{Iso8608, RandomRoad, RoadSpec};
use seatdyn::ride::sweep::{evaluate, RideMethod, Vehicle};
use seatdyn::ride::time::{Drive, TimeOptions};

use crate::common::{inline_system, read, system};

const QUARTER: &str = "postures/vehicles/quarter-car.yaml";
const HALF: &str = "postures/vehicles/half-car.yaml";

/// One-sided Welch PSD (Hann, 50 % overlap) of `x` sampled every `h`: (frequencies, PSD).
fn welch(x: &[f64], h: f64, segment: usize) -> (Vec<f64>, Vec<f64>) {
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment as f64).cos())
        .collect();
    let norm: f64 = window.iter().map(|w| w * w).sum::<f64>() / h;
    let fft = rustfft::FftPlanner::new().plan_fft_forward(segment);
    let bins = segment / 2 + 1;
    let mut psd = vec![0.0; bins];
    let mut count = 0;
    let mut start = 0;
    while start + segment <= x.len() {
        let mut buf: Vec<Complex<f64>> = x[start..start + segment]
            .iter()
            .zip(&window)
            .map(|(v, w)| Complex::new(v * w, 0.0))
            .collect();
        fft.process(&mut buf);
        for k in 0..bins {
            let one_sided = if k == 0 || k == segment / 2 { 1.0 } else { 2.0 };
            psd[k] += one_sided * buf[k].norm_sqr() / norm;
        }
        count += 1;
        start += segment / 2;
    }
    let freqs = (0..bins).map(|k| k as f64 / (segment as f64 * h)).collect();
    (freqs, psd.iter().map(|p| p / count as f64).collect())
}

#[test]
fn a_generated_road_has_the_iso8608_spectrum() {
    let class = Iso8608::class('C').unwrap();
    let road = RandomRoad::new(class, 7, 40_000.0).unwrap();
    let h = 0.05;
    let z: Vec<f64> = (0..(road.length() / h) as usize)
        .map(|i| road.at(i as f64 * h)[0])
        .collect();
    let (n, psd) = welch(&z, h, 1 << 14);
    // One-third-octave bands inside the spatial band, 0.0125 to 2.5 cycle/m: the mean of the estimate
    // against the mean of Gd over the same bins.
    let mut worst: f64 = 0.0;
    for b in 0..22 {
        let (lo, hi) = (
            0.0125 * 2f64.powf(b as f64 / 3.0),
            0.0125 * 2f64.powf((b + 1) as f64 / 3.0),
        );
        let bins: Vec<usize> = (0..n.len()).filter(|&k| n[k] >= lo && n[k] < hi).collect();
        let est: f64 = bins.iter().map(|&k| psd[k]).sum();
        let exact: f64 = bins.iter().map(|&k| class.gd(n[k])).sum();
        let err = (est / exact - 1.0).abs();
        worst = worst.max(err);
        assert!(
            err < 0.10,
            "band {lo:.4}–{hi:.4} cycle/m: Welch {est:.3e} vs Gd {exact:.3e} ({:.1} %)",
            100.0 * err
        );
    }
    eprintln!(
        "road PSD (class C, Welch, 1/3-octave bands 0.0125–2.5 cycle/m): worst error {:.2} %",
        100.0 * worst
    );
    // The variance is the integral of Gd over the band (the harmonics' amplitudes are exact).
    let var = z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64;
    let exact = class.gd_n0 * N0_SQ * (1.0 / class.band.0 - 1.0 / class.band.1);
    assert!(
        (var / exact - 1.0).abs() < 0.01,
        "variance {var:.4e} vs {exact:.4e}"
    );
}

/// n₀² of ∫ Gd(n₀)(n/n₀)^−2 dn = Gd(n₀) n₀² (1/n_lo − 1/n_hi).
const N0_SQ: f64 = 0.01;

#[test]
fn the_same_seed_gives_the_same_road() {
    let class = Iso8608::class('D').unwrap();
    let (a, b, c) = (
        RandomRoad::new(class, 3, 2000.0).unwrap(),
        RandomRoad::new(class, 3, 2000.0).unwrap(),
        RandomRoad::new(class, 4, 2000.0).unwrap(),
    );
    let at = |r: &RandomRoad| (0..500).map(|i| r.at(i as f64 * 3.7)).collect::<Vec<_>>();
    assert_eq!(at(&a), at(&b));
    assert_ne!(at(&a), at(&c));
}

#[test]
fn the_rear_wheel_sees_the_front_profile_delayed_by_wheelbase_over_speed() {
    let sys = system(HALF);
    let axles = seatdyn::ride::axles(&sys.model).unwrap();
    let (front, rear) = (&axles[0], &axles[1]);
    assert_eq!(
        (front.name.as_str(), rear.name.as_str()),
        ("front_road", "rear_road")
    );
    assert_eq!(front.lag_m, 0.0);
    assert!((rear.lag_m - 2.6).abs() < 1e-12, "wheelbase {}", rear.lag_m);
    let speed = 17.0;
    let opts = TimeOptions {
        duration: Some(60.0),
        ..Default::default()
    };
    for spec in [
        RoadSpec::parse("iso8608:D").unwrap(),
        RoadSpec::parse("bump:height=0.05,length=0.5").unwrap(),
    ] {
        let drive = Drive::new(&spec, speed, &opts, rear.lag_m, 1.0).unwrap();
        let tau = rear.delay(speed);
        for i in 0..2000 {
            let t = drive.fade_s + tau + 0.0137 * i as f64;
            let r = drive.input(t, rear.lag_m, speed);
            let f = drive.input(t - tau, 0.0, speed);
            // Equal to the round-off of s = v·t − lag against v·(t − τ) (1e-14 m at s ~ 100 m).
            for k in 0..3 {
                assert!(
                    (r[k] - f[k]).abs() <= 1e-9 * (1.0 + f[k].abs()),
                    "{spec:?} t {t}: {r:?} vs {f:?}"
                );
            }
        }
    }
}

#[test]
fn half_car_bounce_pitch_and_wheel_hop_match_the_hand_derived_eigenproblem() {
    // The shipped half car without dampers: its modes are the undamped natural frequencies.
    let posture = read(HALF).replace("damping: 1.5e3", "damping: 0.0");
    let sys = inline_system(&posture, &read("models/vehicles/half-car.urdf"));
    let lin = seatdyn::analysis::linearise(&sys);
    let mut got: Vec<f64> = seatdyn::analysis::linear::modes::modes(&lin)
        .unwrap()
        .iter()
        .map(|m| m.undamped_frequency_hz)
        .collect();
    got.sort_by(f64::total_cmp);
    // q = (z, θ, z_f, z_r); pitch θ lowers a point at x by x·θ; suspension deflections
    // z − aθ − z_f and z + bθ − z_r, tyres z_f and z_r.
    let (m, iyy, mu, a, b, ks, kt) = (600.0, 850.0, 40.0, 1.2, 1.4, 2.0e4, 1.8e5);
    let mut k = DMatrix::<f64>::zeros(4, 4);
    for (g, stiff) in [
        ([1.0, -a, -1.0, 0.0], ks),
        ([1.0, b, 0.0, -1.0], ks),
        ([0.0, 0.0, 1.0, 0.0], kt),
        ([0.0, 0.0, 0.0, 1.0], kt),
    ] {
        for i in 0..4 {
            for j in 0..4 {
                k[(i, j)] += stiff * g[i] * g[j];
            }
        }
    }
    let inv_sqrt_m = [m, iyy, mu, mu].map(|x: f64| 1.0 / x.sqrt());
    let a_sym = DMatrix::from_fn(4, 4, |i, j| inv_sqrt_m[i] * k[(i, j)] * inv_sqrt_m[j]);
    let mut exact: Vec<f64> = a_sym
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|l| l.sqrt() / (2.0 * PI))
        .collect();
    exact.sort_by(f64::total_cmp);
    eprintln!("half car undamped modes (Hz): model {got:.6?}, hand-derived {exact:.6?}");
    assert_eq!(got.len(), 4);
    for (g, e) in got.iter().zip(&exact) {
        assert!((g / e - 1.0).abs() < 1e-9, "{g} vs {e}");
    }
    // Rigid tyres limit: the textbook bounce–pitch quadratic of the body on its two suspensions
    // (α = Σk/m, β = (k_r b − k_f a)/m, γ = (k_f a² + k_r b²)/I) brackets the two lowest modes from above.
    let (alpha, beta, gamma) = (2.0 * ks / m, ks * (b - a) / m, ks * (a * a + b * b) / iyy);
    let mid = 0.5 * (alpha + gamma);
    let root = (0.25 * (alpha - gamma).powi(2) + beta * beta * m / iyy).sqrt();
    let rigid = [
        (mid - root).sqrt() / (2.0 * PI),
        (mid + root).sqrt() / (2.0 * PI),
    ];
    assert!(
        rigid[0] > got[0] && rigid[1] > got[1] && rigid[1] < got[2],
        "{rigid:?} vs {got:?}"
    );
}

/// The quarter car's two equations of motion solved for a road displacement z_r at frequency f:
/// (z_s/z_r, z_u/z_r) with P = c s + k, D_s = m_s s² + P, D_u = m_u s² + P + k_t:
/// z_u/z_r = k_t D_s/(D_u D_s − P²), z_s/z_r = P z_u/(D_s z_r).
fn quarter_car(f: f64) -> (Complex<f64>, Complex<f64>) {
    let (ms, mu, k, c, kt) = (300.0, 40.0, 2.0e4, 1.5e3, 1.8e5);
    let s = Complex::new(0.0, 2.0 * PI * f);
    let p = s * c + k;
    let ds = s * s * ms + p;
    let du = s * s * mu + p + kt;
    let zu = ds * kt / (du * ds - p * p);
    (p * zu / ds, zu)
}

/// Body acceleration per road acceleration (= z_s/z_r).
fn quarter_car_h(f: f64) -> Complex<f64> {
    quarter_car(f).0
}

/// The tyre's force on the wheel per road displacement: k_t(1 − z_u/z_r).
fn quarter_car_tyre_force(f: f64) -> Complex<f64> {
    (Complex::new(1.0, 0.0) - quarter_car(f).1) * 1.8e5
}

/// ∫ g over [a, b] by 5-point Gauss–Legendre on `panels` log-spaced panels.
fn gauss_log(a: f64, b: f64, panels: usize, g: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    let r = (b / a).powf(1.0 / panels as f64);
    (0..panels)
        .map(|i| {
            let (lo, hi) = (a * r.powi(i as i32), a * r.powi(i as i32 + 1));
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            X.iter()
                .zip(&W)
                .map(|(x, w)| w * half * g(mid + half * x))
                .sum::<f64>()
        })
        .sum()
}

#[test]
fn quarter_car_spectral_rms_matches_the_closed_form_integral() {
    let sys = system(QUARTER);
    let vehicle = Vehicle::new(&sys).unwrap();
    for (class, speed) in [('C', 20.0), ('A', 10.0), ('E', 33.0)] {
        let road = Iso8608::class(class).unwrap();
        let r = evaluate(
            &vehicle,
            &RoadSpec::Iso8608(road),
            speed,
            RideMethod::Spectral { points: 2001 },
            None,
        )
        .unwrap();
        let body = r
            .sensors
            .iter()
            .find(|s| s.sensor == "body" && s.direction == Direction::Z)
            .unwrap();
        let g = |f: f64| {
            quarter_car_h(f).norm_sqr() * (2.0 * PI * f).powi(4) * road.gd(f / speed) / speed
        };
        let (lo, hi) = (road.band.0 * speed, road.band.1 * speed);
        let rms = gauss_log(lo, hi, 4000, g).sqrt();
        let a_w = gauss_log(lo, hi, 4000, |f| g(f) * Weighting::Wk.magnitude(f).powi(2)).sqrt();
        eprintln!("quarter car class {class} {speed} m/s: spectral rms {:.9} vs closed form {rms:.9}; a_w {:.9} vs {a_w:.9}", body.rms, body.a_w);
        assert!(
            (body.rms / rms - 1.0).abs() < 1e-6,
            "rms {} vs {rms}",
            body.rms
        );
        assert!(
            (body.a_w / a_w - 1.0).abs() < 1e-6,
            "a_w {} vs {a_w}",
            body.a_w
        );
        assert_eq!(body.weighting, Weighting::Wk);
        let load = |f: f64| quarter_car_tyre_force(f).norm_sqr() * road.gd(f / speed) / speed;
        let rms_load = gauss_log(lo, hi, 4000, load).sqrt();
        let tyre = &r.road_loads[0];
        eprintln!(
            "  relative errors: rms {:.1e}, a_w {:.1e}, tyre load {:.1e}",
            body.rms / rms - 1.0,
            body.a_w / a_w - 1.0,
            tyre.rms_n / rms_load - 1.0
        );
        assert!(
            (tyre.rms_n / rms_load - 1.0).abs() < 1e-6,
            "tyre load {} vs {rms_load}",
            tyre.rms_n
        );
        assert!(
            (tyre.static_n - 340.0 * 9.80665).abs() < 1e-6,
            "static {}",
            tyre.static_n
        );
        assert!(
            r.sensors.iter().all(|s| s.direction == Direction::Z),
            "the quarter car moves in z only"
        );
    }
}

#[test]
fn quarter_car_time_domain_agrees_with_the_spectral_ride() {
    let sys = system(QUARTER);
    let vehicle = Vehicle::new(&sys).unwrap();
    let road = RoadSpec::parse("iso8608:C").unwrap();
    let speed = 20.0;
    let spectral = evaluate(
        &vehicle,
        &road,
        speed,
        RideMethod::Spectral { points: 2001 },
        None,
    )
    .unwrap();
    let time = evaluate(
        &vehicle,
        &road,
        speed,
        RideMethod::Time {
            duration: Some(600.0),
            seed: 1,
            dt: 1e-3,
        },
        Some(8.0),
    )
    .unwrap();
    assert_eq!(time.duration_s, Some(600.0));
    for (s, t) in spectral.sensors.iter().zip(&time.sensors) {
        assert_eq!((&s.sensor, s.direction), (&t.sensor, t.direction));
        let (e_rms, e_aw) = (t.rms / s.rms - 1.0, t.a_w / s.a_w - 1.0);
        eprintln!(
            "{} {}: time rms {:.5} vs spectral {:.5} ({:+.2} %); a_w {:.5} vs {:.5} ({:+.2} %); VDV {:.4}",
            s.sensor, s.direction.as_str(), t.rms, s.rms, 100.0 * e_rms, t.a_w, s.a_w, 100.0 * e_aw, t.time.unwrap().vdv
        );
        assert!(
            e_rms.abs() < 0.03 && e_aw.abs() < 0.03,
            "{}: rms {e_rms:+.4}, a_w {e_aw:+.4}",
            s.sensor
        );
    }
    assert_eq!(time.daily.len(), 2);
    let (ls, lt) = (&spectral.road_loads[0], &time.road_loads[0]);
    eprintln!(
        "tyre load: time {:.2} N vs spectral {:.2} N ({:+.2} %)",
        lt.rms_n,
        ls.rms_n,
        100.0 * (lt.rms_n / ls.rms_n - 1.0)
    );
    assert!((lt.rms_n / ls.rms_n - 1.0).abs() < 0.03);
    // The tyre (almost) never left the road (one sample in 600 000 on this seed): the vehicle stayed
    // linear, as the comparison assumes.
    assert_eq!(time.lift_off[0].0, "tyre");
    assert!(time.lift_off[0].1 < 1e-5, "lift-off {:?}", time.lift_off);
}

/// Runs `seatdyn ride ARGS --json` and returns the JSON it wrote.
fn ride_json(args: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("ride.json");
    let mut all = vec!["ride"];
    all.extend(args);
    all.extend(["--json", json.to_str().unwrap()]);
    let out = seatdyn(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap()
}

fn seatdyn(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .current_dir(crate::common::repo("."))
        .args(args)
        .output()
        .expect("seatdyn runs")
}

#[test]
fn ride_json_has_one_entry_per_sensor_and_direction() {
    let v = ride_json(&[
        HALF,
        "--road",
        "iso8608:C",
        "--speed",
        "20",
        "--spectral",
        "--exposure-h",
        "8",
    ]);
    assert_eq!(v["method"], "spectral");
    assert_eq!(v["speed_m_s"], 20.0);
    assert_eq!(v["road"]["class"], "C");
    let body = &v["sensors"]["body"];
    assert_eq!(body["z"]["weighting"], "Wk");
    assert_eq!(body["pitch"]["weighting"], "We");
    assert!(body["z"]["a_w"].as_f64().unwrap() > 0.0 && body["z"].get("vdv").is_none());
    assert!(v["daily"]["body"]["a8"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_sharded_sweep_merges_into_the_unsharded_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = |s: &str| dir.path().join(s).to_str().unwrap().to_string();
    let sweep = [
        "ride",
        QUARTER,
        "--road",
        "A,C,E",
        "--speed",
        "10:30:10",
        "--spectral",
        "--points",
        "301",
    ];
    let run = |extra: &[&str]| {
        let args: Vec<&str> = sweep.iter().chain(extra).copied().collect();
        let out = seatdyn(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    run(&["--report", &p("whole")]);
    for k in 1..=4 {
        run(&[
            "--shard",
            &format!("{k}/4"),
            "--report",
            &p(&format!("part{k}")),
        ]);
    }
    let parts: Vec<String> = (1..=4).map(|k| p(&format!("part{k}"))).collect();
    let mut merge = vec!["merge"];
    merge.extend(parts.iter().map(String::as_str));
    let merged = p("merged");
    merge.extend(["-o", merged.as_str()]);
    assert!(seatdyn(&merge).status.success());
    for f in ["ride.csv", "ride.svg", "ride-plan.json"] {
        let (a, b) = (
            std::fs::read(dir.path().join("whole").join(f)).unwrap(),
            std::fs::read(dir.path().join("merged").join(f)).unwrap(),
        );
        assert!(a == b, "{f} differs after the merge");
    }
    let rows = std::fs::read_to_string(dir.path().join("whole/ride.csv")).unwrap();
    assert_eq!(rows.lines().count(), 1 + 9 * 2, "9 cells x 2 sensors");
    // A missing shard is named, with the task to rerun.
    let out = seatdyn(&["merge", &parts[0], &parts[1], &parts[3], "-o", &p("bad")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("shard 3 of 4 is missing")
            && err.contains("--shard 3/4"),
        "{err}"
    );
    // A FIFO in place of a shard's table is refused, not read (merge would wait for a writer forever).
    let planted = dir.path().join("part4/ride-4-of-4.csv");
    assert!(
        planted.exists(),
        "the shard's table is where this test expects it"
    );
    std::fs::remove_file(&planted).unwrap();
    assert!(Command::new("mkfifo")
        .arg(&planted)
        .status()
        .unwrap()
        .success());
    let mut child = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args([
            "merge",
            &parts[0],
            &parts[1],
            &parts[2],
            &parts[3],
            "-o",
            &p("fifo"),
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed().as_secs() > 30 {
            child.kill().unwrap();
            panic!("merge waits on a FIFO in a shard folder");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("not a regular file"),
        "{err}"
    );
}

#[test]
fn ride_errors_say_what_to_do() {
    let q = QUARTER;
    for (line, want) in [
        (format!("{q} --road iso8608:J --speed 20"), "hint:"),
        (
            format!("{q} --road bump:height=0.05,length=0.5 --speed 20 --spectral"),
            "deterministic profile",
        ),
        (
            format!("{q} --road C --speed 20 --duration 2"),
            "longest wavelength",
        ),
        (
            format!("{q} --road C --speed 20 --spectral --points 5"),
            "at least 101",
        ),
        (format!("{q} --road C --speed fast"), "FROM:TO:STEP"),
        (
            "postures/example-upright.yaml --road C --speed 20 --spectral".to_string(),
            "different times",
        ),
        (
            format!("{q} --road csv:/nonexistent/profile.csv --speed 20"),
            "distance_m,elevation_m",
        ),
    ] {
        let mut args = vec!["ride"];
        args.extend(line.split_whitespace());
        let out = seatdyn(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(want), "{line}: {err}");
    }
}

#[test]
fn a_measured_profile_is_read_and_ridden() {
    let dir = tempfile::tempdir().unwrap();
    let csv = crate::common::write(
        dir.path(),
        "profile.csv",
        "distance_m,elevation_m\n0,0\n5,0\n5.5,0.02\n6,0\n30,0\n",
    );
    let road = format!("csv:{}", csv.display());
    let v = ride_json(&[QUARTER, "--road", &road, "--speed", "10"]);
    assert_eq!(v["method"], "time");
    assert!(v["sensors"]["body"]["z"]["vdv"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_tyre_leaves_a_rough_road_and_the_time_domain_says_so() {
    // Class E at 30 m/s: the dynamic tyre load exceeds the static one (3.3 kN) part of the time.
    let sys = system(QUARTER);
    let vehicle = Vehicle::new(&sys).unwrap();
    let road = RoadSpec::parse("iso8608:E").unwrap();
    let method = RideMethod::Time {
        duration: Some(30.0),
        seed: 1,
        dt: 1e-3,
    };
    let time = evaluate(&vehicle, &road, 30.0, method, None).unwrap();
    let (name, fraction) = &time.lift_off[0];
    assert_eq!(name, "tyre");
    assert!(*fraction > 0.01 && *fraction < 0.9, "lift-off {fraction}");
}
