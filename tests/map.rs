//! The attractor map against itself computed another way: split into shards and merged
//! (N = 1, 3, 7) it must equal the map computed in one piece, cell for cell and byte for
//! byte; killed halfway and started again, it must equal the map run straight through,
//! having computed only the rows it lacked. The merge must refuse, naming the file, a
//! missing shard, a duplicated one, one of another grid, an unfinished one and an edited
//! one. And the map through a real single-node Slurm (scripts/slurm-local.sh) must equal
//! the local run, when Slurm can be installed here.
//!
//! The maps are tiny (3 × 7 cells, 5 s transient and 5 s window, 2 starts per cell) so that
//! the file runs in seconds; the mechanisms tested do not depend on the size.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use stickwhirl::dynamics::Options;
use stickwhirl::map::{Axis, MapError, MapFile, MapSpec, ShardId, Starts, file, merge, run_map};
use stickwhirl::model::Params;
use stickwhirl::sweep::{Direction, MotionClass};

fn spec() -> MapSpec {
    MapSpec {
        omega: Axis {
            from: 0.5,
            to: 2.5,
            count: 3,
        },
        param: "T0".into(),
        values: Axis {
            from: 0.1,
            to: 0.4,
            count: 7,
        },
        direction: Direction::Both,
        dwell: 5.0,
        transient: 5.0,
        imperfection: 0.01,
        options: Options {
            variational: false,
            ..Options::default()
        },
        samples: 2,
        seed: 2026,
        starts: Starts::default(),
        params: Params::leine2002(),
    }
}

fn never() -> AtomicBool {
    AtomicBool::new(false)
}

/// Compute `shard` of `spec` into `path`.
fn shard(spec: &MapSpec, s: ShardId, path: &Path) -> MapFile {
    run_map(spec, s, path, &never(), &|| {}, &|_| {}).expect("the shard runs")
}

/// The map in one piece, and its file's text.
fn whole() -> &'static (MapFile, String, tempfile::TempDir) {
    static WHOLE: OnceLock<(MapFile, String, tempfile::TempDir)> = OnceLock::new();
    WHOLE.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("whole.yaml");
        let f = shard(&spec(), ShardId::WHOLE, &path);
        let text = std::fs::read_to_string(&path).unwrap();
        (f, text, dir)
    })
}

/// The shard files of an N-shard run of `spec` in a fresh folder.
fn shards(spec: &MapSpec, n: usize) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for i in 0..n {
        let s = ShardId { index: i, count: n };
        shard(spec, s, &dir.path().join(format!("shard-{i}.yaml")));
    }
    dir
}

fn refusal(dir: &Path) -> String {
    match merge(dir) {
        Ok(_) => panic!("the merge of {} was not refused", dir.display()),
        Err(e) => e.to_string(),
    }
}

fn name(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn the_whole_map_has_every_cell_of_both_directions_and_its_basins() {
    let (f, _, _) = whole();
    assert!(f.complete());
    assert_eq!(f.cells.len(), 7 * 3 * 2);
    assert_eq!(f.basins.len(), 7 * 3);
    assert!(
        f.basins
            .iter()
            .all(|b| b.runs == 2 && b.shares.iter().map(|s| s.count).sum::<u32>() == 2)
    );
    // The cells hold the row's parameter value under its name, and their ω is the column's.
    for c in &f.cells {
        assert_eq!(c.at.name, "T0");
        assert_eq!(c.at.value, f.map.values.value(c.row));
        assert!((c.omega - f.map.omega.value(c.column)).abs() < 1e-12);
    }
    // Not one class throughout: the map has something to tell apart.
    let first = f.cells[0].class;
    assert!(f.cells.iter().any(|c| c.class != first), "{:?}", first);
}

#[test]
fn sharded_and_merged_equals_the_map_in_one_piece_for_1_3_and_7_shards() {
    let (whole, text, _) = whole();
    for n in [1, 3, 7] {
        let dir = shards(&spec(), n);
        let merged = merge(dir.path()).unwrap_or_else(|e| panic!("{n} shards: {e}"));
        for (a, b) in merged.cells.iter().zip(&whole.cells) {
            assert_eq!(a, b, "{n} shards: cell ({}, {})", b.row, b.column);
        }
        assert_eq!(&merged, whole, "{n} shards");
        let out = tempfile::tempdir().unwrap();
        let path = out.path().join("merged.yaml");
        merged.save(&path).unwrap();
        assert_eq!(&std::fs::read_to_string(&path).unwrap(), text, "{n} shards");
    }
}

#[test]
fn a_map_killed_halfway_and_started_again_equals_the_map_run_straight_through() {
    let (whole, text, _) = whole();
    let s = spec();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.yaml");
    // Killed after the first row is saved: the rows in progress stop at their next
    // integrator step.
    let cancel = never();
    let stopped = run_map(&s, ShardId::WHOLE, &path, &cancel, &|| {}, &|_| {
        cancel.store(true, Ordering::Relaxed)
    });
    assert!(matches!(stopped, Err(MapError::Cancelled)), "{stopped:?}");
    let partial = file::load(&path).unwrap();
    let kept = partial.rows_done.len();
    assert!((1..7).contains(&kept), "{kept} rows kept");
    // Started again: only the missing rows are computed.
    let runs = AtomicU64::new(0);
    let again = run_map(
        &s,
        ShardId::WHOLE,
        &path,
        &never(),
        &|| {
            runs.fetch_add(1, Ordering::Relaxed);
        },
        &|_| {},
    )
    .unwrap();
    assert_eq!(
        runs.load(Ordering::Relaxed),
        (7 - kept) as u64 * s.runs_per_row(),
        "the restart computed rows it had"
    );
    assert_eq!(&again, whole);
    assert_eq!(&std::fs::read_to_string(&path).unwrap(), text);
}

#[test]
fn a_file_of_another_map_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.yaml");
    let mut small = spec();
    small.values.count = 1;
    shard(&small, ShardId::WHOLE, &path);
    let before = std::fs::read(&path).unwrap();
    let e = run_map(&spec(), ShardId::WHOLE, &path, &never(), &|| {}, &|_| {}).unwrap_err();
    let e = e.to_string();
    assert!(e.contains(&name(&path)) && e.contains("another map"), "{e}");
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn merge_refuses_a_missing_shard_naming_the_folder_and_the_files() {
    let dir = shards(&spec(), 3);
    let gone = dir.path().join("shard-1.yaml");
    std::fs::remove_file(&gone).unwrap();
    let e = refusal(dir.path());
    assert!(e.contains("shards [1] of 3 are missing"), "{e}");
    assert!(
        e.contains(&name(dir.path())) && e.contains("shard-1.yaml"),
        "{e}"
    );
    assert!(e.contains(&name(&dir.path().join("shard-2.yaml"))), "{e}");
}

#[test]
fn merge_refuses_a_duplicated_shard_naming_both_files() {
    let dir = shards(&spec(), 3);
    let copy = dir.path().join("shard-2-again.yaml");
    std::fs::copy(dir.path().join("shard-2.yaml"), &copy).unwrap();
    let e = refusal(dir.path());
    assert!(e.contains("is shard 2 of 3 again"), "{e}");
    assert!(e.contains(&name(&dir.path().join("shard-2.yaml"))), "{e}");
    assert!(e.contains(&name(&copy)), "{e}");
}

#[test]
fn merge_refuses_a_shard_of_another_grid_naming_it() {
    let dir = shards(&spec(), 3);
    let mut other = spec();
    other.omega.count = 4;
    let foreign = dir.path().join("shard-1.yaml");
    std::fs::remove_file(&foreign).unwrap();
    shard(&other, ShardId { index: 1, count: 3 }, &foreign);
    let e = refusal(dir.path());
    assert!(e.contains("belongs to another map"), "{e}");
    assert!(e.contains(&name(&foreign)), "{e}");
}

#[test]
fn merge_refuses_an_unfinished_and_an_edited_shard_naming_it() {
    let s = spec();
    let dir = shards(&s, 3);
    let path = dir.path().join("shard-0.yaml");
    let mut f = file::load(&path).unwrap();
    let complete = f.clone();
    f.rows_done.retain(|&r| r != 3);
    f.cells.retain(|c| c.row != 3);
    f.save(&path).unwrap();
    let e = refusal(dir.path());
    assert!(
        e.contains(&name(&path)) && e.contains("rows [3] are missing"),
        "{e}"
    );
    let mut edited = complete;
    edited.map.seed += 1;
    edited.save(&path).unwrap();
    let e = refusal(dir.path());
    assert!(e.contains(&name(&path)) && e.contains("was edited"), "{e}");
}

/// scripts/slurm-local.sh brings up munged, slurmctld and slurmd on this machine, runs a
/// small map as a job array of 3 shards and its merge, and compares the merged file with
/// the local run byte for byte. It exits 77 when Slurm is absent and cannot be installed
/// (no root, no network): then this test says so and passes without running anything else.
#[test]
fn a_map_through_a_single_node_slurm_equals_the_local_run() {
    let script: PathBuf = [env!("CARGO_MANIFEST_DIR"), "scripts", "slurm-local.sh"]
        .iter()
        .collect();
    let out = std::process::Command::new("bash")
        .arg(&script)
        .arg(env!("CARGO_BIN_EXE_stickwhirl"))
        .output()
        .expect("bash runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    match out.status.code() {
        Some(0) => assert!(text.contains("merged map equals the local run"), "{text}"),
        Some(77) => eprintln!("SKIPPED the Slurm test: {text}"),
        code => panic!("scripts/slurm-local.sh failed ({code:?}):\n{text}"),
    }
}

/// Cancelled while its random starts run (after every sweep step of the row), a row stops
/// as cancelled, not as a failed integration: the map keeps its rows and can go on.
#[test]
fn a_row_cancelled_during_its_random_starts_stops_as_cancelled() {
    let s = spec();
    let cancel = never();
    let runs = AtomicU64::new(0);
    let steps = 2 * s.omega.count as u64;
    let r = stickwhirl::map::run::run_row(&s, 0, &cancel, &|| {
        if runs.fetch_add(1, Ordering::Relaxed) + 1 == steps {
            cancel.store(true, Ordering::Relaxed);
        }
    });
    assert!(matches!(r, Err(MapError::Cancelled)), "{r:?}");
    assert_eq!(runs.load(Ordering::Relaxed), steps, "no start finished");
}

// The command line: the same map through `stickwhirl map`, its shards and `map merge`.

#[path = "common/binary.rs"]
mod binary;
use binary::stickwhirl;

const TINY: [&str; 12] = [
    "map",
    "--omega",
    "0.5:2.5:3",
    "--param",
    "T0=0.1:0.4:3",
    "--dwell",
    "5",
    "--transient",
    "5",
    "--samples",
    "1",
    "--quiet",
];

fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    TINY.iter().copied().chain(extra.iter().copied()).collect()
}

#[test]
fn the_command_line_shards_merges_and_draws_the_map_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).display().to_string();
    std::fs::create_dir(dir.path().join("shards")).unwrap();
    let (ok, out, err) = stickwhirl(&with(&["--yaml", &p("whole.yaml"), "--svg", &p("w.svg")]));
    assert!(ok, "{err}");
    assert!(
        out.contains("3 rows of shard 0 of 1 done") && out.contains("both"),
        "{out}"
    );
    for i in ["0", "1"] {
        let f = p(&format!("shards/shard-{i}.yaml"));
        let (ok, _, err) = stickwhirl(&with(&["--shards", "2", "--shard", i, "--yaml", &f]));
        assert!(ok, "{err}");
    }
    let args = ["map", "merge", &p("shards"), "--yaml", &p("merged.yaml")];
    let (ok, out, err) = stickwhirl(&[&args[..], &["--svg", &p("m.svg")]].concat());
    assert!(ok, "{err}");
    assert!(out.contains("wrote"), "{out}");
    let read = |n: &str| std::fs::read_to_string(dir.path().join(n)).unwrap();
    assert_eq!(read("merged.yaml"), read("whole.yaml"));
    assert_eq!(read("m.svg"), read("w.svg"));
    assert!(read("m.svg").contains("coexistence"));
    // The merged file may not go among the shards; a foreign file there is refused, named.
    let inside = p("shards/merged.yaml");
    let (ok, _, err) = stickwhirl(&["map", "merge", &p("shards"), "--yaml", &inside]);
    assert!(
        !ok && err.contains("lies in the folder of the shards"),
        "{err}"
    );
    std::fs::copy(
        dir.path().join("whole.yaml"),
        dir.path().join("shards/x.yaml"),
    )
    .unwrap();
    let (ok, _, err) = stickwhirl(&args);
    assert!(
        !ok && err.contains("x.yaml") && err.contains("another map"),
        "{err}"
    );
}

#[test]
fn bad_map_flags_are_refused_with_the_flag_named() {
    for (extra, says) in [
        (vec!["--param", "Q=0.1:0.2:2"], "there is no parameter `Q`"),
        (
            vec!["--param", "T0=0.1:0.2"],
            "--param `0.1:0.2`: give FROM:TO:COUNT",
        ),
        (vec!["--param", "k=0:1:2"], "parameter `k` = 0"),
        (
            vec!["--shards", "2", "--shard", "2"],
            "--shard 2 of --shards 2",
        ),
        (vec!["--start-twist", "-1"], "--start-twist"),
    ] {
        let mut args: Vec<&str> = vec!["map", "--omega", "0.5:2.5:3", "--yaml", "/tmp/x.yaml"];
        if !extra.contains(&"--param") {
            args.extend(["--param", "T0=0.1:0.2:2"]);
        }
        args.extend(extra.iter());
        let (ok, _, err) = stickwhirl(&args);
        assert!(!ok && err.contains(says), "{args:?}: {err}");
    }
    let (ok, out, _) = stickwhirl(&["map", "--help"]);
    assert!(ok && out.contains("--samples") && out.contains("--slurm") && out.contains("merge"));
}

#[test]
fn slurm_scripts_are_written_and_not_submitted_without_submit() {
    let dir = tempfile::tempdir().unwrap();
    let job = dir.path().join("job");
    let j = job.display().to_string();
    let (ok, out, err) = stickwhirl(&with(&[
        "--shards",
        "3",
        "--slurm",
        &j,
        "--partition",
        "short",
        "--time",
        "0:10:00",
    ]));
    assert!(ok, "{err}");
    assert!(out.contains("not submitted"), "{out}");
    let array = std::fs::read_to_string(job.join("map-array.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-2",
        "#SBATCH --partition=short",
        "#SBATCH --time=0:10:00",
        "--shards 3 --shard \"$SLURM_ARRAY_TASK_ID\"",
        "shard-%a.out",
        "'--param' 'T0=0.1:0.4:3'",
    ] {
        assert!(array.contains(line), "{line} in\n{array}");
    }
    let submit = std::fs::read_to_string(job.join("submit.sh")).unwrap();
    assert!(
        submit.contains("--dependency=afterok:\"$array\""),
        "{submit}"
    );
    let merge = std::fs::read_to_string(job.join("map-merge.sbatch")).unwrap();
    assert!(
        merge.contains("map merge") && merge.contains("map.yaml"),
        "{merge}"
    );
    assert!(job.join("shards").is_dir() && job.join("logs").is_dir());
}

/// Ctrl-C (SIGINT) stops a running map with its finished rows saved and a non-zero exit;
/// the same command then finishes it, equal to the map run straight through.
#[test]
fn ctrl_c_keeps_the_finished_rows_and_the_same_command_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.yaml");
    let f = path.display().to_string();
    let args = [
        "map",
        "--omega",
        "0.5:2.5:3",
        "--param",
        "T0=0.1:0.4:8",
        "--dwell",
        "50",
        "--transient",
        "50",
        "--samples",
        "30",
        "--quiet",
        "--yaml",
        &f,
    ];
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !path.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // SAFETY: kill(2) on the child's pid, which is alive (not yet waited for).
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("cancelled"), "{err}");
    let kept = file::load(&path).unwrap().rows_done.len();
    assert!((1..8).contains(&kept), "{kept} rows kept");
    let (ok, _, err) = stickwhirl(&args);
    assert!(ok, "{err}");
    let straight = dir.path().join("straight.yaml");
    let s = straight.display().to_string();
    let (ok, _, err) = stickwhirl(&[&args[..13], &[&s]].concat());
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&straight).unwrap()
    );
}

/// A map file goes through the input gate: a device or a deeply nested text is refused with
/// the file named, before any parsing.
#[test]
fn a_map_file_that_is_not_a_regular_text_is_refused_by_the_gate() {
    let e = file::load(Path::new("/dev/zero")).unwrap_err().to_string();
    assert!(e.contains("/dev/zero"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let deep = dir.path().join("deep.yaml");
    std::fs::write(&deep, "[".repeat(100_000)).unwrap();
    let e = file::load(&deep).unwrap_err().to_string();
    assert!(
        e.contains(&name(&deep)) && e.contains("nested deeper"),
        "{e}"
    );
}

/// The SVG: a bar of shares on each cell whose starts reached more than one class (a part
/// per class, parted by black rules; one rule in the legend's bar), counted against the
/// same map drawn without its basins, and the coexistence diagonal on each cell where up
/// and down disagree.
#[test]
fn the_svg_marks_mixed_basins_and_coexistence_cell_by_cell() {
    let (f, _, _) = whole();
    let mixed: Vec<_> = f.basins.iter().filter(|b| b.shares.len() > 1).collect();
    assert!(
        !mixed.is_empty(),
        "the reference map has no mixed basin to draw"
    );
    let dir = tempfile::tempdir().unwrap();
    let draw = |map: &MapFile, name: &str| {
        let path = dir.path().join(name);
        stickwhirl::plot::map_svg(map, &[], &path, &stickwhirl::plot::FigureStyle::default())
            .unwrap();
        std::fs::read_to_string(&path).unwrap()
    };
    let svg = draw(f, "map.svg");
    let mut without = f.clone();
    without.basins.clear();
    let plain = draw(&without, "plain.svg");
    let rules = |svg: &str| svg.matches("<polyline").count();
    let parts: usize = mixed.iter().map(|b| b.shares.len() - 1).sum();
    assert_eq!(rules(&svg), rules(&plain) + parts + 1);
    assert_eq!(svg.matches("<circle").count(), 0);
    // Each part is filled in its class's colour: one filled rectangle more per part of that
    // class, and one legend swatch more for a class that only the shares show.
    for class in MotionClass::ALL {
        let c = stickwhirl::plot::class_color(class);
        let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
        let filled = |svg: &str| svg.matches(&fill).count();
        let of_class = mixed
            .iter()
            .flat_map(|b| &b.shares)
            .filter(|s| s.class == class);
        let only_shares =
            !f.cells.iter().any(|k| k.class == class) && of_class.clone().next().is_some();
        assert_eq!(
            filled(&svg),
            filled(&plain) + of_class.count() + usize::from(only_shares),
            "{class:?}"
        );
    }
    let disagree = (0..7)
        .flat_map(|r| (0..3).map(move |c| (r, c)))
        .filter(|&(r, c)| {
            f.cell(r, c, Direction::Up).map(|k| k.class)
                != f.cell(r, c, Direction::Down).map(|k| k.class)
        })
        .count();
    assert!(disagree > 0, "the reference map has no coexistence to draw");
    // Each such cell: two triangles; the legend has none.
    assert_eq!(
        svg.matches("<polygon").count(),
        2 * disagree,
        "{disagree} cells disagree"
    );
}

#[path = "common/handmade_curve.rs"]
mod handmade_curve;

/// The session's curves in the map's parameter are drawn over the cells: one black line
/// (and its label) per curve in T0 at the map's other parameters, none for a curve in
/// another parameter, one followed at another D, or without curves.
#[test]
fn the_svg_draws_the_sessions_curves_in_the_maps_parameter() {
    let (f, _, _) = whole();
    let mut in_t0 = handmade_curve::hopf_c();
    in_t0.param = "T0".into();
    in_t0.bifurcation = "H1".into();
    for (i, q) in in_t0.points.iter_mut().enumerate() {
        (q.omega, q.p) = (0.6 + 0.2 * i as f64, 0.12 + 0.03 * i as f64);
    }
    let in_d = handmade_curve::boundary_f();
    // In T0, but followed at another D: not in the map's plane.
    let mut elsewhere = in_t0.clone();
    elsewhere.params = elsewhere.params.with("D", 0.2).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let svg_of = |curves: &[stickwhirl::session::StoredCurve]| {
        let path = dir.path().join("map.svg");
        stickwhirl::plot::map_svg(f, curves, &path, &stickwhirl::plot::FigureStyle::default())
            .unwrap();
        std::fs::read_to_string(&path).unwrap()
    };
    let plain = svg_of(&[]);
    let over = svg_of(&[in_t0.clone(), in_d.clone()]);
    let only_d = svg_of(&[in_d]);
    assert_eq!(only_d, plain, "a curve in D is not drawn over a map in T0");
    let other_d = svg_of(&[elsewhere]);
    assert_eq!(
        other_d, plain,
        "a curve in T0 at another D is not drawn either"
    );
    let lines = |s: &str| s.matches("<polyline").count();
    assert_eq!(
        lines(&over),
        lines(&plain) + 2,
        "the curve and its legend line"
    );
    assert!(over.contains("curves of bifurcations: H1 (Fig. 6)"));
    assert!(!plain.contains("curves of bifurcations"));
    assert!(
        over.contains(">\n H1\n<") || over.contains("> H1<"),
        "the curve's label"
    );
}

#[path = "common/own_session.rs"]
mod own_session;

/// From the command line: a curve stored with `curve --session S` in T0 is drawn over the
/// map of `map --session S` in T0, and not over the same map without it.
#[test]
fn map_with_a_session_draws_its_curve_stored_by_curve() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).display().to_string();
    std::fs::write(dir.path().join("s.yaml"), own_session::own_copy_text()).unwrap();
    let curve = "curve --figure 8 --bifurcation H1 --param T0 --from 0.1 --to 0.4";
    let s = p("s.yaml");
    let args: Vec<&str> = ["--session", &s]
        .into_iter()
        .chain(curve.split(' '))
        .collect();
    let (ok, out, err) = stickwhirl(&args);
    assert!(ok && out.contains("stored the curve"), "{out}{err}");
    let (ok, _, err) = stickwhirl(
        &[
            &["--session", &s][..],
            &with(&["--yaml", &p("a.yaml"), "--svg", &p("over.svg")]),
        ]
        .concat(),
    );
    assert!(ok, "{err}");
    let (ok, _, err) = stickwhirl(&with(&["--yaml", &p("b.yaml"), "--svg", &p("plain.svg")]));
    assert!(ok, "{err}");
    let read = |n: &str| std::fs::read_to_string(dir.path().join(n)).unwrap();
    assert_eq!(read("a.yaml"), read("b.yaml"), "the same map");
    let (over, plain) = (read("over.svg"), read("plain.svg"));
    assert!(over.contains("curves of bifurcations: H1 (Fig. 8)"));
    assert!(!plain.contains("curves of bifurcations"));
    let lines = |s: &str| s.matches("<polyline").count();
    assert_eq!(
        lines(&over),
        lines(&plain) + 2,
        "the curve and its legend line"
    );
}

/// Each part of a share bar is as wide as its class's fraction of the starts (to the pixel
/// its ends are rounded to), in the order of the shares, the parts joined end to end from
/// the bar's left to its right end.
#[test]
fn a_share_bar_parts_its_width_by_the_fractions() {
    let (f, _, _) = whole();
    for b in f.basins.iter().filter(|b| b.shares.len() > 1) {
        let (left, width) = (100.0, 80.0);
        let parts = stickwhirl::plot::share_parts(&b.shares, left, width);
        assert_eq!(parts.len(), b.shares.len());
        assert_eq!(parts[0].0, left as i32);
        assert_eq!(parts.last().unwrap().1, (left + width) as i32);
        for (k, (part, share)) in parts.iter().zip(&b.shares).enumerate() {
            assert_eq!(part.2, share.class);
            let w = f64::from(part.1 - part.0);
            assert!(
                (w - share.fraction * width).abs() <= 1.0,
                "{part:?} {share:?}"
            );
            if k > 0 {
                assert_eq!(part.0, parts[k - 1].1);
            }
        }
    }
}
