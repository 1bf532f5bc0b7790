//! Helpers shared by the end-to-end tests of `qzs-cont`.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary with `args` in `dir`, its progress heartbeat (stderr is not a terminal)
/// silenced: however long a run takes on a busy machine, stderr holds only what it reports.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    run_with_heartbeat(dir, args, "1e9")
}

/// Runs the binary with `args` in `dir` and `QZS_CONT_HEARTBEAT_SECS` = `secs`.
pub fn run_with_heartbeat(dir: &Path, args: &[&str], secs: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qzs-cont"))
        .args(args)
        .current_dir(dir)
        .env("QZS_CONT_HEARTBEAT_SECS", secs)
        .output()
        .expect("the binary runs")
}

/// Runs and asserts success; returns stdout.
pub fn ok_in(dir: &Path, args: &[&str]) -> String {
    let out = run_in(dir, args);
    assert!(
        out.status.success(),
        "qzs-cont {args:?} failed: {}\n{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(
        out.stderr.is_empty(),
        "stderr not a terminal, so nothing expected: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 stdout")
}

/// A JSON number as f64 (panics naming the value otherwise).
pub fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// Reads a JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file exists")).expect("valid JSON")
}

/// The Ω of every fold of branch 0 of a trace document, in the document's order.
pub fn fold_omegas(doc: &serde_json::Value) -> Vec<f64> {
    fold_values(doc, "omega")
}

/// The field `key` (`omega`; `parameter` for `trace --vary`) of every fold of branch 0 of a trace
/// document, in the document's order.
pub fn fold_values(doc: &serde_json::Value, key: &str) -> Vec<f64> {
    doc["branches"][0]["special_points"]
        .as_array()
        .expect("special points")
        .iter()
        .filter(|s| s["type"] == "fold")
        .map(|s| f(&s[key]))
        .collect()
}

/// The colour of branch 0 in plots.
pub const BRANCH0: &str = "#1F77B4";

/// Polylines of stroke `colour` in an SVG: each as its list of points, in pixels.
pub fn polylines(svg: &str, colour: &str) -> Vec<Vec<(f64, f64)>> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke")
                .is_some_and(|s| s.eq_ignore_ascii_case(colour))
        })
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect()
        })
        .collect()
}

/// Length in pixels of a polyline.
pub fn length(p: &[(f64, f64)]) -> f64 {
    p.windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// Longest dash of an unstable part, px: the plots draw 7 px dashes (plotters' dashed series,
/// one polyline per dash, vertices on whole pixels: up to 1.5 px more).
pub const DASH_MAX: f64 = 8.5;

/// Whether a polyline is one dash: 3 to [`DASH_MAX`] px long (a run's last dash may be shorter,
/// and is not counted).
pub fn is_dash(p: &[(f64, f64)]) -> bool {
    (3.0..=DASH_MAX).contains(&length(p))
}

/// (solid strokes, dashes) of a colour: a solid stroke is a polyline longer than 30 px, a dash
/// one of [`is_dash`].
pub fn strokes(svg: &str, colour: &str) -> (usize, usize) {
    let lines = polylines(svg, colour);
    let solid = lines.iter().filter(|p| length(p) > 30.0).count();
    (solid, lines.iter().filter(|p| is_dash(p)).count())
}

/// What a reader relies on in a plot's SVG, as laid out by resvg's own parser (usvg) with the
/// shipped font: the canvas, every text with its bounding box, the legends, the panels. The plots
/// draw the plotting areas' frames in `#888888`, the legend's box in `#BBBBBB`, and caption a
/// detail panel "…, detail: …".
pub struct Readable {
    /// Canvas (width, height), px.
    pub canvas: (f64, f64),
    /// Every text: its characters and its box (left, top, right, bottom), px.
    pub texts: Vec<(String, [f64; 4])>,
    /// Legend boxes.
    pub legends: usize,
    /// Panels (plotting areas), and of those the detail panels.
    pub panels: (usize, usize),
    /// The legend's box (left, top, right, bottom), px.
    pub legend_box: Option<[f64; 4]>,
    /// Plot areas (the frames), px.
    pub plot_areas: Vec<[f64; 4]>,
}

fn rect_of(n: roxmltree::Node) -> [f64; 4] {
    let a = |k: &str| {
        n.attribute(k)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    [a("x"), a("y"), a("x") + a("width"), a("y") + a("height")]
}

fn collect_texts(group: &resvg::usvg::Group, out: &mut Vec<(String, [f64; 4])>) {
    for node in group.children() {
        match node {
            resvg::usvg::Node::Group(g) => collect_texts(g, out),
            resvg::usvg::Node::Text(t) => {
                let b = t.abs_bounding_box();
                let chars: String = t.chunks().iter().map(|c| c.text()).collect();
                out.push((
                    chars,
                    [
                        b.left().into(),
                        b.top().into(),
                        b.right().into(),
                        b.bottom().into(),
                    ],
                ));
            }
            _ => {}
        }
    }
}

/// Lays `svg` out and reads the properties of [`Readable`].
pub fn readable(svg: &str) -> Readable {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses");
    let frames = |colour: &str| -> Vec<[f64; 4]> {
        doc.descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("none"))
            .filter(|n| n.attribute("stroke") == Some(colour))
            .map(rect_of)
            .collect()
    };
    let (plot_areas, legend_boxes) = (frames("#888888"), frames("#BBBBBB"));
    let mut options = resvg::usvg::Options::default();
    options
        .fontdb_mut()
        .load_font_data(dejavu::sans::regular().to_vec());
    options
        .fontdb_mut()
        .load_font_data(dejavu::sans::bold().to_vec());
    options.fontdb_mut().set_sans_serif_family("DejaVu Sans");
    let tree = resvg::usvg::Tree::from_str(svg, &options).expect("usvg parses the SVG");
    let mut texts = Vec::new();
    collect_texts(tree.root(), &mut texts);
    let details = texts
        .iter()
        .filter(|(t, _)| t.contains(", detail: "))
        .count();
    Readable {
        canvas: (tree.size().width().into(), tree.size().height().into()),
        texts,
        legends: legend_boxes.len(),
        panels: (plot_areas.len(), details),
        legend_box: legend_boxes.first().copied(),
        plot_areas,
    }
}

fn overlap(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    w * h
}

/// Asserts what a reader relies on: one legend, over no plot area; every text on the canvas and
/// clear of every other text (overlap under 1 px²); no literal `_` (subscripts are set as
/// such); `details` detail panels. Returns the layout for further checks.
pub fn assert_readable(what: &str, svg: &str, details: usize) -> Readable {
    let r = readable(svg);
    assert_eq!(r.legends, 1, "{what}: one legend per figure");
    let legend = r.legend_box.expect("the legend has a box");
    for area in &r.plot_areas {
        assert!(
            overlap(&legend, area) == 0.0,
            "{what}: the legend {legend:?} covers the plot area {area:?}"
        );
    }
    let (w, h) = r.canvas;
    assert!(!r.texts.is_empty(), "{what}: texts were laid out");
    for (text, b) in &r.texts {
        assert!(
            b[0] >= -0.5 && b[1] >= -0.5 && b[2] <= w + 0.5 && b[3] <= h + 0.5,
            "{what}: {text:?} at {b:?} leaves the {w}×{h} canvas"
        );
        assert!(
            !text.contains('_'),
            "{what}: literal underscore in {text:?}"
        );
    }
    for (i, (ta, a)) in r.texts.iter().enumerate() {
        for (tb, b) in &r.texts[i + 1..] {
            assert!(
                overlap(a, b) < 1.0,
                "{what}: {ta:?} at {a:?} collides with {tb:?} at {b:?}"
            );
        }
    }
    assert_eq!(r.panels.1, details, "{what}: detail panels");
    r
}
