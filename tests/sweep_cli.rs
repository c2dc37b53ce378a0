//! `stickwhirl sweep` as a user runs it: bad numbers refused with the flag named; a short
//! sweep writes a YAML file with `steps:` (one per ω and direction) and `jumps:`, an SVG,
//! and a summary on stdout, with no progress bar when stderr is not a terminal.

use std::process::Command;
use stickwhirl::sweep::{Direction, Sweep};

fn stickwhirl(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("stickwhirl-sweep-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn bad_numbers_are_refused_with_the_flag_named() {
    for (args, message) in [
        (
            &["--step", "0"][..],
            "--step = 0 is out of range: it must be a finite number > 0",
        ),
        (&["--from", "nan"][..], "--from = NaN is out of range"),
        (&["--to", "-2"][..], "--to = -2 is out of range"),
        (&["--dwell", "inf"][..], "--dwell = inf is out of range"),
        (
            &["--imperfection", "0"][..],
            "--imperfection = 0 is out of range",
        ),
        (
            &["--transient", "-1"][..],
            "--transient = -1 is out of range",
        ),
        (&["--initial", "q=1"][..], "unknown component `q`"),
    ] {
        let mut full = vec!["sweep", "--quiet", "--no-match"];
        full.extend_from_slice(args);
        let (ok, _, err) = stickwhirl(&full);
        assert!(!ok, "{args:?} accepted");
        assert!(err.contains(message), "{args:?}: {err}");
    }
    let (ok, _, err) = stickwhirl(&["sweep", "--direction", "sideways"]);
    assert!(!ok && err.contains("invalid value 'sideways'"), "{err}");
}

#[test]
fn a_short_sweep_writes_steps_jumps_and_a_figure() {
    let yaml = tmp("sweep.yaml");
    let svg = tmp("sweep.svg");
    let (ok, out, err) = stickwhirl(&[
        "sweep",
        "--from",
        "1.0",
        "--to",
        "1.2",
        "--step",
        "0.1",
        "--dwell",
        "20",
        "--transient",
        "10",
        "--no-match",
        "--yaml",
        yaml.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    // Not a terminal: no progress bar on stderr.
    assert!(err.is_empty(), "{err}");
    assert!(out.contains("swept omega over [1, 1.2]"), "{out}");
    assert!(
        out.lines()
            .any(|l| l.starts_with("up") && l.split_whitespace().nth(1) == Some("1.100")),
        "{out}"
    );
    let s: Sweep = yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let ups: Vec<f64> = s.direction(Direction::Up).map(|p| p.omega).collect();
    let downs: Vec<f64> = s.direction(Direction::Down).map(|p| p.omega).collect();
    assert_eq!(ups.len(), 3);
    assert_eq!(downs.len(), 3);
    assert!(ups.windows(2).all(|w| w[1] > w[0]));
    assert!(downs.windows(2).all(|w| w[1] < w[0]));
    // Every line of the summary's table is a step of the file.
    assert_eq!(
        out.lines()
            .filter(|l| l.starts_with("up ") || l.starts_with("down "))
            .count(),
        s.steps.len()
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("sweep up"),
        "{}",
        &text[..100]
    );
}
