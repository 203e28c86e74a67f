//! Band-limited Gaussian random excitation: a random-phase multisine, tabulated exactly (inverse FFT) at
//! fine nodes and interpolated by quintic Hermite polynomials through (d, v, a) between them.
//!
//! a(t) = Σₖ Aₖ sin(ωₖt + φₖ) over every frequency kΔf in [A, B], Δf = 1/P (P the period), with equal
//! amplitudes Aₖ = rms·√(2/N) (so the rms over a period is exact and the spectrum is flat) and phases φₖ
//! uniform in [0, 2π) from a xoshiro256** generator seeded by splitmix64(seed). With N in the thousands
//! the sum is Gaussian to within the central limit theorem; v and d are the exact integrals
//! −Aₖ/ωₖ cos and −Aₖ/ωₖ² sin (zero mean: no drift).

use std::f64::consts::PI;

/// Nodes per period of the top frequency (at least; the node count is a power of two).
pub(crate) const NODES_PER_PERIOD: f64 = 10.0;
/// Most nodes a table may have (2²¹ nodes × 24 bytes ≈ 50 MB); longer periods are shortened.
pub(crate) const MAX_NODES: usize = 1 << 21;
/// Period of an endless random excitation, s.
pub const DEFAULT_PERIOD: f64 = 600.0;

/// splitmix64: seeds the generator.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// xoshiro256** (Blackman & Vigna), a small, fast, well-tested generator.
pub(crate) struct Xoshiro256 {
    s: [u64; 4],
}

impl Xoshiro256 {
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        Xoshiro256 {
            s: [
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
            ],
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Unscaled inverse DFT x_j = Σₖ X_k e^{+2πi jk/n} of size n (a power of two), twiddles computed once.
struct InverseFft {
    tw_re: Vec<f64>,
    tw_im: Vec<f64>,
}

impl InverseFft {
    fn new(n: usize) -> Self {
        debug_assert!(n.is_power_of_two());
        // e^{+2πi m/n}, m < n/2, each computed directly (no accumulated rounding).
        let (tw_re, tw_im) = (0..n / 2)
            .map(|m| {
                let (s, c) = (2.0 * PI * m as f64 / n as f64).sin_cos();
                (c, s)
            })
            .unzip();
        InverseFft { tw_re, tw_im }
    }

    fn run(&self, re: &mut [f64], im: &mut [f64]) {
        let n = re.len();
        debug_assert!(im.len() == n && self.tw_re.len() == n / 2);
        let bits = n.trailing_zeros();
        for i in 0..n {
            let j = i.reverse_bits() >> (usize::BITS - bits);
            if j > i {
                re.swap(i, j);
                im.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= n {
            let half = len / 2;
            let stride = n / len;
            for start in (0..n).step_by(len) {
                for k in 0..half {
                    let (wr, wi) = (self.tw_re[k * stride], self.tw_im[k * stride]);
                    let (a, b) = (start + k, start + k + half);
                    let xr = re[b] * wr - im[b] * wi;
                    let xi = re[b] * wi + im[b] * wr;
                    re[b] = re[a] - xr;
                    im[b] = im[a] - xi;
                    re[a] += xr;
                    im[a] += xi;
                }
            }
            len *= 2;
        }
    }
}

/// The harmonics kΔf in [lo, hi] (k ≥ 1) as (first k, last k); None when none falls in the band.
fn component_range(lo: f64, hi: f64, df: f64) -> Option<(usize, usize)> {
    let k_lo = ((lo / df) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let k_hi = ((hi / df) * (1.0 + 1e-12)).floor() as usize;
    (k_hi >= k_lo).then_some((k_lo, k_hi))
}

/// A periodic random signal tabulated at nodes jh, j = 0..n (period P = n h).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RandomTable {
    pub h: f64,
    pub period: f64,
    /// D, D' and D'' at each node, in three arrays: they are the transforms' own buffers, so building
    /// the table never holds a second copy of it (a long road's table is the largest thing a ride keeps).
    d: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// Number of sine components.
    pub components: usize,
    /// The band's upper edge (Hz).
    pub hi: f64,
}

impl RandomTable {
    /// The multisine over [lo, hi] Hz with the given rms and seed and a period close to `period`
    /// (exactly `period` unless that needs more than [`MAX_NODES`] nodes). `None` when no grid frequency
    /// falls in the band.
    pub fn new(lo: f64, hi: f64, rms: f64, seed: u64, period: f64) -> Option<RandomTable> {
        let count = |df: f64| component_range(lo, hi, df).map_or(0, |(a, b)| b - a + 1);
        Self::shaped(lo, hi, seed, period, &|_, df| {
            rms * (2.0 / count(df).max(1) as f64).sqrt()
        })
    }

    /// The same multisine with the amplitude of D'' at frequency f given by `amp(f, Δf)` (a spectrum
    /// G(f) is sampled as Aₖ = √(2 G(fₖ) Δf)).
    pub fn shaped(
        lo: f64,
        hi: f64,
        seed: u64,
        period: f64,
        amp: &dyn Fn(f64, f64) -> f64,
    ) -> Option<RandomTable> {
        let wanted = (period * hi * NODES_PER_PERIOD).ceil().max(16.0);
        let (n, period) = if wanted > MAX_NODES as f64 {
            (MAX_NODES, MAX_NODES as f64 / (hi * NODES_PER_PERIOD))
        } else {
            ((wanted as usize).next_power_of_two(), period)
        };
        let df = 1.0 / period;
        let (k_lo, k_hi) = component_range(lo, hi, df)?;
        let count = k_hi - k_lo + 1;
        let mut rng = Xoshiro256::new(seed);
        let phases: Vec<f64> = (0..count).map(|_| 2.0 * PI * rng.uniform()).collect();
        // D'' = Σ Aₖ sin(θ + φₖ), D' = Σ −Aₖ/ωₖ cos(θ + φₖ), D = Σ −Aₖ/ωₖ² sin(θ + φₖ) at the nodes, θ = ωₖ t_j.
        // A real sum Σ Im(Xₖ e^{iθ}) is the inverse DFT of the Hermitian Zₖ = −iXₖ/2, Z_{n−k} = conj(Zₖ);
        // two real sums share one transform as its real and imaginary parts (D and D''), D' takes another.
        let fft = InverseFft::new(n);
        let harmonic = |i: usize| {
            let k = k_lo + i;
            let w = 2.0 * PI * k as f64 * df;
            (k, w, amp(k as f64 * df, df), phases[i].sin_cos())
        };
        // D' first, alone: its imaginary part is round-off and goes before D and D'' are made, so at most
        // four arrays of n exist at once and three stay.
        let mut re2 = vec![0.0; n];
        let mut im2 = vec![0.0; n];
        for i in 0..count {
            let (k, w, amp, (s, c)) = harmonic(i);
            // D' = Im(X' e^{iθ}) with X' = −i·amp/ω·e^{iφ}: Hermitian −iX'/2 = −amp/(2ω)·e^{iφ}.
            let vscale = -0.5 * amp / w;
            re2[k] = vscale * c;
            im2[k] = vscale * s;
            re2[n - k] = vscale * c;
            im2[n - k] = -vscale * s;
        }
        fft.run(&mut re2, &mut im2);
        drop(im2);
        let mut re = vec![0.0; n];
        let mut im = vec![0.0; n];
        for i in 0..count {
            let (k, w, amp, (s, c)) = harmonic(i);
            // −iX/2 for X = amp·e^{iφ}·(1, −1/ω², ...): (Im X/2, −Re X/2).
            let (ar, ai) = (0.5 * amp * s, -0.5 * amp * c); // D''
            let dscale = -1.0 / (w * w);
            let (dr, di) = (ar * dscale, ai * dscale); // D
            re[k] = ar - di;
            im[k] = ai + dr;
            re[n - k] = ar + di;
            im[n - k] = -ai + dr;
        }
        fft.run(&mut re, &mut im);
        Some(RandomTable {
            h: period / n as f64,
            period,
            d: im,
            v: re2,
            a: re,
            components: count,
            hi,
        })
    }

    /// (D, D', D'') at t by quintic Hermite interpolation (exact at the nodes, C², consistent).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let n = self.d.len();
        let x = (t / self.h).rem_euclid(n as f64);
        let j = (x.floor() as usize).min(n - 1);
        let s = x - j as f64;
        let h = self.h;
        let node = |j: usize| (self.d[j], self.v[j], self.a[j]);
        let (d0, v0, a0) = node(j);
        let (d1, v1, a1) = node((j + 1) % n);
        let c0 = d0;
        let c1 = h * v0;
        let c2 = 0.5 * h * h * a0;
        let dd = d1 - (c0 + c1 + c2);
        let vv = h * v1 - (c1 + 2.0 * c2);
        let aa = h * h * a1 - 2.0 * c2;
        let c3 = 10.0 * dd - 4.0 * vv + 0.5 * aa;
        let c4 = -15.0 * dd + 7.0 * vv - aa;
        let c5 = 6.0 * dd - 3.0 * vv + 0.5 * aa;
        let p = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
        let p1 = c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
        let p2 = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
        [p, p1 / h, p2 / (h * h)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table against the direct sum of its components, at random times between nodes.
    #[test]
    fn table_matches_the_direct_multisine() {
        // 20.48 s × 20 Hz × 10 = 4096 nodes exactly: the coarsest table (10 nodes per period of the top).
        let (lo, hi, rms, seed, period) = (2.0, 20.0, 1.0, 7, 20.48);
        let table = RandomTable::new(lo, hi, rms, seed, period).unwrap();
        let df = 1.0 / table.period;
        let k_lo = (lo / df).round() as usize;
        let amp = rms * (2.0 / table.components as f64).sqrt();
        let mut rng = Xoshiro256::new(seed);
        let phases: Vec<f64> = (0..table.components)
            .map(|_| 2.0 * PI * rng.uniform())
            .collect();
        let mut probe = Xoshiro256::new(99);
        let mut worst = [0.0f64; 3];
        let mut scale = [0.0f64; 3];
        for _ in 0..400 {
            let t = probe.uniform() * 3.0 * table.period;
            let mut exact = [0.0; 3];
            for (i, phi) in phases.iter().enumerate() {
                let w = 2.0 * PI * (k_lo + i) as f64 * df;
                let (s, c) = (w * t + phi).sin_cos();
                exact[0] -= amp / (w * w) * s;
                exact[1] -= amp / w * c;
                exact[2] += amp * s;
            }
            let got = table.at(t);
            for i in 0..3 {
                worst[i] = worst[i].max((got[i] - exact[i]).abs());
                scale[i] = scale[i].max(exact[i].abs());
            }
        }
        let rel: Vec<f64> = (0..3).map(|i| worst[i] / scale[i]).collect();
        eprintln!("random table interpolation error relative to peak (d, v, a): {rel:?}");
        assert!(rel[0] < 1e-7 && rel[1] < 1e-6 && rel[2] < 1e-4, "{rel:?}");
    }

    #[test]
    fn fft_matches_direct_dft() {
        let n = 16;
        let mut re: Vec<f64> = (0..n).map(|k| (k as f64 * 0.7).sin()).collect();
        let mut im: Vec<f64> = (0..n).map(|k| (k as f64 * 1.3).cos()).collect();
        let (r0, i0) = (re.clone(), im.clone());
        InverseFft::new(n).run(&mut re, &mut im);
        for j in 0..n {
            let (mut sr, mut si) = (0.0, 0.0);
            for k in 0..n {
                let (s, c) = (2.0 * PI * (j * k) as f64 / n as f64).sin_cos();
                sr += r0[k] * c - i0[k] * s;
                si += r0[k] * s + i0[k] * c;
            }
            assert!((sr - re[j]).abs() < 1e-12 && (si - im[j]).abs() < 1e-12);
        }
    }
}
