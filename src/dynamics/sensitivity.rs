//! Parameter sensitivities ∂z(t)/∂p, carried with the fundamental matrix Φ(t, t0).
//!
//! Between events they follow the forward sensitivity equations ṡ = J(z) s + ∂f/∂p, with
//! ∂f/∂p exact by forward-mode AD: the field is evaluated once per parameter with that
//! parameter a first-order dual number (see [`crate::model::Coefs`]). In a sliding mode
//! the closure (the equivalent T_f and F_bT) is solved in the same dual numbers, so its
//! dependence on the parameter is in ∂f/∂p too. At an event the sensitivity jumps by the
//! saltation matrix and by the part that comes from the event time's dependence on p
//! (see [`super::saltation::sensitivity_jump`]).
//!
//! The columns live in fixed arrays, so carrying them allocates nothing. Inside the
//! integrator the arrays are as long as the parameters asked for (a const generic, zero for
//! a plain Φ run, see [`super::rk::Tangent`]); the results are padded to [`MAX_PARAMS`].

use super::filippov::Filippov;
use super::mode::{Mode, Surface};
use crate::model::{Coefs, Form, Param};
use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;

/// The most parameters one run carries sensitivities for.
pub const MAX_PARAMS: usize = 8;

/// ∂z/∂p, one column per parameter of a [`ParamSet`] (the columns past its length unused).
pub type Columns<const N: usize> = [SVector<f64, N>; MAX_PARAMS];

/// The parameters a run differentiates with respect to (at most [`MAX_PARAMS`], no
/// repeats).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamSet {
    items: [Param; MAX_PARAMS],
    len: usize,
}

impl Default for ParamSet {
    fn default() -> Self {
        ParamSet::EMPTY
    }
}

impl ParamSet {
    /// No parameters: Φ alone (or nothing) is carried.
    pub const EMPTY: ParamSet = ParamSet {
        items: [Param::OMEGA; MAX_PARAMS],
        len: 0,
    };

    /// A set of the given parameters, in order.
    pub fn new(params: &[Param]) -> Result<ParamSet, String> {
        if params.len() > MAX_PARAMS {
            return Err(format!(
                "{} parameters asked for; at most {MAX_PARAMS} sensitivities are carried at once",
                params.len()
            ));
        }
        let mut set = ParamSet::EMPTY;
        for &p in params {
            if set.as_slice().contains(&p) {
                return Err(format!("parameter `{}` named twice", p.name()));
            }
            set.items[set.len] = p;
            set.len += 1;
        }
        Ok(set)
    }

    /// The set named by a comma-separated list, e.g. `omega,mu_b`.
    pub fn parse(list: &str) -> Result<ParamSet, String> {
        let params = list
            .split(',')
            .map(|s| Param::parse(s.trim()))
            .collect::<Result<Vec<_>, _>>()?;
        ParamSet::new(&params)
    }

    /// The parameters, in order.
    pub fn as_slice(&self) -> &[Param] {
        &self.items[..self.len]
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The sensitivities at the end of a run, by parameter.
#[derive(Clone, Copy, Debug)]
pub struct Sensitivity<const N: usize> {
    pub params: ParamSet,
    pub columns: Columns<N>,
}

impl<const N: usize> Sensitivity<N> {
    /// ∂z/∂p for `param`, if it was carried.
    pub fn get(&self, param: Param) -> Option<SVector<f64, N>> {
        let i = self.params.as_slice().iter().position(|&p| p == param)?;
        Some(self.columns[i])
    }

    /// (parameter, ∂z/∂p) in the order asked for.
    pub fn iter(&self) -> impl Iterator<Item = (Param, &SVector<f64, N>)> {
        self.params.as_slice().iter().copied().zip(&self.columns)
    }
}

/// The parameters of the system as first-order dual numbers seeded in `param`.
fn seeded<F: Form<N>, const N: usize>(sys: &Filippov<F, N>, param: Param) -> Coefs<Dual64> {
    Coefs::seeded(sys.form.params(), sys.form.omega(), param)
}

/// ∂f/∂p of the field of `mode` at z, for each parameter of `set`, into the first
/// `set.len()` entries of `out` (the rest are left as they are). `jacobian` is ∂f/∂z at z.
///
/// Where the form sees ω only through the rotor speed w = φ̇ + ω ([`Form::TWIST`]), ∂f/∂ω
/// is the Jacobian's φ̇ column less the kinematic row's 1, exactly: the shooting's ω column
/// then costs no evaluation of the field (that evaluation was a quarter of Fig. 9's CPU).
pub fn field_parameter_derivatives<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    z: &SVector<f64, N>,
    jacobian: &SMatrix<f64, N, N>,
    set: &ParamSet,
    out: &mut [SVector<f64, N>],
) {
    let zd = z.map(Dual64::from);
    for (i, &p) in set.as_slice().iter().enumerate() {
        out[i] = match F::TWIST {
            Some((phi, phidot)) if p == Param::OMEGA => {
                let mut column = jacobian.column(phidot).into_owned();
                column[phi] -= 1.0;
                column
            }
            _ => sys.field_in(&seeded(sys, p), mode, &zd).map(|v| v.eps),
        };
    }
}

/// ∂h/∂p of a surface of `mode` at fixed z: how the surface itself moves with p.
pub fn surface_parameter_derivative<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    s: Surface,
    z: &SVector<f64, N>,
    param: Param,
) -> f64 {
    sys.surface_value_in(&seeded(sys, param), mode, s, &z.map(Dual64::from))
        .eps
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::mode::{Friction, Wall};
    use crate::dynamics::rk::field_and_jacobian;
    use crate::model::{FullPolar, FullStationary, Params, Sign, StickSlip};

    /// ∂f/∂ω read off the Jacobian against ∂f/∂ω as a dual number in ω, in every mode of
    /// the forms that declare `TWIST` (the two are the same function's derivatives,
    /// so they agree to rounding).
    fn omega_column_is_the_dual_derivative<F: Form<N>, const N: usize>(
        form: F,
        z: SVector<f64, N>,
    ) {
        let sys = Filippov::exact(form);
        let set = ParamSet::new(&[Param::OMEGA]).unwrap();
        let slip = [
            Friction::Slipping(Sign::Pos),
            Friction::Slipping(Sign::Neg),
            Friction::Sticking,
        ];
        let walls = [None, Some(Wall::Free)]
            .into_iter()
            .chain(slip.map(|f| Some(Wall::Contact(f))));
        for wall in walls {
            for bit in slip {
                let mode = Mode {
                    bit: Some(bit),
                    wall: wall.filter(|_| F::CONTACTS.wall),
                };
                let (_, j) = field_and_jacobian(&sys, mode, &z);
                let mut out = [SVector::zeros()];
                field_parameter_derivatives(&sys, mode, &z, &j, &set, &mut out);
                let dual = sys.field_in(&seeded(&sys, Param::OMEGA), mode, &z.map(Dual64::from));
                let dual = dual.map(|v| v.eps);
                let scale = 1.0 + dual.norm();
                assert!(
                    (out[0] - dual).norm() < 1e-14 * scale,
                    "{mode:?}: {out:?} against {dual:?}"
                );
            }
        }
    }

    #[test]
    fn the_omega_column_of_a_form_with_torsion_is_a_column_of_its_jacobian() {
        let (params, omega) = (Params::leine2002(), 2.4);
        omega_column_is_the_dual_derivative(
            StickSlip { params, omega },
            SVector::from([0.3, -0.5]),
        );
        let polar = SVector::from([1.2, 0.1, 2.0, 0.3, -0.5]);
        omega_column_is_the_dual_derivative(FullPolar { params, omega }, polar);
        let xy = SVector::from([1.1, -0.4, 0.2, 0.9, 0.3, -0.5]);
        omega_column_is_the_dual_derivative(FullStationary { params, omega }, xy);
    }

    #[test]
    fn a_list_is_read_in_order_and_checked() {
        let set = ParamSet::parse("omega, mu_b").unwrap();
        assert_eq!(
            set.as_slice(),
            [Param::OMEGA, Param::parse("mu_b").unwrap()]
        );
        assert!(
            ParamSet::parse("omega,omega")
                .unwrap_err()
                .contains("twice")
        );
        assert!(ParamSet::parse("omega,nope").unwrap_err().contains("nope"));
        let nine = ["m", "c", "k", "m_f", "D", "R", "R_b", "k_b", "mu_b"].join(",");
        assert!(ParamSet::parse(&nine).unwrap_err().contains("at most 8"));
    }
}
