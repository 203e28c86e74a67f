//! The spectral ride: exact r.m.s. of the linear model on a random road (module docs of [`super`]).

use std::f64::consts::PI;

use nalgebra::Complex;

use super::{Axle, RideError, RoadLoad, SensorResult};
use crate::analysis::{FrfPlan, LinearModel, QuantityKind};
use crate::exposure::Weighting;
use crate::model::{Direction, Model};
use crate::ride::road::Iso8608;

/// Frequencies of the spectral integration by default (log-spaced over the road's band; odd for Simpson).
pub const DEFAULT_POINTS: usize = 2001;

/// The fewest integration frequencies accepted (Simpson on fewer is too coarse for a resonance).
pub const MIN_POINTS: usize = 101;
/// The most frequencies of the spectral integration (each is one solve of the model, and every point is
/// held): far beyond what converges (the default is exact to 1e-7).
pub const MAX_POINTS: usize = 100_000;

/// The frequencies (Hz) of the integration: `points` log-spaced from n_lo·v to n_hi·v (an odd count).
pub fn grid(road: &Iso8608, speed: f64, points: usize) -> Vec<f64> {
    let points = points.max(3) | 1;
    let (lo, hi) = (road.band.0 * speed, road.band.1 * speed);
    let r = (hi / lo).ln() / (points - 1) as f64;
    // The ends exactly at the band's edges (the integrand steps to zero beyond them).
    (0..points)
        .map(|i| match i {
            0 => lo,
            i if i == points - 1 => hi,
            i => lo * (r * i as f64).exp(),
        })
        .collect()
}

/// ∫ g(f) df over a log-spaced grid by composite Simpson in ln f (g(f)·f is smooth in ln f).
pub fn integrate_log(freqs: &[f64], g: &[f64]) -> f64 {
    let n = freqs.len();
    debug_assert!(n >= 3 && n % 2 == 1);
    let h = (freqs[n - 1] / freqs[0]).ln() / (n - 1) as f64;
    let y = |i: usize| g[i] * freqs[i];
    let mut sum = y(0) + y(n - 1);
    for i in 1..n - 1 {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * y(i);
    }
    sum * h / 3.0
}

/// The one-sided PSD of a sensor acceleration (per the response `h[axle][f]` to each axle's input
/// acceleration) under the road: G_a(f)·|Σᵢ Hᵢ e^{−j2πfτᵢ}|², G_a = (2πf)⁴ Gd(f/v)/v.
pub fn response_psd(
    freqs: &[f64],
    h: &[&[Complex<f64>]],
    delays: &[f64],
    road: &Iso8608,
    speed: f64,
) -> Vec<f64> {
    RoadSpectra::new(freqs, delays, road, speed).psd(h)
}

/// What every sensor's PSD shares, computed once per ride: the road's acceleration PSD G_a(f) and each
/// axle's delay factor e^{−j2πfτᵢ} at every frequency.
pub struct RoadSpectra {
    g_a: Vec<f64>,
    /// Axle-major: `phase[i][k]` of axle i at frequency k.
    phase: Vec<Vec<Complex<f64>>>,
}

impl RoadSpectra {
    /// The spectra on `freqs` for axles delayed by `delays` s.
    pub fn new(freqs: &[f64], delays: &[f64], road: &Iso8608, speed: f64) -> RoadSpectra {
        let g_a = freqs
            .iter()
            .map(|&f| (2.0 * PI * f).powi(4) * road.temporal(f, speed))
            .collect();
        let phase = delays
            .iter()
            .map(|&tau| {
                freqs
                    .iter()
                    .map(|&f| Complex::from_polar(1.0, -2.0 * PI * f * tau))
                    .collect()
            })
            .collect();
        RoadSpectra { g_a, phase }
    }

    /// G_a(f)·|Σᵢ Hᵢ(f) e^{−j2πfτᵢ}|² of a response `h[axle][f]`.
    pub fn psd(&self, h: &[&[Complex<f64>]]) -> Vec<f64> {
        (0..self.g_a.len())
            .map(|k| {
                let sum: Complex<f64> = h.iter().zip(&self.phase).map(|(hi, p)| hi[k] * p[k]).sum();
                self.g_a[k] * sum.norm_sqr()
            })
            .collect()
    }
}

/// |W(f)|² of each weighting met, computed once per grid.
struct WeightingTable<'a> {
    freqs: &'a [f64],
    table: Vec<(Weighting, Vec<f64>)>,
}

impl WeightingTable<'_> {
    fn squared(&mut self, w: Weighting) -> &[f64] {
        let i = match self.table.iter().position(|(x, _)| *x == w) {
            Some(i) => i,
            None => {
                let sections = w.analog_sections();
                let values = self
                    .freqs
                    .iter()
                    .map(|&f| {
                        let s = Complex::new(0.0, 2.0 * PI * f);
                        sections
                            .iter()
                            .map(|sec| sec.eval(s))
                            .product::<Complex<f64>>()
                            .norm_sqr()
                    })
                    .collect();
                self.table.push((w, values));
                self.table.len() - 1
            }
        };
        &self.table[i].1
    }
}

/// Every responding sensor direction's r.m.s. and a_w on `road` at `speed`, integrated over `points`
/// frequencies; `plan` is `lin`'s FRF plan ([`FrfPlan::new`], made once per vehicle).
pub fn ride(
    model: &Model,
    lin: &LinearModel,
    plan: &FrfPlan,
    axles: &[Axle],
    road: &Iso8608,
    speed: f64,
    points: usize,
) -> Result<(Vec<SensorResult>, Vec<RoadLoad>), RideError> {
    super::speed::check_speed(speed).map_err(|e| RideError::Options(e.0))?;
    if !(MIN_POINTS..=MAX_POINTS).contains(&points) {
        return Err(RideError::Options(format!(
            "--points {points}: at least {MIN_POINTS} and at most {MAX_POINTS} frequencies (the default {DEFAULT_POINTS} integrates to 1e-7)"
        )));
    }
    let freqs = grid(road, speed, points);
    let inputs: Vec<usize> = axles.iter().map(|a| a.input).collect();
    let delays: Vec<f64> = axles.iter().map(|a| a.delay(speed)).collect();
    let frf = plan.evaluate(model, lin, &freqs, &inputs)?;
    let spectra = RoadSpectra::new(&freqs, &delays, road, speed);
    let mut weights = WeightingTable {
        freqs: &freqs,
        table: Vec::new(),
    };
    let mut out = Vec::new();
    for (s, d) in super::responding(lin, model.sensors.len()) {
        let q = frf
            .quantities
            .iter()
            .position(|q| {
                q.kind
                    == QuantityKind::Transmissibility {
                        sensor: s,
                        direction: d,
                    }
            })
            .expect("every sensor direction is a quantity");
        let h: Vec<&[Complex<f64>]> = (0..axles.len()).map(|i| frf.get(i, q)).collect();
        let psd = spectra.psd(&h);
        let weighting = super::weighting_of(d);
        let weighted: Vec<f64> = weights
            .squared(weighting)
            .iter()
            .zip(&psd)
            .map(|(w2, p)| p * w2)
            .collect();
        out.push(SensorResult {
            sensor: model.sensors[s].name.clone(),
            direction: d,
            weighting,
            rms: integrate_log(&freqs, &psd).sqrt(),
            a_w: integrate_log(&freqs, &weighted).sqrt(),
            time: None,
        });
    }
    // The support force per unit input acceleration is the apparent mass: the same PSD with H = AM.
    let loads = super::road_supports(model, axles)
        .into_iter()
        .map(|p| {
            let q = frf
                .quantities
                .iter()
                .position(|q| {
                    q.kind
                        == QuantityKind::ApparentMass {
                            support: p,
                            direction: Direction::Z,
                        }
                })
                .expect("every support direction is a quantity");
            let h: Vec<&[Complex<f64>]> = (0..axles.len()).map(|i| frf.get(i, q)).collect();
            let rms = integrate_log(&freqs, &spectra.psd(&h)).sqrt();
            RoadLoad::new(&model.supports[p].name, lin.static_forces[p][1], rms)
        })
        .collect();
    Ok((out, loads))
}
