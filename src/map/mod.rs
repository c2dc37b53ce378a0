//! Attractor maps over (ω, a second parameter): which motion the model settles on, cell
//! by cell, and from how many random starts (issue 15).
//!
//! Why a module of its own: a map is many sweeps, not a new analysis. Each row is a
//! quasi-static sweep of ω ([`crate::sweep`], its settings and its classification
//! unchanged) at one value of a second parameter (any field of [`crate::model::Params`],
//! by its YAML name: `T0`, `k_phi`, …). The rows are independent, so they run in parallel
//! and can be split over the tasks of a cluster job; this module adds only what that
//! needs:
//!
//! * [`run`]: a row (its sweeps, and with samples its random starts), and a map's rows in
//!   parallel, each finished row saved at once so that a map started again skips it.
//! * [`file`]: the map file (one YAML per shard, its rows so far), and the merge of the
//!   shards with its checks: every shard present once, all of one map by their hash.
//! * [`slurm`]: the job-array script and the merge job for Slurm.
//! * [`rng`]: the seeded generator of the random starts.
//!
//! # Basins
//! With `samples = K`, every cell (ω, p) also runs K starts drawn independently of each
//! other and of the sweeps: the rotor at (x, y) = ρ (cos θ, sin θ), ρ = a √u₁ (uniform over
//! the disk of radius a, the lateral offset), θ = 2π u₂, at rest laterally, twisted by
//! φ = b (2u₃ − 1) and turning at φ̇ = c (2u₄ − 1) relative to the table (w = ω + φ̇), with
//! u₁…u₄ uniform on [0, 1) from the start's own stream ([`rng::SplitMix64::for_start`]).
//! Each start runs one sweep step (the transient, then the measured window) and is
//! classified by the sweep's rules. The share of the K starts that end in class c is the
//! basin fraction p̂_c, with the binomial standard error √(p̂_c (1 − p̂_c) / K).
//!
//! # Coexistence
//! With `direction = both`, a cell whose sweep up and sweep down end in different classes
//! lies where two attractors coexist (the loop of the paper's Section 10): which one the
//! drillstring shows depends on its history.

pub mod file;
pub mod rng;
pub mod run;
pub mod slurm;

pub use file::{MapFile, merge};
pub use run::run_map;

use crate::dynamics::Options;
use crate::model::{ParamError, Params};
use crate::sweep::{Direction, MotionClass, SweepSettings};
use serde::{Deserialize, Serialize};

/// Equally spaced values from `from` to `to` (both included; one value: `from`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

impl Axis {
    /// The i-th value; the last is `to` exactly.
    pub fn value(&self, i: usize) -> f64 {
        if i + 1 >= self.count {
            return if self.count <= 1 { self.from } else { self.to };
        }
        self.from + (self.to - self.from) * i as f64 / (self.count - 1) as f64
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }

    /// The spacing (0 for one value).
    pub fn spacing(&self) -> f64 {
        if self.count <= 1 {
            0.0
        } else {
            (self.to - self.from) / (self.count - 1) as f64
        }
    }
}

/// The distribution of the random starts (see the module docs): the largest lateral
/// offset a \[m\], twist b \[rad\] and relative speed c [rad/s].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Starts {
    pub offset: f64,
    pub twist: f64,
    pub speed: f64,
}

impl Default for Starts {
    /// Offsets over 90 % of the paper's clearance R_c = 1 m (wall contact and free
    /// whirl both reachable), twist ±1 rad (five times the twist T0/k_φ = 0.2 rad that the
    /// friction level holds), relative speed ±1 rad/s (the rotor from standing to twice the
    /// table's speed at ω = 1).
    fn default() -> Starts {
        Starts {
            offset: 0.9,
            twist: 1.0,
            speed: 1.0,
        }
    }
}

/// Everything that decides a map's cells: its grid, the sweep's settings, the starts and
/// the base parameters. Its hash names the map in every shard file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapSpec {
    /// The ω of the columns [rad/s] (`count` ≥ 2: each row is a sweep from `from` to `to`).
    pub omega: Axis,
    /// The second parameter, by its YAML name in [`Params`] (`T0`, `k_phi`, …).
    pub param: String,
    /// Its values, one per row.
    pub values: Axis,
    pub direction: Direction,
    /// The sweep's measured window, transient and imperfection per step (see
    /// [`SweepSettings`]).
    pub dwell: f64,
    pub transient: f64,
    pub imperfection: f64,
    pub options: Options,
    /// Random starts per cell (0: sweeps only).
    pub samples: u32,
    pub seed: u64,
    pub starts: Starts,
    /// The parameters of every row but the one varied.
    pub params: Params,
}

impl MapSpec {
    /// Refuse a map no sweep can run, naming the setting.
    pub fn validate(&self) -> Result<(), MapError> {
        if self.omega.count < 2 || self.omega.from >= self.omega.to {
            return Err(MapError::Bad(format!(
                "omega = {}:{}:{} must rise over at least 2 values",
                self.omega.from, self.omega.to, self.omega.count
            )));
        }
        if self.values.count < 1 {
            return Err(MapError::Bad(format!("{} has no values", self.param)));
        }
        for i in 0..self.values.count {
            self.row_params(i)?;
        }
        let s = &self.starts;
        for (what, v) in [("offset", s.offset), ("twist", s.twist), ("speed", s.speed)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(MapError::Bad(format!(
                    "start {what} = {v} must be a finite number >= 0"
                )));
            }
        }
        self.sweep_settings()
            .validate()
            .map_err(|e| MapError::Bad(e.to_string()))
    }

    /// The parameters of row `row`.
    pub fn row_params(&self, row: usize) -> Result<Params, MapError> {
        let value = self.values.value(row);
        self.params
            .with(&self.param, value)
            .map_err(|error| MapError::Param { value, error })
    }

    /// The sweep of every row: ω over the columns, the map's direction and step settings.
    pub fn sweep_settings(&self) -> SweepSettings {
        SweepSettings {
            from: self.omega.from,
            to: self.omega.to,
            step: self.omega.spacing(),
            dwell: self.dwell,
            transient: self.transient,
            imperfection: self.imperfection,
            direction: self.direction,
            initial: None,
            options: Options {
                variational: false,
                ..self.options
            },
        }
    }

    /// Integrator runs of one row: a step per column and direction, and the samples.
    pub fn runs_per_row(&self) -> u64 {
        let cols = self.omega.count as u64;
        cols * (self.direction.parts().len() as u64 + self.samples as u64)
    }

    /// The map's name: FNV-1a (64 bit) of the spec's YAML, in hex. The YAML writes every
    /// number in its shortest exact form, so two specs have one hash exactly when they
    /// are equal field for field.
    pub fn hash(&self) -> String {
        let text = yaml_serde::to_string(self).expect("a spec serialises");
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }
}

/// The value of the second parameter, written under the parameter's own name (`T0: 0.2`).
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    pub name: String,
    pub value: f64,
}

impl Serialize for Named {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(1))?;
        m.serialize_entry(&self.name, &self.value)?;
        m.end()
    }
}

impl<'de> Deserialize<'de> for Named {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let m = std::collections::BTreeMap::<String, f64>::deserialize(d)?;
        let mut it = m.into_iter();
        match (it.next(), it.next()) {
            (Some((name, value)), None) => Ok(Named { name, value }),
            _ => Err(serde::de::Error::custom(
                "a cell holds exactly one field besides its own: the second parameter",
            )),
        }
    }
}

/// One cell of one direction: where it is, the class the sweep's step ended in, and the
/// measures it was decided from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    pub row: usize,
    pub column: usize,
    pub omega: f64,
    #[serde(flatten)]
    pub at: Named,
    pub direction: Direction,
    pub class: MotionClass,
    pub r_mean: f64,
    pub r_max: f64,
    pub stick_fraction: f64,
    /// (x, y, ẋ, ẏ, φ, φ̇) at the end of the step.
    pub end_state: [f64; 6],
}

/// The share of a cell's random starts that ended in one class.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Share {
    pub class: MotionClass,
    pub count: u32,
    /// p̂ = count / runs.
    pub fraction: f64,
    /// The binomial standard error √(p̂ (1 − p̂) / runs).
    pub error: f64,
}

/// The basin fractions of one cell (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Basin {
    pub row: usize,
    pub column: usize,
    pub omega: f64,
    #[serde(flatten)]
    pub at: Named,
    pub runs: u32,
    /// The classes reached, most frequent first.
    pub shares: Vec<Share>,
}

impl Basin {
    /// The shares of `classes` (one per start).
    pub fn shares_of(classes: &[MotionClass]) -> Vec<Share> {
        let n = classes.len() as u32;
        let mut shares: Vec<Share> = MotionClass::ALL
            .iter()
            .filter_map(|&c| {
                let count = classes.iter().filter(|&&k| k == c).count() as u32;
                (count > 0).then(|| {
                    let p = count as f64 / n as f64;
                    Share {
                        class: c,
                        count,
                        fraction: p,
                        error: (p * (1.0 - p) / n as f64).sqrt(),
                    }
                })
            })
            .collect();
        shares.sort_by_key(|s| std::cmp::Reverse(s.count));
        shares
    }
}

/// Which rows a shard computes: `index`, `index + count`, ….
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardId {
    pub index: usize,
    pub count: usize,
}

impl ShardId {
    pub const WHOLE: ShardId = ShardId { index: 0, count: 1 };

    pub fn rows(&self, rows: usize) -> Vec<usize> {
        (self.index..rows).step_by(self.count.max(1)).collect()
    }
}

/// Why a map stopped or a merge was refused; every message names the file it is about.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    #[error("invalid map: {0}")]
    Bad(String),
    #[error("row at {value}: {error}")]
    Param { value: f64, error: ParamError },
    #[error("the row at {param} = {value} stopped: {error}")]
    Row {
        param: String,
        value: f64,
        error: crate::sweep::SweepError,
    },
    #[error("the map was cancelled (the finished rows are saved; run it again to go on)")]
    Cancelled,
    #[error("{file}: {message}")]
    File { file: String, message: String },
}
