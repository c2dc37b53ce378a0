//! All the scalar closed forms of a parameter set in one list, for the main crate to print
//! as a table or YAML: each entry says which equation it is and under what assumption.

use crate::error::Undefined;
use crate::{WhirlParameters, no_contact, rolling, slipping};

/// One closed form evaluated for a parameter set.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedForm {
    /// Stable key: one of [`KEYS`].
    pub key: &'static str,
    /// The value, or why it has none.
    pub value: Result<f64, Undefined>,
    /// The paper's equation number, with a note where the implemented form differs.
    pub equation: &'static str,
    /// The assumptions the formula is derived under.
    pub assumption: &'static str,
}

/// The keys of [`closed_forms`], in its order.
pub const KEYS: [&str; 8] = [
    "omega_c",
    "omega_ca",
    "omega_cb",
    "omega_b",
    "omega_d",
    "omega_d_approx",
    "omega_f",
    "drs_domega_f",
];

/// Every scalar closed form for `p`, in the order of [`KEYS`].
pub fn closed_forms(p: &WhirlParameters) -> Vec<ClosedForm> {
    let entry = |key, value, equation, assumption| ClosedForm {
        key,
        value,
        equation,
        assumption,
    };
    vec![
        entry(
            "omega_c",
            no_contact::omega_c(p),
            "7.9",
            "none (B1, B2 drop out at r = 0)",
        ),
        entry(
            "omega_ca",
            no_contact::omega_ca(p),
            "7.13",
            "case (a): c > 0, D = B2 = 0",
        ),
        entry(
            "omega_cb",
            no_contact::omega_cb(p),
            "7.17",
            "case (b): c = 0, D > 0",
        ),
        entry(
            "omega_b",
            rolling::omega_b(p),
            "7.25 (corrected: m_a R^2/R_c, not R^2/m_a)",
            "stiff wall, k_b -> infinity",
        ),
        entry(
            "omega_d",
            rolling::omega_d(p),
            "7.26 (its positive root)",
            "stiff wall, k_b -> infinity",
        ),
        entry(
            "omega_d_approx",
            rolling::omega_d_approx(p),
            "7.27",
            "stiff wall, k_b -> infinity; c, D, B2 R_c^2 small against mu_b",
        ),
        entry(
            "omega_f",
            no_contact::omega_f(p),
            "7.8 at r_e = R_c (derived; the paper gives no formula)",
            "none",
        ),
        entry(
            "drs_domega_f",
            slipping::drs_domega_f(p),
            "7.35 (extended to B2 >= 0)",
            "at the point f, finite k_b, slipping with v_rel > 0",
        ),
    ]
}
