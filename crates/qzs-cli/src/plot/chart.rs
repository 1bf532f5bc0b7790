//! The renderer: a [`Figure`] drawn by plotters 0.3.7 on its SVG backend. Layout in pixels: a
//! title strip, the panels' grid (each cell a plotters chart with its caption, mesh, tick labels
//! and axis titles), and the figure's one legend in a column right of the grid, so it covers no
//! data. Every text is measured by plotters in the registered font ([`super::text`]) and shrunk
//! where it would not fit its cell or the canvas.
//!
//! What plotters 0.3.7 does not do, done here: a series is drawn wherever its points map, also
//! outside the plotting area, so polylines are clipped to it ([`clip`]) and markers outside it
//! dropped; hollow triangles and diamonds are paths (its triangle marker is always filled).
//! Each part is recognisable in the SVG by its colour: the plotting areas' frames `#888888`, the
//! legend's box `#BBBBBB`, the shaded bands black at opacity 0.05.

use super::scene::{Entry, Figure, LineClass, Look, Marker, Panel, Rgb};
use super::text::{self, Style};
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, DottedPathElement};
use plotters::prelude::*;

/// Height of the title strip, pixels.
const TITLE: u32 = 40;
/// Font sizes of the title, panel captions, tick labels, axis titles and legend entries.
const SIZES: (f64, f64, f64, f64, f64) = (17.0, 14.0, 11.5, 13.0, 12.5);
/// Plot-area insets within a cell: left, right, top, bottom.
const INSET: (u32, u32, u32, u32) = (64, 14, 30, 44);
/// Legend: sample width, gap to the text, line height, padding.
const LEGEND: (u32, u32, u32, u32) = (30, 8, 19, 10);
/// Dashes of unstable parts (dash, gap) and dots of marginal ones (spacing), pixels: several
/// stroke widths long, so the classes stay distinct when the figure is printed small.
const DASH: (u32, u32, u32) = (7, 4, 4);
/// Colours of the major and minor grid lines, the plotting areas' frames and the legend's box.
const GREYS: [Rgb; 4] = [
    Rgb(0xDC, 0xDC, 0xDC),
    Rgb(0xF1, 0xF1, 0xF1),
    Rgb(0x88, 0x88, 0x88),
    Rgb(0xBB, 0xBB, 0xBB),
];
/// Colour of the tick labels.
const TICK_COLOUR: Rgb = Rgb(0x44, 0x44, 0x44);
/// The line y = 0.
const REFERENCE: Look = Look::Line {
    class: LineClass::Solid,
    colour: Rgb(0xAA, 0xAA, 0xAA),
    width: 1,
};

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

fn rgb(Rgb(r, g, b): Rgb) -> RGBColor {
    RGBColor(r, g, b)
}

fn stroke(c: Rgb, width: u32) -> ShapeStyle {
    rgb(c).stroke_width(width)
}

fn fail(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The parts of the polyline `pts` inside the box `u × v` (Liang–Barsky, segment by segment).
pub fn clip(pts: &[(f64, f64)], u: (f64, f64), v: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut parts: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for w in pts.windows(2) {
        let ((ax, ay), (dx, dy)) = (w[0], (w[1].0 - w[0].0, w[1].1 - w[0].1));
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, ax - u.0),
            (dx, u.1 - ax),
            (-dy, ay - v.0),
            (dy, v.1 - ay),
        ] {
            if p == 0.0 && q < 0.0 {
                t0 = 2.0;
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else if p > 0.0 {
                t1 = t1.min(q / p);
            }
        }
        if t0 > t1 {
            open = false;
            continue;
        }
        let at = |t: f64, end: (f64, f64)| match t {
            t if t <= 0.0 || t >= 1.0 => end,
            t => (ax + t * dx, ay + t * dy),
        };
        if !open {
            parts.push(vec![at(t0, w[0])]);
        }
        if let Some(part) = parts.last_mut() {
            part.push(at(t1, w[1]));
        }
        open = t1 >= 1.0;
    }
    parts
}

/// Pixels `px` of `root` drawn in `look`: a polyline (plotters' path, dashed path, or dotted
/// path of small filled circles), a marker centred at each, or a filled polygon.
fn draw(root: &Area, look: Look, px: Vec<(i32, i32)>) -> Result<(), String> {
    match look {
        Look::Line {
            class,
            colour,
            width,
        } => {
            let style = stroke(colour, width);
            let dot = style.filled();
            match class {
                LineClass::Solid => root.draw(&PathElement::new(px, style)),
                LineClass::Dashed => root.draw(&DashedPathElement::new(px, DASH.0, DASH.1, style)),
                LineClass::Dotted => root.draw(&DottedPathElement::new(px, 0, DASH.2, move |c| {
                    Circle::new(c, 1, dot)
                })),
            }
            .map_err(fail)
        }
        Look::Markers { marker, colour } => px.into_iter().try_for_each(|(x, y)| {
            let hollow = stroke(colour, 1);
            let at = || EmptyElement::at((x, y));
            let path = |pts: &[(i32, i32)]| at() + PathElement::new(pts.to_vec(), hollow);
            match marker {
                Marker::Circle => root.draw(&(at() + Circle::new((0, 0), 3, hollow))),
                Marker::Dot => root.draw(&(at() + Circle::new((0, 0), 2, rgb(colour).filled()))),
                Marker::Square => root.draw(&(at() + Rectangle::new([(-3, -3), (3, 3)], hollow))),
                Marker::Cross => root.draw(&(at() + Cross::new((0, 0), 3, rgb(colour).mix(0.8)))),
                Marker::Triangle => root.draw(&path(&[(0, -5), (4, 3), (-4, 3), (0, -5)])),
                Marker::TriangleDown => root.draw(&path(&[(0, 5), (4, -3), (-4, -3), (0, 5)])),
                Marker::Diamond => root.draw(&path(&[(0, -5), (5, 0), (0, 5), (-5, 0), (0, -5)])),
            }
            .map_err(fail)
        }),
        Look::Area { colour, opacity } => root
            .draw(&Polygon::new(px, rgb(colour).mix(opacity).filled()))
            .map_err(fail),
    }
}

/// One panel in the cell `area` of `root`.
fn panel(root: &Area, area: &Area, p: &Panel) -> Result<(), String> {
    let (cw, ch) = area.dim_in_pixel();
    let (x, y) = (p.x, p.y);
    let ((u0, u1), (v0, v1)) = (x.ends(), y.ends());
    let inside = |&(u, v): &(f64, f64)| u >= u0 && u <= u1 && v >= v0 && v <= v1;
    let (l, r, t, b) = INSET;
    let (left, top, pw, ph) = (
        f64::from(l),
        f64::from(t),
        f64::from(cw - l - r),
        f64::from(ch - t - b),
    );
    let caption = Style::centred(SIZES.1);
    let room = f64::from(cw) - 12.0;
    text::draw(area, &p.title, (left + pw / 2.0, 15.0), caption, room)?;
    let mut chart = ChartBuilder::on(area)
        .margin_top(t)
        .margin_right(r)
        .x_label_area_size(b)
        .y_label_area_size(l)
        .build_cartesian_2d(x.coord(), y.coord())
        .map_err(fail)?;
    let tick_font = text::font(SIZES.2, false).color(&rgb(TICK_COLOUR));
    let (x_label, y_label) = (|u: &f64| x.label(*u), |v: &f64| y.label(*v));
    chart
        .configure_mesh()
        .bold_line_style(stroke(GREYS[0], 1))
        .light_line_style(stroke(GREYS[1], 1))
        .axis_style(stroke(GREYS[2], 1))
        .set_all_tick_mark_size(3)
        .label_style(tick_font)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .draw()
        .map_err(fail)?;
    let plotting = chart.plotting_area();
    plotting
        .draw(&Rectangle::new([(u0, v0), (u1, v1)], stroke(GREYS[2], 1)))
        .map_err(fail)?;
    let axis = Style::centred(SIZES.3);
    text::draw(
        area,
        &p.x_label,
        (left + pw / 2.0, top + ph + 30.0),
        axis,
        pw,
    )?;
    let upwards = Style {
        upwards: true,
        ..axis
    };
    text::draw(area, &p.y_label, (12.0, top + ph / 2.0), upwards, ph)?;
    if let Some((lo, hi)) = p.band {
        let band = Rectangle::new([(x.at(lo), v0), (x.at(hi), v1)], BLACK.mix(0.05).filled());
        plotting.draw(&band).map_err(fail)?;
    }
    let to_px = |pts: &[(f64, f64)]| pts.iter().map(|q| chart.backend_coord(q)).collect();
    if p.zero_line && v0 < 0.0 && v1 > 0.0 {
        draw(root, REFERENCE, to_px(&[(u0, 0.0), (u1, 0.0)]))?;
    }
    for layer in &p.layers {
        let pts: Vec<(f64, f64)> = layer
            .points
            .iter()
            .map(|&(a, b)| (x.at(a), y.at(b)))
            .collect();
        match layer.look {
            Look::Line { .. } => {
                for part in clip(&pts, (u0, u1), (v0, v1)) {
                    draw(root, layer.look, to_px(&part))?;
                }
            }
            Look::Markers { .. } => {
                let inner: Vec<(f64, f64)> = pts.into_iter().filter(inside).collect();
                draw(root, layer.look, to_px(&inner))?;
            }
            Look::Area { .. } => draw(root, layer.look, to_px(&pts))?,
        }
    }
    Ok(())
}

/// Width of the legend column (0 without entries).
fn legend_width(entries: &[Entry]) -> u32 {
    let (sample, gap, _, pad) = LEGEND;
    entries
        .iter()
        .map(|e| text::width(&e.label, SIZES.4, false).ceil() as u32)
        .max()
        .map_or(0, |w| sample + gap + w + 2 * pad + 8)
}

/// The legend column at pixel `(x0, y0)` of `root`.
fn legend(root: &Area, entries: &[Entry], (x0, y0): (i32, i32)) -> Result<(), String> {
    let (sample, gap, step, pad) = LEGEND;
    let (w, h) = (
        legend_width(entries) - 8,
        2 * pad + step * entries.len() as u32,
    );
    let corner = (x0 + w as i32, y0 + h as i32);
    root.draw(&Rectangle::new([(x0, y0), corner], WHITE.filled()))
        .map_err(fail)?;
    root.draw(&Rectangle::new([(x0, y0), corner], stroke(GREYS[3], 1)))
        .map_err(fail)?;
    let s = sample as i32;
    for (k, e) in entries.iter().enumerate() {
        let (x, y) = (
            x0 + pad as i32,
            y0 + (pad + step * k as u32 + step / 2) as i32,
        );
        match e.look {
            Look::Line { .. } => draw(root, e.look, vec![(x, y), (x + s, y)])?,
            Look::Markers { .. } => draw(root, e.look, vec![(x + s / 2, y)])?,
            Look::Area { colour, opacity } => {
                let fill = rgb(colour).mix(opacity).filled();
                let square = Rectangle::new([(x, y - 5), (x + s, y + 5)], fill);
                root.draw(&square).map_err(fail)?;
            }
        }
        let at = (f64::from(x) + f64::from(sample + gap), f64::from(y));
        text::draw(root, &e.label, at, Style::new(SIZES.4), f64::INFINITY)?;
    }
    Ok(())
}

impl Figure {
    /// Size of the canvas in pixels: the grid, the legend column, the title strip.
    pub fn canvas(&self) -> (u32, u32) {
        let (_, _, line, pad) = LEGEND;
        let legend_h = TITLE + INSET.2 + 2 * pad + line * self.legend.len() as u32 + 10;
        let w = self.cell.0 * self.columns.max(1) as u32 + legend_width(&self.legend);
        let rows = self.panels.len().div_ceil(self.columns.max(1)).max(1) as u32;
        (w, (TITLE + self.cell.1 * rows).max(legend_h))
    }

    /// The figure as SVG text (font family [`text::FAMILY`]).
    ///
    /// # Errors
    /// When plotters fails to draw.
    pub fn to_svg(&self) -> Result<String, String> {
        text::register();
        let (w, h) = self.canvas();
        let mut svg = String::with_capacity(1 << 16);
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(fail)?;
            let title = Style {
                bold: true,
                ..Style::centred(SIZES.0)
            };
            let (at, room) = ((f64::from(w) / 2.0, 20.0), f64::from(w) - 20.0);
            text::draw(&root, &self.title, at, title, room)?;
            let columns = self.columns.max(1);
            for (k, p) in self.panels.iter().enumerate() {
                let at = (
                    self.cell.0 * (k % columns) as u32,
                    TITLE + self.cell.1 * (k / columns) as u32,
                );
                panel(&root, &root.clone().shrink(at, self.cell), p)?;
            }
            if !self.legend.is_empty() {
                let x0 = self.cell.0 * columns as u32;
                legend(&root, &self.legend, (x0 as i32, (TITLE + INSET.2) as i32))?;
            }
            root.present().map_err(fail)?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::clip;

    #[test]
    fn polylines_are_cut_where_they_leave_the_box_and_resume_where_they_enter() {
        let pts = [(-1.0, 0.5), (0.5, 0.5), (0.5, 2.0), (0.8, 0.2), (0.9, 0.4)];
        let parts = clip(&pts, (0.0, 1.0), (0.0, 1.0));
        assert_eq!(parts.len(), 2, "{parts:?}");
        assert_eq!(parts[0], [(0.0, 0.5), (0.5, 0.5), (0.5, 1.0)]);
        // (0.5, 2) → (0.8, 0.2) enters at v = 1, u = 0.5 + 0.3 · (1/1.8).
        let enter = parts[1][0];
        assert!((enter.0 - (0.5 + 0.3 / 1.8)).abs() < 1e-12 && enter.1 == 1.0);
        assert_eq!(parts[1][1..], [(0.8, 0.2), (0.9, 0.4)]);
    }
}
