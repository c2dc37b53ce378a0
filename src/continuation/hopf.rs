//! At a Hopf point: the critical eigenvectors, the first Lyapunov coefficient, and the start
//! of the periodic branch that emanates there.
//!
//! l1 follows Kuznetsov (Elements of Applied Bifurcation Theory, 3rd ed., (10.52)):
//! l1 = Re[⟨p, C(q,q,q̄)⟩ − 2⟨p, B(q, A⁻¹B(q,q̄))⟩ + ⟨p, B(q̄, (2iω − A)⁻¹B(q,q))⟩] / (2ω),
//! with Aq = iωq, Aᵀp = −iωp, ⟨p, q⟩ = 1 and ⟨q, q⟩ = 1 (with this normalisation the
//! normal form ż = (λ + iω)z + c z|z|² has l1 = 2 Re c / ω). The multilinear forms B and C are directional
//! derivatives of the (forward-mode AD) Jacobian taken by central differences; complex
//! arguments are expanded by multilinearity into real ones. l1 < 0: supercritical (a
//! stable cycle is born where the equilibrium loses stability); l1 > 0: subcritical.

use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

fn complexify(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|v| C64::new(v, 0.0))
}

/// A null vector of (M − s I) by inverse iteration with a slightly perturbed shift.
fn null_vector(m: &DMatrix<C64>, s: C64) -> Option<DVector<C64>> {
    let n = m.nrows();
    let shifted =
        m - DMatrix::<C64>::identity(n, n) * (s + C64::new(1e-10, 1e-10) * s.norm().max(1.0));
    let lu = shifted.lu();
    let mut v = DVector::<C64>::from_fn(n, |i, _| C64::new(1.0 + i as f64 * 0.1, 0.3));
    for _ in 0..4 {
        v = lu.solve(&v)?;
        let norm = v.norm();
        v /= C64::new(norm, 0.0);
    }
    Some(v)
}

/// An eigenvector of the real matrix `a` for its (complex) eigenvalue `lambda`.
pub fn eigenvector(a: &DMatrix<f64>, lambda: C64) -> Option<DVector<C64>> {
    null_vector(&complexify(a), lambda)
}

/// Right and left eigenvectors of A for the eigenvalue iω, normalised ⟨q, q⟩ = 1 and
/// ⟨p, q⟩ = 1 (⟨a, b⟩ = āᵀb).
pub fn critical_eigenvectors(a: &DMatrix<f64>, omega: f64) -> Option<(DVector<C64>, DVector<C64>)> {
    let ac = complexify(a);
    let q = null_vector(&ac, C64::new(0.0, omega))?;
    let p = null_vector(&ac.transpose(), C64::new(0.0, -omega))?;
    let pq = p.dotc(&q);
    if pq.norm() < 1e-12 {
        return None;
    }
    Some((q, p / pq.conj()))
}

/// The bilinear form B(u, v) = D²f(x)[u, v] from a Jacobian function, for real u, v.
fn b_real(
    jac: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
    u: &DVector<f64>,
    v: &DVector<f64>,
    h: f64,
) -> DVector<f64> {
    (jac(&(x + u * h)) * v - jac(&(x - u * h)) * v) / (2.0 * h)
}

/// The trilinear form C(u, v, w) = D³f(x)[u, v, w], for real arguments.
fn c_real(
    jac: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
    u: &DVector<f64>,
    v: &DVector<f64>,
    w: &DVector<f64>,
    h: f64,
) -> DVector<f64> {
    let j = |s: f64, t: f64| jac(&(x + u * (s * h) + v * (t * h))) * w;
    (j(1.0, 1.0) - j(1.0, -1.0) - j(-1.0, 1.0) + j(-1.0, -1.0)) / (4.0 * h * h)
}

fn cplx(re: DVector<f64>, im: DVector<f64>) -> DVector<C64> {
    DVector::from_iterator(
        re.len(),
        re.iter().zip(im.iter()).map(|(a, b)| C64::new(*a, *b)),
    )
}

/// The bilinear form B(u, v) of a field at a point, for real u, v.
pub type Bilinear<'a> = dyn Fn(&DVector<f64>, &DVector<f64>) -> DVector<f64> + 'a;
/// The trilinear form C(u, v, w) of a field at a point, for real arguments.
pub type Trilinear<'a> = dyn Fn(&DVector<f64>, &DVector<f64>, &DVector<f64>) -> DVector<f64> + 'a;

/// First Lyapunov coefficient at a Hopf point x with frequency ω of the field whose
/// Jacobian is `jac`. Difference steps: 1e-4 for B (error O(h²) ≈ 1e-8) and 1e-3 for C
/// (error O(h²) plus rounding 1e-16/h² ≈ 1e-10 on the AD Jacobian).
pub fn first_lyapunov(
    jac: &dyn Fn(&DVector<f64>) -> DMatrix<f64>,
    x: &DVector<f64>,
    omega: f64,
) -> Option<f64> {
    let (hb, hc) = (1e-4, 1e-3);
    let b = |u: &DVector<f64>, v: &DVector<f64>| b_real(jac, x, u, v, hb);
    let c = |u: &DVector<f64>, v: &DVector<f64>, w: &DVector<f64>| c_real(jac, x, u, v, w, hc);
    first_lyapunov_with(&jac(x), omega, &b, &c)
}

/// First Lyapunov coefficient (10.52) from the Jacobian `a` at the Hopf point and the
/// multilinear forms B and C there (exact ones from forward-mode AD where the field allows,
/// see [`super::curves::field`]).
pub fn first_lyapunov_with(
    a: &DMatrix<f64>,
    omega: f64,
    b: &Bilinear,
    c: &Trilinear,
) -> Option<f64> {
    let (q, p) = critical_eigenvectors(a, omega)?;
    let (qa, qb) = (q.map(|c| c.re), q.map(|c| c.im));
    // B(q, q̄) = B(a,a) + B(b,b) (real); B(q, q) = B(a,a) − B(b,b) + 2i B(a,b).
    let b_qqbar = b(&qa, &qa) + b(&qb, &qb);
    let b_qq = cplx(b(&qa, &qa) - b(&qb, &qb), b(&qa, &qb) * 2.0);
    // C(q, q, q̄) = C(a,a,a) + C(a,b,b) + i [C(a,a,b) + C(b,b,b)].
    let c_qqqbar = cplx(
        c(&qa, &qa, &qa) + c(&qa, &qb, &qb),
        c(&qa, &qa, &qb) + c(&qb, &qb, &qb),
    );
    // s = A⁻¹ B(q, q̄) (real); B(q, s) = B(a, s) + i B(b, s).
    let s = a.clone().lu().solve(&b_qqbar)?;
    let b_qs = cplx(b(&qa, &s), b(&qb, &s));
    // r = (2iω − A)⁻¹ B(q, q); B(q̄, r) = B(a, r_re) + B(b, r_im) + i [B(a, r_im) − B(b, r_re)].
    let n = a.nrows();
    let m = DMatrix::<C64>::identity(n, n) * C64::new(0.0, 2.0 * omega) - complexify(a);
    let r = m.lu().solve(&b_qq)?;
    let (rr, ri) = (r.map(|c| c.re), r.map(|c| c.im));
    let b_qbar_r = cplx(b(&qa, &rr) + b(&qb, &ri), b(&qa, &ri) - b(&qb, &rr));
    let value = p.dotc(&c_qqqbar) - p.dotc(&b_qs) * C64::new(2.0, 0.0) + p.dotc(&b_qbar_r);
    Some(value.re / (2.0 * omega))
}

/// A start for the periodic branch born at a Hopf point x*: the point on the small cycle
/// x* + ε Re(q e^{iθ}) that lies on the section z\[k\] = x*_k crossed upwards, k being the
/// component where the critical eigenvector is largest; the period 2π/ω; and the unit
/// direction in which the start's amplitude grows (for the first, amplitude-fixing
/// corrector step).
pub fn cycle_start(
    a: &DMatrix<f64>,
    x: &DVector<f64>,
    omega: f64,
    eps: f64,
) -> Option<(DVector<f64>, usize, f64, DVector<f64>)> {
    let (q, _) = critical_eigenvectors(a, omega)?;
    let k = (0..q.len()).max_by(|&i, &j| q[i].norm().total_cmp(&q[j].norm()))?;
    // Re(q_k e^{iθ}) = 0 with d/dt Re(q_k e^{i(θ + ωt)}) = −ω Im(q_k e^{iθ}) > 0.
    let theta = -std::f64::consts::FRAC_PI_2 - q[k].arg();
    let rot = C64::from_polar(1.0, theta);
    let dir = q.map(|c| (c * rot).re);
    let dir = dir.normalize();
    Some((x + &dir * eps, k, 2.0 * std::f64::consts::PI / omega, dir))
}
