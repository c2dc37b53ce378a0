//! The switch model at the wall against the exact pure-rolling sliding mode: a Whirl Model
//! trajectory that slips, rolls, slips and rolls again until it settles on the rolling
//! equilibrium; the switch model holds v_rel at ±η instead of 0, so its settled radius is
//! off by O(η).

mod common;
use common::*;
use nalgebra::SVector;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

#[test]
fn switch_model_at_the_wall_converges_to_pure_rolling() {
    let form = WhirlPolar {
        params: Params::leine2002(),
        omega: 1.5,
    };
    let z0 = SVector::from([1.1, 0.0, -1.5 * 2.0 / 1.1]);
    let (exact, ev) = run(&Filippov::exact(form), z0, 60.0, &tight());
    assert!(exact.mode.pure_rolling(), "{:?}", kinds(&ev));
    let etas = [1e-3, 1e-4, 1e-5];
    let errs: Vec<f64> = etas
        .iter()
        .map(|&eta| {
            let (out, _) = run(&Filippov::switch(form, eta), z0, 60.0, &tight());
            assert_eq!(
                out.mode.wall,
                Some(Wall::Contact(Friction::Sticking)),
                "eta {eta}"
            );
            (out.z - exact.z).amax()
        })
        .collect();
    eprintln!(
        "exact settled state {:?}; switch errors {errs:?}",
        exact.z.as_slice()
    );
    for k in 1..errs.len() {
        let order = (errs[k - 1] / errs[k]).log10();
        eprintln!("observed order {order:.3}");
        assert!((order - 1.0).abs() < 0.2, "order {order}");
    }
}
