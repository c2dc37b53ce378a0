//! The three models in their coordinate forms: each one a [`Form`], a smooth vector field
//! once the friction values and the contact flag (a [`Closure`]) are fixed.
//!
//! | form | state | equations |
//! |---|---|---|
//! | [`StickSlip`] | φ, φ̇ | (8.1) |
//! | [`WhirlPolar`] | r, ṙ, Ω | (7.4), w ≡ ω |
//! | [`WhirlStationary`] | x, y, ẋ, ẏ | (7.1) with (5.1), (6.4), w ≡ ω |
//! | [`FullPolar`] | r, ṙ, Ω, φ, φ̇ | (9.1) |
//! | [`FullStationary`] | x, y, ẋ, ẏ, φ, φ̇ | (9.1) in x, y |
//!
//! Why a closure and not the force laws inside: the set-valued friction (stick at the bit,
//! pure rolling at the wall) is decided by the Filippov layer in `dynamics`, which solves for
//! the friction that keeps a relative velocity at zero. Because every acceleration is affine
//! in the two friction values (T_f, F_bT), a form only has to evaluate its field for given
//! values; `dynamics` does the rest. The polar forms are singular at r = 0 (α undefined):
//! use a stationary form wherever r = 0 is visited (the pure stick-slip branch P1).

use super::coefs::{Coef, Mixed};
use super::forces::{self, Scalar};
use super::{Coefs, Params};
use nalgebra::SVector;

/// The friction values and contact flag with which a form evaluates its vector field.
#[derive(Clone, Copy, Debug)]
pub struct Closure<D> {
    /// Whether the rotor is in contact with the wall (F_bN = k_b (r − R_c) if so, else 0).
    pub contact: bool,
    /// Bit friction torque T_f.
    pub t_f: D,
    /// Tangential wall force F_bT.
    pub f_bt: D,
}

/// Which frictional contacts a form has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Contacts {
    /// The bit friction T_f(w) acts (torsion is modelled).
    pub bit: bool,
    /// The rotor can touch the wall (lateral motion is modelled).
    pub wall: bool,
}

/// The model names a user can pick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The Stick-slip Whirl Model (9.1).
    Full,
    /// The Whirl Model (7.4): constant rotor speed, no torsion.
    Whirl,
    /// The Stick-slip Model (8.1): no lateral motion.
    StickSlip,
}

/// The coordinates in which the lateral motion is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Coordinates {
    /// r, ṙ, Ω (valid for r > 0).
    Polar,
    /// x, y, ẋ, ẏ (valid everywhere).
    Stationary,
}

/// One coordinate form of one model: dimension `N`, smooth for a fixed [`Closure`].
pub trait Form<const N: usize>: Sync {
    /// Names of the state components, as in the CSV header.
    const NAMES: [&'static str; N];
    /// Which contacts exist.
    const CONTACTS: Contacts;

    /// The parameters.
    fn params(&self) -> &Params;
    /// The rotary-table speed ω.
    fn omega(&self) -> f64;
    /// The indices (of φ, of φ̇) in a form with torsion (9.1), where ω enters the field only
    /// through the rotor speed w = φ̇ + ω and φ̇ enters it only through w and the kinematic
    /// row d φ/dt = φ̇. Then ∂ż/∂ω = ∂ż/∂φ̇ − e_φ. `None` without torsion (w ≡ ω).
    const TWIST: Option<(usize, usize)> = None;
    /// The parameters and ω (see [`Coefs`]).
    fn coefs(&self) -> Coefs<f64> {
        Coefs::of(self.params(), self.omega())
    }
    /// ż for the given friction values, with the parameters `p`.
    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, N>,
        cl: &Closure<D>,
    ) -> SVector<D, N>;
    /// Rotor speed w = ϕ̇ = ω + φ̇ (ω itself where torsion is not modelled).
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, N>) -> D;
    /// Radial displacement r.
    fn radius<D: Scalar>(&self, z: &SVector<D, N>) -> D;
    /// Relative wall velocity v_rel = Ω r + w R (6.2).
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, N>) -> D;
    /// Time derivatives (ẇ, v̇_rel) along ż: the rates the sticking closures hold at zero.
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, N>,
        zdot: &SVector<D, N>,
    ) -> [D; 2];
    /// ż for the given friction values, with the form's own parameters.
    fn derivative<D: Scalar>(&self, z: &SVector<D, N>, cl: &Closure<D>) -> SVector<D, N> {
        self.derivative_in(&self.coefs(), z, cl)
    }
    /// Rotor speed w with the form's own ω.
    fn rotor_speed<D: Scalar>(&self, z: &SVector<D, N>) -> D {
        self.rotor_speed_in(&self.coefs(), z)
    }
    /// Relative wall velocity v_rel with the form's own parameters.
    fn slip_velocity<D: Scalar>(&self, z: &SVector<D, N>) -> D {
        self.slip_velocity_in(&self.coefs(), z)
    }
    /// (ẇ, v̇_rel) along ż with the form's own parameters.
    fn slip_rates<D: Scalar>(&self, z: &SVector<D, N>, zdot: &SVector<D, N>) -> [D; 2] {
        self.slip_rates_in(&self.coefs(), z, zdot)
    }
    /// Put the state exactly on w = 0 (entry into stick). No-op without torsion.
    fn project_stick(&self, _z: &mut SVector<f64, N>) {}
    /// Twist φ (0 without torsion).
    fn twist(&self, _z: &SVector<f64, N>) -> f64 {
        0.0
    }
    /// `Err(reason)` where the coordinates are not valid.
    fn check_domain(&self, _z: &SVector<f64, N>) -> Result<(), &'static str> {
        Ok(())
    }
    /// A state of this form from stationary-form values (x, y, ẋ, ẏ, φ, φ̇); components the
    /// form lacks are dropped. Used to start every form from the same physical state.
    /// (A method, not a constructor: a form's coordinates are its own business.)
    #[allow(clippy::wrong_self_convention)]
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, N>;
    /// The stationary-form values (x, y, ẋ, ẏ, φ, φ̇) of a state, with α = `alpha` for
    /// polar forms (their state does not carry α).
    fn to_stationary(&self, z: &SVector<f64, N>, alpha: f64) -> [f64; 6];
}

fn normal_force<P: Coef, D: Mixed<P>>(p: &Coefs<P>, r: D, contact: bool) -> D {
    if contact {
        forces::normal_force(p, r)
    } else {
        D::zero()
    }
}

/// F_bT as applied: there is no wall force of either kind out of contact, whatever the
/// closure holds (so that both forms treat a stray value alike).
fn tangential_force<D: Scalar>(cl: &Closure<D>) -> D {
    if cl.contact { cl.f_bt } else { D::zero() }
}

macro_rules! form_common {
    () => {
        fn params(&self) -> &Params {
            &self.params
        }
        fn omega(&self) -> f64 {
            self.omega
        }
    };
}

/// The Stick-slip Model (8.1): J φ̈ = −k_φ φ + T_f(ω + φ̇); state (φ, φ̇).
#[derive(Clone, Copy, Debug)]
pub struct StickSlip {
    pub params: Params,
    pub omega: f64,
}

impl Form<2> for StickSlip {
    const NAMES: [&'static str; 2] = ["phi", "phidot"];
    const TWIST: Option<(usize, usize)> = Some((0, 1));
    const CONTACTS: Contacts = Contacts {
        bit: true,
        wall: false,
    };
    form_common!();

    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 2>,
        cl: &Closure<D>,
    ) -> SVector<D, 2> {
        let zero = D::zero();
        SVector::from([z[1], forces::torsion(p, z[0], cl.t_f, zero, zero)])
    }
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 2>) -> D {
        z[1] + p.omega
    }
    fn radius<D: Scalar>(&self, _z: &SVector<D, 2>) -> D {
        D::zero()
    }
    /// With r ≡ 0 the rotor surface moves at v_rel = w R (it never touches the wall).
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 2>) -> D {
        self.rotor_speed_in(p, z) * p.r
    }
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        _p: &Coefs<P>,
        _z: &SVector<D, 2>,
        zdot: &SVector<D, 2>,
    ) -> [D; 2] {
        [zdot[1], D::zero()]
    }
    fn project_stick(&self, z: &mut SVector<f64, 2>) {
        z[1] = -self.omega;
    }
    fn twist(&self, z: &SVector<f64, 2>) -> f64 {
        z[0]
    }
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, 2> {
        SVector::from([s[4], s[5]])
    }
    fn to_stationary(&self, z: &SVector<f64, 2>, _alpha: f64) -> [f64; 6] {
        [0.0, 0.0, 0.0, 0.0, z[0], z[1]]
    }
}

/// Polar lateral part shared by the Whirl and full polar forms: (ṙ, r̈, Ω̇) and T_b + T_d.
fn polar_lateral<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    lat: [D; 3],
    w: D,
    cl: &Closure<D>,
) -> ([D; 3], D) {
    let (f_bn, f_bt) = (normal_force(p, lat[0], cl.contact), tangential_force(cl));
    let (r_dd, om_d) = forces::lateral_polar(p, lat, w, f_bn, f_bt);
    let torque = forces::contact_torque(p, f_bt) + forces::fluid_torque_polar(p, lat, om_d, w);
    ([lat[1], r_dd, om_d], torque)
}

fn polar_check(r: f64) -> Result<(), &'static str> {
    if r > 0.0 {
        Ok(())
    } else {
        Err("r reached 0, where polar coordinates are singular; use stationary coordinates")
    }
}

/// v̇_rel = Ω̇ r + Ω ṙ + ẇ R for the polar forms.
fn polar_slip_rate<P: Coef, D: Mixed<P>>(p: &Coefs<P>, [r, rd, om]: [D; 3], om_d: D, w_d: D) -> D {
    om_d * r + om * rd + w_d * p.r
}

fn polar_from_stationary(s: &[f64; 6]) -> [f64; 3] {
    let r = s[0].hypot(s[1]);
    let rd = (s[0] * s[2] + s[1] * s[3]) / r;
    let om = (s[0] * s[3] - s[1] * s[2]) / (r * r);
    [r, rd, om]
}

fn polar_to_stationary([r, rd, om]: [f64; 3], alpha: f64) -> [f64; 4] {
    let (sa, ca) = alpha.sin_cos();
    [r * ca, r * sa, rd * ca - r * om * sa, rd * sa + r * om * ca]
}

/// The Whirl Model (7.4): state (r, ṙ, Ω), rotor speed w ≡ ω.
#[derive(Clone, Copy, Debug)]
pub struct WhirlPolar {
    pub params: Params,
    pub omega: f64,
}

impl Form<3> for WhirlPolar {
    const NAMES: [&'static str; 3] = ["r", "rdot", "Omega"];
    const CONTACTS: Contacts = Contacts {
        bit: false,
        wall: true,
    };
    form_common!();

    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 3>,
        cl: &Closure<D>,
    ) -> SVector<D, 3> {
        let w = D::lift(p.omega);
        SVector::from(polar_lateral(p, [z[0], z[1], z[2]], w, cl).0)
    }
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, _z: &SVector<D, 3>) -> D {
        D::lift(p.omega)
    }
    fn radius<D: Scalar>(&self, z: &SVector<D, 3>) -> D {
        z[0]
    }
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 3>) -> D {
        z[2] * z[0] + p.omega * p.r
    }
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 3>,
        zd: &SVector<D, 3>,
    ) -> [D; 2] {
        let v = polar_slip_rate(p, [z[0], z[1], z[2]], zd[2], D::zero());
        [D::zero(), v]
    }
    fn check_domain(&self, z: &SVector<f64, 3>) -> Result<(), &'static str> {
        polar_check(z[0])
    }
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, 3> {
        SVector::from(polar_from_stationary(s))
    }
    fn to_stationary(&self, z: &SVector<f64, 3>, alpha: f64) -> [f64; 6] {
        let l = polar_to_stationary([z[0], z[1], z[2]], alpha);
        [l[0], l[1], l[2], l[3], 0.0, 0.0]
    }
}

/// The full Stick-slip Whirl Model (9.1) in polar form: state (r, ṙ, Ω, φ, φ̇).
#[derive(Clone, Copy, Debug)]
pub struct FullPolar {
    pub params: Params,
    pub omega: f64,
}

impl Form<5> for FullPolar {
    const NAMES: [&'static str; 5] = ["r", "rdot", "Omega", "phi", "phidot"];
    const TWIST: Option<(usize, usize)> = Some((3, 4));
    const CONTACTS: Contacts = Contacts {
        bit: true,
        wall: true,
    };
    form_common!();

    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 5>,
        cl: &Closure<D>,
    ) -> SVector<D, 5> {
        let w = z[4] + p.omega;
        let ([rd, r_dd, om_d], torque) = polar_lateral(p, [z[0], z[1], z[2]], w, cl);
        let phi_dd = forces::torsion(p, z[3], cl.t_f, torque, D::zero());
        SVector::from([rd, r_dd, om_d, z[4], phi_dd])
    }
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 5>) -> D {
        z[4] + p.omega
    }
    fn radius<D: Scalar>(&self, z: &SVector<D, 5>) -> D {
        z[0]
    }
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 5>) -> D {
        z[2] * z[0] + self.rotor_speed_in(p, z) * p.r
    }
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 5>,
        zd: &SVector<D, 5>,
    ) -> [D; 2] {
        let v = polar_slip_rate(p, [z[0], z[1], z[2]], zd[2], zd[4]);
        [zd[4], v]
    }
    fn project_stick(&self, z: &mut SVector<f64, 5>) {
        z[4] = -self.omega;
    }
    fn twist(&self, z: &SVector<f64, 5>) -> f64 {
        z[3]
    }
    fn check_domain(&self, z: &SVector<f64, 5>) -> Result<(), &'static str> {
        polar_check(z[0])
    }
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, 5> {
        let [r, rd, om] = polar_from_stationary(s);
        SVector::from([r, rd, om, s[4], s[5]])
    }
    fn to_stationary(&self, z: &SVector<f64, 5>, alpha: f64) -> [f64; 6] {
        let l = polar_to_stationary([z[0], z[1], z[2]], alpha);
        [l[0], l[1], l[2], l[3], z[3], z[4]]
    }
}

/// Stationary lateral part shared by the Whirl and full stationary forms:
/// (ẋ, ẏ, ẍ, ÿ) and the torque T_b + T_d on the rotor.
fn stationary_lateral<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    lat: [D; 4],
    w: D,
    cl: &Closure<D>,
) -> ([D; 4], D) {
    let [x, y, xd, yd] = lat;
    let f_b = if cl.contact {
        let r = (x * x + y * y).sqrt();
        forces::contact_forces_xy(x, y, r, forces::normal_force(p, r), cl.f_bt)
    } else {
        (D::zero(), D::zero())
    };
    let (xdd, ydd) = forces::lateral_stationary(p, lat, w, f_b);
    let f_f = forces::fluid_force_xy(p, lat, [xdd, ydd], w);
    let torque =
        forces::contact_torque(p, tangential_force(cl)) + forces::fluid_torque_xy(x, y, f_f);
    ([xd, yd, xdd, ydd], torque)
}

/// v_rel = (x ẏ − y ẋ)/r + w R in stationary coordinates.
fn stationary_slip_velocity<P: Coef, D: Mixed<P>>(p: &Coefs<P>, [x, y, xd, yd]: [D; 4], w: D) -> D {
    (x * yd - y * xd) / (x * x + y * y).sqrt() + w * p.r
}

/// v̇_rel = (x ÿ − y ẍ)/r − (x ẏ − y ẋ) ṙ / r² + ẇ R, ṙ = (x ẋ + y ẏ)/r.
fn stationary_slip_rate<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    [x, y, xd, yd]: [D; 4],
    [xdd, ydd]: [D; 2],
    w_d: D,
) -> D {
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let rd = (x * xd + y * yd) / r;
    (x * ydd - y * xdd) / r - (x * yd - y * xd) * rd / r2 + w_d * p.r
}

/// The Whirl Model in stationary form: state (x, y, ẋ, ẏ), w ≡ ω.
#[derive(Clone, Copy, Debug)]
pub struct WhirlStationary {
    pub params: Params,
    pub omega: f64,
}

impl Form<4> for WhirlStationary {
    const NAMES: [&'static str; 4] = ["x", "y", "xdot", "ydot"];
    const CONTACTS: Contacts = Contacts {
        bit: false,
        wall: true,
    };
    form_common!();

    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 4>,
        cl: &Closure<D>,
    ) -> SVector<D, 4> {
        let w = D::lift(p.omega);
        SVector::from(stationary_lateral(p, [z[0], z[1], z[2], z[3]], w, cl).0)
    }
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, _z: &SVector<D, 4>) -> D {
        D::lift(p.omega)
    }
    fn radius<D: Scalar>(&self, z: &SVector<D, 4>) -> D {
        (z[0] * z[0] + z[1] * z[1]).sqrt()
    }
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 4>) -> D {
        stationary_slip_velocity(p, [z[0], z[1], z[2], z[3]], D::lift(p.omega))
    }
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 4>,
        zd: &SVector<D, 4>,
    ) -> [D; 2] {
        let lat = [z[0], z[1], z[2], z[3]];
        [
            D::zero(),
            stationary_slip_rate(p, lat, [zd[2], zd[3]], D::zero()),
        ]
    }
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, 4> {
        SVector::from([s[0], s[1], s[2], s[3]])
    }
    fn to_stationary(&self, z: &SVector<f64, 4>, _alpha: f64) -> [f64; 6] {
        [z[0], z[1], z[2], z[3], 0.0, 0.0]
    }
}

/// The full Stick-slip Whirl Model in stationary form: state (x, y, ẋ, ẏ, φ, φ̇).
#[derive(Clone, Copy, Debug)]
pub struct FullStationary {
    pub params: Params,
    pub omega: f64,
}

impl Form<6> for FullStationary {
    const NAMES: [&'static str; 6] = ["x", "y", "xdot", "ydot", "phi", "phidot"];
    const TWIST: Option<(usize, usize)> = Some((4, 5));
    const CONTACTS: Contacts = Contacts {
        bit: true,
        wall: true,
    };
    form_common!();

    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 6>,
        cl: &Closure<D>,
    ) -> SVector<D, 6> {
        let w = z[5] + p.omega;
        let (lat, torque) = stationary_lateral(p, [z[0], z[1], z[2], z[3]], w, cl);
        let phi_dd = forces::torsion(p, z[4], cl.t_f, torque, D::zero());
        SVector::from([lat[0], lat[1], lat[2], lat[3], z[5], phi_dd])
    }
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 6>) -> D {
        z[5] + p.omega
    }
    fn radius<D: Scalar>(&self, z: &SVector<D, 6>) -> D {
        (z[0] * z[0] + z[1] * z[1]).sqrt()
    }
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, z: &SVector<D, 6>) -> D {
        stationary_slip_velocity(p, [z[0], z[1], z[2], z[3]], self.rotor_speed_in(p, z))
    }
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 6>,
        zd: &SVector<D, 6>,
    ) -> [D; 2] {
        let lat = [z[0], z[1], z[2], z[3]];
        [zd[5], stationary_slip_rate(p, lat, [zd[2], zd[3]], zd[5])]
    }
    fn project_stick(&self, z: &mut SVector<f64, 6>) {
        z[5] = -self.omega;
    }
    fn twist(&self, z: &SVector<f64, 6>) -> f64 {
        z[4]
    }
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, 6> {
        SVector::from(*s)
    }
    fn to_stationary(&self, z: &SVector<f64, 6>, _alpha: f64) -> [f64; 6] {
        [z[0], z[1], z[2], z[3], z[4], z[5]]
    }
}
