//! The physical parameters of the Stick-slip Whirl Model, validated once on construction.
//!
//! [`ParamValues`] is the raw record (what a YAML file holds, field names as the paper's
//! symbols); [`Params`] is the same record after validation. Every numerical routine takes
//! a `&Params`, so a routine never has to ask whether R_b > R or whether a stiffness is
//! positive: the type says so. `Params` dereferences to its values (read-only), so formulas
//! read `p.m_f`, `p.k_b`, as in the paper. The clearance R_c = R_b − R is derived, never
//! stored twice.

use serde::{Deserialize, Serialize};
use std::ops::Deref;

/// The raw parameter record of Appendix C (units: kg, m, s, N, rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamValues {
    /// Rotor (disk, BHA) mass m \[kg\].
    pub m: f64,
    /// Lateral structural damping c [N s/m].
    pub c: f64,
    /// Lateral bending stiffness k [N/m].
    pub k: f64,
    /// Added fluid mass m_f \[kg\].
    pub m_f: f64,
    /// Fluid friction (damping) coefficient D [N s/m].
    #[serde(rename = "D")]
    pub d: f64,
    /// Rotor radius R \[m\].
    #[serde(rename = "R")]
    pub r: f64,
    /// Stator (borehole) radius R_b \[m\].
    #[serde(rename = "R_b")]
    pub r_b: f64,
    /// Wall contact stiffness k_b [N/m].
    pub k_b: f64,
    /// Wall contact damping c_b [N s/m]: listed in Appendix C, used by no equation.
    pub c_b: f64,
    /// Rotor–wall dry friction coefficient μ_b [-].
    pub mu_b: f64,
    /// Nonlinear fluid stiffness B_1, ψ1(r) = B_1 r² (5.3) [N/m³].
    #[serde(rename = "B1")]
    pub b1: f64,
    /// Nonlinear fluid damping B_2, ψ2(r) = B_2 r² (5.3) [N s/m³].
    #[serde(rename = "B2")]
    pub b2: f64,
    /// Rotor inertia J [kg m²].
    #[serde(rename = "J")]
    pub j: f64,
    /// Torsional stiffness k_φ [N m].
    pub k_phi: f64,
    /// Dry friction torque level at the bit T_0 (6.5) [N m].
    #[serde(rename = "T0")]
    pub t0: f64,
    /// Friction-curve decay δ (6.5) \[s\].
    pub delta: f64,
}

impl ParamValues {
    /// The values of the paper's Appendix C.
    pub const LEINE2002: ParamValues = ParamValues {
        m: 1.0,
        c: 0.3,
        k: 1.0,
        m_f: 1.0,
        d: 0.1,
        r: 2.0,
        r_b: 3.0,
        k_b: 50.0,
        c_b: 30.0,
        mu_b: 0.5,
        b1: 0.1,
        b2: 0.0,
        j: 1.0,
        k_phi: 1.0,
        t0: 0.2,
        delta: 0.3,
    };

    /// (YAML name, value) of every field, in declaration order.
    pub fn fields(&self) -> [(&'static str, f64); 16] {
        [
            ("m", self.m),
            ("c", self.c),
            ("k", self.k),
            ("m_f", self.m_f),
            ("D", self.d),
            ("R", self.r),
            ("R_b", self.r_b),
            ("k_b", self.k_b),
            ("c_b", self.c_b),
            ("mu_b", self.mu_b),
            ("B1", self.b1),
            ("B2", self.b2),
            ("J", self.j),
            ("k_phi", self.k_phi),
            ("T0", self.t0),
            ("delta", self.delta),
        ]
    }
}

/// A parameter that breaks a rule; the message names the field and the rule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error("parameter `{field}` = {value} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    #[error("parameter `{field}` = {value} must be > 0")]
    NotPositive { field: &'static str, value: f64 },
    #[error("parameter `{field}` = {value} must be >= 0")]
    Negative { field: &'static str, value: f64 },
    #[error(
        "parameter `R_b` = {r_b} must exceed `R` = {r}: the clearance R_c = R_b - R must be > 0"
    )]
    NoClearance { r: f64, r_b: f64 },
    #[error(
        "there is no parameter `{field}`; the parameters are m, c, k, m_f, D, R, R_b, k_b, c_b, mu_b, B1, B2, J, k_phi, T0, delta"
    )]
    Unknown { field: String },
}

/// Validated parameters: every value finite, masses/inertia/stiffnesses > 0, damping and
/// friction values ≥ 0, R_b > R > 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ParamValues", into = "ParamValues")]
pub struct Params(ParamValues);

impl Params {
    /// Validate a raw record.
    pub fn new(v: ParamValues) -> Result<Params, ParamError> {
        const POSITIVE: [&str; 8] = ["m", "k", "m_f", "R", "k_b", "J", "k_phi", "R_b"];
        for (field, value) in v.fields() {
            if !value.is_finite() {
                return Err(ParamError::NotFinite { field, value });
            }
            if POSITIVE.contains(&field) {
                if value <= 0.0 {
                    return Err(ParamError::NotPositive { field, value });
                }
            } else if value < 0.0 {
                return Err(ParamError::Negative { field, value });
            }
        }
        if v.r_b <= v.r {
            return Err(ParamError::NoClearance { r: v.r, r_b: v.r_b });
        }
        Ok(Params(v))
    }

    /// The paper's Appendix C set.
    pub fn leine2002() -> Params {
        Params(ParamValues::LEINE2002)
    }

    /// The raw values.
    pub fn values(&self) -> ParamValues {
        self.0
    }

    /// Clearance R_c = R_b − R \[m\].
    pub fn clearance(&self) -> f64 {
        self.0.r_b - self.0.r
    }

    /// Total lateral mass m_a = m + m_f \[kg\].
    pub fn m_a(&self) -> f64 {
        self.0.m + self.0.m_f
    }

    /// A copy with one field changed, validated (used by parameter editors and sweeps).
    pub fn with(&self, field: &str, value: f64) -> Result<Params, ParamError> {
        let mut v = self.0;
        let slot = match field {
            "m" => &mut v.m,
            "c" => &mut v.c,
            "k" => &mut v.k,
            "m_f" => &mut v.m_f,
            "D" => &mut v.d,
            "R" => &mut v.r,
            "R_b" => &mut v.r_b,
            "k_b" => &mut v.k_b,
            "c_b" => &mut v.c_b,
            "mu_b" => &mut v.mu_b,
            "B1" => &mut v.b1,
            "B2" => &mut v.b2,
            "J" => &mut v.j,
            "k_phi" => &mut v.k_phi,
            "T0" => &mut v.t0,
            "delta" => &mut v.delta,
            _ => {
                return Err(ParamError::Unknown {
                    field: field.to_string(),
                });
            }
        };
        *slot = value;
        Params::new(v)
    }
}

impl Default for Params {
    fn default() -> Self {
        Params::leine2002()
    }
}

impl Deref for Params {
    type Target = ParamValues;
    fn deref(&self) -> &ParamValues {
        &self.0
    }
}

impl TryFrom<ParamValues> for Params {
    type Error = ParamError;
    fn try_from(v: ParamValues) -> Result<Self, ParamError> {
        Params::new(v)
    }
}

impl From<Params> for ParamValues {
    fn from(p: Params) -> ParamValues {
        p.0
    }
}
