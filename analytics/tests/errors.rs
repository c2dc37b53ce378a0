//! The `Undefined` errors: which one each failure gives, and its message.

use stickwhirl_analytics::{self as an, Undefined, WhirlParameters};

const P: WhirlParameters = WhirlParameters::LEINE2002;

fn message(r: Result<f64, Undefined>) -> String {
    r.expect_err("expected Undefined").to_string()
}

#[test]
fn not_positive_denominators() {
    let no_damping = WhirlParameters {
        c: 0.0,
        d: 0.0,
        ..P
    };
    assert_eq!(
        message(an::omega_c(&no_damping)),
        "denominator <= 0: c^2 m_f + (D + B2 r_e^2)^2 m = 0 is not > 0"
    );
    assert_eq!(
        message(an::omega_e(&no_damping, 0.5, 1.0)),
        "denominator <= 0: c + D + B2 r_e^2 = 0 is not > 0"
    );
    assert_eq!(
        message(an::omega_ca(&WhirlParameters { m_f: 0.0, ..P })),
        "denominator <= 0: m_f = 0 is not > 0"
    );
    assert_eq!(
        message(an::omega_b(&WhirlParameters { r_c: -1.0, ..P })),
        "denominator <= 0: R_c = -1 is not > 0"
    );
    assert_eq!(
        message(an::omega_d(&WhirlParameters { mu_b: 0.0, ..P })),
        "denominator <= 0: mu_b A = 0 is not > 0"
    );
    assert_eq!(
        message(an::drs_domega_f_case_a(&WhirlParameters { c: 0.0, ..P })),
        "denominator <= 0: c = 0 is not > 0"
    );
    // ω beyond 2 √((k + k_b)/m_f): (7.21) has no positive root.
    assert_eq!(
        message(an::r_p(&P, 16.0)),
        "denominator <= 0: k + k_b - omega^2 m_f/4 = -13 is not > 0"
    );
    assert_eq!(
        message(an::rolling_normal_force(&P, 1.0, 0.0)),
        "denominator <= 0: r = 0 is not > 0"
    );
}

#[test]
fn no_real_roots() {
    let negative_k = WhirlParameters {
        k: -1.0,
        b1: 0.0,
        ..P
    };
    assert_eq!(
        message(an::omega_ca(&negative_k)),
        "no real root: k / m_f = -1 < 0"
    );
    assert!(matches!(
        an::omega_c(&negative_k),
        Err(Undefined::NoRealRoot { what: "omega^2 of (7.8)", value }) if value < 0.0
    ));
    assert!(matches!(
        an::omega_b(&negative_k),
        Err(Undefined::NoRealRoot { value, .. }) if value < 0.0
    ));
    // k < 0 without damping: (7.26) has the roots ±ω_b, and ω_b² < 0.
    let undamped = WhirlParameters {
        c: 0.0,
        d: 0.0,
        ..negative_k
    };
    assert!(
        message(an::omega_d(&undamped)).starts_with("no real root: discriminant of (7.26) = -")
    );
}

#[test]
fn vanishing_bracket_is_a_vertical_tangent() {
    // Case (a) with ω_f = 2 √(k/m_f) = 2 and μ_b ω m_f / c = 0.5 · 2 / 1 = 1.
    let p = WhirlParameters {
        c: 1.0,
        d: 0.0,
        b1: 0.0,
        ..P
    };
    assert_eq!(
        message(an::drs_domega_f_case_a(&p)),
        "denominator = 0: 1 - mu_b omega m_f / c = 0"
    );
}

#[test]
fn rolling_conditions() {
    // Just above the wall at low speed the rotor does not reach it: F_bN < 0.
    let err = an::r_p(&P, 0.25).unwrap_err();
    let Undefined::NoContact { f_bn } = err else {
        panic!("{err:?}")
    };
    assert!(f_bn < 0.0);
    assert_eq!(
        err.to_string(),
        format!(
            "no contact: F_bN = k_b (r_p - R_c) = {f_bn} is not > 0 (pure rolling condition 2)"
        )
    );
    // A weak friction coefficient cannot hold the rolling.
    let slippery = WhirlParameters { mu_b: 0.01, ..P };
    let err = an::r_p(&slippery, 2.0).unwrap_err();
    let Undefined::Slips { f_bt, limit } = err else {
        panic!("{err:?}")
    };
    assert!(f_bt > limit && limit > 0.0);
    assert_eq!(
        err.to_string(),
        format!("slipping: |F_bT| = {f_bt} exceeds mu_b F_bN = {limit} (pure rolling condition 3)")
    );
    // The table carries the errors along.
    let table = an::closed_forms(&WhirlParameters { mu_b: 0.0, ..P });
    let d = table.iter().find(|e| e.key == "omega_d").unwrap();
    assert!(matches!(
        d.value,
        Err(Undefined::NotPositive { what: "mu_b A", .. })
    ));
}

#[test]
fn nan_parameters_are_undefined_not_nan() {
    let p = WhirlParameters { c: f64::NAN, ..P };
    assert!(matches!(
        an::omega_e(&p, 0.5, 1.0),
        Err(Undefined::NotPositive { .. })
    ));
    assert!(an::omega_c(&p).is_err());
    assert!(an::drs_domega_f(&p).is_err());
}
