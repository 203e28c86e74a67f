//! The time-domain ride: the nonlinear model stepped under the road at every axle, each sensor's
//! acceleration weighted by the ISO 2631-1 digital filters and evaluated in one pass.
//!
//! A random road is the periodic sum of harmonics of [`crate::ride::road::random`], built with the
//! period L = v·T, so the evaluated window of T seconds is exactly one period: for a linear vehicle its
//! mean square equals the spectral sum with no statistical error. The road fades in over
//! [`FADE_IN_S`] (a vehicle at rest at equilibrium cannot meet a road already moving) and the run
//! settles for ten of its slowest modes' time constants before the window opens. A deterministic
//! profile starts flat under every wheel (its feature `at` m ahead) and the whole run is evaluated.

use std::f64::consts::PI;

use super::{Axle, RideError, RoadLoad, SensorResult};
use crate::analysis::time::integrator::{simulate_observed, SimulationOptions};
use crate::analysis::time::trajectory::Sample;
use crate::analysis::LinearModel;
use crate::exposure::WeightedMeter;
use crate::mechanics::System;
use crate::model::Direction;
use crate::ride::road::{RandomRoad, Road, RoadSpec};

/// Default evaluated duration of a time-domain ride on a random road, s (issue 11; any whole period
/// is exact for a linear vehicle, see this module).
pub const DEFAULT_DURATION_S: f64 = 600.0;

/// Seconds over which a random road fades in (half cosine).
pub const FADE_IN_S: f64 = 5.0;
/// Settling time after the fade-in (or after the last axle leaves a profile), in time constants of
/// the slowest mode (e^−10 of its transient left).
pub const SETTLE_TIME_CONSTANTS: f64 = 10.0;
/// The longest settling time allowed, s.
pub const MAX_SETTLE_S: f64 = 60.0;

/// How to step a ride.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeOptions {
    /// Evaluated duration, s (a random road: one period of it; a profile: None runs until the last
    /// axle has passed it and the vehicle has settled).
    pub duration: Option<f64>,
    /// The seed of a random road's phases.
    pub seed: u64,
    /// Time step and sampling interval of the evaluation, s (ISO 2631-1 needs 1/dt ≥ 160 Hz).
    pub dt: f64,
}

impl Default for TimeOptions {
    fn default() -> Self {
        TimeOptions {
            duration: None,
            seed: 1,
            dt: 1e-3,
        }
    }
}

/// The settling time (s) of the linear model: ten time constants of its slowest decaying mode.
pub fn settle_time(lin: &LinearModel) -> f64 {
    let slowest = crate::analysis::linear::modes::modes(lin)
        .map(|m| {
            m.iter()
                .map(|m| -m.eigenvalue.re)
                .filter(|r| *r > 0.0)
                .fold(f64::INFINITY, f64::min)
        })
        .unwrap_or(1.0);
    (SETTLE_TIME_CONSTANTS / slowest).clamp(1.0, MAX_SETTLE_S)
}

/// A half-cosine fade from 0 to 1 over `t_fade` s, with its first two derivatives.
fn fade(t: f64, t_fade: f64) -> [f64; 3] {
    if t >= t_fade {
        return [1.0, 0.0, 0.0];
    }
    let k = PI / t_fade;
    let (s, c) = (k * t.max(0.0)).sin_cos();
    [0.5 * (1.0 - c), 0.5 * k * s, 0.5 * k * k * c]
}

/// The most nodes of a random road's table (2²⁰, 24 MB): a longer road is ridden as a whole number of
/// periods of one shorter road, so memory is bounded however long the ride (issue 19).
pub const ROAD_MAX_NODES: f64 = (1u64 << 20) as f64;

/// Into how many equal periods a random road of `length` m whose band reaches `hi` cycle/m is cut so that
/// each period's table has at most [`ROAD_MAX_NODES`] nodes. The evaluated window stays the whole length,
/// a whole number of periods: a linear vehicle's mean square is still exactly the spectral sum, over the
/// period's harmonics (Δn = periods/length instead of 1/length, far finer than the band's low end).
pub fn road_periods(length: f64, hi: f64) -> f64 {
    let nodes = length * hi * crate::excitation::random::NODES_PER_PERIOD;
    (nodes / ROAD_MAX_NODES).ceil().max(1.0)
}

/// The road and its timing, ready to drive the axles.
pub struct Drive {
    /// The sampled road.
    pub road: Road,
    /// Fade-in time (0 for a profile), s.
    pub fade_s: f64,
    /// When the evaluation window opens, s.
    pub window_start: f64,
    /// The evaluated duration, s.
    pub window: f64,
    /// How many periods of the random road the window holds (1 for a profile).
    pub periods: f64,
}

impl Drive {
    /// The drive of `spec` at `speed` for a vehicle whose axles lag by up to `max_lag` m and which
    /// settles in `settle` s.
    pub fn new(
        spec: &RoadSpec,
        speed: f64,
        opts: &TimeOptions,
        max_lag: f64,
        settle: f64,
    ) -> Result<Drive, RideError> {
        if let Some(d) = opts.duration.filter(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(RideError::Options(format!(
                "--duration {d}: a positive number of seconds"
            )));
        }
        match spec {
            RoadSpec::Iso8608(psd) => {
                let duration = opts.duration.unwrap_or(DEFAULT_DURATION_S);
                // A period shorter than the longest wavelength would drop the band's low end.
                let longest = 1.0 / psd.band.0;
                let periods = road_periods(speed * duration, psd.band.1);
                let road = RandomRoad::new(*psd, opts.seed, speed * duration / periods)
                    .filter(|r| r.length() >= longest)
                    .ok_or_else(|| {
                        RideError::Options(format!(
                            "--duration {duration}: {duration} s at {speed} m/s is {:.1} m of road, shorter than its longest wavelength {longest:.1} m\n  hint: ride at least {:.1} s (the default 600 s resolves the spectrum in steps of 1/600 Hz)",
                            speed * duration,
                            longest / speed
                        ))
                    })?;
                let window = road.length() * periods / speed;
                Ok(Drive {
                    road: Road::Random(road),
                    fade_s: FADE_IN_S,
                    window_start: FADE_IN_S + settle,
                    window,
                    periods,
                })
            }
            RoadSpec::Profile(p) => {
                let window = opts
                    .duration
                    .unwrap_or((p.end() + max_lag) / speed + settle);
                Ok(Drive {
                    road: Road::Profile(p.clone()),
                    fade_s: 0.0,
                    window_start: 0.0,
                    window,
                    periods: 1.0,
                })
            }
        }
    }

    /// (u, u̇, ü) of an axle `lag` m behind the front one at time t and `speed`.
    pub fn input(&self, t: f64, lag: f64, speed: f64) -> [f64; 3] {
        let [z, z1, z2] = self.road.at(speed * t - lag);
        let [r, r1, r2] = if self.fade_s > 0.0 {
            fade(t, self.fade_s)
        } else {
            [1.0, 0.0, 0.0]
        };
        [
            r * z,
            r * speed * z1 + r1 * z,
            r * speed * speed * z2 + 2.0 * r1 * speed * z1 + r2 * z,
        ]
    }
}

/// What a time-domain ride gives.
#[derive(Debug, Clone)]
pub struct TimeRide {
    /// Every responding sensor direction.
    pub sensors: Vec<SensorResult>,
    /// The evaluated duration, s.
    pub duration_s: f64,
    /// Each unilateral coupling (a tyre) with the fraction of the evaluated time it was lifted off (its
    /// normal force zero): where it is not 0 the vehicle is nonlinear and the spectral result does not hold.
    pub lift_off: Vec<(String, f64)>,
    /// The dynamic load under every wheel.
    pub road_loads: Vec<RoadLoad>,
    /// A random road ridden as several periods of one road: (periods, length of one, m).
    pub road_periods: Option<(usize, f64)>,
}

/// Steps `sys` over the road and evaluates every responding sensor direction, handing every sample of
/// the run (fade-in and settling included) to `observe` (a recording keeps some of them).
pub fn ride(
    sys: &System,
    lin: &LinearModel,
    axles: &[Axle],
    spec: &RoadSpec,
    speed: f64,
    opts: &TimeOptions,
    observe: &mut dyn FnMut(&Sample),
) -> Result<TimeRide, RideError> {
    check_options(spec, speed, opts.dt)?;
    let fs = 1.0 / opts.dt;
    let drive = drive(spec, speed, opts, axles, lin)?;
    let n_inputs = sys.model.inputs.len();
    let input = |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| {
        for a in axles {
            let [d, v, acc] = drive.input(t, a.lag_m, speed);
            (u[a.input], ud[a.input], udd[a.input]) = (d, v, acc);
        }
        debug_assert_eq!(u.len(), n_inputs);
    };
    let channels = super::responding(lin, sys.model.sensors.len());
    let mut meters = Meters::new(&channels, fs);
    let total = drive.window_start + drive.window;
    let steps = (total / opts.dt).round() as usize;
    let first = steps - (drive.window / opts.dt).round() as usize;
    let sim = SimulationOptions {
        duration: steps as f64 * opts.dt,
        dt: opts.dt,
        ..Default::default()
    };
    let contacts: Vec<usize> = (0..sys.model.couplings.len())
        .filter(|&c| sys.model.couplings[c].unilateral)
        .collect();
    let mut lifted = vec![0usize; contacts.len()];
    let supports = super::road_supports(&sys.model, axles);
    let mut load_sq = vec![0.0; supports.len()];
    let mut k = 0usize;
    let mut count = 0usize;
    simulate_observed(sys, &input, &sim, &mut |_| {}, &mut |sample| {
        let evaluated = k > first || (first == 0 && k == 0);
        meters.push(&channels, sample, evaluated);
        if evaluated {
            for (n, &c) in lifted.iter_mut().zip(&contacts) {
                *n += usize::from(sample.coupling_forces[c][0] == 0.0);
            }
            for (sq, &p) in load_sq.iter_mut().zip(&supports) {
                *sq += (sample.support_forces[p][1] - lin.static_forces[p][1]).powi(2);
            }
        }
        count += usize::from(evaluated);
        k += 1;
        observe(sample);
        Ok(())
    })?;
    meters.flush();
    let sensors = sensor_results(sys, &meters.meters, &channels, count);
    let lift_off = contacts
        .iter()
        .zip(&lifted)
        .map(|(&c, &n)| {
            (
                sys.model.couplings[c].name.clone(),
                n as f64 / count.max(1) as f64,
            )
        })
        .collect();
    let road_loads = supports
        .iter()
        .zip(&load_sq)
        .map(|(&p, sq)| {
            let rms = (sq / count.max(1) as f64).sqrt();
            RoadLoad::new(&sys.model.supports[p].name, lin.static_forces[p][1], rms)
        })
        .collect();
    Ok(TimeRide {
        sensors,
        duration_s: count as f64 * opts.dt,
        lift_off,
        road_loads,
        road_periods: (drive.periods > 1.0)
            .then(|| (drive.periods as usize, drive.window * speed / drive.periods)),
    })
}

/// Samples gathered per channel before they pass the weighting filters and the metrics as one block
/// ([`WeightedMeter`]: the same results to the bit as sample by sample, where one sample at a time was an
/// eighth of a ride's step).
const BLOCK: usize = 256;

/// Every evaluated channel's weighted meter and sum of squares, and the block being gathered.
struct Meters {
    meters: Vec<(WeightedMeter, f64)>,
    /// Each channel's unweighted samples of the block.
    raw: Vec<Vec<f64>>,
    /// Where in the block the evaluated samples start (they are a suffix of the run), if they have.
    evaluated_from: Option<usize>,
}

impl Meters {
    fn new(channels: &[(usize, Direction)], fs: f64) -> Self {
        Meters {
            meters: channels
                .iter()
                .map(|&(_, d)| (WeightedMeter::new(super::weighting_of(d), fs), 0.0))
                .collect(),
            raw: vec![Vec::with_capacity(BLOCK); channels.len()],
            evaluated_from: None,
        }
    }

    /// Gathers a sample's accelerations; `evaluated` once the evaluation window has opened.
    fn push(&mut self, channels: &[(usize, Direction)], sample: &Sample, evaluated: bool) {
        let len = self.raw.first().map_or(0, Vec::len);
        if evaluated && self.evaluated_from.is_none() {
            self.evaluated_from = Some(len);
        }
        for (raw, &(s, d)) in self.raw.iter_mut().zip(channels) {
            raw.push(sample.sensor_accelerations[s][d.index()]);
        }
        if len + 1 == BLOCK {
            self.flush();
        }
    }

    /// Weighs the gathered block: the run-in settles the filters, the evaluated part is measured.
    fn flush(&mut self) {
        for ((meter, sq), raw) in self.meters.iter_mut().zip(&mut self.raw) {
            let (run_in, evaluated) = raw.split_at(self.evaluated_from.unwrap_or(raw.len()));
            meter.settle_slice(run_in);
            meter.push_slice(evaluated);
            for a in evaluated {
                *sq += a * a;
            }
            raw.clear();
        }
        self.evaluated_from = self.evaluated_from.map(|_| 0);
    }
}

/// Each evaluated sensor direction's r.m.s., a_w, VDV, MTVV and crest factor over the `count` samples.
fn sensor_results(
    sys: &System,
    meters: &[(WeightedMeter, f64)],
    channels: &[(usize, Direction)],
    count: usize,
) -> Vec<SensorResult> {
    meters
        .iter()
        .zip(channels)
        .map(|((meter, sq), &(s, d))| {
            let m = meter.metrics();
            SensorResult {
                sensor: sys.model.sensors[s].name.clone(),
                direction: d,
                weighting: super::weighting_of(d),
                rms: (sq / count.max(1) as f64).sqrt(),
                a_w: m.a_w,
                time: Some(super::TimeMetrics {
                    vdv: m.vdv,
                    mtvv: m.mtvv,
                    crest_factor: m.crest_factor,
                }),
            }
        })
        .collect()
}

/// Refuses a speed outside the ride's range, a time step the weightings cannot be evaluated at, and a
/// road the step cannot resolve ([`check_sampling`]).
fn check_options(spec: &RoadSpec, speed: f64, dt: f64) -> Result<(), RideError> {
    super::speed::check_speed(speed).map_err(|e| RideError::Options(e.0))?;
    if !(crate::exposure::evaluate::MIN_SAMPLING_RATE_HZ..=1e5).contains(&(1.0 / dt)) {
        return Err(RideError::Options(format!(
            "--dt {dt}: the ISO 2631-1 weightings need 1/dt from 160 Hz to 100 kHz"
        )));
    }
    check_sampling(spec, speed, dt)
}

/// The road and its timing for these axles, refused when the evaluated window is shorter than a step.
fn drive(
    spec: &RoadSpec,
    speed: f64,
    opts: &TimeOptions,
    axles: &[Axle],
    lin: &LinearModel,
) -> Result<Drive, RideError> {
    let max_lag = axles.iter().map(|a| a.lag_m).fold(0.0, f64::max);
    let drive = Drive::new(spec, speed, opts, max_lag, settle_time(lin))?;
    if drive.window < opts.dt {
        return Err(RideError::Options(format!(
            "--duration {}: shorter than one time step ({} s): nothing would be evaluated\n  hint: ride at least a few seconds (ISO 2631-1's running r.m.s. alone takes 1 s)",
            drive.window, opts.dt
        )));
    }
    Ok(drive)
}

/// Refuses a road the time step cannot resolve: a random road whose band reaches above the Nyquist
/// frequency 1/(2 dt) at `speed` (it would alias), or a bump, step or pothole that passes under a wheel
/// in less than two steps (the steps would fall beside it).
fn check_sampling(spec: &RoadSpec, speed: f64, dt: f64) -> Result<(), RideError> {
    let nyquist = 0.5 / dt;
    let (what, top_hz) = match spec {
        RoadSpec::Iso8608(psd) => (
            format!(
                "the road's band reaches {} cycle/m, {} Hz at {speed} m/s",
                psd.band.1,
                psd.band.1 * speed
            ),
            psd.band.1 * speed,
        ),
        RoadSpec::Profile(p) => match p.feature_length() {
            Some(l) => (
                format!(
                    "the {} of {l} m passes under a wheel in {} s at {speed} m/s",
                    spec.label(),
                    l / speed
                ),
                speed / l,
            ),
            None => return Ok(()),
        },
    };
    if top_hz > nyquist {
        return Err(RideError::Options(format!(
            "--dt {dt}: {what}, beyond the Nyquist frequency {nyquist} Hz of the time step: the steps would not see it\n  hint: use --dt {:e} or smaller",
            0.5 / top_hz
        )));
    }
    Ok(())
}
