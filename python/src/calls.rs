//! `seatdyn.exposure`, `seatdyn.ride` and `seatdyn.validate`: the CLI's `exposure`, `ride` and `validate`
//! through the same library calls, results shaped as their JSON files.

use std::path::PathBuf;

use pyo3::prelude::*;

use seatdyn::exposure::daily::check_exposure_h;
use seatdyn::exposure::evaluate::{evaluate_columns, ExposureRequest, SignalSpec};
use seatdyn::ride::road::RoadSpec;
use seatdyn::ride::spectral::DEFAULT_POINTS;
use seatdyn::ride::speed::parse_speeds;
use seatdyn::ride::sweep::{evaluate, RideMethod, Vehicle};
use seatdyn::validation::datasets::load_datasets;
use seatdyn::validation::run::{validate_postures, Stage};

use crate::posture::load_system;
use crate::{detached, json_to_py, runtime_error, value_error, warn, LoadError};

/// exposure(time_s, accel, weighting="Wk", k=1.0, *, column="accel", exposure_h=None) -> dict
///
/// The ISO 2631-1 evaluation of one acceleration record (m/s², rad/s² for rotation) sampled at the
/// uniformly spaced `time_s` (s), as the `signals` entry of `seatdyn exposure --json` on a CSV with these
/// two columns: `a_w` (weighted r.m.s., m/s²), `mtvv` (m/s²), `vdv` (m/s^1.75), `evdv` (m/s^1.75),
/// `crest_factor`, `msdv` (m/s^1.5, Wf only), plus `column`, `weighting` and `k`; `sampling_rate_hz`,
/// `duration_s`, `comfort` and, with `exposure_h` (h), `daily` (A(8), daily VDV, action and limit values).
#[pyfunction]
#[pyo3(signature = (time_s, accel, weighting = "Wk", k = 1.0, *, column = "accel", exposure_h = None))]
pub fn exposure<'py>(
    py: Python<'py>,
    time_s: Vec<f64>,
    accel: Vec<f64>,
    weighting: &str,
    k: f64,
    column: &str,
    exposure_h: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    if time_s.len() != accel.len() {
        return Err(value_error(format!(
            "time_s has {} samples and accel {}: give one acceleration per time",
            time_s.len(),
            accel.len()
        )));
    }
    let exposure_h = exposure_h.unwrap_or_default();
    for &h in &exposure_h {
        check_exposure_h(h).map_err(value_error)?;
    }
    // The CLI's `--signal COLUMN:WEIGHTING:K`, parsed by the same parser.
    let spec: SignalSpec = format!("{column}:{weighting}:{k}")
        .parse()
        .map_err(value_error)?;
    let request = ExposureRequest {
        signals: vec![spec],
        exposure_h,
        seat: None,
        third_octave: false,
    };
    let report = detached(py, || {
        evaluate_columns(&time_s, &[(column, accel.as_slice())], &request)
    })?
    .map_err(value_error)?;
    let mut value = serde_json::to_value(&report).map_err(runtime_error)?;
    // One signal: its entry at the top level, beside the record's facts.
    if let Some(obj) = value.as_object_mut() {
        if let Some(serde_json::Value::Array(mut signals)) = obj.remove("signals") {
            if let Some(serde_json::Value::Object(signal)) = signals.pop() {
                obj.extend(signal);
            }
        }
    }
    json_to_py(py, &value)
}

/// ride(path, road, speed, spectral=True, duration=None, seed=1, *, dt=None, points=None,
/// exposure_h=None) -> dict
///
/// A vehicle posture (or an occupant-on-vehicle assembly) at `speed` (m/s) on `road` (the CLI's syntax:
/// `iso8608:C`, `bump:height=0.05,length=0.5`, `csv:PROFILE.csv`, ...), as `seatdyn ride --json`:
/// `road`, `speed_m_s`, `method`, `sensors` ({sensor: {dir: {rms, a_w (m/s²), weighting, vdv
/// (m/s^1.75, time domain)}}}), `seat`, .... `spectral=True` is the exact linear evaluation (random roads);
/// `spectral=False` steps the nonlinear model for `duration` s (default: 600 s of a random road) with the
/// road's `seed` and step `dt` (s, default 1e-3).
#[pyfunction]
#[pyo3(signature = (path, road, speed, spectral = true, duration = None, seed = 1, *, dt = None, points = None, exposure_h = None))]
#[allow(clippy::too_many_arguments)]
pub fn ride<'py>(
    py: Python<'py>,
    path: PathBuf,
    road: &str,
    speed: f64,
    spectral: bool,
    duration: Option<f64>,
    seed: u64,
    dt: Option<f64>,
    points: Option<usize>,
    exposure_h: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(h) = exposure_h {
        check_exposure_h(h).map_err(value_error)?;
    }
    if spectral && (duration.is_some() || dt.is_some()) {
        return Err(value_error(
            "the spectral method takes no duration or dt (they are the time domain's): pass spectral=False",
        ));
    }
    let speed = parse_speeds(&speed.to_string()).map_err(value_error)?[0];
    let road = RoadSpec::parse(road).map_err(value_error)?;
    let method = if spectral {
        RideMethod::Spectral {
            points: points.unwrap_or(DEFAULT_POINTS),
        }
    } else {
        RideMethod::Time {
            duration,
            seed,
            dt: dt.unwrap_or(1e-3),
        }
    };
    let sys = load_system(py, path)?;
    let result = detached(py, || {
        let vehicle = Vehicle::new(&sys)?;
        evaluate(&vehicle, &road, speed, method, exposure_h)
    })?
    .map_err(value_error)?;
    json_to_py(py, &seatdyn::output::ride::ride_json(&result))
}

/// validate(paths, dataset=None) -> (results, curves)
///
/// `seatdyn validate PATHS... [--dataset D...]`: the rows of results.json and of curves.json (without the
/// `plot` files, which only a report writes). The package's `seatdyn.validate` wraps this.
#[pyfunction]
#[pyo3(signature = (paths, dataset = None))]
pub fn validate<'py>(
    py: Python<'py>,
    paths: Vec<PathBuf>,
    dataset: Option<Vec<PathBuf>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let datasets = dataset.unwrap_or_default();
    let (run, warnings) = detached(py, || {
        let mut warnings = Vec::new();
        let run = load_datasets(&datasets)
            .map_err(|e| e.to_string())
            .and_then(|datasets| {
                validate_postures(&paths, &datasets, &mut |stage| {
                    if let Stage::Warning(w) = stage {
                        warnings.push(w.to_string());
                    }
                })
                .map_err(|e| e.to_string())
            });
        (run, warnings)
    })?;
    warn(py, &warnings)?;
    let run = run.map_err(LoadError::new_err)?;
    let results = seatdyn::output::report::results_json(&run.results);
    let curves = seatdyn::output::report::curves_json(&run.curves);
    Ok((json_to_py(py, &results)?, json_to_py(py, &curves)?))
}
