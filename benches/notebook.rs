//! The notebook's two performance targets: one frame of the main view with 20 000 points
//! on screen (< 10 ms), and opening a session whose branches are stored to a drawn first
//! frame (< 1 s). Both draw into ratatui's `TestBackend`, so no terminal is needed; the
//! cost measured is the state, the projection and the rendering, not the terminal's I/O.

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::hint::black_box;
use stickwhirl::continuation::{Control, StopReason};
use stickwhirl::diagram::{
    Bifurcation, BifurcationType, BranchData, Figure, NamedValues, PointData, SolutionKind, YAxis,
    compute_figure,
};
use stickwhirl::session::{self, Session};
use stickwhirl::tui::App;
use stickwhirl::tui::effects::startup;
use stickwhirl::tui::theme::{Depth, Theme};

const THEME: Theme = Theme {
    depth: Depth::TrueColor,
};

/// A figure of `branches` × `per` points spread over the whole window, stability
/// alternating in runs (so half is drawn dashed), with a bifurcation per branch.
fn synthetic(branches: usize, per: usize) -> Figure {
    let branch = |k: usize| BranchData {
        label: format!("b{k}"),
        family: format!("b{k}"),
        kind: SolutionKind::Periodic,
        mode: "wall slip+".into(),
        stop: StopReason::MaxSteps,
        points: (0..per)
            .map(|i| {
                let omega = 6.0 * i as f64 / per as f64;
                PointData {
                    omega,
                    r: None,
                    r_max: Some(1.0 + k as f64 * 0.3 + 0.2 * (omega * 7.0 + k as f64).sin()),
                    period: Some(2.0),
                    w_min: 0.1,
                    stable: (i / 250) % 2 == 0,
                    eigenvalues: None,
                    multipliers: Some(vec![[0.5, 0.5], [0.5, -0.5], [1.0, 0.0]]),
                    state: NamedValues(vec![("r".into(), 1.0), ("phi".into(), 0.1)]),
                    events: vec!["contact_start".into(), "contact_end".into()],
                }
            })
            .collect(),
    };
    Figure {
        figure: 9,
        title: "synthetic".into(),
        x_label: "ω".into(),
        y_label: "r_max".into(),
        y_axis: YAxis::Radius,
        window: None,
        branches: (0..branches).map(branch).collect(),
        bifurcations: (0..branches)
            .map(|k| Bifurcation {
                label: format!("B{k}"),
                kind: BifurcationType::NeimarkSacker,
                discontinuous: false,
                omega: 3.0,
                y: 1.0 + k as f64 * 0.3,
                branch: format!("b{k}"),
                converged: true,
                before: None,
                after: None,
                jump_path: None,
                events_before: None,
                events_after: None,
                details: NamedValues::default(),
            })
            .collect(),
    }
}

fn frame(c: &mut Criterion) {
    let mut s = Session::leine2002();
    s.figures.insert(9, synthetic(4, 5000));
    s.view.figure = 9;
    let app = App::with_session(s, None, THEME);
    let drawn: usize = app
        .shown
        .as_ref()
        .map(|f| f.branches.iter().map(|b| b.points.len()).sum())
        .unwrap_or(0);
    assert_eq!(drawn, 20_000);
    for (w, h) in [(80, 24), (200, 60)] {
        let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
        c.bench_function(&format!("frame, 20000 points, {w}x{h}"), |b| {
            b.iter(|| {
                t.draw(|f| stickwhirl::tui::view::draw(f, black_box(&app)))
                    .unwrap();
            })
        });
    }
}

fn open(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stored.yaml");
    let mut s = Session::leine2002();
    for n in [6, 7, 8, 9] {
        let f = compute_figure(n, &s.params, s.continuation.omega_max, &Control::new()).unwrap();
        s.figures.insert(n, f);
    }
    session::save(&s, &path).unwrap();
    let bytes = std::fs::metadata(&path).unwrap().len();
    let mut g = c.benchmark_group("open");
    g.sample_size(10);
    g.bench_function(
        format!(
            "session with Figs. 6-9 stored ({:.1} MB) to first frame",
            bytes as f64 / 1e6
        ),
        |b| {
            b.iter(|| {
                let (app, first) = startup(Some(path.clone()), THEME);
                assert!(first.is_empty(), "nothing left to compute");
                let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
                t.draw(|f| stickwhirl::tui::view::draw(f, &app)).unwrap();
                black_box(t);
            })
        },
    );
    g.finish();
}

criterion_group!(benches, frame, open);
criterion_main!(benches);
