//! One ride evaluation and grids of them: every (road, speed) cell of a sweep, evaluated in parallel
//! (rayon), optionally one shard K/N of the grid (cells i with i mod N = K − 1), so a cluster's array
//! jobs split a sweep and `seatdyn merge` joins it (docs/ride.md, docs/cluster.md).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::time::TimeOptions;
use super::{Axle, RideError, RideResult};
use crate::analysis::road::RoadSpec;
use crate::analysis::trajectory::Sample;
use crate::analysis::LinearModel;
use crate::mechanics::System;
use crate::validation::sensitivity::Shard;

/// Default evaluated duration of a time-domain ride on a random road, s (issue 11; any whole period
/// is exact for a linear vehicle, see [`super::time`]).
pub const DEFAULT_DURATION_S: f64 = 600.0;

/// How a ride is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum RideMethod {
    /// FRF × road PSD over `points` frequencies.
    Spectral {
        /// Integration points.
        points: usize,
    },
    /// The nonlinear model stepped in time.
    Time {
        /// Evaluated duration (s); None: [`DEFAULT_DURATION_S`] on a random road.
        duration: Option<f64>,
        /// Seed of the road.
        seed: u64,
        /// Step, s.
        dt: f64,
    },
}

/// The vehicle, prepared once for all cells.
pub struct Vehicle<'a> {
    /// The system.
    pub sys: &'a System,
    /// Its linearisation about equilibrium.
    pub lin: LinearModel,
    /// Its axles.
    pub axles: Vec<Axle>,
}

impl<'a> Vehicle<'a> {
    /// Linearises `sys` and finds its axles.
    pub fn new(sys: &'a System) -> Result<Vehicle<'a>, RideError> {
        let axles = super::axles(&sys.model)?;
        Ok(Vehicle {
            sys,
            lin: crate::analysis::linearise(sys),
            axles,
        })
    }
}

/// Evaluates one ride on `road` at `speed` m/s; `exposure_h` adds the daily assessment.
pub fn evaluate(
    vehicle: &Vehicle,
    road: &RoadSpec,
    speed: f64,
    method: RideMethod,
    exposure_h: Option<f64>,
) -> Result<RideResult, RideError> {
    evaluate_observed(vehicle, road, speed, method, exposure_h, &mut |_| {})
}

/// [`evaluate`], handing every time-domain sample to `observe` (never called by the spectral method).
pub fn evaluate_observed(
    vehicle: &Vehicle,
    road: &RoadSpec,
    speed: f64,
    method: RideMethod,
    exposure_h: Option<f64>,
    observe: &mut dyn FnMut(&Sample),
) -> Result<RideResult, RideError> {
    let mut lift_off = Vec::new();
    let mut road_periods = None;
    let road_loads;
    let (sensors, duration, seed, name) = match method {
        RideMethod::Spectral { points } => {
            let RoadSpec::Iso8608(psd) = road else {
                return Err(RideError::Options(
                    "--spectral needs a random road (iso8608:…): a deterministic profile has no spectrum; drop --spectral to step it in time".into(),
                ));
            };
            let r = super::spectral::ride(
                &vehicle.sys.model,
                &vehicle.lin,
                &vehicle.axles,
                psd,
                speed,
                points,
            )?;
            road_loads = r.1;
            (r.0, None, None, "spectral")
        }
        RideMethod::Time { duration, seed, dt } => {
            let opts = TimeOptions { duration, seed, dt };
            let r = super::time::ride(
                vehicle.sys,
                &vehicle.lin,
                &vehicle.axles,
                road,
                speed,
                &opts,
                observe,
            )?;
            let seed = matches!(road, RoadSpec::Iso8608(_)).then_some(seed);
            lift_off = r.lift_off;
            road_loads = r.road_loads;
            road_periods = r.road_periods;
            (r.sensors, Some(r.duration_s), seed, "time")
        }
    };
    let daily = exposure_h.map_or(vec![], |h| super::daily(&sensors, h, duration));
    Ok(RideResult {
        road: road.clone(),
        seed,
        speed_m_s: speed,
        method: name,
        duration_s: duration,
        road_periods,
        comfort: super::comfort(&sensors),
        seat: super::seat(&sensors),
        sensors,
        daily,
        lift_off,
        road_loads,
    })
}

/// The slowest speed a ride takes, m/s: slower, the road's band falls below the weightings' and a random
/// road's longest wavelength takes longer than any ride to pass.
pub const MIN_SPEED: f64 = 0.1;
/// The fastest, m/s (the speed of sound): faster is a unit error (km/h for m/s is still below it).
pub const MAX_SPEED: f64 = 340.0;
/// The most speeds of one sweep.
pub const MAX_SPEEDS: usize = 100_000;

/// Refuses a speed outside [`MIN_SPEED`]–[`MAX_SPEED`] m/s.
pub fn check_speed(v: f64) -> Result<(), String> {
    if (MIN_SPEED..=MAX_SPEED).contains(&v) {
        Ok(())
    } else {
        let v = if (1e-4..1e7).contains(&v.abs()) {
            format!("{v}")
        } else {
            format!("{v:e}")
        };
        Err(format!(
            "speed {v} m/s: a ride is from {MIN_SPEED} to {MAX_SPEED} m/s\n  hint: speeds are in m/s (72 km/h is 20 m/s)"
        ))
    }
}

/// Speeds from `V` or `FROM:TO:STEP` (m/s, TO included when the steps reach it) or a comma list, each
/// within [`check_speed`]'s range; the count is checked before any list is made.
pub fn parse_speeds(text: &str) -> Result<Vec<f64>, String> {
    let bad =
        || format!("--speed `{text}`: write V, V1,V2,… or FROM:TO:STEP in m/s, e.g. 20 or 10:40:5");
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
    };
    let too_many = |n: f64| {
        let n = if n < 1e12 { format!("{n:.0}") } else { format!("{n:.1e}") };
        format!("--speed `{text}`: {n} speeds; at most {MAX_SPEEDS}\n  hint: a coarser step, or split the sweep with --shard")
    };
    let parts: Vec<&str> = text.split(':').collect();
    let speeds: Vec<f64> = match parts.as_slice() {
        [from, to, step] => {
            let (a, b, h) = (
                num(from).ok_or_else(bad)?,
                num(to).ok_or_else(bad)?,
                num(step).ok_or_else(bad)?,
            );
            if b < a {
                return Err(bad());
            }
            let n = ((b - a) / h + 1e-9).floor();
            if !(n < MAX_SPEEDS as f64) {
                return Err(too_many(n + 1.0));
            }
            (0..=n as usize).map(|i| a + h * i as f64).collect()
        }
        [list] => {
            let n = list.split(',').count();
            if n > MAX_SPEEDS {
                return Err(too_many(n as f64));
            }
            list.split(',')
                .map(|s| num(s).ok_or_else(bad))
                .collect::<Result<_, _>>()?
        }
        _ => return Err(bad()),
    };
    if let Some(e) = speeds.iter().find_map(|&v| check_speed(v).err()) {
        return Err(format!("--speed `{text}`: {e}"));
    }
    Ok(speeds)
}

/// The cells of a sweep, road-major: (road index, speed index).
pub fn cells(roads: usize, speeds: usize) -> Vec<(usize, usize)> {
    (0..roads)
        .flat_map(|r| (0..speeds).map(move |s| (r, s)))
        .collect()
}

/// Evaluates the cells of `shard` (all with [`Shard::ALL`]) of the grid roads × speeds in parallel;
/// results in cell order with their cell index.
pub fn sweep(
    vehicle: &Vehicle,
    roads: &[RoadSpec],
    speeds: &[f64],
    method: RideMethod,
    exposure_h: Option<f64>,
    shard: Shard,
) -> Result<Vec<(usize, RideResult)>, RideError> {
    let grid = cells(roads.len(), speeds.len());
    let chosen: Vec<usize> = shard.indices(grid.len()).collect();
    chosen
        .par_iter()
        .map(|&i| {
            let (r, s) = grid[i];
            evaluate(vehicle, &roads[r], speeds[s], method, exposure_h).map(|x| (i, x))
        })
        .collect()
}
