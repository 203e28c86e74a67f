//! One weighted channel evaluated in blocks: a weighting filter and the metrics of its output, fed a
//! block of samples at a time through one reused buffer, so that the filter and the accumulator each run
//! a tight loop with their state in registers ([`WeightingFilter::process_block`],
//! [`MetricsAccumulator::push_block`]). The metrics are those of feeding the samples one by one, bit for
//! bit.

use super::filter::WeightingFilter;
use super::metrics::{MetricsAccumulator, SignalMetrics};
use super::weighting::Weighting;

/// Samples per block: the input and the weighted block (16 KiB each) stay in the L1 cache.
pub const BLOCK: usize = 2048;

/// A weighting filter and the ISO 2631-1 metrics of what it outputs.
#[derive(Debug, Clone)]
pub struct WeightedMeter {
    filter: WeightingFilter,
    metrics: MetricsAccumulator,
    weighted: Vec<f64>,
}

impl WeightedMeter {
    /// A meter with `weighting` for samples at `fs_hz` (Hz), at rest.
    pub fn new(weighting: Weighting, fs_hz: f64) -> Self {
        WeightedMeter {
            filter: WeightingFilter::new(weighting, fs_hz),
            metrics: MetricsAccumulator::new(fs_hz),
            weighted: vec![0.0; BLOCK],
        }
    }

    /// Weighs the next `samples` (m/s², any number) and accumulates their metrics.
    pub fn push_slice(&mut self, samples: &[f64]) {
        for chunk in samples.chunks(BLOCK) {
            let out = &mut self.weighted[..chunk.len()];
            self.filter.process_block(chunk, out);
            self.metrics.push_block(out);
        }
    }

    /// Weighs the next `samples` without counting them in the metrics: the filter settles on what comes
    /// before an evaluation window (a ride's run-in).
    pub fn settle_slice(&mut self, samples: &[f64]) {
        for chunk in samples.chunks(BLOCK) {
            self.filter
                .process_block(chunk, &mut self.weighted[..chunk.len()]);
        }
    }

    /// The metrics of everything pushed so far.
    pub fn metrics(&self) -> SignalMetrics {
        self.metrics.metrics()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The meter's metrics are those of the filter and the accumulator fed sample by sample.
    #[test]
    fn a_meter_measures_what_samples_one_by_one_give() {
        let fs = 1000.0;
        let x: Vec<f64> = (0..(2 * BLOCK + 77))
            .map(|i| (i as f64 * 0.05).sin() + ((i * 31) % 17) as f64 / 17.0)
            .collect();
        let mut filter = WeightingFilter::new(Weighting::Wk, fs);
        let mut metrics = MetricsAccumulator::new(fs);
        x.iter().for_each(|&v| metrics.push(filter.process(v)));
        let mut meter = WeightedMeter::new(Weighting::Wk, fs);
        meter.push_slice(&x[..100]);
        meter.push_slice(&x[100..]);
        assert_eq!(meter.metrics(), metrics.metrics());
        // Settled on a run-in, the metrics are those of the samples after it, filtered from the start.
        let (mut filter, mut metrics) = (
            WeightingFilter::new(Weighting::Wk, fs),
            MetricsAccumulator::new(fs),
        );
        x[..300].iter().for_each(|&v| {
            filter.process(v);
        });
        x[300..]
            .iter()
            .for_each(|&v| metrics.push(filter.process(v)));
        let mut meter = WeightedMeter::new(Weighting::Wk, fs);
        meter.settle_slice(&x[..300]);
        meter.push_slice(&x[300..]);
        assert_eq!(meter.metrics(), metrics.metrics());
    }
}
