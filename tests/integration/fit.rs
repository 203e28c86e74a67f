//! `seatdyn fit`: a fit recovers parameters whose true values are known, the written posture reloads and
//! reproduces the report, the input is never overwritten, and bad paths, bounds and targets are errors
//! with hints.

use std::path::Path;

use seatdyn::mechanics::System;
use seatdyn::model::parameters::{list, Parameter};
use seatdyn::output::fitted_posture::{write_fitted, FittedPostureError};
use seatdyn::validation::features::features;
use seatdyn::validation::fit::{
    fit, fit_grid, parse_param, FitOptions, FitProblem, FitReport, Target,
};

use crate::common::{example_copy, model, read, write, BRANCHED, EXAMPLE};

/// `problem` fitted from one start (each test's starting values are near enough for one local search).
fn fit_once(problem: &FitProblem) -> FitReport {
    let options = FitOptions {
        starts: 1,
        ..FitOptions::default()
    };
    fit(problem, options, &|| {}).unwrap()
}

/// The first fitted value is the example's buttock stiffness, 4.29e4 N/m, to 1e-4.
fn assert_recovers_4_29e4(report: &FitReport) {
    assert!(
        (report.values[0] / 4.29e4 - 1.0).abs() < 1e-4,
        "{:?}",
        report.values
    );
}

#[test]
fn fit_recovers_known_parameters_from_wrong_starting_values() {
    // Targets made from the model itself at its true buttock-tissue stiffness and damping (Wei & Griffin
    // 1998 values in the example); the fit starts from both values 2.2 times too large.
    let truth = model(EXAMPLE);
    let bounded: Vec<_> = [
        "couplings.ischial.normal.stiffness=1e4:2e5",
        "couplings.ischial.normal.damping=100:5000",
    ]
    .iter()
    .map(|p| parse_param(&truth, p).unwrap())
    .collect();
    let true_values: Vec<f64> = bounded.iter().map(|b| b.parameter.get(&truth)).collect();
    assert_eq!(true_values, [4.29e4, 721.0]);
    let f = features(&System::new(truth.clone()).unwrap(), &fit_grid(), true).unwrap();
    let targets = vec![
        Target::parse(&format!("am_normalised_1dof={}:{}", f.f0_hz, f.zeta)).unwrap(),
        Target::parse(&format!("stht_peak_hz={}@0.5", f.stht_peak_hz)).unwrap(),
    ];
    let mut wrong = truth.clone();
    for (b, v) in bounded.iter().zip(&true_values) {
        b.parameter.set(&mut wrong, v * 2.2);
    }
    let problem = FitProblem::new(wrong, bounded, targets).unwrap();
    let options = FitOptions {
        starts: 2,
        seed: 3,
        ..FitOptions::default()
    };
    let report = fit(&problem, options.clone(), &|| {}).unwrap();
    for (v, t) in report.values.iter().zip(&true_values) {
        assert!((v / t - 1.0).abs() < 1e-4, "fitted {v}, true {t}");
    }
    assert!(report.fitted.cost < 1e-10, "{}", report.fitted.cost);
    assert!(report.initial_cost > 1e-2, "{}", report.initial_cost);
    // Reproducible: the same seed gives the same fit.
    let again = fit(&problem, options, &|| {}).unwrap();
    assert_eq!(again.values, report.values);
}

#[test]
fn the_written_posture_reloads_and_reproduces_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let input = example_copy(dir.path());
    let start = model(&input);
    let params = vec![parse_param(&start, "couplings.ischial.normal.stiffness=1e4:2e5").unwrap()];
    let targets = vec![Target::parse("am_peak_hz=5.0").unwrap()];
    let problem = FitProblem::new(start, params, targets).unwrap();
    let report = fit_once(&problem);
    assert!(report.fitted.residuals[0][0].abs() < 1e-6, "{report:?}");
    // Into another directory: the `model:` path must be rewritten to resolve from there.
    std::fs::create_dir_all(dir.path().join("out/deeper")).unwrap();
    let out = dir.path().join("out/deeper/fitted.yaml");
    write_fitted(&problem, &report, "seatdyn fit (test)", &out).unwrap();

    let reloaded = model(&out);
    assert_eq!(
        std::fs::canonicalize(&reloaded.urdf_file).unwrap(),
        std::fs::canonicalize(dir.path().join("models/example-seated-5seg.urdf")).unwrap()
    );
    let p = Parameter::find(&reloaded, "couplings.ischial.normal.stiffness").unwrap();
    assert_eq!(p.get(&reloaded), report.values[0]);
    let f = features(&System::new(reloaded).unwrap(), &fit_grid(), true).unwrap();
    assert_eq!(f, report.fitted.features);

    let text = read(&out);
    let original = read(&input);
    assert!(text.starts_with("# Fitted by `seatdyn fit`"));
    assert!(text.contains("# command: seatdyn fit (test)"));
    assert!(text.contains("stiffness fitted by seatdyn fit against am_peak_hz=5 (was 4.29e4)"));
    // Every other line of the input is kept verbatim (comments included).
    let changed = [
        "model: ../models/example-seated-5seg.urdf",
        "    normal: { stiffness: 4.29e4, damping: 721.0 }",
    ];
    assert!(text.contains("\nmodel: ../../models/example-seated-5seg.urdf\n"));
    for l in original.lines().filter(|l| !changed.contains(l)) {
        assert!(text.lines().any(|t| t == l), "line lost: {l}");
    }
}

#[test]
fn an_output_that_is_the_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let input = example_copy(dir.path());
    let before = read(&input);
    let model = model(&input);
    let params = vec![parse_param(&model, "joints.neck.damping=1:100").unwrap()];
    let problem =
        FitProblem::new(model, params, vec![Target::parse("am_peak_hz=5").unwrap()]).unwrap();
    let options = FitOptions {
        starts: 1,
        max_iters: 5,
        ..FitOptions::default()
    };
    let report = fit(&problem, options, &|| {}).unwrap();
    // The same file, spelled differently.
    let same = dir.path().join("models/../postures/example-upright.yaml");
    let e = write_fitted(&problem, &report, "test", &same).unwrap_err();
    assert!(matches!(e, FittedPostureError::Overwrites(_)), "{e}");
    assert!(
        e.to_string().contains("is the posture of this command"),
        "{e}"
    );
    assert_eq!(read(&input), before);
}

#[test]
fn bad_paths_bounds_and_targets_are_errors_with_hints() {
    let model = model(EXAMPLE);
    let e = parse_param(&model, "joints.lumbr.stiffness=1:2")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`joints.lumbr.stiffness` is not a parameter"),
        "{e}"
    );
    assert!(
        e.contains("hint: valid paths: `joints.lumbar.stiffness`"),
        "{e}"
    );
    assert!(e.contains("`couplings.feet.shear.damping`"), "{e}");
    for bad in [
        "joints.lumbar.stiffness",
        "joints.lumbar.stiffness=0:10",
        "joints.lumbar.stiffness=10:5",
        "joints.lumbar.stiffness=a:b",
        "joints.lumbar.stiffness=1:inf",
    ] {
        let e = parse_param(&model, bad).unwrap_err().to_string();
        assert!(e.contains("hint: write `--param PATH=LO:HI`"), "{bad}: {e}");
    }
    for bad in [
        "am_peek_hz=5",
        "am_peak_hz",
        "am_peak_hz=-1",
        "am_peak_hz=5@0",
        "am_normalised_1dof=5",
    ] {
        let e = Target::parse(bad).unwrap_err().to_string();
        assert!(
            e.contains("hint: targets: am_normalised_1dof"),
            "{bad}: {e}"
        );
    }
    let e = Target::parse("dataset:/nonexistent/curve.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/curve"), "{e}");
    let p = vec![parse_param(&model, "joints.neck.damping=1:100").unwrap()];
    assert!(FitProblem::new(model.clone(), p.clone(), vec![]).is_err());
    assert!(FitProblem::new(
        model,
        [p.clone(), p].concat(),
        vec![Target::parse("am_static").unwrap()]
    )
    .is_err());
}

#[test]
fn parameter_paths_follow_the_posture() {
    // The branched test model: a prismatic joint, a link-link coupling and a coupling without shear.
    let model = model(BRANCHED);
    let paths: Vec<String> = list(&model).into_iter().map(|p| p.path).collect();
    for p in [
        "joints.viscera_slide.stiffness",
        "couplings.viscera_wall.shear.damping",
        "couplings.thigh_pad.normal.stiffness",
    ] {
        assert!(paths.iter().any(|x| x == p), "{p} missing from {paths:?}");
    }
    assert!(!paths
        .iter()
        .any(|x| x == "couplings.thigh_pad.shear.stiffness"));
    let mut m = model.clone();
    let p = Parameter::find(&m, "couplings.back.normal.damping").unwrap();
    assert_eq!(p.get(&m), 4.1e2);
    p.set(&mut m, 5.0e2);
    assert_eq!(m.couplings[1].normal.damping, 5.0e2);
    assert_eq!(p.yaml_key(&m), "couplings.1.normal.damping");
}

#[test]
fn a_curve_dataset_target_recovers_the_stiffness_that_made_it() {
    // The dataset is the example's own normalised apparent mass (seatdyn's CSV layout, with sidecar), at
    // frequencies on the fit grid, so the truth has zero residual.
    let dir = tempfile::tempdir().unwrap();
    let truth = model(EXAMPLE);
    let sys = System::new(truth.clone()).unwrap();
    let lin = seatdyn::analysis::linearise(&sys);
    let freqs: Vec<f64> = (0..=39).map(|i| 0.5 + 0.5 * i as f64).collect();
    let frf = seatdyn::analysis::frequency_response(
        &truth,
        &lin,
        &freqs,
        &[0],
        seatdyn::analysis::Method::Auto,
    )
    .unwrap();
    let am = frf.find_named("seat:z", "AM_seat_pan_z").unwrap();
    let mut csv = String::from("frequency_hz,magnitude\n");
    for (f, h) in freqs.iter().zip(am) {
        csv.push_str(&format!("{f},{}\n", (h / am[0]).norm()));
    }
    let csv = write(dir.path(), "self.csv", &csv);
    write(
        dir.path(),
        "self.yaml",
        "quantity: AM_seat_pan_z\nposture: example-upright\nnormalised: true\nsource: the model itself (test)\n",
    );
    let target = Target::parse(&format!("dataset:{}", csv.display())).unwrap();
    let p = parse_param(&truth, "couplings.ischial.normal.stiffness=1e4:2e5").unwrap();
    let mut wrong = truth.clone();
    p.parameter.set(&mut wrong, 2.0 * 4.29e4);
    let problem = FitProblem::new(wrong, vec![p], vec![target]).unwrap();
    let report = fit_once(&problem);
    assert_recovers_4_29e4(&report);
    assert!(
        report.fitted.residuals[0][0] < 1e-5,
        "{:?}",
        report.fitted.residuals
    );
}

#[test]
fn the_command_refuses_to_overwrite_its_input_and_writes_a_new_posture() {
    let dir = tempfile::tempdir().unwrap();
    let input = example_copy(dir.path());
    let before = read(&input);
    let run = |out: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
            .arg("fit")
            .arg(&input)
            .args([
                "--target",
                "am_peak_hz=5",
                "--param",
                "couplings.ischial.normal.stiffness=1e4:2e5",
            ])
            .args(["--starts", "2", "--seed", "5", "-o"])
            .arg(out)
            .output()
            .unwrap()
    };
    let o = run(&dir.path().join("postures/./example-upright.yaml"));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is the posture of this command"));
    assert_eq!(read(&input), before);
    let out = dir.path().join("fitted.yaml");
    let o = run(&out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = read(&out);
    assert!(text.contains("#   start 1: cost"), "{text}");
    assert!(
        text.contains("\nmodel: models/example-seated-5seg.urdf\n"),
        "{text}"
    );
    model(&out);
}

#[test]
fn tied_parameters_share_one_fitted_value() {
    // The example's thigh tissue is ASSUMED equal to the buttock's: tie them and recover the common
    // value from a start at half of it, against targets made at the truth.
    let dir = tempfile::tempdir().unwrap();
    let input = example_copy(dir.path());
    let truth = model(&input);
    let f = features(&System::new(truth.clone()).unwrap(), &fit_grid(), true).unwrap();
    let tie = "couplings.ischial.normal.stiffness,couplings.thigh.normal.stiffness=1e4:2e5";
    let p = parse_param(&truth, tie).unwrap();
    assert_eq!(p.label(), tie.split('=').next().unwrap());
    let mut wrong = truth.clone();
    for q in p.all() {
        q.set(&mut wrong, 0.5 * 4.29e4);
    }
    let target = Target::parse(&format!("am_normalised_1dof={}:{}", f.f0_hz, f.zeta)).unwrap();
    let problem = FitProblem::new(wrong, vec![p], vec![target]).unwrap();
    let report = fit_once(&problem);
    assert_recovers_4_29e4(&report);
    let out = dir.path().join("tied.yaml");
    write_fitted(&problem, &report, "test", &out).unwrap();
    let m = model(&out);
    assert_eq!(m.couplings[0].normal.stiffness, report.values[0]);
    assert_eq!(m.couplings[1].normal.stiffness, report.values[0]);

    let e = parse_param(
        &truth,
        "couplings.ischial.normal.stiffness,joints.hip.stiffness=1:2",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("different units"), "{e}");
    let twice = parse_param(&truth, "joints.hip.damping,joints.hip.damping=1:2").unwrap();
    let t = vec![Target::parse("am_static").unwrap()];
    assert!(FitProblem::new(truth, vec![twice], t).is_err());
}

#[test]
fn a_renamed_fit_can_be_validated_beside_its_source() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("renamed.yaml");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args([
            "fit",
            EXAMPLE,
            "--target",
            "am_normalised_1dof",
            "--param",
            "couplings.ischial.normal.stiffness=1e4:3e5",
            "--starts",
            "1",
            "--name",
            "example-upright-fitted",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let m = model(&out);
    assert_eq!(m.name, "example-upright-fitted");
    // Without the rename, validate refuses the pair (exit 2); with it, both run.
    let v = std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args(["validate", EXAMPLE])
        .arg(&out)
        .output()
        .unwrap();
    assert_ne!(
        v.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&v.stderr)
    );
}

// ------------------------------------------------------------------ joint fits (`seatdyn fit --spec`)

mod joint {
    use std::path::{Path, PathBuf};

    use seatdyn::analysis::{frequency_response, linearise, Method};
    use seatdyn::mechanics::System;
    use seatdyn::model::parameters::Parameter;
    use seatdyn::output::fitted_posture::write_joint_fitted;
    use seatdyn::validation::datasets::fitted_dataset_stems;
    use seatdyn::validation::fit::{fit_joint, held_out_is_fitted, FitSpec, JointProblem};

    use crate::common::{edited_example, model, read, write};

    /// The truth of the synthetic two-posture problem: the buttock tissue (shared by both postures) and
    /// the variant's lumbar stiffness (its own "muscle tone").
    const ISCHIAL_K: f64 = 4.29e4;
    const ISCHIAL_C: f64 = 721.0;
    const VARIANT_LUMBAR_K: f64 = 3.0e3;
    const ISCHIAL: &str =
        "    normal: { stiffness: 4.29e4, damping: 721.0 }\n    shear:  { stiffness: 2.0e4";

    /// The example (`example-upright`) and a variant (`example-variant`, lumbar stiffness `lumbar_k`),
    /// both with buttock tissue (k, c), written to `dir/<file>`.
    fn postures(dir: &Path, file: (&str, &str), k: f64, c: f64, lumbar_k: f64) -> [PathBuf; 2] {
        scaled_postures(dir, file, (k, 1.0), c, lumbar_k)
    }

    /// As [`postures`], the variant's buttock stiffness `k.0 * k.1`.
    fn scaled_postures(
        dir: &Path,
        file: (&str, &str),
        k: (f64, f64),
        c: f64,
        lumbar_k: f64,
    ) -> [PathBuf; 2] {
        let ischial = |k: f64| {
            format!("    normal: {{ stiffness: {k:e}, damping: {c:e} }}\n    shear:  {{ stiffness: 2.0e4")
        };
        let a = edited_example(dir, file.0, &[(ISCHIAL, &ischial(k.0))]);
        let lumbar = format!("lumbar: {{ stiffness: {lumbar_k:e}, damping: 40.0 }}");
        let b = edited_example(
            dir,
            file.1,
            &[
                (ISCHIAL, &ischial(k.0 * k.1)),
                ("name: example-upright", "name: example-variant"),
                ("lumbar: { stiffness: 1.5e3, damping: 40.0 }", &lumbar),
            ],
        );
        [a, b]
    }

    /// A curve dataset of `quantity` (input seat:z) made from `posture` itself, 1-15 Hz in 0.5 Hz steps,
    /// with a ±5 % range when `range`; written with its sidecar as `dir/<stem>.csv`.
    fn dataset_from(
        dir: &Path,
        posture: &Path,
        stem: &str,
        quantity: &str,
        range: bool,
    ) -> PathBuf {
        let sys = System::new(model(posture)).unwrap();
        let freqs: Vec<f64> = (2..=30).map(|i| 0.5 * i as f64).collect();
        let input = sys
            .model
            .find_input(&seatdyn::model::InputId::SEAT_Z)
            .unwrap();
        let frf = frequency_response(&sys.model, &linearise(&sys), &freqs, &[input], Method::Auto)
            .unwrap();
        let h = frf.find_named("seat:z", quantity).unwrap();
        let mut csv = String::from(if range {
            "frequency_hz,magnitude,lower,upper\n"
        } else {
            "frequency_hz,magnitude\n"
        });
        for (f, z) in freqs.iter().zip(h) {
            let m = z.norm();
            csv.push_str(&if range {
                format!("{f},{m:e},{:e},{:e}\n", 0.95 * m, 1.05 * m)
            } else {
                format!("{f},{m:e}\n")
            });
        }
        let name = &sys.model.name;
        write(
            dir,
            &format!("{stem}.yaml"),
            &format!(
                "quantity: {quantity}\nposture: {name}\nsource: made by the test from the model\n"
            ),
        );
        write(dir, &format!("{stem}.csv"), &csv)
    }

    /// The synthetic problem in `dir`: datasets from the truth, postures at wrong starting values, and
    /// the spec (`held_out` appended to it); returns the spec's path.
    fn synthetic(dir: &Path, held_out: &str) -> PathBuf {
        let truth = postures(
            dir,
            ("truth-a.yaml", "truth-b.yaml"),
            ISCHIAL_K,
            ISCHIAL_C,
            VARIANT_LUMBAR_K,
        );
        dataset_from(dir, &truth[0], "a-am", "AM_seat_pan_z", true);
        dataset_from(dir, &truth[0], "a-stht", "T_head_z", false);
        dataset_from(dir, &truth[1], "b-am", "AM_seat_pan_z", false);
        dataset_from(dir, &truth[1], "b-head-x", "T_head_x", false);
        postures(
            dir,
            ("a.yaml", "b.yaml"),
            2.2 * ISCHIAL_K,
            0.5 * ISCHIAL_C,
            0.5 * VARIANT_LUMBAR_K,
        );
        let spec = format!(
            "postures: [a.yaml, b.yaml]\n\
             shared:\n\
             \x20 - {{path: couplings.ischial.normal.stiffness, bounds: [1e4, 2e5], source: test}}\n\
             \x20 - {{path: couplings.ischial.normal.damping, bounds: [100, 5000], source: test}}\n\
             specific:\n\
             \x20 - {{posture: example-variant, path: joints.lumbar.stiffness, bounds: [500, 2e4], source: test}}\n\
             terms:\n\
             \x20 - {{posture: example-upright, dataset: a-am.csv, weight: 1, range: 1}}\n\
             \x20 - {{posture: example-upright, dataset: a-stht.csv}}\n\
             \x20 - {{posture: example-variant, dataset: b-am.csv}}\n\
             \x20 - {{posture: example-variant, dataset: b-head-x.csv}}\n\
             {held_out}\
             starts: 1\nseed: 1\nmax_iters: 600\noutput: {{dir: out}}\n"
        );
        write(dir, "spec.yaml", &spec)
    }

    fn problem(spec: &Path) -> JointProblem {
        JointProblem::from_spec(FitSpec::load(spec).unwrap()).unwrap()
    }

    #[test]
    fn a_joint_fit_recovers_shared_and_specific_parameters_of_two_postures() {
        let dir = tempfile::tempdir().unwrap();
        let spec = synthetic(
            dir.path(),
            "held_out:\n  - {posture: example-variant, target: am_static}\n",
        );
        let problem = problem(&spec);
        // The shared parameters are set in both postures, the specific one only in the variant.
        let applies: Vec<Vec<usize>> = problem
            .params
            .iter()
            .map(|p| p.applies.iter().map(|(i, _)| *i).collect())
            .collect();
        assert_eq!(applies, [vec![0, 1], vec![0, 1], vec![1]]);
        let report = fit_joint(&problem, None).unwrap();
        for (v, t) in report
            .values
            .iter()
            .zip([ISCHIAL_K, ISCHIAL_C, VARIANT_LUMBAR_K])
        {
            assert!((v / t - 1.0).abs() < 1e-3, "fitted {:?}", report.values);
        }
        assert!(report.before.cost > 1e-2, "{}", report.before.cost);
        assert!(report.after.cost < 1e-8, "{}", report.after.cost);
        // The range term: every point inside ±5 % after the fit, not before.
        assert_eq!(report.after.terms[0].within_range, Some(1.0));
        assert!(report.before.terms[0].within_range < Some(1.0));

        std::fs::create_dir_all(dir.path().join("out")).unwrap();
        let written = write_joint_fitted(&problem, &report, "seatdyn fit --spec (test)").unwrap();
        let (a, b) = (model(&written[0]), model(&written[1]));
        let get = |m: &seatdyn::model::Model, p: &str| Parameter::find(m, p).unwrap().get(m);
        for m in [&a, &b] {
            assert_eq!(
                get(m, "couplings.ischial.normal.stiffness"),
                report.values[0]
            );
            assert_eq!(get(m, "couplings.ischial.normal.damping"), report.values[1]);
        }
        assert_eq!(get(&b, "joints.lumbar.stiffness"), report.values[2]);
        assert_eq!(
            get(&a, "joints.lumbar.stiffness"),
            1.5e3,
            "the variant's own parameter leaked"
        );
        // validate reads the fitted datasets from the header (both postures share the buttock, so all
        // four shaped both); the held-out term is not among them.
        let text = read(&written[1]);
        assert_eq!(
            fitted_dataset_stems(&text),
            ["a-am", "a-stht", "b-am", "b-head-x"]
        );
        assert!(
            text.contains("held out: am_static [posture example-variant]"),
            "{text}"
        );
    }

    #[test]
    fn a_scaled_shared_parameter_keeps_its_ratio_and_recovers_the_base_value() {
        // Truth: the variant's buttock 1.4 times the example's (as Liang & Chiang's kv2 with a backrest);
        // the spec states the ratio, so one value fits both and each posture gets its own.
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let truth = scaled_postures(
            d,
            ("truth-a.yaml", "truth-b.yaml"),
            (ISCHIAL_K, 1.4),
            ISCHIAL_C,
            1.5e3,
        );
        dataset_from(d, &truth[0], "a-am", "AM_seat_pan_z", false);
        dataset_from(d, &truth[1], "b-am", "AM_seat_pan_z", false);
        scaled_postures(
            d,
            ("a.yaml", "b.yaml"),
            (2.0 * ISCHIAL_K, 1.4),
            ISCHIAL_C,
            1.5e3,
        );
        let spec = write(
            d,
            "spec.yaml",
            "postures: [a.yaml, b.yaml]\n\
             shared:\n\
             \x20 - path: couplings.ischial.normal.stiffness\n\
             \x20   bounds: [1e4, 2e5]\n\
             \x20   source: test\n\
             \x20   scale: {factor: 1.4, postures: [example-variant], source: test ratio}\n\
             terms:\n\
             \x20 - {posture: example-upright, dataset: a-am.csv}\n\
             \x20 - {posture: example-variant, dataset: b-am.csv}\n\
             starts: 1\nseed: 1\nmax_iters: 200\noutput: {dir: out}\n",
        );
        let problem = problem(&spec);
        assert_eq!(problem.initial_values(), [2.0 * ISCHIAL_K]);
        let report = fit_joint(&problem, None).unwrap();
        assert!(
            (report.values[0] / ISCHIAL_K - 1.0).abs() < 1e-4,
            "{:?}",
            report.values
        );
        assert!(report.after.cost < 1e-10, "{}", report.after.cost);
        std::fs::create_dir_all(d.join("out")).unwrap();
        let written = write_joint_fitted(&problem, &report, "seatdyn fit --spec (test)").unwrap();
        let k = |p: &Path| {
            let m = model(p);
            Parameter::find(&m, "couplings.ischial.normal.stiffness")
                .unwrap()
                .get(&m)
        };
        assert_eq!(k(&written[0]), report.values[0]);
        assert_eq!(k(&written[1]), report.values[0] * 1.4);
        assert!(
            read(&written[1]).contains("here x1.4"),
            "{}",
            read(&written[1])
        );
        // A scale on a posture the parameter does not reach, or a factor that is no ratio, is refused.
        for (from, to, expect) in [
            (
                "postures: [example-variant]",
                "postures: [example-varient]",
                "unknown posture",
            ),
            ("factor: 1.4", "factor: 0", "finite and > 0"),
        ] {
            let bad = write(d, "bad.yaml", &read(&spec).replace(from, to));
            let err = match FitSpec::load(&bad).map(JointProblem::from_spec) {
                Ok(Ok(_)) => panic!("{to}: accepted"),
                Ok(Err(e)) => e.to_string(),
                Err(e) => e.to_string(),
            };
            assert!(
                err.contains("bad.yaml:") && err.contains(expect),
                "{to}: {err}"
            );
        }
    }

    #[test]
    fn held_out_terms_never_change_the_cost_or_the_fit() {
        let dir = tempfile::tempdir().unwrap();
        let with = problem(&synthetic(
            dir.path(),
            "held_out:\n  - {posture: example-upright, dataset: b-am.csv}\n  - {posture: example-variant, target: am_static}\n",
        ));
        let without = problem(&synthetic(dir.path(), ""));
        for scale in [1.0, 0.7, 1.6] {
            let v: Vec<f64> = with.initial_values().iter().map(|x| x * scale).collect();
            assert_eq!(with.cost(&v).unwrap(), without.cost(&v).unwrap());
        }
        let short = |p: &JointProblem| {
            let mut p = p.clone();
            p.spec.max_iters = 40;
            fit_joint(&p, None).unwrap()
        };
        let (a, b) = (short(&with), short(&without));
        assert_eq!(a.values, b.values);
        assert_eq!(a.after.held_out.len(), 2);
        // b-am.csv is fitted on the variant, which shares the buttock with the example: not independent.
        let flags: Vec<bool> = with
            .held_out
            .iter()
            .map(|t| held_out_is_fitted(&with, t))
            .collect();
        assert_eq!(flags, [true, false]);
        assert!(b.after.held_out.is_empty());
    }

    #[test]
    fn spec_errors_name_the_spec_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let spec = synthetic(dir.path(), "");
        let good = read(&spec);
        let line_of =
            |text: &str, needle: &str| 1 + text.lines().position(|l| l.contains(needle)).unwrap();
        for (from, to, expect) in [
            (
                "{posture: example-variant, dataset: b-am.csv}",
                "{posture: example-varient, dataset: b-am.csv}",
                "unknown posture `example-varient`",
            ),
            (
                "path: couplings.ischial.normal.damping",
                "path: couplings.ischial.normal.dampin",
                "exists in none of the postures",
            ),
            ("dataset: a-stht.csv", "dataset: missing.csv", "missing.csv"),
            (
                "posture: example-variant, path: joints.lumbar.stiffness",
                "posture: example-upright, path: joints.lumbr.stiffness",
                "joints.lumbr.stiffness",
            ),
        ] {
            let text = good.replace(from, to);
            let bad = write(dir.path(), "bad.yaml", &text);
            let err = match FitSpec::load(&bad).map(JointProblem::from_spec) {
                Ok(Ok(_)) => panic!("{to}: accepted"),
                Ok(Err(e)) => e.to_string(),
                Err(e) => e.to_string(),
            };
            let at = format!("bad.yaml:{}", line_of(&text, to));
            assert!(err.contains(&at) && err.contains(expect), "{to}: {err}");
            assert!(err.contains("hint:"), "{err}");
        }
    }

    #[test]
    fn the_command_writes_every_posture_and_the_report_and_refuses_its_inputs() {
        let dir = tempfile::tempdir().unwrap();
        let spec = synthetic(dir.path(), "");
        let text = read(&spec).replace("max_iters: 600", "max_iters: 5");
        write(dir.path(), "spec.yaml", &text);
        let run = |out_dir: &Path| {
            std::process::Command::new(env!("CARGO_BIN_EXE_seatdyn"))
                .args(["fit", "--spec"])
                .arg(&spec)
                .arg("--output-dir")
                .arg(out_dir)
                .output()
                .unwrap()
        };
        let out = dir.path().join("fitted");
        let o = run(&out);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains(
                "shared couplings.ischial.normal.stiffness -> example-upright, example-variant"
            ),
            "{stdout}"
        );
        assert!(
            stdout.contains("specific joints.lumbar.stiffness -> example-variant"),
            "{stdout}"
        );
        for f in ["a.yaml", "b.yaml", "fit-parameters.csv", "fit-terms.csv"] {
            assert!(out.join(f).is_file(), "{f} not written");
        }
        let json: serde_json::Value =
            serde_json::from_str(&read(out.join("fit-report.json"))).unwrap();
        assert_eq!(json["parameters"].as_array().unwrap().len(), 3);
        assert_eq!(json["terms"].as_array().unwrap().len(), 4);
        // Into the postures' own folder, names kept: that would overwrite the inputs.
        let before = read(dir.path().join("a.yaml"));
        let o = run(dir.path());
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("a.yaml"));
        assert_eq!(read(dir.path().join("a.yaml")), before);
    }
}
