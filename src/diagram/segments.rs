//! The segments of a periodic branch and the names of its located points (issue 10).
//!
//! One continued branch — a continuation run, or two run both ways from one start — is
//! drawn as segments. It is cut where its family (the paper's name by event structure:
//! P2 … P6, or a doubled family P4x2) or its stability changes, and always at a located
//! point: where the change is a located bifurcation, that point ends one segment and
//! starts the next; at a change of event structure both located sides are kept, the old
//! side ending the old segment and starting the new one ahead of the new side.
//!
//! Each located point takes the label of the segment it lies on (`P4b.1`, numbered along
//! the branch), or of the first of the two segments it joins, whose labels its `branch`
//! then names (`P4b → P4c`). Segment letters run per family over the whole figure, so
//! that labels are unique in a diagram; [`name_segments`] drops the letter of a family
//! that has one segment only (P2, as the paper names it).

use super::periodic_branches::{located_points, periodic_points};
use super::{Bifurcation, BranchData, Figure, PointData, SolutionKind};
use crate::continuation::periodic::Periodic;
use crate::continuation::{Branch, Change, Point};
use crate::dynamics::Filippov;
use crate::model::Form;

/// The continuation runs that make one branch.
#[derive(Clone, Copy)]
pub enum Runs<'a> {
    /// One run, in its own direction.
    One(&'a Branch),
    /// Two runs from one start: `down` is drawn reversed, then `up` (their common start
    /// once).
    BothWays { down: &'a Branch, up: &'a Branch },
}

impl<'a> Runs<'a> {
    fn list(self) -> Vec<&'a Branch> {
        match self {
            Runs::One(b) => vec![b],
            Runs::BothWays { down, up } => vec![down, up],
        }
    }
}

/// Which point of a located change an entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// An ordinary continuation point: point `index` of run `run`.
    Step { run: usize, index: usize },
    /// The located point of detection `detection` (numbered over all runs).
    Located { detection: usize },
    /// The old side of a located change of event structure.
    Before { detection: usize },
}

/// The points of one run in its order, each with its role: after every continuation point
/// the changes located after it (not the region boundaries, where the run ends), a change
/// of event structure with its old side first.
fn entries(b: &Branch, run: usize, first_detection: usize) -> Vec<(Point, Role)> {
    let mut out = Vec::with_capacity(b.points.len() + 2 * b.detections.len());
    for (index, p) in b.points.iter().enumerate() {
        out.push((p.clone(), Role::Step { run, index }));
        for (k, d) in b.detections.iter().enumerate() {
            if d.after_index != index || matches!(d.change, Change::Boundary(_)) {
                continue;
            }
            let detection = first_detection + k;
            if d.change == Change::Signature
                && let Some(before) = &d.before
            {
                out.push((before.clone(), Role::Before { detection }));
            }
            out.push((d.point.clone(), Role::Located { detection }));
        }
    }
    out
}

/// The entries of all runs along the branch: a run drawn reversed comes first, and the
/// common start appears once.
fn all_entries(runs: Runs) -> Vec<(Point, Role)> {
    match runs {
        Runs::One(b) => entries(b, 0, 0),
        Runs::BothWays { down, up } => {
            let mut out: Vec<_> = entries(down, 0, 0).into_iter().rev().collect();
            out.extend(entries(up, 1, down.detections.len()).into_iter().skip(1));
            out
        }
    }
}

/// The points of `runs` along the branch as its segments are drawn: the continuation
/// points with the located ones (both sides of a change of event structure) in between.
pub fn points_along(runs: Runs) -> Vec<Point> {
    all_entries(runs).into_iter().map(|(p, _)| p).collect()
}

/// Inclusive index ranges of the segments of `points`, cut where `key` changes, each with
/// the index of a point whose key is the segment's. Two consecutive segments share one
/// point: the located point where the change is one, otherwise the last point before the
/// change (for a change of event structure, its old side).
fn cut<K: PartialEq>(keys: &[K], roles: &[Role]) -> Vec<(usize, usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..keys.len() {
        if keys[i] == keys[i - 1] {
            continue;
        }
        let located_here = matches!(roles[i], Role::Located { .. })
            && !matches!(
                (roles[i - 1], roles[i]),
                (Role::Before { detection: a }, Role::Located { detection: b }) if a == b
            );
        let shared = if located_here { i } else { i - 1 };
        out.push((start, shared, i - 1));
        start = shared;
    }
    if !keys.is_empty() {
        out.push((start, keys.len() - 1, keys.len() - 1));
    }
    out
}

/// `a`, `b`, …, `z`, `aa`, `ab`, …: the letter of the `i`-th segment of a family.
pub fn letters(mut i: usize) -> String {
    let mut s = Vec::new();
    loop {
        s.push(b'a' + (i % 26) as u8);
        if i < 26 {
            break;
        }
        i = i / 26 - 1;
    }
    s.reverse();
    String::from_utf8(s).unwrap_or_default()
}

/// The segments and located points of one periodic branch, added to `fig` with labels
/// unique in it (see the module docs) and handed to `watch` to be drawn; returns the labels
/// of its segments along the branch.
#[allow(clippy::too_many_arguments)]
pub fn add_periodic<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    runs: Runs,
    family: impl Fn(&PointData) -> String,
    mode: &str,
    y: impl Fn(&Point) -> f64,
    fig: &mut Figure,
    watch: &super::Watch,
) -> Vec<String> {
    let before = fig.branches.len();
    let labels = add_segments(problem, runs, family, mode, y, fig);
    watch.computed(&fig.branches[before..]);
    labels
}

fn add_segments<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    runs: Runs,
    family: impl Fn(&PointData) -> String,
    mode: &str,
    y: impl Fn(&Point) -> f64,
    fig: &mut Figure,
) -> Vec<String> {
    let (points, roles): (Vec<Point>, Vec<Role>) = all_entries(runs).into_iter().unzip();
    let data = periodic_points(problem, &points);
    let families: Vec<String> = data.iter().map(&family).collect();
    let keys: Vec<(&str, bool)> = families
        .iter()
        .zip(&data)
        .map(|(f, p)| (f.as_str(), p.stable))
        .collect();
    let ranges = cut(&keys, &roles);
    let stop = runs.list().last().map(|b| b.stop.clone());
    let mut labels = Vec::with_capacity(ranges.len());
    for &(a, b, k) in &ranges {
        let fam = &families[k];
        let label = format!("{fam}{}", letters(family_count(fig, fam)));
        fig.branches.push(BranchData {
            label: label.clone(),
            family: fam.clone(),
            kind: SolutionKind::Periodic,
            mode: mode.into(),
            stop: stop
                .clone()
                .unwrap_or(crate::continuation::StopReason::MaxSteps),
            points: data[a..=b].to_vec(),
        });
        labels.push(label);
    }
    place_points(problem, runs, &roles, &ranges, &labels, y, fig);
    labels
}

/// How many segments of `family` the figure has.
fn family_count(fig: &Figure, family: &str) -> usize {
    fig.branches.iter().filter(|b| b.family == family).count()
}

/// The located points of `runs` added to `fig`, each labelled after the segment it lies
/// on (the first of two it joins), numbered along the branch.
fn place_points<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    runs: Runs,
    roles: &[Role],
    ranges: &[(usize, usize, usize)],
    labels: &[String],
    y: impl Fn(&Point) -> f64,
    fig: &mut Figure,
) {
    let mut placed: Vec<(usize, usize, usize, Bifurcation)> = Vec::new();
    let mut first_detection = 0;
    for (run, b) in runs.list().into_iter().enumerate() {
        for (k, bif) in located_points(problem, b, &y) {
            let detection = first_detection + k;
            let d = &b.detections[k];
            let at: Vec<usize> = roles
                .iter()
                .enumerate()
                .filter(|(_, r)| match **r {
                    Role::Located { detection: x } | Role::Before { detection: x } => {
                        x == detection
                    }
                    // A region boundary ends its run after its last point.
                    Role::Step { run: r, index } => {
                        matches!(d.change, Change::Boundary(_))
                            && r == run
                            && index == d.after_index
                    }
                })
                .map(|(i, _)| i)
                .collect();
            let on: Vec<usize> = (0..ranges.len())
                .filter(|&s| at.iter().any(|&i| ranges[s].0 <= i && i <= ranges[s].1))
                .collect();
            let (Some(&first), Some(&last)) = (on.first(), on.last()) else {
                continue;
            };
            let position = at.iter().copied().max().unwrap_or(0);
            placed.push((position, first, last, bif));
        }
        first_detection += b.detections.len();
    }
    placed.sort_by_key(|p| p.0);
    let mut numbers = vec![0usize; labels.len()];
    for (_, first, last, mut bif) in placed {
        numbers[first] += 1;
        bif.label = format!("{}.{}", labels[first], numbers[first]);
        bif.branch = if first == last {
            labels[first].clone()
        } else {
            format!("{} → {}", labels[first], labels[last])
        };
        fig.bifurcations.push(bif);
    }
}

/// Final names: a family with one segment drops its letter (P2a → P2), the others keep
/// theirs in figure order; the labels and branch names of the located points follow.
/// Idempotent, so a figure can be named again after branches are added to it.
pub fn name_segments(fig: &mut Figure) {
    let mut renames: Vec<(String, String)> = Vec::new();
    let mut seen: Vec<(String, usize)> = Vec::new();
    let count = |fig: &Figure, f: &str| fig.branches.iter().filter(|b| b.family == f).count();
    let new_labels: Vec<Option<String>> = fig
        .branches
        .iter()
        .map(|b| {
            if b.family.is_empty() {
                return None;
            }
            let i = match seen.iter_mut().find(|(f, _)| *f == b.family) {
                Some((_, n)) => {
                    *n += 1;
                    *n - 1
                }
                None => {
                    seen.push((b.family.clone(), 1));
                    0
                }
            };
            Some(if count(fig, &b.family) == 1 {
                b.family.clone()
            } else {
                format!("{}{}", b.family, letters(i))
            })
        })
        .collect();
    for (b, new) in fig.branches.iter_mut().zip(new_labels) {
        if let Some(new) = new
            && new != b.label
        {
            renames.push((b.label.clone(), new.clone()));
            b.label = new;
        }
    }
    for bif in &mut fig.bifurcations {
        rename_references(bif, &renames);
    }
}

/// Add branches and their located points computed on a copy of `fig` (in parallel with
/// others): segments whose labels `fig` has meanwhile taken get the next free letters of
/// their families, and their points follow.
pub fn merge(fig: &mut Figure, branches: Vec<BranchData>, bifurcations: Vec<Bifurcation>) {
    let mut renames: Vec<(String, String)> = Vec::new();
    for mut b in branches {
        if fig.branches.iter().any(|x| x.label == b.label) {
            let new = format!("{}{}", b.family, letters(family_count(fig, &b.family)));
            renames.push((std::mem::replace(&mut b.label, new.clone()), new));
        }
        fig.branches.push(b);
    }
    for mut bif in bifurcations {
        rename_references(&mut bif, &renames);
        fig.bifurcations.push(bif);
    }
}

/// A located point's label and branch names after segments were renamed.
fn rename_references(bif: &mut Bifurcation, renames: &[(String, String)]) {
    let rename = |s: &str| {
        renames
            .iter()
            .find(|(old, _)| old == s)
            .map_or_else(|| s.to_string(), |(_, new)| new.clone())
    };
    if let Some((base, n)) = bif.label.rsplit_once('.') {
        bif.label = format!("{}.{n}", rename(base));
    }
    bif.branch = bif
        .branch
        .split(" → ")
        .map(rename)
        .collect::<Vec<_>>()
        .join(" → ");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters_run_a_to_z_then_aa() {
        let got: Vec<String> = [0, 1, 25, 26, 27, 51, 52].map(letters).to_vec();
        assert_eq!(got, ["a", "b", "z", "aa", "ab", "az", "ba"]);
    }

    #[test]
    fn segments_share_the_located_point_or_the_old_side() {
        let step = |index| Role::Step { run: 0, index };
        let located = |detection| Role::Located { detection };
        let before = |detection| Role::Before { detection };
        // A fold located at entry 2 whose own stability is already the new one: the
        // segments meet at the fold, not at the step before it.
        let roles = [step(0), step(1), located(0), step(2), step(3)];
        assert_eq!(
            cut(&[true, true, false, false, false], &roles),
            [(0, 2, 1), (2, 4, 4)]
        );
        // The same fold computed with the old stability: still the fold.
        assert_eq!(
            cut(&[true, true, true, false, false], &roles),
            [(0, 2, 2), (2, 4, 4)]
        );
        // A change of event structure with both sides kept: the old side ends the old
        // segment and starts the new one.
        let roles = [step(0), before(1), located(1), step(1)];
        assert_eq!(
            cut(&["P2", "P2", "P3", "P3"], &roles),
            [(0, 1, 1), (1, 3, 3)]
        );
        // An unlocated change (no located point there): the last point before it.
        let roles = [step(0), step(1), step(2)];
        assert_eq!(cut(&[1, 2, 2], &roles), [(0, 0, 0), (0, 2, 2)]);
        assert_eq!(cut::<u8>(&[], &[]), []);
    }
}
