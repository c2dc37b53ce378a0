//! Diagram benchmarks (release build): Fig. 6 from scratch, Fig. 9 from scratch (all its
//! branches; Figs. 10–12 are views of it), and branch P6 alone from the Hopf point on E2
//! until it reaches the wall, with the default (exact) ω column and with the central
//! differences of before issue 13 (`branch_p6_central_differences`).
//!
//! P6 is also measured in the process's CPU time (group `diagrams_cpu`, see
//! common/cpu_time.rs): the central-difference column's extra shots run on the second
//! core, so its wall time hides what it costs.

#[path = "common/cpu_time.rs"]
mod cpu_time;

use cpu_time::ProcessCpu;
use criterion::measurement::Measurement;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stickwhirl::continuation::periodic::Periodic;
use stickwhirl::continuation::{Quiet, continue_branch};
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::equilibria::EquilibriumSettings;
use stickwhirl::diagram::fig6::figure6;
use stickwhirl::diagram::fig9::{branch_p6, figure9, p6_start};
use stickwhirl::diagram::periodic_branches::PeriodicSettings;
use stickwhirl::dynamics::OmegaColumn;
use stickwhirl::model::Params;

fn bench(c: &mut Criterion) {
    let p = Params::leine2002();
    let mut g = c.benchmark_group("diagrams");
    g.sample_size(10);
    g.bench_function("figure6", |b| {
        b.iter(|| {
            figure6(
                black_box(&p),
                &EquilibriumSettings::default(),
                &Watch::default(),
            )
            .unwrap()
        })
    });
    // The central-difference column beside the default (exact), in the same binary.
    let exact = PeriodicSettings::default();
    let mut fd = PeriodicSettings::default();
    fd.integration.omega_column = OmegaColumn::CentralDifferences;
    // Points and shots of one P6 run with each column: the cost per continuation point is
    // the time per run over the points.
    for (name, s) in [("exact", exact), ("central differences", fd)] {
        let (p6, b6) = branch_p6(&p, &s, true, &Watch::default()).unwrap();
        eprintln!(
            "P6 ({name} ω column): {} points, {} shots, stop {:?}",
            b6.points.len(),
            p6.shots(),
            b6.stop
        );
    }
    p6_benches(&mut g, &p);
    g.bench_function("figure9", |b| {
        b.iter(|| {
            figure9(
                black_box(&p),
                &PeriodicSettings::default(),
                &Watch::default(),
            )
            .unwrap()
        })
    });
    g.finish();
}

/// Branch P6 to the wall with the default (exact) ω column and with central
/// differences, in `g`'s measurement: the continuation from the start at the Hopf point (the
/// equilibria it is started from are computed once, outside the measurement).
fn p6_benches<M: Measurement>(g: &mut BenchmarkGroup<'_, M>, p: &Params) {
    let mut fd = PeriodicSettings::default();
    fd.integration.omega_column = OmegaColumn::CentralDifferences;
    for (name, s) in [
        ("branch_p6", PeriodicSettings::default()),
        ("branch_p6_central_differences", fd),
    ] {
        let (p6, start) = p6_start(p, &s).unwrap();
        let mut cont = s.continuation;
        (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut fresh = Periodic::new(p6.make, p6.section, p6.opts);
                fresh.stop_at_grazing = true;
                continue_branch(
                    &fresh,
                    black_box(&start.u),
                    start.lambda,
                    &start.tangent,
                    &cont,
                    &mut Quiet,
                )
            })
        });
    }
}

/// P6 with each ω column, in CPU time.
fn cpu(c: &mut Criterion<ProcessCpu>) {
    let p = Params::leine2002();
    let mut g = c.benchmark_group("diagrams_cpu");
    g.sample_size(10);
    p6_benches(&mut g, &p);
    g.finish();
}

criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(ProcessCpu).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = cpu
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches, cpu_time);
