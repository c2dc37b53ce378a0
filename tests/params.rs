//! Parameter validation and session files: every bad value is refused with a message that
//! names the field and the rule (and, from YAML, the line).

use std::path::Path;
use stickwhirl::model::{ParamError, ParamValues, Params};
use stickwhirl::session;

fn with(f: impl Fn(&mut ParamValues)) -> Result<Params, ParamError> {
    let mut v = ParamValues::LEINE2002;
    f(&mut v);
    Params::new(v)
}

#[test]
fn appendix_c_is_valid_and_derives_the_clearance() {
    let p = Params::leine2002();
    assert_eq!(p.clearance(), 1.0);
    assert_eq!(p.m_a(), 2.0);
    assert_eq!(Params::new(ParamValues::LEINE2002).unwrap(), p);
}

#[test]
fn each_rule_names_its_field() {
    let msg = |r: Result<Params, ParamError>| r.unwrap_err().to_string();
    assert_eq!(msg(with(|v| v.m = 0.0)), "parameter `m` = 0 must be > 0");
    assert_eq!(
        msg(with(|v| v.k_b = -1.0)),
        "parameter `k_b` = -1 must be > 0"
    );
    assert_eq!(msg(with(|v| v.j = 0.0)), "parameter `J` = 0 must be > 0");
    assert_eq!(
        msg(with(|v| v.mu_b = -0.1)),
        "parameter `mu_b` = -0.1 must be >= 0"
    );
    assert_eq!(
        msg(with(|v| v.d = -0.1)),
        "parameter `D` = -0.1 must be >= 0"
    );
    assert_eq!(
        msg(with(|v| v.delta = f64::NAN)),
        "parameter `delta` = NaN is not a finite number"
    );
    assert_eq!(
        msg(with(|v| v.t0 = f64::INFINITY)),
        "parameter `T0` = inf is not a finite number"
    );
    assert_eq!(
        msg(with(|v| v.r_b = 2.0)),
        "parameter `R_b` = 2 must exceed `R` = 2: the clearance R_c = R_b - R must be > 0"
    );
    assert!(msg(Params::leine2002().with("nope", 1.0)).starts_with("there is no parameter `nope`"));
}

#[test]
fn zero_damping_and_friction_are_allowed() {
    let p = with(|v| {
        v.c = 0.0;
        v.d = 0.0;
        v.b1 = 0.0;
        v.mu_b = 0.0;
        v.t0 = 0.0;
        v.delta = 0.0;
    });
    assert!(p.is_ok());
}

#[test]
fn shipped_session_loads_with_appendix_c() {
    let s = session::load(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("sessions/leine2002.yaml")
            .as_path(),
    )
    .unwrap();
    assert_eq!(s.params, Params::leine2002());
    // The built-in set-up is the shipped file's, which is marked as shipped (a template).
    let built_in = session::Session {
        shipped: true,
        ..session::Session::leine2002()
    };
    assert_eq!(s, built_in);
}

fn shipped_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml"))
        .unwrap()
}

#[test]
fn yaml_errors_name_the_field_and_line() {
    let path = Path::new("bad.yaml");
    let bad = shipped_text().replace("  k_b: 50.0", "  k_b: -50.0");
    let e = session::parse(&bad, path).unwrap_err().to_string();
    assert!(
        e.contains("bad.yaml") && e.contains("`k_b` = -50 must be > 0"),
        "{e}"
    );
    assert!(e.contains("line"), "{e}");

    let bad = shipped_text().replace("  mu_b: 0.5", "  mu_b: lots");
    let e = session::parse(&bad, path).unwrap_err().to_string();
    let line = bad.lines().position(|l| l.contains("mu_b: lots")).unwrap() + 1;
    assert!(e.contains(&format!("line {line}")), "{e}");

    let bad = shipped_text().replace("  mu_b: 0.5", "  mu_b: 0.5\n  colour: red");
    let e = session::parse(&bad, path).unwrap_err().to_string();
    assert!(e.contains("unknown field `colour`"), "{e}");

    let bad = shipped_text().replace("schema_version: 3", "schema_version: 7");
    let e = session::parse(&bad, path).unwrap_err().to_string();
    assert!(e.contains("schema_version 7 is not supported"), "{e}");

    let e = session::parse("params: [1, 2", path)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.yaml"), "{e}");

    let e = session::parse(&shipped_text().replace("omega: 1.0 ", "omega: .nan "), path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("omega = NaN"), "{e}");
}

/// The names used in files are the serde names of the event kinds.
#[test]
fn event_kind_names_match_their_serialisation() {
    for k in stickwhirl::dynamics::EventKind::ALL {
        assert_eq!(yaml_serde::to_string(&k).unwrap().trim(), k.name());
    }
}
