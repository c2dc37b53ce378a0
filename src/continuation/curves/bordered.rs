//! Bordered systems (Govaerts, Numerical Methods for Bifurcations of Dynamical Equilibria,
//! SIAM 2000, §3.3; MatCont's minimally augmented systems): for a matrix M that is singular
//! with rank defect m on the curve, borders B, C (n × m) make
//!
//! ```text
//!     [ M   B ] [ V ]   [ 0 ]              [ Mᵀ  C ] [ W ]   [ 0 ]
//!     [ Cᵀ  0 ] [ G ] = [ I ],    and      [ Bᵀ  0 ] [ H ] = [ I ]   (H = Gᵀ)
//! ```
//!
//! regular, and M has rank n − m exactly when the m × m block G vanishes. Where M depends on
//! z, G_z = −Wᵀ M_z V (differentiate M V + B G = 0 and use Wᵀ M = −H Cᵀ, Cᵀ V_z = 0), so a
//! derivative of G costs derivatives of M applied to the columns of V only.
//!
//! The borders are refreshed between steps with the (orthonormalised) V and W of the point
//! just recorded: they stay near the null spaces, so the bordered matrix stays well
//! conditioned, and V, W keep their orientation from step to step (Cᵀ V = I with C ≈ V).

use nalgebra::DMatrix;

/// Border matrices B and C (n × m).
#[derive(Clone, Debug, PartialEq)]
pub struct Borders {
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
}

/// The solutions V, W (n × m) and the block G (m × m) of the two bordered systems.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    pub v: DMatrix<f64>,
    pub w: DMatrix<f64>,
    pub g: DMatrix<f64>,
}

fn block(top_left: &DMatrix<f64>, right: &DMatrix<f64>, bottom: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = (top_left.nrows(), right.ncols());
    let mut a = DMatrix::zeros(n + m, n + m);
    a.view_mut((0, 0), (n, n)).copy_from(top_left);
    a.view_mut((0, n), (n, m)).copy_from(right);
    a.view_mut((n, 0), (m, n)).copy_from(&bottom.transpose());
    a
}

fn rhs(n: usize, m: usize) -> DMatrix<f64> {
    let mut r = DMatrix::zeros(n + m, m);
    r.view_mut((n, 0), (m, m)).fill_with_identity();
    r
}

/// Solve both bordered systems of `m` with `borders`; `None` if the bordered matrix is
/// singular (the borders have lost the null spaces).
pub fn solve(m: &DMatrix<f64>, borders: &Borders) -> Option<Solved> {
    let (n, k) = (m.nrows(), borders.b.ncols());
    let x = block(m, &borders.b, &borders.c).lu().solve(&rhs(n, k))?;
    let y = block(&m.transpose(), &borders.c, &borders.b)
        .lu()
        .solve(&rhs(n, k))?;
    Some(Solved {
        v: x.rows(0, n).into_owned(),
        w: y.rows(0, n).into_owned(),
        g: x.rows(n, k).into_owned(),
    })
}

/// Borders for a rank defect `k` of `m` from scratch: the singular vectors of its `k`
/// smallest singular values (C right, B left).
pub fn initial(m: &DMatrix<f64>, k: usize) -> Borders {
    let n = m.nrows();
    let unit = || DMatrix::identity(n, k);
    let finite = m.iter().all(|v| v.is_finite());
    let Some(svd) = finite
        .then(|| m.clone().try_svd(true, true, f64::EPSILON, SVD_ITERATIONS))
        .flatten()
    else {
        // No decomposition (a matrix that is not finite, or one the capped iteration does
        // not converge on): unit borders, which the first refresh replaces.
        return Borders {
            b: unit(),
            c: unit(),
        };
    };
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Borders {
            b: unit(),
            c: unit(),
        };
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    let pick = |cols: &dyn Fn(usize) -> nalgebra::DVector<f64>| {
        DMatrix::from_columns(&order[..k].iter().map(|&i| cols(i)).collect::<Vec<_>>())
    };
    Borders {
        b: pick(&|i| u.column(i).into_owned()),
        c: pick(&|i| vt.row(i).transpose()),
    }
}

/// The iteration cap of every SVD here: nalgebra's plain `svd` iterates without limit
/// (and forever on a matrix with a NaN).
const SVD_ITERATIONS: usize = 1000;

/// The singular values of `m`; `None` if it is not finite or the capped iteration fails.
pub fn singular_values(m: &DMatrix<f64>) -> Option<nalgebra::DVector<f64>> {
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    m.clone()
        .try_svd(false, false, f64::EPSILON, SVD_ITERATIONS)
        .map(|s| s.singular_values)
}

/// Orthonormal columns spanning those of `a` (Gram–Schmidt, the orientation of each
/// column kept).
fn orthonormal(a: &DMatrix<f64>) -> DMatrix<f64> {
    let mut q = a.clone();
    for j in 0..q.ncols() {
        for i in 0..j {
            let d = q.column(i).dot(&q.column(j));
            let qi = q.column(i).into_owned();
            q.column_mut(j).axpy(-d, &qi, 1.0);
        }
        let norm = q.column(j).norm();
        q.column_mut(j).unscale_mut(norm);
    }
    q
}

/// The refreshed borders from a solved point: C from V, B from W.
pub fn refreshed(s: &Solved) -> Borders {
    Borders {
        b: orthonormal(&s.w),
        c: orthonormal(&s.v),
    }
}
