//! The named choices of the command line, as clap value enums mapped onto the library's own types (the
//! library does not depend on clap). Each variant's doc comment is its `--help` text.

use seatdyn::analysis::Method;
use seatdyn::mechanics::ContactLaw;

/// `frf --method`: how the linear FRF is evaluated.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// Modal unless the eigenbasis is ill-conditioned, then direct.
    Auto,
    /// Modal superposition over the state-space modes.
    Modal,
    /// A complex linear solve per frequency.
    Direct,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Auto => Method::Auto,
            MethodArg::Modal => Method::Modal,
            MethodArg::Direct => Method::Direct,
        }
    }
}

/// `simulate --contact`: whether unilateral couplings may lift off.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactArg {
    /// Unilateral contacts lift off: their normal force never pulls.
    Unilateral,
    /// Contacts stay closed: the normal force may pull (as in the linear analyses).
    Bilateral,
}

impl From<ContactArg> for ContactLaw {
    fn from(c: ContactArg) -> ContactLaw {
        match c {
            ContactArg::Unilateral => ContactLaw::Unilateral,
            ContactArg::Bilateral => ContactLaw::Bilateral,
        }
    }
}

/// `simulate --engine`: which time integrator runs the body.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Engine {
    /// The project's own integrator (generalised-α, Newton with the exact Jacobian).
    Seatdyn,
    /// rapier3d, an independent cross-check (bilateral joints, unilateral couplings, 8 substeps).
    Rapier,
}
