//! Forward-mode dual numbers: the linearisation differentiates the very equations the time integrator
//! solves, exactly (to round-off), instead of by finite differences.
//!
//! [`Real`] (defined in [`crate::planar`], re-exported here) is the scalar the mechanics is written
//! against; `f64` evaluates, [`Dual`] evaluates and differentiates along one seeded direction at the same
//! time.

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

pub use crate::planar::Real;

/// A dual number `re + du·ε` with ε² = 0: `du` carries the derivative along the seeded direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual {
    /// Value.
    pub re: f64,
    /// Derivative.
    pub du: f64,
}

impl Dual {
    /// A variable seeded with derivative `du` (1 for the direction being differentiated, 0 otherwise).
    pub fn new(re: f64, du: f64) -> Self {
        Dual { re, du }
    }
}

/// `values` as duals seeded along coordinate `j` (derivative 1 there, 0 elsewhere).
pub fn seeded(values: &[f64], j: usize) -> Vec<Dual> {
    values
        .iter()
        .enumerate()
        .map(|(i, &v)| Dual::new(v, (i == j) as u8 as f64))
        .collect()
}

impl Real for Dual {
    fn cst(v: f64) -> Self {
        Dual { re: v, du: 0.0 }
    }
    fn value(self) -> f64 {
        self.re
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = crate::planar::sin_cos(self.re);
        (
            Dual {
                re: s,
                du: c * self.du,
            },
            Dual {
                re: c,
                du: -s * self.du,
            },
        )
    }
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        Dual {
            re: t,
            du: (1.0 - t * t) * self.du,
        }
    }
}

impl num_traits::Zero for Dual {
    fn zero() -> Self {
        Dual::default()
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.du == 0.0
    }
}

impl num_traits::One for Dual {
    fn one() -> Self {
        Dual { re: 1.0, du: 0.0 }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            re: self.re - o.re,
            du: self.du - o.du,
        }
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            re: self.re * o.re,
            du: self.du * o.re + self.re * o.du,
        }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual {
            re: self.re / o.re,
            du: (self.du * o.re - self.re * o.du) / (o.re * o.re),
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
}

macro_rules! assign_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Dual {
            fn $f(&mut self, o: Dual) {
                *self = *self $op o;
            }
        }
    };
}
assign_op!(AddAssign, add_assign, +);
assign_op!(SubAssign, sub_assign, -);
assign_op!(MulAssign, mul_assign, *);
assign_op!(DivAssign, div_assign, /);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_products_quotients_and_trigonometry_are_exact() {
        let x = Dual::new(0.7, 1.0);
        let f = x * x.sin_cos().0 / (Dual::cst(1.0) + x);
        let (s, c) = 0.7f64.sin_cos();
        let expected = ((s + 0.7 * c) * 1.7 - 0.7 * s) / (1.7 * 1.7);
        assert!((f.du - expected).abs() < 1e-15);
    }
}
