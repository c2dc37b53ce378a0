//! Map benchmarks (release build): a small map, 4 ω × 2 values of T0 (ω 0.5–2.5 rad/s,
//! T0 0.15–0.25 N m), both directions, the sweep's default 150 s transient and 100 s window
//! per step, through the real path (`run_map`: rows in parallel on the machine's cores,
//! the file saved after each row). Without samples (16 sweep steps, throughput in cells)
//! and with 4 random starts per cell (16 + 32 integrator runs, throughput in runs).
//! Wall time, and the process's CPU time (all threads; see common/cpu_time.rs), which is
//! what a run costs on a cluster.

#[path = "common/cpu_time.rs"]
mod cpu_time;

use cpu_time::ProcessCpu;
use criterion::measurement::Measurement;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use std::sync::atomic::AtomicBool;
use stickwhirl::map::{Axis, MapSpec, ShardId, Starts, run_map};
use stickwhirl::model::Params;
use stickwhirl::sweep::{Direction, SweepSettings};

fn spec(samples: u32) -> MapSpec {
    let s = SweepSettings::default();
    MapSpec {
        omega: Axis {
            from: 0.5,
            to: 2.5,
            count: 4,
        },
        param: "T0".into(),
        values: Axis {
            from: 0.15,
            to: 0.25,
            count: 2,
        },
        direction: Direction::Both,
        dwell: s.dwell,
        transient: s.transient,
        imperfection: s.imperfection,
        options: s.options,
        samples,
        seed: 1,
        starts: Starts::default(),
        params: Params::leine2002(),
    }
}

fn group<M: Measurement>(g: &mut BenchmarkGroup<'_, M>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.yaml");
    let never = AtomicBool::new(false);
    for (name, samples) in [("map_4x2_cells", 0), ("map_4x2_samples_4_runs", 4)] {
        let s = spec(samples);
        let cells = (s.omega.count * s.values.count) as u64;
        let runs = s.runs_per_row() * s.values.count as u64;
        g.throughput(Throughput::Elements(if samples == 0 {
            cells
        } else {
            runs
        }));
        g.bench_function(name, |b| {
            b.iter(|| {
                let _ = std::fs::remove_file(&path);
                run_map(&s, ShardId::WHOLE, &path, &never, &|| {}, &|_| {}).unwrap()
            })
        });
    }
}

fn wall(c: &mut Criterion) {
    let mut g = c.benchmark_group("map");
    g.sample_size(10);
    group(&mut g);
    g.finish();
}

fn cpu(c: &mut Criterion<ProcessCpu>) {
    let mut g = c.benchmark_group("map_cpu");
    g.sample_size(10);
    group(&mut g);
    g.finish();
}

criterion_group!(benches, wall);
criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(ProcessCpu).warm_up_time(std::time::Duration::from_millis(500));
    targets = cpu
}
criterion_main!(benches, cpu_time);
