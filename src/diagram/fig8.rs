//! Fig. 8 of the paper: the full model's equilibrium branches E1–E4 in (ω, r). They are the
//! Whirl Model's e1–e4 with the twist φ of (9.2) added; the torsional eigenvalues change
//! their stability (E1 totally unstable, a Hopf point on E2).

use super::equilibria::{
    DiagramError, EquilibriumRules, EquilibriumSettings, Labelled, Recipe, equilibria,
};
use super::{Figure, Watch};
use crate::dynamics::{Filippov, Friction, Mode, Wall};
use crate::model::{FullPolar, FullStationary, Params, Sign};
use nalgebra::{DVector, SVector};

/// The mode the trivial branch and the whirl branch start in: forward slip of the bit, no
/// wall contact.
pub const MODE: Mode = Mode {
    bit: Some(Friction::Slipping(Sign::Pos)),
    wall: Some(Wall::Free),
};

/// The full model's equilibrium rules (see [`EquilibriumRules`]): the trivial branch in
/// stationary coordinates (9.1), the whirl branches in polar coordinates (9.2), started
/// from c at radius `start_radius` with the crossing frequency as whirl speed.
#[allow(clippy::type_complexity)]
pub fn rules(
    params: &Params,
    start_radius: f64,
) -> EquilibriumRules<
    impl Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync + use<>,
    impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>,
    impl Fn(&DVector<f64>, f64, f64) -> SVector<f64, 5> + Copy + Sync + use<>,
> {
    let p = *params;
    EquilibriumRules {
        trivial: move |omega| Filippov::exact(FullStationary { params: p, omega }),
        polar: move |omega| Filippov::exact(FullPolar { params: p, omega }),
        polar_mode: MODE,
        polar_start: |u_c: &DVector<f64>, whirl_speed, eps| {
            SVector::from([eps, 0.0, whirl_speed, u_c[4], 0.0])
        },
        start_radius,
    }
}

/// The labels and title of Fig. 8 (and of the equilibria of Fig. 9).
pub const RECIPE: Recipe = Recipe {
    figure: 8,
    title: "Stick-slip Whirl Model, equilibrium branches",
    prefix: "E",
};

/// The first Hopf point of a whirl equilibrium (E2's at the paper's values), as Fig. 8's
/// equilibrium continuation locates it: the located point (x in polar coordinates, ω) and
/// the frequency of its critical pair. `None` if no whirl piece has one in the window.
pub fn whirl_hopf_point(
    params: &Params,
    s: &EquilibriumSettings,
) -> Option<(crate::continuation::Point, f64)> {
    use crate::continuation::Change;
    use crate::diagram::equilibria::EquilibriumKind;
    let r = rules(params, s.start_radius);
    let mut cont = s.continuation;
    cont.lambda_max = s.omega_max;
    let diagram =
        super::equilibria::from_the_trivial_branch(&r, MODE, 6, &cont, &crate::continuation::Quiet);
    let point = diagram
        .branches
        .iter()
        .filter(|b| matches!(b.kind, EquilibriumKind::Whirl(_)))
        .flat_map(|b| b.detections())
        .find(|d| d.change == Change::Hopf)?
        .point
        .clone();
    let frequency = super::critical_frequency(&point.spectrum);
    Some((point, frequency))
}

/// Compute Fig. 8.
pub fn figure8(
    params: &Params,
    s: &EquilibriumSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    Ok(figure8_labelled(params, s, watch)?.0)
}

/// Fig. 8 with the located detections behind its labels (see [`figure6_labelled`]).
///
/// [`figure6_labelled`]: super::fig6::figure6_labelled
pub fn figure8_labelled(
    params: &Params,
    s: &EquilibriumSettings,
    watch: &Watch,
) -> Result<(Figure, Vec<Labelled>), DiagramError> {
    let r = rules(params, s.start_radius);
    equilibria(
        &RECIPE,
        r.trivial,
        MODE,
        r.polar,
        r.polar_mode,
        r.polar_start,
        s,
        watch,
    )
}
