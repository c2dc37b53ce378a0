//! Every forward-mode (AD) derivative the integrator uses, against central finite
//! differences of the f64 code it differentiates.
//!
//! * the Jacobian of each mode's vector field (`rk::field_and_jacobian`), which drives the
//!   variational equation Φ̇ = J Φ;
//! * the gradient of each switching surface of each mode (`integrate::surface_gradient`),
//!   the normal n of every saltation matrix.
//!
//! All five forms, with the paper's parameters (and B_2 > 0 once, so that the ψ2 terms are
//! differentiated too), several ω, every mode of the exact policy (the bit slipping either
//! way or sticking; the wall free, slipping either way or rolling; stick and rolling at
//! once) and every mode of the switch policy (the same plus the saturated states), each at
//! several pseudo-random states with r > 0.2 (r > R_c = 1 in contact). A mode's field is
//! defined on the whole state space, so the states need not be on the mode's region, with one
//! exception: a slipping bit's friction −s T_0/(1 + δ s w) has a pole at s w = −1/δ, so
//! there the bit is put on its own side (s w > 0), as it is along any trajectory.
//!
//! Tolerance: with step h_j = 1e-6 max(1, |z_j|), the central difference has truncation
//! error h² |f'''|/6 ≈ 1e-12 |f'''| and rounding error ε |f| / h ≈ 1e-16 |f| / 1e-6 = 1e-10
//! |f|; for these fields (entries and derivatives of order 1–10², 1/r ≤ 5) both are below
//! 1e-8 relative to max(1, max |J|). [`FD_AGREE`] = 1e-7 of that is the bound: well above the
//! finite-difference error, and far below any wrong derivative term (which is of order 1
//! relative).

use nalgebra::{SMatrix, SVector};
use stickwhirl::dynamics::integrate::surface_gradient;
use stickwhirl::dynamics::rk::field_and_jacobian;
use stickwhirl::dynamics::{Filippov, Friction, Mode, Wall};
use stickwhirl::model::*;

/// Central differences against AD, relative to max(1, max |J|) (see the module comment).
const FD_AGREE: f64 = 1e-7;
/// The AD value and the f64 value of the same field are the same arithmetic.
const SAME_VALUE: f64 = 1e-14;

/// splitmix64: a reproducible stream of uniform numbers in [0, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

/// A random stationary state (x, y, ẋ, ẏ, φ, φ̇) for `mode`: r ∈ (1.05, 3) in contact,
/// (0.2, 3) otherwise; a slipping bit on its own side (w = ω + φ̇ of sign s, |w| ∈ (0.1, 4)),
/// a sticking or saturated bit near w = 0.
fn random_state(rng: &mut Rng, mode: Mode, omega: f64) -> [f64; 6] {
    let r = if mode.in_contact() { rng.range(1.05, 3.0) } else { rng.range(0.2, 3.0) };
    let alpha = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
    let w = match mode.bit {
        Some(Friction::Slipping(s)) => s.value() * rng.range(0.1, 4.0),
        Some(_) => rng.range(-0.05, 0.05),
        None => rng.range(-3.0, 3.0),
    };
    [
        r * alpha.cos(),
        r * alpha.sin(),
        rng.range(-3.0, 3.0),
        rng.range(-3.0, 3.0),
        rng.range(-1.0, 1.0),
        w - omega,
    ]
}

/// The friction states of one contact under a policy.
fn frictions(switch: bool) -> Vec<Friction> {
    use Friction::*;
    let mut f = vec![Slipping(Sign::Pos), Slipping(Sign::Neg), Sticking];
    if switch {
        f.extend([Saturated(Sign::Pos), Saturated(Sign::Neg)]);
    }
    f
}

/// Every mode a form with these contacts can be in, under the exact or the switch policy.
fn modes(contacts: Contacts, switch: bool) -> Vec<Mode> {
    let bits: Vec<Option<Friction>> =
        if contacts.bit { frictions(switch).into_iter().map(Some).collect() } else { vec![None] };
    let walls: Vec<Option<Wall>> = if contacts.wall {
        let mut w = vec![Some(Wall::Free)];
        w.extend(frictions(switch).into_iter().map(|f| Some(Wall::Contact(f))));
        w
    } else {
        vec![None]
    };
    let mut out = Vec::new();
    for &bit in &bits {
        for &wall in &walls {
            out.push(Mode { bit, wall });
        }
    }
    out
}

/// Largest differences found, relative to max(1, max |exact|).
#[derive(Default, Debug)]
struct Worst {
    jacobian: f64,
    gradient: f64,
    checked_fields: usize,
    checked_surfaces: usize,
}

/// Central-difference step for component j.
fn step(z: f64) -> f64 {
    1e-6 * z.abs().max(1.0)
}

/// Central differences of a map g: R^N → R^M at z.
fn central<const N: usize, const M: usize>(
    g: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    z: &SVector<f64, N>,
) -> SMatrix<f64, M, N> {
    let mut j = SMatrix::<f64, M, N>::zeros();
    for c in 0..N {
        let h = step(z[c]);
        let (mut zp, mut zm) = (*z, *z);
        zp[c] += h;
        zm[c] -= h;
        j.set_column(c, &((g(&zp) - g(&zm)) / (2.0 * h)));
    }
    j
}

fn rel_diff<const N: usize, const M: usize>(
    ad: &SMatrix<f64, M, N>,
    fd: &SMatrix<f64, M, N>,
) -> f64 {
    (ad - fd).amax() / fd.amax().max(1.0)
}

/// Check every mode's Jacobian and every surface gradient of `sys` at `states` random
/// states per mode.
fn check<F: Form<N> + Copy, const N: usize>(
    sys: &Filippov<F, N>,
    modes: &[Mode],
    seed: u64,
    worst: &mut Worst,
) {
    const STATES: usize = 6;
    let mut rng = Rng(seed);
    for &mode in modes {
        for _ in 0..STATES {
            let s = random_state(&mut rng, mode, sys.form.omega());
            let z = sys.form.from_stationary(&s);

            let (f, jac) = field_and_jacobian(sys, mode, &z);
            let f64_field = sys.field(mode, &z);
            let dv = (f - f64_field).amax() / f64_field.amax().max(1.0);
            assert!(dv < SAME_VALUE, "{mode:?} at {z:?}: AD value {f:?} vs {f64_field:?}");
            let fd = central(|z| sys.field(mode, z), &z);
            let d = rel_diff(&jac, &fd);
            assert!(
                d < FD_AGREE,
                "{} at z = {z:?}: Jacobian\nAD {jac}\nFD {fd}\nrelative difference {d:e}",
                mode.describe()
            );
            worst.jacobian = worst.jacobian.max(d);
            worst.checked_fields += 1;

            for &surface in sys.surfaces(mode).as_slice() {
                let grad = surface_gradient(sys, mode, surface, &z);
                let g = |z: &SVector<f64, N>| SVector::<f64, 1>::from([sys.surface_value(mode, surface, z)]);
                let fd = central(g, &z).transpose();
                let d = rel_diff(&grad, &fd);
                assert!(
                    d < FD_AGREE,
                    "{} surface {surface:?} at z = {z:?}: gradient\nAD {grad}\nFD {fd}\nrelative difference {d:e}",
                    mode.describe()
                );
                worst.gradient = worst.gradient.max(d);
                worst.checked_surfaces += 1;
            }
        }
    }
}

/// Both policies of a form: the exact one with its modes, the switch one (η = 0.05) with
/// its modes, which add the saturated states.
fn check_form<F: Form<N> + Copy, const N: usize>(form: F, seed: u64, worst: &mut Worst) {
    check(&Filippov::exact(form), &modes(F::CONTACTS, false), seed, worst);
    check(&Filippov::switch(form, 0.05), &modes(F::CONTACTS, true), seed ^ 0xabcd, worst);
}

const OMEGAS: [f64; 4] = [0.5, 2.0, 5.0, 11.5];

fn params_sets() -> [Params; 2] {
    [Params::leine2002(), Params::leine2002().with("B2", 0.3).unwrap()]
}

fn report(name: &str, worst: &Worst) {
    eprintln!(
        "{name}: {} fields, {} surfaces; worst relative difference Jacobian {:e}, gradient {:e}",
        worst.checked_fields, worst.checked_surfaces, worst.jacobian, worst.gradient
    );
}

#[test]
fn stick_slip_jacobians() {
    let mut worst = Worst::default();
    for (i, &omega) in OMEGAS.iter().enumerate() {
        check_form(StickSlip { params: Params::leine2002(), omega }, 100 + i as u64, &mut worst);
    }
    report("StickSlip", &worst);
}

#[test]
fn whirl_polar_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(WhirlPolar { params, omega }, 200 + 10 * k as u64 + i as u64, &mut worst);
        }
    }
    report("WhirlPolar", &worst);
}

#[test]
fn whirl_stationary_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(WhirlStationary { params, omega }, 300 + 10 * k as u64 + i as u64, &mut worst);
        }
    }
    report("WhirlStationary", &worst);
}

#[test]
fn full_polar_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(FullPolar { params, omega }, 400 + 10 * k as u64 + i as u64, &mut worst);
        }
    }
    report("FullPolar", &worst);
}

#[test]
fn full_stationary_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(FullStationary { params, omega }, 500 + 10 * k as u64 + i as u64, &mut worst);
        }
    }
    report("FullStationary", &worst);
}
