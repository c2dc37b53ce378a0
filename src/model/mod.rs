//! The Stick-slip Whirl Model (Leine, van Campen & Keultjes 2002): parameters, force laws and
//! the vector fields of its three sub-models in polar and stationary coordinates.
//!
//! This layer knows nothing of events or sliding: every function is smooth once the
//! friction values are given. See `dynamics` for the Filippov treatment.

pub mod coefs;
pub mod forces;
pub mod forms;
pub mod params;

pub use coefs::{Coefs, PARAM_NAMES, Param};
pub use forces::{Scalar, Sign};
pub use forms::{
    Closure, Contacts, Coordinates, Form, FullPolar, FullStationary, ModelKind, StickSlip,
    WhirlPolar, WhirlStationary,
};
pub use params::{ParamError, ParamValues, Params, physical_range, shown};
