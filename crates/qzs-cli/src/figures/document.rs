//! A trace or sweep [`Document`] as a [`Figure`]: one panel per DOF with a log Ω axis and a dB
//! axis (T of Eq. 16; a base-excited model file's displacement transmissibility; a model file's
//! first-harmonic amplitude on a linear axis instead), the branches split by stability (each
//! branch in its colour: main, each isola, each connected branch), the linear counterpart, the
//! time-domain sweeps (up: hollow circles, down: dots, points that are not period-1: squares),
//! fold and bifurcation markers, a backbone of `nma` over a model file's amplitudes, one legend,
//! and a detail panel per DOF over the fold band when the branches fold.

use super::panels;
use super::styles::{self, class_of, Vertex};
use crate::plot::{Axis, Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};
use qzs_model::response::document::{
    BaseResponseDoc, BranchDoc, BranchKind, Document, Provenance, SpecialType, Stability,
};
use qzs_model::response::nonlinear_modes::ModesDocument;
use qzs_model::time_domain::{Direction, Status, SweepPoint};

/// Cell of one panel, pixels.
pub(super) const CELL: (u32, u32) = (500, 360);

/// What the panels plot of each point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    /// T in dB (Eq. 16), `t_db`: the built-in models.
    ForceDb,
    /// A model file's first-harmonic amplitude, `amplitude`.
    Amplitude,
    /// A base-excited model file's displacement transmissibility in dB, 20 log10 of
    /// `base.transmissibility`.
    BaseDb,
}

impl Quantity {
    /// The base transmissibility when every point has it, else the amplitude when every point
    /// has it, else T.
    fn of(doc: &Document) -> Self {
        let points = || doc.branches.iter().flat_map(|b| &b.points);
        if doc.branches.is_empty() {
            Quantity::ForceDb
        } else if points().all(|p| p.base.is_some()) {
            Quantity::BaseDb
        } else if points().all(|p| p.amplitude.is_some()) {
            Quantity::Amplitude
        } else {
            Quantity::ForceDb
        }
    }

    /// The value for DOF `d` from a point's or special point's fields.
    fn value(
        self,
        d: usize,
        t_db: &[f64],
        amplitude: &Option<Vec<f64>>,
        base: &Option<BaseResponseDoc>,
    ) -> f64 {
        let at = |v: Option<&Vec<f64>>| v.and_then(|v| v.get(d).copied()).unwrap_or(f64::NAN);
        match self {
            Quantity::ForceDb => t_db[d],
            Quantity::Amplitude => at(amplitude.as_ref()),
            Quantity::BaseDb => 20.0 * at(base.as_ref().map(|b| &b.transmissibility)).log10(),
        }
    }

    /// Whether the axis is in dB (with the 0 dB line, and the time-domain T beside it).
    fn is_db(self) -> bool {
        self != Quantity::Amplitude
    }
}

/// Vertices of branch `b` for DOF `d`: points, with located bifurcations in between.
fn vertices(doc: &Document, b: usize, d: usize) -> Vec<Vertex> {
    let branch = &doc.branches[b];
    let q = Quantity::of(doc);
    let mut out = Vec::with_capacity(branch.points.len() + branch.special_points.len());
    for (i, p) in branch.points.iter().enumerate() {
        out.push(Vertex {
            x: p.lambda(),
            y: q.value(d, &p.t_db, &p.amplitude, &p.base),
            class: Some(class_of(p.stability)),
        });
        for s in branch.special_points.iter().filter(|s| s.after_point == i) {
            if s.kind.is_bifurcation() {
                out.push(Vertex {
                    x: s.lambda(),
                    y: q.value(d, &s.t_db, &s.amplitude, &s.base),
                    class: None,
                });
            }
        }
    }
    out.retain(|v| v.x.is_finite() && v.x > 0.0 && v.y.is_finite());
    out
}

/// Range of the figure's continued parameter, Ω or that of `trace --vary` (shared by all
/// panels).
pub(super) fn omega_range(doc: &Document, linear: bool) -> (f64, f64) {
    let c = &doc.provenance.continuation;
    let mut lo = c.from.min(c.to);
    let mut hi = c.from.max(c.to);
    let branch_omegas = doc
        .branches
        .iter()
        .flat_map(|b| &b.points)
        .map(|p| p.lambda());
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
        // 1.5 % of the log width on each side: a marker at either end is drawn whole.
        let f = ((hi / lo).ln() * 0.015).exp();
        (lo / f, hi * f)
    }
}

/// Every time-domain point of the document.
fn sweep_points(doc: &Document) -> impl Iterator<Item = &SweepPoint> {
    doc.time_domain
        .iter()
        .flat_map(|t| &t.sweeps)
        .flat_map(|s| &s.points)
}

pub(super) fn db_range(doc: &Document, d: usize, linear: bool) -> (f64, f64) {
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 0.0;
    let mut take = |v: f64| {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    let q = Quantity::of(doc);
    doc.branches
        .iter()
        .flat_map(|b| &b.points)
        .for_each(|p| take(q.value(d, &p.t_db, &p.amplitude, &p.base)));
    if q.is_db() {
        sweep_points(doc).for_each(|p| take(p.t_ns_db[d]));
    }
    if linear {
        if let Some(l) = &doc.linear_counterpart {
            l.t_db.iter().for_each(|t| take(t[d]));
        }
    }
    let pad = match q.is_db() {
        true => (0.06 * (hi - lo)).max(1.0),
        false => 0.06 * (hi - lo).max(f64::MIN_POSITIVE),
    };
    (lo - pad, hi + pad)
}

/// The legend name of a branch: `main branch`, `isola 3`, `connected 2`.
pub fn branch_name(branch: &BranchDoc) -> String {
    match branch.kind {
        BranchKind::Main => "main branch".into(),
        BranchKind::Isola => format!("isola {}", branch.id),
        BranchKind::Connected => format!("connected {}", branch.id),
    }
}

/// The colour of every branch of `doc`: the main one's, and one of its own per isola and per
/// connected branch (counted by kind, in document order).
pub fn branch_colours(doc: &Document) -> Vec<Rgb> {
    let mut seen = [0usize; 3];
    doc.branches
        .iter()
        .map(|b| {
            let k = &mut seen[b.kind as usize];
            *k += 1;
            styles::branch_colour(b.kind, *k - 1)
        })
        .collect()
}

/// The legend entries of the line classes drawn (`drawn[class]`): what solid, dashed and dotted
/// mean. Solid is named only next to another class, or when no label was computed.
fn class_entries(drawn: [bool; 3], computed: bool, legend: &mut Vec<Entry>) {
    let others = drawn[LineClass::Dashed as usize] || drawn[LineClass::Dotted as usize];
    let shown = [drawn[0] && others && computed, drawn[1], drawn[2]];
    panels::add_class_entries(legend, shown, styles::BRANCH_WIDTH);
}

/// The band of the continued parameter from the lowest to the highest fold of the main branches (of every branch if no
/// main one folds); `None` without folds.
fn fold_band(doc: &Document) -> Option<(f64, f64)> {
    let folds = |main: bool| {
        doc.branches
            .iter()
            .filter(move |b| !main || b.kind == BranchKind::Main)
            .flat_map(|b| &b.special_points)
            .map(|s| (s.kind, s.lambda()))
            .filter(|&(kind, l)| kind == SpecialType::Fold && l.is_finite() && l > 0.0)
            .map(|(_, l)| l)
    };
    let band = |it: &mut dyn Iterator<Item = f64>| {
        it.fold(None, |b: Option<(f64, f64)>, w| {
            Some(b.map_or((w, w), |(lo, hi)| (lo.min(w), hi.max(w))))
        })
    };
    band(&mut folds(true)).or_else(|| band(&mut folds(false)))
}

/// A time-domain point counts as periodic when it settled on period 1.
fn periodic(p: &SweepPoint) -> bool {
    p.status == Status::Periodic
}

/// Colour of a backbone drawn over the branches.
const BACKBONE_COLOUR: Rgb = Rgb(0x00, 0x00, 0x00);

/// The backbone's first-harmonic amplitude of channel `d` against its ω, as a line over the
/// branches of an amplitude panel, and its legend entry.
fn add_backbone(
    layers: &mut Vec<Layer>,
    legend: &mut Vec<Entry>,
    backbone: &ModesDocument,
    d: usize,
) {
    let look = Look::Line {
        class: LineClass::Solid,
        colour: BACKBONE_COLOUR,
        width: 1,
    };
    let points = backbone
        .points
        .iter()
        .filter_map(|p| Some((p.omega, *p.first_harmonic.get(d)?)))
        .filter(|(w, a)| w.is_finite() && a.is_finite())
        .collect();
    layers.push(Layer { look, points });
    let label = format!("backbone of mode {} (nma)", backbone.mode);
    panels::add_entry(legend, Entry { label, look });
}

/// The panel of DOF `d`, its legend entries added to `legend`; a model file's amplitude panel
/// also shows `backbone`.
fn panel(
    doc: &Document,
    d: usize,
    (omega, linear): ((f64, f64), bool),
    backbone: Option<&ModesDocument>,
    legend: &mut Vec<Entry>,
) -> Panel {
    let mut layers = Vec::new();
    if let Some(l) = doc.linear_counterpart.as_ref().filter(|_| linear) {
        let t: Vec<f64> = l.t_db.iter().map(|t| t[d]).collect();
        let look = Look::Line {
            class: LineClass::Solid,
            colour: styles::LINEAR_COLOUR,
            width: 1,
        };
        layers.push(Layer {
            look,
            points: panels::finite(&l.omega, &t),
        });
        let label = "linear counterpart".into();
        panels::add_entry(legend, Entry { label, look });
    }
    let colours = branch_colours(doc);
    let mut drawn = [false; 3];
    let mut computed = false;
    for (b, branch) in doc.branches.iter().enumerate() {
        let (colour, width) = (colours[b], styles::BRANCH_WIDTH);
        let runs = styles::layers(&vertices(doc, b, d), colour, width);
        for run in runs.iter().filter(|r| r.points.len() >= 2) {
            if let Look::Line { class, .. } = run.look {
                drawn[class as usize] = true;
            }
        }
        let unknown = branch
            .points
            .iter()
            .all(|p| p.stability == Stability::Unknown);
        computed |= !unknown;
        // One entry per branch, in its colour; the classes' entries say what the strokes mean.
        let label = if unknown {
            format!("{} (stability not computed)", branch_name(branch))
        } else {
            branch_name(branch)
        };
        let look = Look::Line {
            class: LineClass::Solid,
            colour,
            width,
        };
        panels::add_entry(legend, Entry { label, look });
        layers.extend(runs);
    }
    class_entries(drawn, computed, legend);
    let q = Quantity::of(doc);
    if let (Quantity::Amplitude, Some(backbone)) = (q, backbone) {
        add_backbone(&mut layers, legend, backbone, d);
    }
    let sweeps = doc.time_domain.iter().filter(|_| q.is_db());
    for sweep in sweeps.flat_map(|t| &t.sweeps) {
        let k = match sweep.direction {
            Direction::Up => 0,
            Direction::Down => 1,
        };
        let (colour, marker) = (styles::SWEEP_COLOURS[k], styles::SWEEP_MARKERS[k]);
        let name = ["up", "down"][k];
        for (is_periodic, marker, label) in [
            (true, marker, format!("time domain (Eq. 17), {name} sweep")),
            (
                false,
                Marker::Square,
                format!("time domain (Eq. 17), {name} sweep, not period-1"),
            ),
        ] {
            let points: Vec<(f64, f64)> = sweep
                .points
                .iter()
                .filter(|p| periodic(p) == is_periodic && p.t_ns_db[d].is_finite())
                .map(|p| (p.omega, p.t_ns_db[d]))
                .collect();
            panels::add_markers(&mut layers, legend, (marker, colour), points, label);
        }
    }
    for (kind, marker, colour, text) in styles::SPECIAL_MARKERS {
        let points: Vec<(f64, f64)> = doc
            .branches
            .iter()
            .flat_map(|b| &b.special_points)
            .filter(|s| s.kind == kind)
            .map(|s| (s.lambda(), q.value(d, &s.t_db, &s.amplitude, &s.base)))
            .filter(|(_, y)| y.is_finite())
            .collect();
        panels::add_markers(&mut layers, legend, (marker, colour), points, text.into());
    }
    let name = doc
        .dofs
        .get(d)
        .unwrap_or_else(|| &doc.outputs[d - doc.dofs.len()]);
    let (title, y_label) = match q {
        Quantity::ForceDb => (format!("T({name})"), "T [dB]"),
        Quantity::Amplitude => (format!("amplitude({name})"), "first-harmonic amplitude"),
        Quantity::BaseDb => (format!("|u_abs|/Y({name})"), "|u_abs|/Y [dB]"),
    };
    Panel {
        title,
        x_label: x_label(&doc.provenance),
        y_label: y_label.into(),
        x: Axis {
            scale: Scale::Log,
            range: omega,
        },
        y: Axis {
            scale: Scale::Linear,
            range: db_range(doc, d, linear),
        },
        zero_line: q.is_db(),
        band: fold_band(doc),
        layers,
    }
}

/// The x axis's label: Ω, or the key of `trace --vary` at its Ω.
fn x_label(p: &Provenance) -> String {
    let name = crate::output::format::continued_name(p);
    match p.continuation.omega {
        Some(w) => format!("{name} (Ω = {})", crate::output::format::sig(w)),
        None => name.into(),
    }
}

/// The figure's title: the quantity, the model, and the balance's highest harmonic when the
/// document holds harmonic-balance branches (a time-domain sweep involves no balance).
pub(super) fn title(doc: &Document) -> String {
    let p = &doc.provenance;
    let what = match (
        p.strut_model.is_some(),
        doc.branches.is_empty(),
        Quantity::of(doc),
    ) {
        (_, false, Quantity::Amplitude) => "First-harmonic amplitude",
        (_, false, Quantity::BaseDb) => "Displacement transmissibility",
        (true, _, _) => "Force transmissibility",
        (false, false, _) => "Force/moment transmissibility",
        (false, true, _) => "Force/moment transmissibility, time domain (Eq. 17)",
    };
    let model = crate::plot::text::literal(&crate::output::format::model_phrase(p));
    if doc.branches.is_empty() {
        format!("{what} · {model}")
    } else {
        format!(
            "{what} · {model} · harmonic balance H = {}",
            p.harmonics.max_harmonic
        )
    }
}

impl Figure {
    /// The plot of `dofs` (indices into `doc.dofs`) of a trace or sweep document, and of a model
    /// file's outputs after them; `linear` adds the linear counterpart when the document holds
    /// it. Where the branches fold, a detail panel per DOF zooms on the fold band
    /// ([`panels::with_details`]). With a model file's amplitudes, `backbone` (of the same
    /// model) is drawn over the branches: its first-harmonic amplitude against its ω.
    pub fn of_document(
        doc: &Document,
        dofs: &[usize],
        linear: bool,
        backbone: Option<&ModesDocument>,
    ) -> Figure {
        let omega = omega_range(doc, linear);
        let mut legend = Vec::new();
        let outputs = match Quantity::of(doc) {
            Quantity::ForceDb => 0..0,
            _ => doc.dofs.len()..doc.dofs.len() + doc.outputs.len(),
        };
        let channels: Vec<usize> = dofs.iter().copied().chain(outputs).collect();
        let panels = channels
            .iter()
            .map(|&d| panel(doc, d, (omega, linear), backbone, &mut legend))
            .collect();
        panels::with_details(Figure {
            title: title(doc),
            cell: CELL,
            panels,
            columns: panels::grid(channels.len()).1,
            legend,
        })
    }
}
