//! The `stickwhirl` binary: bad input gets a clear error and a non-zero exit; a good run
//! writes the CSV (header by component name), the YAML event log and the SVG.

use std::process::Command;

#[path = "common/binary.rs"]
mod binary;
use binary::{stickwhirl, tmp};

#[test]
fn bad_numbers_are_refused_with_the_flag_named() {
    let csv = tmp("x.csv");
    let csv = csv.to_str().unwrap();
    let (ok, _, err) = stickwhirl(&["simulate", "--omega", "nan", "--csv", csv]);
    assert!(!ok);
    assert!(err.contains("--omega = NaN is out of range"), "{err}");
    let (ok, _, err) = stickwhirl(&["simulate", "--t-end", "-1", "--csv", csv]);
    assert!(
        !ok && err.contains("--t-end = -1 is out of range: it must be a finite number > 0"),
        "{err}"
    );
    let (ok, _, err) = stickwhirl(&["simulate", "--mode", "switch", "--eta", "0", "--csv", csv]);
    assert!(!ok && err.contains("--eta = 0"), "{err}");
    let (ok, _, err) = stickwhirl(&["simulate", "--model", "sideways", "--csv", csv]);
    assert!(!ok && err.contains("invalid value 'sideways'"), "{err}");
}

#[test]
fn bad_initial_states_name_the_components() {
    let csv = tmp("y.csv");
    let csv = csv.to_str().unwrap();
    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--model",
        "stick-slip",
        "--initial",
        "psi=1",
        "--csv",
        csv,
    ]);
    assert!(
        !ok && err.contains("unknown component `psi`; this form's components are phi, phidot"),
        "{err}"
    );
    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--model",
        "whirl",
        "--initial",
        "1,2",
        "--csv",
        csv,
    ]);
    assert!(
        !ok && err.contains("expected 3 values (r, rdot, Omega)"),
        "{err}"
    );
    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--model",
        "stick-slip",
        "--initial",
        "phi=abc",
        "--csv",
        csv,
    ]);
    assert!(!ok && err.contains("`abc` is not a number"), "{err}");
}

#[test]
fn polar_coordinates_at_r_zero_fail_with_a_hint() {
    let csv = tmp("z.csv");
    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--model",
        "full",
        "--coords",
        "polar",
        "--initial",
        "r=0",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("polar coordinates are singular")
            && err.contains("--coords stationary"),
        "{err}"
    );
}

#[test]
fn a_bad_session_file_is_reported_with_its_line() {
    let path = tmp("bad-session.yaml");
    std::fs::write(&path, "schema_version: 1\nname: x\nparams:\n  m: 1\n").unwrap();
    let csv = tmp("s.csv");
    let (ok, _, err) = stickwhirl(&[
        "--session",
        path.to_str().unwrap(),
        "simulate",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("bad-session.yaml") && err.contains("missing field"),
        "{err}"
    );
}

#[test]
fn simulate_writes_csv_events_and_svg() {
    let (csv, events, svg) = (tmp("run.csv"), tmp("run.yaml"), tmp("run.svg"));
    let (ok, out, err) = stickwhirl(&[
        "simulate",
        "--model",
        "whirl",
        "--omega",
        "1.5",
        "--initial",
        "r=0.8,rdot=1,Omega=0.5",
        "--t-end",
        "3",
        "--csv",
        csv.to_str().unwrap(),
        "--events",
        events.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("contact_start") && out.contains("wrote"),
        "{out}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().next().unwrap(), "t,r,rdot,Omega,w,v_rel");
    let yaml: yaml_serde::Value =
        yaml_serde::from_str(&std::fs::read_to_string(&events).unwrap()).unwrap();
    let evs = yaml["events"].as_sequence().unwrap();
    assert_eq!(evs[0]["kind"].as_str(), Some("contact_start"));
    assert_eq!(evs[0]["boundary"].as_str(), Some("r = R_c"));
    assert!((evs[0]["state"]["r"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));

    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--model",
        "full",
        "--t-end",
        "5",
        "--csv",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "t,x,y,xdot,ydot,phi,phidot,w,v_rel"
    );
}

#[test]
fn help_documents_the_verb() {
    let (ok, out, _) = stickwhirl(&["simulate", "--help"]);
    assert!(
        ok && out.contains("--mode <MODE>")
            && out.contains("--initial <STATE>")
            && out.contains("--events")
    );
}

#[test]
fn no_command_outside_a_terminal_prints_a_summary_and_exits() {
    // `output()` gives the binary pipes, not a terminal: the notebook must not open (and
    // wait for keys), but say what the session is and how to open it.
    let (ok, out, err) = stickwhirl(&[]);
    assert!(ok, "{err}");
    assert!(
        out.contains("session `leine2002`")
            && out.contains("stored figures: none")
            && out.contains("Not a terminal"),
        "{out}"
    );
    let (ok, _, err) = stickwhirl(&["--session", "no/such/file.yaml"]);
    assert!(!ok && err.contains("no/such/file.yaml"), "{err}");
}

#[test]
fn diagram_writes_yaml_with_branches_and_bifurcations() {
    let (yaml, svg) = (tmp("f6.yaml"), tmp("f6.svg"));
    let (ok, out, err) = stickwhirl(&[
        "diagram",
        "--figure",
        "6",
        "--yaml",
        yaml.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("discontinuous_fold") && out.contains("e4"),
        "{out}"
    );
    let doc: yaml_serde::Value =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let branches = doc["branches"].as_sequence().unwrap();
    let e2 = branches
        .iter()
        .find(|b| b["label"].as_str() == Some("e2"))
        .unwrap();
    assert_eq!(e2["kind"].as_str(), Some("equilibrium"));
    let p = &e2["points"][0];
    for key in ["omega", "r", "w_min", "stable", "eigenvalues"] {
        assert!(!p[key].is_null(), "point lacks {key}");
    }
    let f = doc["bifurcations"]
        .as_sequence()
        .unwrap()
        .iter()
        .find(|b| b["label"].as_str() == Some("f"))
        .unwrap();
    assert_eq!(f["discontinuous"].as_bool(), Some(true));
    assert!(
        f["before"].is_sequence()
            && f["after"].is_sequence()
            && f["jump_path"]["samples"].is_sequence()
    );
    let (ok, _, err) = stickwhirl(&["diagram", "--figure", "5"]);
    assert!(!ok && err.contains("figures 6 to 12"), "{err}");
}

#[test]
fn analytics_and_check_commands() {
    let yaml = tmp("an.yaml");
    let (ok, out, err) = stickwhirl(&["analytics", "--yaml", yaml.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("omega_c") && out.contains("r_p"), "{out}");
    let doc: yaml_serde::Value =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    for key in [
        "omega_c",
        "omega_ca",
        "omega_cb",
        "omega_b",
        "omega_d",
        "omega_d_approx",
        "omega_f",
        "drs_domega_f",
    ] {
        assert!(doc[key]["value"].as_f64().is_some(), "no {key}");
    }
    assert!(doc["r_p"].as_sequence().unwrap().len() > 5);
    let (ok, _, err) = stickwhirl(&["analytics", "--omega-step", "0"]);
    assert!(!ok && err.contains("--omega-step"), "{err}");
    let (ok, out, err) = stickwhirl(&["check"]);
    assert!(ok, "{err}");
    assert!(out.contains("omega_d") && !out.contains("FAIL"), "{out}");
}

// `stickwhirl sweep`: bad numbers refused with the flag named; a short sweep writes a YAML
// file with `steps:` (one per ω and direction) and `jumps:`, an SVG and a summary on
// stdout, with no progress bar when stderr is not a terminal.

#[test]
fn sweep_refuses_bad_numbers_with_the_flag_named() {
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
    let s: stickwhirl::sweep::Sweep =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let ups: Vec<f64> = s
        .direction(stickwhirl::sweep::Direction::Up)
        .map(|p| p.omega)
        .collect();
    let downs: Vec<f64> = s
        .direction(stickwhirl::sweep::Direction::Down)
        .map(|p| p.omega)
        .collect();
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

/// The columns of an aligned table: where each header word starts.
fn column_starts(header: &str) -> Vec<usize> {
    let cs: Vec<char> = header.chars().collect();
    (0..cs.len())
        .filter(|&i| cs[i] != ' ' && (i == 0 || cs[i - 1] == ' ' && i >= 2 && cs[i - 2] == ' '))
        .collect()
}

#[test]
fn branch_tables_keep_their_columns_and_print_as_markdown_or_csv() {
    // Fig. 8's modes are long (`wall slip+ | bit slip+ …`): every row's cells must still
    // end under their header's column, whatever the longest mode.
    let (ok, out, err) = stickwhirl(&["diagram", "--figure", "8"]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    let header = lines[1];
    assert!(header.starts_with("branch"), "{out}");
    let starts = column_starts(header);
    assert_eq!(starts.len(), 8, "{header}");
    let rows: Vec<&str> = lines[2..]
        .iter()
        .take_while(|l| !l.starts_with("bifurcations:"))
        .copied()
        .collect();
    assert!(rows.len() >= 4, "{out}");
    let width = |s: &str| s.chars().count();
    for r in &rows {
        // Right-aligned stability column: every row ends where the header ends.
        assert_eq!(width(r), width(header), "`{r}` against `{header}`");
        // The mode column starts at the same place in every row.
        let second = r.chars().skip(starts[1]).collect::<String>();
        assert!(
            !second.starts_with(' ') && r.chars().nth(starts[1] - 1) == Some(' '),
            "`{r}`: mode not at column {}",
            starts[1]
        );
    }
    let (ok, md, err) = stickwhirl(&["diagram", "--figure", "6", "--table", "md"]);
    assert!(ok, "{err}");
    assert!(md.contains("| branch | mode | points |"), "{md}");
    assert!(md.contains("|---|---|---:|"), "{md}");
    assert!(
        md.contains("| f | discontinuous_fold | 2.6532998323 |"),
        "{md}"
    );
    let (ok, csv, err) = stickwhirl(&["diagram", "--figure", "6", "--table", "csv"]);
    assert!(ok, "{err}");
    let tables: Vec<&str> = csv.split("\n\n").collect();
    assert_eq!(tables.len(), 2, "{csv}");
    assert!(tables[0].starts_with("branch,mode,points,"), "{csv}");
    assert!(
        tables[1].starts_with("label,type,omega [rad/s],on,"),
        "{csv}"
    );
    // Every record has as many fields as its header.
    for t in tables {
        let n = t.lines().next().unwrap().split(',').count();
        assert!(t.lines().all(|l| l.split(',').count() == n), "{t}");
    }
}

#[test]
fn svg_size_and_font_flags_set_the_figure_and_are_checked() {
    let svg = tmp("f6-column.svg");
    let (ok, _, err) = stickwhirl(&[
        "diagram",
        "--figure",
        "6",
        "--svg",
        svg.to_str().unwrap(),
        "--width-mm",
        "85",
        "--height-mm",
        "60",
        "--font-pt",
        "7",
    ]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    // 85 mm at 96 px per inch is 321 px.
    assert!(
        text.starts_with("<svg width=\"85mm\" height=\"60mm\" viewBox=\"0 0 321 227\""),
        "{}",
        &text[..120]
    );
    // 7 pt is 9.33 px.
    assert!(text.contains("font-size=\"9.33"), "no 7 pt text");
    let (ok, _, err) = stickwhirl(&["diagram", "--figure", "6", "--width-mm", "10"]);
    assert!(!ok && err.contains("--width-mm"), "{err}");
    let (ok, _, err) = stickwhirl(&["diagram", "--figure", "6", "--font-pt", "NaN"]);
    assert!(!ok && err.contains("--font-pt"), "{err}");
}

#[test]
fn outputs_and_caps_are_checked_before_the_work() {
    let csv = tmp("caps.csv");
    let csv = csv.to_str().unwrap();
    let refused = |args: &[&str], want: &str| {
        let start = std::time::Instant::now();
        let (ok, _, err) = stickwhirl(args);
        assert!(!ok && err.contains(want), "{args:?}: {err}");
        // Up front: no computation ran (a hang guard; these take milliseconds).
        assert!(
            start.elapsed() < std::time::Duration::from_secs(5),
            "{args:?}"
        );
    };
    refused(
        &["simulate", "--t-end", "10", "--dt", "1e-12", "--csv", csv],
        "would write about 1.000e13 CSV rows",
    );
    refused(
        &["simulate", "--csv", "/proc/x.csv"],
        "--csv /proc/x.csv: cannot be created",
    );
    let dir = std::env::temp_dir();
    refused(
        &["simulate", "--csv", dir.to_str().unwrap()],
        "is a folder; give a file name",
    );
    refused(
        &["simulate", "--csv", csv, "--svg", "/no/such/dir/x.svg"],
        "--svg /no/such/dir/x.svg: the folder /no/such/dir does not exist",
    );
    refused(
        &["diagram", "--figure", "6", "--yaml", "/proc/x.yaml"],
        "--yaml /proc/x.yaml: cannot be created",
    );
    refused(
        &["simulate", "--initial", "x=0.1,x=0.2", "--csv", csv],
        "--initial: `x` is given twice",
    );
    refused(
        &["sweep", "--from", "3", "--to", "0.3"],
        "--from 3 is not below --to 0.3",
    );
    refused(
        &["diagram", "--figure", "6", "--omega-max", "1e308"],
        "--omega-max = 1e308 is out of range",
    );
    refused(
        &["sweep", "--step", "1e-3"],
        "the sweep would simulate about 1.350e6 s",
    );
    // A run with no --dt stops at the cap of kept rows or steps instead of growing.
    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--model",
        "stick-slip",
        "--t-end",
        "1e12",
        "--quiet",
        "--csv",
        csv,
    ]);
    assert!(
        !ok && err.contains("passed the cap of 1000000 rows"),
        "{err}"
    );
    assert!(!std::path::Path::new(csv).exists(), "nothing written");
}

#[test]
fn a_failed_write_on_stdout_is_an_error_exit() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipped: no /dev/full");
        return;
    };
    let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
        .args(["diagram", "--figure", "6"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "exit 0 with the output lost");
    assert!(err.contains("could not be written to stdout"), "{err}");
    assert_eq!(err.matches("os error").count(), 1, "{err}");
}

/// The shipped session with `from` replaced by `to`, written to a temporary file.
fn shipped_with(name: &str, from: &str, to: &str) -> std::path::PathBuf {
    let path = tmp(name);
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml"),
    )
    .unwrap()
    .replace(from, to);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_sessions_omega_max_bounds_the_diagram() {
    let path = shipped_with("omega-max-3.yaml", "omega_max: 6.0", "omega_max: 3");
    let yaml = tmp("fig6-3.yaml");
    let (ok, _, err) = stickwhirl(&[
        "--session",
        path.to_str().unwrap(),
        "diagram",
        "--figure",
        "6",
        "--yaml",
        yaml.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let fig: stickwhirl::diagram::Figure =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let top = fig
        .branches
        .iter()
        .flat_map(|b| &b.points)
        .map(|p| p.omega)
        .fold(0.0, f64::max);
    // The continuation stops at the first step past omega_max (ds = 0.05 or less).
    assert!(top > 2.9 && top < 3.1, "branches reach omega = {top}");
}

#[test]
fn control_characters_from_a_session_never_reach_the_output() {
    let path = shipped_with(
        "hostile-name.yaml",
        "name: leine2002",
        "name: \"\\e]0;pwned\\a\\e[2J\\x9b31m\"",
    );
    let p = path.to_str().unwrap();
    for args in [vec!["--session", p], vec!["--session", p, "analytics"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{args:?}");
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(stdout.contains("\\u{1b}]0;pwned"), "{args:?}: {stdout}");
        let bad = stdout
            .chars()
            .find(|&c| c.is_control() && c != '\n' && c != '\t');
        assert_eq!(bad, None, "{args:?}: {stdout:?}");
    }
}

#[test]
fn continue_refuses_a_missing_start_and_an_unsettled_motion_with_the_reason() {
    let (ok, _, err) = stickwhirl(&["continue", "--omega", "2.4"]);
    assert!(!ok && err.contains("--initial"), "{err}");
    let (ok, _, err) = stickwhirl(&["continue", "--omega", "nan", "--initial", "x=0.5"]);
    assert!(!ok && err.contains("--omega"), "{err}");
    // From the last stable orbit of P3 with no time to settle: refused, with what to do.
    let p3 = "0.5417200466100253,0,-0.4135098621123492,0.36601913316615664,-2.525612029238124,0.03";
    let (ok, _, err) = stickwhirl(&[
        "continue",
        "--omega",
        "2.4",
        "--initial",
        p3,
        "--t-settle",
        "0",
    ]);
    assert!(
        !ok && err.contains("not settled") && err.contains("--t-settle"),
        "{err}"
    );
}

/// `continue` from a simulation: the oscillatory whirl at ω = 2.4 (issue 10), written in
/// the diagram's schema with a stable piece through ω = 2.4 and the fold at its top.
#[test]
fn continue_writes_the_branch_through_a_simulated_attractor() {
    let yaml = tmp("continue.yaml");
    let p3 = "0.5417200466100253,0,-0.4135098621123492,0.36601913316615664,-2.525612029238124,0.03";
    let (ok, out, err) = stickwhirl(&[
        "continue",
        "--omega",
        "2.4",
        "--initial",
        p3,
        "--t-settle",
        "800",
        "--yaml",
        yaml.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(err.contains("1 return(s) per period"), "{err}");
    assert!(
        out.contains("bifurcations:") && out.contains("fold"),
        "{out}"
    );
    let fig: stickwhirl::diagram::Figure =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let stable_at_seed = fig.branches.iter().any(|b| {
        b.points.iter().skip(1).all(|p| p.stable)
            && b.points
                .first()
                .unwrap()
                .omega
                .min(b.points.last().unwrap().omega)
                < 2.4
            && b.points
                .first()
                .unwrap()
                .omega
                .max(b.points.last().unwrap().omega)
                > 2.4
    });
    assert!(stable_at_seed, "a stable piece spans ω = 2.4");
    assert!(fig.bifurcations.iter().any(|b| {
        b.kind == stickwhirl::diagram::BifurcationType::Fold && (b.omega - 2.4357).abs() < 1e-3
    }));
}

/// `--sensitivity omega,mu_b`: the events YAML holds the final ∂z/∂p keyed like
/// `final_state`, the CSV's last row the same numbers, and the ω entry agrees with central
/// differences of two more runs at ω ± 1e-5 (rtol 1e-12: noise/step ≈ 1e-7, truncation
/// ≈ 1e-10, hence 1e-6 as in tests/sensitivity.rs). A bad name is refused, named.
#[test]
fn simulate_writes_final_sensitivities_into_the_events_and_the_csv() {
    let run = |omega: f64, name: &str, extra: &[&str]| {
        let (csv, events) = (tmp(&format!("{name}.csv")), tmp(&format!("{name}.yaml")));
        let omega = omega.to_string();
        let mut args = vec![
            "simulate",
            "--model",
            "whirl",
            "--omega",
            &omega,
            "--t-end",
            "1.5",
            "--rtol",
            "1e-12",
            "--atol",
            "1e-14",
            "--initial",
            "r=0.8,rdot=1,Omega=0.5",
            "--quiet",
        ];
        let (c, e) = (csv.to_str().unwrap(), events.to_str().unwrap());
        args.extend(["--csv", c, "--events", e]);
        args.extend(extra);
        let (ok, _, err) = stickwhirl(&args);
        assert!(ok, "{err}");
        let yaml: yaml_serde::Value =
            yaml_serde::from_str(&std::fs::read_to_string(&events).unwrap()).unwrap();
        (yaml, std::fs::read_to_string(&csv).unwrap())
    };
    let extra = ["--sensitivity", "omega,mu_b", "--csv-sensitivity"];
    let (yaml, csv) = run(1.5, "sens", &extra);
    let keys = |v: &yaml_serde::Value| {
        v.as_mapping()
            .unwrap()
            .iter()
            .map(|(k, x)| (k.as_str().unwrap().to_string(), x.as_f64().unwrap()))
            .collect::<Vec<_>>()
    };
    let state = keys(&yaml["final_state"]);
    let (d_omega, d_mu) = (
        keys(&yaml["sensitivity"]["omega"]),
        keys(&yaml["sensitivity"]["mu_b"]),
    );
    let names = |v: &[(String, f64)]| v.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>();
    assert_eq!(names(&d_omega), names(&state));
    assert_eq!(names(&d_mu), names(&state));
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with(",dr/domega,drdot/domega,dOmega/domega,dr/dmu_b,drdot/dmu_b,dOmega/dmu_b"),
        "{header}"
    );
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let from_yaml: Vec<f64> = d_omega.iter().chain(&d_mu).map(|(_, v)| *v).collect();
    assert_eq!(last[last.len() - 6..], from_yaml[..]);

    let h = 1e-5;
    let (plus, _) = run(1.5 + h, "plus", &[]);
    let (minus, _) = run(1.5 - h, "minus", &[]);
    let (p, m) = (keys(&plus["final_state"]), keys(&minus["final_state"]));
    for (i, (name, exact)) in d_omega.iter().enumerate() {
        let fd = (p[i].1 - m[i].1) / (2.0 * h);
        assert!(
            (exact - fd).abs() < 1e-6 * exact.abs().max(1.0),
            "d{name}/domega {exact} vs {fd}"
        );
    }

    let (ok, _, err) = stickwhirl(&[
        "simulate",
        "--sensitivity",
        "omega,nope",
        "--csv",
        tmp("bad.csv").to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("--sensitivity: unknown parameter `nope`"),
        "{err}"
    );
}
