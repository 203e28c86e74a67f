//! What a ride reports: each sensor's r.m.s., weighted r.m.s. (and VDV in the time domain), the seat's
//! SEAT value, ISO 2631-1 comfort and daily exposure, and why a ride cannot be evaluated.

use super::axles::Axle;
use super::road::RoadSpec;
use crate::exposure::daily::DailyAssessment;
use crate::exposure::Weighting;
use crate::model::Direction;

/// ISO 2631-1 weighting of a sensor direction: Wk vertical, Wd horizontal, We rotational (pitch).
pub fn weighting_of(direction: Direction) -> Weighting {
    match direction {
        Direction::Z => Weighting::Wk,
        Direction::X => Weighting::Wd,
        Direction::Pitch => Weighting::We,
    }
}

/// ISO 2631-1 7.2.3 health multiplying factor: 1.4 for the horizontal axes, 1 vertical (seated).
pub fn health_factor(direction: Direction) -> f64 {
    match direction {
        Direction::X => 1.4,
        _ => 1.0,
    }
}

/// The evaluation of one sensor in one direction. Accelerations in m/s² (pitch: rad/s²).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SensorResult {
    /// Sensor name.
    pub sensor: String,
    /// Direction.
    pub direction: Direction,
    /// The ISO 2631-1 weighting of a_w.
    pub weighting: Weighting,
    /// Unweighted r.m.s.
    pub rms: f64,
    /// Weighted r.m.s. a_w.
    pub a_w: f64,
    /// What only a time history has (None in the spectral method).
    #[serde(flatten)]
    pub time: Option<TimeMetrics>,
}

/// The ISO 2631-1 metrics of a weighted time history beyond a_w.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TimeMetrics {
    /// VDV, m/s^1.75.
    pub vdv: f64,
    /// MTVV (1 s running r.m.s.), m/s².
    pub mtvv: f64,
    /// Crest factor: peak / a_w.
    pub crest_factor: f64,
}

/// The vertical force under one wheel: the road support's static load and the r.m.s. of its fluctuation
/// (the dynamic tyre load, road holding); their ratio is the dynamic load coefficient. N.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoadLoad {
    /// The road support.
    pub support: String,
    /// Static load (force the support exerts on the wheel, up), N.
    pub static_n: f64,
    /// r.m.s. of the load's fluctuation about it, N.
    pub rms_n: f64,
    /// rms_n / static_n: above about 1 the wheel must leave the road part of the time.
    pub dlc: f64,
}

impl RoadLoad {
    pub(crate) fn new(support: &str, static_n: f64, rms_n: f64) -> RoadLoad {
        RoadLoad {
            support: support.to_string(),
            static_n,
            rms_n,
            dlc: rms_n / static_n.abs(),
        }
    }
}

/// The supports the axles move (index in `model.supports`), in model order.
pub(crate) fn road_supports(model: &crate::model::Model, axles: &[Axle]) -> Vec<usize> {
    let channels: Vec<usize> = axles
        .iter()
        .map(|a| model.inputs[a.input].channel)
        .collect();
    (0..model.supports.len())
        .filter(|&p| channels.contains(&model.supports[p].channel))
        .collect()
}

/// The ISO 2631-1 comfort judgement at one sensor: the point vibration total value of its translational
/// directions with k = 1 (8.2.2), and the annex C reaction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comfort {
    /// Sensor name.
    pub sensor: String,
    /// a_v, m/s².
    pub a_v: f64,
    /// The annex C category.
    pub category: String,
}

/// The sensor on the seat pan that SEAT compares with [`FLOOR_SENSOR`] (an assembly's `sensors:`).
pub const SEAT_PAN_SENSOR: &str = "seat_pan";
/// The sensor on the floor under the occupant's feet.
pub const FLOOR_SENSOR: &str = "floor";

/// SEAT, the seat effective amplitude transmissibility: a_w(seat pan, Wk) / a_w(floor, Wk), vertical.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Seat {
    /// a_w of the seat pan's vertical acceleration, m/s².
    pub seat_pan_a_w: f64,
    /// a_w of the floor's, m/s².
    pub floor_a_w: f64,
    /// Their ratio (1 = the seat passes the floor's vibration unchanged).
    pub seat: f64,
}

/// SEAT from a ride's results when the model has a [`SEAT_PAN_SENSOR`] and a [`FLOOR_SENSOR`] moving
/// vertically.
pub fn seat(results: &[SensorResult]) -> Option<Seat> {
    let a_w = |name: &str| {
        results
            .iter()
            .find(|r| r.sensor == name && r.direction == Direction::Z)
            .map(|r| r.a_w)
    };
    let (pan, floor) = (a_w(SEAT_PAN_SENSOR)?, a_w(FLOOR_SENSOR)?);
    Some(Seat {
        seat_pan_a_w: pan,
        floor_a_w: floor,
        seat: crate::exposure::seat::seat_from_rms(pan, floor),
    })
}

/// A ride's evaluation.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RideResult {
    /// The road.
    pub road: RoadSpec,
    /// The seed of a random road in the time domain.
    pub seed: Option<u64>,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// `spectral` or `time`.
    pub method: &'static str,
    /// The evaluated duration (time domain), s: always the duration asked for (or, on a profile, until
    /// the vehicle has passed it and settled).
    pub duration_s: Option<f64>,
    /// A random road too long for one table is ridden as this many periods of one road (length m each).
    #[serde(skip)]
    pub road_periods: Option<(usize, f64)>,
    /// One entry per sensor and responding direction, in the model's order.
    pub sensors: Vec<SensorResult>,
    /// One entry per sensor with a translational response.
    pub comfort: Vec<Comfort>,
    /// Per sensor, the daily assessment for the `--exposure-h` period (health factors k_x = 1.4, k_z = 1;
    /// in the spectral method the VDV is the estimate eVDV = 1.4 a_w T^¼).
    pub daily: Vec<(String, DailyAssessment)>,
    /// Time domain: each unilateral coupling (tyre) and the fraction of the time it was off the road.
    pub lift_off: Vec<(String, f64)>,
    /// The dynamic load under every wheel.
    pub road_loads: Vec<RoadLoad>,
    /// SEAT, when the model has a seat pan and a floor sensor (an assembly).
    pub seat: Option<Seat>,
}

/// The comfort of every sensor from its results.
pub fn comfort(results: &[SensorResult]) -> Vec<Comfort> {
    let mut out: Vec<Comfort> = Vec::new();
    for r in results.iter().filter(|r| r.direction != Direction::Pitch) {
        match out.last_mut() {
            Some(c) if c.sensor == r.sensor => c.a_v = c.a_v.hypot(r.a_w),
            _ => out.push(Comfort {
                sensor: r.sensor.clone(),
                a_v: r.a_w,
                category: String::new(),
            }),
        }
    }
    for c in &mut out {
        c.category = crate::exposure::comfort::comfort_label(c.a_v);
    }
    out
}

/// The daily assessment of every sensor for `exposure_h` hours; `measured_s` the evaluated duration
/// (None: spectral, the VDV estimated as eVDV).
pub fn daily(
    results: &[SensorResult],
    exposure_h: f64,
    measured_s: Option<f64>,
) -> Vec<(String, DailyAssessment)> {
    let mut names: Vec<&str> = results.iter().map(|r| r.sensor.as_str()).collect();
    names.dedup();
    names
        .into_iter()
        .map(|name| {
            let rows = results
                .iter()
                .filter(|r| r.sensor == name && r.direction != Direction::Pitch);
            let (mut a_w, mut vdv) = (0.0f64, 0.0f64);
            for r in rows {
                let k = health_factor(r.direction);
                a_w = a_w.max(k * r.a_w);
                let v = r
                    .time
                    .map_or(crate::exposure::metrics::EVDV_FACTOR * r.a_w, |t| t.vdv);
                vdv = vdv.max(k * v);
            }
            // eVDV = 1.4 a_w T^¼ per second of exposure, extrapolated by the fourth-power law.
            let assessment =
                DailyAssessment::new(a_w, vdv, measured_s.unwrap_or(1.0), &[exposure_h]);
            (name.to_string(), assessment)
        })
        .collect()
}

/// Which directions of each sensor respond (a nonzero row of the linear sensor matrix), in model order.
pub(crate) fn responding(
    lin: &crate::analysis::LinearModel,
    sensors: usize,
) -> Vec<(usize, Direction)> {
    let scale = lin.sensors.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut out = Vec::new();
    for s in 0..sensors {
        for d in [Direction::X, Direction::Z, Direction::Pitch] {
            let row = lin.sensors.row(3 * s + d.index());
            if row.iter().any(|x| x.abs() > 1e-9 * scale) {
                out.push((s, d));
            }
        }
    }
    out
}
