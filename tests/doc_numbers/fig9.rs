//! The numbers docs/results.md and README take from Fig. 9 (`stickwhirl diagram --figure 9
//! --yaml F`), computed once per test binary (about 16 s of CPU in release since the Zeno
//! guard of the integrator, down from a minute and a half: so these run in CI again).

use crate::support::{Section, fixed, read, run_str, sci, yaml};
use crate::{row_and_output, sweep::default_sweep};
use std::sync::OnceLock;
use stickwhirl::continuation::StopReason;
use stickwhirl::diagram::{Bifurcation, BifurcationType, BranchData, Figure, PointData};
use stickwhirl::sweep::{Direction, Sweep};

/// What `diagram --figure 9 --yaml F` prints, and F.
fn fig9() -> &'static (String, Figure) {
    static FIG: OnceLock<(String, Figure)> = OnceLock::new();
    FIG.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let printed = run_str(
            &["diagram", "--figure", "9", "--yaml", "f9.yaml"],
            dir.path(),
        );
        (printed, yaml(dir.path(), "f9.yaml"))
    })
}

/// The wall clearance R_c of the shipped session the commands run with.
fn r_c() -> f64 {
    let path = std::path::PathBuf::from(crate::support::session_path());
    stickwhirl::session::load(&path).unwrap().params.clearance()
}

/// The item of `items` whose label (by `of`) is `label`.
fn labelled<T>(items: &'static [T], of: fn(&T) -> &str, label: &str) -> &'static T {
    items
        .iter()
        .find(|x| of(x) == label)
        .unwrap_or_else(|| panic!("Fig. 9 has no {label}"))
}

/// The located point `label` of Fig. 9.
fn bif(label: &str) -> &'static Bifurcation {
    labelled(&fig9().1.bifurcations, |b| &b.label, label)
}

/// The segment `label` of Fig. 9.
fn branch(label: &str) -> &'static BranchData {
    labelled(&fig9().1.branches, |b| &b.label, label)
}

/// ω of the located point `label`, to `d` places.
fn at(label: &str, d: usize) -> String {
    fixed(bif(label).omega, d)
}

/// A number of a point's details (`extrapolation_error`, `corner_miss`, …).
fn detail(label: &str, name: &str) -> f64 {
    bif(label)
        .details
        .0
        .iter()
        .find(|(k, _)| k == name)
        .unwrap_or_else(|| panic!("{label} has no detail {name}"))
        .1
}

fn modulus(m: &[f64; 2]) -> f64 {
    m[0].hypot(m[1])
}

/// The largest multiplier modulus other than the trivial 1 (the one nearest 1 left out).
fn leading(p: &PointData) -> f64 {
    let mut ms: Vec<&[f64; 2]> = p.multipliers.as_ref().unwrap().iter().collect();
    let trivial = (0..ms.len())
        .min_by(|&a, &b| {
            let d = |m: &[f64; 2]| (m[0] - 1.0).hypot(m[1]);
            d(ms[a]).total_cmp(&d(ms[b]))
        })
        .unwrap();
    ms.remove(trivial);
    ms.iter().map(|m| modulus(m)).fold(0.0, f64::max)
}

/// The section shows the extrapolated point `label` as `ω = X ± ERROR`.
fn extrapolated(s: &Section, label: &str) -> &'static Bifurcation {
    let err = detail(label, "extrapolation_error");
    s.shows(
        &format!("the extrapolated {label}"),
        &format!("ω = {} ± {}", at(label, 10), sci(err, 2)),
    );
    bif(label)
}

/// The P2–P4 chain's and the seeded branch's points, one per line: `(label, ω, places)`.
fn shows_points(s: &Section, points: &[(&str, usize)]) {
    for (label, d) in points {
        s.shows(&format!("ω of {label}"), &at(label, *d));
    }
}

#[test]
fn readme_results_of_fig9_are_what_diagram_prints() {
    let readme = read("README.md");
    let nine = &fig9().0;
    for (row, label) in [
        ("P1: Neimark–Sacker point", "P1a.3"),
        ("P2 → P3: discontinuous flip", "P2.2"),
        ("P3 → P4: discontinuous fold", "P3c.2"),
    ] {
        row_and_output(&readme, row, &at(label, 10), nine);
    }
    let r = |row: &str, v: &str| row_and_output(&readme, row, v, v);
    r("via P2, P3 to the oscillatory whirl", &at("P4c.2", 5));
    r("via P2, P3 to the oscillatory whirl", &at("P4d.1", 5));
    r("P4a–P4d", &at("P4b.3", 4));
    r("P4a–P4d", &at("P4b.2", 4));
    let f = bif("f").omega;
    r("P4 and P5 attached to f", &sci(f - bif("P5b.4").omega, 2));
    r(
        "P4 and P5 attached to f",
        &sci(bif("d").omega - bif("P4f.1").omega, 2),
    );
    // The points near the wall, which the overview crowds.
    let all = &fig9().1.bifurcations;
    let near = all
        .iter()
        .filter(|b| (b.y / r_c() - 1.0).abs() < 0.05)
        .count();
    let crowd = format!(
        "crowds {near} of its {} points within 5 % of r = R_c",
        all.len()
    );
    assert!(
        crate::support::Section::from_text("README", &readme)
            .text()
            .contains(&crowd),
        "README does not show: {crowd}"
    );
    // The loop's proportion: d over P1's Neimark–Sacker point.
    r(
        "Rig (Fig. 4)",
        &fixed(bif("d").omega / bif("P1a.3").omega, 2),
    );
}

/// "Figs. 9–12: P6, P5 and the junction f".
#[test]
fn results_p6_p5_and_f_are_what_diagram_gives() {
    let s = Section::of("docs/results.md", "### Figs. 9–12");
    s.names("stickwhirl diagram --figure 9 --yaml");
    shows_points(
        &s,
        &[
            ("P6b.1", 10),
            ("P6c.1", 10),
            ("P5b.1", 10),
            ("P5b.2", 10),
            ("P5b.3", 10),
        ],
    );
    let graze = bif("P6c.1");
    assert_eq!(graze.kind, BifurcationType::DiscontinuousCombined);
    let r_c = r_c();
    s.shows(
        "max r at the grazing point",
        &format!("max r = R_c + {}", sci(graze.y - r_c, 2)),
    );
    // Inside the layer: a multiplier reaches +1 at P5a's last point (two multipliers 1).
    let fold = branch("P5a").points.last().unwrap();
    let ones = fold
        .multipliers
        .as_ref()
        .unwrap()
        .iter()
        .filter(|m| (m[0] - 1.0).abs() < 1e-4 && m[1].abs() < 1e-4)
        .count();
    assert_eq!(ones, 2, "P5a ends at the fold inside the layer");
    s.shows(
        "the fold inside the layer",
        &format!(
            "a fold {} later in ω, at a penetration of {} m",
            sci(graze.omega - fold.omega, 2),
            sci(fold.r_max.unwrap() - r_c, 2)
        ),
    );
    // … and one passes −1 between two points of P5b.
    let p5b = &branch("P5b").points;
    let k = p5b
        .iter()
        .position(|p| {
            p.multipliers
                .as_ref()
                .unwrap()
                .iter()
                .any(|m| m[1] == 0.0 && m[0] < -1.0)
        })
        .unwrap();
    let (a, b) = (&p5b[k - 1], &p5b[k]);
    s.shows(
        "the flip inside the layer",
        &format!(
            "between P5b's points {} and {} later, at penetrations {}–{} m",
            sci(a.omega - graze.omega, 2),
            sci(b.omega - graze.omega, 2),
            sci(a.r_max.unwrap() - r_c, 2),
            sci(b.r_max.unwrap() - r_c, 2)
        ),
    );
    // P5's end at f, extrapolated.
    let end = extrapolated(&s, "P5b.4");
    let err = detail("P5b.4", "extrapolation_error");
    s.shows(
        "f",
        &format!(
            "is {}, {} away",
            at("f", 10),
            sci(bif("f").omega - end.omega, 2)
        ),
    );
    let n = Section::of("docs/numerics.md", "## Extrapolated locations");
    n.shows(
        "P5's end",
        &format!("ω = {} ± {}", at("P5b.4", 10), sci(err, 2)),
    );
    n.shows(
        "f",
        &format!(
            "{}, {} away",
            at("f", 10),
            sci(bif("f").omega - end.omega, 2)
        ),
    );
    // With the exact ω column the rolling onset is located by bisection, not extrapolated.
    assert!(
        bif("P4a.2").details.0.is_empty(),
        "{:?}",
        bif("P4a.2").details
    );
    n.shows(
        "the rolling onset",
        &format!("bisection locates the onset (ω = {},", at("P4a.2", 10)),
    );
    let doubled = Section::of("docs/numerics.md", "## Period-doubled branches");
    doubled.shows(
        "the flip inside P5's layer",
        &format!(
            "between P5b's points {} and {} past it",
            sci(a.omega - graze.omega, 2),
            sci(b.omega - graze.omega, 2)
        ),
    );
}

/// docs/numerics.md's wall layer: the multiplier past P2's wall contact, at P3b's point.
#[test]
fn numerics_wall_layer_is_what_diagram_gives() {
    let n = Section::of("docs/numerics.md", "## The wall layer");
    n.names("stickwhirl diagram --figure 9 --yaml F");
    let wall = bif("P2.2").omega;
    let p = branch("P3b")
        .points
        .iter()
        .find(|p| p.omega - wall > 1e-4)
        .unwrap();
    let least = p
        .multipliers
        .as_ref()
        .unwrap()
        .iter()
        .filter(|m| m[1] == 0.0)
        .map(|m| m[0])
        .fold(f64::INFINITY, f64::min);
    n.shows(
        "the multiplier at P3b's point",
        &format!(
            "it is −{} at P3b's point {} past it",
            fixed(-least, 0),
            sci(p.omega - wall, 1)
        ),
    );
}

/// "P2–P4 from P1's Neimark–Sacker point".
#[test]
fn results_p2_to_p4_chain_is_what_diagram_gives() {
    let s = Section::of("docs/results.md", "### P2–P4");
    s.names("stickwhirl diagram --figure 9");
    shows_points(
        &s,
        &[
            ("P2.1", 10),
            ("P2.2", 10),
            ("P3b.2", 10),
            ("P4a.1", 10),
            ("P4a.2", 10),
            ("P4a.3", 10),
            ("P4a.4", 10),
            ("P4a.10", 10),
        ],
    );
    assert_eq!(bif("P2.2").kind, BifurcationType::DiscontinuousFlip);
    assert_eq!(bif("P3b.2").kind, BifurcationType::Boundary);
    assert_eq!(bif("P4a.2").kind, BifurcationType::DiscontinuousFold);
    assert_eq!(bif("P4a.1").kind, BifurcationType::Fold);
    assert_eq!(bif("P4a.4").kind, BifurcationType::Flip);
    let (least, omega) = branch("P4a")
        .points
        .iter()
        .map(|p| (leading(p), p.omega))
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
    s.shows(
        "P4a's least leading multiplier",
        &format!(
            "never below {} in modulus (ω = {})",
            fixed(least, 1),
            fixed(omega, 4)
        ),
    );
}

/// "Period-doubled branches".
#[test]
fn results_period_doubled_branches_are_what_diagram_gives() {
    let s = Section::of("docs/results.md", "### Period-doubled branches");
    s.names("stickwhirl diagram --figure 9");
    shows_points(
        &s,
        &[("P4a.4", 10), ("P4x2a.1", 10), ("P4b.3", 10), ("P5b.1", 10)],
    );
    let grazes: Vec<f64> = fig9()
        .1
        .bifurcations
        .iter()
        .filter(|b| b.branch == "P5x2b" && b.kind == BifurcationType::Boundary)
        .map(|b| b.omega)
        .collect();
    // Three with the exact ω column, four with central differences (docs/numerics.md,
    // "Shooting: the ω column").
    assert_eq!(grazes.len(), 3, "P5x2b's boundary points");
    let (lo, hi) = grazes
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &w| (a.min(w), b.max(w)));
    s.shows(
        "P5x2b's three boundary points",
        &format!(
            "spanning {} around ω = {}",
            sci(hi - lo, 2),
            fixed((lo + hi) / 2.0, 10)
        ),
    );
    assert!(branch("P5x2b").points.iter().any(|p| p.stable));
}

/// "Located, or only bracketed".
#[test]
fn results_located_points_are_what_diagram_gives() {
    let s = Section::of("docs/results.md", "### Located or only bracketed");
    s.names("stickwhirl diagram --figure 9 --yaml");
    let unlocated: Vec<&str> = fig9()
        .1
        .bifurcations
        .iter()
        .filter(|b| !b.converged)
        .map(|b| b.label.as_str())
        .collect();
    assert!(
        unlocated.is_empty(),
        "the doc says all are located: {unlocated:?}"
    );
    s.shows("every point located", "All of Fig. 9's do");
    s.shows(
        "the rolling onset",
        &format!("located by bisection at ω = {}.", at("P4a.2", 10)),
    );
}

/// The two consecutive points of segment `label` around ω, and where ω lies between them.
fn around(label: &str, omega: f64) -> (&'static PointData, &'static PointData, f64) {
    let ps = &branch(label).points;
    let k = (1..ps.len())
        .find(|&k| (ps[k - 1].omega - omega) * (ps[k].omega - omega) <= 0.0)
        .unwrap_or_else(|| panic!("{label} does not reach ω = {omega}"));
    let (a, b) = (&ps[k - 1], &ps[k]);
    (a, b, (omega - a.omega) / (b.omega - a.omega))
}

/// A measure of segment `label`'s orbits, interpolated linearly to ω.
fn interpolated(label: &str, omega: f64, f: impl Fn(&PointData) -> f64) -> f64 {
    let (a, b, s) = around(label, omega);
    f(a) + s * (f(b) - f(a))
}

/// "The oscillatory whirl P4, and how the chain from P1 reaches it".
#[test]
fn results_oscillatory_whirl_is_what_diagram_gives() {
    let s = Section::of("docs/results.md", "## The oscillatory whirl P4");
    s.names("stickwhirl diagram --figure 9 --yaml");
    // Where the chain from P1 stops: its corrector failure, as the YAML records it.
    match &branch("P3c").stop {
        StopReason::CorrectorFailed { lambda, message } => {
            s.shows(
                "where the chain stops",
                &format!("ω = {}", fixed(*lambda, 5)),
            );
            let f: f64 = message
                .rsplit("|F| = ")
                .next()
                .unwrap()
                .trim_end_matches(')')
                .parse()
                .unwrap();
            s.shows("its residual", &format!("(|F| = {:.1e})", f));
        }
        other => panic!("P3c stops with {other:?}"),
    }
    // The stable oscillatory whirl at ω = 2.4: P4d's points interpolated to it (they lie
    // 7e-3 apart there, where the period changes by 2e-4 over 1e-4 in ω: the line is off
    // by far less than the digits shown).
    let (a, b, _) = around("P4d", 2.4);
    for p in [a, b] {
        let count = |k: &str| p.events.iter().filter(|e| *e == k).count();
        assert!(p.stable);
        assert_eq!(
            (
                count("contact_start"),
                count("roll_start"),
                count("crossing")
            ),
            (1, 1, 2)
        );
    }
    let period = interpolated("P4d", 2.4, |p| p.period.unwrap());
    s.shows("its period", &format!("period {} s", fixed(period, 4)));
    let r_max = interpolated("P4d", 2.4, |p| p.r_max.unwrap());
    s.shows("its max r", &format!("max r ≈ {}", fixed(r_max, 3)));
    let mu = interpolated("P4d", 2.4, leading);
    s.shows(
        "its leading multiplier",
        &format!("multiplier is ≈ {} per period", fixed(mu, 2)),
    );
    let e_fold = period / -mu.ln();
    s.shows(
        "its e-folding time",
        &format!("e-folding time ≈ {} s", e_fold.round()),
    );
    // The seeded branch, down in ω, and the junction with the chain from P1.
    shows_points(
        &s,
        &[
            ("P4b.1", 4),
            ("P4b.2", 4),
            ("P4b.3", 4),
            ("P4b.4", 4),
            ("P4c.1", 4),
        ],
    );
    let (a, b) = (
        branch("P3c").points.last().unwrap(),
        &branch("P4b").points[0],
    );
    let gap = a
        .state
        .0
        .iter()
        .zip(&b.state.0)
        .map(|(x, y)| (x.1 - y.1).abs())
        .fold(0.0, f64::max);
    let dt = (a.period.unwrap() - b.period.unwrap()).abs();
    s.shows(
        "the two ends",
        &format!("differ by {:.1e} in state and {:.0e} s in period", gap, dt),
    );
    let junction = bif("P3c.2");
    assert_eq!(junction.kind, BifurcationType::DiscontinuousFold);
    s.shows("the junction", &format!("ω = {}", at("P3c.2", 10)));
    s.shows(
        "its corner miss",
        &format!("by {:.1e})", detail("P3c.2", "corner_miss")),
    );
    let q = junction.jump_path.as_ref().unwrap().crossings[0].q;
    s.shows("its crossing", &format!("+1 at q = {}", fixed(q, 3)));
    shows_points(&s, &[("P4c.2", 10), ("P4d.1", 10)]);
    // Past the fold, down to d.
    shows_points(
        &s,
        &[
            ("P4e.1", 4),
            ("P4e.2", 4),
            ("P4e.3", 4),
            ("P4e.4", 4),
            ("P4e.5", 4),
            ("P4e.6", 4),
            ("P4e.7", 10),
        ],
    );
    let end = extrapolated(&s, "P4f.1");
    // Located with the exact ω column (estimate 1.5e-9; 1.3e-8 with central differences).
    assert!(end.converged);
    s.shows(
        "from d",
        &format!(
            "{} from d ({},",
            sci(bif("d").omega - end.omega, 2),
            at("d", 10)
        ),
    );
    shows_points(&s, &[("P4a.4", 4), ("f", 4)]);
}

/// "Names of segments and points": the P4 family's table, and the jumps of the default
/// sweep matched to this Fig. 9.
#[test]
fn results_names_table_is_what_diagram_gives() {
    let s = Section::of("docs/results.md", "### Names of segments and points");
    s.names("stickwhirl diagram --figure 9");
    for label in ["P4a", "P4b", "P4c", "P4d", "P4e", "P4f"] {
        let b = branch(label);
        let (first, last) = (&b.points[0], b.points.last().unwrap());
        let row = format!(
            "| {label} | {} → {}",
            fixed(first.omega, 5),
            fixed(last.omega, 5)
        );
        s.shows(&format!("{label}'s range"), &row);
        let inside = &b.points[1..b.points.len() - 1];
        let stability = match (
            inside.iter().all(|p| p.stable),
            inside.iter().any(|p| p.stable),
        ) {
            (true, _) => "stable",
            (false, false) => "unstable",
            _ => "mixed",
        };
        let text = s.text();
        let shown = text[text.find(&row).unwrap()..]
            .split('|')
            .nth(3)
            .unwrap()
            .trim();
        assert_eq!(shown, stability, "{label}'s stability");
    }
    s.shows(
        "P4b's fold",
        &format!("over the fold at {}", at("P4b.1", 5)),
    );
    let out = matched_sweep();
    let matched: Vec<(&str, String)> = out
        .jumps
        .iter()
        .filter_map(|j| {
            j.bifurcation
                .as_ref()
                .map(|b| (b.label.as_str(), fixed(b.omega, 4)))
        })
        .collect();
    assert_eq!(
        matched,
        [("P2.2", at("P2.2", 4)), ("d", at("d", 4))],
        "the default sweep's matched jumps"
    );
    s.shows(
        "the up-jump out of P2",
        &format!(
            "P2.2 (the discontinuous flip at the wall, {})",
            at("P2.2", 4)
        ),
    );
    s.shows("P4d's fold", &format!("fold at {}", at("P4d.1", 4)));
}

/// The default sweep matched to this Fig. 9, as `stickwhirl sweep` matches it.
fn matched_sweep() -> &'static Sweep {
    static SWEEP: OnceLock<Sweep> = OnceLock::new();
    SWEEP.get_or_init(|| {
        let mut out = default_sweep().clone();
        out.match_to(&[&fig9().1], r_c());
        out
    })
}

/// The Appendix C row of "Other parameter sets": the default sweep's steps on a branch.
#[test]
fn results_default_sweep_steps_on_a_branch_are_what_sweep_gives() {
    let s = Section::of("docs/results.md", "### Other parameter sets");
    let out = matched_sweep();
    let on = out.steps.iter().filter(|p| p.branch.is_some()).count();
    s.shows(
        "the default sweep's steps on a branch",
        &format!("| Appendix C (default) | {on} of {} |", out.steps.len()),
    );
    // The steps on no branch, as runs of consecutive steps per direction.
    for (d, word) in [(Direction::Up, "up"), (Direction::Down, "down")] {
        let mut runs: Vec<(f64, f64)> = Vec::new();
        let mut last_on = true;
        for p in out.steps.iter().filter(|p| p.direction == d) {
            match (p.branch.is_none(), last_on, runs.last_mut()) {
                (true, false, Some(run)) => run.1 = p.omega,
                (true, _, _) => runs.push((p.omega, p.omega)),
                _ => {}
            }
            last_on = p.branch.is_some();
        }
        for (a, b) in runs {
            let shown = if a == b {
                format!("({} {word})", fixed(a, 2))
            } else {
                format!("({}–{} {word})", fixed(a.min(b), 2), fixed(a.max(b), 2))
            };
            s.shows("a run of steps on no branch", &shown);
        }
    }
}

/// The diagram column of "What the model does", and the loop against the rig.
#[test]
fn results_loop_against_the_diagram_is_what_diagram_gives() {
    let s = Section::of("docs/results.md", "### What the model does");
    s.shows(
        "P1's Neimark–Sacker point",
        &format!("P1a.3 at {}", at("P1a.3", 4)),
    );
    s.shows("d", &format!("(E3–E4) at {}", at("d", 4)));
    s.shows("P2's flip", &format!("at the wall ({})", at("P2.2", 4)));
    let (d, ns) = (bif("d").omega, bif("P1a.3").omega);
    s.shows(
        "the loop's proportion",
        &format!(
            "at {} of its up-jump ({} / {})",
            fixed(d / ns, 2),
            fixed(d, 4),
            fixed(ns, 3)
        ),
    );
}
