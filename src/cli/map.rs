//! `stickwhirl map`: attractor maps over (ω, a second parameter), rows of quasi-static
//! sweeps with optional random starts per cell ([`crate::map`]); its shards, their merge
//! (`stickwhirl map merge`) and the Slurm job array that runs them on a cluster.

use super::simulate::{check_number, progress_bar};
use super::sweep::{DirectionArg, StepArgs};
use crate::map::slurm::{Job, write_scripts};
use crate::map::{Axis, MapError, MapFile, MapSpec, ShardId, Starts, merge, run_map};
use crate::plot::map_svg;
use crate::session::Session;
use crate::sweep::{Direction, MotionClass, SweepSettings};
use anyhow::{Context, bail};
use clap::{Args, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Map the attractors over ω and a second parameter: one quasi-static sweep of ω per value
/// of the parameter (the rows), every step classified as `stickwhirl sweep` does.
///
/// With --samples K, each cell also runs K random starts (lateral offset up to
/// --start-offset, twist up to ±--start-twist, relative speed up to ±--start-speed, from
/// --seed) and stores the share of starts ending in each class with its binomial error.
/// The rows run in parallel; each finished row is saved to --yaml at once, and the same
/// command run again skips the rows the file holds (Ctrl-C or SIGTERM stops the map with
/// the finished rows kept). --shards N --shard i computes rows i, i+N, … into its own
/// file; `stickwhirl map merge` joins them. --slurm DIR writes a Slurm job array of the
/// shards and a merge job instead of computing.
#[derive(Clone, Debug, Args)]
#[command(
    allow_negative_numbers = true,
    subcommand_negates_reqs = true,
    args_conflicts_with_subcommands = true
)]
pub struct MapArgs {
    #[command(subcommand)]
    pub verb: Option<MapVerb>,
    /// The ω of the columns: from A to B in N values [rad/s] (each row sweeps them).
    #[arg(long, value_name = "A:B:N", required = true)]
    pub omega: Option<String>,
    /// The second parameter, by its session name (T0, k_phi, mu_b, …), from A to B in M
    /// values: one row each.
    #[arg(long, value_name = "NAME=A:B:M", required = true)]
    pub param: Option<String>,
    /// Which way each row is swept.
    #[arg(long, value_enum, default_value = "both")]
    pub direction: DirectionArg,
    #[command(flatten)]
    pub steps: StepArgs,
    /// Random starts per cell (0: the sweeps only).
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub samples: u32,
    /// Seed of the random starts (recorded in the file).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Largest lateral offset of a random start [m] (uniform over the disk).
    #[arg(long, value_name = "M", default_value_t = Starts::default().offset)]
    pub start_offset: f64,
    /// Largest twist φ of a random start [rad] (uniform in ±).
    #[arg(long, value_name = "RAD", default_value_t = Starts::default().twist)]
    pub start_twist: f64,
    /// Largest relative speed dφ/dt of a random start [rad/s] (uniform in ±).
    #[arg(long, value_name = "RAD/S", default_value_t = Starts::default().speed)]
    pub start_speed: f64,
    /// Split the rows into N shards.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub shards: usize,
    /// Compute shard i (rows i, i+N, …) of --shards N.
    #[arg(long, value_name = "I", default_value_t = 0)]
    pub shard: usize,
    /// The map (or shard) file: saved after every row, resumed when it exists.
    #[arg(long, value_name = "FILE", required_unless_present = "slurm")]
    pub yaml: Option<PathBuf>,
    /// SVG file of the map: the classes, coexistence marked.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write a Slurm job array of the --shards into DIR (and its merge job) instead of
    /// computing.
    #[arg(long, value_name = "DIR")]
    pub slurm: Option<PathBuf>,
    /// Submit the Slurm job (with --slurm): `sbatch` the array, then the merge after it.
    #[arg(long, requires = "slurm")]
    pub submit: bool,
    /// Slurm partition of the tasks.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Slurm time limit per task (e.g. 12:00:00).
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// Slurm memory per task (e.g. 1G).
    #[arg(long, requires = "slurm")]
    pub mem: Option<String>,
    /// CPUs per Slurm task (the rows of a task run in parallel on them).
    #[arg(long, default_value_t = 1, requires = "slurm")]
    pub cpus: u32,
    #[command(flatten)]
    pub figure: super::FigureArgs,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run even when the shard would simulate more than 10 000 000 s (about a quarter
    /// of an hour of one core).
    #[arg(long)]
    pub force: bool,
}

#[derive(Clone, Debug, Subcommand)]
pub enum MapVerb {
    /// Merge the shard files of a folder into one map; refuses a missing, duplicated or
    /// foreign shard, naming the file.
    Merge(MergeArgs),
}

#[derive(Clone, Debug, Args)]
pub struct MergeArgs {
    /// The folder of the shard files (every *.yaml in it).
    pub dir: PathBuf,
    /// The merged map file (outside DIR).
    #[arg(long, value_name = "FILE")]
    pub yaml: PathBuf,
    /// SVG file of the merged map.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub figure: super::FigureArgs,
}

/// The most simulated time a map shard runs without `--force` [s].
pub const MAX_SIMULATED_SECONDS: f64 = 1e7;

/// `A:B:N` as an axis, the flag named in errors.
fn parse_axis(flag: &str, text: &str) -> anyhow::Result<Axis> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let [a, b, n] = parts[..] else {
        bail!("{flag} `{text}`: give FROM:TO:COUNT, e.g. 0.5:3:50");
    };
    let num = |s: &str| -> anyhow::Result<f64> {
        let v: f64 = s
            .parse()
            .map_err(|_| anyhow::anyhow!("{flag} `{text}`: `{s}` is not a number"))?;
        check_number(flag, v, |_| true, "")?;
        Ok(v)
    };
    let count: usize = n
        .parse()
        .map_err(|_| anyhow::anyhow!("{flag} `{text}`: the count `{n}` is not a whole number"))?;
    if count == 0 || count > 100_000 {
        bail!("{flag} `{text}`: the count must lie in [1, 100000]");
    }
    Ok(Axis {
        from: num(a)?,
        to: num(b)?,
        count,
    })
}

impl MapArgs {
    /// The map's spec, every flag checked and named.
    pub fn spec(&self, session: &Session) -> anyhow::Result<MapSpec> {
        let omega = parse_axis("--omega", self.omega.as_deref().unwrap_or_default())?;
        let limit = crate::session::OMEGA_LIMIT;
        if omega.from < 0.0 || omega.to > limit || omega.from >= omega.to || omega.count < 2 {
            bail!(
                "--omega: give 0 <= FROM < TO <= {limit} and COUNT >= 2 (each row sweeps from FROM to TO)"
            );
        }
        let text = self.param.as_deref().unwrap_or_default();
        let Some((name, range)) = text.split_once('=') else {
            bail!("--param `{text}`: give NAME=FROM:TO:COUNT, e.g. T0=0.1:0.3:20");
        };
        let values = parse_axis("--param", range)?;
        self.steps.check()?;
        for (flag, v) in [
            ("--start-offset", self.start_offset),
            ("--start-twist", self.start_twist),
            ("--start-speed", self.start_speed),
        ] {
            check_number(flag, v, |v| v >= 0.0, ">= 0")?;
        }
        if self.shards == 0 || self.shard >= self.shards {
            bail!(
                "--shard {} of --shards {}: give N >= 1 and 0 <= i < N",
                self.shard,
                self.shards
            );
        }
        let options = SweepSettings::default().options;
        let spec = MapSpec {
            omega,
            param: name.trim().to_string(),
            values,
            direction: match self.direction {
                DirectionArg::Up => Direction::Up,
                DirectionArg::Down => Direction::Down,
                DirectionArg::Both => Direction::Both,
            },
            dwell: self.steps.dwell,
            transient: self.steps.transient,
            imperfection: self.steps.imperfection,
            options: crate::dynamics::Options {
                rtol: self.steps.rtol,
                atol: self.steps.atol,
                ..options
            },
            samples: self.samples,
            seed: self.seed,
            starts: Starts {
                offset: self.start_offset,
                twist: self.start_twist,
                speed: self.start_speed,
            },
            params: session.params,
        };
        spec.validate().map_err(|e| match e {
            MapError::Param { error, .. } => anyhow::anyhow!("--param: {error}"),
            e => anyhow::anyhow!(e),
        })?;
        Ok(spec)
    }
}

/// `stickwhirl map` and `stickwhirl map merge`. `session_path` is the --session given,
/// for the Slurm tasks to read the same parameters.
pub fn map_command(
    session: &Session,
    session_path: Option<&Path>,
    a: &MapArgs,
) -> anyhow::Result<()> {
    if let Some(MapVerb::Merge(m)) = &a.verb {
        return merge_command(m, &session.curves);
    }
    let spec = a.spec(session)?;
    if let Some(dir) = &a.slurm {
        return slurm_command(&spec, session_path, a, dir);
    }
    let path = a
        .yaml
        .as_deref()
        .expect("clap requires --yaml without --slurm");
    super::check_outputs(&[("--yaml", Some(path)), ("--svg", a.svg.as_deref())])?;
    let style = a.figure.style()?;
    let shard = ShardId {
        index: a.shard,
        count: a.shards,
    };
    let rows = shard.rows(spec.values.count).len();
    let simulated = rows as f64 * spec.runs_per_row() as f64 * (spec.transient + spec.dwell);
    if simulated > MAX_SIMULATED_SECONDS && !a.force {
        bail!(
            "this shard would simulate {simulated:.3e} s of the model ({} rows × {} runs × {} s); \
             give --force to run it anyway, or split it with --shards / --slurm",
            rows,
            spec.runs_per_row(),
            spec.transient + spec.dwell
        );
    }
    let cancel = cancel_on_signals()?;
    let done_before = MapFile::resume(path, &spec, shard)?.rows_done.len();
    let left = (rows - done_before) as u64;
    let bar = progress_bar(
        !a.quiet,
        left * spec.runs_per_row(),
        "{spinner} mapping [{bar:40}] {pos}/{len} runs ({elapsed} elapsed, {eta} left) {msg}",
    );
    let finished = AtomicUsize::new(done_before);
    let on_row = |_row: usize| {
        let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
        bar.set_message(format!("{n}/{rows} rows saved"));
    };
    let result = run_map(&spec, shard, path, &cancel, &|| bar.inc(1), &on_row);
    bar.finish_and_clear();
    let mut out = super::out::stdout();
    let file = match result {
        Ok(file) => file,
        Err(MapError::Cancelled) => bail!(
            "cancelled: {} of {rows} rows are saved in {}; run the same command again to go on",
            finished.load(Ordering::Relaxed),
            path.display()
        ),
        Err(e) => return Err(e).context("the map could not be completed"),
    };
    let _ = print(&file, &mut out);
    let _ = writeln!(out, "wrote {}", path.display());
    if let Some(svg) = &a.svg {
        map_svg(&file, &session.curves, svg, &style).context("--svg")?;
        let _ = writeln!(out, "wrote {}", svg.display());
    }
    Ok(())
}

/// A flag that SIGINT (Ctrl-C) and SIGTERM (Slurm's time limit, `scancel`) set; a second
/// signal while it is set ends the process at once.
fn cancel_on_signals() -> anyhow::Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 130, flag.clone())
            .context("installing the signal handler")?;
        signal_hook::flag::register(sig, flag.clone()).context("installing the signal handler")?;
    }
    Ok(flag)
}

fn merge_command(m: &MergeArgs, curves: &[crate::session::StoredCurve]) -> anyhow::Result<()> {
    super::check_outputs(&[("--yaml", Some(&m.yaml)), ("--svg", m.svg.as_deref())])?;
    let folder = |p: &Path| std::fs::canonicalize(p).ok();
    let parent = m.yaml.parent().filter(|d| !d.as_os_str().is_empty());
    if folder(parent.unwrap_or(Path::new("."))) == folder(&m.dir) {
        bail!(
            "--yaml {}: lies in the folder of the shards, where the next merge would read it as a \
             shard; write it elsewhere",
            m.yaml.display()
        );
    }
    let style = m.figure.style()?;
    let file = merge(&m.dir).context("the shards could not be merged")?;
    file.save(&m.yaml)?;
    let mut out = super::out::stdout();
    let _ = print(&file, &mut out);
    let _ = writeln!(out, "wrote {}", m.yaml.display());
    if let Some(svg) = &m.svg {
        map_svg(&file, curves, svg, &style).context("--svg")?;
        let _ = writeln!(out, "wrote {}", svg.display());
    }
    Ok(())
}

fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("{}: no absolute path", p.display()))
}

fn slurm_command(
    spec: &MapSpec,
    session_path: Option<&Path>,
    a: &MapArgs,
    dir: &Path,
) -> anyhow::Result<()> {
    let default = Path::new(crate::session::DEFAULT_SESSION);
    let session = match session_path {
        Some(p) => Some(absolute(p)?),
        None if default.exists() => Some(absolute(default)?),
        None => None,
    };
    let job = Job {
        dir: absolute(dir)?,
        exe: std::env::current_exe().context("the path of this program")?,
        session,
        workdir: std::env::current_dir().context("the current folder")?,
        shards: a.shards,
        partition: a.partition.clone(),
        time: a.time.clone(),
        mem: a.mem.clone(),
        cpus: a.cpus.max(1),
    };
    let scripts =
        write_scripts(&job, spec).with_context(|| format!("--slurm {}", dir.display()))?;
    let mut out = super::out::stdout();
    let _ = writeln!(
        out,
        "wrote {} ({} tasks, one shard each), {} and {}",
        scripts.array.display(),
        job.shards,
        scripts.merge.display(),
        scripts.submit.display()
    );
    if !a.submit {
        let _ = writeln!(
            out,
            "not submitted: run `bash {}` (or give --submit); the merged map will be {}",
            scripts.submit.display(),
            scripts.yaml.display()
        );
        return Ok(());
    }
    let done = std::process::Command::new("bash")
        .arg(&scripts.submit)
        .output()
        .context("running bash to submit")?;
    if !done.status.success() {
        bail!(
            "sbatch failed ({}): {}",
            done.status,
            String::from_utf8_lossy(&done.stderr).trim()
        );
    }
    let _ = write!(out, "{}", String::from_utf8_lossy(&done.stdout));
    let _ = writeln!(out, "the merged map will be {}", scripts.yaml.display());
    Ok(())
}

/// One letter per class in the human map.
fn letter(c: MotionClass) -> char {
    match c {
        MotionClass::StickSlip => 's',
        MotionClass::ForwardWhirl => 'f',
        MotionClass::BackwardRollingWhirl => 'b',
        MotionClass::WhirlWithSlip => 'w',
        MotionClass::StickSlipWhirl => 'S',
        MotionClass::QuasiPeriodicOrChaotic => 'q',
        MotionClass::Equilibrium => 'e',
        MotionClass::GrowingOscillation => 'g',
    }
}

/// The human summary: a line of class letters per row and direction, `*` under the
/// cells where up and down disagree, and the basins' spread.
pub fn print(f: &MapFile, out: &mut impl Write) -> std::io::Result<()> {
    let s = &f.map;
    writeln!(
        out,
        "map over omega [{}, {}] ({} columns) and {} [{}, {}] ({} rows): {} rows of shard {} of {} done",
        s.omega.from,
        s.omega.to,
        s.omega.count,
        s.param,
        s.values.from,
        s.values.to,
        s.values.count,
        f.rows_done.len(),
        f.shard.index,
        f.shard.count
    )?;
    let key: Vec<String> = MotionClass::ALL
        .iter()
        .map(|&c| format!("{} {}", letter(c), c.name()))
        .collect();
    writeln!(out, "classes: {}", key.join(", "))?;
    let width = s.param.len().max(6);
    for &row in &f.rows_done {
        let value = s.values.value(row);
        let line = |d: Direction| -> String {
            (0..s.omega.count)
                .map(|c| f.cell(row, c, d).map_or(' ', |k| letter(k.class)))
                .collect()
        };
        for &d in s.direction.parts() {
            writeln!(
                out,
                "{:>width$} {:<5} {}",
                crate::model::shown(value),
                format!("{d:?}").to_lowercase(),
                line(d)
            )?;
        }
        if s.direction == Direction::Both {
            let (up, down) = (line(Direction::Up), line(Direction::Down));
            let marks: String = up
                .chars()
                .zip(down.chars())
                .map(|(u, d)| if u != d { '*' } else { '.' })
                .collect();
            writeln!(out, "{:>width$} {:<5} {marks}", "", "both")?;
        }
    }
    if s.samples > 0 {
        let mixed = f.basins.iter().filter(|b| b.shares.len() > 1).count();
        writeln!(
            out,
            "basins: {} random starts per cell (seed {}); {} of {} cells reached more than one class",
            s.samples,
            s.seed,
            mixed,
            f.basins.len()
        )?;
    }
    Ok(())
}
