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
    let (ok, out, err) = stickwhirl(&[
        "curve",
        "--figure",
        "8",
        "--bifurcation",
        "H1",
        "--param",
        "B2",
        "--from",
        "0.001",
        "--to",
        "1",
        "--yaml",
        yaml.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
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
