//! Deserialisers that check a value while the YAML parser stands on it, so that a refusal
//! carries the line of that value (a check after the whole file is read knows no line).
//! The ranges are those docs/sessions.md states.

use crate::model::shown;
use serde::Deserializer;
use serde::de::{Error, Visitor};

/// The rotary speed ω of a session and of a point of a figure lies in [0, 100] rad/s:
/// the branches are followed up to `continuation.omega_max` ≤ 100.
pub const OMEGA_LIMIT: f64 = 100.0;

/// The smallest `continuation.omega_max` [rad/s]: a window narrower than this holds no
/// continuation step.
pub const OMEGA_MAX_MIN: f64 = 1e-3;

/// A point index beyond any branch the continuation computes (a few thousand points).
pub const MAX_POINT_INDEX: u64 = 1_000_000;

/// The figures a note, a bookmark or the view can show: 5 (the sweep) and 6–12.
pub const FIGURES: std::ops::RangeInclusive<u32> = 5..=12;

struct Real {
    what: &'static str,
    lo: f64,
    hi: f64,
}

impl Visitor<'_> for Real {
    type Value = f64;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "a number for {}", self.what)
    }
    fn visit_f64<E: Error>(self, v: f64) -> Result<f64, E> {
        if v.is_finite() && (self.lo..=self.hi).contains(&v) {
            Ok(v)
        } else {
            Err(E::custom(format!(
                "{} = {} must be a finite number in [{}, {}]",
                self.what,
                shown(v),
                shown(self.lo),
                shown(self.hi)
            )))
        }
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<f64, E> {
        self.visit_f64(v as f64)
    }
}

struct Whole {
    what: &'static str,
    lo: u64,
    hi: u64,
}

impl Whole {
    fn refuse<E: Error>(&self, v: impl std::fmt::Display) -> E {
        E::custom(format!(
            "{} = {v} must be a whole number from {} to {}",
            self.what, self.lo, self.hi
        ))
    }
}

impl Visitor<'_> for Whole {
    type Value = u64;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "a whole number for {}", self.what)
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<u64, E> {
        match (self.lo..=self.hi).contains(&v) {
            true => Ok(v),
            false => Err(self.refuse(v)),
        }
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<u64, E> {
        self.visit_i128(i128::from(v))
    }
    fn visit_i128<E: Error>(self, v: i128) -> Result<u64, E> {
        match u64::try_from(v) {
            Ok(u) => self.visit_u64(u),
            Err(_) => Err(self.refuse(v)),
        }
    }
    fn visit_u128<E: Error>(self, v: u128) -> Result<u64, E> {
        match u64::try_from(v) {
            Ok(u) => self.visit_u64(u),
            Err(_) => Err(self.refuse(v)),
        }
    }
}

/// The session's ω.
pub fn omega<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Real {
        what: "omega",
        lo: 0.0,
        hi: OMEGA_LIMIT,
    })
}

/// `continuation.omega_max`.
pub fn omega_max<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Real {
        what: "continuation.omega_max",
        lo: OMEGA_MAX_MIN,
        hi: OMEGA_LIMIT,
    })
}

/// ω of a point a note, a bookmark or the cursor refers to.
pub fn point_omega<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Real {
        what: "the point's omega",
        lo: -OMEGA_LIMIT,
        hi: OMEGA_LIMIT,
    })
}

/// The index of a point on its branch.
pub fn point_index<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
    let v = d.deserialize_any(Whole {
        what: "the point's index",
        lo: 0,
        hi: MAX_POINT_INDEX,
    })?;
    Ok(v as usize)
}

/// A figure number of a note, a bookmark or the view.
pub fn figure<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = d.deserialize_any(Whole {
        what: "figure",
        lo: u64::from(*FIGURES.start()),
        hi: u64::from(*FIGURES.end()),
    })?;
    Ok(v as u32)
}

/// A number that only has to be finite (a state component, a test function, an
/// eigenvalue, a curve's parameter value), checked where it stands.
struct Finite {
    what: &'static str,
}

impl Visitor<'_> for Finite {
    type Value = f64;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "a number for {}", self.what)
    }
    fn visit_f64<E: Error>(self, v: f64) -> Result<f64, E> {
        match v.is_finite() {
            true => Ok(v),
            false => Err(E::custom(format!(
                "{} = {} must be a finite number",
                self.what,
                shown(v)
            ))),
        }
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }
}

/// A finite number of a curve entry, for the lists below.
struct FiniteValue(f64);

impl<'de> serde::Deserialize<'de> for FiniteValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_f64(Finite {
            what: "a value of curves[].points[]",
        })
        .map(FiniteValue)
    }
}

/// The figure of a stored curve: an equilibrium figure, 6 or 8.
pub fn curve_figure<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = d.deserialize_any(Whole {
        what: "curves[].figure",
        lo: 6,
        hi: 9,
    })?;
    match v {
        6 | 8 | 9 => Ok(v as u32),
        _ => Err(D::Error::custom(format!(
            "curves[].figure = {v}: curves follow points of the equilibrium figures 6 and 8, \
             and P1's Neimark–Sacker point of Fig. 9"
        ))),
    }
}

/// The second parameter of a stored curve: one of the model's parameters (checked in
/// the visitor, so that the refusal carries the value's line).
pub fn param_name<'de, D: Deserializer<'de>>(d: D) -> Result<String, D::Error> {
    struct Name;
    impl Visitor<'_> for Name {
        type Value = String;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a parameter name for curves[].param")
        }
        fn visit_str<E: Error>(self, name: &str) -> Result<String, E> {
            let fields = crate::model::Params::leine2002().fields();
            match fields.iter().any(|(k, _)| *k == name) {
                true => Ok(name.to_owned()),
                false => Err(E::custom(format!(
                    "curves[].param = {name:?} is not a parameter of the model; the parameters are {}",
                    fields.map(|(k, _)| k).join(", ")
                ))),
            }
        }
    }
    d.deserialize_str(Name)
}

/// `curves[].from`.
pub fn curve_from<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Finite {
        what: "curves[].from",
    })
}

/// `curves[].to`.
pub fn curve_to<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Finite {
        what: "curves[].to",
    })
}

/// ω of a point on a stored curve, as the points of a figure: finite in [−100, 100].
pub fn curve_omega<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Real {
        what: "the curve point's omega",
        lo: -OMEGA_LIMIT,
        hi: OMEGA_LIMIT,
    })
}

/// The second parameter's value at a point of a stored curve.
pub fn curve_p<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    d.deserialize_f64(Finite {
        what: "the curve point's p",
    })
}

/// `curves[].omega_at_to`, when present.
pub fn some_curve_omega<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    curve_omega(d).map(Some)
}

/// A curve point's Hopf frequency, when present.
pub fn some_frequency<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    d.deserialize_f64(Finite {
        what: "the curve point's frequency",
    })
    .map(Some)
}

/// A periodic curve point's period, in [1e-9, 1e6] s (checked in the visitor, so that the
/// refusal carries the value's line).
pub fn some_period<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    d.deserialize_f64(Real {
        what: "the curve point's period",
        lo: 1e-9,
        hi: 1e6,
    })
    .map(Some)
}

/// A list of finite numbers (a curve point's state).
pub fn finite_list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v = <Vec<FiniteValue> as serde::Deserialize>::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.0).collect())
}

/// `[re, im]` pairs of finite numbers (a curve point's eigenvalues).
pub fn finite_pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    let v = <Vec<[FiniteValue; 2]> as serde::Deserialize>::deserialize(d)?;
    Ok(v.into_iter().map(|[a, b]| [a.0, b.0]).collect())
}

/// Names and finite numbers, in their order (a curve point's test functions).
pub fn finite_named<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<crate::diagram::NamedValues, D::Error> {
    struct Ordered;
    impl<'de> Visitor<'de> for Ordered {
        type Value = crate::diagram::NamedValues;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a map of test function names to numbers")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut m: A,
        ) -> Result<Self::Value, A::Error> {
            let mut v = Vec::new();
            while let Some((k, x)) = m.next_entry::<String, FiniteValue>()? {
                v.push((k, x.0));
            }
            Ok(crate::diagram::NamedValues(v))
        }
    }
    d.deserialize_map(Ordered)
}
