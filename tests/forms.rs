//! The polar and the stationary form of the same model are one vector field written in two
//! coordinate systems, so wherever both are defined (r > 0) they must give the same motion.
//!
//! For random states (r > 0.2), rotary-table speeds ω, friction values (T_f, F_bT) and
//! contact flags, the stationary accelerations (ẍ, ÿ) are carried to polar ones with the
//! paper's Appendix B, r̈ = (ẋ² + ẏ² + x ẍ + y ÿ − ṙ²)/r (10.5), and with
//! Ω̇ = (x ÿ − y ẍ)/r² − 2 ṙ Ω / r (the time derivative of 10.4), and compared with the
//! polar form's r̈ and Ω̇; φ̈ is compared directly. The slip velocity, the slip rates and the
//! coordinate round trip are compared as well. The fluid damping B_2 is drawn at random too,
//! because the paper's B_2 = 0 would leave every ψ2 term untested.
//!
//! The two forms are independent formulas (the polar one never forms x or y, the stationary
//! one never forms α), so a wrong term in either shows as a difference of the size of that
//! term, while a correct pair differs by rounding only. Tolerance: f64 rounding is
//! 1.1e-16 per operation; each quantity is a sum of at most a few dozen rounded terms,
//! amplified at most by 1/r² = 25 (r > 0.2), so its error is below 1e-13 of the size of the
//! terms that make it up. [`ROUNDING`] = 1e-10 of that size, relative, is far above this and
//! far below any modelling error.
//!
//! The sticking closures (stick at the bit, pure rolling at the wall, both at once) solve a
//! 1×1 or 2×2 linear system for the friction values. They must give the same T_f and F_bT in
//! both forms, to [`ROUNDING`], and they must make the held slip rate vanish. The systems are
//! well conditioned: with (ẇ, v̇_rel) = g0 + W (T_f, F_bT), the polar equations give
//! W = [[1/J, (R + r m_f/m_a)/J], [R/J, 1/m_a + R (R + r m_f/m_a)/J]], det W = 1/(m_a J),
//! so for the paper's values (entries ≤ 5, det = 1/2) the solve amplifies rounding by less
//! than 10². The held rate is the residual of the solve, a rounding error of the terms it
//! sums, and [`STICK_RATE`] = 1e-12 of their size bounds it.

use nalgebra::SVector;
use proptest::prelude::*;
use stickwhirl::dynamics::{Filippov, Friction, Mode, Wall};
use stickwhirl::model::*;

/// Agreement to rounding of two independent formulas (see the module comment).
const ROUNDING: f64 = 1e-10;
/// A held slip rate is a solve residual: rounding of the terms it sums.
const STICK_RATE: f64 = 1e-12;

/// `a` and `b` agree to `tol` relative to `scale` (floored at 1: the model's quantities are
/// of order 1, and a difference that is a cancellation of order-1 terms is absolute).
fn agree(what: &str, a: f64, b: f64, scale: f64, tol: f64) -> Result<(), TestCaseError> {
    let bound = tol * scale.max(1.0);
    prop_assert!(
        (a - b).abs() <= bound,
        "{what}: {a} vs {b}, difference {:e} > {bound:e}",
        (a - b).abs()
    );
    Ok(())
}

fn params(b2: f64) -> Params {
    Params::leine2002().with("B2", b2).unwrap()
}

/// A closure as the Filippov layer makes them: F_bT acts in contact only (out of contact
/// F_bN = 0, and |F_bT| ≤ μ_b F_bN leaves F_bT = 0). Out of contact with F_bT ≠ 0 the two
/// forms do differ: the polar form applies F_bT in Ω̇ and in T_b, the stationary form only in
/// T_b. No closure of the Filippov layer is of that kind, so the case is left out here.
fn closure(contact: bool, t_f: f64, f_bt: f64) -> Closure<f64> {
    Closure {
        contact,
        t_f,
        f_bt: if contact { f_bt } else { 0.0 },
    }
}

/// A stationary state (x, y, ẋ, ẏ, φ, φ̇) with r > 0.2.
fn state() -> impl Strategy<Value = [f64; 6]> {
    (
        -3.0..3.0f64,
        -3.0..3.0f64,
        -3.0..3.0f64,
        -3.0..3.0f64,
        -1.0..1.0f64,
        -3.0..3.0f64,
    )
        .prop_filter("r > 0.2", |s| s.0.hypot(s.1) > 0.2)
        .prop_map(|(x, y, xd, yd, phi, phid)| [x, y, xd, yd, phi, phid])
}

/// Polar accelerations (r̈, Ω̇) from stationary ones by Appendix B, with the size of the
/// terms each one sums (for the rounding tolerance).
fn polar_accelerations(s: &[f64; 6], xdd: f64, ydd: f64) -> ([f64; 2], [f64; 2]) {
    let [x, y, xd, yd, ..] = *s;
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let rd = (x * xd + y * yd) / r;
    let om = (x * yd - y * xd) / r2;
    let r_dd = (xd * xd + yd * yd + x * xdd + y * ydd - rd * rd) / r;
    let om_d = (x * ydd - y * xdd) / r2 - 2.0 * rd * om / r;
    let r_dd_size = (xd * xd + yd * yd + (x * xdd).abs() + (y * ydd).abs() + rd * rd) / r;
    let om_d_size = ((x * ydd).abs() + (y * xdd).abs()) / r2 + (2.0 * rd * om / r).abs();
    ([r_dd, om_d], [r_dd_size, om_d_size])
}

/// The full model: the two forms at one state with one closure.
fn check_full(s: [f64; 6], omega: f64, b2: f64, cl: Closure<f64>) -> Result<(), TestCaseError> {
    let p = params(b2);
    let polar = FullPolar { params: p, omega };
    let stat = FullStationary { params: p, omega };
    let zp = polar.from_stationary(&s);
    let zs = stat.from_stationary(&s);
    let dp = polar.derivative(&zp, &cl);
    let ds = stat.derivative(&zs, &cl);

    let ([r_dd, om_d], [r_size, om_size]) = polar_accelerations(&s, ds[2], ds[3]);
    agree("r̈", dp[1], r_dd, r_size + dp[1].abs(), ROUNDING)?;
    agree("Ω̇", dp[2], om_d, om_size + dp[2].abs(), ROUNDING)?;
    // φ̈ sums k_φ φ, T_f, T_b and the fluid torque r |F_f|, whose largest terms are
    // m_f r |(ẍ, ÿ)| and r² (m_f w²/4 + ψ1): those bound the size of the rounding.
    let w = omega + s[5];
    let r = zp[0];
    let torque_size = p.k_phi * s[4].abs()
        + cl.t_f.abs()
        + p.r * cl.f_bt.abs()
        + r * p.m_f * (ds[2].abs() + ds[3].abs())
        + r * r * (p.m_f * w * w / 4.0 + p.b1 * r * r + (p.d + p.b2 * r * r) * w.abs())
        + r * (s[2].abs() + s[3].abs()) * (p.m_f * w.abs() + p.d + p.b2 * r * r);
    agree("φ̈", dp[4], ds[5], torque_size / p.j, ROUNDING)?;

    // v_rel = Ω r + w R, and its rate with the respective derivatives.
    let vp = polar.slip_velocity(&zp);
    let vs = stat.slip_velocity(&zs);
    agree(
        "v_rel",
        vp,
        vs,
        (zp[2] * r).abs() + (w * p.r).abs(),
        ROUNDING,
    )?;
    let [wdp, vdp] = polar.slip_rates(&zp, &dp);
    let [wds, vds] = stat.slip_rates(&zs, &ds);
    agree("ẇ", wdp, wds, torque_size / p.j, ROUNDING)?;
    let vd_size = r * om_size + (zp[2] * zp[1]).abs() + p.r * torque_size / p.j;
    agree("v̇_rel", vdp, vds, vd_size, ROUNDING)?;

    // The round trip through polar coordinates, with α = atan2(y, x).
    let back = polar.to_stationary(&zp, s[1].atan2(s[0]));
    let size = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, (a, b)) in back.iter().zip(&s).enumerate() {
        agree(&format!("round trip [{i}]"), *a, *b, size, ROUNDING)?;
    }
    let back = stat.to_stationary(&zs, 0.0);
    prop_assert_eq!(back, s);
    Ok(())
}

/// The Whirl Model (w ≡ ω): the same lateral comparisons.
fn check_whirl(s: [f64; 6], omega: f64, b2: f64, cl: Closure<f64>) -> Result<(), TestCaseError> {
    let p = params(b2);
    let polar = WhirlPolar { params: p, omega };
    let stat = WhirlStationary { params: p, omega };
    let zp = polar.from_stationary(&s);
    let zs = stat.from_stationary(&s);
    let dp = polar.derivative(&zp, &cl);
    let ds = stat.derivative(&zs, &cl);

    let ([r_dd, om_d], [r_size, om_size]) = polar_accelerations(&s, ds[2], ds[3]);
    agree("r̈", dp[1], r_dd, r_size + dp[1].abs(), ROUNDING)?;
    agree("Ω̇", dp[2], om_d, om_size + dp[2].abs(), ROUNDING)?;

    let r = zp[0];
    let vp = polar.slip_velocity(&zp);
    let vs = stat.slip_velocity(&zs);
    agree(
        "v_rel",
        vp,
        vs,
        (zp[2] * r).abs() + (omega * p.r).abs(),
        ROUNDING,
    )?;
    let [wdp, vdp] = polar.slip_rates(&zp, &dp);
    let [wds, vds] = stat.slip_rates(&zs, &ds);
    prop_assert_eq!((wdp, wds), (0.0, 0.0), "ẇ ≡ 0 in the Whirl Model");
    agree(
        "v̇_rel",
        vdp,
        vds,
        r * om_size + (zp[2] * zp[1]).abs(),
        ROUNDING,
    )?;

    let back = polar.to_stationary(&zp, s[1].atan2(s[0]));
    let size = s[..4].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..4 {
        agree(&format!("round trip [{i}]"), back[i], s[i], size, ROUNDING)?;
    }
    prop_assert_eq!(&back[4..], &[0.0, 0.0]);
    prop_assert_eq!(
        stat.to_stationary(&zs, 0.0),
        [s[0], s[1], s[2], s[3], 0.0, 0.0]
    );
    Ok(())
}

/// The modes with at least one sticking contact, for a form with both contacts.
fn sticking_modes() -> Vec<Mode> {
    use Friction::*;
    let slip = [Slipping(Sign::Pos), Slipping(Sign::Neg)];
    let mut modes = vec![Mode {
        bit: Some(Sticking),
        wall: Some(Wall::Free),
    }];
    for f in slip {
        modes.push(Mode {
            bit: Some(Sticking),
            wall: Some(Wall::Contact(f)),
        });
        modes.push(Mode {
            bit: Some(f),
            wall: Some(Wall::Contact(Sticking)),
        });
    }
    modes.push(Mode {
        bit: Some(Sticking),
        wall: Some(Wall::Contact(Sticking)),
    });
    modes
}

/// Size of the terms of the slip rates (ẇ, v̇_rel) for a closure: the rates of the same
/// state with the sticking friction values set to zero, plus the change the sticking values
/// make (W λ). The residual of the solve is a rounding error of these.
fn rate_size<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    z: &SVector<f64, N>,
    cl: &Closure<f64>,
) -> f64 {
    let mut zeroed = *cl;
    if mode.stick() {
        zeroed.t_f = 0.0;
    }
    if mode.pure_rolling() {
        zeroed.f_bt = 0.0;
    }
    let f = &sys.form;
    let g0 = f.slip_rates(z, &f.derivative(z, &zeroed));
    let zd = f.derivative(z, cl);
    let mut size = g0[0].abs() + g0[1].abs();
    // Each rate is assembled from the accelerations of the field (times r, R ≤ 3).
    size += 3.0 * zd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    size
}

/// The held rates vanish: ẇ for stick, v̇_rel for rolling.
fn check_held<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    z: &SVector<f64, N>,
) -> Result<Closure<f64>, TestCaseError> {
    let cl = sys.closure(mode, z);
    let field = sys.field(mode, z);
    let rates = sys.form.slip_rates(z, &field);
    let size = rate_size(sys, mode, z, &cl);
    if mode.stick() {
        agree("held ẇ", rates[0], 0.0, size, STICK_RATE)?;
    }
    if mode.pure_rolling() {
        agree("held v̇_rel", rates[1], 0.0, size, STICK_RATE)?;
    }
    Ok(cl)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn full_model_forms_agree(
        s in state(),
        omega in 0.0..6.0f64,
        b2 in 0.0..0.5f64,
        t_f in -2.0..2.0f64,
        f_bt in -2.0..2.0f64,
        contact in any::<bool>(),
    ) {
        check_full(s, omega, b2, closure(contact, t_f, f_bt))?;
    }

    #[test]
    fn whirl_model_forms_agree(
        s in state(),
        omega in 0.0..6.0f64,
        b2 in 0.0..0.5f64,
        f_bt in -2.0..2.0f64,
        contact in any::<bool>(),
    ) {
        check_whirl(s, omega, b2, closure(contact, 0.0, f_bt))?;
    }

    /// Stick, rolling and both: the same friction values from both forms, and the held rate
    /// zero in each. The closures are solved at any state (a mode's field is defined on the
    /// whole state space), so no projection onto w = 0 or v_rel = 0 is needed; the bit is
    /// put on w = 0 anyway where it sticks, as it is along a sliding motion.
    #[test]
    fn sticking_closures_agree(
        s in state(),
        omega in 0.0..6.0f64,
        b2 in 0.0..0.5f64,
    ) {
        let p = params(b2);
        let polar = Filippov::exact(FullPolar { params: p, omega });
        let stat = Filippov::exact(FullStationary { params: p, omega });
        for mode in sticking_modes() {
            let mut s = s;
            if mode.stick() {
                s[5] = -omega;
            }
            let zp = polar.form.from_stationary(&s);
            let zs = stat.form.from_stationary(&s);
            let cp = check_held(&polar, mode, &zp)?;
            let cs = check_held(&stat, mode, &zs)?;
            prop_assert_eq!(cp.contact, cs.contact);
            // λ = −g0/W: its rounding is that of g0 over W, and W ≥ its smallest value over
            // these states is O(1) (checked by the held-rate residual being O(rounding)).
            let scale = rate_size(&polar, mode, &zp, &cp);
            agree(&format!("T_f in {mode:?}"), cp.t_f, cs.t_f, scale, ROUNDING)?;
            agree(&format!("F_bT in {mode:?}"), cp.f_bt, cs.f_bt, scale, ROUNDING)?;
        }
    }

    #[test]
    fn whirl_rolling_closures_agree(
        s in state(),
        omega in 0.0..6.0f64,
        b2 in 0.0..0.5f64,
    ) {
        let p = params(b2);
        let polar = Filippov::exact(WhirlPolar { params: p, omega });
        let stat = Filippov::exact(WhirlStationary { params: p, omega });
        let mode = Mode { bit: None, wall: Some(Wall::Contact(Friction::Sticking)) };
        let zp = polar.form.from_stationary(&s);
        let zs = stat.form.from_stationary(&s);
        let cp = check_held(&polar, mode, &zp)?;
        let cs = check_held(&stat, mode, &zs)?;
        prop_assert_eq!((cp.t_f, cs.t_f), (0.0, 0.0));
        let scale = rate_size(&polar, mode, &zp, &cp);
        agree("F_bT", cp.f_bt, cs.f_bt, scale, ROUNDING)?;
    }
}
