//! Curve benchmarks (release build): E2's Hopf curve of the full model in (ω, T0), 200
//! points (issue 14's target: a smooth curve of 200 points on equilibria in under 0.2 s),
//! in wall time (group `curves`) and in the process's CPU time (group `curves_cpu`, see
//! common/cpu_time.rs). The start (Fig. 8 and the Hopf point solved on the curve) is set up
//! once, outside the measurement. `curve_h1_b2` is the whole of `stickwhirl curve --figure
//! 8 --bifurcation H1 --param B2 --from 0.001 --to 1` without its output: Fig. 8, the
//! label resolved, the curve followed and its two generalised Hopf points located.
//! `p1_ns_t0` is the whole of `stickwhirl curve --figure 9 --bifurcation P1a.3 --param T0
//! --from 0.1 --to 0.4` without its output (issue 14's target: under 10 s on 2 cores): P1
//! continued both ways at T0 = 0.1 and its points named, the Neimark–Sacker point taken
//! from its typed detection, the curve followed and its stick-loss point located; 10
//! samples (groups `curves_ns`, `curves_ns_cpu`), since one takes seconds.

#[path = "common/cpu_time.rs"]
mod cpu_time;

use cpu_time::ProcessCpu;
use criterion::measurement::Measurement;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use stickwhirl::continuation::curves::model::ModeField;
use stickwhirl::continuation::curves::{HopfCurve, hopf};
use stickwhirl::continuation::{Point, Problem, Quiet, Settings, continue_branch, solve_at};
use stickwhirl::diagram::curve::{self, Request};
use stickwhirl::diagram::equilibria::EquilibriumSettings;
use stickwhirl::diagram::{Watch, fig8};
use stickwhirl::dynamics::Filippov;
use stickwhirl::model::{FullPolar, Params};

/// Steps short enough that 199 of them stay on the curve (T0 from 0.2 towards 1.14, where
/// E2's Hopf point reaches the wall).
fn settings() -> Settings {
    Settings {
        ds: 0.004,
        ds_max: 0.004,
        max_steps: 199,
        lambda_min: 0.01,
        lambda_max: 2.0,
        ..Settings::default()
    }
}

fn follow<P: Problem>(curve: &P, start: &Point) -> usize {
    let b = continue_branch(
        curve,
        &start.u,
        start.lambda,
        &start.tangent,
        &settings(),
        &mut Quiet,
    );
    b.points.len()
}

fn group<M: Measurement>(g: &mut BenchmarkGroup<'_, M>) {
    let base = Params::default();
    let (h, freq) = fig8::whirl_hopf_point(&base, &EquilibriumSettings::default()).unwrap();
    let x = h.u.clone();
    let make = move |omega, t0| {
        base.with("T0", t0)
            .ok()
            .map(|params| Filippov::exact(FullPolar { params, omega }))
    };
    let curve = HopfCurve::new(
        ModeField::new(make, fig8::MODE).unwrap(),
        &x,
        h.lambda,
        base.t0,
        freq,
    );
    let start = solve_at(
        &curve,
        &hopf::unknowns(&x, h.lambda, freq),
        base.t0,
        &settings(),
    )
    .unwrap();
    eprintln!("E2 Hopf curve in T0: {} points", follow(&curve, &start));
    g.bench_function("e2_hopf_t0_200", |b| b.iter(|| follow(&curve, &start)));
    let request = Request {
        figure: 8,
        label: "H1",
        param: "B2",
        from: 0.001,
        to: 1.0,
    };
    let whole = || curve::follow(&base, &request, &Watch::default()).unwrap();
    eprintln!("H1 in B2: {} codimension-2 points", whole().codim2.len());
    g.bench_function("curve_h1_b2", |b| b.iter(whole));
}

fn ns_group<M: Measurement>(g: &mut BenchmarkGroup<'_, M>) {
    let base = Params::default();
    let request = Request {
        figure: 9,
        label: "P1a.3",
        param: "T0",
        from: 0.1,
        to: 0.4,
    };
    let whole = || curve::follow(&base, &request, &Watch::default()).unwrap();
    let c = whole();
    eprintln!(
        "P1a.3 in T0: {} points, {} codimension-2 points, omega at 0.4 = {:?}",
        c.points.len(),
        c.codim2.len(),
        c.omega_at_to
    );
    g.bench_function("p1_ns_t0", |b| b.iter(whole));
}

fn ns_wall(c: &mut Criterion) {
    let mut g = c.benchmark_group("curves_ns");
    g.sample_size(10);
    ns_group(&mut g);
    g.finish();
}

fn ns_cpu(c: &mut Criterion<ProcessCpu>) {
    let mut g = c.benchmark_group("curves_ns_cpu");
    g.sample_size(10);
    ns_group(&mut g);
    g.finish();
}

fn wall(c: &mut Criterion) {
    let mut g = c.benchmark_group("curves");
    g.sample_size(20);
    group(&mut g);
    g.finish();
}

fn cpu(c: &mut Criterion<ProcessCpu>) {
    let mut g = c.benchmark_group("curves_cpu");
    g.sample_size(20);
    group(&mut g);
    g.finish();
}

criterion_group!(benches, wall, ns_wall);
criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(ProcessCpu);
    targets = cpu, ns_cpu
}
criterion_main!(benches, cpu_time);
