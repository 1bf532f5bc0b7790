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
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Draw the horizontal line y = 0.
    pub zero_line: bool,
    /// A horizontal interval shaded over the whole height.
    pub band: Option<(f64, f64)>,
    /// Layers in drawing order (later ones on top).
    pub layers: Vec<Layer>,
}

/// Points (data coordinates) drawn in one look: a polyline (clipped to the plotting area),
/// markers (those inside it) or a filled polygon.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    pub look: Look,
    pub points: Vec<(f64, f64)>,
}

/// A legend entry: its label (`_` starts a subscript, see [`super::text`]) and a sample of a look.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub label: String,
    pub look: Look,
}

/// How points are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// A polyline of a stroke pattern, colour and width in pixels; in a legend, a short line.
    Line {
        class: LineClass,
        colour: Rgb,
        width: u32,
    },
    /// One marker per point; in a legend, one marker.
    Markers { marker: Marker, colour: Rgb },
    /// A closed polygon filled at an opacity (0 to 1), no outline; in a legend, a filled square.
    Area { colour: Rgb, opacity: f64 },
}

/// One axis: its scale and range of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub scale: Scale,
    pub range: (f64, f64),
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
