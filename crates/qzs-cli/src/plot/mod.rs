//! The drawing layer: a [`Figure`] ([`scene`]) drawn as SVG by plotters ([`chart`]) and
//! rasterised from that SVG by resvg ([`png()`]), so both formats show the same picture. It knows
//! no document: what each figure shows is built in `crate::figures`.

pub mod chart;
mod raster;
pub mod scene;
pub mod text;
pub mod ticks;

pub use raster::png;
pub use scene::{Axis, Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};
