//! `stickwhirl curve`: the verb documents itself, refuses bad labels and parameters with
//! what it knows, and writes a curve whose YAML and end agree with the one-parameter
//! continuation at the end value (Fig. 8's own typed Hopf point, not its YAML).

use stickwhirl::diagram::equilibria::EquilibriumSettings;
use stickwhirl::diagram::fig8;
use stickwhirl::model::Params;

#[path = "common/binary.rs"]
mod binary;
use binary::{stickwhirl, tmp};

#[test]
fn curve_help_documents_the_verb() {
    let (ok, out, _) = stickwhirl(&["curve", "--help"]);
    for flag in [
        "--figure <N>",
        "--bifurcation <LABEL>",
        "--param <NAME>",
        "--to <VALUE>",
        "--from <VALUE>",
        "--yaml <FILE>",
        "--svg <FILE>",
    ] {
        assert!(ok && out.contains(flag), "{flag} missing:\n{out}");
    }
}

#[test]
fn unknown_labels_and_parameters_are_refused_with_what_there_is() {
    let (ok, _, err) = stickwhirl(&[
        "curve",
        "--figure",
        "8",
        "--bifurcation",
        "Z9",
        "--param",
        "T0",
        "--to",
        "0.3",
    ]);
    assert!(
        !ok && err.contains("no point Z9") && err.contains("H1"),
        "{err}"
    );
    let (ok, _, err) = stickwhirl(&[
        "curve",
        "--figure",
        "8",
        "--bifurcation",
        "H1",
        "--param",
        "nope",
        "--to",
        "1",
    ]);
    assert!(!ok && err.contains("nope"), "{err}");
    let (ok, _, err) = stickwhirl(&[
        "curve",
        "--figure",
        "7",
        "--bifurcation",
        "H1",
        "--param",
        "T0",
        "--to",
        "0.3",
    ]);
    assert!(!ok && err.contains("not an equilibrium figure"), "{err}");
}

/// E2's Hopf point (H1 of Fig. 8) in (ω, B2) from 0.001 to 1: the YAML has each point's ω
/// and B2 under its own name, its test functions and eigenvalues, and lists the two
/// generalised Hopf points; the test function l1 changes sign across each; the curve's ω
/// at B2 = 1 is Fig. 8's Hopf point computed there (1e-8, as tests/curves.rs).
#[test]
fn the_hopf_curve_of_h1_in_b2_is_written_with_its_generalised_hopf_points() {
    let (yaml, svg) = (tmp("h1.yaml"), tmp("h1.svg"));
    let mut args = h1_in_b2();
    args.extend([
        "--yaml",
        yaml.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let (ok, out, err) = stickwhirl(&args);
    assert!(ok, "{err}");
    assert!(out.contains("generalised_hopf: B2 = 0.26"), "{out}");
    let doc: yaml_serde::Value =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let points = doc["points"].as_sequence().unwrap();
    assert!(points.len() > 10);
    for q in points {
        assert!(
            q["omega"].as_f64().is_some() && q["B2"].as_f64().is_some(),
            "{q:?}"
        );
        assert_eq!(q["eigenvalues"].as_sequence().unwrap().len(), 5);
    }
    let l1 = |q: &yaml_serde::Value| q["tests"]["generalised_hopf"].as_f64().unwrap();
    let gh: Vec<f64> = doc["codim2_points"]
        .as_sequence()
        .unwrap()
        .iter()
        .filter(|d| d["kind"].as_str() == Some("generalised_hopf"))
        .map(|d| d["B2"].as_f64().unwrap())
        .collect();
    assert_eq!(gh.len(), 2, "{:?}", doc["codim2_points"]);
    for b2 in gh {
        let side = |below: bool| {
            points
                .iter()
                .filter(|q| (q["B2"].as_f64().unwrap() < b2) == below)
                .min_by(|a, b| {
                    let d = |q: &yaml_serde::Value| (q["B2"].as_f64().unwrap() - b2).abs();
                    d(a).total_cmp(&d(b))
                })
                .map(l1)
                .unwrap()
        };
        assert!(
            side(true) * side(false) < 0.0,
            "l1 keeps its sign across B2 = {b2}"
        );
    }
    let mut s = EquilibriumSettings::default();
    s.continuation.locate_tol = 1e-13;
    let params = Params::default().with("B2", 1.0).unwrap();
    let (h, _) = fig8::whirl_hopf_point(&params, &s).unwrap();
    let end = doc["omega_at_to"].as_f64().unwrap();
    eprintln!("H1 at B2 = 1: curve {end:.12}, Fig. 8 {:.12}", h.lambda);
    assert!((end - h.lambda).abs() < 1e-8);
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.starts_with("<svg width=\"170mm\"") && drawn.matches(" GH ").count() == 2);
}

#[path = "common/own_session.rs"]
mod own_session;

/// The user's own copy of the default session, in the test's folder.
fn own_session(name: &str) -> std::path::PathBuf {
    let path = tmp(name);
    std::fs::write(&path, own_session::own_copy_text()).unwrap();
    path
}

/// E2's Hopf point H1 of Fig. 8 followed in B2 from 0.001 to 1.
fn h1_in_b2() -> Vec<&'static str> {
    "curve --figure 8 --bifurcation H1 --param B2 --from 0.001 --to 1"
        .split(' ')
        .collect()
}

fn curve_into(session: &std::path::Path, extra: &[&str]) -> (bool, String, String) {
    let mut args = vec!["--session", session.to_str().unwrap()];
    args.extend(h1_in_b2());
    args.extend(extra);
    stickwhirl(&args)
}

/// `curve --session S` stores the curve in S: the points and codimension-2 points of the
/// `--yaml` file, each once; the same request again replaces it rather than adding a copy;
/// the notes already in the file are kept.
#[test]
fn curve_with_a_session_stores_the_curve_there() {
    let path = own_session("store.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(
        &path,
        format!("{text}notes:\n- time: 2026-12-18T10:00:00Z\n  text: kept\n"),
    )
    .unwrap();
    let yaml = tmp("store-curve.yaml");
    let (ok, out, err) = curve_into(&path, &["--yaml", yaml.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(
        out.contains("stored the curve in") && out.contains("(1 curve there)"),
        "{out}"
    );
    let s = stickwhirl::session::load(&path).unwrap();
    assert_eq!(s.notes.len(), 1, "the file's notes are kept");
    assert_eq!(s.curves.len(), 1);
    let c = &s.curves[0];
    assert_eq!(
        (c.figure, c.bifurcation.as_str(), c.param.as_str()),
        (8, "H1", "B2")
    );
    let doc: yaml_serde::Value =
        yaml_serde::from_str(&std::fs::read_to_string(&yaml).unwrap()).unwrap();
    let points = doc["points"].as_sequence().unwrap();
    assert_eq!(c.points.len(), points.len());
    for (q, y) in c.points.iter().zip(points) {
        assert_eq!(q.omega, y["omega"].as_f64().unwrap());
        assert_eq!(q.p, y["B2"].as_f64().unwrap());
        assert_eq!(
            q.eigenvalues.len(),
            y["eigenvalues"].as_sequence().unwrap().len()
        );
    }
    let kinds: Vec<&str> = c.codim2_points.iter().map(|d| d.kind.as_str()).collect();
    assert_eq!(kinds, ["generalised_hopf", "generalised_hopf"]);
    assert_eq!(c.omega_at_to, doc["omega_at_to"].as_f64());
    assert_eq!(
        c.params,
        stickwhirl::model::Params::leine2002(),
        "followed at the session's"
    );
    // docs/sessions.md quotes this entry as this build writes it.
    let docs = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/sessions.md"),
    )
    .unwrap();
    let (d, q) = (&c.codim2_points[0], &c.points[0]);
    for quoted in [
        format!("omega_at_to: {}", c.omega_at_to.unwrap()),
        format!("omega: {}", d.omega),
        format!("p: {}", d.p),
        format!("omega: {}", q.omega),
        format!("p: {}", q.p),
        format!("frequency: {}", q.frequency.unwrap()),
    ] {
        assert!(docs.contains(&quoted), "docs/sessions.md lacks `{quoted}`");
    }
    // Again: replaced, not added.
    let (ok, out, err) = curve_into(&path, &[]);
    assert!(ok && out.contains("(1 curve there)"), "{out}{err}");
    assert_eq!(stickwhirl::session::load(&path).unwrap().curves.len(), 1);
    assert!(
        !stickwhirl::session::lock::path_for(&path).exists(),
        "the lock is released"
    );
}

/// A session that cannot take the curve is refused before the work and left as it is: a
/// file of a later version, a shipped template, one a notebook holds.
#[test]
fn curve_never_writes_a_session_it_may_not() {
    let v4 = own_session("v4.yaml");
    let text = std::fs::read_to_string(&v4)
        .unwrap()
        .replace("schema_version: 3", "schema_version: 4");
    std::fs::write(&v4, &text).unwrap();
    let (ok, _, err) = curve_into(&v4, &[]);
    assert!(
        !ok && err.contains("schema_version 4 is not supported"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&v4).unwrap(),
        text,
        "not overwritten"
    );

    let shipped = tmp("shipped.yaml");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml"),
    )
    .unwrap();
    std::fs::write(&shipped, &text).unwrap();
    let (ok, out, err) = curve_into(&shipped, &[]);
    assert!(!ok && err.contains("shipped session"), "{err}");
    assert!(
        !out.contains("generalised_hopf"),
        "refused before the work: {out}"
    );
    assert_eq!(std::fs::read_to_string(&shipped).unwrap(), text);

    // Held by a notebook that runs: this test's own process, on this host.
    let held = own_session("held.yaml");
    let text = std::fs::read_to_string(&held).unwrap();
    let lock = stickwhirl::session::lock::path_for(&held);
    std::fs::write(
        &lock,
        format!(
            "{} {}\n",
            std::process::id(),
            stickwhirl::session::lock::host()
        ),
    )
    .unwrap();
    let (ok, _, err) = curve_into(&held, &[]);
    assert!(!ok && err.contains("open in a notebook"), "{err}");
    assert_eq!(std::fs::read_to_string(&held).unwrap(), text);
    assert!(lock.exists(), "the notebook's lock is left alone");
}
