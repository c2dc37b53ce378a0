//! A map's rows: each the sweep of its row's parameters (both directions in parallel, as
//! [`crate::sweep::sweep`] runs them), then, with samples, every cell's random starts.
//! The rows of a shard run in parallel (rayon); each finished row is saved at once
//! (atomically, the whole shard file), so a map killed at any moment loses only the rows
//! it was computing, and a map started again on its file computes only the rest.

use super::file::MapFile;
use super::rng::SplitMix64;
use super::{Basin, Cell, MapError, MapSpec, Named, ShardId};
use crate::dynamics::{IntegrationError, Options};
use crate::model::Params;
use crate::sweep::run::{State, omegas, run_step};
use crate::sweep::{Direction, MotionClass, SweepError, Thresholds, classify, sweep};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

/// What one row adds to the map.
#[derive(Clone, Debug, PartialEq)]
pub struct RowResult {
    pub row: usize,
    pub cells: Vec<Cell>,
    pub basins: Vec<Basin>,
}

/// The start of sample `k` of cell (`row`, `column`) (the distribution of the module
/// docs of [`super`]).
pub fn start(spec: &MapSpec, row: usize, column: usize, k: u32) -> State {
    let mut g = SplitMix64::for_start(spec.seed, row, column, k);
    let s = &spec.starts;
    let rho = s.offset * g.uniform().sqrt();
    let theta = std::f64::consts::TAU * g.uniform();
    let phi = s.twist * (2.0 * g.uniform() - 1.0);
    let phidot = s.speed * (2.0 * g.uniform() - 1.0);
    State::from([rho * theta.cos(), rho * theta.sin(), 0.0, 0.0, phi, phidot])
}

/// Compute row `row`. `on_run` is called after each integrator run (a sweep step or a
/// start); `cancel` stops the row at its next integrator step.
pub fn run_row(
    spec: &MapSpec,
    row: usize,
    cancel: &AtomicBool,
    on_run: &(dyn Fn() + Sync),
) -> Result<RowResult, MapError> {
    let params = spec.row_params(row)?;
    let settings = spec.sweep_settings();
    let at = Named {
        name: spec.param.clone(),
        value: spec.values.value(row),
    };
    let failed = |error| match error {
        SweepError::Cancelled => MapError::Cancelled,
        error => MapError::Row {
            param: spec.param.clone(),
            value: at.value,
            error,
        },
    };
    let swept = sweep(&params, &settings, cancel, &|_| on_run()).map_err(failed)?;
    let last = spec.omega.count - 1;
    let mut cells: Vec<Cell> = Vec::new();
    for d in [Direction::Up, Direction::Down] {
        for (i, step) in swept.direction(d).enumerate() {
            let m = &step.measures;
            cells.push(Cell {
                row,
                column: if d == Direction::Up { i } else { last - i },
                omega: step.omega,
                at: at.clone(),
                direction: d,
                class: step.class,
                r_mean: m.r_mean,
                r_max: m.r_max,
                stick_fraction: m.stick_fraction,
                end_state: step.end_state,
            });
        }
    }
    cells.sort_by_key(|c| (c.column, c.direction == Direction::Down));
    // The cells' starts in parallel (one cell's starts one after the other): a task with
    // more cores than rows still uses them all.
    let basins = if spec.samples > 0 {
        use rayon::prelude::*;
        let up = omegas(&settings, Direction::Up);
        up.par_iter()
            .enumerate()
            .map(|(column, &omega)| {
                let classes = (0..spec.samples)
                    .map(|k| {
                        let z0 = start(spec, row, column, k);
                        let class =
                            sample(&params, omega, z0, spec, cancel).map_err(
                                |error| match error {
                                    IntegrationError::Cancelled { .. } => MapError::Cancelled,
                                    error => failed(SweepError::Integration {
                                        omega,
                                        direction: Direction::Up,
                                        error,
                                    }),
                                },
                            )?;
                        on_run();
                        Ok(class)
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Basin {
                    row,
                    column,
                    omega,
                    at: at.clone(),
                    runs: spec.samples,
                    shares: Basin::shares_of(&classes),
                })
            })
            .collect::<Result<Vec<_>, MapError>>()?
    } else {
        Vec::new()
    };
    Ok(RowResult { row, cells, basins })
}

/// The class one start ends in: a sweep step from `z0` (transient, window), run again at
/// tolerances a hundred times tighter when it fails, as a sweep's step is.
fn sample(
    params: &Params,
    omega: f64,
    z0: State,
    spec: &MapSpec,
    cancel: &AtomicBool,
) -> Result<MotionClass, IntegrationError> {
    let s = spec.sweep_settings();
    let th = Thresholds::for_clearance(params.clearance());
    let m = match run_step(params, omega, z0, &s, cancel) {
        Ok((m, _)) => m,
        Err(e @ IntegrationError::Cancelled { .. }) => return Err(e),
        Err(_) => {
            let tighter = crate::sweep::SweepSettings {
                options: Options {
                    rtol: (s.options.rtol * 1e-2).max(1e-14),
                    atol: s.options.atol * 1e-2,
                    ..s.options
                },
                ..s.clone()
            };
            run_step(params, omega, z0, &tighter, cancel)?.0
        }
    };
    Ok(classify(&m, &th))
}

/// Run the rows of `shard` that the file at `path` does not hold yet (all of them when
/// there is no file), in parallel, saving the file after each row. A file of another map
/// or shard is refused, never overwritten. `on_row` is called with each saved row's index.
///
/// When a row fails or is cancelled, the rows in progress still finish or stop, every
/// finished one is saved, and the first failure (else the cancellation) is returned.
pub fn run_map(
    spec: &MapSpec,
    shard: ShardId,
    path: &Path,
    cancel: &AtomicBool,
    on_run: &(dyn Fn() + Sync),
    on_row: &(dyn Fn(usize) + Sync),
) -> Result<MapFile, MapError> {
    spec.validate()?;
    let file = MapFile::resume(path, spec, shard)?;
    let todo: Vec<usize> = file.rows_left();
    let file = Mutex::new(file);
    let results: Vec<Result<(), MapError>> = {
        use rayon::prelude::*;
        todo.par_iter()
            .map(|&row| {
                let done = run_row(spec, row, cancel, on_run)?;
                let mut f = file.lock().unwrap_or_else(|p| p.into_inner());
                f.add(done);
                f.save(path)?;
                drop(f);
                on_row(row);
                Ok(())
            })
            .collect()
    };
    let mut cancelled = false;
    for r in results {
        match r {
            Err(MapError::Cancelled) => cancelled = true,
            Err(e) => return Err(e),
            Ok(()) => {}
        }
    }
    if cancelled {
        return Err(MapError::Cancelled);
    }
    Ok(file.into_inner().unwrap_or_else(|p| p.into_inner()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Axis, Starts};

    fn spec(offset: f64) -> MapSpec {
        MapSpec {
            omega: Axis {
                from: 1.0,
                to: 2.0,
                count: 3,
            },
            param: "T0".into(),
            values: Axis {
                from: 0.1,
                to: 0.3,
                count: 2,
            },
            direction: Direction::Both,
            dwell: 10.0,
            transient: 5.0,
            imperfection: 0.01,
            options: Options::default(),
            samples: 4,
            seed: 42,
            starts: Starts {
                offset,
                twist: 0.5,
                speed: 0.25,
            },
            params: Params::leine2002(),
        }
    }

    /// The starts lie in the stated ranges, fill the disk (the mean of ρ² over a uniform
    /// disk is a²/2: within five standard errors, σ(ρ²) = a²/√12 over 4000 draws), and are
    /// the same when drawn again.
    #[test]
    fn starts_follow_the_stated_distribution() {
        let s = spec(0.8);
        let n = 4000u32;
        let zs: Vec<State> = (0..n).map(|k| start(&s, 1, 2, k)).collect();
        for z in &zs {
            assert!(z[0].hypot(z[1]) <= 0.8);
            assert_eq!((z[2], z[3]), (0.0, 0.0));
            assert!(z[4].abs() <= 0.5 && z[5].abs() <= 0.25);
        }
        let mean_rho2 = zs.iter().map(|z| z[0] * z[0] + z[1] * z[1]).sum::<f64>() / n as f64;
        let se = 0.64 / 12f64.sqrt() / (n as f64).sqrt();
        assert!(
            (mean_rho2 - 0.32).abs() < 5.0 * se,
            "mean rho^2 {mean_rho2}"
        );
        assert_eq!(start(&s, 1, 2, 7), zs[7]);
        assert_ne!(start(&s, 0, 2, 7), zs[7]);
    }

    #[test]
    fn shares_count_each_class_with_its_binomial_error() {
        use MotionClass::*;
        let shares = Basin::shares_of(&[StickSlip, StickSlip, StickSlip, ForwardWhirl]);
        assert_eq!(shares.len(), 2);
        assert_eq!((shares[0].class, shares[0].count), (StickSlip, 3));
        assert_eq!(shares[0].fraction, 0.75);
        assert!((shares[0].error - (0.75f64 * 0.25 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(shares[1].error, shares[0].error);
    }
}
