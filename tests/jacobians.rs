//! Every forward-mode (AD) derivative the integrator uses, against finite differences of
//! the f64 code it differentiates:
//!
//! * the Jacobian of each mode's vector field (`rk::field_and_jacobian`), which drives the
//!   variational equation Φ̇ = J Φ;
//! * the gradient of each switching surface of each mode (`Filippov::surface_gradient`),
//!   the normal n of every saltation matrix.
//!
//! All five forms, with the paper's parameters (and with B_2 = 0.3, so that the ψ2 terms
//! are differentiated too), four values of ω, every mode of the exact policy (the bit
//! slipping either way or sticking; the wall free, slipping either way or rolling; stick and
//! rolling at once) and every mode of the switch policy (the same plus the saturated
//! states), each at six pseudo-random states with r > 0.2 (r > 1.05 > R_c = 1 in contact). A
//! mode's field is defined on the whole state space, so the states need not lie in the
//! mode's region, with one exception: a slipping bit's friction −s T_0/(1 + δ s w) has a pole
//! at s w = −1/δ, so a slipping bit is put on its own side (s w ∈ (0.1, 4)), as along any
//! trajectory.
//!
//! The finite differences are central differences with one Richardson extrapolation,
//! D = (4 D(h) − D(2h))/3 with D(h) = (f(z + h e_j) − f(z − h e_j))/(2h) and
//! h_j = 1e-4 max(1, |z_j|). Why not plain central differences with h = 1e-6: their
//! rounding error is ε_f/h, where ε_f is the rounding error of the f64 field, and in the
//! sliding modes ε_f is not 1e-16. The sticking closure reads W off a unit perturbation of
//! rates g0 of size up to ~4·10², so its held rate keeps a residual ε|g0|²/|W| of up to
//! ~1e-11 (5.2e-12 is seen at T_f ≈ 183), and ε_f/h with h = 1e-6 is then ~1e-5, beyond any
//! useful bound. (That residual is rounding, 1e-14 relative to the terms: see forms.rs.)
//!
//! Tolerance. The extrapolated difference has truncation error h⁴ |f⁽⁵⁾|/30 ≈ 3e-18
//! |f⁽⁵⁾|, below 1e-10 for these fields (the steepest terms are powers of 1/r, r > 0.2), and
//! rounding error 1.5 ε_f/h. Away from sliding ε_f ≈ 1e-13 (terms ≤ 10³), giving ≈ 1e-9.
//! In a sliding mode ε_f ≈ ε|g0|²/|W| grows with the square of the held forces, which are
//! large only in contact: there ε_f ≤ 4e-11 and 1.5 ε_f/h ≤ 6e-7 absolute, while max |J| ≥
//! k_b/(2 m_a) ≈ 12 (the wall stiffness). Relative to max(1, max |J|) the error is below
//! 5e-8 in every case, so [`FD_AGREE`] = 1e-7 bounds the method's error, while a wrong
//! derivative term is of order 1 relative. (Measured: below 1e-9.)

use nalgebra::{SMatrix, SVector};
use stickwhirl::dynamics::rk::field_and_jacobian;
use stickwhirl::dynamics::{Filippov, Friction, Mode, Wall};
use stickwhirl::model::*;

/// Finite differences against AD, relative to max(1, max |J|) (see the module comment).
const FD_AGREE: f64 = 1e-7;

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
    let r = if mode.in_contact() {
        rng.range(1.05, 3.0)
    } else {
        rng.range(0.2, 3.0)
    };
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
    let bits: Vec<Option<Friction>> = if contacts.bit {
        frictions(switch).into_iter().map(Some).collect()
    } else {
        vec![None]
    };
    let walls: Vec<Option<Wall>> = if contacts.wall {
        let mut w = vec![Some(Wall::Free)];
        w.extend(
            frictions(switch)
                .into_iter()
                .map(|f| Some(Wall::Contact(f))),
        );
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

/// Richardson-extrapolated central differences of a map g: R^N → R^M at z, step
/// h_j = 1e-4 max(1, |z_j|) (see the module comment).
fn finite_differences<const N: usize, const M: usize>(
    g: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    z: &SVector<f64, N>,
) -> SMatrix<f64, M, N> {
    let central = |c: usize, h: f64| {
        let (mut zp, mut zm) = (*z, *z);
        zp[c] += h;
        zm[c] -= h;
        // The step actually taken, after rounding of z ± h.
        (g(&zp) - g(&zm)) / (zp[c] - zm[c])
    };
    let mut j = SMatrix::<f64, M, N>::zeros();
    for c in 0..N {
        let h = 1e-4 * z[c].abs().max(1.0);
        j.set_column(c, &((central(c, h) * 4.0 - central(c, 2.0 * h)) / 3.0));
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

            let (_, jac) = field_and_jacobian(sys, mode, &z);
            let fd = finite_differences(|z| sys.field(mode, z), &z);
            let d = rel_diff(&jac, &fd);
            assert!(
                d < FD_AGREE,
                "{} at z = {z:?}: Jacobian\nAD {jac}\nFD {fd}\nrelative difference {d:e}",
                mode.describe()
            );
            worst.jacobian = worst.jacobian.max(d);
            worst.checked_fields += 1;

            for &surface in sys.surfaces(mode).as_slice() {
                let grad = sys.surface_gradient(mode, surface, &z);
                let g = |z: &SVector<f64, N>| {
                    SVector::<f64, 1>::from([sys.surface_value(mode, surface, z)])
                };
                let fd = finite_differences(g, &z).transpose();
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
    check(
        &Filippov::exact(form),
        &modes(F::CONTACTS, false),
        seed,
        worst,
    );
    check(
        &Filippov::switch(form, 0.05),
        &modes(F::CONTACTS, true),
        seed ^ 0xabcd,
        worst,
    );
}

const OMEGAS: [f64; 4] = [0.5, 2.0, 5.0, 11.5];

fn params_sets() -> [Params; 2] {
    [
        Params::leine2002(),
        Params::leine2002().with("B2", 0.3).unwrap(),
    ]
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
        check_form(
            StickSlip {
                params: Params::leine2002(),
                omega,
            },
            100 + i as u64,
            &mut worst,
        );
    }
    report("StickSlip", &worst);
}

#[test]
fn whirl_polar_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(
                WhirlPolar { params, omega },
                200 + 10 * k as u64 + i as u64,
                &mut worst,
            );
        }
    }
    report("WhirlPolar", &worst);
}

#[test]
fn whirl_stationary_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(
                WhirlStationary { params, omega },
                300 + 10 * k as u64 + i as u64,
                &mut worst,
            );
        }
    }
    report("WhirlStationary", &worst);
}

#[test]
fn full_polar_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(
                FullPolar { params, omega },
                400 + 10 * k as u64 + i as u64,
                &mut worst,
            );
        }
    }
    report("FullPolar", &worst);
}

#[test]
fn full_stationary_jacobians() {
    let mut worst = Worst::default();
    for (k, params) in params_sets().into_iter().enumerate() {
        for (i, &omega) in OMEGAS.iter().enumerate() {
            check_form(
                FullStationary { params, omega },
                500 + 10 * k as u64 + i as u64,
                &mut worst,
            );
        }
    }
    report("FullStationary", &worst);
}
