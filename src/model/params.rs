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
    #[serde(deserialize_with = "checked::m")]
    pub m: f64,
    /// Lateral structural damping c [N s/m].
    #[serde(deserialize_with = "checked::c")]
    pub c: f64,
    /// Lateral bending stiffness k [N/m].
    #[serde(deserialize_with = "checked::k")]
    pub k: f64,
    /// Added fluid mass m_f \[kg\].
    #[serde(deserialize_with = "checked::m_f")]
    pub m_f: f64,
    /// Fluid friction (damping) coefficient D [N s/m].
    #[serde(deserialize_with = "checked::d")]
    #[serde(rename = "D")]
    pub d: f64,
    /// Rotor radius R \[m\].
    #[serde(deserialize_with = "checked::r")]
    #[serde(rename = "R")]
    pub r: f64,
    /// Stator (borehole) radius R_b \[m\].
    #[serde(deserialize_with = "checked::r_b")]
    #[serde(rename = "R_b")]
    pub r_b: f64,
    /// Wall contact stiffness k_b [N/m].
    #[serde(deserialize_with = "checked::k_b")]
    pub k_b: f64,
    /// Wall contact damping c_b [N s/m]: listed in Appendix C, used by no equation.
    #[serde(deserialize_with = "checked::c_b")]
    pub c_b: f64,
    /// Rotor–wall dry friction coefficient μ_b [-].
    #[serde(deserialize_with = "checked::mu_b")]
    pub mu_b: f64,
    /// Nonlinear fluid stiffness B_1, ψ1(r) = B_1 r² (5.3) [N/m³].
    #[serde(deserialize_with = "checked::b1")]
    #[serde(rename = "B1")]
    pub b1: f64,
    /// Nonlinear fluid damping B_2, ψ2(r) = B_2 r² (5.3) [N s/m³].
    #[serde(deserialize_with = "checked::b2")]
    #[serde(rename = "B2")]
    pub b2: f64,
    /// Rotor inertia J [kg m²].
    #[serde(deserialize_with = "checked::j")]
    #[serde(rename = "J")]
    pub j: f64,
    /// Torsional stiffness k_φ [N m].
    #[serde(deserialize_with = "checked::k_phi")]
    pub k_phi: f64,
    /// Dry friction torque level at the bit T_0 (6.5) [N m].
    #[serde(deserialize_with = "checked::t0")]
    #[serde(rename = "T0")]
    pub t0: f64,
    /// Friction-curve decay δ (6.5) \[s\].
    #[serde(deserialize_with = "checked::delta")]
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

/// The physical range of every parameter (both ends inclusive, in the units above): the
/// masses, the inertia, the stiffnesses and the radii lie in [1e-6, 1e6]; the damping
/// values, B1, B2, T0 and δ in [0, 1e6]; μ_b in [0, 10]. Values outside are typing errors
/// or hostile input, never a model: k = 1e308 passes every sign check and then breaks the
/// first solve with a misleading reason. docs/sessions.md states the same table.
pub fn physical_range(field: &str) -> (f64, f64) {
    match field {
        "m" | "k" | "m_f" | "R" | "R_b" | "k_b" | "J" | "k_phi" => (1e-6, 1e6),
        "mu_b" => (0.0, 10.0),
        _ => (0.0, 1e6),
    }
}

/// A number as a message shows it: plainly in the usual range, in exponent form outside
/// (1e-320 printed plainly is three hundred zeros).
pub fn shown(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The checks of one value on its own (the clearance rule needs two).
fn check_value(field: &'static str, value: f64) -> Result<(), ParamError> {
    const POSITIVE: [&str; 8] = ["m", "k", "m_f", "R", "k_b", "J", "k_phi", "R_b"];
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
    let (lo, hi) = physical_range(field);
    if !(lo..=hi).contains(&value) {
        return Err(ParamError::OutOfRange {
            field,
            value,
            lo,
            hi,
        });
    }
    Ok(())
}

/// Deserialisers that check each value while the YAML parser stands on it, so that an
/// error carries the line of that value (a check after the whole record is read would
/// only know the line of the enclosing mapping).
mod checked {
    use serde::Deserializer;
    use serde::de::{Error, Visitor};

    pub(super) struct Value(pub &'static str);

    impl Visitor<'_> for Value {
        type Value = f64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a number for parameter `{}`", self.0)
        }
        fn visit_f64<E: Error>(self, v: f64) -> Result<f64, E> {
            super::check_value(self.0, v).map_err(E::custom)?;
            Ok(v)
        }
        fn visit_i64<E: Error>(self, v: i64) -> Result<f64, E> {
            self.visit_f64(v as f64)
        }
        fn visit_u64<E: Error>(self, v: u64) -> Result<f64, E> {
            self.visit_f64(v as f64)
        }
    }

    macro_rules! fields {
        ($($f:ident = $name:literal),*) => {$(
            pub fn $f<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
                d.deserialize_f64(Value($name))
            }
        )*};
    }

    fields!(
        m = "m",
        c = "c",
        k = "k",
        m_f = "m_f",
        d = "D",
        r = "R",
        r_b = "R_b",
        k_b = "k_b",
        c_b = "c_b",
        mu_b = "mu_b",
        b1 = "B1",
        b2 = "B2",
        j = "J",
        k_phi = "k_phi",
        t0 = "T0",
        delta = "delta"
    );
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
        "parameter `{field}` = {} is outside its physical range [{}, {}] (see docs/sessions.md)",
        shown(*value), shown(*lo), shown(*hi)
    )]
    OutOfRange {
        field: &'static str,
        value: f64,
        lo: f64,
        hi: f64,
    },
    #[error(
        "parameter `R_b` = {r_b} must exceed `R` = {r}: the clearance R_c = R_b - R must be > 0"
    )]
    NoClearance { r: f64, r_b: f64 },
    #[error(
        "there is no parameter `{field}`; the parameters are m, c, k, m_f, D, R, R_b, k_b, c_b, mu_b, B1, B2, J, k_phi, T0, delta"
    )]
    Unknown { field: String },
}

/// Validated parameters: every value finite and in its [`physical_range`] (masses,
/// inertia, stiffnesses > 0, damping and friction values ≥ 0), R_b > R.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ParamValues", into = "ParamValues")]
pub struct Params(ParamValues);

impl Params {
    /// Validate a raw record.
    pub fn new(v: ParamValues) -> Result<Params, ParamError> {
        for (field, value) in v.fields() {
            check_value(field, value)?;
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
