//! Fig. 9 at the paper's values with the default settings, computed once per test binary
//! for the tests that read it (a minute of CPU each time).

use std::sync::OnceLock;
use stickwhirl::diagram::Figure;
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::fig9::figure9;
use stickwhirl::diagram::periodic_branches::PeriodicSettings;
use stickwhirl::model::Params;

pub fn paper_fig9() -> &'static Figure {
    static FIG: OnceLock<Figure> = OnceLock::new();
    FIG.get_or_init(|| {
        figure9(
            &Params::leine2002(),
            &PeriodicSettings::default(),
            &Watch::default(),
        )
        .unwrap()
    })
}
