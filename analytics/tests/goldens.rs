//! Every function of the crate against the golden values that `derive/derive.py` computed
//! with mpmath from the SymPy derivations (50 digits, written with 34). The f64 formulas
//! are well conditioned at these points, so they must agree to ~1e-13 relative; where the
//! golden says `undefined:KIND` the function must return that `Undefined` variant.

use std::collections::BTreeMap;

use stickwhirl_analytics::{self as an, Undefined, WhirlParameters};

const GOLDENS: &str = include_str!("../derive/goldens.txt");
const REL_TOL: f64 = 1e-13;

/// A golden value: a number, or the kind of `Undefined` expected.
#[derive(Debug)]
enum Golden {
    Value(f64),
    Undefined(String),
}

struct Goldens {
    sets: BTreeMap<String, WhirlParameters>,
    /// (name with its arguments, set, golden)
    values: Vec<(String, String, Golden)>,
}

fn rational(text: &str) -> f64 {
    match text.split_once('/') {
        Some((n, d)) => n.parse::<f64>().unwrap() / d.parse::<f64>().unwrap(),
        None => text.parse().unwrap(),
    }
}

fn read() -> Goldens {
    let mut fields: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    let mut values = Vec::new();
    for line in GOLDENS.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cols.len(), 3, "bad golden line {line:?}");
        let (name, set, value) = (cols[0], cols[1].to_string(), cols[2]);
        if let Some(field) = name.strip_prefix("param.") {
            fields
                .entry(set)
                .or_default()
                .insert(field.to_string(), rational(value));
        } else {
            let golden = match value.strip_prefix("undefined:") {
                Some(kind) => Golden::Undefined(kind.to_string()),
                None => Golden::Value(value.parse().unwrap()),
            };
            values.push((name.to_string(), set, golden));
        }
    }
    let sets = fields
        .into_iter()
        .map(|(set, f)| {
            let p = WhirlParameters {
                m: f["m"],
                c: f["c"],
                k: f["k"],
                m_f: f["m_f"],
                d: f["d"],
                r: f["r"],
                r_c: f["r_c"],
                k_b: f["k_b"],
                mu_b: f["mu_b"],
                b1: f["b1"],
                b2: f["b2"],
            };
            assert_eq!(f.len(), 11, "set {set} has unknown parameters");
            (set, p)
        })
        .collect();
    Goldens { sets, values }
}

/// Evaluate `name@arg=value,...` for `p`.
fn eval(p: &WhirlParameters, name: &str) -> Result<f64, Undefined> {
    let (func, args) = name.split_once('@').unwrap_or((name, ""));
    let args: BTreeMap<&str, f64> = args
        .split(',')
        .filter(|a| !a.is_empty())
        .map(|a| {
            let (k, v) = a.split_once('=').unwrap();
            (k, rational(v))
        })
        .collect();
    let arg = |k: &str| {
        *args
            .get(k)
            .unwrap_or_else(|| panic!("{name}: no argument {k}"))
    };
    match func {
        "omega_c" => an::omega_c(p),
        "omega_ca" => an::omega_ca(p),
        "omega_cb" => an::omega_cb(p),
        "omega_b" => an::omega_b(p),
        "omega_d" => an::omega_d(p),
        "omega_d_approx" => an::omega_d_approx(p),
        "omega_f" => an::omega_f(p),
        "drs_domega_f" => an::drs_domega_f(p),
        "drs_domega_f_case_a" => an::drs_domega_f_case_a(p),
        "drs_domega_f_case_b" => an::drs_domega_f_case_b(p),
        "omega_e" => an::omega_e(p, arg("r_e"), arg("omega")),
        "omega_e2" => an::omega_e2(p, arg("r_e")),
        "stiff_wall_normal_force" => an::stiff_wall_normal_force(p, arg("omega")),
        "stiff_wall_tangential_force" => Ok(an::stiff_wall_tangential_force(p, arg("omega"))),
        "rolling_normal_force" => an::rolling_normal_force(p, arg("omega"), arg("r")),
        "rolling_tangential_force" => Ok(an::rolling_tangential_force(p, arg("omega"), arg("r"))),
        "r_p" => an::r_p(p, arg("omega")),
        other => panic!("golden for unknown function {other}"),
    }
}

fn kind(e: &Undefined) -> &'static str {
    match e {
        Undefined::NotPositive { .. } => "NotPositive",
        Undefined::Vanishes { .. } => "Vanishes",
        Undefined::NoRealRoot { .. } => "NoRealRoot",
        Undefined::NoContact { .. } => "NoContact",
        Undefined::Slips { .. } => "Slips",
    }
}

fn check(name: &str, set: &str, got: &Result<f64, Undefined>, want: &Golden) -> Option<String> {
    match (got, want) {
        (Ok(x), Golden::Value(y)) => {
            let rel = (x - y).abs() / y.abs().max(f64::MIN_POSITIVE);
            (rel > REL_TOL).then(|| format!("{name} [{set}]: {x:e} vs golden {y:e}, rel {rel:e}"))
        }
        (Err(e), Golden::Undefined(k)) => {
            (kind(e) != k).then(|| format!("{name} [{set}]: {e} but golden says {k}"))
        }
        (got, want) => Some(format!("{name} [{set}]: {got:?} but golden says {want:?}")),
    }
}

#[test]
fn every_function_matches_the_goldens() {
    let g = read();
    assert!(
        g.sets.len() >= 3,
        "goldens must hold at least three parameter sets"
    );
    assert_eq!(g.sets["leine2002"], WhirlParameters::LEINE2002);
    let failures: Vec<String> = g
        .values
        .iter()
        .filter_map(|(name, set, want)| check(name, set, &eval(&g.sets[set], name), want))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_function_has_goldens_in_every_set() {
    let g = read();
    let functions = [
        "omega_c",
        "omega_ca",
        "omega_cb",
        "omega_b",
        "omega_d",
        "omega_d_approx",
        "omega_f",
        "drs_domega_f",
        "drs_domega_f_case_a",
        "drs_domega_f_case_b",
        "omega_e",
        "omega_e2",
        "stiff_wall_normal_force",
        "stiff_wall_tangential_force",
        "rolling_normal_force",
        "rolling_tangential_force",
        "r_p",
    ];
    for set in g.sets.keys() {
        for f in functions {
            let defined = g.values.iter().any(|(name, s, golden)| {
                s == set && name.split('@').next() == Some(f) && matches!(golden, Golden::Value(_))
            });
            let any = g
                .values
                .iter()
                .any(|(name, s, _)| s == set && name.split('@').next() == Some(f));
            assert!(any, "no golden for {f} in set {set}");
            if f == "r_p" {
                assert!(defined, "no defined r_p golden in set {set}");
            }
        }
    }
}

#[test]
fn closed_forms_table_matches_the_goldens() {
    let g = read();
    for (set, p) in &g.sets {
        let table = an::closed_forms(p);
        let keys: Vec<&str> = table.iter().map(|e| e.key).collect();
        assert_eq!(keys, an::KEYS);
        for entry in &table {
            let (_, _, want) = g
                .values
                .iter()
                .find(|(name, s, _)| name == entry.key && s == set)
                .unwrap_or_else(|| panic!("no golden for {} in {set}", entry.key));
            if let Some(f) = check(entry.key, set, &entry.value, want) {
                panic!("{f}");
            }
            assert!(!entry.equation.is_empty() && !entry.assumption.is_empty());
        }
    }
}

#[test]
fn r_p_table_is_r_p_at_each_omega() {
    let p = WhirlParameters::LEINE2002;
    let omegas = [0.25, 1.0, 2.0, 16.0];
    let table = an::r_p_table(&p, &omegas);
    assert_eq!(table.len(), omegas.len());
    for ((omega, value), want) in table.iter().zip(omegas) {
        assert_eq!(*omega, want);
        assert_eq!(*value, an::r_p(&p, want));
    }
    assert!(table[0].1.is_err() && table[2].1.is_ok());
}
