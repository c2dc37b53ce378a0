//! Integrator benchmarks (release build): one period of the Stick-slip Model's limit cycle
//! at ω = 2 with its 2×2 fundamental matrix, and a run of the same length of the full model
//! (stationary form) with its 6×6 fundamental matrix, both at rtol = 1e-10.
//!
//! Each is measured twice: criterion's wall time (group `integrator`) and the process's CPU
//! time (group `integrator_cpu`, see common/cpu_time.rs).
//!
//! The same full-model run also carries one sensitivity column (∂z/∂ω) and two (ω, μ_b)
//! beside Φ: the target is under 1.3× the time without the column.
//!
//! The number of right-hand-side evaluations per run is printed once, so that evaluations
//! per second follow from criterion's time per run.

#[path = "common/cpu_time.rs"]
mod cpu_time;

use cpu_time::ProcessCpu;
use criterion::measurement::Measurement;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use std::hint::black_box;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

fn opts() -> Options {
    Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    }
}

/// A state on the ω = 2 stick-slip cycle at a w = 0 crossing, and the period.
fn cycle_at_omega_2() -> (SVector<f64, 2>, f64) {
    let sys = Filippov::exact(StickSlip {
        params: Params::leine2002(),
        omega: 2.0,
    });
    let settled = integrate(
        &sys,
        0.0,
        SVector::from([0.0, 0.5]),
        300.0,
        &opts(),
        &mut NoObserver,
    )
    .unwrap();
    let mut rec = Recorder::new(Record::Nothing);
    integrate(&sys, 0.0, settled.z, 20.0, &opts(), &mut rec).unwrap();
    let (a, b) = (&rec.events[0], &rec.events[2]);
    (a.z, b.t - a.t)
}

/// The systems and start of the runs: (stick-slip, full model, its start, the period).
fn setup() -> (
    Filippov<StickSlip, 2>,
    SVector<f64, 2>,
    Filippov<FullStationary, 6>,
    SVector<f64, 6>,
    f64,
) {
    let (z0, period) = cycle_at_omega_2();
    let params = Params::leine2002();
    let stick_slip = Filippov::exact(StickSlip { params, omega: 2.0 });
    let full = Filippov::exact(FullStationary { params, omega: 2.0 });
    let z_full = SVector::from([0.01, 0.0, 0.0, 0.0, z0[0], z0[1]]);
    (stick_slip, z0, full, z_full, period)
}

fn bench<M: Measurement>(c: &mut Criterion<M>, group: &str) {
    let (stick_slip, z0, full, z_full, period) = setup();
    let s = integrate(&stick_slip, 0.0, z0, period, &opts(), &mut NoObserver)
        .unwrap()
        .stats;
    eprintln!("stick-slip period T = {period:.6} s: {s:?}");
    let s = integrate(&full, 0.0, z_full, period, &opts(), &mut NoObserver)
        .unwrap()
        .stats;
    eprintln!("full model over T: {s:?}");

    let mut g = c.benchmark_group(group);
    g.sample_size(30);
    g.bench_function("stick_slip_period_omega2_phi2x2", |b| {
        b.iter(|| {
            integrate(
                &stick_slip,
                0.0,
                black_box(z0),
                period,
                &opts(),
                &mut NoObserver,
            )
            .unwrap()
        })
    });
    g.bench_function("full_model_period_length_phi6x6", |b| {
        b.iter(|| {
            integrate(
                &full,
                0.0,
                black_box(z_full),
                period,
                &opts(),
                &mut NoObserver,
            )
            .unwrap()
        })
    });
    sensitivity_benches(&mut g, &full, z_full, period);
    g.finish();
}

/// The 6×6 run carrying one (∂z/∂ω) and two (ω, μ_b) sensitivity columns beside Φ.
fn sensitivity_benches<M: Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    full: &Filippov<FullStationary, 6>,
    z_full: SVector<f64, 6>,
    period: f64,
) {
    for (name, list) in [
        ("full_model_period_length_phi6x6_sens_omega", "omega"),
        (
            "full_model_period_length_phi6x6_sens_omega_mu_b",
            "omega,mu_b",
        ),
    ] {
        let set = ParamSet::parse(list).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                integrate_with_sensitivity(
                    full,
                    0.0,
                    black_box(z_full),
                    period,
                    &opts(),
                    &set,
                    &mut NoObserver,
                )
                .unwrap()
            })
        });
    }
}

fn wall(c: &mut Criterion) {
    bench(c, "integrator");
}

fn cpu(c: &mut Criterion<ProcessCpu>) {
    bench(c, "integrator_cpu");
}

criterion_group! {
    name = wall_time;
    config = Criterion::default().warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    targets = wall
}
criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(ProcessCpu).warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(3));
    targets = cpu
}
criterion_main!(wall_time, cpu_time);
