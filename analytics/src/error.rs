//! Why a closed form has no value for a parameter set.
//!
//! The formulas are plain algebra, so they fail in few ways: a denominator that the
//! derivation divides by is not positive (or vanishes), a square root would be taken of a
//! negative number, or the equilibrium the formula describes violates one of its own
//! conditions (no contact, or a friction force the wall cannot supply). Each way is one
//! variant with the quantity that failed and its value, so that a table can show *why*
//! a value is missing and a test can assert it.

use std::fmt;

/// A closed form that is undefined for the given parameters, and why.
#[derive(Clone, Debug, PartialEq)]
pub enum Undefined {
    /// A denominator (or another quantity the formula needs positive) is ≤ 0 or NaN.
    NotPositive {
        /// The quantity, written as in the paper.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A denominator that may have either sign is zero (or NaN).
    Vanishes {
        /// The quantity, written as in the paper.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A square root of a negative number (or NaN): the equation has no real root.
    NoRealRoot {
        /// The radicand (discriminant), written as in the paper.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// Pure rolling condition 2 fails: the wall pushes no more, F_bN ≤ 0.
    NoContact {
        /// F_bN = k_b (r_p − R_c).
        f_bn: f64,
    },
    /// Pure rolling condition 3 fails: the friction the rolling needs exceeds μ_b F_bN.
    Slips {
        /// |F_bT| that rolling needs.
        f_bt: f64,
        /// μ_b F_bN, the most the wall can supply.
        limit: f64,
    },
}

impl fmt::Display for Undefined {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Undefined::NotPositive { what, value } => {
                write!(f, "denominator <= 0: {what} = {value} is not > 0")
            }
            Undefined::Vanishes { what, value } => {
                write!(f, "denominator = 0: {what} = {value}")
            }
            Undefined::NoRealRoot { what, value } => {
                write!(f, "no real root: {what} = {value} < 0")
            }
            Undefined::NoContact { f_bn } => write!(
                f,
                "no contact: F_bN = k_b (r_p - R_c) = {f_bn} is not > 0 (pure rolling condition 2)"
            ),
            Undefined::Slips { f_bt, limit } => write!(
                f,
                "slipping: |F_bT| = {f_bt} exceeds mu_b F_bN = {limit} (pure rolling condition 3)"
            ),
        }
    }
}

impl std::error::Error for Undefined {}

/// `Ok(x)` if x > 0, else [`Undefined::NotPositive`]. The SymPy proof reads it as `x`.
pub(crate) fn positive(x: f64, what: &'static str) -> Result<f64, Undefined> {
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Undefined::NotPositive { what, value: x })
    }
}

/// `Ok(x)` if x ≠ 0 (and not NaN), else [`Undefined::Vanishes`]. The proof reads it as `x`.
pub(crate) fn nonzero(x: f64, what: &'static str) -> Result<f64, Undefined> {
    if x != 0.0 && !x.is_nan() {
        Ok(x)
    } else {
        Err(Undefined::Vanishes { what, value: x })
    }
}

/// `Ok(√x)` if x ≥ 0, else [`Undefined::NoRealRoot`]. The proof reads it as `sqrt(x)`.
pub(crate) fn sqrt_of(x: f64, what: &'static str) -> Result<f64, Undefined> {
    if x >= 0.0 {
        Ok(x.sqrt())
    } else {
        Err(Undefined::NoRealRoot { what, value: x })
    }
}
