//! What every plot of the tool is made of: a titled grid of panels, each with its axes, labelled
//! layers (polylines split by line class, markers) and legend entries. Trace and sweep documents
//! ([`super::document`]) and figure documents ([`super::figure`]) are turned into a [`Figure`];
//! [`super::draw`] is the one renderer of it.

use super::styles::{LineClass, Vertex};
pub use crate::output::figure::{LegendPosition, Scale};
use plotters::style::RGBColor;

/// A whole plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title over the panels.
    pub title: String,
    /// Size in pixels (width, height), title included.
    pub size: (u32, u32),
    /// Margin around each panel, pixels.
    pub margin: u32,
    /// Width of the vertical axis' label area of each panel, pixels.
    pub y_label_area: u32,
    /// Panels in reading order, laid out by [`grid`].
    pub panels: Vec<Panel>,
}

/// One panel: a Cartesian chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption over the chart.
    pub title: String,
    /// Title of the horizontal axis.
    pub x_label: String,
    /// Title of the vertical axis.
    pub y_label: String,
    /// Scale of the horizontal axis (the vertical one is linear).
    pub x_scale: Scale,
    /// Horizontal range (also the extent of the 0 reference line).
    pub x_range: (f64, f64),
    /// Vertical range.
    pub y_range: (f64, f64),
    /// Where the legend box goes; None: no legend box.
    pub legend: Option<LegendPosition>,
    /// Layers in drawing order (later ones on top).
    pub layers: Vec<Layer>,
    /// Legend entries, top to bottom.
    pub entries: Vec<Entry>,
}

/// Something drawn in a panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Layer {
    /// A polyline split into runs by the class of its vertices ([`super::styles::split`]); runs
    /// of fewer than two vertices are not drawn.
    Line {
        /// Vertices in order.
        vertices: Vec<Vertex>,
        /// Stroke colour.
        colour: RGBColor,
        /// Stroke width, pixels.
        width: u32,
    },
    /// One marker at each point.
    Markers {
        /// Marker shape.
        marker: Marker,
        /// Positions.
        points: Vec<(f64, f64)>,
        /// Stroke colour.
        colour: RGBColor,
    },
}

/// A marker shape, each with its size and stroke width in the chart and in the legend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Hollow circle (time-domain sweeps).
    Circle,
    /// Cross (folds).
    Cross,
    /// Triangle (bifurcations other than folds).
    Triangle,
}

/// A legend entry: a sample and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Text.
    pub label: String,
    /// What the sample shows.
    pub sample: Sample,
}

/// The sample of a legend entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sample {
    /// A short line of a class.
    Line {
        /// Line class.
        class: LineClass,
        /// Colour.
        colour: RGBColor,
        /// Stroke width, pixels.
        width: u32,
    },
    /// One marker.
    Marker {
        /// Shape.
        marker: Marker,
        /// Colour.
        colour: RGBColor,
    },
}

/// Height of the title strip of every figure, pixels.
pub const TITLE: u32 = 44;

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

/// Vertices `(x, y)` of one class, the finite ones.
pub fn plain(class: LineClass, x: &[f64], y: &[f64]) -> Vec<Vertex> {
    x.iter()
        .zip(y)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(&x, &y)| Vertex {
            x,
            y,
            class: Some(class),
        })
        .collect()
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
