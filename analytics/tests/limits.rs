//! The closed forms against each other and against the equilibrium equations themselves:
//! limiting cases agree with the general formula in their limits, the defining equations
//! hold at the computed points, and the slope at f agrees with a finite difference of the
//! slipping equilibria solved by Newton's method from (7.28), (7.29).

use stickwhirl_analytics::{self as an, WhirlParameters};

const P: WhirlParameters = WhirlParameters::LEINE2002;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The parameter set with B2 > 0 of the goldens (`fluid_b2`).
fn with_b2() -> WhirlParameters {
    WhirlParameters {
        m: 1.5,
        c: 0.2,
        k: 2.0,
        m_f: 0.8,
        d: 0.3,
        r: 1.0,
        r_c: 0.8,
        k_b: 400.0,
        mu_b: 0.3,
        b1: 0.5,
        b2: 0.05,
    }
}

#[test]
fn omega_c_tends_to_case_a_as_d_vanishes_and_to_case_b_as_c_vanishes() {
    let ca = an::omega_ca(&P).unwrap();
    let cb = an::omega_cb(&P).unwrap();
    assert!(rel(an::omega_c(&WhirlParameters { d: 0.0, ..P }).unwrap(), ca) < 1e-15);
    assert!(rel(an::omega_c(&WhirlParameters { c: 0.0, ..P }).unwrap(), cb) < 1e-15);
    // First order in D/c (resp. c/D): the error shrinks tenfold with each step.
    let mut last = f64::INFINITY;
    for e in [1e-2, 1e-3, 1e-4, 1e-5] {
        let err_a = rel(an::omega_c(&WhirlParameters { d: e, ..P }).unwrap(), ca);
        let err_b = rel(an::omega_c(&WhirlParameters { c: e, ..P }).unwrap(), cb);
        assert!(
            err_a < 2.0 * e / P.c && err_b < 2.0 * e / P.d,
            "{e}: {err_a} {err_b}"
        );
        assert!(err_a < last);
        last = err_a;
    }
}

#[test]
fn omega_c_lies_between_the_true_bounds() {
    // min(ω_ca, ω_cb) ≤ ω_c ≤ √(ω_ca² + ω_cb²) (ERRATA.md: not ω_cb < ω_c < ω_ca).
    for (m, m_f, c, d) in [
        (1.0, 1.0, 0.3, 0.1),
        (2.0, 1.0, 0.3, 0.1),
        (1.0, 0.5, 2.0, 0.1),
    ] {
        let p = WhirlParameters { m, m_f, c, d, ..P };
        let (wc, wa, wb) = (
            an::omega_c(&p).unwrap(),
            an::omega_ca(&p).unwrap(),
            an::omega_cb(&p).unwrap(),
        );
        assert!(wa.min(wb) <= wc && wc <= (wa * wa + wb * wb).sqrt());
        if m_f < m {
            assert!(wc > wa, "the paper's claim ω_c < ω_ca fails here");
        }
    }
}

#[test]
fn omega_f_is_omega_c_without_nonlinear_fluid_terms_and_lies_on_e2() {
    let linear = WhirlParameters {
        b1: 0.0,
        b2: 0.0,
        ..P
    };
    assert!(rel(an::omega_f(&linear).unwrap(), an::omega_c(&linear).unwrap()) < 1e-15);
    // (7.8) at r_e = R_c, ω = ω_f with Ω_e of (7.5).
    for p in [P, with_b2()] {
        let w = an::omega_f(&p).unwrap();
        let om = an::omega_e(&p, p.r_c, w).unwrap();
        let residual =
            p.k + p.b1 * p.r_c.powi(2) - p.m_f * w * w / 4.0 + p.m_f * w * om - p.m_a() * om * om;
        assert!(residual.abs() < 1e-14, "{residual}");
        // e2 grows with ω for B2 = 0 and B1 > 0: ω_c < ω_e2(R_c/2) < ω_f.
        if p.b2 == 0.0 {
            let mid = an::omega_e2(&p, p.r_c / 2.0).unwrap();
            assert!(an::omega_c(&p).unwrap() < mid && mid < w);
        }
    }
}

#[test]
fn stiff_wall_speeds_are_the_roots_of_their_force_conditions() {
    for p in [P, with_b2()] {
        let wb = an::omega_b(&p).unwrap();
        let wd = an::omega_d(&p).unwrap();
        let scale = p.m_a() * wb * wb * p.r * p.r / p.r_c;
        assert!(an::stiff_wall_normal_force(&p, wb).unwrap().abs() < 1e-14 * scale);
        let f_n = an::stiff_wall_normal_force(&p, wd).unwrap();
        let f_t = an::stiff_wall_tangential_force(&p, wd);
        assert!((f_t + p.mu_b * f_n).abs() < 1e-14 * f_n, "{f_t} {f_n}");
        assert!(wd > wb, "damping makes ω_d > ω_b");
        // Rolling holds above ω_d, not between ω_b and ω_d.
        let (above, between) = (wd * 1.01, (wb + wd) / 2.0);
        let slack = |w: f64| {
            p.mu_b * an::stiff_wall_normal_force(&p, w).unwrap()
                - an::stiff_wall_tangential_force(&p, w).abs()
        };
        assert!(slack(above) > 0.0 && slack(between) < 0.0);
    }
}

#[test]
fn omega_d_approx_is_first_order_in_the_damping() {
    // Scale c, D, B2 by t: the error of ω_d² falls like t².
    let err = |t: f64| {
        let p = WhirlParameters {
            c: t * P.c,
            d: t * P.d,
            b2: t * P.b2,
            ..P
        };
        let (exact, approx) = (an::omega_d(&p).unwrap(), an::omega_d_approx(&p).unwrap());
        (exact * exact - approx * approx).abs()
    };
    let (e1, e2, e3) = (err(1e-1), err(1e-2), err(1e-3));
    assert!(e1 > 0.0 && (e1 / e2 - 100.0).abs() < 5.0 && (e2 / e3 - 100.0).abs() < 5.0);
    let undamped = WhirlParameters {
        c: 0.0,
        d: 0.0,
        b2: 0.0,
        ..P
    };
    assert!(
        rel(
            an::omega_d(&undamped).unwrap(),
            an::omega_b(&undamped).unwrap()
        ) < 1e-15
    );
}

#[test]
fn r_p_solves_the_radial_equilibrium_and_tends_to_the_stiff_wall() {
    let p = WhirlParameters { b1: 0.0, ..P };
    for w in [0.5, 1.0, 2.0, 4.0, 8.0] {
        let r = an::r_p(&p, w).unwrap();
        let f_n = an::rolling_normal_force(&p, w, r).unwrap();
        assert!(rel(f_n, p.k_b * (r - p.r_c)) < 1e-13, "ω = {w}");
    }
    // k_b → ∞: r_p → R_c and k_b (r_p − R_c) → F_bN of (7.23), both like 1/k_b.
    let w = 2.0;
    let f_stiff = an::stiff_wall_normal_force(&p, w).unwrap();
    for k_b in [1e4, 1e6, 1e8] {
        let q = WhirlParameters { k_b, ..p };
        let r = an::r_p(&q, w).unwrap();
        assert!((r - p.r_c).abs() < 2.0 * f_stiff / k_b);
        assert!(rel(k_b * (r - p.r_c), f_stiff) < 1e3 / k_b);
    }
}

/// Slipping equilibrium (r_s, Ω_s) near (R_c, Ω_e) at speed ω, by Newton on (7.28), (7.29).
fn slipping_equilibrium(p: &WhirlParameters, w: f64) -> f64 {
    let residual = |r: f64, om: f64| {
        let f_n = p.k_b * (r - p.r_c);
        let e1 = -p.m_a() * om * om * r
            + (p.k - p.m_f * w * w / 4.0 + p.m_f * w * om + p.b1 * r * r) * r
            + f_n;
        let psi2 = p.b2 * r * r;
        let e2 = (p.c + p.d + psi2) * om * r - (p.d + psi2) * w / 2.0 * r + p.mu_b * f_n;
        [e1, e2]
    };
    let (mut r, mut om) = (p.r_c, an::omega_e(p, p.r_c, w).unwrap());
    for _ in 0..50 {
        let f = residual(r, om);
        let h = 1e-7;
        let fr = residual(r + h, om);
        let fo = residual(r, om + h);
        let j = [
            [(fr[0] - f[0]) / h, (fo[0] - f[0]) / h],
            [(fr[1] - f[1]) / h, (fo[1] - f[1]) / h],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let dr = (f[0] * j[1][1] - f[1] * j[0][1]) / det;
        let dom = (j[0][0] * f[1] - j[1][0] * f[0]) / det;
        r -= dr;
        om -= dom;
        if dr.abs() < 1e-15 && dom.abs() < 1e-15 {
            break;
        }
    }
    let f = residual(r, om);
    assert!(
        f[0].abs() < 1e-10 && f[1].abs() < 1e-10,
        "Newton failed: {f:?}"
    );
    r
}

#[test]
fn drs_domega_f_matches_a_finite_difference_of_the_slipping_branch() {
    let stable = WhirlParameters {
        m: 1.0,
        c: 2.0,
        k: 1.0,
        m_f: 0.5,
        d: 0.1,
        r: 1.5,
        r_c: 0.5,
        k_b: 100.0,
        mu_b: 0.2,
        b1: 0.2,
        b2: 0.0,
    };
    for p in [P, stable, with_b2()] {
        let w = an::omega_f(&p).unwrap();
        let h = 1e-4;
        let fd = (slipping_equilibrium(&p, w + h) - slipping_equilibrium(&p, w - h)) / (2.0 * h);
        let slope = an::drs_domega_f(&p).unwrap();
        assert!(rel(fd, slope) < 1e-6, "{fd} vs {slope}");
    }
    // The paper's sign statements: negative for Appendix C, positive for `stable`.
    assert!(an::drs_domega_f(&P).unwrap() < 0.0);
    assert!(an::drs_domega_f(&stable).unwrap() > 0.0);
}

#[test]
fn drs_domega_f_limiting_cases() {
    // Exactly the general formula when their assumptions hold with B1 = 0.
    let a = WhirlParameters {
        d: 0.0,
        b1: 0.0,
        b2: 0.0,
        ..P
    };
    let b = WhirlParameters {
        c: 0.0,
        b1: 0.0,
        b2: 0.0,
        ..P
    };
    assert!(
        rel(
            an::drs_domega_f(&a).unwrap(),
            an::drs_domega_f_case_a(&a).unwrap()
        ) < 1e-14
    );
    assert!(
        rel(
            an::drs_domega_f(&b).unwrap(),
            an::drs_domega_f_case_b(&b).unwrap()
        ) < 1e-14
    );
    // With B1 > 0 they are the leading term for k_b ≫ B1 R_c²: error like B1 R_c² / k_b.
    for k_b in [1e2, 1e4, 1e6] {
        let a = WhirlParameters {
            d: 0.0,
            b2: 0.0,
            k_b,
            ..P
        };
        let b = WhirlParameters {
            c: 0.0,
            b2: 0.0,
            k_b,
            ..P
        };
        let bound = 10.0 * P.b1 * P.r_c.powi(2) / k_b;
        assert!(
            rel(
                an::drs_domega_f(&a).unwrap(),
                an::drs_domega_f_case_a(&a).unwrap()
            ) < bound
        );
        assert!(
            rel(
                an::drs_domega_f(&b).unwrap(),
                an::drs_domega_f_case_b(&b).unwrap()
            ) < bound
        );
    }
    // And the general formula tends to them continuously as D → 0 (resp. c → 0).
    let case_a = an::drs_domega_f_case_a(&WhirlParameters { d: 0.0, ..P }).unwrap();
    let near_a = an::drs_domega_f(&WhirlParameters {
        d: 1e-9,
        b1: 0.0,
        ..P
    })
    .unwrap();
    let exact_a = an::drs_domega_f(&WhirlParameters {
        d: 0.0,
        b1: 0.0,
        ..P
    })
    .unwrap();
    assert!(rel(near_a, exact_a) < 1e-7);
    assert!(case_a < 0.0, "μ_b ω m_f / c > 1 for Appendix C");
    // k_b → ∞: the slope vanishes like 1/k_b (the remark after 7.35).
    let s1 = an::drs_domega_f(&WhirlParameters { k_b: 1e6, ..P }).unwrap();
    let s2 = an::drs_domega_f(&WhirlParameters { k_b: 1e7, ..P }).unwrap();
    assert!((s1 / s2 - 10.0).abs() < 1e-3);
}
