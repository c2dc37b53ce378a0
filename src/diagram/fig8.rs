//! Fig. 8 of the paper: the full model's equilibrium branches E1–E4 in (ω, r). They are the
//! Whirl Model's e1–e4 with the twist φ of (9.2) added; the torsional eigenvalues change
//! their stability (E1 totally unstable, a Hopf point on E2).

use super::equilibria::{DiagramError, EquilibriumSettings, Recipe, equilibria};
use super::{Figure, Watch};
use crate::dynamics::{Filippov, Friction, Mode, Wall};
use crate::model::{FullPolar, FullStationary, Params, Sign};
use nalgebra::SVector;

/// Compute Fig. 8.
pub fn figure8(
    params: &Params,
    s: &EquilibriumSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    let p = *params;
    let mode = Mode {
        bit: Some(Friction::Slipping(Sign::Pos)),
        wall: Some(Wall::Free),
    };
    equilibria(
        &Recipe {
            figure: 8,
            title: "Stick-slip Whirl Model, equilibrium branches",
            prefix: "E",
        },
        move |omega| Filippov::exact(FullStationary { params: p, omega }),
        mode,
        move |omega| Filippov::exact(FullPolar { params: p, omega }),
        mode,
        |u_c, whirl_speed, eps| SVector::from([eps, 0.0, whirl_speed, u_c[4], 0.0]),
        s,
        watch,
    )
}
