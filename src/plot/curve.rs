//! The figure of a curve of bifurcations in two parameters: the curve in the (ω, p) plane
//! (ω across, as in the one-parameter diagrams), its codimension-2 points marked and named.

use super::annotate::titled;
use super::axes::axes;
use super::style::FigureStyle;
use crate::diagram::curve::Curve;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

const CURVE: RGBColor = RGBColor(31, 119, 180);
const POINT: RGBColor = RGBColor(214, 39, 40);

fn range(v: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad)..(hi + pad)
}

/// The usual short name of a codimension-2 point (GH generalised Hopf, BT
/// Bogdanov–Takens, CP cusp, LP a turn of the curve in p, wall: the curve leaves its piece;
/// on a Neimark–Sacker curve R1–R4 the strong resonances 1:1–1:4, stick: P1's stick phase
/// gained or lost).
pub fn codim2_short(name: &str) -> &str {
    match name {
        "generalised_hopf" => "GH",
        "bogdanov_takens" => "BT",
        "cusp" => "CP",
        "turning_point" => "LP",
        "boundary" => "wall",
        "resonance_1_1" => "R1",
        "resonance_1_2" => "R2",
        "resonance_1_3" => "R3",
        "resonance_1_4" => "R4",
        "stick_loss" => "stick",
        other => other,
    }
}

/// The SVG text of the curve's figure at `style`'s size, with its size in millimetres
/// (the caller writes it, atomically).
pub fn curve_svg(curve: &Curve, style: &FigureStyle) -> Result<String, String> {
    let mut svg = String::new();
    draw(curve, style, &mut svg).map_err(|e| e.to_string())?;
    Ok(style.in_millimetres(&svg))
}

fn draw(
    curve: &Curve,
    style: &FigureStyle,
    svg: &mut String,
) -> Result<(), Box<dyn std::error::Error>> {
    let full = SVGBackend::with_string(svg, style.pixels()).into_drawing_area();
    full.fill(&WHITE)?;
    let title = format!(
        "Fig. {}: the {} curve of {} in (ω, {}), {} → {}",
        curve.figure,
        curve.kind.name(),
        curve.label,
        curve.param,
        curve.from,
        curve.to
    );
    let root = titled(&full, style, &title)?;
    let omega_range = range(curve.points.iter().map(|q| q.omega));
    let p = range(curve.points.iter().map(|q| q.p));
    let mut c = axes(
        &root,
        style,
        omega_range.clone(),
        p,
        "rotary speed ω [rad/s]",
        &[curve.param],
    )?;
    c.draw_series(LineSeries::new(
        curve.points.iter().map(|q| (q.omega, q.p)),
        CURVE.stroke_width(2),
    ))?;
    let font = style.font(1.0).into_font().color(&BLACK);
    let middle = 0.5 * (omega_range.start + omega_range.end);
    for d in &curve.codim2 {
        c.draw_series(std::iter::once(Circle::new(
            (d.omega, d.p),
            (0.4 * style.font_px()) as i32,
            POINT.filled(),
        )))?;
        // Written on the side of the point towards the middle, so that it stays inside.
        let side = if d.omega > middle {
            HPos::Right
        } else {
            HPos::Left
        };
        let name = format!(" {} ", codim2_short(d.name));
        c.draw_series(std::iter::once(Text::new(
            name,
            (d.omega, d.p),
            font.clone().pos(Pos::new(side, VPos::Top)),
        )))?;
    }
    full.present()?;
    Ok(())
}
