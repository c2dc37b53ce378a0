//! The parameters as numbers of the scalar type a computation runs in.
//!
//! Every force law and vector field reads its parameters from a [`Coefs`], not from the
//! `f64` record [`Params`]: with `D = f64` the two are the same numbers, and with a dual
//! number one entry can carry a derivative direction, so that ∂f/∂p of the very same code
//! is exact (forward-mode AD), for p any field of `Params` or the rotary speed ω. Constant
//! entries of a num-dual type carry no derivative storage, so the values and the Jacobians
//! in z cost what they did with `f64` parameters.

use super::Params;
use super::forces::Scalar;
use num_dual::Dual64;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// What a parameter can be: a number (`f64`), or a first-order dual number (`Dual64`) when
/// a derivative with respect to it is taken.
pub trait Coef:
    Copy
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + Neg<Output = Self>
{
}
impl Coef for f64 {}
impl Coef for Dual64 {}

/// A state scalar that combines with parameters of type `P`. With `P = f64` (the values,
/// and the Jacobians in z) the parameters stay plain numbers in every operation, as
/// before they could be differentiated; with `P = D = Dual64` they carry their derivative.
pub trait Mixed<P: Coef>:
    Scalar
    + Add<P, Output = Self>
    + Sub<P, Output = Self>
    + Mul<P, Output = Self>
    + Div<P, Output = Self>
{
    /// A parameter as a state scalar.
    fn lift(p: P) -> Self;
}

impl<D: Scalar> Mixed<f64> for D {
    fn lift(p: f64) -> D {
        D::from(p)
    }
}

impl Mixed<Dual64> for Dual64 {
    fn lift(p: Dual64) -> Dual64 {
        p
    }
}

/// The names of the parameters that can be differentiated with respect to, in the order of
/// [`Coefs`]: the YAML names of `Params` (as in `ParamValues::fields`), then `omega`.
pub const PARAM_NAMES: [&str; 17] = [
    "m", "c", "k", "m_f", "D", "R", "R_b", "k_b", "c_b", "mu_b", "B1", "B2", "J", "k_phi", "T0",
    "delta", "omega",
];

/// A parameter of the model selected by name: a field of `Params` or ω.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Param(usize);

impl Param {
    /// The rotary-table speed ω.
    pub const OMEGA: Param = Param(16);

    /// The parameter of this name (`omega` or a YAML name of `Params`).
    pub fn parse(name: &str) -> Result<Param, String> {
        PARAM_NAMES
            .iter()
            .position(|&n| n == name)
            .map(Param)
            .ok_or_else(|| {
                format!(
                    "unknown parameter `{name}`: expected one of {}",
                    PARAM_NAMES.join(", ")
                )
            })
    }

    /// Its name, as [`Param::parse`] reads it.
    pub fn name(self) -> &'static str {
        PARAM_NAMES[self.0]
    }

    /// Its position in [`Coefs::values`].
    pub fn index(self) -> usize {
        self.0
    }
}

/// The parameters of the model and ω in a scalar type `D` (field names as in
/// `ParamValues`).
#[derive(Clone, Copy, Debug)]
pub struct Coefs<D> {
    pub m: D,
    pub c: D,
    pub k: D,
    pub m_f: D,
    pub d: D,
    pub r: D,
    pub r_b: D,
    pub k_b: D,
    pub c_b: D,
    pub mu_b: D,
    pub b1: D,
    pub b2: D,
    pub j: D,
    pub k_phi: D,
    pub t0: D,
    pub delta: D,
    pub omega: D,
}

impl<D: Coef> Coefs<D> {
    /// The parameters and ω as constants of type `D` (field by field: this runs at every
    /// evaluation of a vector field).
    #[inline(always)]
    pub fn of(p: &Params, omega: f64) -> Self {
        let c = D::from;
        Coefs {
            m: c(p.m),
            c: c(p.c),
            k: c(p.k),
            m_f: c(p.m_f),
            d: c(p.d),
            r: c(p.r),
            r_b: c(p.r_b),
            k_b: c(p.k_b),
            c_b: c(p.c_b),
            mu_b: c(p.mu_b),
            b1: c(p.b1),
            b2: c(p.b2),
            j: c(p.j),
            k_phi: c(p.k_phi),
            t0: c(p.t0),
            delta: c(p.delta),
            omega: c(omega),
        }
    }

    /// The entry of a parameter.
    pub fn entry_mut(&mut self, param: Param) -> &mut D {
        match param.index() {
            0 => &mut self.m,
            1 => &mut self.c,
            2 => &mut self.k,
            3 => &mut self.m_f,
            4 => &mut self.d,
            5 => &mut self.r,
            6 => &mut self.r_b,
            7 => &mut self.k_b,
            8 => &mut self.c_b,
            9 => &mut self.mu_b,
            10 => &mut self.b1,
            11 => &mut self.b2,
            12 => &mut self.j,
            13 => &mut self.k_phi,
            14 => &mut self.t0,
            15 => &mut self.delta,
            _ => &mut self.omega,
        }
    }

    /// Clearance R_c = R_b − R.
    pub fn clearance(&self) -> D {
        self.r_b - self.r
    }

    /// Total lateral mass m_a = m + m_f.
    pub fn m_a(&self) -> D {
        self.m + self.m_f
    }
}

impl Coefs<Dual64> {
    /// The parameters and ω with `param` made the variable of a first-order dual number
    /// (derivative 1 with respect to it, 0 for every other entry).
    pub fn seeded(p: &Params, omega: f64, param: Param) -> Self {
        let mut c: Coefs<Dual64> = Coefs::of(p, omega);
        c.entry_mut(param).eps = 1.0;
        c
    }
}

/// The values of `p` and ω in the order of [`PARAM_NAMES`].
pub fn values(p: &Params, omega: f64) -> [f64; 17] {
    let f = p.fields();
    std::array::from_fn(|i| if i < 16 { f[i].1 } else { omega })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_are_those_of_the_parameter_record_then_omega() {
        let fields = Params::leine2002().fields();
        for (i, (name, _)) in fields.iter().enumerate() {
            assert_eq!(PARAM_NAMES[i], *name);
            assert_eq!(Param::parse(name).unwrap().index(), i);
        }
        assert_eq!(Param::parse("omega"), Ok(Param::OMEGA));
        assert!(Param::parse("mu").unwrap_err().contains("mu_b"));
    }

    #[test]
    fn a_seeded_entry_carries_the_only_derivative() {
        let p = Params::leine2002();
        for (i, value) in values(&p, 3.0).into_iter().enumerate() {
            let param = Param(i);
            let mut c = Coefs::seeded(&p, 3.0, param);
            assert_eq!(
                (c.entry_mut(param).re, c.entry_mut(param).eps),
                (value, 1.0)
            );
            let total: f64 = (0..17).map(|j| c.entry_mut(Param(j)).eps).sum();
            assert_eq!(total, 1.0, "only {} is seeded", param.name());
        }
    }
}
