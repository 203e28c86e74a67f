//! Weighting + every ISO 2631-1 metric on a 1 kHz, 3-axis, 1-hour record held in memory (the computation
//! benches/peers/exposure_scipy.py does with scipy.signal.sosfilt and numpy).
//! Run: `cargo bench --bench exposure`; benches/peers/run_exposure_comparison.sh compares both.

use std::f64::consts::PI;

use seatdyn::exposure::{
    MetricsAccumulator, SignalMetrics, WeightedMeter, Weighting, WeightingFilter,
};

const FS_HZ: f64 = 1000.0;
const DURATION_S: f64 = 3600.0;

fn main() {
    divan::main();
}

/// The record: per axis a sum of sines plus deterministic pseudo-random noise (m/s²).
fn record() -> [Vec<f64>; 3] {
    record_of(DURATION_S)
}

/// The record over `duration_s` seconds.
fn record_of(duration_s: f64) -> [Vec<f64>; 3] {
    let n = (FS_HZ * duration_s) as usize;
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut noise = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    std::array::from_fn(|axis| {
        (0..n)
            .map(|i| {
                let t = i as f64 / FS_HZ;
                (2.0 * PI * (1.5 + axis as f64) * t).sin()
                    + 0.3 * (2.0 * PI * 9.0 * t).sin()
                    + noise()
            })
            .collect()
    })
}

/// Weights each axis (Wd, Wd, Wk) and accumulates a_w, MTVV (linear and exponential), VDV, peak, crest, MSDV,
/// with the library's block path (`WeightedMeter`, what `seatdyn exposure` runs on a record's columns).
fn evaluate(axes: &[Vec<f64>; 3]) -> [SignalMetrics; 3] {
    let weightings = [Weighting::Wd, Weighting::Wd, Weighting::Wk];
    let mut meters = weightings.map(|w| WeightedMeter::new(w, FS_HZ));
    for (meter, axis) in meters.iter_mut().zip(axes) {
        meter.push_slice(axis);
    }
    meters.map(|m| m.metrics())
}

/// The same, sample by sample through the streaming filter and accumulator (what the time-domain ride
/// does as it steps): the metrics are the same bit for bit.
fn evaluate_per_sample(axes: &[Vec<f64>; 3]) -> [SignalMetrics; 3] {
    let weightings = [Weighting::Wd, Weighting::Wd, Weighting::Wk];
    let mut filters = weightings.map(|w| WeightingFilter::new(w, FS_HZ));
    let mut metrics = weightings.map(|_| MetricsAccumulator::new(FS_HZ));
    for ((x, y), z) in axes[0].iter().zip(&axes[1]).zip(&axes[2]) {
        for (a, &v) in [*x, *y, *z].iter().enumerate() {
            metrics[a].push(filters[a].process(v));
        }
    }
    metrics.map(|m| m.metrics())
}

#[divan::bench(sample_count = 5)]
fn weighting_and_metrics_1h_3axes_1khz(bencher: divan::Bencher) {
    let axes = record();
    bencher.bench(|| evaluate(divan::black_box(&axes)));
}

#[divan::bench(sample_count = 5)]
fn per_sample_1h_3axes_1khz(bencher: divan::Bencher) {
    let axes = record();
    assert_eq!(
        evaluate_per_sample(&axes),
        evaluate(&axes),
        "blocks and samples agree"
    );
    bencher.bench(|| evaluate_per_sample(divan::black_box(&axes)));
}

/// One minute of the same record, many samples: short enough that its fastest sample is seldom
/// interrupted on a shared machine (the 1-hour bench is what the peer script compares).
#[divan::bench(sample_count = 100)]
fn weighting_and_metrics_1min_3axes_1khz(bencher: divan::Bencher) {
    let axes = record_of(60.0);
    bencher.bench(|| evaluate(divan::black_box(&axes)));
}
