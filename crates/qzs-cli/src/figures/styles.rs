//! Line classes by stability label (solid where stable or not classified, dashed where unstable,
//! dotted where marginal), colours, markers, and the split of a branch into layers of one class.

use crate::plot::{Layer, LineClass, Look, Marker, Rgb};
use qzs_model::response::document::{SpecialType, Stability};

impl Rgb {
    /// `#RRGGBB`.
    pub fn hex(self) -> String {
        format!("#{:02X}{:02X}{:02X}", self.0, self.1, self.2)
    }

    /// `#RRGGBB` as a colour (black if malformed).
    pub fn parse(text: &str) -> Rgb {
        let hex = text.trim_start_matches('#');
        let byte = |k: usize| {
            hex.get(k..k + 2)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .unwrap_or(0)
        };
        Rgb(byte(0), byte(2), byte(4))
    }
}

/// The class a stability label is drawn with.
pub fn class_of(s: Stability) -> LineClass {
    match s {
        Stability::Stable | Stability::Unknown => LineClass::Solid,
        Stability::Unstable => LineClass::Dashed,
        Stability::Marginal => LineClass::Dotted,
    }
}

/// Marker shape, colour and legend text of each kind of located special point drawn: folds in
/// red, the others dark (shape tells the kind, so no branch colour is reused).
pub const SPECIAL_MARKERS: [(SpecialType, Marker, Rgb, &str); 4] = [
    (SpecialType::Fold, Marker::Cross, FOLD_COLOUR, "fold"),
    (
        SpecialType::NeimarkSacker,
        Marker::Diamond,
        MARKER_DARK,
        "Neimark–Sacker bifurcation",
    ),
    (
        SpecialType::PeriodDoubling,
        Marker::TriangleDown,
        MARKER_DARK,
        "period doubling",
    ),
    (
        SpecialType::BranchPoint,
        Marker::Triangle,
        MARKER_DARK,
        "branch point",
    ),
];

/// Colour of bifurcation markers other than folds.
const MARKER_DARK: Rgb = Rgb(0x22, 0x22, 0x22);
/// Colours of the time-domain sweeps: up, down.
pub const SWEEP_COLOURS: [Rgb; 2] = [Rgb(0x00, 0x00, 0x00), Rgb(0xC2, 0x18, 0x5B)];
/// Markers of the time-domain sweeps: up, down.
pub const SWEEP_MARKERS: [Marker; 2] = [Marker::Circle, Marker::Dot];
/// Stroke width of branches.
pub const BRANCH_WIDTH: u32 = 2;

/// Colour of the main branch.
pub const MAIN_COLOUR: Rgb = Rgb(0x1F, 0x77, 0xB4);
/// Colours of the detached branches (isolas), one each, cycled; none is the main branch's, the
/// fold markers', the linear counterpart's or a sweep's.
pub const ISOLA_COLOURS: [Rgb; 6] = [
    Rgb(0x2C, 0xA0, 0x2C),
    Rgb(0x94, 0x67, 0xBD),
    Rgb(0x8C, 0x56, 0x4B),
    Rgb(0x17, 0xBE, 0xCF),
    Rgb(0xBC, 0xBD, 0x22),
    Rgb(0xE3, 0x77, 0xC2),
];
/// Colours of branches connected to the main one (branch switching), cycled.
pub const CONNECTED_COLOURS: [Rgb; 2] = [Rgb(0x39, 0x3B, 0x79), Rgb(0x63, 0x79, 0x39)];

/// The colour of the `k`-th branch (0-based) among those of its kind.
pub fn branch_colour(kind: qzs_model::response::document::BranchKind, k: usize) -> Rgb {
    use qzs_model::response::document::BranchKind;
    match kind {
        BranchKind::Main => MAIN_COLOUR,
        BranchKind::Isola => ISOLA_COLOURS[k % ISOLA_COLOURS.len()],
        BranchKind::Connected => CONNECTED_COLOURS[k % CONNECTED_COLOURS.len()],
    }
}

/// Colour of fold markers.
pub const FOLD_COLOUR: Rgb = Rgb(0xD6, 0x27, 0x28);
/// Colour of the linear-counterpart overlay.
pub const LINEAR_COLOUR: Rgb = Rgb(0xFF, 0x7F, 0x0E);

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

/// The runs of [`split`] as layers of `colour` and stroke `width`.
pub fn layers(vertices: &[Vertex], colour: Rgb, width: u32) -> Vec<Layer> {
    split(vertices)
        .into_iter()
        .map(|(class, points)| Layer {
            look: Look::Line {
                class,
                colour,
                width,
            },
            points,
        })
        .collect()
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
