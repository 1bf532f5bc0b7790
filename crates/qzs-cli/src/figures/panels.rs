//! What the figures share: the grid of panels, legend entries, and detail panels. Where a
//! branch folds, the response is multivalued over a band of Ω that is a small part of a log axis
//! over three decades; [`with_details`] adds, per panel with such a band, a detail panel over that
//! band alone (linear Ω) with the same layers.

use crate::output::format::short4;
use crate::plot::{Axis, Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};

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

/// The finite points `(x, y)`.
pub fn finite(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(&x, &y)| (x, y))
        .collect()
}

/// Appends `entry` unless an equal one is there: one legend line per label and sample.
pub fn add_entry(legend: &mut Vec<Entry>, entry: Entry) {
    if !legend.contains(&entry) {
        legend.push(entry);
    }
}

/// A layer of `points` drawn as `marker` in `colour`, and its legend entry `label`; nothing when
/// there are no points.
pub fn add_markers(
    layers: &mut Vec<Layer>,
    legend: &mut Vec<Entry>,
    (marker, colour): (Marker, Rgb),
    points: Vec<(f64, f64)>,
    label: String,
) {
    if points.is_empty() {
        return;
    }
    let look = Look::Markers { marker, colour };
    layers.push(Layer { look, points });
    add_entry(legend, Entry { label, look });
}

/// Colour of the legend samples of the line classes (the branches' entries give the colours).
const CLASS_SAMPLE: Rgb = Rgb(0x44, 0x44, 0x44);

/// Adds what each line class means, in grey at `width`, for the classes `shown` (indexed by
/// [`LineClass`]: solid, dashed, dotted).
pub fn add_class_entries(legend: &mut Vec<Entry>, shown: [bool; 3], width: u32) {
    for (class, text) in [
        (LineClass::Solid, "stable (solid)"),
        (LineClass::Dashed, "unstable (dashed)"),
        (LineClass::Dotted, "marginal, |μ| ≈ 1 (dotted)"),
    ] {
        if shown[class as usize] {
            add_entry(
                legend,
                Entry {
                    label: text.into(),
                    look: Look::Line {
                        class,
                        colour: CLASS_SAMPLE,
                        width,
                    },
                },
            );
        }
    }
}

/// Fraction of the fold band's width (in ln Ω) added on each side of a detail panel.
pub const DETAIL_PAD: f64 = 0.12;
/// Fraction of the vertical extent added above and below the data of a panel.
pub const Y_PAD: f64 = 0.06;

/// The band `(lo, hi)` widened by [`DETAIL_PAD`] of its width in ln Ω on each side (and by 2 %
/// at least, for a band of a single fold).
fn padded_band((lo, hi): (f64, f64)) -> (f64, f64) {
    let f = ((hi / lo).ln() * DETAIL_PAD).max(0.02).exp();
    (lo / f, hi * f)
}

/// Vertical range `(lo, hi)` of the layers' points with x in `x_range`, padded by [`Y_PAD`];
/// `None` when no point lies there.
fn y_range_within(layers: &[Layer], (x_lo, x_hi): (f64, f64)) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut take = |x: f64, y: f64| {
        if x >= x_lo && x <= x_hi && y.is_finite() {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    };
    for &(x, y) in layers.iter().flat_map(|l| &l.points) {
        take(x, y);
    }
    (hi >= lo).then(|| {
        let pad = (Y_PAD * (hi - lo)).max(0.5);
        (lo - pad, hi + pad)
    })
}

/// The detail of panel `p` over its band (padded), linear in Ω, with the same layers; `None`
/// when the panel has no band or no data in it. Its caption names the band: "…, detail: Ω a–b".
pub fn detail(p: &Panel) -> Option<Panel> {
    let x_range = padded_band(p.band?);
    let y_range = y_range_within(&p.layers, x_range)?;
    Some(Panel {
        title: format!(
            "{}, detail: {} {}–{}",
            p.title,
            p.x_label,
            short4(x_range.0),
            short4(x_range.1)
        ),
        x: Axis {
            scale: Scale::Linear,
            range: x_range,
        },
        y: Axis {
            scale: Scale::Linear,
            range: y_range,
        },
        zero_line: p.zero_line && y_range.0 < 0.0 && y_range.1 > 0.0,
        band: None,
        ..p.clone()
    })
}

/// `fig` with a [`detail`] for each panel that has a band. Up to two overviews: each row is an
/// overview and its detail; more: the overviews' grid, then the details' grid below it.
pub fn with_details(mut fig: Figure) -> Figure {
    let details: Vec<Option<Panel>> = fig.panels.iter().map(detail).collect();
    if details.iter().all(Option::is_none) {
        return fig;
    }
    let overviews = std::mem::take(&mut fig.panels);
    if overviews.len() <= 2 {
        for (o, d) in overviews.into_iter().zip(details) {
            fig.panels.push(o);
            fig.panels.extend(d);
        }
        fig.columns = 2;
    } else {
        fig.panels = overviews;
        fig.panels.extend(details.into_iter().flatten());
    }
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids() {
        assert_eq!(grid(6), (2, 3));
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(4), (2, 2));
    }

    fn panel(band: Option<(f64, f64)>) -> Panel {
        let xs = [0.01, 0.05, 0.1, 0.2, 1.0];
        let ys = [0.0, 10.0, 30.0, -5.0, -20.0];
        Panel {
            title: "T(Fz)".into(),
            x_label: "Ω".into(),
            y_label: "T [dB]".into(),
            x: Axis {
                scale: Scale::Log,
                range: (0.01, 1.0),
            },
            y: Axis {
                scale: Scale::Linear,
                range: (-25.0, 35.0),
            },
            zero_line: true,
            band,
            layers: vec![Layer {
                look: Look::Line {
                    class: LineClass::Solid,
                    colour: Rgb(0, 0, 0),
                    width: 1,
                },
                points: finite(&xs, &ys),
            }],
        }
    }

    #[test]
    fn the_detail_spans_the_padded_band_and_the_data_in_it() {
        let d = detail(&panel(Some((0.05, 0.1)))).unwrap();
        // ln(0.1/0.05) · 0.12 = 0.0832: the band widened by e^0.0832 = 1.0867 on each side.
        assert!(
            (d.x.range.0 - 0.05 / 1.086_74).abs() < 1e-5,
            "{:?}",
            d.x.range
        );
        assert!(
            (d.x.range.1 - 0.1 * 1.086_74).abs() < 1e-5,
            "{:?}",
            d.x.range
        );
        // Points at Ω = 0.05 and 0.1 only: T 10 and 30 dB, padded by 6 % of 20 dB.
        assert_eq!(d.y.range, (10.0 - 1.2, 30.0 + 1.2));
        assert_eq!(d.title, "T(Fz), detail: Ω 0.04601–0.1087");
        assert!(d.x.scale == Scale::Linear && d.band.is_none());
        assert!(detail(&panel(None)).is_none());
    }

    #[test]
    fn details_pair_with_their_overviews() {
        let fig = with_details(Figure {
            title: String::new(),
            cell: (100, 100),
            panels: vec![panel(Some((0.05, 0.1))), panel(Some((0.05, 0.1)))],
            columns: 2,
            legend: Vec::new(),
        });
        let kinds: Vec<bool> = fig.panels.iter().map(|p| p.band.is_none()).collect();
        assert_eq!(kinds, [false, true, false, true]);
        assert_eq!(fig.columns, 2);
    }
}
