//! Hostile use of the command line: a table of commands with the exit code and message each must give,
//! run in a fresh copy of the example posture, its URDF and a measured record. After every row the inputs
//! must be byte for byte what they were: no command may replace a file it read.

use std::path::Path;
use std::process::{Command, Stdio};

use super::common::{read, write, EXAMPLE, EXAMPLE_URDF};

/// One row: the arguments (`{d}` is the scratch folder), the exit code, fragments the stderr must hold.
struct Case {
    name: &'static str,
    args: &'static [&'static str],
    rc: i32,
    stderr: &'static [&'static str],
}

const fn case(
    name: &'static str,
    args: &'static [&'static str],
    rc: i32,
    stderr: &'static [&'static str],
) -> Case {
    Case {
        name,
        args,
        rc,
        stderr,
    }
}

const POSTURE: &str = "postures/example-upright.yaml";
const URDF: &str = "models/example-seated-5seg.urdf";
const RECORD: &str = "record.csv";
const REFUSED: &str = "inputs are never overwritten";
const QUARTER: &str = "postures/vehicles/quarter-car.yaml";

#[rustfmt::skip]
fn cases() -> Vec<Case> {
    vec![
        case("frf -o the posture", &["frf", POSTURE, "-o", POSTURE], 2, &["is the posture of this command", REFUSED]),
        case("frf -o the posture, spelled ./", &["frf", POSTURE, "-o", "./postures/../postures/example-upright.yaml"], 2, &["is the posture"]),
        case("frf -o a hard link to the URDF", &["frf", POSTURE, "-o", "hard.urdf"], 2, &["is the model (URDF)"]),
        case("simulate -o the posture", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "-o", POSTURE], 2, &["is the posture"]),
        case("simulate -o its measured excitation", &["simulate", POSTURE, "--excitation", "seat:z=file(path=record.csv,column=a)", "-o", RECORD], 2, &["is the measured excitation"]),
        case("simulate --record the URDF", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "--record", URDF], 2, &["is the model (URDF)"]),
        case("simulate --adaptive 0", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "--adaptive", "0"], 2, &["adaptive tolerance 0e0", "at least 1e-12"]),
        case("simulate --adaptive 1e-300", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "--adaptive", "1e-300"], 2, &["at least 1e-12"]),
        case("simulate --adaptive=-1", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "--adaptive=-1"], 2, &["at least 1e-12"]),
        case("modes --record the posture", &["modes", POSTURE, "--record", POSTURE], 2, &["is the posture"]),
        case("modes -o the URDF", &["modes", POSTURE, "-o", URDF], 2, &["is the model (URDF)"]),
        case("modes --shapes the posture", &["modes", POSTURE, "--shapes", POSTURE], 2, &["is the posture"]),
        case("export --mjcf the URDF", &["export", POSTURE, "--mjcf", URDF], 2, &["is the model (URDF)"]),
        case("exposure --json its record", &["exposure", RECORD, "--signal", "a:Wk", "--json", RECORD], 2, &["is the record"]),
        case("exposure --plot its record", &["exposure", RECORD, "--signal", "a:Wk", "--plot", RECORD], 2, &["is the record"]),
        case("compare -o a posture", &["compare", POSTURE, "-o", POSTURE], 2, &["is the posture"]),
        case("compare --plot the URDF", &["compare", POSTURE, "--plot", URDF], 2, &["is the model (URDF)"]),
        case("fit -o its URDF", &["fit", POSTURE, "--target", "am_peak_hz=5", "--param", "joints.neck.damping=1:100", "-o", URDF], 2, &["is the model (URDF)"]),
        case("a full device reports the error", &["frf", POSTURE, "-o", "/dev/full"], 2, &["cannot write /dev/full", "No space left"]),
        case("stdout on a full device", &["check", POSTURE], 2, &["cannot write stdout", "No space left"]),
        case("--variants beyond one run", &["validate", POSTURE, "--variants", "1000000000000", "--vary", "joints.*=±20", "--report", "mc"], 2, &["at most 10000000", "--shard K/N"]),
        case("--threads far beyond the cores", &["validate", POSTURE, "--variants", "2", "--vary", "joints.*=±20", "--threads", "100000", "--report", "mc"], 2, &["--threads 100000: at most"]),
        case("--vary a glob that matches nothing", &["validate", POSTURE, "--variants", "2", "--vary", "foo.*=±20", "--report", "mc"], 2, &["`foo.*` matches no parameter", "joints.lumbar.stiffness"]),
        case("--vary with two globs", &["validate", POSTURE, "--variants", "2", "--vary", "*.*=±20", "--report", "mc"], 2, &["`*.*` matches no parameter"]),
        case("--vary a joint that does not exist", &["validate", POSTURE, "--variants", "2", "--vary", "joints.elbow.stiffness=±20", "--report", "mc"], 2, &["elbow", "joints.lumbar.stiffness"]),
        case("frf of an unstable posture", &["frf", "unstable.yaml"], 2, &["statically unstable", "lumbar", "hint: the springs"]),
        case("modes of an unstable posture", &["modes", "unstable.yaml"], 2, &["statically unstable", "lumbar"]),
        case("simulate a sine above Nyquist", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=2000,accel=1)", "--duration", "0.1"], 2, &["above the Nyquist frequency 500", "--dt 0.00025"]),
        case("simulate random above Nyquist", &["simulate", POSTURE, "--excitation", "seat:z=random(band=0.5:2000,rms=1,seed=1)", "--duration", "0.1"], 2, &["above the Nyquist"]),
        case("rapier with the integrator's options", &["simulate", POSTURE, "--engine", "rapier", "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "--contact", "bilateral", "--rho-inf", "0.5"], 2, &["--engine rapier does not take --contact, --rho-inf"]),
        case("frf frequencies far out of range", &["frf", POSTURE, "--freqs", "1e308"], 2, &["outside 1e-3 to 1e4 Hz"]),
        case("frf --excitation without --nonlinear", &["frf", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)"], 2, &["--nonlinear"]),
        case("frf --settle below zero", &["frf", POSTURE, "--nonlinear", "--excitation", "seat:z=random(band=0.5:20,rms=1,seed=1)", "--settle=-1"], 2, &["settling time must be at least 0"]),
        case("frf the same input twice", &["frf", POSTURE, "--input", "seat:z", "--input", "seat:z"], 2, &["--input seat:z is given twice"]),
        case("a posture with an empty name", &["check", "nameless.yaml"], 2, &["nameless.yaml:", "`name` is empty"]),
        case("a record that names its column twice", &["simulate", POSTURE, "--excitation", "seat:z=file(path=twice.csv,column=a)"], 2, &["twice.csv", "`a` more than once"]),
        case("exposure of a record that names its column twice", &["exposure", "twice.csv", "--signal", "a:Wk"], 2, &["`a` more than once"]),
        case("simulate that throws the body off the seat", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=20)", "--duration", "2"], 0, &["warning: at t = 0.2", "lost contact with every support", "9 times", "s in all, the longest 0.1"]),
        case("a posture that bends a joint beyond its URDF limit", &["check", "postures/bent.yaml"], 0, &["warning: postures/bent.yaml: in the posture, joint `lumbar` at 1.7453 rad (100.00°) is outside its URDF limit -1.5 to 1.5 rad (-85.94° to 85.94°, postures/../models/example-seated-5seg.urdf:28)"]),
        case("frf of a posture beyond a joint limit warns too", &["frf", "postures/bent.yaml", "--freqs", "5"], 0, &["joint `lumbar` at 1.7453 rad (100.00°) is outside its URDF limit"]),
        case("simulate that rocks a joint past its URDF limit", &["simulate", "postures/tight.yaml", "--excitation", "seat:x=sine(freq=2,accel=6)", "--duration", "3"], 0, &["warning: at t = 0.8", "joint `lumbar` left its URDF limit -0.02 to 0.02 rad (-1.15° to 1.15°, postures/../models/tight.urdf:28) at -0.020", "furthest out 0.027"]),
        case("a URDF limit whose lower bound is above its upper", &["check", "postures/inverted.yaml"], 2, &["inverted.urdf:28", "joint `lumbar`: <limit> lower 1.5 is above upper -1.5"]),
        case("a measured excitation with a bad row far into the file", &["simulate", POSTURE, "--excitation", "seat:z=file(path=badrow.csv,column=a)"], 2, &["badrow.csv:6002: `abc` in column `a` is not a finite number"]),
        case("a measured record whose ramps outweigh it", &["simulate", POSTURE, "--excitation", "seat:z=file(path=record.csv,column=a)", "--duration", "0.1"], 0, &["warning: excitation `file(path=record.csv,column=a)`: its ramps add up to 2.8", "the record itself peaks at 1.0", "from its mean at the start", "hint: a longer ramp="]),
        case("a measured record that is not a regular file", &["simulate", POSTURE, "--excitation", "seat:z=file(path=/dev/null,column=a)"], 2, &["/dev/null: not a regular file", "read more than once"]),
        case("a measured record with a line of 2 MB", &["simulate", POSTURE, "--excitation", "seat:z=file(path=wide.csv,column=a)"], 2, &["wide.csv:3: the line is longer than 1 MB"]),
        case("frf --nonlinear -o its measured excitation", &["frf", POSTURE, "--nonlinear", "--excitation", "seat:z=file(path=record.csv,column=a)", "-o", RECORD], 2, &["is the measured excitation"]),
        case("exposure of a record that starts with a byte-order mark", &["exposure", "bom.csv", "--signal", "a:Wk"], 0, &[]),
        case("a measured excitation that starts with a byte-order mark", &["simulate", POSTURE, "--excitation", "seat:z=file(path=bom.csv,column=a)", "--duration", "0.5"], 0, &[]),
        case("an oversized posture", &["check", "big.yaml"], 2, &["files over 4 MB are refused"]),
        case("exposure of a 2 Hz record", &["exposure", "slow.csv", "--signal", "a:Wk"], 2, &["sampled at 2", "160 to 100000 Hz"]),
        case("exposure of a 1 MHz record", &["exposure", "fast.csv", "--signal", "a:Wk"], 2, &["sampled at 1", "160 to 100000 Hz"]),
        case("exposure of values that overflow", &["exposure", "huge.csv", "--signal", "a:Wk"], 2, &["overflow", "m/s²"]),
        case("exposure for 1e9 hours", &["exposure", RECORD, "--signal", "a:Wk", "--exposure-h", "1e9"], 2, &["at most 24"]),
        // Issue 19, data loss: no output replaces an input, a device or a FIFO, or another output.
        case("fit -o a dataset's sidecar", &["fit", POSTURE, "--target", "dataset:ds/curve.csv", "--param", "joints.neck.damping=1:100", "--max-iters", "2", "--starts", "1", "-o", "ds/curve.yaml"], 2, &["is a dataset's sidecar", REFUSED]),
        case("ride --report over its road", &["ride", QUARTER, "--road", "csv:D/ride.csv", "--speed", "20", "--report", "D"], 2, &["is the road profile", REFUSED]),
        case("validate --report into its dataset folder", &["validate", POSTURE, "--dataset", "ds", "--report", "ds"], 2, &["is the folder ds this command reads its inputs from"]),
        case("validate --report over its dataset", &["validate", POSTURE, "--dataset", "rep/results.csv", "--report", "rep"], 2, &["reads its inputs from"]),
        case("simulate --record a FIFO", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "--record", "./fifo"], 2, &["--record: ./fifo is a character device, a FIFO or a socket"]),
        case("modes --record a FIFO", &["modes", POSTURE, "--record", "./fifo"], 2, &["a FIFO or a socket"]),
        case("ride --record a FIFO", &["ride", QUARTER, "--road", "bump:height=0.05,length=0.5", "--speed", "10", "--record", "./fifo"], 2, &["a FIFO or a socket"]),
        case("fit -o a FIFO", &["fit", POSTURE, "--target", "am_peak_hz=5", "--param", "joints.neck.damping=1:100", "--max-iters", "2", "--starts", "1", "-o", "fifo"], 2, &["-o: fifo is a character device, a FIFO or a socket"]),
        case("simulate -o and --record one file", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=4,accel=1)", "--duration", "0.1", "-o", "recordings/x.rrd", "--record", "x.rrd"], 2, &["are the same file"]),
        case("modes -o and --shapes one file", &["modes", POSTURE, "-o", "x.csv", "--shapes", "./x.csv"], 2, &["x.csv and ./x.csv are the same file"]),
        case("ride --json and -o one file", &["ride", QUARTER, "--road", "bump:height=0.05,length=0.5", "--speed", "10", "--json", "x.json", "-o", "x.json"], 2, &["are the same file"]),
        case("exposure --json and --third-octave one file", &["exposure", RECORD, "--signal", "a:Wk", "--json", "x.json", "--third-octave", "x.json"], 2, &["are the same file"]),
        // Aborts: counts are checked before anything is allocated.
        case("fit --starts 1e12", &["fit", POSTURE, "--target", "am_peak_hz=5", "--param", "joints.neck.damping=1:100", "--starts", "1000000000000", "-o", "out.yaml"], 2, &["--starts 1000000000000: 1 to 10000"]),
        case("ride --points 1e12", &["ride", QUARTER, "--road", "C", "--speed", "20", "--spectral", "--points", "1000000000000"], 2, &["at least 101 and at most 100000 frequencies"]),
        case("ride --speed 1:1e9:1e-9", &["ride", QUARTER, "--road", "C", "--speed", "1:1e9:1e-9", "--spectral"], 2, &["speeds; at most 100000"]),
        case("ride --speed 10:40:1e-8", &["ride", QUARTER, "--road", "C", "--speed=10:40:1e-8", "--spectral"], 2, &["speeds; at most 100000"]),
        case("ride --speed 10:40:5e-300", &["ride", QUARTER, "--road", "C", "--speed=10:40:5e-300", "--spectral"], 2, &["speeds; at most 100000"]),
        case("exposure of /dev/zero", &["exposure", "/dev/zero", "--signal", "a:Wk"], 2, &["the record is not a regular file (a character device)"]),
        // Endless waits: nothing but a regular file is opened.
        case("ride on a road of /dev/zero", &["ride", QUARTER, "--road", "csv:/dev/zero", "--speed", "20"], 2, &["/dev/zero:0: the road profile is not a regular file (a character device)"]),
        case("compare with a spectrum of /dev/zero", &["compare", POSTURE, "--spectrum", "/dev/zero"], 2, &["the spectrum is not a regular file"]),
        case("fit --spec /dev/zero", &["fit", "--spec", "/dev/zero"], 2, &["the fit spec is not a regular file"]),
        case("a dataset that links to /dev/zero", &["validate", POSTURE, "--dataset", "zero"], 2, &["the dataset is not a regular file"]),
        case("ride on a road of a FIFO", &["ride", QUARTER, "--road", "csv:fifo", "--speed", "20"], 2, &["the road profile is not a regular file (a FIFO)"]),
        case("exposure of a FIFO", &["exposure", "fifo", "--signal", "a:Wk"], 2, &["the record is not a regular file (a FIFO)"]),
        case("compare with a spectrum of a FIFO", &["compare", POSTURE, "--spectrum", "fifo"], 2, &["the spectrum is not a regular file (a FIFO)"]),
        case("a measured excitation of a FIFO", &["simulate", POSTURE, "--excitation", "seat:z=file(path=fifo,column=a)"], 2, &["not a regular file"]),
        // Stability everywhere: warned where the answer still means something, refused where not.
        case("check of an unstable posture warns", &["check", "unstable.yaml"], 0, &["warning: posture `example-upright` is statically unstable"]),
        case("compare of an unstable posture", &["compare", "unstable.yaml"], 2, &["unstable.yaml: posture `example-upright` is statically unstable"]),
        case("validate of an unstable posture", &["validate", "unstable.yaml"], 2, &["statically unstable"]),
        case("fit of an unstable posture", &["fit", "unstable.yaml", "--target", "am_peak_hz=5", "--param", "joints.neck.damping=1:100", "-o", "out.yaml"], 2, &["statically unstable"]),
        case("unstable variants of a batch", &["validate", "unstable.yaml", "--variants", "2", "--vary", "joints.*=±1", "--report", "mc"], 0, &["warning: 2 of 2 variants are statically unstable"]),
        // Numbers that cannot be right.
        case("ride at 1e6 m/s", &["ride", QUARTER, "--road", "C", "--speed", "1e6", "--duration", "1"], 2, &["from 0.1 to 340 m/s"]),
        case("ride at 1e-300 m/s", &["ride", QUARTER, "--road", "C", "--speed=1e-300", "--spectral"], 2, &["from 0.1 to 340 m/s"]),
        case("ride at 1e300 m/s", &["ride", QUARTER, "--road", "C", "--speed=1e300", "--spectral"], 2, &["from 0.1 to 340 m/s"]),
        case("a road band to 1e6 cycle/m", &["ride", QUARTER, "--road", "iso8608:gd=256e-6,hi=1e6", "--speed", "20", "--duration", "60"], 2, &["the band is 0.001 ≤ lo < hi ≤ 100 cycle/m"]),
        case("a road band from 1e-300 cycle/m", &["ride", QUARTER, "--road", "iso8608:gd=256e-6,lo=1e-300", "--speed", "20", "--spectral"], 2, &["the band is"]),
        case("a road of gd 1e300", &["ride", QUARTER, "--road", "iso8608:gd=1e300", "--speed", "20", "--spectral"], 2, &["at most 1 m³"]),
        case("a road the step cannot resolve", &["ride", QUARTER, "--road", "iso8608:gd=256e-6,hi=100", "--speed", "20", "--duration", "10"], 2, &["beyond the Nyquist frequency 500 Hz", "--dt 2.5e-4"]),
        case("a ride shorter than one step", &["ride", QUARTER, "--road", "bump:height=0.05,length=0.5", "--speed", "20", "--duration", "1e-9"], 2, &["shorter than one time step"]),
        case("a bump between two steps", &["ride", QUARTER, "--road", "bump:height=0.05,length=0.001", "--speed", "20"], 2, &["the bump of 0.001 m passes under a wheel in 0.00005 s", "--dt 2.5e-5"]),
        case("a profile that starts above the road", &["ride", QUARTER, "--road", "polyline:0,0.5;10,0.5", "--speed", "20", "--duration", "0.5"], 0, &["warning: --road polyline: the profile starts at 0.5 m", "subtract 0.5 m"]),
        case("a road key given twice", &["ride", QUARTER, "--road", "bump:height=0.05,height=0.1,length=0.5", "--speed", "10"], 2, &["`height` is given twice"]),
        case("frf --freqs with a frequency twice", &["frf", POSTURE, "--freqs", "5,5"], 2, &["5 Hz is given twice"]),
        case("exposure of a record of two rows", &["exposure", "two.csv", "--signal", "a:Wk"], 2, &["the record lasts", "at least 1 s is evaluated"]),
        case("a sidecar criterion of NaN", &["validate", POSTURE, "--dataset", "nan"], 2, &["`acceptance.max_relative_rms_error: NaN` is not a criterion"]),
        case("a sidecar criterion below zero", &["validate", POSTURE, "--dataset", "neg"], 2, &["`acceptance.max_relative_rms_error: -1` is not a criterion"]),
        // Sampling.
        case("frf --nonlinear of an aliased sine", &["frf", POSTURE, "--nonlinear", "--excitation", "seat:z=sine(freq=30,accel=1)", "--dt", "0.02"], 2, &["above the Nyquist frequency 25", "--dt 0.016"]),
        case("simulate a 400 Hz record at dt 0.01", &["simulate", POSTURE, "--excitation", "seat:z=file(path=r400.csv,column=a)", "--dt", "0.01", "--duration", "1"], 2, &["above the Nyquist frequency 50"]),
        case("a pulse shorter than a step", &["simulate", POSTURE, "--excitation", "seat:z=pulse(peak=10,duration=0.0001,start=0.00045)", "--duration", "0.01"], 2, &["reaches 10000 Hz", "--dt 0.00005"]),
        case("a time step longer than the run", &["simulate", POSTURE, "--excitation", "seat:z=pulse(peak=1,duration=0.1)", "--duration", "1", "--dt", "1e300"], 2, &["--dt 1e300: a time step is positive and at most the duration"]),
        case("--output-every that aliases the output", &["simulate", POSTURE, "--excitation", "seat:z=sine(freq=300,accel=1)", "--duration", "0.05", "--dt", "0.0005", "--output-every", "10"], 0, &["warning: --output-every 10", "aliases it", "--output-every 3 or less"]),
        // Each weighting's band sets the rate.
        case("exposure of a 20 Hz record with Wf", &["exposure", "ship.csv", "--signal", "a:Wf"], 0, &[]),
        case("exposure of a 20 Hz record with Wk", &["exposure", "ship.csv", "--signal", "a:Wk"], 2, &["Wk is evaluated for 160 to 100000 Hz"]),
    ]
}

/// A scratch folder with the example posture and URDF (in their usual layout), a hard link to the URDF
/// and a small measured record.
fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), POSTURE, &read(EXAMPLE));
    write(dir.path(), URDF, &read(EXAMPLE_URDF));
    std::fs::hard_link(dir.path().join(URDF), dir.path().join("hard.urdf")).unwrap();
    let rows: String = (0..2000)
        .map(|i| format!("{},{}\n", i as f64 / 1000.0, (i as f64 * 0.02).sin()))
        .collect();
    write(dir.path(), RECORD, &format!("time_s,a\n{rows}"));
    let record = |name: &str, dt: f64, a: f64| {
        let rows: String = (0..400)
            .map(|i| format!("{},{a}\n", i as f64 * dt))
            .collect();
        write(dir.path(), name, &format!("time_s,a\n{rows}"));
    };
    let unstable =
        read(EXAMPLE).replace("lumbar: { stiffness: 1.5e3", "lumbar: { stiffness: 1.0e-6");
    assert_ne!(
        unstable,
        read(EXAMPLE),
        "the example's lumbar spring is where this test expects it"
    );
    write(
        dir.path(),
        "unstable.yaml",
        &unstable.replace("../models/", "models/"),
    );
    write(
        dir.path(),
        "nameless.yaml",
        &unstable
            .replace("lumbar: { stiffness: 1.0e-6", "lumbar: { stiffness: 1.5e3")
            .replace("name: example-upright", "name: \"\""),
    );
    write(
        dir.path(),
        "twice.csv",
        "time_s,a,a\n0,0,0\n0.001,1,1\n0.002,0,0\n",
    );
    write(dir.path(), "bom.csv", &format!("\u{feff}time_s,a\n{rows}"));
    // A bad row beyond the first window of the streamed spline (line 6002: the header is line 1).
    let long: String = (0..10_000)
        .map(|i| match i {
            6000 => format!("{},abc\n", i as f64 / 1000.0),
            _ => format!("{},{}\n", i as f64 / 1000.0, (i as f64 * 0.02).sin()),
        })
        .collect();
    write(dir.path(), "badrow.csv", &format!("time_s,a\n{long}"));
    // The example with its lumbar bent to 100° (its URDF limit is ±1.5 rad = ±85.94°), with that limit cut
    // to ±0.02 rad, and with the limit's bounds swapped.
    let example = read(EXAMPLE);
    write(
        dir.path(),
        "postures/bent.yaml",
        &example.replace("lumbar: 0.0", "lumbar: 100.0"),
    );
    let lumbar_limit = r#"<limit lower="-1.5" upper="1.5" effort="1000" velocity="10"/></joint>"#;
    let urdf = read(EXAMPLE_URDF);
    let (before, after) = urdf.split_once(r#"<joint name="lumbar""#).unwrap();
    for (name, limit) in [
        ("tight", r#"lower="-0.02" upper="0.02""#),
        ("inverted", r#"lower="1.5" upper="-1.5""#),
    ] {
        let lumbar = after.replacen(
            lumbar_limit,
            &lumbar_limit.replace(r#"lower="-1.5" upper="1.5""#, limit),
            1,
        );
        assert_ne!(
            lumbar, after,
            "the example's lumbar limit is where this test expects it"
        );
        write(
            dir.path(),
            &format!("models/{name}.urdf"),
            &format!("{before}<joint name=\"lumbar\"{lumbar}"),
        );
        let posture = example.replace("example-seated-5seg.urdf", &format!("{name}.urdf"));
        write(dir.path(), &format!("postures/{name}.yaml"), &posture);
    }
    issue_19_fixtures(dir.path());
    record("slow.csv", 0.5, 1.0);
    record("fast.csv", 1e-6, 1.0);
    record("huge.csv", 1e-3, 1e300);
    dir
}

/// What issue 19's rows read: the quarter car, a road profile, a FIFO, datasets (one linking to /dev/zero,
/// two with criteria that are no criteria), records at 400 Hz, 20 Hz and of two rows.
fn issue_19_fixtures(dir: &Path) {
    for f in [QUARTER, "models/vehicles/quarter-car.urdf"] {
        write(dir, f, &read(f));
    }
    let road: String = (0..200)
        .map(|i| format!("{},{}\n", i as f64 * 0.5, 0.002 * (i % 5) as f64))
        .collect();
    write(
        dir,
        "D/ride.csv",
        &format!("distance_m,elevation_m\n0,0\n{road}").replace("0,0\n0,0\n", "0,0\n"),
    );
    let _ = Command::new("mkfifo").arg(dir.join("fifo")).status();
    let curve = "data/biodynamics/curves/wang-rakheja-boileau-2004-nvf-am";
    let (csv, yaml) = (read(format!("{curve}.csv")), read(format!("{curve}.yaml")));
    write(dir, "ds/curve.csv", &csv);
    write(dir, "ds/curve.yaml", &yaml);
    write(dir, "rep/results.csv", &csv);
    write(dir, "rep/results.yaml", &yaml);
    write(dir, "zero/curve.yaml", &yaml);
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero/curve.csv")).unwrap();
    for (name, value) in [("nan", ".nan"), ("neg", "-1")] {
        write(dir, &format!("{name}/curve.csv"), &csv);
        let edited = yaml.replace(
            "max_relative_rms_error: 0.10",
            &format!("max_relative_rms_error: {value}"),
        );
        assert_ne!(
            edited, yaml,
            "the sidecar's criterion is where this test expects it"
        );
        write(dir, &format!("{name}/curve.yaml"), &edited);
    }
    let rows = |n: usize, rate: f64, f: f64| -> String {
        (0..n)
            .map(|i| {
                let t = i as f64 / rate;
                format!("{t},{}\n", (2.0 * std::f64::consts::PI * f * t).sin())
            })
            .collect()
    };
    write(
        dir,
        "r400.csv",
        &format!("time_s,a\n{}", rows(2000, 400.0, 150.0)),
    );
    write(
        dir,
        "ship.csv",
        &format!("time_s,a\n{}", rows(2000, 20.0, 0.2)),
    );
    write(dir, "two.csv", "time_s,a\n0,1\n0.001,1\n");
}

/// Every file and FIFO under `dir` with its bytes (None for a FIFO): after a row, each must still be there,
/// of the same kind, with the same bytes.
fn inputs(dir: &Path) -> Vec<(std::path::PathBuf, Option<Vec<u8>>)> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let (path, t) = (e.path(), e.file_type().unwrap());
            if t.is_dir() {
                todo.push(path);
            } else if t.is_file() {
                out.push((path.clone(), Some(std::fs::read(&path).unwrap())));
            } else if !t.is_symlink() {
                out.push((path, None));
            }
        }
    }
    out.sort();
    out
}

fn unchanged(before: &[(std::path::PathBuf, Option<Vec<u8>>)]) -> bool {
    use std::os::unix::fs::FileTypeExt;
    before.iter().all(|(path, bytes)| match bytes {
        Some(b) => {
            std::fs::symlink_metadata(path).is_ok_and(|m| m.is_file())
                && std::fs::read(path).is_ok_and(|now| &now == b)
        }
        None => std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo()),
    })
}

fn seatdyn(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_seatdyn"));
    c.args(args).current_dir(dir).stdin(Stdio::null());
    c
}

#[test]
fn a_preload_beyond_any_body_is_warned_of() {
    let dir = scratch();
    // Every coupling at 1e-6 N/m: under `preload: hold` each is pre-stretched by ~1e8 m.
    let mut soft = read(EXAMPLE).replace("../models/", "models/");
    for k in ["4.29e4", "2.0e4", "1.0e4", "1.0e5", "5.0e4"] {
        soft = soft.replace(&format!("{{ stiffness: {k}"), "{ stiffness: 1.0e-6");
    }
    write(dir.path(), "soft.yaml", &soft);
    let out = seatdyn(dir.path(), &["check", "soft.yaml"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: soft.yaml: spring `") && err.contains("beyond any body"),
        "{err}"
    );
    let out = seatdyn(dir.path(), &["check", POSTURE]).output().unwrap();
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs a row; the stdout of `check` goes to /dev/full, every other stdout is discarded.
fn run_case(c: &Case) -> Result<(), String> {
    let dir = scratch();
    if c.args.contains(&"big.yaml") {
        write(
            dir.path(),
            "big.yaml",
            &format!("# {}\n", "x".repeat(5 << 20)),
        );
    }
    if c.args.iter().any(|a| a.contains("wide.csv")) {
        let wide = format!("time_s,a\n0,0\n0.001,{}\n", "1".repeat(2 << 20));
        write(dir.path(), "wide.csv", &wide);
    }
    let before = inputs(dir.path());
    let stdout = if c.name.starts_with("stdout") {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
            .into()
    } else {
        Stdio::null()
    };
    let out = seatdyn(dir.path(), c.args)
        .stdout(stdout)
        .output()
        .map_err(|e| e.to_string())?;
    let err = String::from_utf8_lossy(&out.stderr);
    let mut wrong = Vec::new();
    if out.status.code() != Some(c.rc) {
        wrong.push(format!("exit {:?}, expected {}", out.status.code(), c.rc));
    }
    for f in c.stderr {
        if !err.contains(f) {
            wrong.push(format!("stderr lacks `{f}`"));
        }
    }
    if err.contains("panicked") {
        wrong.push("panicked".into());
    }
    if !unchanged(&before) {
        wrong.push("an input file changed".into());
    }
    // Only finite numbers leave the tool: no table the command wrote holds a NaN or an infinity.
    for (path, bytes) in inputs(dir.path()) {
        let new = !before.iter().any(|(p, _)| *p == path);
        let text = bytes.map(|b| String::from_utf8_lossy(&b).into_owned());
        if let (true, true, Some(text)) = (new, path.extension().is_some_and(|e| e == "csv"), text)
        {
            let cells = text.lines().flat_map(|l| l.split(','));
            if let Some(bad) = cells
                .map(str::trim)
                .find(|c| matches!(*c, "NaN" | "inf" | "-inf"))
            {
                wrong.push(format!("{} holds `{bad}`", path.display()));
            }
        }
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!("{}: {} (stderr: {err})", c.name, wrong.join("; ")))
    }
}

#[test]
fn hostile_commands_get_clear_errors_and_lose_no_file() {
    let failures: Vec<String> = cases().iter().filter_map(|c| run_case(c).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        cases().len(),
        failures.join("\n")
    );
}

#[test]
fn a_closed_pipe_is_silent() {
    let dir = scratch();
    // Another test's child forked at the same moment holds a copy of the read end until it execs (the
    // descriptor is close-on-exec, not close-on-fork), and then the short report fits the pipe and the run
    // succeeds: on a loaded machine that happens now and then, so a clean exit is retried, a wrong one not.
    for _ in 0..5 {
        let mut child = seatdyn(dir.path(), &["check", POSTURE])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader goes away before the first line
        let out = child.wait_with_output().unwrap();
        match out.status.code() {
            Some(141) => {
                assert!(
                    out.stderr.is_empty(),
                    "{}",
                    String::from_utf8_lossy(&out.stderr)
                );
                return;
            }
            Some(0) => continue,
            _ => panic!("{out:?}"),
        }
    }
    panic!("five runs never saw the closed pipe");
}

#[test]
fn an_output_through_a_symbolic_link_replaces_its_target_and_keeps_the_link() {
    let dir = scratch();
    std::fs::write(dir.path().join("real.csv"), "old").unwrap();
    std::os::unix::fs::symlink("real.csv", dir.path().join("link.csv")).unwrap();
    let out = seatdyn(dir.path(), &["modes", POSTURE, "-o", "link.csv"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let link = std::fs::symlink_metadata(dir.path().join("link.csv")).unwrap();
    assert!(link.file_type().is_symlink());
    let text = std::fs::read_to_string(dir.path().join("real.csv")).unwrap();
    assert!(text.starts_with("mode,frequency_hz"), "{text}");
}

/// The record of `tests/data/file-excitation-global-spline.csv`: `n` unevenly spaced samples (1 ms ± 0.2 ms)
/// of a mean, two tones and a little noise. That file holds what the former version of `file(...)` — which
/// read the whole record and solved one global natural spline — gave at knots, between knots and near both
/// ends (`ramp=1e-6`: untapered there) of these records: one of 20000 samples (five windows of the streamed
/// spline) and one of 10 (less than one window).
fn golden_record(n: usize) -> String {
    use std::f64::consts::PI;
    let mut csv = String::from("time_s,a\n");
    for i in 0..n {
        let k = i as f64;
        let t = 1.5 + k * 1e-3 + 2e-4 * (0.7 * k).sin();
        let noise = ((i * 7919) % 101) as f64 / 50.0 - 1.0;
        let a = 0.7 + (2.0 * PI * 3.1 * t).sin() + 0.4 * (2.0 * PI * 17.0 * t + 1.0).sin();
        csv += &format!("{t},{}\n", a + 0.05 * noise);
    }
    csv
}

#[test]
fn a_streamed_file_excitation_equals_the_former_global_spline() {
    use seatdyn::excitation::Signal;
    let dir = tempfile::tempdir().unwrap();
    let golden = read("tests/data/file-excitation-global-spline.csv");
    for (name, n) in [("long", 20000), ("short", 10)] {
        write(dir.path(), &format!("{name}.csv"), &golden_record(n));
        let spec = format!("file(path={name}.csv,column=a,ramp=1e-6)");
        let signal = Signal::parse(&spec, dir.path()).unwrap();
        let mut rows: Vec<[f64; 4]> = golden
            .lines()
            .filter_map(|l| l.strip_prefix(&format!("{name},")))
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                [v[0], v[1], v[2], v[3]]
            })
            .collect();
        assert!(rows.len() > 10, "{name}: {} golden rows", rows.len());
        // In increasing time, as the integrator asks; then the two ends again (read anew from the start).
        rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
        rows.extend([rows[0], rows[rows.len() - 1]]);
        let scale: Vec<f64> = (1..4)
            .map(|k| rows.iter().map(|r| r[k].abs()).fold(0.0, f64::max))
            .collect();
        let mut worst = [0.0f64; 3];
        for r in &rows {
            let got = signal.at(r[0]);
            for k in 0..3 {
                worst[k] = worst[k].max((got[k] - r[k + 1]).abs() / scale[k]);
            }
        }
        eprintln!("{name}: streamed vs global spline, relative (d, v, a): {worst:?}");
        assert!(worst.iter().all(|w| *w <= 1e-12), "{name}: {worst:?}");
        assert!(signal.check_read().is_ok());
    }
}

/// Issue 19, rule 1: a random road longer than one table is ridden whole, as a whole number of periods of
/// one road (each an exact ISO 8608 sample), and says so; its a_w is still the spectral one (the quarter
/// car does not lift off on this road: it is linear, and a whole number of periods is exact).
#[test]
fn a_ride_longer_than_one_road_table_is_evaluated_whole() {
    let dir = scratch();
    let road = "iso8608:gd=256e-6,hi=20";
    let args = ["ride", QUARTER, "--road", road, "--speed", "5"];
    let time = [
        &args[..],
        &["--duration", "1100", "--dt", "0.004", "--json", "t.json"],
    ]
    .concat();
    let out = seatdyn(dir.path(), &time).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{out:?}");
    assert!(
        text.contains("1100.0 s evaluated")
            && text.contains("the road is 2 periods of one random road of 2.8 km"),
        "{text}"
    );
    let spectral = [&args[..], &["--spectral", "--json", "s.json"]].concat();
    assert!(seatdyn(dir.path(), &spectral).status().unwrap().success());
    let a_w = |f: &str| -> f64 {
        let v: serde_json::Value = serde_json::from_str(&read(dir.path().join(f))).unwrap();
        v["sensors"]["body"]["z"]["a_w"].as_f64().unwrap()
    };
    let (t, s) = (a_w("t.json"), a_w("s.json"));
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&read(dir.path().join("t.json"))).unwrap()
            ["duration_s"],
        1100.0
    );
    assert!((t / s - 1.0).abs() < 0.02, "time {t} vs spectral {s}");
}
