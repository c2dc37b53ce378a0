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

impl<D: Scalar> Coefs<D> {
    /// From the values in the order of [`PARAM_NAMES`].
    pub fn from_values(v: [D; 17]) -> Self {
        let [
            m,
            c,
            k,
            m_f,
            d,
            r,
            r_b,
            k_b,
            c_b,
            mu_b,
            b1,
            b2,
            j,
            k_phi,
            t0,
            delta,
            omega,
        ] = v;
        Coefs {
            m,
            c,
            k,
            m_f,
            d,
            r,
            r_b,
            k_b,
            c_b,
            mu_b,
            b1,
            b2,
            j,
            k_phi,
            t0,
            delta,
            omega,
        }
    }

    /// The parameters and ω as constants of type `D`.
    pub fn of(p: &Params, omega: f64) -> Self {
        Self::from_values(values(p, omega).map(D::from))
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
        let mut v = values(p, omega).map(Dual64::from);
        v[param.index()].eps = 1.0;
        Coefs::from_values(v)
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
        let c = Coefs::seeded(&Params::leine2002(), 3.0, Param::parse("mu_b").unwrap());
        assert_eq!((c.mu_b.re, c.mu_b.eps), (0.5, 1.0));
        assert_eq!((c.omega.re, c.omega.eps), (3.0, 0.0));
        assert_eq!(c.k_b.eps, 0.0);
    }
}
