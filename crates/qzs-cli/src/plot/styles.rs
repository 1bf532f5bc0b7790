//! Line classes by stability label, colours, and the split of a branch into segments of one class.

use plotters::chart::ChartContext;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::{DashedLineSeries, DrawingBackend, LineSeries};
use plotters::style::{Color, RGBColor, ShapeStyle};
use qzs_model::response::document::{SpecialType, Stability};

/// How a segment is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineClass {
    /// Stable or not yet classified (`unknown`): solid.
    Solid,
    /// Unstable: dashed.
    Dashed,
    /// Marginal: dotted.
    Dotted,
}

/// The grid of a transmissibility panel, its axis titles, and the 0 dB reference line over
/// `(x_lo, x_hi)`.
pub fn mesh_and_reference<'a, DB, X>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    (x_desc, y_desc): (&str, &str),
    (x_lo, x_hi): (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((super::fonts::FAMILY, 13))
        .axis_desc_style((super::fonts::FAMILY, 15))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .bold_line_style(RGBColor(0xD8, 0xD8, 0xD8))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(x_lo, 0.0), (x_hi, 0.0)],
        REFERENCE_COLOUR.stroke_width(1),
    ))?;
    Ok(())
}

/// Draws one run of a split curve: solid, dashed ([`DASH`]) or dotted ([`DOT`]).
pub fn draw_run<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    pts: Vec<(f64, f64)>,
    class: LineClass,
    style: ShapeStyle,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    match class {
        LineClass::Solid => chart.draw_series(LineSeries::new(pts, style))?,
        LineClass::Dashed => {
            chart.draw_series(DashedLineSeries::new(pts, DASH.0, DASH.1, style))?
        }
        LineClass::Dotted => chart.draw_series(DashedLineSeries::new(pts, DOT.0, DOT.1, style))?,
    };
    Ok(())
}

/// The class a stability label is drawn with.
pub fn class_of(s: Stability) -> LineClass {
    match s {
        Stability::Stable | Stability::Unknown => LineClass::Solid,
        Stability::Unstable => LineClass::Dashed,
        Stability::Marginal => LineClass::Dotted,
    }
}

/// Marker colour of a located bifurcation other than a fold.
pub fn bifurcation_colour(kind: SpecialType) -> RGBColor {
    match kind {
        SpecialType::NeimarkSacker => RGBColor(0x2C, 0xA0, 0x2C),
        SpecialType::PeriodDoubling => RGBColor(0x94, 0x67, 0xBD),
        _ => RGBColor(0x8C, 0x56, 0x4B),
    }
}

/// Hollow-circle colours of time-domain sweeps, in sweep order (up, then down).
pub const SWEEP_COLOURS: [RGBColor; 2] = [RGBColor(0x00, 0x00, 0x00), RGBColor(0x80, 0x40, 0xA0)];
/// Radius in pixels of a time-domain marker.
pub const SWEEP_RADIUS: i32 = 3;

/// Dash length and gap in pixels of the dashed class.
pub const DASH: (u32, u32) = (9, 6);
/// Dot length and gap in pixels of the dotted class.
pub const DOT: (u32, u32) = (2, 4);
/// Stroke width of branches.
pub const BRANCH_WIDTH: u32 = 2;

/// The colour of branch `b`: the first for the main branch (0), the others cycled for the rest,
/// so no other branch shares the main one's.
pub fn branch_colour(b: usize) -> RGBColor {
    match b {
        0 => BRANCH_COLOURS[0],
        _ => BRANCH_COLOURS[1 + (b - 1) % (BRANCH_COLOURS.len() - 1)],
    }
}

/// Colours of branches: the main one, then the others' cycle.
pub const BRANCH_COLOURS: [RGBColor; 4] = [
    RGBColor(0x1F, 0x77, 0xB4),
    RGBColor(0x2C, 0xA0, 0x2C),
    RGBColor(0x94, 0x67, 0xBD),
    RGBColor(0x8C, 0x56, 0x4B),
];
/// Colour of fold markers.
pub const FOLD_COLOUR: RGBColor = RGBColor(0xD6, 0x27, 0x28);
/// Colour of the linear-counterpart overlay.
pub const LINEAR_COLOUR: RGBColor = RGBColor(0xFF, 0x7F, 0x0E);
/// Colour of the 0 dB reference line.
pub const REFERENCE_COLOUR: RGBColor = RGBColor(0xAA, 0xAA, 0xAA);

/// A vertex of a branch polyline in one panel: (Ω, T), and the class of its label, or `None` for a
/// located bifurcation point, which belongs to the segments on both of its sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    /// Ω.
    pub x: f64,
    /// T, dB.
    pub y: f64,
    /// Class of the point's label; `None` for a located special point.
    pub class: Option<LineClass>,
}

/// Splits a branch into runs of one class. Where the class changes, the boundary vertex is shared
/// by both runs: the located special point between the two points if there is one, else the
/// midpoint of the two points (in ln Ω and T), so the segments join with no gap or overlap.
pub fn split(vertices: &[Vertex]) -> Vec<(LineClass, Vec<(f64, f64)>)> {
    let mut runs: Vec<(LineClass, Vec<(f64, f64)>)> = Vec::new();
    let mut current: Option<(LineClass, Vec<(f64, f64)>)> = None;
    let mut boundary: Option<(f64, f64)> = None;
    let mut previous: Option<(f64, f64)> = None;
    for v in vertices {
        let p = (v.x, v.y);
        let Some(class) = v.class else {
            if let Some(c) = current.as_mut() {
                c.1.push(p);
            }
            boundary = Some(p);
            continue;
        };
        match current.take() {
            None => {
                let mut pts: Vec<_> = boundary.into_iter().collect();
                pts.push(p);
                current = Some((class, pts));
            }
            Some((c, mut pts)) if c == class => {
                pts.push(p);
                current = Some((c, pts));
            }
            Some((c, mut pts)) => {
                let shared = match (boundary, previous) {
                    (Some(b), _) => b,
                    (None, Some(q)) => {
                        let m = (((q.0.ln() + p.0.ln()) / 2.0).exp(), (q.1 + p.1) / 2.0);
                        pts.push(m);
                        m
                    }
                    (None, None) => p,
                };
                runs.push((c, pts));
                current = Some((class, vec![shared, p]));
            }
        }
        boundary = None;
        previous = Some(p);
    }
    runs.extend(current);
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, class: Option<LineClass>) -> Vertex {
        Vertex { x, y, class }
    }

    #[test]
    fn splits_at_the_located_point_shared_by_both_runs() {
        use LineClass::*;
        let vs = [
            v(1.0, 0.0, Some(Solid)),
            v(2.0, 1.0, Some(Solid)),
            v(2.5, 1.5, None),
            v(2.2, 2.0, Some(Dashed)),
            v(2.0, 2.5, Some(Dashed)),
        ];
        let runs = split(&vs);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], (Solid, vec![(1.0, 0.0), (2.0, 1.0), (2.5, 1.5)]));
        assert_eq!(runs[1], (Dashed, vec![(2.5, 1.5), (2.2, 2.0), (2.0, 2.5)]));
    }

    #[test]
    fn splits_at_the_midpoint_without_a_located_point() {
        use LineClass::*;
        let vs = [
            v(1.0, 0.0, Some(Solid)),
            v(4.0, 2.0, Some(Dashed)),
            v(8.0, 3.0, Some(Dashed)),
        ];
        let runs = split(&vs);
        assert_eq!(runs.len(), 2);
        let mid = runs[0].1[1];
        assert!((mid.0 - 2.0).abs() < 1e-12 && (mid.1 - 1.0).abs() < 1e-12);
        assert_eq!(runs[1].1[0], mid);
        assert_eq!(runs[1].0, Dashed);
    }

    #[test]
    fn a_special_point_inside_a_run_does_not_split_it() {
        use LineClass::*;
        let vs = [
            v(1.0, 0.0, Some(Solid)),
            v(1.5, 0.5, None),
            v(2.0, 1.0, Some(Solid)),
        ];
        assert_eq!(
            split(&vs),
            vec![(Solid, vec![(1.0, 0.0), (1.5, 0.5), (2.0, 1.0)])]
        );
    }
}
