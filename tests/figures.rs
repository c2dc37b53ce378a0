//! A figure test that looks: every SVG the project writes (Figs. 6–12, their keys, the
//! sweep, a simulation), parsed for the boxes of its texts and markers, and rendered with a
//! real renderer (`rsvg-convert`, Debian's librsvg2-bin).
//!
//! Text boxes are estimated from the font size with `stickwhirl::plot::text::char_em`, an
//! upper bound of DejaVu Sans' advance widths per character class (wide letters m, w, M, W:
//! 1 em; other lower case 0.68, upper case 0.8, digits 0.65, space 0.35, narrow
//! punctuation 0.4, brackets and signs 0.84, anything else 1 em), and a line from 0.93 em
//! above the baseline to 0.27 em below it. `the_width_estimate_bounds_the_ink_rsvg_draws`
//! checks that bound against the pixels rsvg-convert actually inks.

#[path = "common/handmade_sweep.rs"]
mod handmade_sweep;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::{Figure, compute_figure, fig9};
use stickwhirl::model::Params;
use stickwhirl::plot::text::{Rect, char_em};
use stickwhirl::plot::{FigureStyle, SimulationTrace, figure_svg, simulation_svg, sweep_svg};

/// Fig. 9, computed once per test binary (it costs seconds).
fn figure9() -> &'static Figure {
    static FIG: OnceLock<Figure> = OnceLock::new();
    FIG.get_or_init(|| compute_figure(9, &Params::leine2002(), 6.0, &Watch::default()).unwrap())
}

/// Every SVG the project writes, at the default size and at one column's width.
fn figures() -> &'static [PathBuf] {
    static FILES: OnceLock<Vec<PathBuf>> = OnceLock::new();
    FILES.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures");
        std::fs::create_dir_all(&dir).unwrap();
        let p = Params::leine2002();
        let fig = |n| compute_figure(n, &p, 6.0, &Watch::default()).unwrap();
        let f9 = figure9();
        let mut figs: Vec<Figure> = vec![fig(6), fig(7), fig(8)];
        figs.extend((10..=12).map(|n| fig9::zoom(f9.clone(), n)));
        figs.push(f9.clone());
        let column = FigureStyle::new(85.0, 70.0, 7.0).unwrap();
        let mut files = Vec::new();
        for f in &figs {
            let path = dir.join(format!("fig{}.svg", f.figure));
            files.extend(figure_svg(f, &path, &FigureStyle::default()).unwrap().files);
            let path = dir.join(format!("fig{}-column.svg", f.figure));
            files.extend(figure_svg(f, &path, &column).unwrap().files);
        }
        let path = dir.join("sweep.svg");
        let sweep = handmade_sweep::sweep();
        files.extend(
            sweep_svg(&sweep, Some(f9), &path, &FigureStyle::default())
                .unwrap()
                .files,
        );
        let path = dir.join("simulation.svg");
        files.extend(
            simulation_svg(&trace(), &path, &FigureStyle::default())
                .unwrap()
                .files,
        );
        files
    })
}

/// A whirling, contact-making trace (a circle grazing the wall) for the simulation figure.
fn trace() -> SimulationTrace {
    let t: Vec<f64> = (0..400).map(|k| k as f64 * 0.05).collect();
    SimulationTrace {
        title: "Full model at ω = 2.5 rad/s".into(),
        w: t.iter().map(|t| 2.5 + 0.8 * (1.3 * t).sin()).collect(),
        r: t.iter().map(|t| 1.0 - 0.05 * (0.7 * t).cos()).collect(),
        phi: t.iter().map(|t| 0.3 * (1.3 * t).cos()).collect(),
        clearance: 1.0,
        t,
    }
}

#[derive(Debug)]
struct Text {
    text: String,
    area: Rect,
}

/// The value of attribute `name` in a tag.
fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    Some(tag[i..].split('"').next()?.to_string())
}

fn num(tag: &str, name: &str) -> f64 {
    attr(tag, name).map_or(0.0, |v| v.trim_end_matches("px").parse().unwrap())
}

/// Every `<text>` of an SVG as written by plotters, with its estimated box.
fn texts(svg: &str) -> Vec<Text> {
    let mut out = Vec::new();
    for chunk in svg.split("<text").skip(1) {
        let (tag, rest) = chunk.split_once('>').unwrap();
        let content = rest.split("</text>").next().unwrap().trim();
        let text = content
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .replace("&amp;", "&");
        let size = num(tag, "font-size");
        let (x, y) = (num(tag, "x"), num(tag, "y"));
        let dy = attr(tag, "dy").unwrap_or_default();
        let shift = if let Some(em) = dy.strip_suffix("em") {
            em.parse::<f64>().unwrap() * size
        } else if let Some(ex) = dy.strip_suffix("ex") {
            // 1 ex of DejaVu Sans is 0.55 em.
            ex.parse::<f64>().unwrap() * 0.55 * size
        } else {
            0.0
        };
        let w: f64 = text.chars().map(char_em).sum::<f64>() * size;
        let x0 = match attr(tag, "text-anchor").as_deref() {
            Some("middle") => x - w / 2.0,
            Some("end") => x - w,
            _ => x,
        };
        let base = y + shift;
        let mut area = Rect::new(x0, base - 0.93 * size, x0 + w, base + 0.27 * size);
        if let Some(t) = attr(tag, "transform") {
            let deg: f64 = t
                .trim_start_matches("rotate(")
                .split(',')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            area = rotate(area, deg, (x, y));
        }
        out.push(Text { text, area });
    }
    out
}

/// The box of `r` rotated by a multiple of 90° about `c` (SVG: clockwise on screen).
fn rotate(r: Rect, deg: f64, c: (f64, f64)) -> Rect {
    let (s, co) = deg.to_radians().sin_cos();
    let turn = |x: f64, y: f64| {
        let (dx, dy) = (x - c.0, y - c.1);
        (c.0 + co * dx - s * dy, c.1 + s * dx + co * dy)
    };
    let (a, b) = (turn(r.x0, r.y0), turn(r.x1, r.y1));
    Rect::new(a.0, a.1, b.0, b.1)
}

/// The boxes of the markers: every circle and every small rectangle.
fn markers(svg: &str) -> Vec<Rect> {
    let mut out = Vec::new();
    for chunk in svg.split("<circle").skip(1) {
        let tag = chunk.split('>').next().unwrap();
        out.push(Rect::around(num(tag, "cx"), num(tag, "cy"), num(tag, "r")));
    }
    for chunk in svg.split("<rect").skip(1) {
        let tag = chunk.split('>').next().unwrap();
        let (w, h) = (num(tag, "width"), num(tag, "height"));
        if w <= 20.0 && h <= 20.0 {
            let (x, y) = (num(tag, "x"), num(tag, "y"));
            out.push(Rect::new(x, y, x + w, y + h));
        }
    }
    out
}

/// The picture's size in pixels, from its viewBox.
fn view_box(svg: &str) -> (f64, f64) {
    let tag = svg.split('>').next().unwrap();
    let v: Vec<f64> = attr(tag, "viewBox")
        .unwrap()
        .split(' ')
        .map(|s| s.parse().unwrap())
        .collect();
    (v[2], v[3])
}

#[test]
fn no_label_overlaps_another_or_a_marker_in_any_figure() {
    let mut failures = Vec::new();
    for path in figures() {
        let svg = std::fs::read_to_string(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy();
        let (w, h) = view_box(&svg);
        let page = Rect::new(0.0, 0.0, w, h);
        let (ts, ms) = (texts(&svg), markers(&svg));
        assert!(ts.len() > 3, "{name}: only {} texts", ts.len());
        for (i, a) in ts.iter().enumerate() {
            if !page.contains(&a.area) {
                failures.push(format!("{name}: `{}` leaves the picture", a.text));
            }
            for b in &ts[i + 1..] {
                if a.area.overlaps(&b.area) {
                    failures.push(format!("{name}: `{}` overlaps `{}`", a.text, b.text));
                }
            }
            for m in &ms {
                if a.area.overlaps(m) {
                    failures.push(format!("{name}: `{}` covers a marker at {m:?}", a.text));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every figure of a dense diagram names every bifurcation: by its label in the plot, or by
/// a number there and in the key.
#[test]
fn every_bifurcation_of_fig9_is_named_in_the_figure_or_its_key() {
    let dir = figures()[0].parent().unwrap().to_owned();
    let svg = std::fs::read_to_string(dir.join("fig9.svg")).unwrap();
    let key = std::fs::read_to_string(dir.join("fig9-key.svg")).unwrap_or_default();
    let named: Vec<String> = texts(&svg)
        .into_iter()
        .chain(texts(&key))
        .map(|t| t.text)
        .collect();
    for b in &figure9().bifurcations {
        assert!(named.contains(&b.label), "{} is not named", b.label);
    }
}

/// rsvg-convert, installed with apt-get when it is missing and this runs as root; `None`
/// (the caller skips with a message) when it cannot be had.
fn rsvg() -> Option<&'static str> {
    static FOUND: OnceLock<bool> = OnceLock::new();
    let have = || {
        Command::new("rsvg-convert")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let ok = *FOUND.get_or_init(|| {
        if have() {
            return true;
        }
        let root = Command::new("id")
            .arg("-u")
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
        if root {
            let apt = |args: &[&str]| Command::new("apt-get").args(args).status();
            let install = ["install", "-y", "-qq", "librsvg2-bin"];
            if !apt(&install).is_ok_and(|s| s.success()) {
                let _ = apt(&["update", "-qq"]);
                let _ = apt(&install);
            }
        }
        have()
    });
    if !ok {
        eprintln!(
            "skipped: rsvg-convert is not installed and could not be (apt-get install librsvg2-bin)"
        );
    }
    ok.then_some("rsvg-convert")
}

/// The picture rsvg-convert makes of an SVG: width, height and 8-bit grey values.
fn render(svg: &Path) -> (usize, usize, Vec<u8>) {
    let png = svg.with_extension("png");
    let out = Command::new(rsvg().unwrap())
        .args(["--background-color", "white", "-o"])
        .arg(&png)
        .arg(svg)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let grey = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| {
            let (r, g, b) = (p[0] as u32, p[1 % channels] as u32, p[2 % channels] as u32);
            ((r + g + b) / 3) as u8
        })
        .collect();
    (info.width as usize, info.height as usize, grey)
}

/// The box of the pixels darker than white.
fn ink((w, h, px): &(usize, usize, Vec<u8>)) -> Option<Rect> {
    let mut r: Option<Rect> = None;
    for y in 0..*h {
        for x in 0..*w {
            if px[y * w + x] < 250 {
                let p = Rect::new(x as f64, y as f64, x as f64 + 1.0, y as f64 + 1.0);
                r = Some(r.map_or(p, |q| {
                    Rect::new(
                        q.x0.min(p.x0),
                        q.y0.min(p.y0),
                        q.x1.max(p.x1),
                        q.y1.max(p.y1),
                    )
                }));
            }
        }
    }
    r
}

#[test]
fn the_width_estimate_bounds_the_ink_rsvg_draws() {
    if rsvg().is_none() {
        return;
    }
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("glyphs");
    std::fs::create_dir_all(&dir).unwrap();
    let samples = [
        "P5x2.8",
        "WWMMmmww",
        "discontinuous bifurcation",
        "ω [rad/s]",
        "r (equilibria), max r (periodic solutions) [m]",
        "0123456789",
        "ϕ̇ [rad/s]",
        "▲ backward_rolling_whirl (d)",
        "Fig. 9 — Stick-slip Whirl Model",
        "E2b P4x2.1 f c d H1 ABCDEFGHIJKLMNOPQRSTUVWXYZ",
    ];
    for (k, s) in samples.iter().enumerate() {
        let size = 12.0;
        let svg = format!(
            "<svg width=\"900\" height=\"60\" viewBox=\"0 0 900 60\" xmlns=\"http://www.w3.org/2000/svg\">\n<text x=\"20\" y=\"20\" dy=\"0.76em\" text-anchor=\"start\" font-family=\"sans-serif\" font-size=\"{size}\">\n{s}\n</text>\n</svg>\n"
        );
        let path = dir.join(format!("sample{k}.svg"));
        std::fs::write(&path, &svg).unwrap();
        let estimate = texts(&svg).pop().unwrap().area;
        let drawn = ink(&render(&path)).expect("the text is drawn");
        // One pixel of antialiasing on each side.
        assert!(
            estimate.grown(1.0).contains(&drawn),
            "`{s}`: ink {drawn:?} outside the estimate {estimate:?}"
        );
        // And the estimate is a bound, not a blanket: the ink fills most of its width.
        assert!(
            drawn.width() > 0.55 * estimate.width(),
            "`{s}`: ink {drawn:?} much narrower than the estimate {estimate:?}"
        );
    }
}

#[test]
fn every_figure_renders_with_its_plot_area_inside_the_picture() {
    if rsvg().is_none() {
        return;
    }
    for path in figures() {
        let name = path.file_name().unwrap().to_string_lossy();
        let svg = std::fs::read_to_string(path).unwrap();
        let (w, h) = view_box(&svg);
        let picture = render(path);
        let (pw, ph, px) = &picture;
        // Drawn at its size in mm at 96 px per inch: the viewBox's pixels.
        assert!(
            (*pw as f64 - w).abs() <= 1.0 && (*ph as f64 - h).abs() <= 1.0,
            "{name}: {pw}×{ph} px for a {w}×{h} viewBox"
        );
        let dark = px.iter().filter(|&&v| v < 128).count();
        assert!(
            dark > pw * ph / 500,
            "{name}: nearly blank ({dark} dark pixels)"
        );
        let drawn = ink(&picture).unwrap();
        // Nothing is cut at the picture's edge.
        assert!(
            drawn.x0 >= 1.0 && drawn.y0 >= 1.0 && drawn.x1 <= w - 1.0 && drawn.y1 <= h - 1.0,
            "{name}: ink reaches the edge: {drawn:?} in {w}×{h}"
        );
        if name.ends_with("-key.svg") {
            continue;
        }
        // The plot area — the box of the axis lines and curves — lies inside the picture
        // and is inked.
        let area = lines_box(&svg).expect("the figure has lines");
        assert!(
            Rect::new(0.0, 0.0, w, h).contains(&area) && area.width() > w / 4.0,
            "{name}: plot area {area:?} in {w}×{h}"
        );
        let inside = (area.y0 as usize..area.y1 as usize)
            .flat_map(|y| (area.x0 as usize..area.x1 as usize).map(move |x| (x, y)))
            .filter(|&(x, y)| px[y * pw + x] < 128)
            .count();
        assert!(inside > 100, "{name}: the plot area is empty");
    }
}

/// The box of every point of the lines and polylines of an SVG (none in a key: `None`).
fn lines_box(svg: &str) -> Option<Rect> {
    let mut pts = Vec::new();
    for chunk in svg.split("<polyline").skip(1) {
        let tag = chunk.split('>').next().unwrap();
        for p in attr(tag, "points").unwrap().split_whitespace() {
            let (x, y) = p.split_once(',').unwrap();
            pts.push((x.parse::<f64>().unwrap(), y.parse::<f64>().unwrap()));
        }
    }
    for chunk in svg.split("<line").skip(1) {
        let tag = chunk.split('>').next().unwrap();
        pts.push((num(tag, "x1"), num(tag, "y1")));
        pts.push((num(tag, "x2"), num(tag, "y2")));
    }
    let first = *pts.first()?;
    Some(
        pts.iter()
            .fold(Rect::new(first.0, first.1, first.0, first.1), |r, p| {
                Rect::new(r.x0.min(p.0), r.y0.min(p.1), r.x1.max(p.0), r.y1.max(p.1))
            }),
    )
}
