//! Closed-form results of the Stick-slip Whirl Model (Leine, van Campen & Keultjes 2002,
//! Sections 7.2–7.4): the critical speeds ω_c, ω_c,a, ω_c,b, ω_b, ω_d, the touch point ω_f,
//! the pure-rolling radius r_p, the stiff-wall contact forces and the slope ∂r_s/∂ω at f.
//!
//! This crate depends on nothing numerical of the main crate on purpose: its formulas are
//! derived and proved separately (SymPy scripts beside this crate, with golden values), and
//! the main crate's continuation is checked against them, not the other way round.
//!
//! Status: skeleton. The parameter record is here; the formulas, their derivations and the
//! errata arrive with the bifurcation issue.

/// The parameters the closed forms use (the paper's Appendix C symbols), as plain numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhirlParameters {
    /// Rotor mass m [kg].
    pub m: f64,
    /// Lateral structural damping c [N s/m].
    pub c: f64,
    /// Lateral bending stiffness k [N/m].
    pub k: f64,
    /// Added fluid mass m_f [kg].
    pub m_f: f64,
    /// Fluid damping D [N s/m].
    pub d: f64,
    /// Rotor radius R [m].
    pub r: f64,
    /// Clearance R_c = R_b − R [m].
    pub r_c: f64,
    /// Wall stiffness k_b [N/m].
    pub k_b: f64,
    /// Rotor–wall friction coefficient μ_b.
    pub mu_b: f64,
    /// Nonlinear fluid stiffness B_1 [N/m³].
    pub b1: f64,
    /// Nonlinear fluid damping B_2 [N s/m³].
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
