//! One ride evaluation and grids of them: every (road, speed) cell of a sweep, evaluated in parallel
//! (rayon), optionally one shard K/N of the grid (cells i with i mod N = K − 1), so a cluster's array
//! jobs split a sweep and `seatdyn merge` joins it (docs/ride.md, docs/cluster.md).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::time::TimeOptions;
use super::{Axle, RideError, RideResult};
use crate::analysis::time::trajectory::Sample;
use crate::analysis::{FrfError, FrfPlan, LinearModel, Method};
use crate::batch::Shard;
use crate::mechanics::System;
use crate::ride::road::RoadSpec;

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
        /// Evaluated duration (s); None: [`super::time::DEFAULT_DURATION_S`] on a random road.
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
    /// Its FRF's frequency-independent parts (the eigen-decomposition), made once for every speed; the
    /// error, if it has none, is the spectral ride's to report.
    pub frf: Result<FrfPlan, FrfError>,
}

impl<'a> Vehicle<'a> {
    /// Linearises `sys` and finds its axles.
    pub fn new(sys: &'a System) -> Result<Vehicle<'a>, RideError> {
        let axles = super::axles(&sys.model)?;
        let lin = crate::analysis::linearise(sys);
        Ok(Vehicle {
            sys,
            frf: FrfPlan::new(&lin, Method::Auto),
            lin,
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
                vehicle.frf.as_ref().map_err(|e| e.clone())?,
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
