//! Time integration of the nonlinear equations: the generalised-α method (Chung & Hulbert 1993) in the
//! form of Arnold & Brüls (2007), which satisfies the equations of motion exactly at every step (no
//! averaged forces), so accelerations and support forces are consistent outputs. Newton iterations use
//! the exact Jacobian M + γ′C + β′K from the dual-number tangent; it is kept between steps (modified
//! Newton) and refreshed when convergence slows, a unilateral contact opens or closes, or once its age
//! has cost as many extra Newton corrections as a refresh costs (`REFRESH_COST_PER_DOF`).
//!
//! Parameters from the spectral radius at infinity ρ∞ ∈ [0, 1]: α_m = (2ρ∞ − 1)/(ρ∞ + 1),
//! α_f = ρ∞/(ρ∞ + 1), γ = ½ + α_f − α_m, β = ¼(γ + ½)². ρ∞ = 1 is the trapezoidal rule (no numerical
//! dissipation, energy-conserving for linear systems); smaller values damp unresolved high frequencies.
//! Second-order accurate for every ρ∞.

use nalgebra::{DMatrix, DVector};

use crate::analysis::time::trajectory::{Sample, Trajectory};
use crate::excitation::{ExcitationError, Excitations};
use crate::mechanics::dual::Dual;
use crate::mechanics::{ContactLaw, Coordinates, Evaluation, InputMotion, System};
use crate::planar::{to_array, Planar};

/// Prescribed input motion: fills displacement, velocity and acceleration of every model input at t.
pub type InputFn<'a> = &'a dyn Fn(f64, &mut [f64], &mut [f64], &mut [f64]);

/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Simulated duration (s).
    pub duration: f64,
    /// Time step (s).
    pub dt: f64,
    /// Keep every n-th step as an output sample (1 = all).
    pub output_every: usize,
    /// Spectral radius at infinity ρ∞ of the generalised-α method.
    pub rho_inf: f64,
    /// Newton convergence: the residual's largest entry relative to the body weight.
    pub tolerance: f64,
    /// Newton iterations allowed per step.
    pub max_iterations: usize,
    /// Unilateral contacts may lift off (`Unilateral`) or are kept (`Bilateral`).
    pub contact: ContactLaw,
    /// Error control: when set, internal steps adapt so that the local displacement error estimate
    /// h²|β − ⅙|·|q̈ₙ₊₁ − q̈ₙ| stays below this (m or rad); `dt` is then the output interval and the
    /// largest step. Outputs stay uniformly spaced (steps land on them).
    pub adaptive: Option<f64>,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            duration: 10.0,
            dt: 1e-3,
            output_every: 1,
            rho_inf: 0.9,
            tolerance: 1e-10,
            max_iterations: 25,
            contact: ContactLaw::Unilateral,
            adaptive: None,
        }
    }
}

/// Why a simulation stopped.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SimulationError {
    /// Bad options.
    #[error("bad simulation options: {0}")]
    Options(String),
    /// Newton did not converge in a step.
    #[error("Newton iterations did not converge at t = {t:.6} s (residual {residual:.3e} N), also in steps down to 1/256 of --dt\n  hint: a contact that lifts off while its `series` chain holds more than its slip force has no implicit step at any --dt (docs/model-format.md, \"Unilateral contacts in the time domain\"); otherwise try a smaller --dt")]
    NotConverged {
        /// Time of the failed step (s).
        t: f64,
        /// Residual left (N).
        residual: f64,
    },
    /// The samples could not be handed on (the output file could not be written).
    #[error("{0}")]
    Output(String),
    /// The error control needed more steps than any sane run takes.
    #[error("the error control needed more than {steps} steps by t = {t:.6} s (tolerance {tolerance:e} m): the tolerance is too tight for this body; loosen --adaptive (1e-6 m is ample for vibration)")]
    TooManySteps {
        /// Time reached (s).
        t: f64,
        /// Steps taken.
        steps: u64,
        /// The tolerance asked.
        tolerance: f64,
    },
    /// The state became non-finite.
    #[error("the state became non-finite at t = {0:.6} s; the excitation may be too violent for this step")]
    NonFinite(f64),
}

/// Steps after which the Jacobian is refreshed whatever the convergence (geometry drifts slowly).
const REFRESH_EVERY: usize = 1024;

/// The Jacobian is refreshed once the Newton corrections its age has cost (beyond one per step, since it
/// was made) add up to this many per coordinate (a rent-or-buy rule). A refresh costs one dual-number
/// evaluation per column, each about two f64 evaluations (callgrind, chain14 and the example body); the
/// rule charges twice that, because part of the extra corrections comes back within a few steps of a
/// fresh matrix. With the cubic Newton start (`History`) chain14, the example body and a ride's vehicle
/// converge in one correction for hundreds of steps on an old matrix and are refreshed rarely.
const REFRESH_COST_PER_DOF: usize = 4;

/// Generalised-α coefficients.
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    alpha_m: f64,
    alpha_f: f64,
    beta: f64,
    gamma: f64,
}

impl Coefficients {
    fn new(rho: f64) -> Self {
        let alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
        let alpha_f = rho / (rho + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        Coefficients {
            alpha_m,
            alpha_f,
            beta: 0.25 * (gamma + 0.5).powi(2),
            gamma,
        }
    }
}

/// A run: the system it steps and how (borrowed, never changed), and everything the run changes in one
/// [`RunData`], as MuJoCo keeps mjModel apart from mjData.
struct Stepper<'a> {
    sys: &'a System,
    input: InputFn<'a>,
    opts: SimulationOptions,
    c: Coefficients,
    d: RunData,
}

/// Everything a run changes between and within steps: the state (q, q̇, q̈ and the method's auxiliary
/// acceleration), the inputs at the current time, the last evaluation, the factorised Newton matrix with
/// when it was made, and the step's scratch.
struct RunData {
    q: DVector<f64>,
    v: DVector<f64>,
    /// True acceleration q̈.
    qdd: DVector<f64>,
    /// Auxiliary acceleration of the generalised-α method.
    a: DVector<f64>,
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    /// The step size the factorised Jacobian was built for.
    lu_h: f64,
    since_refresh: usize,
    /// Newton corrections beyond one per step since the last refresh.
    stale_cost: usize,
    contacts: Vec<bool>,
    eval: Evaluation<f64>,
    u: Vec<f64>,
    ud: Vec<f64>,
    udd: Vec<f64>,
    /// Reused storage of the step, so that a step allocates nothing.
    scratch: Scratch,
    /// q̈ at the last `HISTORY` step starts: Newton starts from the extrapolation of q̈.
    history: History,
}

/// How many past step starts' q̈ the Newton start is extrapolated through, besides q̈ₙ.
const HISTORY: usize = 3;

/// q̈ at the last `HISTORY` step starts and the lengths of the steps that followed them, newest first
/// (`len` of them known). Newton starts from the Lagrange extrapolation of q̈ through them and q̈ₙ: on a
/// smooth response its error is of order h^(len+1), so the iterate starts closer and a stale iteration
/// matrix converges in fewer evaluations.
struct History {
    qdd: [DVector<f64>; HISTORY],
    h: [f64; HISTORY],
    len: usize,
}

impl History {
    fn new(n: usize) -> Self {
        History {
            qdd: std::array::from_fn(|_| DVector::zeros(n)),
            h: [0.0; HISTORY],
            len: 0,
        }
    }

    /// Overwrites `x` (holding q̈ₙ) with its Lagrange extrapolation to a step of length h.
    fn extrapolate(&self, x: &mut DVector<f64>, h: f64) {
        if self.len == 0 {
            return;
        }
        // Nodes at 0, −h₁, −(h₁ + h₂), … relative to tₙ, evaluated at +h (3, −3, 1 for three equal steps).
        let mut nodes = [0.0; HISTORY + 1];
        for k in 0..self.len {
            nodes[k + 1] = nodes[k] - self.h[k];
        }
        let nodes = &nodes[..=self.len];
        let mut l = [0.0; HISTORY + 1];
        for (i, li) in l.iter_mut().enumerate().take(nodes.len()) {
            *li = nodes
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .fold(1.0, |p, (_, &tj)| p * (h - tj) / (nodes[i] - tj));
        }
        if self.len == HISTORY {
            // The usual case as one pass without indexing (the same operations in the same order).
            // Slices, not nalgebra's strided iterators (which cost several times more per element).
            let [p0, p1, p2] = [0, 1, 2].map(|k| self.qdd[k].as_slice());
            let x = x.as_mut_slice();
            for (((xi, a), b), c) in x.iter_mut().zip(p0).zip(p1).zip(p2) {
                *xi = l[0] * *xi + l[1] * a + l[2] * b + l[3] * c;
            }
            return;
        }
        for (i, xi) in x.as_mut_slice().iter_mut().enumerate() {
            let mut sum = l[0] * *xi;
            for k in 0..self.len {
                sum += l[k + 1] * self.qdd[k][i];
            }
            *xi = sum;
        }
    }

    /// After a step of length h from the state whose q̈ was `old` (which is left holding stale data).
    fn push(&mut self, old: &mut DVector<f64>, h: f64) {
        self.qdd.rotate_right(1);
        std::mem::swap(&mut self.qdd[0], old);
        self.h.rotate_right(1);
        self.h[0] = h;
        self.len = (self.len + 1).min(HISTORY);
    }
}

/// The vectors a step reuses: the known parts of the update, the iterate, the Newton correction, and
/// the dual-number state and evaluation of the Jacobian.
struct Scratch {
    q_known: DVector<f64>,
    v_known: DVector<f64>,
    a_known: DVector<f64>,
    q: DVector<f64>,
    v: DVector<f64>,
    qdd: DVector<f64>,
    delta: DVector<f64>,
    contacts: Vec<bool>,
    dual: [Vec<Dual>; 3],
    dual_u: [Vec<Dual>; 2],
    dual_eval: Evaluation<Dual>,
}

impl Scratch {
    fn new(n: usize, inputs: usize) -> Self {
        Scratch {
            q_known: DVector::zeros(n),
            v_known: DVector::zeros(n),
            a_known: DVector::zeros(n),
            q: DVector::zeros(n),
            v: DVector::zeros(n),
            qdd: DVector::zeros(n),
            delta: DVector::zeros(n),
            contacts: Vec::new(),
            dual: std::array::from_fn(|_| vec![Dual::default(); n]),
            dual_u: std::array::from_fn(|_| vec![Dual::default(); inputs]),
            dual_eval: Evaluation::default(),
        }
    }
}

/// Evaluates `sys` at `c` with the inputs' displacements and velocities `u`, leaving the residual in `eval`.
fn evaluate_at(
    sys: &System,
    contact: ContactLaw,
    (u, ud): (&[f64], &[f64]),
    c: Coordinates<f64>,
    eval: &mut Evaluation<f64>,
) {
    sys.evaluate(c, InputMotion { u, ud }, contact, eval);
}

/// Integrates `sys` from its static equilibrium at rest under the input motion `input`.
/// `progress` is called with the simulated time after every output sample.
pub fn simulate(
    sys: &System,
    input: InputFn,
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, SimulationError> {
    let steps = (opts.duration / opts.dt).round() as usize;
    let mut traj = Trajectory {
        samples: Vec::with_capacity((steps / opts.output_every.max(1) + 1).min(1 << 24)),
    };
    simulate_streaming(sys, input, opts, progress, &mut |s| {
        traj.samples.push(s);
        Ok(())
    })?;
    Ok(traj)
}

/// Why a run under parsed excitations failed: the excitation (above its Nyquist limit, a measured record
/// that could not be read again) or the integration.
#[derive(Debug, thiserror::Error)]
pub enum ExcitedRunError {
    /// The excitation.
    #[error(transparent)]
    Excitation(#[from] ExcitationError),
    /// The integration.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// [`simulate_streaming`] under the excitations `exc` (what `simulate` and the Python bindings run): the
/// step is checked against the signals' Nyquist limit first, and a measured record that could not be read
/// again explains the run's failure (or voids its success).
pub fn simulate_excited(
    sys: &System,
    exc: &Excitations,
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
    sink: &mut dyn FnMut(Sample) -> Result<(), SimulationError>,
) -> Result<(), ExcitedRunError> {
    exc.check_nyquist(opts.dt)?;
    let input = |t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]| exc.at(t, u, ud, udd);
    let run = simulate_streaming(sys, &input, opts, progress, sink);
    exc.check_read()?;
    Ok(run?)
}

/// The same, handing each output sample to `sink` as it is made instead of keeping it: memory stays
/// constant however long the run (an 8 h record at 1 kHz is 28.8 million samples). A `sink` error stops
/// the run and is returned.
pub fn simulate_streaming(
    sys: &System,
    input: InputFn,
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
    sink: &mut dyn FnMut(Sample) -> Result<(), SimulationError>,
) -> Result<(), SimulationError> {
    simulate_observed(sys, input, opts, progress, &mut |s| sink(s.clone()))
}

/// The same, lending each output sample to `sink`: one sample buffer is refilled in place, so a run
/// whose sink keeps nothing (a ride's weighting filters and metrics) allocates nothing per step.
pub fn simulate_observed(
    sys: &System,
    input: InputFn,
    opts: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
    sink: &mut dyn FnMut(&Sample) -> Result<(), SimulationError>,
) -> Result<(), SimulationError> {
    check(opts)?;
    let mut st = Stepper::new(sys, input, opts);
    st.initial_acceleration()?;
    let steps = (opts.duration / opts.dt).round() as usize;
    let mut sample = Sample::default();
    st.sample_into(0.0, true, &mut sample);
    sink(&sample)?;
    if let Some(tol) = opts.adaptive {
        return adaptive(&mut st, sink, tol, steps, progress);
    }
    for k in 1..=steps {
        let t = k as f64 * opts.dt;
        st.advance(t, opts.dt)?;
        if k % opts.output_every == 0 {
            st.sample_into(t, false, &mut sample);
            sink(&sample)?;
            progress(t);
        }
    }
    Ok(())
}

/// How many times a step whose Newton iterations fail is halved before the run stops (h/256).
const MAX_SPLITS: u32 = 8;

/// Smallest step the error control may take, relative to the output interval.
const MIN_STEP_FRACTION: f64 = 1e-6;
/// The most internal steps (tries included) per output interval, on average over the run, before the error
/// control gives up: 10³ on a 1 ms output grid is a 1 µs step, far below any vibration time scale (a
/// sensible tolerance takes 1 to 10).
const MAX_ADAPTIVE_STEPS_PER_OUTPUT: u64 = 1_000;
/// The tightest error-control tolerance (m or rad): a few hundred ulps of a body's size; below it the
/// estimate measures round-off, and the step would shrink without end.
pub const MIN_ADAPTIVE_TOLERANCE: f64 = 1e-12;

/// Error-controlled stepping between uniformly spaced outputs: a step whose local error estimate exceeds
/// `tol` is redone smaller; the next step grows or shrinks by the usual (1/err)^(1/3) rule.
fn adaptive(
    st: &mut Stepper,
    sink: &mut dyn FnMut(&Sample) -> Result<(), SimulationError>,
    tol: f64,
    outputs: usize,
    progress: &mut dyn FnMut(f64),
) -> Result<(), SimulationError> {
    let dt_out = st.opts.dt * st.opts.output_every as f64;
    let c = st.c;
    let mut h = dt_out;
    let mut t = 0.0;
    let mut sample = Sample::default();
    let max_steps = MAX_ADAPTIVE_STEPS_PER_OUTPUT * (outputs as u64).max(1);
    let mut steps = 0u64;
    for k in 1..=outputs / st.opts.output_every {
        let t_out = k as f64 * dt_out;
        while t < t_out - 1e-12 * dt_out {
            steps += 1;
            if steps > max_steps {
                return Err(SimulationError::TooManySteps {
                    t,
                    steps: max_steps,
                    tolerance: tol,
                });
            }
            let h_try = h.min(t_out - t);
            let saved = (
                st.d.q.clone(),
                st.d.v.clone(),
                st.d.qdd.clone(),
                st.d.a.clone(),
            );
            st.advance(t + h_try, h_try)?;
            let err =
                (&st.d.qdd - &saved.2).amax() * h_try * h_try * (c.beta - 1.0 / 6.0).abs() / tol;
            if err > 1.0 && h_try > MIN_STEP_FRACTION * dt_out {
                (st.d.q, st.d.v, st.d.qdd, st.d.a) = saved;
                h = h_try * (0.9 * err.powf(-1.0 / 3.0)).max(0.2);
                continue;
            }
            t += h_try;
            h = (h_try * (0.9 * err.max(1e-12).powf(-1.0 / 3.0)).min(2.0)).min(dt_out);
        }
        t = t_out;
        st.sample_into(t, false, &mut sample);
        sink(&sample)?;
        progress(t);
    }
    Ok(())
}

fn check(o: &SimulationOptions) -> Result<(), SimulationError> {
    let bad = |m: &str| Err(SimulationError::Options(m.to_string()));
    if !(o.dt.is_finite() && o.dt > 0.0) {
        return bad("dt must be a positive number of seconds");
    }
    if !(o.duration.is_finite() && o.duration >= 0.0) {
        return bad("duration must be a non-negative number of seconds");
    }
    if o.duration / o.dt > 1e9 {
        return bad("more than 10⁹ steps: increase dt or shorten the duration");
    }
    if !(0.0..=1.0).contains(&o.rho_inf) {
        return bad("rho_inf must lie in [0, 1]");
    }
    if o.output_every == 0 || o.max_iterations == 0 {
        return bad("output_every and max_iterations must be ≥ 1");
    }
    if let Some(tol) = o.adaptive {
        if !(tol.is_finite() && tol >= MIN_ADAPTIVE_TOLERANCE) {
            return Err(SimulationError::Options(format!(
                "the adaptive tolerance {tol:e} must be a displacement of at least {MIN_ADAPTIVE_TOLERANCE:e} m (f64 cannot resolve less; 1e-6 m is ample for vibration)"
            )));
        }
    }
    Ok(())
}

impl<'a> Stepper<'a> {
    /// A run of `sys` from its static equilibrium at rest.
    fn new(sys: &'a System, input: InputFn<'a>, opts: &SimulationOptions) -> Self {
        let n = sys.model.ndof();
        let m = sys.model.inputs.len();
        Stepper {
            sys,
            input,
            opts: *opts,
            c: Coefficients::new(opts.rho_inf),
            d: RunData {
                q: DVector::from_column_slice(&sys.equilibrium),
                v: DVector::zeros(n),
                qdd: DVector::zeros(n),
                a: DVector::zeros(n),
                lu: None,
                lu_h: 0.0,
                since_refresh: 0,
                stale_cost: 0,
                contacts: Vec::new(),
                eval: Evaluation::default(),
                u: vec![0.0; m],
                ud: vec![0.0; m],
                udd: vec![0.0; m],
                scratch: Scratch::new(n, m),
                history: History::new(n),
            },
        }
    }
}

impl Stepper<'_> {
    fn weight(&self) -> f64 {
        (self.sys.model.total_mass() * self.sys.model.gravity).max(1.0)
    }

    /// Residual at (q, v, qdd) with the inputs of the last `inputs_at` call; updates `self.d.eval`.
    fn residual(&mut self, q: &DVector<f64>, v: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
        let c = Coordinates {
            q: q.as_slice(),
            qd: v.as_slice(),
            qdd: qdd.as_slice(),
        };
        let d = &mut self.d;
        evaluate_at(self.sys, self.opts.contact, (&d.u, &d.ud), c, &mut d.eval);
        DVector::from_column_slice(&self.d.eval.residual)
    }

    /// Evaluates at the workspace's iterate (q, q̇, q̈); the residual is left in `self.d.eval`.
    fn evaluate_iterate(&mut self) {
        let d = &mut self.d;
        let c = Coordinates {
            q: d.scratch.q.as_slice(),
            qd: d.scratch.v.as_slice(),
            qdd: d.scratch.qdd.as_slice(),
        };
        evaluate_at(self.sys, self.opts.contact, (&d.u, &d.ud), c, &mut d.eval);
    }

    fn inputs_at(&mut self, t: f64) {
        (self.input)(t, &mut self.d.u, &mut self.d.ud, &mut self.d.udd);
    }

    /// q̈ at t = 0 from the equations at rest (zero when the inputs start at rest in equilibrium).
    fn initial_acceleration(&mut self) -> Result<(), SimulationError> {
        self.inputs_at(0.0);
        let (q, v) = (self.d.q.clone(), self.d.v.clone());
        let zero = DVector::zeros(q.len());
        let r0 = self.residual(&q, &v, &zero);
        let (m, c, _) = self.jacobians(&q, &v, &zero);
        // A series element's massless node has a first-order equation: its rate follows from the state
        // (C_bb ḋ = −r_b), not its acceleration, which the generalised-α update leaves free (it is 0).
        let nodes: Vec<usize> = (0..q.len())
            .filter(|&i| self.sys.model.dofs[i].is_node())
            .collect();
        let mut qdd = DVector::zeros(q.len());
        if !nodes.is_empty() {
            let cbb = DMatrix::from_fn(nodes.len(), nodes.len(), |i, j| c[(nodes[i], nodes[j])]);
            let rb = DVector::from_fn(nodes.len(), |i, _| -r0[nodes[i]]);
            let rate = cbb.lu().solve(&rb).ok_or(SimulationError::NonFinite(0.0))?;
            for (k, &i) in nodes.iter().enumerate() {
                self.d.v[i] += rate[k];
            }
        }
        let (q, v) = (self.d.q.clone(), self.d.v.clone());
        let r0 = self.residual(&q, &v, &zero);
        let bodies: Vec<usize> = (0..q.len()).filter(|i| !nodes.contains(i)).collect();
        let maa = DMatrix::from_fn(bodies.len(), bodies.len(), |i, j| m[(bodies[i], bodies[j])]);
        let ra = DVector::from_fn(bodies.len(), |i, _| -r0[bodies[i]]);
        let qa = maa.lu().solve(&ra).ok_or(SimulationError::NonFinite(0.0))?;
        for (k, &i) in bodies.iter().enumerate() {
            qdd[i] = qa[k];
        }
        self.d.qdd = qdd.clone();
        self.d.a = qdd;
        self.d.contacts = self.contact_state();
        Ok(())
    }

    /// (M, C, K) = ∂r/∂(q̈, q̇, q) at a state, exactly (dual numbers).
    fn jacobians(
        &self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = q.len();
        let mut mats = [
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        ];
        let u: Vec<Dual> = self.d.u.iter().map(|&x| Dual::new(x, 0.0)).collect();
        let ud: Vec<Dual> = self.d.ud.iter().map(|&x| Dual::new(x, 0.0)).collect();
        let mut out = Evaluation::default();
        for (which, mat) in mats.iter_mut().enumerate() {
            for j in 0..n {
                let seed = |x: &DVector<f64>, w: usize| -> Vec<Dual> {
                    x.iter()
                        .enumerate()
                        .map(|(i, &val)| Dual::new(val, (w == which && i == j) as u8 as f64))
                        .collect()
                };
                let (dq, dv, da) = (seed(q, 2), seed(v, 1), seed(qdd, 0));
                self.sys.evaluate(
                    Coordinates {
                        q: &dq,
                        qd: &dv,
                        qdd: &da,
                    },
                    InputMotion { u: &u, ud: &ud },
                    self.opts.contact,
                    &mut out,
                );
                for i in 0..n {
                    mat[(i, j)] = out.residual[i].du;
                }
            }
        }
        let [m, c, k] = mats;
        (m, c, k)
    }

    fn contact_state(&self) -> Vec<bool> {
        let mut out = Vec::new();
        self.contact_state_into(&mut out);
        out
    }

    /// Which couplings carry load (every bilateral one; a unilateral one while pressed).
    fn contact_state_into(&self, out: &mut Vec<bool>) {
        out.clear();
        out.extend(
            self.sys
                .model
                .couplings
                .iter()
                .zip(&self.d.eval.couplings)
                .map(|(c, s)| !c.unilateral || s.normal_force < 0.0),
        );
    }

    /// The Newton matrix M + b_v C + b_q K at the iterate, one column per dual evaluation: seeding
    /// q̈_j with 1, q̇_j with b_v and q_j with b_q gives its column j directly.
    fn iteration_matrix(&mut self, bv: f64, bq: f64) -> DMatrix<f64> {
        let w = &mut self.d.scratch;
        let n = w.qdd.len();
        for (d, x) in w.dual.iter_mut().zip([&w.q, &w.v, &w.qdd]) {
            for (di, &xi) in d.iter_mut().zip(x.iter()) {
                *di = Dual::new(xi, 0.0);
            }
        }
        for (d, x) in w.dual_u.iter_mut().zip([&self.d.u, &self.d.ud]) {
            for (di, &xi) in d.iter_mut().zip(x.iter()) {
                *di = Dual::new(xi, 0.0);
            }
        }
        let mut jac = DMatrix::zeros(n, n);
        for j in 0..n {
            w.dual[0][j].du = bq;
            w.dual[1][j].du = bv;
            w.dual[2][j].du = 1.0;
            self.sys.evaluate(
                Coordinates {
                    q: &w.dual[0],
                    qd: &w.dual[1],
                    qdd: &w.dual[2],
                },
                InputMotion {
                    u: &w.dual_u[0],
                    ud: &w.dual_u[1],
                },
                self.opts.contact,
                &mut w.dual_eval,
            );
            for (i, r) in w.dual_eval.residual.iter().enumerate() {
                jac[(i, j)] = r.du;
            }
            for d in &mut w.dual {
                d[j].du = 0.0;
            }
        }
        jac
    }

    /// A step to time t of length h; when Newton does not converge (typically a contact that opens and
    /// closes within the step, a kink Newton can cycle on), the step is redone as two half steps, down to
    /// h/2^MAX_SPLITS, so a rare contact event does not end a long run. The output times do not change.
    fn advance(&mut self, t: f64, h: f64) -> Result<(), SimulationError> {
        self.advance_split(t, h, 0)
    }

    fn advance_split(&mut self, t: f64, h: f64, depth: u32) -> Result<(), SimulationError> {
        match self.step(t, h) {
            Err(SimulationError::NotConverged { .. }) if depth < MAX_SPLITS => {
                self.d.lu = None;
                self.advance_split(t - 0.5 * h, 0.5 * h, depth + 1)?;
                self.advance_split(t, 0.5 * h, depth + 1)
            }
            other => other,
        }
    }

    /// One step to time t: Newton on the true acceleration q̈ₙ₊₁.
    fn step(&mut self, t: f64, h: f64) -> Result<(), SimulationError> {
        let c = self.c;
        self.inputs_at(t);
        // Parts of qₙ₊₁, vₙ₊₁ and aₙ₊₁ known from step n; q̈ₙ₊₁ enters with these gains.
        let a_gain = (1.0 - c.alpha_f) / (1.0 - c.alpha_m);
        let (bq, bv) = (h * h * c.beta * a_gain, h * c.gamma * a_gain);
        let w = &mut self.d.scratch;
        for i in 0..self.d.q.len() {
            let a_known = (self.d.qdd[i] * c.alpha_f - self.d.a[i] * c.alpha_m) / (1.0 - c.alpha_m);
            w.a_known[i] = a_known;
            w.q_known[i] = self.d.q[i]
                + self.d.v[i] * h
                + self.d.a[i] * (h * h * (0.5 - c.beta))
                + a_known * (h * h * c.beta);
            w.v_known[i] =
                self.d.v[i] + self.d.a[i] * (h * (1.0 - c.gamma)) + a_known * (h * c.gamma);
        }
        w.qdd.copy_from(&self.d.qdd);
        self.d.history.extrapolate(&mut w.qdd, h);
        let tol = self.opts.tolerance * self.weight();
        let mut last = f64::INFINITY;
        for iter in 0..self.opts.max_iterations {
            let w = &mut self.d.scratch;
            w.q.zip_zip_apply(&w.q_known, &w.qdd, |q, k, a| *q = k + a * bq);
            w.v.zip_zip_apply(&w.v_known, &w.qdd, |v, k, a| *v = k + a * bv);
            self.evaluate_iterate();
            let residual = &self.d.eval.residual;
            if !residual.iter().all(|r| r.is_finite()) {
                return Err(SimulationError::NonFinite(t));
            }
            let norm = residual.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
            let mut contacts = std::mem::take(&mut self.d.scratch.contacts);
            self.contact_state_into(&mut contacts);
            let switched = contacts != self.d.contacts;
            std::mem::swap(&mut self.d.contacts, &mut contacts);
            self.d.scratch.contacts = contacts;
            if norm <= tol && iter > 0 {
                break;
            }
            let slow = iter > 2 && norm > 0.25 * last;
            if self.d.lu.is_none()
                || switched
                || slow
                || self.d.since_refresh >= REFRESH_EVERY
                || self.d.stale_cost >= REFRESH_COST_PER_DOF * self.d.q.len()
                || self.d.lu_h != h
            {
                self.d.lu = Some(self.iteration_matrix(bv, bq).lu());
                self.d.lu_h = h;
                self.d.since_refresh = 0;
                self.d.stale_cost = 0;
            } else if iter > 0 {
                self.d.stale_cost += 1;
            }
            let w = &mut self.d.scratch;
            w.delta.copy_from_slice(&self.d.eval.residual);
            if !self
                .d
                .lu
                .as_ref()
                .is_some_and(|lu| lu.solve_mut(&mut w.delta))
            {
                return Err(SimulationError::NonFinite(t));
            }
            w.qdd -= &w.delta;
            last = norm;
            if iter + 1 == self.opts.max_iterations {
                return Err(SimulationError::NotConverged { t, residual: norm });
            }
        }
        self.d.since_refresh += 1;
        let w = &self.d.scratch;
        self.d
            .a
            .zip_zip_apply(&w.a_known, &w.qdd, |a, k, x| *a = k + x * a_gain);
        self.d.q.copy_from(&w.q);
        self.d.v.copy_from(&w.v);
        self.d.history.push(&mut self.d.qdd, h);
        self.d.qdd.copy_from(&w.qdd);
        Ok(())
    }

    /// The output sample at the current state into `out` (its vectors refilled in place). After a step
    /// `self.d.eval` already holds the evaluation at the converged state (the loop stops right after
    /// evaluating it); `fresh` re-evaluates (t = 0).
    fn sample_into(&mut self, t: f64, fresh: bool, out: &mut Sample) {
        let d = &mut self.d;
        if fresh {
            let c = Coordinates {
                q: d.q.as_slice(),
                qd: d.v.as_slice(),
                qdd: d.qdd.as_slice(),
            };
            evaluate_at(self.sys, self.opts.contact, (&d.u, &d.ud), c, &mut d.eval);
        }
        let e = &d.eval;
        out.t = t;
        for (v, from) in [
            (&mut out.q, d.q.as_slice()),
            (&mut out.qd, d.v.as_slice()),
            (&mut out.qdd, d.qdd.as_slice()),
            (&mut out.u, &d.u),
            (&mut out.ud, &d.ud),
            (&mut out.udd, &d.udd),
        ] {
            v.clear();
            v.extend_from_slice(from);
        }
        out.support_forces.clear();
        out.support_forces
            .extend(e.support_forces.iter().map(|f| to_array(*f)));
        out.coupling_forces.clear();
        out.coupling_forces
            .extend(e.couplings.iter().map(|c| [c.normal_force, c.shear_force]));
        out.sensor_accelerations.clear();
        out.sensor_accelerations
            .extend(self.sys.model.sensors.iter().map(|s| {
                let (_, _, a) = e.frames[s.at.body].point(s.at.point);
                [a.x(), a.z(), e.frames[s.at.body].alpha]
            }));
    }
}
