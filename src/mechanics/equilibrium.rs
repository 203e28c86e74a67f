//! Building a [`System`]: the couplings' free ends resolved, spring rest positions placed (relaxed in the
//! posture, or preloaded so the posture is the equilibrium: `preload: hold`) and the static equilibrium
//! solved (Newton with the exact tangent: `preload: free`).

use nalgebra::{DMatrix, DVector};

use super::dual::{seeded, Dual};
use super::evaluation::{Evaluation, InputMotion};
use super::forces::{ContactLaw, SpringSlot, SpringTerm};
use super::system::{ResolvedCoupling, ResolvedEnd, System};
use super::wrenches::tree_links;
use super::{spring_law, MechanicsError};
use crate::model::kinematics::{forward, levers, Coordinates, FrameMotion};
use crate::model::{CouplingEnd, Direction, Model, Preload};
use crate::planar::{to_array, Rot2};

/// The largest plausible spring deflection of a seated body (m): tissue compresses centimetres; a metre
/// is already beyond any body.
pub const MAX_PLAUSIBLE_DEFLECTION_M: f64 = 1.0;
/// The largest plausible joint-spring rotation (rad): half a turn.
pub const MAX_PLAUSIBLE_DEFLECTION_RAD: f64 = std::f64::consts::PI;

/// Newton iterations allowed for `preload: free`.
const MAX_NEWTON: usize = 100;

/// R(pitch) of every support frame whose channel cannot pitch (no pitch input drives it), else None.
fn fixed_rotations(model: &Model) -> Vec<Option<Rot2>> {
    let pitches = |channel: usize| {
        model
            .inputs
            .iter()
            .any(|i| i.channel == channel && i.direction == Direction::Pitch)
    };
    model
        .supports
        .iter()
        .map(|s| (!pitches(s.channel)).then(|| Rot2::new(s.frame.pitch)))
        .collect()
}

impl System {
    /// Resolves the model's couplings, places the spring rest positions and solves the static equilibrium.
    pub fn new(model: Model) -> Result<System, MechanicsError> {
        let tree = tree_links(&model, &levers(&model));
        let mut sys = System {
            joint_rest: Vec::new(),
            couplings: Vec::new(),
            tree,
            fixed_rotations: fixed_rotations(&model),
            frame_rotations: model.supports.iter().map(|s| s.frame.rotation()).collect(),
            b_pitch_rotations: model
                .couplings
                .iter()
                .map(|c| Rot2::new(c.b_pitch))
                .collect(),
            equilibrium: model.posture.clone(),
            model,
        };
        sys.joint_rest = sys
            .model
            .joint_springs
            .iter()
            .map(|s| sys.model.posture[s.dof])
            .collect();
        sys.resolve_couplings();
        match sys.model.preload {
            Preload::Hold => sys.hold_posture()?,
            Preload::Free => sys.equilibrium = sys.settle()?,
        }
        Ok(sys)
    }

    /// The same body and springs (rest positions kept) under another gravitational acceleration, settled
    /// into its new static equilibrium. Quasi-static vertical acceleration a of every support is
    /// equivalent to gravity g + a, so this gives the exact low-frequency limit of the apparent masses.
    pub fn with_gravity(&self, gravity: f64) -> Result<System, MechanicsError> {
        let mut sys = self.clone();
        sys.model.gravity = gravity;
        sys.equilibrium = sys.settle_from(&self.equilibrium)?;
        Ok(sys)
    }

    /// Body frames at the posture.
    fn posture_frames(&self) -> Vec<FrameMotion<f64>> {
        let z = vec![0.0; self.model.ndof()];
        let mut frames = Vec::new();
        forward(
            &self.model,
            Coordinates {
                q: &self.model.posture,
                qd: &z,
                qdd: &z,
            },
            &mut frames,
        );
        frames
    }

    /// Default `b` points (where a's point is in the posture) and relaxed rest deflections.
    fn resolve_couplings(&mut self) {
        let frames = self.posture_frames();
        let model = &self.model;
        self.couplings = model
            .couplings
            .iter()
            .map(|c| {
                let (pa, _, _) = frames[c.a.body].point(c.a.point);
                let end = match c.b {
                    CouplingEnd::Support { support, point } => {
                        let frame = model.supports[support].frame;
                        let local = point.unwrap_or_else(|| frame.apply_inverse(to_array(pa)));
                        ResolvedEnd::Support {
                            support,
                            point: local,
                        }
                    }
                    CouplingEnd::Body { body, point } => {
                        let frame = frames[body].pose();
                        let local = point.unwrap_or_else(|| frame.apply_inverse(to_array(pa)));
                        ResolvedEnd::Body { body, point: local }
                    }
                };
                ResolvedCoupling {
                    end,
                    rest: [0.0; 3],
                    series_rest: [0.0; 2],
                }
            })
            .collect();
        let state = self.static_evaluation(&self.model.posture.clone());
        for (c, s) in self.couplings.iter_mut().zip(&state.couplings) {
            c.rest = [s.normal_deflection, s.shear_deflection, s.pitch_deflection];
        }
    }

    /// The residual and forces at rest in configuration q (no motion, inputs at rest).
    pub fn static_evaluation(&self, q: &[f64]) -> Evaluation<f64> {
        let z = vec![0.0; self.model.ndof()];
        let zu = vec![0.0; self.model.inputs.len()];
        let mut out = Evaluation::default();
        self.evaluate(
            Coordinates { q, qd: &z, qdd: &z },
            InputMotion { u: &zu, ud: &zu },
            ContactLaw::Bilateral,
            &mut out,
        );
        out
    }

    /// Static residual at q and its exact Jacobian ∂r/∂q, with the springs (in [`System::spring_terms`]
    /// order) and the Jacobian of their deflections.
    fn static_tangent(
        &self,
        q: &[f64],
    ) -> (
        DVector<f64>,
        DMatrix<f64>,
        Vec<SpringTerm<f64>>,
        DMatrix<f64>,
    ) {
        let n = self.model.ndof();
        let z = vec![Dual::default(); n];
        let zu = vec![Dual::default(); self.model.inputs.len()];
        let mut out = Evaluation::default();
        let mut k = DMatrix::zeros(n, n);
        let mut r = DVector::zeros(n);
        let mut terms: Vec<SpringTerm<f64>> = Vec::new();
        let mut g = DMatrix::zeros(0, n);
        for j in 0..n {
            let qj = seeded(q, j);
            let c = Coordinates {
                q: &qj,
                qd: &z,
                qdd: &z,
            };
            self.evaluate(
                c,
                InputMotion { u: &zu, ud: &zu },
                ContactLaw::Bilateral,
                &mut out,
            );
            for i in 0..n {
                k[(i, j)] = out.residual[i].du;
                r[i] = out.residual[i].re;
            }
            let duals = self.spring_terms(c, &out);
            if j == 0 {
                g = DMatrix::zeros(duals.len(), n);
                terms = duals
                    .iter()
                    .map(|t| SpringTerm {
                        name: t.name.clone(),
                        slot: t.slot,
                        spring: t.spring,
                        deflection: t.deflection.re,
                        rate: t.rate.re,
                        rotation: t.rotation,
                        slip_force: t.slip_force,
                    })
                    .collect();
            }
            for (s, t) in duals.iter().enumerate() {
                g[(s, j)] = t.deflection.du;
            }
        }
        (r, k, terms, g)
    }

    /// The springs whose deflection at the equilibrium is beyond what a body can stretch: more than
    /// [`MAX_PLAUSIBLE_DEFLECTION_M`] for a translation or [`MAX_PLAUSIBLE_DEFLECTION_RAD`] for a rotation.
    /// Under `preload: hold` a spring far too soft for its share of the weight gets such a pre-stretch (a
    /// 1e-6 N/m contact carrying 700 N is stretched 7e8 m): the linear model is then exact for a body
    /// that cannot exist. Returns (spring, deflection, unit).
    pub fn implausible_deflections(&self) -> Vec<(String, f64, &'static str)> {
        let q = &self.equilibrium;
        let z = vec![0.0; q.len()];
        let eval = self.static_evaluation(q);
        self.spring_terms(Coordinates { q, qd: &z, qdd: &z }, &eval)
            .into_iter()
            .filter_map(|t| {
                let (limit, unit) = if t.rotation {
                    (MAX_PLAUSIBLE_DEFLECTION_RAD, "rad")
                } else {
                    (MAX_PLAUSIBLE_DEFLECTION_M, "m")
                };
                (t.deflection.abs() > limit).then_some((t.name, t.deflection, unit))
            })
            .collect()
    }

    /// `preload: hold`. The body, springs relaxed in the posture, would sag by Δ under gravity; solving
    /// that elastic problem with the springs' own stiffness at the posture geometry, K_s Δ = −r(q₀), gives
    /// the share each spring carries (k·∂δ/∂q·Δ). The rest positions are then moved so the springs carry
    /// exactly that in the posture, which makes the posture the equilibrium (to round-off).
    /// `preload: hold`: places the preloads, then refines them on what is left of the residual (an
    /// ill-conditioned share problem, e.g. a soft spring in series with a stiff one, leaves ~1e-6 of the
    /// weight after one solve; each refinement solves the same linear problem for the remainder).
    fn hold_posture(&mut self) -> Result<(), MechanicsError> {
        let scale = self.model.total_mass() * self.model.gravity.max(1.0);
        for _ in 0..4 {
            self.place_preloads()?;
            // One plain evaluation checks what is left (the tangent is only needed to place more).
            let r = self.static_evaluation(&self.model.posture).residual;
            if r.iter().fold(0.0f64, |m, x| m.max(x.abs())) <= 1e-11 * scale {
                break;
            }
        }
        Ok(())
    }

    fn place_preloads(&mut self) -> Result<(), MechanicsError> {
        let q0 = self.model.posture.clone();
        let (r, _, terms, g) = self.static_tangent(&q0);
        // Springs marked `preload: false` take no share: they stay out of the elastic problem. A series
        // element follows its parent's flag.
        let preloaded = |t: &SpringTerm<f64>| match t.slot {
            SpringSlot::Series(c, k) => {
                [
                    self.model.couplings[c].normal,
                    self.model.couplings[c].shear,
                ][k]
                    .preload
            }
            _ => t.spring.preload,
        };
        let k = DMatrix::from_diagonal(&DVector::from_vec(
            terms
                .iter()
                .map(|t| {
                    if preloaded(t) {
                        t.spring.stiffness
                    } else {
                        0.0
                    }
                })
                .collect(),
        ));
        let mut ks = g.transpose() * &k * &g;
        // Controller states carry no weight (their controllers are silent in the posture): a unit
        // stiffness keeps them at 0 in the elastic problem.
        for (j, dof) in self.model.dofs.iter().enumerate() {
            if matches!(dof.kind, crate::model::DofKind::Control { .. }) {
                ks[(j, j)] += 1.0;
            }
        }
        let adjusted = self.adjusted_coordinates();
        let (held, rhs) = hold(&ks, &(-&r), &adjusted);
        let delta = self.solve_supported(&held, &rhs)?;
        let e = &g * &delta;
        // What an adjusted spring's coordinate still needs once the others carry their shares.
        let reaction = -&r - &ks * &delta;
        // Each spring carries k₀·∇δ·Δ (k₀ its stiffness at zero deflection); a nonlinear law reaches that
        // force at another deflection, found by inverting it.
        let model = &self.model;
        let mut joint_rest = self.joint_rest.clone();
        let mut couplings = self.couplings.clone();
        for (t, share) in terms.iter().zip(e.iter()) {
            let held = match t.slot {
                SpringSlot::Joint(s) => adjusted.iter().find(|(a, _)| *a == s).map(|&(_, j)| j),
                _ => None,
            };
            if held.is_none() && (t.spring.stiffness == 0.0 || !preloaded(t)) {
                continue;
            }
            let force = match held {
                Some(j) => reaction[j],
                None => t.spring.stiffness * share,
            };
            let d = spring_law::deflection_for(model, &t.spring, force).ok_or_else(|| {
                MechanicsError::PreloadBeyondLaw {
                    spring: t.name.clone(),
                    force,
                }
            })?;
            match t.slot {
                SpringSlot::Joint(s) => joint_rest[s] -= d,
                SpringSlot::Coupling(c, k) => couplings[c].rest[k] -= d,
                // The chain's rest moves by both elements' deflections; the node's by its partner's.
                SpringSlot::Series(c, k) => {
                    couplings[c].rest[k] -= d;
                    couplings[c].series_rest[k] -= d;
                }
            }
        }
        self.joint_rest = joint_rest;
        self.couplings = couplings;
        self.equilibrium = q0;
        Ok(())
    }

    /// The adjusted joint springs (their index, their coordinate), held in the share problem by [`hold`].
    fn adjusted_coordinates(&self) -> Vec<(usize, usize)> {
        self.model
            .adjusted_springs
            .iter()
            .map(|&s| (s, self.model.joint_springs[s].dof))
            .collect()
    }

    /// `preload: free`: Newton iterations from the posture with the exact tangent, halving the step while
    /// it does not reduce the residual.
    fn settle(&self) -> Result<Vec<f64>, MechanicsError> {
        self.settle_from(&self.model.posture)
    }

    fn settle_from(&self, start: &[f64]) -> Result<Vec<f64>, MechanicsError> {
        let mut q = DVector::from_column_slice(start);
        let scale = self.model.total_mass() * self.model.gravity.max(1.0);
        let tol = 1e-10 * scale;
        let mut last = f64::INFINITY;
        for _ in 0..MAX_NEWTON {
            let (r, k, _, _) = self.static_tangent(q.as_slice());
            let norm = r.amax();
            last = norm;
            if norm <= tol {
                return Ok(q.as_slice().to_vec());
            }
            let step = self.solve_supported(&k, &(-&r))?;
            let mut t = 1.0;
            loop {
                let trial = &q + &step * t;
                let rn =
                    DVector::from_vec(self.static_evaluation(trial.as_slice()).residual).amax();
                if rn < norm || t < 1e-6 {
                    q = trial;
                    break;
                }
                t *= 0.5;
            }
        }
        Err(MechanicsError::NotConverged {
            iterations: MAX_NEWTON,
            residual: last,
        })
    }

    /// Solves K x = b, or explains which coordinates nothing holds when K is singular.
    fn solve_supported(
        &self,
        k: &DMatrix<f64>,
        b: &DVector<f64>,
    ) -> Result<DVector<f64>, MechanicsError> {
        // Models built in code (fits, variants) bypass the loader's checks: never hand nalgebra's SVD a
        // non-finite or empty matrix (it would not terminate or would panic).
        if k.nrows() == 0 || !k.iter().chain(b.iter()).all(|x| x.is_finite()) {
            return Err(MechanicsError::NonFinite);
        }
        let svd = nalgebra::SVD::try_new(k.clone(), true, true, f64::EPSILON, 10_000)
            .ok_or(MechanicsError::NonFinite)?;
        let smax = svd.singular_values.max();
        let tol = smax * 1e-12;
        if let Some((i, _)) = svd
            .singular_values
            .iter()
            .enumerate()
            .find(|(_, s)| **s <= tol)
        {
            let v = svd
                .v_t
                .as_ref()
                .map(|vt| vt.row(i).transpose())
                .unwrap_or_else(|| DVector::zeros(k.ncols()));
            let vmax = v.amax();
            let free: Vec<String> = (0..v.len())
                .filter(|&j| v[j].abs() > 0.1 * vmax)
                .map(|j| self.model.dofs[j].name.clone())
                .collect();
            return Err(MechanicsError::Unsupported { dofs: free });
        }
        svd.solve(b, tol)
            .map_err(|_| MechanicsError::Unsupported { dofs: vec![] })
    }
}

/// The share problem `ks` Δ = `rhs` with the coordinates of `adjusted` held (their row and column
/// replaced by a diagonal entry, their right-hand side 0), so it solves Δ = 0 there and the others as if
/// those springs were rigid.
fn hold(
    ks: &DMatrix<f64>,
    rhs: &DVector<f64>,
    adjusted: &[(usize, usize)],
) -> (DMatrix<f64>, DVector<f64>) {
    let (mut k, mut b) = (ks.clone(), rhs.clone());
    for &(_, j) in adjusted {
        k.row_mut(j).fill(0.0);
        k.column_mut(j).fill(0.0);
        k[(j, j)] = ks[(j, j)].abs().max(1.0);
        b[j] = 0.0;
    }
    (k, b)
}
