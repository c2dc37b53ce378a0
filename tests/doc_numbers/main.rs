//! Every number README and docs/ show comes from a command they name; these tests run
//! those commands and fail when a shown number drifts from what the code computes (issue
//! 11). README's worked examples are re-run by tests/readme.rs; here:
//!
//! * docs/results.md's Fig. 6 block is `stickwhirl diagram --figure 6`, and its table of
//!   closed forms against the continuation is `stickwhirl check`, row by row;
//! * README's results table: the points of Figs. 6 and 8 are those the diagrams print;
//! * the numbers of Figs. 7 and 8 in docs/results.md (this file), of `simulate`
//!   (`simulate.rs`), of the sweeps and README's sweep rows (`sweep.rs`), and of Fig. 9 in
//!   README, docs/results.md and docs/numerics.md (`fig9.rs`): each computed value, printed
//!   to the digits the doc shows, must stand in the doc section that shows it
//!   (`support::Section`).
//!
//! One Fig. 9 (about 16 s of CPU in release) and one default sweep are shared by all the
//! tests that need them. The sweeps at steps 0.01 and 0.02 take most of another minute, so
//! those two tests are ignored in CI and run by hand:
//! `cargo test --release --test doc_numbers -- --ignored`.

mod fig9;
mod simulate;
mod support;
mod sweep;

use support::{read, run};

/// Every shown line is printed, in order; `[…]` lines are gaps, a line ending in `[…]`
/// matches a printed line that starts with what precedes it.
fn shown_in(shown: &[String], printed: &str) -> Result<(), String> {
    let mut lines = printed.lines();
    for want in shown.iter().map(|l| l.trim_end()) {
        if want.starts_with('[') && want.ends_with(']') || want.is_empty() {
            continue;
        }
        let head = want.strip_suffix("[…]").map(str::trim_end);
        let found = lines.by_ref().any(|got| match head {
            Some(h) => got.trim_end().starts_with(h),
            None => got.trim_end() == want,
        });
        if !found {
            return Err(format!("shown but not printed (in this order): {want:?}"));
        }
    }
    Ok(())
}

/// The ```text block after `marker` in `doc`.
fn block_after(doc: &str, marker: &str) -> Vec<String> {
    let text = read(doc);
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("{doc}: {marker:?}"));
    let rest = &text[at..];
    let start = rest.find("```text\n").unwrap() + "```text\n".len();
    let end = start + rest[start..].find("```").unwrap();
    rest[start..end].lines().map(str::to_string).collect()
}

#[test]
fn results_fig6_block_is_what_diagram_prints() {
    let shown = block_after("docs/results.md", "Fig. 6 (`stickwhirl diagram --figure 6`");
    let dir = tempfile::tempdir().unwrap();
    let args: Vec<String> = ["diagram", "--figure", "6"].map(String::from).to_vec();
    let printed = run(&args, dir.path());
    shown_in(&shown, &printed).unwrap_or_else(|e| panic!("docs/results.md Fig. 6: {e}"));
}

/// The rows of `stickwhirl check`: key, closed form, continuation, rel. diff, order, result.
fn check_rows(printed: &str) -> Vec<Vec<String>> {
    printed
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().take(6).map(str::to_string).collect())
        .filter(|r: &Vec<String>| r.len() == 6 && (r[5] == "pass" || r[5] == "fail"))
        .collect()
}

#[test]
fn results_check_table_is_what_check_prints() {
    let dir = tempfile::tempdir().unwrap();
    let printed = run(&["check".to_string()], dir.path());
    let rows = check_rows(&printed);
    let doc = read("docs/results.md");
    let table: Vec<Vec<String>> = doc
        .lines()
        .skip_while(|l| !l.starts_with("| key | closed form | continuation"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .take(6)
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect();
    assert!(table.len() >= 10, "{table:?}");
    for r in &rows {
        assert!(
            table.iter().any(|t| t[0] == r[0]),
            "docs/results.md lacks check's row {}",
            r[0]
        );
    }
    for row in &table {
        let got = rows
            .iter()
            .find(|r| r[0] == row[0])
            .unwrap_or_else(|| panic!("check prints no row {}:\n{printed}", row[0]));
        assert_eq!(got, row, "docs/results.md's check row {} drifted", row[0]);
    }
}

/// A README results row holds `value`, and the command prints it.
pub(crate) fn row_and_output(readme: &str, row: &str, value: &str, printed: &str) {
    let line = readme
        .lines()
        .find(|l| l.starts_with(&format!("| {row}")))
        .unwrap_or_else(|| panic!("README has no results row {row:?}"));
    assert!(line.contains(value), "README row {row:?} lacks {value}");
    assert!(
        printed.contains(value),
        "the command does not print {value}:\n{printed}"
    );
}

#[test]
fn readme_results_of_figs_6_and_8_are_what_diagram_prints() {
    let readme = read("README.md");
    let dir = tempfile::tempdir().unwrap();
    let fig = |n: &str| run(&["diagram", "--figure", n].map(String::from), dir.path());
    let (six, eight) = (fig("6"), fig("8"));
    row_and_output(&readme, "Fig. 6: pitchfork c", "2.5298221281", &six);
    row_and_output(
        &readme,
        "Fig. 6: discontinuous fold f",
        "2.6532998323",
        &six,
    );
    // d: README rounds to five digits what the table prints to ten.
    let d = format!("{:.5}", bifurcation_omega(&six, "d"));
    row_and_output(&readme, "Fig. 6: discontinuous fold d", &d, &d);
    row_and_output(
        &readme,
        "Fig. 8: E1 totally unstable",
        "2.5403132056",
        &eight,
    );
    // d's stiff-wall limit: `check` continues d at k_b = 1e4 (its numerical column) and
    // `analytics` gives (7.26)'s root; README rounds both to five digits.
    let check = check_rows(&run(&["check".to_string()], dir.path()));
    let at_1e4: f64 = check.iter().find(|r| r[0] == "omega_d").unwrap()[2]
        .parse()
        .unwrap();
    let analytics = run(&["analytics".to_string()], dir.path());
    let limit: f64 = analytics
        .lines()
        .find_map(|l| l.trim().strip_prefix("omega_d "))
        .and_then(|r| r.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    for v in [at_1e4, limit] {
        let shown = format!("{v:.5}");
        row_and_output(&readme, "Fig. 6: discontinuous fold d", &shown, &shown);
    }
}

/// ω of the bifurcation `label` in a printed bifurcation table (label, type, ω, …).
pub(crate) fn bifurcation_omega(printed: &str, label: &str) -> f64 {
    printed
        .lines()
        .skip_while(|l| !l.starts_with("bifurcations:"))
        .find_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.first() == Some(&label)).then(|| w[2].parse().unwrap())
        })
        .unwrap_or_else(|| panic!("no bifurcation {label}:\n{printed}"))
}

/// The comparisons can fail: a number one digit off, or a line out of order, is caught.
#[test]
fn a_drifted_number_is_caught() {
    let printed = "c      pitchfork            2.5298221281  e1\nd      x  0.4265379010\n";
    let ok = |l: &[&str]| {
        shown_in(
            &l.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
            printed,
        )
    };
    assert!(ok(&["c      pitchfork            2.5298221281  e1"]).is_ok());
    assert!(ok(&["c      pitchfork            2.5298221282  e1"]).is_err());
    assert!(
        ok(&[
            "d      x  0.4265379010",
            "c      pitchfork            2.5298221281  e1"
        ])
        .is_err()
    );
    assert!(ok(&["c      pitchfork [...]", "[…]"]).is_err());
    assert!(ok(&["c      pitchfork […]"]).is_ok());
}

/// docs/results.md's numbers of Figs. 7 and 8 (a second of CPU; Fig. 9's are in `fig9`).
#[test]
fn results_figs_7_and_8_are_what_diagram_gives() {
    use stickwhirl::diagram::Figure;
    use support::{Section, fixed, run_str, yaml};
    let s = Section::of("docs/results.md", "## Bifurcation diagrams");
    s.names("stickwhirl diagram --figure 7");
    s.names("stickwhirl diagram --figure 8");
    let dir = tempfile::tempdir().unwrap();
    let fig = |n: &str| -> Figure {
        let file = format!("f{n}.yaml");
        run_str(&["diagram", "--figure", n, "--yaml", &file], dir.path());
        yaml(dir.path(), &file)
    };
    let (seven, eight) = (fig("7"), fig("8"));
    let bif = |f: &Figure, label: &str| {
        f.bifurcations
            .iter()
            .find(|b| b.label == label)
            .unwrap()
            .clone()
    };
    let hopf = bif(&eight, "H1");
    let detail = |name: &str| hopf.details.0.iter().find(|(k, _)| k == name).unwrap().1;
    s.shows("the Hopf point", &format!("ω = {}", fixed(hopf.omega, 10)));
    s.shows(
        "its frequency",
        &format!("frequency {}", fixed(detail("frequency"), 5)),
    );
    let l1 = detail("first_lyapunov_coefficient");
    assert!(l1 > 0.0);
    s.shows(
        "its Lyapunov coefficient",
        &format!("coefficient +{}", fixed(l1, 4)),
    );
    let (no_stick, stick_edge) = (bif(&seven, "p1.2"), bif(&seven, "p1.1"));
    s.shows(
        "p1's loss of the stick phase",
        &format!("ω = {}", fixed(no_stick.omega, 10)),
    );
    s.shows(
        "the edge of the backward slip",
        &format!("below ω = {}", fixed(stick_edge.omega, 10)),
    );
    s.shows(
        "the same, rounded",
        &format!("(ω − {})²", fixed(stick_edge.omega, 5)),
    );
    let classes = Section::of("docs/results.md", "## The hysteresis loop");
    classes.shows(
        "where P1 loses its stick phase",
        &format!("ω ≈ {}", fixed(no_stick.omega, 2)),
    );
}

/// The section lookups can fail: a number one digit off, or printed to other digits, is
/// not found; the docs' forms of numbers are what `fixed` and `sci` print.
#[test]
fn a_drifted_number_is_not_found_in_its_section() {
    use support::{Section, fixed, sci};
    assert_eq!(sci(7.732e-9, 2), "7.7·10⁻⁹");
    assert_eq!(sci(-1.194e-9, 2), "1.2·10⁻⁹");
    assert_eq!(sci(3.973e-3, 1), "4·10⁻³");
    assert_eq!(fixed(2.65329983228432, 10), "2.6532998323");
    let s = Section::from_text("a doc", "it gives ω = 2.6532998246 ±\n  7.7·10⁻⁹, and f");
    s.shows(
        "the end",
        &format!("ω = {} ± {}", fixed(2.65329982458, 10), sci(7.73e-9, 2)),
    );
    let fails = |shown: String| std::panic::catch_unwind(|| s.shows("x", &shown)).is_err();
    assert!(fails(fixed(2.65329982468, 10)));
    assert!(fails(format!("ω = {}", fixed(2.65329982458, 9))));
    assert!(fails(sci(7.83e-9, 2)));
}

/// docs/results.md's section on P1's Neimark–Sacker curve: its block is what `stickwhirl
/// curve --figure 9` prints, and the numbers of its prose (the fall of ω over the range,
/// the critical pair's angle and its distance to the 1:2 resonance) are those of the YAML.
#[test]
fn results_ns_curve_section_is_what_curve_prints() {
    let heading = "## P1's Neimark–Sacker curve in (ω, T0)";
    let shown = block_after("docs/results.md", heading);
    let dir = tempfile::tempdir().unwrap();
    let command = "curve --figure 9 --bifurcation P1a.3 --param T0 --from 0.1 --to 0.4";
    let args: Vec<String> = format!("{command} --yaml ns.yaml")
        .split(' ')
        .map(String::from)
        .collect();
    let printed = support::run_as_given(&args, dir.path());
    shown_in(&shown, &printed).unwrap_or_else(|e| panic!("docs/results.md NS curve: {e}"));
    let doc: yaml_serde::Value = support::yaml(dir.path(), "ns.yaml");
    let points = doc["points"].as_sequence().unwrap();
    let theta: Vec<f64> = points
        .iter()
        .map(|q| q["tests"]["resonance_1_1"].as_f64().unwrap())
        .collect();
    let (lo, hi) = theta
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let fall = points[0]["omega"].as_f64().unwrap() - doc["omega_at_to"].as_f64().unwrap();
    let section = support::Section::of("docs/results.md", heading);
    section.names(&format!("stickwhirl {command}"));
    let pi = std::f64::consts::PI;
    section.shows(
        "the fall of ω",
        &format!("ω falls by {} rad/s", support::fixed(fall, 3)),
    );
    section.shows(
        "the angle's range",
        &format!(
            "from {} down to {} rad",
            support::fixed(hi, 2),
            support::fixed(lo, 2)
        ),
    );
    section.shows(
        "π − θ",
        &format!(
            "π − θ from {} to {}",
            support::fixed(pi - hi, 2),
            support::fixed(pi - lo, 2)
        ),
    );
    let stick = &doc["codim2_points"][0];
    assert_eq!(stick["kind"].as_str(), Some("stick_loss"));
    section.shows(
        "the stick-loss point",
        &format!(
            "At T0 = {} the curve meets",
            support::fixed(stick["T0"].as_f64().unwrap(), 10)
        ),
    );
}
