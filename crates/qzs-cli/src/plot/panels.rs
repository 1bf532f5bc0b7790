//! One panel per DOF: log Ω axis, dB axis, branches split by stability, folds, legend, overlay.

use super::fonts::FAMILY;
use super::styles::{self, class_of, LineClass, Vertex};
use crate::output::json::{Document, SpecialType};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use qzs_model::time_domain::{Direction, SweepPoint};

/// Grid (rows, columns) for `n` panels: 2×3 for six, as the paper's Fig. 3.
pub fn grid(n: usize) -> (usize, usize) {
    match n {
        0 | 1 => (1, 1),
        2 => (1, 2),
        3 => (1, 3),
        4 => (2, 2),
        _ => (2, 3),
    }
}

/// Vertices of branch `b` for DOF `d`: points, with located bifurcations in between.
fn vertices(doc: &Document, b: usize, d: usize) -> Vec<Vertex> {
    let branch = &doc.branches[b];
    let mut out = Vec::with_capacity(branch.points.len() + branch.special_points.len());
    for (i, p) in branch.points.iter().enumerate() {
        out.push(Vertex {
            x: p.omega,
            y: p.t_db[d],
            class: Some(class_of(p.stability)),
        });
        for s in branch.special_points.iter().filter(|s| s.after_point == i) {
            if s.kind.is_bifurcation() {
                out.push(Vertex {
                    x: s.omega,
                    y: s.t_db[d],
                    class: None,
                });
            }
        }
    }
    out.retain(|v| v.x.is_finite() && v.x > 0.0 && v.y.is_finite());
    out
}

/// Ω range of the figure (shared by all panels).
pub fn omega_range(doc: &Document, linear: bool) -> (f64, f64) {
    let c = &doc.provenance.continuation;
    let mut lo = c.from.min(c.to);
    let mut hi = c.from.max(c.to);
    let branch_omegas = doc.branches.iter().flat_map(|b| &b.points).map(|p| p.omega);
    for w in branch_omegas.chain(sweep_points(doc).map(|p| p.omega)) {
        lo = lo.min(w);
        hi = hi.max(w);
    }
    if linear {
        if let Some(l) = &doc.linear_counterpart {
            for &w in &l.omega {
                lo = lo.min(w);
                hi = hi.max(w);
            }
        }
    }
    if !(lo > 0.0 && hi > lo) {
        (lo.max(1e-3), (lo.max(1e-3)) * 10.0)
    } else {
        (lo, hi)
    }
}

/// Every time-domain point of the document.
fn sweep_points(doc: &Document) -> impl Iterator<Item = &SweepPoint> {
    doc.time_domain
        .iter()
        .flat_map(|t| &t.sweeps)
        .flat_map(|s| &s.points)
}

fn db_range(doc: &Document, d: usize, linear: bool) -> (f64, f64) {
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 0.0;
    let mut take = |v: f64| {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    doc.branches
        .iter()
        .flat_map(|b| &b.points)
        .for_each(|p| take(p.t_db[d]));
    sweep_points(doc).for_each(|p| take(p.t_ns_db[d]));
    if linear {
        if let Some(l) = &doc.linear_counterpart {
            l.t_db.iter().for_each(|t| take(t[d]));
        }
    }
    let pad = (0.06 * (hi - lo)).max(1.0);
    (lo - pad, hi + pad)
}

/// Draws the panel of DOF `d` into `area`; `legend` adds the legend box.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    doc: &Document,
    d: usize,
    omega: (f64, f64),
    linear: bool,
    legend: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (ylo, yhi) = db_range(doc, d, linear);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("T({})", doc.dofs[d]), (FAMILY, 20))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(56)
        .build_cartesian_2d((omega.0..omega.1).log_scale(), ylo..yhi)?;
    styles::mesh_and_reference(&mut chart, ("Ω", "T [dB]"), omega)?;

    if linear {
        if let Some(l) = &doc.linear_counterpart {
            let pts: Vec<(f64, f64)> = l
                .omega
                .iter()
                .zip(&l.t_db)
                .map(|(w, t)| (*w, t[d]))
                .filter(|p| p.1.is_finite())
                .collect();
            let s =
                chart.draw_series(LineSeries::new(pts, styles::LINEAR_COLOUR.stroke_width(1)))?;
            if legend {
                s.label("linear counterpart").legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], styles::LINEAR_COLOUR.stroke_width(1))
                });
            }
        }
    }

    let mut labelled = [false; 3];
    for (b, branch) in doc.branches.iter().enumerate() {
        let colour = styles::branch_colour(b);
        let style = colour.stroke_width(styles::BRANCH_WIDTH);
        let name = format!("{:?} {}", branch.kind, branch.id).to_lowercase();
        let mut named = false;
        for (class, pts) in styles::split(&vertices(doc, b, d)) {
            if pts.len() < 2 {
                continue;
            }
            let (slot, text) = match class {
                LineClass::Solid => (0, format!("{name}: stable / not classified")),
                LineClass::Dashed => (1, format!("{name}: unstable")),
                LineClass::Dotted => (2, format!("{name}: marginal")),
            };
            let series = styles::draw_run(&mut chart, pts, class, style)?;
            if legend && b > 0 && !named {
                // Other branches: one entry each, in their colour; the line styles are the main
                // branch's entries.
                named = true;
                series
                    .label(name.clone())
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], style));
            }
            if legend && b == 0 && !labelled[slot] {
                labelled[slot] = true;
                series
                    .label(text)
                    .legend(move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                        match class {
                            LineClass::Solid => {
                                PathElement::new([(x, y), (x + 24, y)], style).into_dyn()
                            }
                            LineClass::Dashed => {
                                DashedPathElement::new([(x, y), (x + 24, y)], 7, 4, style)
                                    .into_dyn()
                            }
                            LineClass::Dotted => {
                                DashedPathElement::new([(x, y), (x + 24, y)], 2, 3, style)
                                    .into_dyn()
                            }
                        }
                    });
            }
        }
    }

    for (k, sweep) in doc.time_domain.iter().flat_map(|t| &t.sweeps).enumerate() {
        let colour = styles::SWEEP_COLOURS[k % styles::SWEEP_COLOURS.len()];
        let marker = colour.stroke_width(1);
        let circles = sweep
            .points
            .iter()
            .filter(|p| p.t_ns_db[d].is_finite())
            .map(|p| Circle::new((p.omega, p.t_ns_db[d]), styles::SWEEP_RADIUS, marker));
        let series = chart.draw_series(circles)?;
        if legend {
            let name = match sweep.direction {
                Direction::Up => "time domain (Eq. 17), up sweep",
                Direction::Down => "time domain (Eq. 17), down sweep",
            };
            series
                .label(name)
                .legend(move |(x, y)| Circle::new((x + 12, y), styles::SWEEP_RADIUS, marker));
        }
    }

    let located = |kind: SpecialType| -> Vec<(f64, f64)> {
        doc.branches
            .iter()
            .flat_map(|b| &b.special_points)
            .filter(|s| s.kind == kind && s.t_db[d].is_finite())
            .map(|s| (s.omega, s.t_db[d]))
            .collect()
    };
    let fold_style = styles::FOLD_COLOUR.stroke_width(2);
    let folds = located(SpecialType::Fold);
    if !folds.is_empty() {
        let s = chart.draw_series(folds.iter().map(|&p| Cross::new(p, 6, fold_style)))?;
        if legend {
            s.label("fold")
                .legend(move |(x, y)| Cross::new((x + 12, y), 5, fold_style));
        }
    }
    for (kind, text) in [
        (SpecialType::NeimarkSacker, "Neimark–Sacker"),
        (SpecialType::PeriodDoubling, "period doubling"),
        (SpecialType::BranchPoint, "branch point"),
    ] {
        let points = located(kind);
        if points.is_empty() {
            continue;
        }
        let style = styles::bifurcation_colour(kind).stroke_width(2);
        let s = chart.draw_series(points.iter().map(|&p| TriangleMarker::new(p, 5, style)))?;
        if legend {
            s.label(text)
                .legend(move |(x, y)| TriangleMarker::new((x + 12, y), 5, style));
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(0x88, 0x88, 0x88))
            .label_font((FAMILY, 13))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn grids() {
        assert_eq!(super::grid(6), (2, 3));
        assert_eq!(super::grid(1), (1, 1));
        assert_eq!(super::grid(4), (2, 2));
    }
}
