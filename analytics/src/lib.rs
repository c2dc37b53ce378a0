//! Closed-form results of the Stick-slip Whirl Model (Leine, van Campen & Keultjes 2002,
//! Sections 7.2–7.4): the critical speeds ω_c, ω_c,a, ω_c,b, ω_b, ω_d, the touch point ω_f,
//! the pure-rolling radius r_p, the stiff-wall contact forces and the slope ∂r_s/∂ω at f.
//!
//! This crate depends on nothing numerical of the main crate on purpose: its formulas are
//! derived and proved separately (SymPy scripts beside this crate, with golden values), and
//! the main crate's continuation is checked against them, not the other way round.
//!
//! Each formula is a plain function of [`WhirlParameters`] (and ω where needed) returning
//! `Result<f64, Undefined>`; its doc names the paper's equation and the assumptions it is
//! derived under. Where the derivation disagrees with the paper as printed, the derivation
//! is implemented and the difference is listed in `ERRATA.md`. The expressions between the
//! `// sympy: begin NAME` / `// sympy: end VAR` comments are read by `derive/derive.py`,
//! which derives each result from the equilibrium equations of (7.4) and proves the Rust
//! expression equal to it; it also writes the golden values that `tests/goldens.rs` checks.
//! Those blocks are kept to a small Rust subset (`let`, arithmetic, `.powi`, `.sqrt`, the
//! guards of [`error`] and calls of other marked functions) so the script can translate them.
//!
//! Modules follow the paper: [`no_contact`] (7.2), [`rolling`] (7.3), [`slipping`] (7.4);
//! [`table`] collects the scalar results of a parameter set.
//!
//! ```
//! use stickwhirl_analytics::{WhirlParameters, closed_forms, omega_c, r_p};
//!
//! let p = WhirlParameters::LEINE2002;
//! assert!((omega_c(&p).unwrap() - 6.4_f64.sqrt()).abs() < 1e-15);
//! for entry in closed_forms(&p) {
//!     match &entry.value {
//!         Ok(v) => println!("{} = {v} ({}; {})", entry.key, entry.equation, entry.assumption),
//!         Err(why) => println!("{}: undefined, {why}", entry.key),
//!     }
//! }
//! // Below ω_b the rotor does not press on the wall: no pure rolling.
//! assert!(r_p(&p, 0.25).is_err());
//! ```

pub mod error;
pub mod no_contact;
pub mod rolling;
pub mod slipping;
pub mod table;

pub use error::Undefined;
pub use no_contact::{omega_c, omega_ca, omega_cb, omega_e, omega_e2, omega_f};
pub use rolling::{
    omega_b, omega_d, omega_d_approx, r_p, r_p_table, rolling_normal_force,
    rolling_tangential_force, stiff_wall_normal_force, stiff_wall_tangential_force,
};
pub use slipping::{drs_domega_f, drs_domega_f_case_a, drs_domega_f_case_b};
pub use table::{ClosedForm, KEYS, closed_forms};

/// The parameters the closed forms use (the paper's Appendix C symbols), as plain numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhirlParameters {
    /// Rotor mass m \[kg\].
    pub m: f64,
    /// Lateral structural damping c \[N s/m\].
    pub c: f64,
    /// Lateral bending stiffness k \[N/m\].
    pub k: f64,
    /// Added fluid mass m_f \[kg\].
    pub m_f: f64,
    /// Fluid damping D \[N s/m\].
    pub d: f64,
    /// Rotor radius R \[m\].
    pub r: f64,
    /// Clearance R_c = R_b − R \[m\].
    pub r_c: f64,
    /// Wall stiffness k_b \[N/m\].
    pub k_b: f64,
    /// Rotor–wall friction coefficient μ_b.
    pub mu_b: f64,
    /// Nonlinear fluid stiffness B_1 \[N/m³\].
    pub b1: f64,
    /// Nonlinear fluid damping B_2 \[N s/m³\].
    pub b2: f64,
}

impl WhirlParameters {
    /// Appendix C of the paper.
    pub const LEINE2002: WhirlParameters = WhirlParameters {
        m: 1.0,
        c: 0.3,
        k: 1.0,
        m_f: 1.0,
        d: 0.1,
        r: 2.0,
        r_c: 1.0,
        k_b: 50.0,
        mu_b: 0.5,
        b1: 0.1,
        b2: 0.0,
    };

    /// Total lateral mass m_a = m + m_f.
    pub fn m_a(&self) -> f64 {
        self.m + self.m_f
    }
}
