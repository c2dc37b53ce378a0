//! Sweep benchmarks (release build): a 100-step sweep up across the loss of stability of
//! P1 (ω from 2.0 to 2.99 rad/s in 0.01 steps, the default 150 s transient and 100 s
//! window per step, so 25 000 s of the full model integrated exactly), and one step of it.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::atomic::AtomicBool;
use stickwhirl::model::Params;
use stickwhirl::sweep::run::{State, run_step};
use stickwhirl::sweep::{Direction, SweepSettings, step_count, sweep};

fn bench(c: &mut Criterion) {
    let p = Params::leine2002();
    let s = SweepSettings {
        from: 2.0,
        to: 2.99,
        step: 0.01,
        direction: Direction::Up,
        ..SweepSettings::default()
    };
    assert_eq!(step_count(&s), 100);
    let never = AtomicBool::new(false);
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("sweep_up_100_steps", |b| {
        b.iter(|| sweep(black_box(&p), &s, &never, &|_| {}).unwrap())
    });
    let z0 = State::from([0.01, 0.0, 0.0, 0.0, 0.0, 0.0]);
    g.bench_function("one_step_stick_slip", |b| {
        b.iter(|| run_step(black_box(&p), 1.5, z0, &s, &never).unwrap())
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(5));
    targets = bench
}
criterion_main!(benches);
