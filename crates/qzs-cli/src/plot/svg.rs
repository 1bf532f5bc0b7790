//! The renderer: a [`Figure`] as SVG text. Layout in pixels: a title strip, the panels' grid
//! (each cell holds its caption, axes, tick labels and axis titles), and the figure's one legend
//! in a column right of the grid, so it covers no data. Every text is measured with the shipped
//! font ([`super::text::width`]) and shrunk where it would not fit its cell or the canvas.
//!
//! Groups carry classes a reader of the SVG (or a test) can rely on: `panel` (and `detail` for a
//! detail panel), `legend`, `legend-entry`, `fold-band`.

use super::model::{Entry, Figure, Layer, Panel, Sample, Scale};
use super::styles::{self, LineClass, Marker, Rgb};
use super::text::{self, Style};
use super::ticks;
use std::fmt::Write;

/// Height of the title strip, pixels.
pub const TITLE: f64 = 40.0;
/// Font size of the figure's title.
const TITLE_SIZE: f64 = 17.0;
/// Font size of panel captions.
const CAPTION_SIZE: f64 = 14.0;
/// Font size of tick labels.
const TICK_SIZE: f64 = 11.5;
/// Font size of axis titles.
const AXIS_SIZE: f64 = 13.0;
/// Font size of legend entries.
const LEGEND_SIZE: f64 = 12.5;
/// Plot-area insets within a cell: left, right, top, bottom.
const INSET: (f64, f64, f64, f64) = (64.0, 14.0, 30.0, 44.0);
/// Legend: sample width, gap to the text, line height, padding.
const LEGEND: (f64, f64, f64, f64) = (30.0, 8.0, 19.0, 10.0);
/// Stroke colours of the major and minor grid lines.
const GRID: (&str, &str) = ("#DCDCDC", "#F1F1F1");

/// A panel's plot area and mapping from data to pixels.
struct Frame {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    x_scale: Scale,
    y_scale: Scale,
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame {
    fn px(&self, x: f64) -> f64 {
        let t = match self.x_scale {
            Scale::Log => (x.ln() - self.x.0.ln()) / (self.x.1.ln() - self.x.0.ln()),
            Scale::Linear => (x - self.x.0) / (self.x.1 - self.x.0),
        };
        self.left + t * self.width
    }

    fn py(&self, y: f64) -> f64 {
        let t = match self.y_scale {
            Scale::Log => (y.ln() - self.y.0.ln()) / (self.y.1.ln() - self.y.0.ln()),
            Scale::Linear => (y - self.y.0) / (self.y.1 - self.y.0),
        };
        self.top + (1.0 - t) * self.height
    }

    fn inside_x(&self, x: f64) -> bool {
        let p = self.px(x);
        p >= self.left - 0.5 && p <= self.left + self.width + 0.5
    }
}

/// Width of the legend column (0 without entries).
fn legend_width(entries: &[Entry]) -> f64 {
    let (sample, gap, _, pad) = LEGEND;
    entries
        .iter()
        .map(|e| text::width(&e.label, LEGEND_SIZE, false))
        .fold(None, |m: Option<f64>, w| Some(m.map_or(w, |m| m.max(w))))
        .map_or(0.0, |w| sample + gap + w + 2.0 * pad + 8.0)
}

/// Largest font size ≤ `size` at which `markup` fits in `room` pixels.
fn fitting(markup: &str, size: f64, bold: bool, room: f64) -> f64 {
    let w = text::width(markup, size, bold);
    if w <= room {
        size
    } else {
        size * room / w
    }
}

/// An SVG marker of `marker` at pixel `(x, y)` in `colour`.
fn marker(svg: &mut String, marker: Marker, (x, y): (f64, f64), colour: Rgb) {
    let c = colour.hex();
    let hollow = format!("fill=\"none\" stroke=\"{c}\" stroke-width=\"1.1\"");
    let _ = match marker {
        Marker::Circle => writeln!(
            svg,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3.2\" {hollow}/>"
        ),
        Marker::Dot => writeln!(
            svg,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"1.7\" fill=\"{c}\"/>"
        ),
        Marker::Square => writeln!(
            svg,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"6\" height=\"6\" {hollow}/>",
            x - 3.0,
            y - 3.0
        ),
        Marker::Cross => writeln!(
            svg,
            "<path d=\"M{:.1} {:.1}l6 6m0 -6l-6 6\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.1\" stroke-opacity=\"0.8\"/>",
            x - 3.0,
            y - 3.0
        ),
        Marker::Triangle => writeln!(
            svg,
            "<path d=\"M{x:.1} {:.1}l4.3 7.5h-8.6z\" {hollow}/>",
            y - 4.5
        ),
        Marker::TriangleDown => writeln!(
            svg,
            "<path d=\"M{x:.1} {:.1}l4.3 -7.5h-8.6z\" {hollow}/>",
            y + 4.5
        ),
        Marker::Diamond => writeln!(
            svg,
            "<path d=\"M{x:.1} {:.1}l4.5 4.5l-4.5 4.5l-4.5 -4.5z\" {hollow}/>",
            y - 4.5
        ),
    };
}

/// A polyline through pixel points in a line class.
fn polyline(svg: &mut String, pts: &[(f64, f64)], class: LineClass, colour: Rgb, width: f64) {
    let mut points = String::with_capacity(pts.len() * 12);
    for (k, (x, y)) in pts.iter().enumerate() {
        if k > 0 {
            points.push(' ');
        }
        let _ = write!(points, "{x:.1},{y:.1}");
    }
    let dash = match class.dash_array() {
        Some(d) => {
            let cap = if class == LineClass::Dotted {
                "round"
            } else {
                "butt"
            };
            format!(" stroke-dasharray=\"{d}\" stroke-linecap=\"{cap}\"")
        }
        None => String::new(),
    };
    let _ = writeln!(
        svg,
        "<polyline points=\"{points}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"{dash}/>",
        colour.hex()
    );
}

/// Grid, frame, tick labels and axis titles of a panel.
fn axes(svg: &mut String, f: &Frame, panel: &Panel, cell_left: f64) {
    let x_ticks = match f.x_scale {
        Scale::Log => ticks::log(f.x),
        Scale::Linear => ticks::linear(f.x),
    };
    let y_ticks = match f.y_scale {
        Scale::Log => ticks::log(f.y),
        Scale::Linear => ticks::linear(f.y),
    };
    let (right, bottom) = (f.left + f.width, f.top + f.height);
    for minor in [true, false] {
        let colour = if minor { GRID.1 } else { GRID.0 };
        for t in x_ticks.iter().filter(|t| t.label.is_none() == minor) {
            let x = f.px(t.value);
            let _ = writeln!(svg, "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{bottom:.1}\" stroke=\"{colour}\" stroke-width=\"1\"/>", f.top);
        }
        for t in y_ticks.iter().filter(|t| t.label.is_none() == minor) {
            let y = f.py(t.value);
            let _ = writeln!(svg, "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{right:.1}\" y2=\"{y:.1}\" stroke=\"{colour}\" stroke-width=\"1\"/>", f.left);
        }
    }
    let _ = writeln!(
        svg,
        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#888888\" stroke-width=\"1\"/>",
        f.left, f.top, f.width, f.height
    );
    let mut tick = Style::new(TICK_SIZE);
    tick.colour = "#444444";
    tick.anchor = 0.5;
    for t in &x_ticks {
        if let Some(label) = &t.label {
            text::write(svg, label, (f.px(t.value), bottom + 15.0), tick);
        }
    }
    tick.anchor = 1.0;
    for t in &y_ticks {
        if let Some(label) = &t.label {
            text::write(svg, label, (f.left - 5.0, f.py(t.value) + 4.0), tick);
        }
    }
    let mut axis = Style::new(AXIS_SIZE);
    axis.anchor = 0.5;
    axis.size = fitting(&panel.x_label, AXIS_SIZE, false, f.width);
    text::write(
        svg,
        &panel.x_label,
        (f.left + f.width / 2.0, bottom + 35.0),
        axis,
    );
    axis.rotate = -90.0;
    axis.size = fitting(&panel.y_label, AXIS_SIZE, false, f.height);
    text::write(
        svg,
        &panel.y_label,
        (cell_left + 15.0, f.top + f.height / 2.0),
        axis,
    );
}

/// One panel in the cell whose top-left corner is `(x0, y0)`; `k` numbers its clip path.
fn panel(svg: &mut String, fig: &Figure, p: &Panel, (x0, y0): (f64, f64), k: usize) {
    let (cw, ch) = (f64::from(fig.cell.0), f64::from(fig.cell.1));
    let (l, r, t, b) = INSET;
    let f = Frame {
        left: x0 + l,
        top: y0 + t,
        width: cw - l - r,
        height: ch - t - b,
        x_scale: p.x_scale,
        y_scale: p.y_scale,
        x: p.x_range,
        y: p.y_range,
    };
    let class = if p.detail { "panel detail" } else { "panel" };
    let _ = writeln!(svg, "<g class=\"{class}\">");
    let mut caption = Style::new(fitting(&p.title, CAPTION_SIZE, false, cw - 12.0));
    caption.anchor = 0.5;
    text::write(svg, &p.title, (f.left + f.width / 2.0, y0 + 20.0), caption);
    axes(svg, &f, p, x0);
    let _ = writeln!(
        svg,
        "<clipPath id=\"plot{k}\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\"/></clipPath>\n<g clip-path=\"url(#plot{k})\">",
        f.left, f.top, f.width, f.height
    );
    if let Some((lo, hi)) = p.fold_band {
        let (a, z) = (f.px(lo), f.px(hi));
        let _ = writeln!(
            svg,
            "<rect class=\"fold-band\" x=\"{a:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#000000\" fill-opacity=\"0.05\"/>",
            f.top,
            (z - a).max(1.0),
            f.height
        );
    }
    if p.zero_line {
        let y = f.py(0.0);
        let _ = writeln!(svg, "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{}\" stroke-width=\"1\"/>", f.left, f.left + f.width, styles::REFERENCE_COLOUR.hex());
    }
    for layer in &p.layers {
        match layer {
            Layer::Line {
                vertices,
                colour,
                width,
            } => {
                for (class, pts) in styles::split(vertices) {
                    let pts: Vec<(f64, f64)> =
                        pts.iter().map(|&(x, y)| (f.px(x), f.py(y))).collect();
                    if pts.len() >= 2 {
                        polyline(svg, &pts, class, *colour, *width);
                    }
                }
            }
            Layer::Area {
                vertices,
                colour,
                opacity,
            } => {
                let points: Vec<String> = vertices
                    .iter()
                    .map(|&(x, y)| format!("{:.1},{:.1}", f.px(x), f.py(y)))
                    .collect();
                let _ = writeln!(
                    svg,
                    "<polygon class=\"region\" points=\"{}\" fill=\"{}\" fill-opacity=\"{opacity}\" stroke=\"none\"/>",
                    points.join(" "),
                    colour.hex()
                );
            }
            Layer::Markers {
                marker: m,
                points,
                colour,
            } => {
                for &(x, y) in points.iter().filter(|(x, _)| f.inside_x(*x)) {
                    marker(svg, *m, (f.px(x), f.py(y)), *colour);
                }
            }
        }
    }
    svg.push_str("</g>\n</g>\n");
}

/// The legend column with its top-left corner at `(x0, y0)`.
fn legend(svg: &mut String, entries: &[Entry], (x0, y0): (f64, f64), width: f64) {
    let (sample, gap, line, pad) = LEGEND;
    let height = 2.0 * pad + line * entries.len() as f64;
    let _ = writeln!(
        svg,
        "<g class=\"legend\">\n<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{:.1}\" height=\"{height:.1}\" fill=\"#FFFFFF\" stroke=\"#BBBBBB\" stroke-width=\"1\" rx=\"3\"/>",
        width - 8.0
    );
    for (k, e) in entries.iter().enumerate() {
        let y = y0 + pad + line * (k as f64 + 0.5);
        let x = x0 + pad;
        svg.push_str("<g class=\"legend-entry\">\n");
        match e.sample {
            Sample::Line {
                class,
                colour,
                width,
            } => polyline(svg, &[(x, y), (x + sample, y)], class, colour, width),
            Sample::Marker { marker: m, colour } => marker(svg, m, (x + sample / 2.0, y), colour),
            Sample::Area { colour, opacity } => {
                let _ = writeln!(
                    svg,
                    "<rect x=\"{x:.1}\" y=\"{:.1}\" width=\"{sample:.1}\" height=\"10\" fill=\"{}\" fill-opacity=\"{opacity}\"/>",
                    y - 5.0,
                    colour.hex()
                );
            }
        }
        text::write(
            svg,
            &e.label,
            (x + sample + gap, y + 4.3),
            Style::new(LEGEND_SIZE),
        );
        svg.push_str("</g>\n");
    }
    svg.push_str("</g>\n");
}

impl Figure {
    /// Rows of the grid.
    fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.columns.max(1)).max(1)
    }

    /// Size of the canvas in pixels: the grid, the legend column, the title strip.
    pub fn canvas(&self) -> (u32, u32) {
        let (_, _, line, pad) = LEGEND;
        let legend_h = TITLE + INSET.2 + 2.0 * pad + line * self.legend.len() as f64 + 10.0;
        let w = f64::from(self.cell.0) * self.columns.max(1) as f64 + legend_width(&self.legend);
        let h = (TITLE + f64::from(self.cell.1) * self.rows() as f64).max(legend_h);
        (w.ceil() as u32, h.ceil() as u32)
    }

    /// The figure as SVG text (font family [`super::fonts::FAMILY`]).
    pub fn to_svg(&self) -> String {
        let (w, h) = self.canvas();
        let mut svg = String::with_capacity(1 << 16);
        let _ = writeln!(
            svg,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{}, sans-serif\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\"/>",
            super::fonts::FAMILY
        );
        let mut title = Style::new(fitting(&self.title, TITLE_SIZE, true, f64::from(w) - 20.0));
        title.bold = true;
        title.anchor = 0.5;
        text::write(&mut svg, &self.title, (f64::from(w) / 2.0, 26.0), title);
        let columns = self.columns.max(1);
        for (k, p) in self.panels.iter().enumerate() {
            let (row, col) = (k / columns, k % columns);
            let at = (
                f64::from(self.cell.0) * col as f64,
                TITLE + f64::from(self.cell.1) * row as f64,
            );
            panel(&mut svg, self, p, at, k);
        }
        if !self.legend.is_empty() {
            let x0 = f64::from(self.cell.0) * columns as f64;
            legend(
                &mut svg,
                &self.legend,
                (x0, TITLE + INSET.2),
                legend_width(&self.legend),
            );
        }
        svg.push_str("</svg>\n");
        svg
    }
}
