//! Why a model has no static equilibrium.

/// Why a model has no static equilibrium.
#[derive(Debug, Clone, thiserror::Error)]
pub enum MechanicsError {
    /// Some coordinates are held by nothing (no spring or coupling resists them).
    #[error("the body is not supported: nothing holds {}", if dofs.is_empty() { "some coordinates".to_string() } else { dofs.join(", ") })]
    Unsupported {
        /// The coordinates involved in the unsupported motion.
        dofs: Vec<String>,
    },
    /// The stiffness or loads are not finite numbers, or there is nothing to solve.
    #[error("the static problem has non-finite stiffness or loads, or no coordinates (check the model's numbers)")]
    NonFinite,
    /// A nonlinear spring cannot carry the preload `preload: hold` asks of it.
    #[error("spring `{spring}` cannot carry its share of the weight ({force:.1} N or N·m): its law never reaches that force (a softening spring past its peak?)")]
    PreloadBeyondLaw {
        /// The spring (joint or coupling name, with `.normal`/`.shear`).
        spring: String,
        /// The force asked of it.
        force: f64,
    },
    /// Newton's method did not converge for `preload: free`.
    #[error("static equilibrium not found after {iterations} Newton iterations (residual {residual:.3e} N); the body may be too soft to carry its weight in this posture (try `preload: hold`)")]
    NotConverged {
        /// Iterations made.
        iterations: usize,
        /// Largest residual left (N or N·m).
        residual: f64,
    },
}
