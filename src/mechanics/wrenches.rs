//! Generalised forces of body wrenches in one backward pass over the tree (O(n), not O(n·depth)).
//!
//! A force F at a point p of body b and a moment M on it do the virtual work F·∂p/∂q_j + M·∂θ/∂q_j on
//! every coordinate j between b and the root. Instead of projecting every force on every such coordinate,
//! each body collects the forces applied to it as one wrench (the force sum, and the moment about its
//! frame origin O_b: τ = perp(p − O_b)·F + M, since ∂p/∂θ = perp(p − O)), and the pass from the leaves up
//! hands each subtree's wrench to the parent (shifting the moment to the parent's origin). A coordinate then
//! sees exactly its own body's subtree wrench: a revolute joint its moment about the joint (O_b), a
//! prismatic joint the force along its axis, the root's translations the force's components.

use nalgebra::Vector2;

use crate::model::kinematics::{FrameMotion, Lever};
use crate::model::{Attachment, Model};
use crate::planar::{constant, perp, Real};

/// The forces on one body in the residual's sign (what the equations of motion subtract from the
/// inertia terms is already folded in), reduced to its frame origin.
#[derive(Debug, Clone, Copy)]
pub struct BodyWrench<T: Real> {
    /// Sum of the forces (N, seat frame).
    pub force: Vector2<T>,
    /// Moment about the body's frame origin (N·m, about +y).
    pub moment: T,
}

impl<T: Real> BodyWrench<T> {
    /// No force.
    pub fn zero() -> Self {
        BodyWrench {
            force: Vector2::zeros(),
            moment: T::zero(),
        }
    }
}

/// A body's place in the tree for the backward pass: its parent and the coordinates of its own joint
/// (one for a joint, up to three for a root).
#[derive(Debug, Clone)]
pub struct TreeLink {
    /// The parent body (None for a root).
    pub parent: Option<usize>,
    /// (coordinate, how it moves the body's subtree) of the body's own joint.
    pub own: Vec<(usize, Lever)>,
}

/// Every body's [`TreeLink`], from the per-body lever lists of [`crate::model::kinematics::levers`]: a
/// joint body's own coordinate is the last of its list (the list is its parent's plus its own).
pub fn tree_links(model: &Model, levers: &[Vec<(usize, Lever)>]) -> Vec<TreeLink> {
    model
        .bodies
        .iter()
        .zip(levers)
        .map(|(body, l)| match body.attachment {
            Attachment::Root(_) => TreeLink {
                parent: None,
                own: l.clone(),
            },
            Attachment::Joint { parent, .. } => TreeLink {
                parent: Some(parent),
                own: l.last().copied().into_iter().collect(),
            },
        })
        .collect()
}

/// Adds the force `f` at the world point `p` of body `b`, and the moment `m` on it, to `wrenches[b]`.
pub fn add<T: Real>(
    wrenches: &mut [BodyWrench<T>],
    frames: &[FrameMotion<T>],
    b: usize,
    p: Vector2<T>,
    f: Vector2<T>,
    m: T,
) {
    let w = &mut wrenches[b];
    w.force += f;
    w.moment += perp(p - frames[b].p).dot(&f) + m;
}

/// Adds every body's subtree wrench to the residual entries of its own coordinates, leaves first
/// (bodies are stored parents first). `wrenches` is consumed: each entry ends as its subtree's sum.
pub fn project<T: Real>(
    tree: &[TreeLink],
    frames: &[FrameMotion<T>],
    wrenches: &mut [BodyWrench<T>],
    residual: &mut [T],
) {
    for b in (0..tree.len()).rev() {
        let w = wrenches[b];
        for &(j, lever) in &tree[b].own {
            residual[j] += match lever {
                Lever::Translation(d) => constant(d).dot(&w.force),
                Lever::Rotation { sign, .. } => w.moment * T::cst(sign),
                Lever::Slide { body } => frames[body].axis.dot(&w.force),
            };
        }
        if let Some(p) = tree[b].parent {
            let shift = perp(frames[b].p - frames[p].p).dot(&w.force);
            let up = &mut wrenches[p];
            up.force += w.force;
            up.moment += w.moment + shift;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::{forward, levers, partial, Coordinates};

    /// A small deterministic generator of numbers in [−1, 1) (no random crate in the library).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The backward pass gives every coordinate the virtual work of every force on every body it moves,
    /// as the direct projection F·∂p/∂q_j + M·∂θ/∂q_j over each body's lever list does, to round-off: on
    /// random states and random wrenches of chain14, occupant postures (revolute and prismatic joints)
    /// and a vehicle assembly.
    #[test]
    fn backward_pass_equals_the_projection_on_every_lever() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut rng = Lcg(7);
        for rel in [
            "benches/data/chain14.yaml",
            "postures/normal-backrest-20.yaml",
            "postures/driving-hands-wheel.yaml",
            "postures/vehicles/half-car-suspended-seat-normal-backrest-20.yaml",
        ] {
            let model = Model::load(root.join(rel)).expect("posture loads");
            let n = model.ndof();
            let q: Vec<f64> = model.posture.iter().map(|x| x + 0.1 * rng.next()).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.next()).collect();
            let mut frames = Vec::new();
            forward(
                &model,
                Coordinates {
                    q: &q,
                    qd: &qd,
                    qdd: &qd,
                },
                &mut frames,
            );
            let (lever_lists, nb) = (levers(&model), model.bodies.len());
            let tree = tree_links(&model, &lever_lists);
            let mut wrenches = vec![BodyWrench::zero(); nb];
            let mut direct = vec![0.0; n];
            for (b, list) in lever_lists.iter().enumerate() {
                for _ in 0..3 {
                    let p = frames[b].p + Vector2::new(rng.next(), rng.next());
                    let f = Vector2::new(100.0 * rng.next(), 100.0 * rng.next());
                    let m = 10.0 * rng.next();
                    add(&mut wrenches, &frames, b, p, f, m);
                    for &(j, lever) in list {
                        let (jp, jt) = partial(lever, p, &frames);
                        direct[j] += f.dot(&jp) + m * jt;
                    }
                }
            }
            let mut passed = vec![0.0; n];
            project(&tree, &frames, &mut wrenches, &mut passed);
            let scale = direct.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
            for j in 0..n {
                assert!(
                    (passed[j] - direct[j]).abs() <= 1e-12 * scale,
                    "{rel}: coordinate {j}: {} vs {}",
                    passed[j],
                    direct[j]
                );
            }
        }
    }
}
