//! A trace or sweep [`Document`] as a [`Figure`]: one panel per DOF with a log Ω axis and a dB
//! axis, the branches split by stability, the linear counterpart, the time-domain sweeps, fold and
//! bifurcation markers, and the legend on the first panel.

use super::model::{self, Entry, Figure, Layer, LegendPosition, Marker, Panel, Sample, Scale};
use super::styles::{self, class_of, LineClass, Vertex};
use qzs_model::response::document::{Document, SpecialType};
use qzs_model::time_domain::{Direction, SweepPoint};

/// Panel size in pixels.
const PANEL: (u32, u32) = (520, 400);
/// Narrowest figure: the title (about 80 characters at 22 px) must fit over a single panel.
const MIN_WIDTH: u32 = 900;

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
fn omega_range(doc: &Document, linear: bool) -> (f64, f64) {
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

/// The legend text of the line class of the main branch `name`.
fn class_text(name: &str, class: LineClass) -> String {
    match class {
        LineClass::Solid => format!("{name}: stable / not classified"),
        LineClass::Dashed => format!("{name}: unstable"),
        LineClass::Dotted => format!("{name}: marginal"),
    }
}

/// The panel of DOF `d`; `legend` adds the legend.
fn panel(doc: &Document, d: usize, omega: (f64, f64), linear: bool, legend: bool) -> Panel {
    let mut layers = Vec::new();
    let mut entries = Vec::new();
    if let Some(l) = doc.linear_counterpart.as_ref().filter(|_| linear) {
        let t: Vec<f64> = l.t_db.iter().map(|t| t[d]).collect();
        let (colour, width) = (styles::LINEAR_COLOUR, 1);
        layers.push(Layer::Line {
            vertices: model::plain(LineClass::Solid, &l.omega, &t),
            colour,
            width,
        });
        entries.push(Entry {
            label: "linear counterpart".into(),
            sample: Sample::Line {
                class: LineClass::Solid,
                colour,
                width,
            },
        });
    }
    let mut labelled = [false; 3];
    for (b, branch) in doc.branches.iter().enumerate() {
        let (colour, width) = (styles::branch_colour(b), styles::BRANCH_WIDTH);
        let name = format!("{:?} {}", branch.kind, branch.id).to_lowercase();
        let vertices = vertices(doc, b, d);
        // The main branch has one entry per line class drawn; the others one entry each, in their
        // colour.
        let drawn = styles::split(&vertices)
            .into_iter()
            .filter(|(_, pts)| pts.len() >= 2)
            .map(|(class, _)| class);
        for class in drawn {
            let sample = |class| Sample::Line {
                class,
                colour,
                width,
            };
            if b == 0 && !labelled[class as usize] {
                labelled[class as usize] = true;
                entries.push(Entry {
                    label: class_text(&name, class),
                    sample: sample(class),
                });
            } else if b > 0 {
                entries.push(Entry {
                    label: name.clone(),
                    sample: sample(LineClass::Solid),
                });
                break;
            }
        }
        layers.push(Layer::Line {
            vertices,
            colour,
            width,
        });
    }
    for (k, sweep) in doc.time_domain.iter().flat_map(|t| &t.sweeps).enumerate() {
        let colour = styles::SWEEP_COLOURS[k % styles::SWEEP_COLOURS.len()];
        let points = sweep
            .points
            .iter()
            .filter(|p| p.t_ns_db[d].is_finite())
            .map(|p| (p.omega, p.t_ns_db[d]))
            .collect();
        layers.push(Layer::Markers {
            marker: Marker::Circle,
            points,
            colour,
        });
        let label = match sweep.direction {
            Direction::Up => "time domain (Eq. 17), up sweep",
            Direction::Down => "time domain (Eq. 17), down sweep",
        };
        entries.push(Entry {
            label: label.into(),
            sample: Sample::Marker {
                marker: Marker::Circle,
                colour,
            },
        });
    }
    for (kind, marker, colour, text) in [
        (
            SpecialType::Fold,
            Marker::Cross,
            styles::FOLD_COLOUR,
            "fold",
        ),
        (
            SpecialType::NeimarkSacker,
            Marker::Triangle,
            styles::bifurcation_colour(SpecialType::NeimarkSacker),
            "Neimark–Sacker",
        ),
        (
            SpecialType::PeriodDoubling,
            Marker::Triangle,
            styles::bifurcation_colour(SpecialType::PeriodDoubling),
            "period doubling",
        ),
        (
            SpecialType::BranchPoint,
            Marker::Triangle,
            styles::bifurcation_colour(SpecialType::BranchPoint),
            "branch point",
        ),
    ] {
        let points: Vec<(f64, f64)> = doc
            .branches
            .iter()
            .flat_map(|b| &b.special_points)
            .filter(|s| s.kind == kind && s.t_db[d].is_finite())
            .map(|s| (s.omega, s.t_db[d]))
            .collect();
        if points.is_empty() {
            continue;
        }
        layers.push(Layer::Markers {
            marker,
            points,
            colour,
        });
        entries.push(Entry {
            label: text.into(),
            sample: Sample::Marker { marker, colour },
        });
    }
    Panel {
        title: format!("T({})", doc.dofs[d]),
        x_label: "Ω".into(),
        y_label: "T [dB]".into(),
        x_scale: Scale::Log,
        x_range: omega,
        y_range: db_range(doc, d, linear),
        legend: legend.then_some(LegendPosition::LowerLeft),
        entries: if legend { entries } else { Vec::new() },
        layers,
    }
}

fn title(doc: &Document) -> String {
    let p = &doc.provenance;
    let what = if p.strut_model.is_some() {
        "Force transmissibility"
    } else {
        "Force/moment transmissibility"
    };
    format!(
        "{what} · {} · H = {}",
        crate::output::format::model_phrase(p),
        p.harmonics.max_harmonic
    )
}

impl Figure {
    /// The plot of `dofs` (indices into `doc.dofs`) of a trace or sweep document; `linear` adds
    /// the linear counterpart when the document holds it.
    pub fn of_document(doc: &Document, dofs: &[usize], linear: bool) -> Figure {
        let (rows, cols) = model::grid(dofs.len());
        let omega = omega_range(doc, linear);
        Figure {
            title: title(doc),
            size: (
                (PANEL.0 * cols as u32).max(MIN_WIDTH),
                PANEL.1 * rows as u32 + model::TITLE,
            ),
            margin: 10,
            y_label_area: 56,
            panels: dofs
                .iter()
                .enumerate()
                .map(|(k, &d)| panel(doc, d, omega, linear, k == 0))
                .collect(),
        }
    }
}
