//! Two small hand-made curves (not computed: fast and deterministic) for the session and
//! notebook tests: a Hopf curve of Fig. 6's point c in D with one codimension-2 point, and
//! the boundary curve of f in D.
#![allow(dead_code)]

use stickwhirl::continuation::StopReason;
use stickwhirl::diagram::NamedValues;
use stickwhirl::diagram::curve::CurveKind;
use stickwhirl::session::{StoredCodim2, StoredCurve, StoredPoint};

fn point(omega: f64, p: f64, test: (&str, f64), hopf: bool) -> StoredPoint {
    StoredPoint {
        omega,
        p,
        state: vec![0.0, 0.0, 0.0, 0.0],
        period: None,
        frequency: hopf.then_some(0.7 + 0.1 * p),
        tests: NamedValues(vec![(test.0.into(), test.1)]),
        eigenvalues: vec![
            [0.0, 0.7 + 0.1 * p],
            [0.0, -0.7 - 0.1 * p],
            [-0.2, 0.5],
            [-0.2, -0.5],
        ],
    }
}

/// c's Hopf curve over D from 0.1 to 0.5: ω grows with D; l1 changes sign at D = 0.3.
pub fn hopf_c() -> StoredCurve {
    let points = (0..=8)
        .map(|i| {
            let d = 0.1 + 0.05 * f64::from(i);
            point(1.0 + 2.0 * d, d, ("generalised_hopf", 0.3 - d), true)
        })
        .collect();
    StoredCurve {
        figure: 6,
        bifurcation: "c".into(),
        curve: CurveKind::Hopf,
        mode: "wall free".into(),
        param: "D".into(),
        params: stickwhirl::model::Params::leine2002(),
        from: 0.1,
        to: 0.5,
        omega_at_to: Some(2.0),
        stop: StopReason::LeftWindow { lambda: 0.52 },
        codim2_points: vec![StoredCodim2 {
            kind: "generalised_hopf".into(),
            omega: 1.6,
            p: 0.3,
            located: true,
        }],
        points,
    }
}

/// f's boundary curve over D from 0.1 to 0.5: ω falls slowly with D.
pub fn boundary_f() -> StoredCurve {
    let points = (0..=4)
        .map(|i| {
            let d = 0.1 + 0.1 * f64::from(i);
            point(4.0 - d, d, ("boundary", 0.0), false)
        })
        .collect();
    StoredCurve {
        figure: 6,
        bifurcation: "f".into(),
        curve: CurveKind::Boundary,
        mode: "wall free".into(),
        param: "D".into(),
        params: stickwhirl::model::Params::leine2002(),
        from: 0.1,
        to: 0.5,
        omega_at_to: Some(3.5),
        stop: StopReason::LeftWindow { lambda: 0.6 },
        codim2_points: Vec::new(),
        points,
    }
}

/// P1's Neimark–Sacker curve over T0 from 0.2 to 0.3 (Fig. 9): ω falls with T0, P1 gains
/// its stick phase at T0 = 0.27; each point has a period and six multipliers.
pub fn ns_p1() -> StoredCurve {
    let points = (0..=4)
        .map(|i| {
            let t0 = 0.2 + 0.025 * f64::from(i);
            let mut q = point(
                2.256 - 0.17 * (t0 - 0.2),
                t0,
                ("resonance_1_4", 1.19),
                false,
            );
            q.state = vec![0.0, 0.0, 0.0, 0.0, -2.44, 0.03];
            q.period = Some(3.5 + t0);
            q.eigenvalues = vec![
                [1.0, 0.0],
                [0.17, 0.0],
                [-0.105, 0.264],
                [-0.105, -0.264],
                [-0.930, 0.367],
                [-0.930, -0.367],
            ];
            q
        })
        .collect();
    StoredCurve {
        figure: 9,
        bifurcation: "P1a.3".into(),
        curve: CurveKind::NeimarkSacker,
        mode: "P1: stick-slip at r = 0 (stationary coordinates)".into(),
        param: "T0".into(),
        params: stickwhirl::model::Params::leine2002(),
        from: 0.2,
        to: 0.3,
        omega_at_to: Some(2.239),
        stop: StopReason::LeftWindow { lambda: 0.305 },
        codim2_points: vec![StoredCodim2 {
            kind: "stick_loss".into(),
            omega: 2.244,
            p: 0.27,
            located: true,
        }],
        points,
    }
}
