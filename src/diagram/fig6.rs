//! Fig. 6 of the paper: the Whirl Model's equilibrium branches e1a, e1b, e2, e3, e4 and the
//! points c (pitchfork), f (e2 reaches the wall) and d (rolling begins), in (ω, r).

use super::equilibria::{DiagramError, EquilibriumSettings, Labelled, Recipe, equilibria};
use super::{Figure, Watch};
use crate::dynamics::{Filippov, Mode, Wall};
use crate::model::{Params, WhirlPolar, WhirlStationary};
use nalgebra::SVector;

/// Compute Fig. 6.
pub fn figure6(
    params: &Params,
    s: &EquilibriumSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    Ok(figure6_labelled(params, s, watch)?.0)
}

/// Fig. 6 with the located detections behind its labels (c, f, d, the folds and Hopf
/// points): a curve of one of them in a second parameter starts from these, typed.
pub fn figure6_labelled(
    params: &Params,
    s: &EquilibriumSettings,
    watch: &Watch,
) -> Result<(Figure, Vec<Labelled>), DiagramError> {
    let p = *params;
    let free = Mode {
        bit: None,
        wall: Some(Wall::Free),
    };
    equilibria(
        &Recipe {
            figure: 6,
            title: "Whirl Model, equilibrium branches",
            prefix: "e",
        },
        move |omega| Filippov::exact(WhirlStationary { params: p, omega }),
        free,
        move |omega| Filippov::exact(WhirlPolar { params: p, omega }),
        free,
        |_, whirl_speed, eps| SVector::from([eps, 0.0, whirl_speed]),
        s,
        watch,
    )
}
