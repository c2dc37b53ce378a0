//! The closed forms against the continuation (see `src/check.rs` for what each row
//! compares): every row must pass for the paper's set and for a variant the paper discusses,
//! with μ_b ω m_f / c < 1 (e3 starts at f with a positive slope, as a stable branch).

use stickwhirl::check::check;
use stickwhirl::model::Params;

fn run(p: &Params) {
    let rows = check(p).unwrap();
    for r in &rows {
        eprintln!(
            "{:<15} {:>20.14} {:>20.14} {:>9.2e} {:?} {}",
            r.key, r.closed_form, r.numerical, r.relative_difference, r.observed_order, r.pass
        );
    }
    let failed: Vec<_> = rows.iter().filter(|r| !r.pass).map(|r| &r.key).collect();
    assert!(failed.is_empty(), "failed: {failed:?}");
    assert_eq!(rows.len(), 14);
    // The closed forms along their curves: every point of a curve that reached its end
    // (at least 10 of them) compared, not only the one-parameter point.
    for key in ["omega_c_curve", "omega_f_curve"] {
        let r = rows.iter().find(|r| r.key == key).unwrap();
        let n: usize = r
            .method
            .split("over the ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(n >= 10, "{key}: {}", r.method);
    }
    let d = rows.iter().find(|r| r.key == "omega_d_curve").unwrap();
    assert!((d.observed_order.unwrap() - 1.0).abs() < 0.2);
}

#[test]
fn paper_parameters_pass_every_check() {
    run(&Params::leine2002());
}

#[test]
fn variant_with_a_stable_start_of_e3_passes_and_has_a_positive_slope() {
    // c = 3: μ_b ω_f m_f / c ≈ 0.5·ω_f/3 < 1.
    let p = Params::leine2002().with("c", 3.0).unwrap();
    run(&p);
    let slope = check(&p)
        .unwrap()
        .into_iter()
        .find(|r| r.key == "drs_domega_f")
        .unwrap()
        .numerical;
    assert!(slope > 0.0, "slope {slope}");
}
