//! The map as a Slurm job: a job array of one task per shard (`#SBATCH --array=0-(N-1)`,
//! `SLURM_ARRAY_TASK_ID` → `--shard`, a log per task), and a merge job that runs only
//! when every task has succeeded (`--dependency=afterok`), with `submit.sh` to submit
//! the pair. Nothing is submitted unless asked.
//!
//! The tasks run the same program with the same settings, each writing its own shard
//! file; the merge checks by the map's hash that they all computed one map. A task that
//! is killed (time limit, pre-emption) and requeued resumes its shard file.

use super::MapSpec;
use std::path::{Path, PathBuf};

/// Where and how the job runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// The job folder: scripts, `shards/`, `logs/`, the merged `map.yaml` and `map.svg`.
    pub dir: PathBuf,
    /// The program the tasks run (absolute).
    pub exe: PathBuf,
    /// The session file of the parameters (absolute), if one was given.
    pub session: Option<PathBuf>,
    /// The folder the tasks run in (absolute).
    pub workdir: PathBuf,
    pub shards: usize,
    /// `#SBATCH` settings: partition, time limit, memory per task, CPUs per task.
    pub partition: Option<String>,
    pub time: Option<String>,
    pub mem: Option<String>,
    pub cpus: u32,
}

/// The paths of the written scripts.
#[derive(Clone, Debug, PartialEq)]
pub struct Scripts {
    pub array: PathBuf,
    pub merge: PathBuf,
    pub submit: PathBuf,
    /// The merged map the merge job writes.
    pub yaml: PathBuf,
    pub svg: PathBuf,
}

/// `text` quoted for the shell.
fn quoted(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

fn shown(p: &Path) -> String {
    quoted(&p.display().to_string())
}

/// The `map` arguments that compute `spec` (all but the base parameters, which come from
/// the session, and the shard).
pub fn map_args(spec: &MapSpec) -> Vec<String> {
    let (o, v, s) = (&spec.omega, &spec.values, &spec.starts);
    let direction = match spec.direction {
        crate::sweep::Direction::Up => "up",
        crate::sweep::Direction::Down => "down",
        crate::sweep::Direction::Both => "both",
    };
    let pairs: Vec<(&str, String)> = vec![
        ("--omega", format!("{}:{}:{}", o.from, o.to, o.count)),
        (
            "--param",
            format!("{}={}:{}:{}", spec.param, v.from, v.to, v.count),
        ),
        ("--direction", direction.into()),
        ("--dwell", spec.dwell.to_string()),
        ("--transient", spec.transient.to_string()),
        ("--imperfection", spec.imperfection.to_string()),
        ("--rtol", spec.options.rtol.to_string()),
        ("--atol", spec.options.atol.to_string()),
        ("--samples", spec.samples.to_string()),
        ("--seed", spec.seed.to_string()),
        ("--start-offset", s.offset.to_string()),
        ("--start-twist", s.twist.to_string()),
        ("--start-speed", s.speed.to_string()),
    ];
    pairs
        .into_iter()
        .flat_map(|(flag, value)| [flag.to_string(), value])
        .collect()
}

fn header(job: &Job, name: &str, log: &str) -> String {
    let mut h = format!(
        "#!/bin/bash\n#SBATCH --job-name={name}\n#SBATCH --output={}\n#SBATCH --chdir={}\n\
         #SBATCH --cpus-per-task={}\n",
        job.dir.join("logs").join(log).display(),
        job.workdir.display(),
        job.cpus
    );
    for (key, value) in [
        ("partition", &job.partition),
        ("time", &job.time),
        ("mem", &job.mem),
    ] {
        if let Some(v) = value {
            h.push_str(&format!("#SBATCH --{key}={v}\n"));
        }
    }
    h
}

fn program(job: &Job) -> String {
    let mut p = shown(&job.exe);
    if let Some(s) = &job.session {
        p.push_str(&format!(" --session {}", shown(s)));
    }
    p
}

/// Write the scripts of `job` for `spec` into `job.dir` (creating `shards/` and `logs/`).
pub fn write_scripts(job: &Job, spec: &MapSpec) -> std::io::Result<Scripts> {
    for sub in ["shards", "logs"] {
        std::fs::create_dir_all(job.dir.join(sub))?;
    }
    let args: Vec<String> = map_args(spec).iter().map(|a| quoted(a)).collect();
    let shards = job.dir.join("shards");
    let array = format!(
        "{}#SBATCH --array=0-{}\n\
         # One shard per task; a task started again resumes its shard file.\n\
         set -euo pipefail\n\
         export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
         exec {} map {} --shards {} --shard \"$SLURM_ARRAY_TASK_ID\" \\\n  --yaml {}/shard-\"$SLURM_ARRAY_TASK_ID\".yaml --quiet\n",
        header(job, "stickwhirl-map", "shard-%a.out"),
        job.shards - 1,
        program(job),
        args.join(" "),
        job.shards,
        shown(&shards),
    );
    let scripts = Scripts {
        array: job.dir.join("map-array.sbatch"),
        merge: job.dir.join("map-merge.sbatch"),
        submit: job.dir.join("submit.sh"),
        yaml: job.dir.join("map.yaml"),
        svg: job.dir.join("map.svg"),
    };
    let merge = format!(
        "{}# Runs after every task of the array succeeded (submit.sh: --dependency=afterok).\n\
         set -euo pipefail\n\
         exec {} map merge {} --yaml {} --svg {}\n",
        header(job, "stickwhirl-map-merge", "merge.out"),
        program(job),
        shown(&shards),
        shown(&scripts.yaml),
        shown(&scripts.svg),
    );
    let submit = format!(
        "#!/bin/bash\n# Submit the map's job array, then its merge to run after it succeeded.\n\
         set -euo pipefail\n\
         array=$(sbatch --parsable {})\n\
         array=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" {})\n\
         merge=${{merge%%;*}}\n\
         echo \"array job $array, merge job $merge\"\n",
        shown(&scripts.array),
        shown(&scripts.merge),
    );
    for (path, text) in [
        (&scripts.array, array),
        (&scripts.merge, merge),
        (&scripts.submit, submit),
    ] {
        crate::session::write_atomically(path, text.as_bytes())?;
    }
    Ok(scripts)
}

#[cfg(test)]
mod tests {
    #[test]
    fn quoting_survives_a_quote() {
        assert_eq!(super::quoted("a b'c"), r"'a b'\''c'");
    }
}
