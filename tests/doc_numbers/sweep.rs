//! docs/results.md, "The hysteresis loop", and README's sweep example: what
//! `stickwhirl sweep` gives. The sweeps run with `--no-match` (the classes and measures do
//! not depend on the matching); where the doc names the bifurcation a jump is matched to,
//! the sweep is matched here to the one shared Fig. 9 (`crate::fig9`), as the command
//! matches it.

use crate::support::{Section, fixed, read, run_str, yaml};
use std::sync::OnceLock;
use stickwhirl::sweep::{Direction, MotionClass, StepResult, Sweep};

/// `stickwhirl sweep --no-match ARGS` (the YAML it writes).
pub fn sweep_with(args: &[&str]) -> Sweep {
    let dir = tempfile::tempdir().unwrap();
    let all = [
        &["sweep", "--no-match", "--quiet", "--yaml", "s.yaml"],
        args,
    ]
    .concat();
    run_str(&all, dir.path());
    yaml(dir.path(), "s.yaml")
}

/// The default sweep (0.3 to 3 rad/s, step 0.05, both ways): about 5 s of CPU.
pub fn default_sweep() -> &'static Sweep {
    static SWEEP: OnceLock<Sweep> = OnceLock::new();
    SWEEP.get_or_init(|| sweep_with(&[]))
}

fn steps(s: &Sweep, d: Direction) -> impl Iterator<Item = &StepResult> {
    s.steps.iter().filter(move |p| p.direction == d)
}

/// The ω of the steps of the loop that the doc's table shows: the last step up in
/// stick-slip, the first up out of it, the first up on E4, the last down on E4 and the
/// first down in stick-slip.
fn loop_ends(s: &Sweep) -> [f64; 5] {
    let up: Vec<&StepResult> = steps(s, Direction::Up).collect();
    let down: Vec<&StepResult> = steps(s, Direction::Down).collect();
    let out_of_stick = up
        .iter()
        .position(|p| p.class != MotionClass::StickSlip)
        .unwrap();
    let on_e4 = |p: &&&StepResult| p.class == MotionClass::BackwardRollingWhirl;
    let first_e4 = up.iter().find(on_e4).unwrap().omega;
    let drop = down
        .iter()
        .position(|p| p.class == MotionClass::StickSlip)
        .unwrap();
    [
        up[out_of_stick - 1].omega,
        up[out_of_stick].omega,
        first_e4,
        down[drop - 1].omega,
        down[drop].omega,
    ]
}

/// The rows of the table "What the model does": the column of one step length.
fn table_column(col: usize) -> Vec<String> {
    let s = Section::of("docs/results.md", "### What the model does");
    s.text()
        .split("| sweep ")
        .skip(1)
        .take(5)
        .map(|row| row.split('|').nth(col).unwrap().trim().to_string())
        .collect()
}

fn loop_section() -> Section {
    let s = Section::of("docs/results.md", "### What the model does");
    s.names("stickwhirl sweep --step 0.01");
    s
}

#[test]
fn results_loop_at_the_default_step_is_what_sweep_gives() {
    let s = loop_section();
    s.names("stickwhirl sweep` (the default");
    let out = default_sweep();
    assert_eq!(out.settings.step, 0.05);
    let ends = loop_ends(out).map(|w| fixed(w, 2));
    assert_eq!(table_column(1), ends, "the table's column of step 0.05");
    // Down: r falls along E4 from the first step to the last before the drop.
    let down: Vec<&StepResult> = steps(out, Direction::Down)
        .take_while(|p| p.class == MotionClass::BackwardRollingWhirl)
        .collect();
    let (first, last) = (down[0], down[down.len() - 1]);
    s.shows(
        "mean r down from omega = 3",
        &format!(
            "from {} m at ω = 3 to {} m",
            fixed(first.measures.r_mean, 2),
            fixed(last.measures.r_mean, 2)
        ),
    );
}

/// The shown rows of README's sweep example, against the same sweep run with
/// `--no-match` (its rows do not depend on the matching; with it the command would
/// compute Fig. 9, a minute and a half).
#[test]
fn readme_sweep_rows_are_what_sweep_prints() {
    let readme = read("README.md");
    let at = readme
        .find("$ stickwhirl sweep --from 1.8 --to 2.8 --step 0.1")
        .unwrap();
    let block = &readme[at..];
    let start = block.find("```text\n").unwrap();
    let end = start + 8 + block[start + 8..].find("```").unwrap();
    let rows: Vec<&str> = block[start..end]
        .lines()
        .filter(|l| l.starts_with("up ") || l.starts_with("down "))
        .collect();
    assert!(rows.len() >= 3, "{rows:?}");
    let dir = tempfile::tempdir().unwrap();
    let printed = run_str(
        &[
            "sweep",
            "--from",
            "1.8",
            "--to",
            "2.8",
            "--step",
            "0.1",
            "--no-match",
            "--quiet",
        ],
        dir.path(),
    );
    for row in rows {
        assert!(
            printed.lines().any(|l| l.trim_end() == row.trim_end()),
            "README's sweep row is not printed: {row:?}\n{printed}"
        );
    }
}

/// The step-0.01 column, and the route up at that step (about 30 s of CPU).
#[test]
#[ignore = "half a minute of CPU: cargo test --release --test doc_numbers -- --ignored"]
fn results_loop_at_step_001_is_what_sweep_gives() {
    loop_section();
    let out = sweep_with(&["--step", "0.01"]);
    let ends = loop_ends(&out).map(|w| fixed(w, 2));
    assert_eq!(table_column(2), ends, "the table's column of step 0.01");
    let route = Section::of("docs/results.md", "### What the model does");
    let range = |class: MotionClass| {
        let ws: Vec<f64> = steps(&out, Direction::Up)
            .filter(|p| p.class == class)
            .map(|p| p.omega)
            .collect();
        format!("{}–{}", fixed(ws[0], 2), fixed(ws[ws.len() - 1], 2))
    };
    route.shows(
        "the stick-slip whirl steps",
        &format!("P2 ({},", range(MotionClass::StickSlipWhirl)),
    );
    let stick_again = steps(&out, Direction::Up)
        .filter(|p| p.class == MotionClass::StickSlipWhirl && p.measures.stick_fraction > 0.0)
        .map(|p| p.omega)
        .next()
        .unwrap();
    route.shows(
        "the return of the stick phase",
        &format!("returning at {}", fixed(stick_again, 2)),
    );
    route.shows(
        "the whirl-with-slip steps",
        &format!("P4 stretch ({})", range(MotionClass::WhirlWithSlip)),
    );
    let [_, out_of_stick, first_e4, _, _] = loop_ends(&out);
    route.shows(
        "the passage from stick-slip to E4",
        &format!("(≈ {} rad/s)", fixed(first_e4 - out_of_stick, 1)),
    );
}

/// The sweep with step 0.02 of the P4 section: which steps are still transients and
/// where the jump to E4 comes.
#[test]
#[ignore = "a quarter of a minute of CPU: cargo test --release --test doc_numbers -- --ignored"]
fn results_p4_sweep_at_step_002_is_what_sweep_gives() {
    let s = Section::of("docs/results.md", "## The oscillatory whirl P4");
    s.names("stickwhirl sweep --step 0.02");
    let out = sweep_with(&["--step", "0.02"]);
    let up: Vec<&StepResult> = steps(&out, Direction::Up).collect();
    let e4 = up
        .iter()
        .position(|p| p.class == MotionClass::BackwardRollingWhirl)
        .unwrap();
    s.shows(
        "the jump to E4",
        &format!("jump to E4 comes at {}", fixed(up[e4].omega, 2)),
    );
    // The run of steps before it that are not on the oscillatory whirl.
    let transients: Vec<f64> = up[..e4]
        .iter()
        .rev()
        .take_while(|p| p.class == MotionClass::QuasiPeriodicOrChaotic)
        .map(|p| p.omega)
        .collect();
    let (lo, hi) = (transients[transients.len() - 1], transients[0]);
    s.shows(
        "the transient steps",
        &format!("steps at {}–{}", fixed(lo, 2), fixed(hi, 2)),
    );
}

/// The sweep's defaults that docs/results.md lists are those `stickwhirl sweep --help`
/// gives.
#[test]
fn results_sweep_defaults_are_what_sweep_help_gives() {
    let s = Section::of("docs/results.md", "## What the files hold");
    let dir = tempfile::tempdir().unwrap();
    let help = run_str(&["sweep", "--help"], dir.path());
    let default = |flag: &str| -> String {
        let line = help
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{flag} <")))
            .unwrap_or_else(|| panic!("sweep --help lacks {flag}"));
        let at = line.find("[default: ").unwrap() + "[default: ".len();
        line[at..].split(']').next().unwrap().to_string()
    };
    for flag in [
        "--from",
        "--to",
        "--step",
        "--dwell",
        "--transient",
        "--direction",
    ] {
        s.shows(
            &format!("the default of {flag}"),
            &format!("{flag} {}", default(flag)),
        );
    }
    s.shows(
        "the imperfection",
        &format!("`--imperfection EPS` [{} m]", default("--imperfection")),
    );
    let p = stickwhirl::session::load(std::path::Path::new(&crate::support::session_path()))
        .unwrap()
        .params;
    let eps: f64 = default("--imperfection").parse().unwrap();
    let percent = 100.0 * eps / p.clearance();
    s.shows(
        "the imperfection in R_c",
        &format!("({percent:.0} % of R_c by default"),
    );
}
