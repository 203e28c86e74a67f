//! Monte Carlo batches: reproducible variants, shards that merge into exactly the unsharded study, and
//! sensitivities that point the way the mechanics says.

use std::path::{Path, PathBuf};

use seatdyn::analysis::Linearised;
use seatdyn::batch::{Plan, Shard, Vary};
use seatdyn::model::Model;
use seatdyn::output::variants;
use seatdyn::validation::sensitivity::{
    self, batch_checks, batch_grid, factor, pearson, percentile,
};

use crate::common::{model, read, EXAMPLE};

fn plan(variants: usize, vary: &[&str]) -> Plan {
    Plan {
        variants,
        vary: vary.iter().map(|v| v.parse().unwrap()).collect(),
        seed: 7,
        postures: vec!["example-upright".into()],
    }
}

fn run(models: &[Model], plan: &Plan, shard: Shard) -> Vec<sensitivity::VariantResult> {
    let freqs = batch_grid();
    let check = |s: &[&Linearised]| batch_checks(s, &freqs);
    sensitivity::run(models, plan, shard, &check, &|| {}).unwrap()
}

#[test]
fn requests_parse_or_say_what_to_write() {
    let v: Vary = "joints.lumbar.stiffness=±20".parse().unwrap();
    assert_eq!((v.path.as_str(), v.pct), ("joints.lumbar.stiffness", 20.0));
    assert_eq!("couplings.*.damping=30%".parse::<Vary>().unwrap().pct, 30.0);
    for bad in ["joints.lumbar.stiffness", "x=±abc", "x=±150", "x=0"] {
        let e = bad.parse::<Vary>().unwrap_err().to_string();
        assert!(
            e.contains("PATH=±PCT") || e.contains("between 0 and 100"),
            "{bad}: {e}"
        );
    }
    assert_eq!("2/4".parse::<Shard>().unwrap(), Shard { k: 2, n: 4 });
    for bad in ["0/4", "5/4", "1", "a/b"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
    let model = model(EXAMPLE);
    let e = sensitivity::resolve(&model, &[("joints.lumbr.stiffness=±10".parse().unwrap())])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("joints.lumbar.stiffness"),
        "the error lists the valid paths: {e}"
    );
}

#[test]
fn factors_are_reproducible_bounded_and_uniform() {
    let n = 20_000;
    let xs: Vec<f64> = (0..n)
        .map(|i| factor(3, i, "joints.hip.stiffness", 0.2))
        .collect();
    assert!(xs.iter().all(|x| (0.8..=1.2).contains(x)));
    assert_eq!(
        xs[17],
        factor(3, 17, "joints.hip.stiffness", 0.2),
        "same inputs, same factor"
    );
    assert_ne!(
        xs[17],
        factor(3, 17, "joints.knee.stiffness", 0.2),
        "paths have their own streams"
    );
    // Uniform on [0.8, 1.2]: mean 1, variance 0.4²/12; with 20 000 draws the mean's s.d. is 8e-4.
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    assert!((mean - 1.0).abs() < 4e-3, "{mean}");
    assert!((var / (0.16 / 12.0) - 1.0).abs() < 0.05, "{var}");
}

#[test]
fn statistics_match_closed_forms() {
    let s = [1.0, 2.0, 3.0, 4.0, 5.0];
    assert_eq!(percentile(&s, 0.5), 3.0);
    assert!((percentile(&s, 0.05) - 1.2).abs() < 1e-12);
    let line: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 3.0 - 2.0 * i as f64)).collect();
    assert!((pearson(&line) + 1.0).abs() < 1e-12);
    assert!(pearson(&[(1.0, 1.0), (2.0, 1.0), (3.0, 1.0)]).is_nan());
}

/// Runs and writes shards 1..=n of `plan` into `root/part<k>`; returns those directories.
fn write_shards(models: &[Model], plan: &Plan, n: usize, root: &Path) -> Vec<PathBuf> {
    (1..=n)
        .map(|k| write_shard(models, plan, Shard { k, n }, &root.join(format!("part{k}"))))
        .collect()
}

fn write_shard(models: &[Model], plan: &Plan, shard: Shard, dir: &Path) -> PathBuf {
    let (c, q) = sensitivity::rows(&run(models, plan, shard));
    variants::write(dir, plan, Some(shard), &c, &q).unwrap();
    dir.to_path_buf()
}

#[test]
fn shards_merge_into_exactly_the_unsharded_study() {
    let models = vec![model(EXAMPLE)];
    let p = plan(
        10,
        &[
            "joints.*.stiffness=±20",
            "couplings.ischial.normal.damping=±30",
        ],
    );
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let (c, q) = sensitivity::rows(&run(&models, &p, Shard::ALL));
    variants::write(&whole, &p, None, &c, &q).unwrap();
    let parts = write_shards(&models, &p, 3, tmp.path());
    let merged = tmp.path().join("merged");
    variants::merge(&parts, &merged).unwrap();
    for f in [
        "variants.csv",
        "parameters.csv",
        "summary.csv",
        "sensitivity.csv",
        "plan.json",
    ] {
        assert_eq!(read(whole.join(f)), read(merged.join(f)), "{f}");
    }
    assert_eq!(
        read(whole.join("plan.json")).matches("\"seed\": 7").count(),
        1
    );

    // A missing shard, a shard of another study and no shards at all are errors that say so.
    let e = variants::merge(&parts[..2], &tmp.path().join("m2"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("shard 3 of 3 is missing") && e.contains("rerun array task 3 (`--shard 3/3`)"),
        "{e}"
    );
    let p2 = Plan {
        seed: 8,
        ..p.clone()
    };
    let other = write_shard(
        &models,
        &p2,
        Shard { k: 3, n: 3 },
        &tmp.path().join("other"),
    );
    // The foreign shard is the one the others outvote, even when it is read first.
    let e = variants::merge(
        &[other.clone(), parts[0].clone(), parts[1].clone()],
        &tmp.path().join("m3"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with(&other.join("plan-3-of-3.json").display().to_string())
            && e.contains("another study")
            && e.contains("rerun array task 3 (`--shard 3/3`)"),
        "{e}"
    );
    let e = variants::merge(std::slice::from_ref(&whole), &tmp.path().join("m4"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no shard plans"), "{e}");
}

#[test]
fn a_stiffer_seat_contact_raises_the_resonance() {
    // The buttock spring carries the body's principal vertical mode: stiffer tissue, higher resonance.
    let models = vec![model(EXAMPLE)];
    let p = plan(40, &["couplings.ischial.normal.stiffness=±40"]);
    let (c, q) = sensitivity::rows(&run(&models, &p, Shard::ALL));
    let s = sensitivity::summarise(&c, &q);
    let am = s
        .iter()
        .find(|s| s.id == "am_principal_resonance" && s.posture == "example-upright")
        .unwrap();
    assert_eq!(am.n, 40);
    let (path, r) = &am.correlations[0];
    assert_eq!(path, "couplings.ischial.normal.stiffness");
    assert!(*r > 0.9, "correlation {r}");
    assert!(am.p05 < am.p50 && am.p50 < am.p95, "{am:?}");
}

#[test]
fn a_shard_cut_short_is_refused() {
    let models = vec![model(EXAMPLE)];
    let p = plan(9, &["joints.*.stiffness=±20"]);
    let tmp = tempfile::tempdir().unwrap();
    let dirs = write_shards(&models, &p, 3, tmp.path());
    // A killed job leaves a file cut at a line end: drop the last variant's rows of shard 2.
    let f = dirs[1].join("variants-2-of-3.csv");
    let text = read(&f);
    let kept: Vec<&str> = text.lines().filter(|l| !l.starts_with("7,")).collect();
    std::fs::write(&f, kept.join("\n") + "\n").unwrap();
    let e = variants::merge(&dirs, &tmp.path().join("m"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("variants-2-of-3.csv")
            && e.contains("holds 2 of the shard's 3 variants")
            && e.contains("rerun array task 2 (`--shard 2/3`)"),
        "{e}"
    );
    assert!(
        !tmp.path().join("m").join("summary.csv").exists(),
        "nothing is written"
    );
}

#[test]
fn merge_refuses_shards_edited_after_they_were_written() {
    let models = vec![model(EXAMPLE)];
    let p = plan(6, &["joints.*.stiffness=±20"]);
    let tmp = tempfile::tempdir().unwrap();
    let parts = write_shards(&models, &p, 2, tmp.path());
    let file = parts[1].join("variants-2-of-2.csv");
    let original = std::fs::read_to_string(&file).unwrap();
    let lines: Vec<&str> = original.lines().collect();
    // Row 1 is a variant's first applicable check: its measured value becomes NaN.
    let mut nan: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let mut f: Vec<&str> = lines[1].split(',').collect();
    f[3] = "NaN";
    nan[1] = f.join(",");
    let edits = [
        ("a NaN in an applicable row", nan.join("\n") + "\n"),
        ("a duplicated row", format!("{original}{}\n", lines[1])),
        ("a deleted row", lines[..lines.len() - 1].join("\n") + "\n"),
        (
            "a file cut at a line end mid-variant",
            lines[..3].join("\n") + "\n",
        ),
    ];
    for (what, text) in edits {
        std::fs::write(&file, text).unwrap();
        let e = variants::merge(&parts, &tmp.path().join("merged"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("variants-2-of-2.csv") && e.contains("rerun array task 2 (`--shard 2/2`)"),
            "{what}: {e}"
        );
    }
    std::fs::write(&file, original).unwrap();
    variants::merge(&parts, &tmp.path().join("merged")).unwrap();
}

#[test]
fn variants_with_only_the_checked_sensors_are_judged_the_same() {
    // The batch drops the sensors its checks do not read (sensitivity::batch_model); the checks of a
    // study must be what they are with every sensor kept, value for value.
    let full = vec![model(EXAMPLE)];
    let trimmed = vec![sensitivity::batch_model(&full[0])];
    assert!(trimmed[0].sensors.len() < full[0].sensors.len());
    assert!(trimmed[0].sensors.iter().all(|s| s.name == "head"));
    let p = plan(4, &["joints.*.stiffness=±20", "couplings.*.damping=±20"]);
    let (a, _) = sensitivity::rows(&run(&full, &p, Shard::ALL));
    let (b, _) = sensitivity::rows(&run(&trimmed, &p, Shard::ALL));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((x.id.as_str(), x.passed), (y.id.as_str(), y.passed));
        assert!(
            x.measured == y.measured || (x.measured.is_nan() && y.measured.is_nan()),
            "{}: {} vs {}",
            x.id,
            x.measured,
            y.measured
        );
    }
}
