//! The shipped recordings (`recordings/example-*.rrd`) hold what a fresh run writes today. Every file is
//! listed in `recordings/recordings.txt` with the `seatdyn` arguments that make it; the test makes each
//! again into a temporary folder and compares the data of the two, read back with rerun's own decoder
//! (entity, component and time point → the values logged; the recording id, the start time and the
//! blueprint, which differ on every run, are left out), so a model change that leaves an example stale
//! fails here. Regenerate them with `recordings/regenerate.sh`.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::Command;

use rerun::external::arrow::array::Array;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// (entity path, component, time points) → the values logged there, as text.
type Digest = BTreeMap<(String, String, Vec<(String, i64)>), Vec<String>>;

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The list: (file name, arguments with `{out}` for the file written).
fn manifest() -> Vec<(String, Vec<String>)> {
    let text = std::fs::read_to_string(repo("recordings/recordings.txt")).unwrap();
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut words = l.split_whitespace().map(str::to_string);
            let name = words.next().unwrap();
            (name, words.collect())
        })
        .collect()
}

/// What a recording's store holds, entity by entity (the recording properties and the blueprint, which
/// differ on every run, left out).
fn digest(path: &Path) -> Digest {
    let reader =
        BufReader::new(File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())));
    let mut out = Digest::new();
    for msg in DecoderApp::decode_lazy(reader) {
        let LogMsg::ArrowMsg(store, arrow) = msg.expect("rerun decodes the file") else {
            continue;
        };
        if store.is_blueprint() {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
        let entity = chunk.entity_path().to_string();
        if entity.starts_with("/__properties") {
            continue;
        }
        let timelines: Vec<(String, &[i64])> = chunk
            .timelines()
            .iter()
            .map(|(name, col)| (name.to_string(), col.times_raw()))
            .collect();
        for component in chunk.components_identifiers() {
            let Some(list) = chunk.components().get_array(component) else {
                continue;
            };
            for row in 0..chunk.num_rows() {
                if list.is_null(row) {
                    continue;
                }
                let mut at: Vec<(String, i64)> =
                    timelines.iter().map(|(n, t)| (n.clone(), t[row])).collect();
                at.sort();
                out.entry((entity.clone(), component.to_string(), at))
                    .or_default()
                    .push(format!("{:?}", list.value(row)));
            }
        }
    }
    for v in out.values_mut() {
        v.sort();
    }
    out
}

/// Runs `seatdyn ARGS` with `{out}` replaced by `out`, in the repository root.
fn make(args: &[String], out: &Path) {
    let out_text = out.to_str().unwrap();
    let args: Vec<String> = args.iter().map(|a| a.replace("{out}", out_text)).collect();
    let o = Command::new(env!("CARGO_BIN_EXE_seatdyn"))
        .args(&args)
        .current_dir(repo(""))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "seatdyn {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The first difference between two digests, described; None when they hold the same.
fn difference(shipped: &Digest, fresh: &Digest) -> Option<String> {
    for (key, values) in fresh {
        match shipped.get(key) {
            None => return Some(format!("{key:?} is not in the shipped file")),
            Some(v) if v != values => {
                return Some(format!(
                    "{key:?} differs: shipped {:.200}…, fresh {:.200}…",
                    v.join(" "),
                    values.join(" ")
                ))
            }
            Some(_) => {}
        }
    }
    shipped
        .keys()
        .find(|k| !fresh.contains_key(*k))
        .map(|k| format!("{k:?} is only in the shipped file"))
}

#[test]
fn every_shipped_recording_is_listed_and_holds_what_a_fresh_run_writes() {
    let listed = manifest();
    let mut shipped: Vec<String> = std::fs::read_dir(repo("recordings"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("example-") && n.ends_with(".rrd"))
        .collect();
    shipped.sort();
    let mut names: Vec<String> = listed.iter().map(|(n, _)| n.clone()).collect();
    names.sort();
    assert_eq!(
        shipped, names,
        "recordings/recordings.txt lists every shipped recording"
    );
    let dir = tempfile::tempdir().unwrap();
    let mut stale = Vec::new();
    for (name, args) in &listed {
        let fresh = dir.path().join(name);
        make(args, &fresh);
        if let Some(d) = difference(
            &digest(&repo(&format!("recordings/{name}"))),
            &digest(&fresh),
        ) {
            stale.push(format!("{name}: {d}"));
        }
    }
    assert!(
        stale.is_empty(),
        "stale recordings (run recordings/regenerate.sh):\n{}",
        stale.join("\n")
    );
}

#[test]
fn the_comparison_sees_a_changed_recording_and_not_a_repeated_one() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, scale: &str| {
        let out = dir.path().join(name);
        let args: Vec<String> = [
            "modes",
            "postures/example-upright.yaml",
            "--record",
            "{out}",
            "--scale",
            scale,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        make(&args, &out);
        digest(&out)
    };
    let a = run("a.rrd", "0.05");
    assert!(a.len() > 100, "the digest holds the recording's data");
    assert_eq!(
        difference(&a, &run("b.rrd", "0.05")),
        None,
        "a repeated run is the same"
    );
    let changed = difference(&a, &run("c.rrd", "0.06")).expect("another amplitude differs");
    assert!(changed.contains("differs"), "{changed}");
}
