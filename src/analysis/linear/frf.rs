//! Frequency-response functions of the linear model, per unit input acceleration (DESIGN.md, Quantities):
//!
//! - `T_<sensor>_<x|z|pitch>`: sensor acceleration / input acceleration (pitch: rad/s² per m/s²);
//! - `AM_<support>_<x|z>`: force the support exerts on the body / input acceleration (kg);
//! - `DPMI_<support>_<x|z>`: the same force / input velocity = jω·AM (N·s/m).
//!
//! Two evaluations of the same model: **modal** (default; the state-space eigenvectors diagonalise the
//! system once, then every frequency is a weighted sum over modes, done for all frequencies at once as a
//! matrix product) and **direct** (a complex LU solve of K + jωC − ω²M per frequency), which is the
//! fallback when the eigenbasis is ill-conditioned and the cross-check in the tests.

use nalgebra::{DMatrix, DVector};

use crate::analysis::linear::eigen::{decompose, StateEigen, C64, MAX_CONDITION};
use crate::analysis::linear::linearisation::LinearModel;
use crate::model::{Direction, Family, InputId, Model, QuantityId};

/// What a reported quantity is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QuantityKind {
    /// Transmissibility to a sensor in a direction.
    Transmissibility {
        /// Sensor index.
        sensor: usize,
        /// Direction of the sensor motion.
        direction: Direction,
    },
    /// Apparent mass at a support (force on the body, seat frame axis x or z).
    ApparentMass {
        /// Support index.
        support: usize,
        /// Force direction (x or z).
        direction: Direction,
    },
    /// Driving-point mechanical impedance at a support.
    Impedance {
        /// Support index.
        support: usize,
        /// Force direction (x or z).
        direction: Direction,
    },
}

/// A named quantity.
#[derive(Debug, Clone)]
pub struct Quantity {
    /// The quantity's identifier.
    pub id: QuantityId,
    /// Its text, `T_head_z`, `AM_seat_pan_z`, `DPMI_seat_pan_z`, … (as written in tables).
    pub name: String,
    /// What it is.
    pub kind: QuantityKind,
}

/// Every quantity a model reports: transmissibilities to every sensor (x, z, pitch), then apparent masses
/// and impedances at every support (x, z).
pub fn quantities(model: &Model) -> Vec<Quantity> {
    let mut q = Vec::new();
    for (s, sensor) in model.sensors.iter().enumerate() {
        for d in [Direction::X, Direction::Z, Direction::Pitch] {
            let id = QuantityId::new(Family::Transmissibility, sensor.name.clone(), d);
            q.push(Quantity {
                name: id.to_string(),
                id,
                kind: QuantityKind::Transmissibility {
                    sensor: s,
                    direction: d,
                },
            });
        }
    }
    for (family, impedance) in [(Family::ApparentMass, false), (Family::Impedance, true)] {
        for (p, support) in model.supports.iter().enumerate() {
            for d in [Direction::X, Direction::Z] {
                let kind = if impedance {
                    QuantityKind::Impedance {
                        support: p,
                        direction: d,
                    }
                } else {
                    QuantityKind::ApparentMass {
                        support: p,
                        direction: d,
                    }
                };
                let id = QuantityId::new(family, support.name.clone(), d);
                q.push(Quantity {
                    name: id.to_string(),
                    id,
                    kind,
                });
            }
        }
    }
    q
}

/// How the FRF is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Modal when the eigenbasis is well conditioned, direct otherwise.
    Auto,
    /// Modal superposition over the state-space modes.
    Modal,
    /// A complex linear solve per frequency.
    Direct,
}

/// Why an FRF cannot be computed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FrfError {
    /// A frequency is zero, negative or not finite.
    #[error("frequency {0} Hz is not a positive finite number (FRFs per unit acceleration are defined for f > 0)")]
    BadFrequency(f64),
    /// The dynamic stiffness is singular (an undamped resonance hit exactly, or an unsupported body).
    #[error(
        "the dynamic stiffness is singular at {0} Hz (undamped resonance or unsupported body)"
    )]
    Singular(f64),
    /// The mass matrix is singular or the modal decomposition failed where modal was requested.
    #[error("modal decomposition unavailable (singular mass matrix or defective system); use the direct method")]
    NoModes,
}

/// FRFs for a set of inputs and frequencies: `values[input][quantity][frequency]`.
#[derive(Debug, Clone)]
pub struct Frf {
    /// Frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Model input indices, in the order of the results.
    pub inputs: Vec<usize>,
    /// Input identifiers (`seat:z`), in the order of the results.
    pub input_ids: Vec<InputId>,
    /// Quantities, in the order of the results.
    pub quantities: Vec<Quantity>,
    /// The method actually used.
    pub method: Method,
    values: Vec<C64>,
}

impl Frf {
    /// The response of quantity `q` (position in `quantities`) to input position `i`, one value per frequency.
    pub fn get(&self, i: usize, q: usize) -> &[C64] {
        let nf = self.frequencies_hz.len();
        let start = (i * self.quantities.len() + q) * nf;
        &self.values[start..start + nf]
    }

    /// The response of `quantity` to `input`, if both were computed.
    pub fn find(&self, input: &InputId, quantity: &QuantityId) -> Option<&[C64]> {
        let i = self.input_ids.iter().position(|n| n == input)?;
        let q = self.quantities.iter().position(|x| x.id == *quantity)?;
        Some(self.get(i, q))
    }

    /// [`Frf::find`] by the names a user types (`seat:z`, `T_head_z`); a name that does not parse
    /// finds nothing.
    pub fn find_named(&self, input: &str, quantity: &str) -> Option<&[C64]> {
        self.find(&input.parse().ok()?, &quantity.parse().ok()?)
    }
}

/// What an FRF evaluation of one linear model needs whatever the frequencies: the split, and for the
/// modal method the eigen-decomposition with the modal output rows and input weights. Made once, it
/// serves any number of frequency grids (a ride sweep evaluates one vehicle at many speeds).
#[derive(Debug, Clone)]
pub struct FrfPlan {
    split: Split,
    rigid_s: DMatrix<f64>,
    modal: Option<ModalBasis>,
}

/// The modal superposition's frequency-independent parts, one term per real mode or conjugate pair.
#[derive(Debug, Clone)]
struct ModalBasis {
    /// Per term: its eigenvalue (Im λ > 0 for a pair) and whether it stands for a pair.
    terms: Vec<(C64, bool)>,
    /// Output rows (S; F_q; F_q̇)·v of each column of the real GEMM, transposed: one row per GEMM column
    /// (a real mode: p; a pair: Re p, then Im p), one column per output row.
    pt: DMatrix<f64>,
    /// g_e = W B E and g_r = W B M R of each term, per model input (terms × inputs).
    ge: DMatrix<C64>,
    gr: DMatrix<C64>,
}

impl FrfPlan {
    /// The plan for `lin` with `method` (Auto: modal when the eigenbasis is well conditioned).
    pub fn new(lin: &LinearModel, method: Method) -> Result<FrfPlan, FrfError> {
        let eig = if method == Method::Direct {
            None
        } else {
            decompose(lin)
        };
        FrfPlan::decomposed(lin, method, eig)
    }

    /// [`FrfPlan::new`] with the decomposition already made (`eigen::decompose(lin)`, or None), so that
    /// a caller that also checks stability decomposes once.
    pub fn decomposed(
        lin: &LinearModel,
        method: Method,
        eig: Option<StateEigen>,
    ) -> Result<FrfPlan, FrfError> {
        let eig = eig.filter(|_| method != Method::Direct);
        // Modal superposition over the state of `eigen::state_matrix` ([δq; δq̇_a], reduced when series
        // nodes are massless) with its force map B; an unsymmetric M (acceleration feedback of a
        // controller) has no B and is solved directly, which is exact too.
        let input_map = eig.as_ref().and_then(|_| super::eigen::input_matrix(lin));
        let modal = match (method, eig, input_map) {
            (Method::Modal, Some(e), Some(b)) => Some((e, b)),
            (Method::Modal, _, _) => return Err(FrfError::NoModes),
            (Method::Auto, Some(e), Some(b)) if e.condition < MAX_CONDITION => Some((e, b)),
            _ => None,
        };
        let split = Split::new(lin).ok_or(FrfError::Singular(0.0))?;
        Ok(FrfPlan {
            rigid_s: &lin.sensors * &split.r,
            modal: modal.map(|(e, b)| ModalBasis::new(lin, &e, &b, &split)),
            split,
        })
    }

    /// The method this plan evaluates with.
    pub fn method(&self) -> Method {
        if self.modal.is_some() {
            Method::Modal
        } else {
            Method::Direct
        }
    }

    /// The FRFs of every quantity of `model` (the model `lin` was made from) for `inputs` at
    /// `frequencies_hz`.
    pub fn evaluate(
        &self,
        model: &Model,
        lin: &LinearModel,
        frequencies_hz: &[f64],
        inputs: &[usize],
    ) -> Result<Frf, FrfError> {
        check_frequencies(frequencies_hz)?;
        let omegas: Vec<f64> = frequencies_hz
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        let quantities = quantities(model);
        let nw = omegas.len();
        let mut values = vec![C64::new(0.0, 0.0); inputs.len() * quantities.len() * nw];
        // A chunk of frequencies at a time: the modal weights, their product and the assembled rows
        // of a chunk are small and reused from the heap, where for all 2001 frequencies of a ride they
        // were ~7 MB, returned to the kernel and faulted in again on every call (a third of a spectral
        // ride's time). Every frequency's arithmetic is the chunk's row of the same products.
        let chunks = nw.div_ceil(FREQUENCY_CHUNK).max(1);
        let size = nw.div_ceil(chunks);
        for start in (0..nw).step_by(size.max(1)) {
            let range = start..(start + size).min(nw);
            let w = &omegas[range.clone()];
            let ys: Vec<DMatrix<f64>> = match &self.modal {
                Some(b) => inputs.iter().map(|&i| b.responses(w, i)).collect(),
                None => direct(lin, &self.split, w, inputs, &frequencies_hz[range.clone()])?,
            };
            for (k, (y, &i)) in ys.iter().zip(inputs).enumerate() {
                let raw = self.assemble(y, i, w, lin.sensors.nrows(), lin.f_q.nrows());
                let first = k * quantities.len() * nw;
                let rows = &mut values[first..first + quantities.len() * nw];
                fill_quantities(&raw, &quantities, w, lin.sensors.nrows(), rows, &range);
            }
        }
        Ok(Frf {
            frequencies_hz: frequencies_hz.to_vec(),
            inputs: inputs.to_vec(),
            input_ids: inputs.iter().map(|&i| model.input_id(i)).collect(),
            quantities,
            method: self.method(),
            values,
        })
    }

    /// Sensor accelerations and support forces (frequencies × (ns + nf)) from the responses `y`
    /// (2·frequencies × (ns + 2nf): real parts, then imaginary parts, of S·Y, F_q·Y and F_q̇·Y).
    fn assemble(&self, y: &DMatrix<f64>, i: usize, omegas: &[f64], ns: usize, nf: usize) -> Raw {
        let nw = omegas.len();
        let split = &self.split;
        let column = |r: usize| y.as_slice()[2 * nw * r..2 * nw * (r + 1)].split_at(nw);
        let mut raw = Vec::with_capacity(nw * (ns + nf));
        for r in 0..ns {
            let ((re, im), rigid) = (column(r), self.rigid_s[(r, i)]);
            raw.extend(
                omegas
                    .iter()
                    .zip(re.iter().zip(im))
                    .map(|(&w, (&a, &b))| C64::new(rigid - a * (w * w), -b * (w * w))),
            );
        }
        for r in 0..nf {
            let ((f_re, f_im), (v_re, v_im)) = (column(ns + r), column(ns + nf + r));
            let (s0, s1) = (split.s0[(r, i)], split.s1[(r, i)]);
            // S₀ u + S₁ u̇ + F_q Y + jω F_q̇ Y with u = −1/ω², u̇ = 1/(jω) = −j/ω.
            raw.extend(
                omegas
                    .iter()
                    .zip(f_re.iter().zip(f_im))
                    .zip(v_re.iter().zip(v_im))
                    .map(|((&w, (&fr, &fi)), (&vr, &vi))| {
                        C64::new(-s0 / (w * w) + fr - w * vi, -s1 / w + fi + w * vr)
                    }),
            );
        }
        Raw::from_vec(nw, ns + nf, raw)
    }
}

/// Computes the FRFs of every quantity for `inputs` at `frequencies_hz`.
pub fn frequency_response(
    model: &Model,
    lin: &LinearModel,
    frequencies_hz: &[f64],
    inputs: &[usize],
    method: Method,
) -> Result<Frf, FrfError> {
    FrfPlan::new(lin, method)?.evaluate(model, lin, frequencies_hz, inputs)
}

fn check_frequencies(frequencies_hz: &[f64]) -> Result<(), FrfError> {
    match frequencies_hz
        .iter()
        .find(|f| !(f.is_finite() && **f > 0.0))
    {
        Some(&f) => Err(FrfError::BadFrequency(f)),
        None => Ok(()),
    }
}

/// Frequencies per chunk of [`FrfPlan::evaluate`] (a grid of up to this many is one chunk).
const FREQUENCY_CHUNK: usize = 256;

/// Writes each quantity's values at the chunk's frequencies `range` (angular frequencies `omegas`) from
/// the chunk's sensor accelerations and support forces `raw` into `out` (quantity-major, each row as
/// long as the whole grid).
fn fill_quantities(
    raw: &Raw,
    quantities: &[Quantity],
    omegas: &[f64],
    ns: usize,
    out: &mut [C64],
    range: &std::ops::Range<usize>,
) {
    let (nw, total) = (omegas.len(), out.len() / quantities.len().max(1));
    let col = |k: usize| &raw.as_slice()[k * nw..(k + 1) * nw];
    for (q, row) in quantities.iter().zip(out.chunks_mut(total)) {
        let dst = &mut row[range.clone()];
        match q.kind {
            QuantityKind::Transmissibility { sensor, direction } => {
                dst.copy_from_slice(col(3 * sensor + direction.index()))
            }
            QuantityKind::ApparentMass { support, direction } => {
                dst.copy_from_slice(col(ns + 2 * support + direction.index()))
            }
            QuantityKind::Impedance { support, direction } => {
                let am = col(ns + 2 * support + direction.index());
                for ((d, a), w) in dst.iter_mut().zip(am).zip(omegas) {
                    *d = a * C64::new(0.0, *w);
                }
            }
        }
    }
}

/// Sensor accelerations then support forces per unit input acceleration, frequencies × rows.
type Raw = DMatrix<C64>;

fn complex(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|x| C64::new(x, 0.0))
}

/// The response split into rigid following and relative motion, which keeps low frequencies exact.
///
/// Per unit input acceleration the input displacement is u = −1/ω² and its velocity u̇ = 1/(jω). Writing
/// δq = R u + Y with R = K⁻¹B_d (the static response to a unit input displacement: the body following its
/// supports), the relative part solves Z Y = E/(jω) − M R with Z = K + jωC − ω²M and E = B_v − C R, and
///
///   a_q = R − ω² Y,   F = S₀ u + S₁ u̇ + (F_q + jωF_q̇) Y,   S₀ = F_q R + F_u,  S₁ = F_q̇ R + F_u̇.
///
/// When every support moves with the input, E, S₀ and S₁ vanish and nothing scales as 1/ω²: T → 1 and the
/// apparent masses → their static limits to round-off, instead of through a cancellation of 1/ω² terms.
#[derive(Debug, Clone)]
struct Split {
    r: DMatrix<f64>,
    e: DMatrix<f64>,
    s0: DMatrix<f64>,
    s1: DMatrix<f64>,
}

impl Split {
    fn new(lin: &LinearModel) -> Option<Split> {
        let r = lin.k.clone().lu().solve(&lin.b_d)?;
        Some(Split {
            e: &lin.b_v - &lin.c * &r,
            s0: &lin.f_q * &r + &lin.f_u,
            s1: &lin.f_qd * &r + &lin.f_ud,
            r,
        })
    }
}

impl ModalBasis {
    fn new(
        lin: &LinearModel,
        e: &StateEigen,
        input_map: &DMatrix<f64>,
        split: &Split,
    ) -> ModalBasis {
        let n = lin.ndof();
        // One term per real mode and per pair (its member with Im λ > 0: the other is its exact
        // conjugate, see `eigen::decompose`).
        let conjugates: Vec<usize> = e.pairs.iter().map(|p| p.1).collect();
        let kept: Vec<usize> = (0..e.lambda.len())
            .filter(|r| !conjugates.contains(r))
            .collect();
        let terms: Vec<(C64, bool)> = kept
            .iter()
            .map(|&r| (e.lambda[r], e.pairs.iter().any(|p| p.0 == r)))
            .collect();
        let rows = output_rows(lin);
        let vq = e.v.rows(0, n);
        let columns: usize = terms.iter().map(|t| 1 + t.1 as usize).sum();
        let mut pt = DMatrix::zeros(columns, rows.nrows());
        let mut c = 0;
        for (&r, &(_, pair)) in kept.iter().zip(&terms) {
            let v = vq.column(r);
            for i in 0..rows.nrows() {
                let p: C64 = (0..n).map(|j| v[j] * rows[(i, j)]).sum();
                pt[(c, i)] = p.re;
                if pair {
                    pt[(c + 1, i)] = p.im;
                }
            }
            c += 1 + pair as usize;
        }
        // g = W B (E, M R): with every coordinate massive B = [0; M⁻¹], so W B M R = W_lower R.
        let be = input_map * &split.e;
        let bmr = input_map * (&lin.m * &split.r);
        let w = DMatrix::from_fn(kept.len(), e.w.ncols(), |k, j| e.w[(kept[k], j)]);
        let times = |m: &DMatrix<f64>| &w * m.map(|x| C64::new(x, 0.0));
        ModalBasis {
            terms,
            pt,
            ge: times(&be),
            gr: times(&bmr),
        }
    }

    /// S·Y, F_q·Y and F_q̇·Y for input `i` at `omegas`: 2·frequencies × rows, real parts then imaginary
    /// parts. Y = V_q η with η_r = (g_e,r/(jω) − g_r,r)/(jω − λ_r); a pair λ, λ̄ with output row p
    /// contributes p η + p̄ η′ = Re p·(η + η′) + Im p·j(η − η′), one real GEMM for all terms.
    fn responses(&self, omegas: &[f64], i: usize) -> DMatrix<f64> {
        let nw = omegas.len();
        let inv: Vec<f64> = omegas.iter().map(|w| 1.0 / w).collect();
        // Column-major, one column per GEMM column: every entry is written below.
        let mut g = Vec::with_capacity(2 * nw * self.pt.nrows());
        let (mut re, mut im) = (vec![0.0; nw], vec![0.0; nw]);
        for (k, &(lambda, pair)) in self.terms.iter().enumerate() {
            let (ge, gr) = (self.ge[(k, i)], self.gr[(k, i)]);
            resolvent(ge, gr, lambda, omegas, &inv, &mut re, &mut im);
            if !pair {
                g.extend_from_slice(&re);
                g.extend_from_slice(&im);
                continue;
            }
            let (mut re2, mut im2) = (vec![0.0; nw], vec![0.0; nw]);
            resolvent(
                ge.conj(),
                gr.conj(),
                lambda.conj(),
                omegas,
                &inv,
                &mut re2,
                &mut im2,
            );
            // s = η + η′ (real parts, then imaginary parts), then d = j(η − η′).
            g.extend(re.iter().zip(&re2).map(|(a, b)| a + b));
            g.extend(im.iter().zip(&im2).map(|(a, b)| a + b));
            g.extend(im2.iter().zip(&im).map(|(a, b)| a - b));
            g.extend(re.iter().zip(&re2).map(|(a, b)| a - b));
        }
        DMatrix::from_vec(2 * nw, self.pt.nrows(), g) * &self.pt
    }
}

/// η(ω) = (g_e/(jω) − g_r)/(jω − λ) at every ω (`inv` = 1/ω) into its real and imaginary parts,
/// written out in reals so that it vectorises.
fn resolvent(
    ge: C64,
    gr: C64,
    lambda: C64,
    omegas: &[f64],
    inv: &[f64],
    re: &mut [f64],
    im: &mut [f64],
) {
    for (((r, i), &w), &iw) in re.iter_mut().zip(im.iter_mut()).zip(omegas).zip(inv) {
        let (nr, ni) = (ge.im * iw - gr.re, -ge.re * iw - gr.im);
        let (dr, di) = (-lambda.re, w - lambda.im);
        let scale = 1.0 / (dr * dr + di * di);
        *r = (nr * dr + ni * di) * scale;
        *i = (ni * dr - nr * di) * scale;
    }
}

/// A complex solve of Z Y = E/(jω) − M R per frequency (see [`Split`]), in the layout of
/// [`ModalBasis::responses`].
fn direct(
    lin: &LinearModel,
    split: &Split,
    omegas: &[f64],
    inputs: &[usize],
    freqs: &[f64],
) -> Result<Vec<DMatrix<f64>>, FrfError> {
    let n = lin.ndof();
    let (mc, cc, kc) = (complex(&lin.m), complex(&lin.c), complex(&lin.k));
    let rows = complex(&output_rows(lin));
    let mr = &lin.m * &split.r;
    let nw = omegas.len();
    let mut ys: Vec<DMatrix<f64>> = inputs
        .iter()
        .map(|_| DMatrix::zeros(2 * nw, rows.nrows()))
        .collect();
    for (f, &w) in omegas.iter().enumerate() {
        let jw = C64::new(0.0, w);
        let z = &kc + &cc * jw - &mc * C64::new(w * w, 0.0);
        let lu = z.lu();
        for (k, &i) in inputs.iter().enumerate() {
            let rhs: DVector<C64> = DVector::from_fn(n, |r, _| split.e[(r, i)] / jw - mr[(r, i)]);
            let y = lu.solve(&rhs).ok_or(FrfError::Singular(freqs[f]))?;
            for (r, v) in (&rows * &y).iter().enumerate() {
                ys[k][(f, r)] = v.re;
                ys[k][(nw + f, r)] = v.im;
            }
        }
    }
    Ok(ys)
}

/// The rows S, F_q and F_q̇ stacked: every output of the FRF is a combination of these times Y.
fn output_rows(lin: &LinearModel) -> DMatrix<f64> {
    let (ns, nf) = (lin.sensors.nrows(), lin.f_q.nrows());
    DMatrix::from_fn(ns + 2 * nf, lin.ndof(), |i, j| match i {
        i if i < ns => lin.sensors[(i, j)],
        i if i < ns + nf => lin.f_q[(i - ns, j)],
        i => lin.f_qd[(i - ns - nf, j)],
    })
}
