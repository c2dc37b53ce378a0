//! The two-parameter curves a session holds (schema version 3): what `stickwhirl curve`
//! computed ([`crate::diagram::curve::Curve`]), kept in the session's terms so that the
//! notebook can draw them, move along them and go back to the one-parameter diagram.
//!
//! Every number is checked while the parser stands on it ([`super::checked`]), so a bad
//! value of a curve entry is refused with its field and its line, as in the rest of the
//! session; the rules no single value breaks (a curve of Fig. 6 or 8, a parameter the
//! model has, `from` ≠ `to`) are checked after, naming the curve.

use super::checked;
use crate::continuation::StopReason;
use crate::diagram::NamedValues;
use crate::diagram::curve::{Codim2, Curve, CurveKind, CurvePoint};
use crate::model::Params;
use serde::{Deserialize, Serialize};

/// A curve of bifurcations in (ω, p), as stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredCurve {
    /// The figure the followed point was located on: 6 or 8 (an equilibrium's), or 9
    /// (P1's Neimark–Sacker point).
    #[serde(deserialize_with = "checked::curve_figure")]
    pub figure: u32,
    /// The figure's label of the point followed (c, f, d, H1, F1, …).
    pub bifurcation: String,
    /// What is followed: a Hopf, fold or boundary curve.
    pub curve: CurveKind,
    /// The mode of the piece the curve lies in.
    pub mode: String,
    /// The second parameter p, by its session name (`T0`, `mu_b`, …).
    #[serde(deserialize_with = "checked::param_name")]
    pub param: String,
    /// The parameters the curve was followed at (the session's when it was computed):
    /// every one but `param` holds along the curve. The diagram at a point of the curve is
    /// computed at these with `param` set to the point's p.
    pub params: Params,
    #[serde(deserialize_with = "checked::curve_from")]
    pub from: f64,
    #[serde(deserialize_with = "checked::curve_to")]
    pub to: f64,
    /// The curve's ω solved at p = `to` exactly, if it got there.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "checked::some_curve_omega"
    )]
    pub omega_at_to: Option<f64>,
    /// Why the curve ended.
    pub stop: StopReason,
    /// The codimension-2 points located on the curve.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub codim2_points: Vec<StoredCodim2>,
    pub points: Vec<StoredPoint>,
}

/// One point of a stored curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredPoint {
    #[serde(deserialize_with = "checked::curve_omega")]
    pub omega: f64,
    /// The second parameter's value.
    #[serde(deserialize_with = "checked::curve_p")]
    pub p: f64,
    /// The equilibrium's state (in the coordinates of its piece), or the periodic orbit's
    /// start on its section.
    #[serde(deserialize_with = "checked::finite_list")]
    pub state: Vec<f64>,
    /// The periodic orbit's period (Neimark–Sacker curves only; absent in the files of
    /// equilibrium curves, which load as before).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "checked::some_period"
    )]
    pub period: Option<f64>,
    /// The Hopf frequency √κ (Hopf curves only).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "checked::some_frequency"
    )]
    pub frequency: Option<f64>,
    /// The curve's test functions, by name.
    #[serde(deserialize_with = "checked::finite_named")]
    pub tests: NamedValues,
    /// The equilibrium's eigenvalues, or the periodic orbit's Floquet multipliers (when it
    /// has a `period`), `[re, im]`.
    #[serde(deserialize_with = "checked::finite_pairs")]
    pub eigenvalues: Vec<[f64; 2]>,
}

/// A codimension-2 point located on a stored curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredCodim2 {
    /// The test that changed sign (a test function's name, `turning_point`, `boundary`).
    pub kind: String,
    #[serde(deserialize_with = "checked::curve_omega")]
    pub omega: f64,
    #[serde(deserialize_with = "checked::curve_p")]
    pub p: f64,
    /// Whether the location converged.
    pub located: bool,
}

impl StoredCurve {
    /// The curve `c`, followed at `params` (its own parameter aside), as stored.
    pub fn new(c: &Curve, params: Params) -> StoredCurve {
        StoredCurve {
            figure: c.figure,
            bifurcation: c.label.clone(),
            curve: c.kind,
            mode: c.mode.clone(),
            param: c.param.into(),
            params,
            from: c.from,
            to: c.to,
            omega_at_to: c.omega_at_to,
            stop: c.stop.clone(),
            codim2_points: c.codim2.iter().map(StoredCodim2::from).collect(),
            points: c.points.iter().map(StoredPoint::from).collect(),
        }
    }
}

impl From<&CurvePoint> for StoredPoint {
    fn from(q: &CurvePoint) -> StoredPoint {
        StoredPoint {
            omega: q.omega,
            p: q.p,
            state: q.state.clone(),
            period: q.period,
            frequency: q.frequency,
            tests: NamedValues(q.tests.iter().map(|(k, v)| ((*k).into(), *v)).collect()),
            eigenvalues: crate::diagram::pairs(&q.eigenvalues),
        }
    }
}

impl From<&Codim2> for StoredCodim2 {
    fn from(d: &Codim2) -> StoredCodim2 {
        StoredCodim2 {
            kind: d.name.into(),
            omega: d.omega,
            p: d.p,
            located: d.located,
        }
    }
}

impl StoredCurve {
    /// The parameters at a point of the curve: [`StoredCurve::params`] with the curve's
    /// parameter set to `p`.
    pub fn params_at(&self, p: f64) -> Result<Params, crate::model::ParamError> {
        self.params.with(&self.param, p)
    }

    /// Whether the curve lies in the plane of `param` at `params`: its parameter is
    /// `param` and every other parameter has the value it has in `params`.
    pub fn lies_in(&self, param: &str, params: &Params) -> bool {
        self.param == param
            && params
                .with(&self.param, self.from)
                .is_ok_and(|p| self.params_at(self.from).is_ok_and(|q| p == q))
    }

    /// A short name: `Fig. 6 c in T0`.
    pub fn title(&self) -> String {
        format!(
            "Fig. {} {} in {}",
            self.figure, self.bifurcation, self.param
        )
    }

    /// Whether `other` is the same computation (same point, parameter and range): storing
    /// it again replaces this one rather than adding a copy.
    pub fn same_request(&self, other: &StoredCurve) -> bool {
        self.figure == other.figure
            && self.bifurcation == other.bifurcation
            && self.param == other.param
            && self.from == other.from
            && self.to == other.to
    }

    /// The rules no single value breaks.
    pub fn validate(&self) -> Result<(), String> {
        if self.from == self.to {
            return Err(format!(
                "{}: from = to = {}: a curve spans a range of its parameter",
                self.title(),
                crate::model::shown(self.from)
            ));
        }
        Ok(())
    }
}

/// Store `curve` in `curves`: it replaces a curve of the same request, else it is added.
pub fn store(curves: &mut Vec<StoredCurve>, curve: StoredCurve) {
    match curves.iter_mut().find(|c| c.same_request(&curve)) {
        Some(old) => *old = curve,
        None => curves.push(curve),
    }
}
