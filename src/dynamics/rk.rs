//! The Dormand–Prince 5(4) embedded Runge–Kutta pair with its dense output of order 4
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.5 and II.6), applied to the state and,
//! optionally, to the fundamental matrix through the variational equation Φ̇ = J(z) Φ and
//! to parameter sensitivities through ṡ = J(z) s + ∂f/∂p.
//!
//! The stepper only takes steps of a given size in a given mode; step-size control, events
//! and modes belong to the driver in `integrate`. Stage storage lives in the struct, on the
//! stack for the model's small dimensions, so a step never allocates.

use super::filippov::Filippov;
use super::mode::Mode;
use super::sensitivity::{Columns, MAX_PARAMS, ParamSet, field_parameter_derivatives};
use crate::model::Form;
use nalgebra::{SMatrix, SVector};
use num_dual::{DualSVec64, jacobian};

// The nodes c = (0, 1/5, 3/10, 4/5, 8/9, 1, 1) are not needed: every form is autonomous.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// b − b̂: the difference of the 5th- and 4th-order weights (the error estimate).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Dense-output coefficients (Hairer's `dopri5`, CONTD5).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The field of `mode` at `z`, and its Jacobian when asked for (forward-mode AD).
pub fn field_and_jacobian<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    z: &SVector<f64, N>,
) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
    jacobian(|zd: SVector<DualSVec64<N>, N>| sys.field(mode, &zd), z)
}

/// What is carried beside the state: the fundamental matrix Φ and the parameter
/// sensitivities ∂z/∂p, `K` columns of which the first `ParamSet::len` are used.
///
/// `K` is the storage, fixed at compile time so that a plain Φ run (`K = 0`) carries and
/// copies nothing for sensitivities: the driver picks the smallest `K` that holds the
/// parameters asked for (see `integrate::integrate_with_sensitivity`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangent<const N: usize, const K: usize = 0> {
    pub phi: SMatrix<f64, N, N>,
    pub sens: [SVector<f64, N>; K],
}

impl<const N: usize, const K: usize> Tangent<N, K> {
    /// Φ = I and ∂z/∂p = 0: the tangent at the start of a run.
    pub fn start() -> Self {
        Tangent {
            phi: SMatrix::identity(),
            sens: [SVector::zeros(); K],
        }
    }

    fn zeros() -> Self {
        Tangent {
            phi: SMatrix::zeros(),
            sens: [SVector::zeros(); K],
        }
    }

    /// self += k · a, over Φ and the first `m` sensitivity columns.
    #[inline(always)]
    fn add_scaled(&mut self, k: &Tangent<N, K>, a: f64, m: usize) {
        self.phi += k.phi * a;
        for (s, ks) in self.sens.iter_mut().zip(&k.sens).take(m) {
            *s += ks * a;
        }
    }
}

/// One Dormand–Prince step's stages, for the state (`kz`) and its tangent (`kt`: Φ̇ = J Φ
/// and ṡ = J s + ∂f/∂p), with room for `K` sensitivity columns.
#[derive(Clone, Debug)]
pub struct Dp5<const N: usize, const K: usize = 0> {
    kz: [SVector<f64, N>; 7],
    kt: [Tangent<N, K>; 7],
    /// The parameters whose sensitivities the tangent carries (at most `K`).
    params: ParamSet,
    /// Whether `kz[0]`/`kt[0]` hold the field at the current point (first same as last).
    pub fsal: bool,
    /// Number of evaluations of the vector field (with or without Jacobian).
    pub evals: u64,
}

impl<const N: usize, const K: usize> Default for Dp5<N, K> {
    fn default() -> Self {
        Dp5 {
            kz: [SVector::zeros(); 7],
            kt: [Tangent::zeros(); 7],
            params: ParamSet::EMPTY,
            fsal: false,
            evals: 0,
        }
    }
}

impl<const N: usize, const K: usize> Dp5<N, K> {
    /// A stepper whose tangent carries the sensitivities to `params`.
    ///
    /// # Panics
    /// If `params` has more than `K` parameters (a programming error of the driver).
    pub fn with_params(params: ParamSet) -> Self {
        assert!(
            params.len() <= K,
            "{} parameters for {K} columns",
            params.len()
        );
        Dp5 {
            params,
            ..Dp5::default()
        }
    }

    /// The parameters whose sensitivities the tangent carries.
    pub fn params(&self) -> &ParamSet {
        &self.params
    }

    /// The number of sensitivity columns in use (≤ K; a constant 0 when K = 0).
    #[inline(always)]
    fn columns(&self) -> usize {
        self.params.len().min(K)
    }

    #[inline(always)]
    fn eval<F: Form<N>>(
        &mut self,
        sys: &Filippov<F, N>,
        mode: Mode,
        i: usize,
        z: &SVector<f64, N>,
        tan: Option<&Tangent<N, K>>,
    ) {
        self.evals += 1;
        match tan {
            Some(tan) => {
                let (f, j) = field_and_jacobian(sys, mode, z);
                self.kz[i] = f;
                let m = self.columns();
                let k = &mut self.kt[i];
                k.phi = j * tan.phi;
                if m > 0 {
                    field_parameter_derivatives(sys, mode, z, &j, &self.params, &mut k.sens[..m]);
                    for (ks, s) in k.sens.iter_mut().zip(&tan.sens).take(m) {
                        *ks += j * s;
                    }
                }
            }
            None => self.kz[i] = sys.field(mode, z),
        }
    }

    /// The field at the start point (stage 1), unless it is still valid from the last step.
    pub fn prepare<F: Form<N>>(
        &mut self,
        sys: &Filippov<F, N>,
        mode: Mode,
        z: &SVector<f64, N>,
        tan: Option<&Tangent<N, K>>,
    ) {
        if !self.fsal {
            self.eval(sys, mode, 0, z, tan);
            self.fsal = true;
        }
    }

    /// The derivative at the start point (valid after `prepare`).
    pub fn start_derivative(&self) -> &SVector<f64, N> {
        &self.kz[0]
    }

    /// The derivative at the end point of the last step (stage 7).
    pub fn end_derivative(&self) -> &SVector<f64, N> {
        &self.kz[6]
    }

    /// Take one step of size `h` from (z, tangent); returns the 5th-order (z, tangent) at
    /// t + h (the tangent all zeros when none is carried).
    /// Stage 7 is the field at the new point, kept for the next step (FSAL).
    pub fn step<F: Form<N>>(
        &mut self,
        sys: &Filippov<F, N>,
        mode: Mode,
        z: &SVector<f64, N>,
        tan: Option<&Tangent<N, K>>,
        h: f64,
    ) -> (SVector<f64, N>, Tangent<N, K>) {
        debug_assert!(self.fsal, "prepare() before step()");
        let m = self.columns();
        let mut zi = *z;
        let mut ti = Tangent::zeros();
        for (i, row) in A.iter().enumerate().skip(1) {
            zi = *z;
            for (k, &a) in self.kz.iter().zip(&row[..i]) {
                if a != 0.0 {
                    zi += k * (h * a);
                }
            }
            match tan {
                Some(tan) => {
                    ti.phi = tan.phi;
                    ti.sens = tan.sens;
                    for (k, &a) in self.kt.iter().zip(&row[..i]) {
                        if a != 0.0 {
                            ti.add_scaled(k, h * a, m);
                        }
                    }
                    self.eval(sys, mode, i, &zi, Some(&ti));
                }
                None => self.eval(sys, mode, i, &zi, None),
            }
        }
        (zi, ti)
    }

    /// Stage 7 becomes stage 1 of the next step (call after accepting a step).
    pub fn accept(&mut self) {
        self.kz[0] = self.kz[6];
        self.kt[0] = self.kt[6];
        self.fsal = true;
    }

    /// The RMS error estimate of the last step, scaled by atol + rtol·|y|
    /// (Hairer's norm); the tangent (Φ and the sensitivities) is included when given.
    pub fn error_norm(
        &self,
        h: f64,
        (z0, z1): (&SVector<f64, N>, &SVector<f64, N>),
        tan: Option<(&Tangent<N, K>, &Tangent<N, K>)>,
        rtol: f64,
        atol: f64,
    ) -> f64 {
        let mut ez = SVector::<f64, N>::zeros();
        for (e, k) in E.iter().zip(&self.kz) {
            ez += k * (h * e);
        }
        let mut sum = 0.0;
        let mut add = |e: &[f64], y0: &[f64], y1: &[f64]| {
            for ((e, a), b) in e.iter().zip(y0).zip(y1) {
                let sc = atol + rtol * a.abs().max(b.abs());
                sum += (e / sc).powi(2);
            }
        };
        add(ez.as_slice(), z0.as_slice(), z1.as_slice());
        let mut count = N;
        if let Some((t0, t1)) = tan {
            let m = self.columns();
            let mut et = Tangent::<N, K>::zeros();
            for (e, k) in E.iter().zip(&self.kt) {
                et.add_scaled(k, h * e, m);
            }
            add(et.phi.as_slice(), t0.phi.as_slice(), t1.phi.as_slice());
            for c in 0..m {
                add(
                    et.sens[c].as_slice(),
                    t0.sens[c].as_slice(),
                    t1.sens[c].as_slice(),
                );
            }
            count += N * N + m * N;
        }
        (sum / count as f64).sqrt()
    }

    /// Dense output of the state at θ ∈ [0, 1] of the last step (z0 → z1, size h).
    pub fn dense(
        &self,
        z0: &SVector<f64, N>,
        z1: &SVector<f64, N>,
        h: f64,
        theta: f64,
    ) -> SVector<f64, N> {
        dense_of(&self.kz, z0, z1, h, theta)
    }

    /// The dense output of the last step (z0 → z1, size h), to evaluate many times.
    pub fn interpolant(
        &self,
        z0: &SVector<f64, N>,
        z1: &SVector<f64, N>,
        h: f64,
    ) -> Interpolant<N> {
        Interpolant::new(&self.kz, z0, z1, h)
    }

    /// The stages of the sensitivity columns in use in the last step, for their dense
    /// output (see [`DenseStages`]; the state's is [`Dp5::interpolant`]).
    pub fn stages(&self) -> DenseStages<'_, N> {
        DenseStages {
            sens: std::array::from_fn(|i| &self.kt[i].sens[..self.columns()]),
            params: &self.params,
        }
    }
}

/// The seven stages of the last step's sensitivity columns, borrowed from a [`Dp5`] of any
/// column count: what an observer needs for their dense output.
#[derive(Clone, Copy, Debug)]
pub struct DenseStages<'a, const N: usize> {
    /// Stage i's sensitivity columns (`params.len()` of them).
    sens: [&'a [SVector<f64, N>]; 7],
    params: &'a ParamSet,
}

impl<const N: usize> DenseStages<'_, N> {
    /// The parameters whose sensitivities the stages carry.
    pub fn params(&self) -> &ParamSet {
        self.params
    }

    /// Dense output of the sensitivity columns at θ ∈ [0, 1] of the step (the same
    /// interpolant as the state's, on their own stages; the columns past the parameters
    /// are zero).
    pub fn sensitivity(
        &self,
        s0: &[SVector<f64, N>],
        s1: &[SVector<f64, N>],
        h: f64,
        theta: f64,
    ) -> Columns<N> {
        let mut out = [SVector::zeros(); MAX_PARAMS];
        for (c, o) in out.iter_mut().enumerate().take(self.params.len()) {
            let k: [SVector<f64, N>; 7] = std::array::from_fn(|i| self.sens[i][c]);
            *o = dense_of(&k, &s0[c], &s1[c], h, theta);
        }
        out
    }
}

/// Hairer's dense output of order 4 from the seven stages `k` of a step y0 → y1 of size h.
fn dense_of<const N: usize>(
    k: &[SVector<f64, N>; 7],
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    h: f64,
    theta: f64,
) -> SVector<f64, N> {
    Interpolant::new(k, y0, y1, h).at(theta)
}

/// Hairer's dense output of order 4 of one step y0 → y1 of size h, as the coefficients of
/// its polynomial in θ: computed once a step, since the event search and the observers
/// evaluate it many times a step (once per evaluation, the coefficients cost three times
/// the evaluation). The same arithmetic as one evaluation from the stages, so the same bits.
#[derive(Clone, Copy, Debug)]
pub struct Interpolant<const N: usize> {
    y0: SVector<f64, N>,
    r2: SVector<f64, N>,
    r3: SVector<f64, N>,
    r4: SVector<f64, N>,
    r5: SVector<f64, N>,
}

impl<const N: usize> Interpolant<N> {
    /// The interpolant of the step y0 → y1 of size h with stages `k`.
    pub fn new(
        k: &[SVector<f64, N>; 7],
        y0: &SVector<f64, N>,
        y1: &SVector<f64, N>,
        h: f64,
    ) -> Self {
        let r2 = y1 - y0;
        let r3 = k[0] * h - r2;
        let r4 = r2 - k[6] * h - r3;
        let mut r5 = SVector::<f64, N>::zeros();
        for (d, ki) in D.iter().zip(k) {
            if *d != 0.0 {
                r5 += ki * (h * d);
            }
        }
        Interpolant {
            y0: *y0,
            r2,
            r3,
            r4,
            r5,
        }
    }

    /// The state at θ ∈ [0, 1] of the step.
    pub fn at(&self, theta: f64) -> SVector<f64, N> {
        let t1 = 1.0 - theta;
        self.y0 + (self.r2 + (self.r3 + (self.r4 + self.r5 * t1) * theta) * t1) * theta
    }
}
