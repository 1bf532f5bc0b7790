//! What the drawing layer draws: a titled grid of panels, each a Cartesian chart with layers of
//! points drawn in one [`Look`], and one legend for the whole figure.

use serde::{Deserialize, Serialize};

/// A whole plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title over the panels.
    pub title: String,
    /// Size in pixels of one panel's cell (axes, labels and caption included).
    pub cell: (u32, u32),
    /// Panels in reading order, `columns` per row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// The legend, top to bottom (drawn right of the panels, over no data).
    pub legend: Vec<Entry>,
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
    /// Scale of the horizontal axis.
    pub x_scale: Scale,
    /// Scale of the vertical axis.
    pub y_scale: Scale,
    /// Horizontal range.
    pub x_range: (f64, f64),
    /// Vertical range.
    pub y_range: (f64, f64),
    /// Draw the horizontal line y = 0.
    pub zero_line: bool,
    /// A horizontal interval shaded over the whole height.
    pub band: Option<(f64, f64)>,
    /// Layers in drawing order (later ones on top).
    pub layers: Vec<Layer>,
}

/// Points drawn in one look: a polyline (clipped to the plotting area), markers (those inside
/// it) or a filled polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// How the points are drawn.
    pub look: Look,
    /// Points, in data coordinates.
    pub points: Vec<(f64, f64)>,
}

/// A legend entry: its text (`_` starts a subscript, see [`super::text`]) and a sample of a look.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Text.
    pub label: String,
    /// What the sample shows.
    pub look: Look,
}

/// How points are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// A polyline; in a legend, a short line.
    Line {
        /// Stroke pattern.
        class: LineClass,
        /// Colour.
        colour: Rgb,
        /// Stroke width, pixels.
        width: u32,
    },
    /// One marker per point; in a legend, one marker.
    Markers {
        /// Shape.
        marker: Marker,
        /// Colour.
        colour: Rgb,
    },
    /// A closed polygon filled with no outline; in a legend, a filled square.
    Area {
        /// Colour.
        colour: Rgb,
        /// Opacity, 0 to 1.
        opacity: f64,
    },
}

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Linear.
    Linear,
    /// Logarithmic (base 10 ticks).
    Log,
}

/// An opaque colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// Stroke pattern of a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineClass {
    /// Solid.
    Solid,
    /// Dashed.
    Dashed,
    /// Dotted.
    Dotted,
}

/// A marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Hollow circle.
    Circle,
    /// Small filled dot.
    Dot,
    /// Hollow square.
    Square,
    /// Small thin cross, light enough that a curve under it stays visible.
    Cross,
    /// Hollow upward triangle.
    Triangle,
    /// Hollow downward triangle.
    TriangleDown,
    /// Hollow diamond.
    Diamond,
}
