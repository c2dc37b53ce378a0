//! A [`Figure`] as SVG: ω on the horizontal axis, the branch measure (r for equilibria,
//! max r for periodic solutions) on the vertical one; stable parts solid, unstable dashed;
//! bifurcation points marked by kind (a shape, so that it reads in grey scale) and labelled
//! as in the paper, with the labels laid out so that none covers another, a marker or an
//! axis ([`super::labels`]). Labels that find no room are numbered and listed in a key,
//! written as a second SVG beside the figure.

use super::annotate::{Named, draw_labels, finish, titled};
use super::axes::{axes, plot_area};
use super::key::KeyRow;
use super::labels::{Layout, Request};
use super::legend::{Marker, legend_height, legend_strip};
use super::style::FigureStyle;
use super::text::Rect;
use super::{PlotError, Written};
use crate::diagram::{BifurcationType, BranchData, Figure, SolutionKind, YAxis};
use plotters::prelude::*;
use std::path::Path;

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

/// Pieces of equal stability of a branch, as polylines.
fn runs(b: &BranchData, y: YAxis) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for p in &b.points {
        let xy = (p.omega, y.of(p));
        match out.last_mut() {
            Some((s, pts)) if *s == p.stable => pts.push(xy),
            Some((_, pts)) => {
                let joint = *pts.last().expect("non-empty");
                out.push((p.stable, vec![joint, xy]));
            }
            None => out.push((p.stable, vec![xy])),
        }
    }
    out
}

/// The parts of a polyline inside the window.
fn clip(pts: Vec<(f64, f64)>, inside: &impl Fn((f64, f64)) -> bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for p in pts {
        if inside(p) {
            out.last_mut().expect("non-empty").push(p);
        } else if !out.last().expect("non-empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| r.len() > 1);
    out
}

/// The marker of a bifurcation kind.
pub fn marker_of(kind: BifurcationType) -> Marker {
    match kind {
        BifurcationType::Boundary => Marker::Boundary,
        k if k.is_discontinuous() => Marker::Discontinuous,
        _ => Marker::Smooth,
    }
}

/// Names of the vertical axis in the paper's symbols, longest first.
fn y_labels(fig: &Figure) -> Vec<&'static str> {
    let periodic = fig
        .branches
        .iter()
        .any(|b| b.kind == SolutionKind::Periodic);
    match (fig.y_axis, periodic) {
        (YAxis::WMin, _) => vec!["min ϕ̇ [rad/s]"],
        (YAxis::Radius, false) => vec!["r [m]"],
        (YAxis::Radius, true) => vec![
            "r (equilibria), max r (periodic solutions) [m]",
            "r, max r [m]",
        ],
    }
}

/// The window [ω0, ω1, y0, y1] drawn: the figure's own, else all its points with 5 %
/// margins.
fn window(fig: &Figure) -> [f64; 4] {
    if let Some(w) = fig.window {
        return w;
    }
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in fig.branches.iter().flat_map(|b| &b.points) {
        let y = fig.y_axis.of(p);
        (x0, x1, y0, y1) = (x0.min(p.omega), x1.max(p.omega), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        return [0.0, 1.0, 0.0, 1.0];
    }
    let pad = |a: f64, b: f64| ((b - a) * 0.05).max(1e-6);
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    [x0 - px, x1 + px, y0 - py, y1 + py]
}

/// Write the figure as SVG at `style`'s size; when some labels had to be numbered, their
/// key goes beside it (`NAME-key.svg`).
pub fn figure_svg(fig: &Figure, path: &Path, style: &FigureStyle) -> Result<Written, PlotError> {
    let mut svg = String::new();
    let rows = draw(fig, style, &mut svg).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    style.write(&svg, path)?;
    let title = format!("Fig. {}: the numbered points", fig.figure);
    finish(
        path,
        &title,
        y_labels(fig)[y_labels(fig).len() - 1],
        rows,
        style,
    )
}

fn draw(
    fig: &Figure,
    style: &FigureStyle,
    svg: &mut String,
) -> Result<Vec<KeyRow>, Box<dyn std::error::Error>> {
    let px = style.pixels();
    let f = style.font_px();
    let full = SVGBackend::with_string(svg, px).into_drawing_area();
    full.fill(&WHITE)?;
    let title = format!("Fig. {} — {}", fig.figure, fig.title);
    let root = titled(&full, style, &title)?;
    let items = legend_items();
    let (strip, body) = root.split_vertically(legend_height(&items, style, px.0 as f64));
    legend_strip(&strip, style, &items)?;
    let [x0, x1, y0, y1] = window(fig);
    let inside = |(x, y): (f64, f64)| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    let mut chart = axes(&body, style, x0..x1, y0..y1, "ω [rad/s]", &y_labels(fig))?;
    for (k, b) in fig.branches.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        for (stable, pts) in runs(b, fig.y_axis)
            .into_iter()
            .flat_map(|(s, pts)| clip(pts, &inside).into_iter().map(move |p| (s, p)))
        {
            if stable {
                chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(pts, 5, 3, color.stroke_width(1)))?;
            }
        }
    }
    let area = plot_area(&chart);
    let to_px = |x: f64, y: f64| {
        let (u, v) = chart.backend_coord(&(x, y));
        (u as f64, v as f64)
    };
    let radius = (0.3 * f).max(3.0);
    let shown: Vec<_> = fig
        .bifurcations
        .iter()
        .filter(|b| inside((b.omega, b.y)))
        .collect();
    let markers: Vec<Rect> = shown
        .iter()
        .map(|b| {
            let (u, v) = to_px(b.omega, b.y);
            Rect::around(u, v, radius + 1.0)
        })
        .collect();
    for b in &shown {
        let (u, v) = to_px(b.omega, b.y);
        marker_of(b.kind).draw(&full, (u, v), radius)?;
    }
    let mut requests: Vec<Request> = shown
        .iter()
        .map(|b| Request {
            text: b.label.clone(),
            anchors: vec![to_px(b.omega, b.y)],
            marker: radius + 1.0,
            omega: b.omega,
        })
        .collect();
    let branch_omega: Vec<f64> = fig
        .branches
        .iter()
        .map(|b| b.points.first().map_or(0.0, |p| p.omega))
        .collect();
    let branch_requests: Vec<(usize, Request)> = fig
        .branches
        .iter()
        .enumerate()
        .filter_map(|(k, b)| {
            let pts: Vec<(f64, f64)> = b
                .points
                .iter()
                .map(|p| (p.omega, fig.y_axis.of(p)))
                .filter(|&p| inside(p))
                .map(|(x, y)| to_px(x, y))
                .collect();
            (!pts.is_empty()).then(|| {
                (
                    k,
                    Request {
                        text: b.label.clone(),
                        anchors: along(&pts),
                        marker: 0.0,
                        omega: branch_omega[k],
                    },
                )
            })
        })
        .collect();
    requests.extend(branch_requests.iter().map(|(_, r)| r.clone()));
    let mut named: Vec<Named> = shown
        .iter()
        .map(|b| (b.label.clone(), yaml_name(b.kind), b.omega, b.y, BLACK))
        .collect();
    named.extend(branch_requests.iter().map(|(k, _)| {
        let b = &fig.branches[*k];
        let p = &b.points[b.points.len() / 2];
        let what = format!("branch ({})", b.mode);
        (
            b.label.clone(),
            what,
            p.omega,
            fig.y_axis.of(p),
            PALETTE[k % PALETTE.len()],
        )
    }));
    let outcomes = Layout::new(area, f, markers).place_all(&requests);
    let rows = draw_labels(&full, style, &outcomes, named)?;
    full.present()?;
    Ok(rows)
}

/// The kind's name as the YAML writes it (`discontinuous_fold`, …).
fn yaml_name(kind: BifurcationType) -> String {
    yaml_serde::to_string(&kind)
        .unwrap_or_default()
        .trim()
        .to_string()
}

/// Up to nine points of a polyline, the middle first and then outwards, for a branch label.
pub(super) fn along(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let n = pts.len();
    let mut out = Vec::new();
    for k in [4, 3, 5, 2, 6, 1, 7, 0, 8] {
        let i = ((k * 2 + 1) * n / 18).min(n - 1);
        if !out.contains(&pts[i]) {
            out.push(pts[i]);
        }
    }
    out
}

/// The legend of a diagram: line styles for stability, marker shapes for kinds.
fn legend_items() -> Vec<(super::legend::Symbol, &'static str)> {
    use super::legend::Symbol;
    vec![
        (Symbol::Solid, "stable"),
        (Symbol::Dashed, "unstable"),
        (Symbol::Marker(Marker::Smooth), "smooth bifurcation"),
        (
            Symbol::Marker(Marker::Discontinuous),
            "discontinuous bifurcation",
        ),
        (Symbol::Marker(Marker::Boundary), "boundary point"),
    ]
}
