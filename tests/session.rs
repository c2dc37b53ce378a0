//! Session files: a round-trip property, migration of version 1, and hostile input —
//! malformed, truncated, wrong-version, deeply nested, huge or NaN numbers, unknown keys —
//! each refused with a clear error and the file left as it was.

use proptest::prelude::*;
use std::path::Path;
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::compute_figure;
use stickwhirl::model::Params;
use stickwhirl::session::{
    self, Bookmark, Note, PointRef, Projection, Session, Settings, ViewState,
};

fn shipped(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("sessions")
            .join(name),
    )
    .unwrap()
}

fn point() -> impl Strategy<Value = PointRef> {
    (6u32..=12, "[a-zA-Z0-9]{1,4}", 0usize..500, 0.0f64..6.0).prop_map(
        |(figure, branch, index, omega)| PointRef {
            figure,
            branch,
            index,
            omega,
        },
    )
}

fn note() -> impl Strategy<Value = Note> {
    ("[ -~]{0,40}", proptest::option::of(point())).prop_map(|(text, point)| Note {
        time: "2026-12-12T21:05:29Z".into(),
        text,
        point,
    })
}

prop_compose! {
    fn arb_session()(
        name in "[ -~]{1,20}",
        description in "[ -~\n]{0,60}",
        c in 0.0f64..10.0,
        mu_b in 0.0f64..1.0,
        omega in 0.0f64..10.0,
        omega_max in 0.1f64..20.0,
        notes in proptest::collection::vec(note(), 0..4),
        marks in proptest::collection::vec(point(), 0..3),
        figure in 6u32..=12,
        proj in 0usize..5,
        zoom in proptest::option::of((0.0f64..1.0, 1.0f64..2.0, -1.0f64..0.0, 0.0f64..1.0)),
        cursor in proptest::option::of(point()),
    ) -> Session {
        let mut s = Session::leine2002();
        s.name = name;
        s.description = description;
        s.params = Params::leine2002().with("c", c).unwrap().with("mu_b", mu_b).unwrap();
        s.omega = omega;
        s.continuation = Settings { omega_max };
        s.notes = notes;
        s.bookmarks = marks.into_iter().map(|point| Bookmark { time: "2026-12-12T21:05:29Z".into(), point }).collect();
        s.view = ViewState {
            figure,
            projection: Projection::ALL[proj],
            zoom: zoom.map(|(a, b, c, d)| [a, b, c, d + 1e-3]),
            cursor,
        };
        s
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn a_session_survives_a_yaml_round_trip(s in arb_session()) {
        let text = s.to_yaml().unwrap();
        let back = session::parse(&text, Path::new("x.yaml")).unwrap();
        prop_assert_eq!(&back, &s);
        prop_assert_eq!(back.to_yaml().unwrap(), text);
    }
}

#[path = "common/handmade_sweep.rs"]
mod handmade_sweep;

#[test]
fn a_session_with_a_sweep_round_trips_and_one_without_loads_unchanged() {
    let mut s = Session::leine2002();
    s.sweep = Some(handmade_sweep::sweep());
    s.view.figure = 5;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    session::save(&s, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("sweep:") && text.contains("backward_rolling_whirl"));
    assert!(
        text.contains("schema_version: 3"),
        "the version this build writes"
    );
    let back = session::load(&path).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.to_yaml().unwrap(), text);
    // Without a sweep nothing is written, and a file of before the field reads the same.
    let plain = Session::leine2002().to_yaml().unwrap();
    assert!(!plain.contains("sweep"));
    let old = session::parse(&plain, Path::new("old.yaml")).unwrap();
    assert_eq!(old.sweep, None);
    // A stored sweep is validated like the rest.
    let bad = text.replacen("step: 0.5", "step: -0.5", 1);
    let e = session::parse(&bad, Path::new("bad.yaml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("sweep.settings") && e.contains("step"), "{e}");
}

/// Conflicting values of a stored sweep are refused with their line, never reinterpreted:
/// a range high to low is not swapped, a range past 100 rad/s is not capped.
#[test]
fn a_stored_sweep_with_conflicting_values_is_refused_at_its_line() {
    let mut s = Session::leine2002();
    s.sweep = Some(handmade_sweep::sweep());
    let text = s.to_yaml().unwrap();
    let cases = [
        ("from: 0.5", "from: 3.5", "from = 3.5 is not below to = 3"),
        ("from: 0.5", "from: 3.0", "from = 3 is not below to = 3"),
        ("to: 3.0", "to: 1000.0", "to = 1000 must be at most 100"),
    ];
    for (what, by, want) in cases {
        assert!(text.contains(what), "{what}");
        let bad = text.replacen(what, by, 1);
        let line = bad.lines().position(|l| l.trim_start() == by).unwrap() + 1;
        let e = session::parse(&bad, Path::new("s.yaml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(want) && e.contains(&format!("line {line}")),
            "{by}: {e} (wanted line {line})"
        );
    }
    // A step whose end state is not finite (the start of `continue --from-sweep`).
    let mut nan = s.clone();
    nan.sweep.as_mut().unwrap().steps[2].end_state[0] = f64::NAN;
    let e = session::parse(&nan.to_yaml().unwrap(), Path::new("s.yaml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("not finite"), "{e}");
}

#[test]
fn a_session_with_a_stored_figure_round_trips_through_a_file() {
    let mut s = Session::leine2002();
    s.figures.insert(
        6,
        compute_figure(6, &s.params, 6.0, &Watch::default()).unwrap(),
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    session::save(&s, &path).unwrap();
    let back = session::load(&path).unwrap();
    assert_eq!(back, s);
    assert!(back.figure(6).is_some() && back.figure(10).is_none());
}

#[test]
fn the_shipped_sessions_load_and_hold_no_figures() {
    for name in ["leine2002.yaml", "stable-e3.yaml"] {
        let s = session::parse(&shipped(name), Path::new(name)).unwrap();
        assert!(s.figures.is_empty() && s.notes.is_empty(), "{name}");
        assert!(s.shipped, "{name} carries the shipped marker");
        assert_eq!(s.continuation.omega_max, 6.0);
    }
}

#[test]
fn a_version_1_file_is_migrated() {
    let v1 = shipped("leine2002.yaml")
        .replace("schema_version: 3", "schema_version: 1")
        .replace("continuation:\n", "")
        .lines()
        .filter(|l| !l.trim_start().starts_with("omega_max") && !l.starts_with("shipped:"))
        .collect::<Vec<_>>()
        .join("\n");
    let s = session::parse(&v1, Path::new("old.yaml")).unwrap();
    assert_eq!(s.schema_version, 3);
    assert_eq!(s, Session::leine2002());
}

fn refused(text: &str) -> String {
    // Through a file, so that "no lost file" is checked too.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("hostile.yaml");
    std::fs::write(&path, text).unwrap();
    let e = session::load(&path).expect_err("refused").to_string();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        text,
        "file unchanged"
    );
    assert!(e.contains("hostile.yaml"), "the error names the file: {e}");
    e
}

#[test]
fn hostile_yaml_is_refused_with_a_clear_error() {
    let good = shipped("leine2002.yaml");
    // Malformed and truncated.
    let e = refused("schema_version: 2\nname: [x\n");
    assert!(e.contains("line"), "{e}");
    let e = refused(&good[..good.len() / 2]);
    assert!(e.contains("missing field") || e.contains("line"), "{e}");
    assert!(refused("").contains("empty"));
    // Wrong versions.
    let e = refused(&good.replace("schema_version: 3", "schema_version: 4"));
    assert!(e.contains("schema_version 4 is not supported"), "{e}");
    let e = refused(&good.replace("schema_version: 3", "schema_version: 99999999999999999999"));
    assert!(e.contains("schema_version"), "{e}");
    let e = refused(&good.replace("schema_version: 3", "schema_version: two"));
    assert!(e.contains("schema_version") && e.contains("line"), "{e}");
    let e = refused(&good.replace("schema_version: 3\n", ""));
    assert!(e.contains("missing field `schema_version`"), "{e}");
    // Deep nesting: a stack-safe refusal, not a crash.
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    let e = refused(&format!("schema_version: 2\nname: {deep}\n"));
    assert!(
        e.contains("line 2") && e.contains("nested deeper than 64"),
        "{e}"
    );
    let e = refused(&format!("{deep}\n"));
    assert!(e.contains("line 1") && e.contains("nested deeper"), "{e}");
    let e = refused(&format!("{good}notes:\n{}- x\n", " ".repeat(1000)));
    assert!(e.contains("indented 1000 columns"), "{e}");
    // Huge numbers and NaN.
    let e = refused(&good.replace("  k_b: 50.0", "  k_b: 1e999"));
    assert!(e.contains("k_b") && e.contains("line 14"), "{e}");
    let e = refused(&good.replace("  k_b: 50.0", "  k_b: 1.0e308000"));
    assert!(e.contains("k_b") && e.contains("line 14"), "{e}");
    let e = refused(&good.replace("  mu_b: 0.5", "  mu_b: .nan"));
    assert!(e.contains("`mu_b`"), "{e}");
    let e = refused(&good.replace("omega_max: 6.0", "omega_max: .inf"));
    assert!(e.contains("continuation.omega_max = inf"), "{e}");
    let e = refused(&good.replace("omega: 1.0 ", "omega: -1 "));
    assert!(e.contains("omega = -1"), "{e}");
    // Unknown keys, at the top and inside.
    let e = refused(&format!("{good}colour: red\n"));
    assert!(e.contains("unknown field `colour`"), "{e}");
    let e = refused(&good.replace("omega_max: 6.0", "omega_max: 6.0\n  tolerance: 1"));
    assert!(e.contains("unknown field `tolerance`"), "{e}");
    // Bad notebook entries.
    let e = refused(&format!("{good}view:\n  figure: 13\n"));
    assert!(
        e.contains("view.figure")
            && e.contains("figure = 13")
            && e.contains(&format!("line {}", good.lines().count() + 2)),
        "{e}"
    );
    let e = refused(&format!("{good}figures:\n  5: null\n"));
    assert!(e.contains("figures"), "{e}");
    // Not text.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("binary.yaml");
    std::fs::write(&path, [0xff, 0xfe, 0x00, 0x41]).unwrap();
    assert!(
        session::load(&path)
            .unwrap_err()
            .to_string()
            .contains("not UTF-8")
    );
}

#[test]
fn a_save_is_atomic_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    session::save(&Session::leine2002(), &path).unwrap();
    session::save(&Session::leine2002(), &path).unwrap();
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("s.yaml")]);
}

/// Through a file, and in well under a second: the bound is a hang guard (the refusals
/// measured take milliseconds; before the gate these cases took 85 s or hung).
fn refused_quickly(path: &Path) -> String {
    let start = std::time::Instant::now();
    let e = session::load(path).expect_err("refused").to_string();
    assert!(
        start.elapsed() < std::time::Duration::from_secs(1),
        "{} took {:?}",
        path.display(),
        start.elapsed()
    );
    e
}

#[test]
fn the_nesting_guard_follows_yaml_quoting() {
    let good = shipped("leine2002.yaml");
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    let dir = tempfile::tempdir().unwrap();
    // An apostrophe in a plain key is not a quote: the brackets after it are counted.
    for (name, text) in [
        ("apostrophe.yaml", format!("it's: {deep}\n{good}")),
        ("quote-in-flow.yaml", format!("x: [a 'b {deep}\n{good}")),
        ("keys.yaml", format!("{}x\n", "? ".repeat(100_000))),
        ("dashes.yaml", format!("{}x\n", "- ".repeat(100_000))),
        ("braces.yaml", format!("a: {}\n", "{b: ".repeat(100_000))),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, &text).unwrap();
        let e = refused_quickly(&path);
        assert!(e.contains("nested deeper than 64"), "{name}: {e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), text, "{name}");
    }
    // Brackets inside real quoted strings and comments are text, not nesting.
    let quoted = format!(
        "{}description: '{}'\n# {}\nnotes:\n- time: x\n  text: \"{}\"\n",
        good.replace("description: ", "# description: "),
        "[".repeat(1000),
        "{".repeat(1000),
        "[".repeat(1000)
    );
    assert!(session::parse(&quoted, Path::new("q.yaml")).is_ok());
}

#[test]
fn devices_fifos_and_folders_are_refused_at_once() {
    for dev in ["/dev/zero", "/dev/urandom", "/dev/null"] {
        let e = refused_quickly(Path::new(dev));
        assert!(e.contains("is a device, not a regular file"), "{e}");
    }
    let dir = tempfile::tempdir().unwrap();
    let e = refused_quickly(dir.path());
    assert!(e.contains("is a folder"), "{e}");
    let fifo = dir.path().join("fifo.yaml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped the FIFO case: mkfifo is not available");
        return;
    }
    let e = refused_quickly(&fifo);
    assert!(e.contains("FIFO"), "{e}");
}

#[test]
fn a_file_over_the_cap_is_refused_whatever_it_holds() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.yaml");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(session::MAX_FILE_BYTES + 1).unwrap();
    let e = session::load(&path).unwrap_err().to_string();
    let want = format!("larger than {} bytes", session::MAX_FILE_BYTES);
    assert!(e.contains(&want), "{e}");
}

/// `bad` is refused with `want` in the message, at the line that holds `needle`.
fn refused_at(bad: &str, needle: &str, want: &str) {
    let e = refused(bad);
    let line = bad.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let at = format!("line {line}");
    assert!(
        e.contains(want) && e.contains(&at),
        "{needle}: {e} (wanted {at})"
    );
}

#[test]
fn every_field_is_checked_where_it_stands() {
    let good = shipped("leine2002.yaml");
    let cases = [
        // (replace, by, expected in the message)
        (
            "  m: 1.0 ",
            "  m: 1e-320 ",
            "`m` = 1e-320 is outside its physical range",
        ),
        (
            "  k: 1.0 ",
            "  k: 1e308 ",
            "`k` = 1e308 is outside its physical range",
        ),
        ("  mu_b: 0.5", "  mu_b: 11", "`mu_b` = 11 is outside"),
        ("  k_b: 50.0", "  k_b: -50.0", "`k_b` = -50 must be > 0"),
        (
            "omega: 1.0 ",
            "omega: 1e308 ",
            "omega = 1e308 must be a finite number in [0, 100]",
        ),
        (
            "omega_max: 6.0",
            "omega_max: 0",
            "continuation.omega_max = 0 must be",
        ),
    ];
    for (from, to, want) in cases {
        refused_at(&good.replacen(from, to, 1), to.trim(), want);
    }
    // The clearance rule is between two values: the line of R_b.
    let bad = good.replace("  R_b: 3.0", "  R_b: 1.5");
    let e = refused(&bad);
    assert!(
        e.contains("must exceed `R`") && e.contains("line 13"),
        "{e}"
    );
    // Notes, bookmarks and the view: figure numbers, indices and ω.
    let point = |p: &str| format!("{good}bookmarks:\n- time: x\n  point:\n{p}");
    let ok = "    figure: 6\n    branch: E1\n    index: 3\n    omega: 1.0\n";
    assert!(session::parse(&point(ok), Path::new("ok.yaml")).is_ok());
    for (from, to, want) in [
        (
            "figure: 6",
            "figure: 99",
            "figure = 99 must be a whole number from 5 to 12",
        ),
        (
            "omega: 1.0",
            "omega: .nan",
            "omega = NaN must be a finite number",
        ),
        ("omega: 1.0", "omega: 1e9", "omega = 1e9 must be"),
        ("index: 3", "index: -1", "index = -1 must be a whole number"),
        (
            "index: 3",
            "index: 99999999999",
            "index = 99999999999 must be",
        ),
    ] {
        refused_at(&point(&ok.replace(from, to)), to, want);
    }
    let note = format!(
        "{good}notes:\n- time: x\n  text: y\n  point: {{figure: 99, branch: a, index: 0, omega: 1}}\n"
    );
    let e = refused(&note);
    let at = format!("line {}", good.lines().count() + 4);
    assert!(e.contains("figure = 99") && e.contains(&at), "{e}");
    let view = format!("{good}view:\n  figure: 6\n  zoom: [1, 0, 0, 1]\n");
    let e = refused(&view);
    let at = format!("line {}", good.lines().count() + 3);
    assert!(e.contains("view.zoom") && e.contains(&at), "{e}");
}

#[test]
fn a_save_onto_a_device_writes_into_it_and_never_replaces_it() {
    use std::os::unix::fs::FileTypeExt;
    session::write_atomically(Path::new("/dev/null"), b"x").unwrap();
    let kind = std::fs::metadata("/dev/null").unwrap().file_type();
    assert!(kind.is_char_device(), "/dev/null is still the device");
    if std::fs::metadata("/dev/full").is_ok() {
        let e = session::write_atomically(Path::new("/dev/full"), b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::StorageFull, "{e}");
        let kind = std::fs::metadata("/dev/full").unwrap().file_type();
        assert!(kind.is_char_device(), "/dev/full is still the device");
    }
    // An error names what failed once, and a failed save is a write error.
    let dir = tempfile::tempdir().unwrap();
    let e = session::save(&Session::leine2002(), &dir.path().join("no/s.yaml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("cannot write session file"), "{e}");
    assert_eq!(e.matches("os error").count(), 1, "{e}");
}

#[test]
fn an_open_removes_the_temporaries_of_dead_saves_only() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    session::save(&Session::leine2002(), &path).unwrap();
    let mut done = std::process::Command::new("true").spawn().unwrap();
    let dead = done.id();
    done.wait().unwrap();
    let live = std::process::id();
    let names = [
        format!(".s.yaml.tmp-{dead}"),
        format!(".s.yaml.tmp-{live}"),
        format!("notes.tmp-{dead}"),
        format!(".s.yaml.tmp-{dead}x"),
    ];
    for n in &names {
        std::fs::write(dir.path().join(n), "partial").unwrap();
    }
    session::load(&path).unwrap();
    let left = |n: &String| dir.path().join(n).exists();
    assert!(!left(&names[0]), "a dead save's temporary is removed");
    assert!(left(&names[1]), "a running process may be saving: kept");
    assert!(
        left(&names[2]) && left(&names[3]),
        "other names are not touched"
    );
}

#[path = "common/handmade_curve.rs"]
mod handmade_curve;

fn with_curves() -> Session {
    let mut s = Session::leine2002();
    s.curves = vec![handmade_curve::hopf_c(), handmade_curve::boundary_f()];
    s
}

/// A version-2 file (the shipped session as the last build wrote it) loads as version 3
/// with no curves; one that has `curves` is refused at that line (the field came with 3).
#[test]
fn a_version_2_file_is_migrated_to_version_3_without_curves() {
    let v2 = shipped("leine2002.yaml").replace("schema_version: 3", "schema_version: 2");
    assert!(v2.contains("schema_version: 2"));
    let s = session::parse(&v2, Path::new("v2.yaml")).unwrap();
    assert_eq!(s.schema_version, 3);
    assert!(s.curves.is_empty());
    let shipped_v3 = session::parse(&shipped("leine2002.yaml"), Path::new("v3.yaml")).unwrap();
    assert_eq!(s, shipped_v3);
    assert!(s.to_yaml().unwrap().contains("schema_version: 3"));
    let with = with_curves()
        .to_yaml()
        .unwrap()
        .replace("schema_version: 3", "schema_version: 2");
    let line = with.lines().position(|l| l == "curves:").unwrap() + 1;
    let e = refused(&with);
    assert!(
        e.contains("version-2 file holds no curves") && e.contains(&format!("line {line}")),
        "{e}"
    );
}

#[test]
fn a_version_3_session_with_curves_round_trips_through_a_file() {
    let s = with_curves();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    session::save(&s, &path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("schema_version: 3") && text.contains("curves:"));
    assert!(text.contains("generalised_hopf") && text.contains("param: D"));
    let back = session::load(&path).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.curves.len(), 2);
    assert_eq!(back.to_yaml().unwrap(), text);
    // A session without curves writes no `curves` key.
    assert!(!Session::leine2002().to_yaml().unwrap().contains("curves"));
}

/// P1's Neimark–Sacker curve (Fig. 9, points with a period and multipliers) round-trips
/// beside the equilibrium curves, whose points have no period and load as before; a period
/// of 0 is refused with its line.
#[test]
fn a_periodic_curve_round_trips_and_its_period_is_checked() {
    let mut s = with_curves();
    s.curves.push(handmade_curve::ns_p1());
    let text = s.to_yaml().unwrap();
    assert!(text.contains("- figure: 9") && text.contains("  curve: neimark_sacker"));
    assert_eq!(text.matches("    period: ").count(), 5, "{text}");
    let back = session::parse(&text, std::path::Path::new("s.yaml")).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.curves[0].points[0].period, None);
    assert_eq!(back.curves[2].points[0].period, Some(3.7));
    refused_at(
        &text.replacen("    period: 3.7", "    period: 0.0", 1),
        "    period: 0.0",
        "the curve point's period = 0 must be a finite number in [1e-9, 1000000]",
    );
}

/// Each bad value of a curve entry is refused with its field and its line.
#[test]
fn a_bad_curve_field_is_refused_with_its_name_and_line() {
    let text = with_curves().to_yaml().unwrap();
    let cases = [
        ("- figure: 6", "- figure: 7", "curves[].figure = 7"),
        (
            "  param: D",
            "  param: Dee",
            "curves[].param = \"Dee\" is not a parameter",
        ),
        (
            "  from: 0.1",
            "  from: .nan",
            "curves[].from = NaN must be a finite number",
        ),
        (
            "  - omega: 1.2",
            "  - omega: 1e308",
            "the curve point's omega = 1e308 must be a finite number in [-100, 100]",
        ),
        (
            "    p: 0.1",
            "    p: .inf",
            "the curve point's p = inf must be a finite number",
        ),
        (
            "      generalised_hopf: 0.19999999999999998",
            "      generalised_hopf: .nan",
            "a value of curves[].points[] = NaN",
        ),
        (
            "  curve: hopf",
            "  curve: spiral",
            "unknown variant `spiral`",
        ),
        ("    located: true", "    located: maybe", "located"),
        ("    k_b: 50.0", "    k_b: -50.0", "`k_b` = -50 must be > 0"),
    ];
    for (what, by, want) in cases {
        assert!(text.contains(what), "{what} not in\n{text}");
        refused_at(&text.replacen(what, by, 1), by, want);
    }
    // A rule no single value breaks, named with the curve.
    let same = text.replacen("  to: 0.5", "  to: 0.1", 1);
    let e = refused(&same);
    assert!(e.contains("Fig. 6 c in D: from = to = 0.1"), "{e}");
}

/// A file of a later version is refused, naming the versions this build reads, and is
/// left as it was.
#[test]
fn a_version_4_file_is_refused_and_left_as_it_is() {
    let v4 = with_curves()
        .to_yaml()
        .unwrap()
        .replace("schema_version: 3", "schema_version: 4");
    let e = refused(&v4);
    assert!(
        e.contains("schema_version 4 is not supported") && e.contains("reads versions 1, 2 and 3"),
        "{e}"
    );
}
