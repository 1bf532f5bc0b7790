//! Axes as plotters draws them: every axis linear in its drawing coordinate (ln of the value on
//! a log axis), with the key points handed to plotters' mesh. Log axes are labelled at 1, 2 and
//! 5 × 10^k when they span at most four decades (at every decade beyond), with grid lines at the
//! other integers × 10^k; plotters' own log key points start at the first whole decade, which
//! leaves a range such as Ω 0.2 to 3 with the one label 1. Linear axes take plotters' nice steps.
//! plotters' `WithKeyPoints` would carry such points, but its mesh needs a `ValueFormatter` that
//! `WithKeyPoints<RangedCoordf64>` lacks (0.3.7): [`Keyed`] is that coordinate.

use super::scene::{Axis, Scale};
use crate::output::format::short4;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A linear plotters coordinate with given labelled (bold) and grid-only (light) key points.
pub struct Keyed {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Keyed {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(v, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let light = hint.weight().allow_light_points();
        if light { &self.light } else { &self.bold }.clone()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Largest number of decades a log axis labels at 1, 2 and 5 × 10^k.
const LOG_125_DECADES: f64 = 4.0;

impl Axis {
    /// The drawing coordinate of value `v`.
    pub fn at(self, v: f64) -> f64 {
        match self.scale {
            Scale::Log => v.ln(),
            Scale::Linear => v,
        }
    }

    /// The drawing coordinates of the range's ends.
    pub fn ends(self) -> (f64, f64) {
        (self.at(self.range.0), self.at(self.range.1))
    }

    /// Labelled key points and grid-only ones, as values.
    pub fn ticks(self) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = self.range;
        if self.scale == Scale::Linear {
            let step_points = RangedCoordf64::from(lo..hi).key_points(6usize);
            let snap = |v: f64| if v.abs() < 1e-9 * (hi - lo) { 0.0 } else { v };
            return (step_points.into_iter().map(snap).collect(), Vec::new());
        }
        let labelled: &[u32] = if (hi / lo).log10() <= LOG_125_DECADES {
            &[1, 2, 5]
        } else {
            &[1]
        };
        let (mut bold, mut light) = (Vec::new(), Vec::new());
        for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
            for m in 1..=9u32 {
                let v = f64::from(m) * 10f64.powi(k);
                // A relative margin so that a range ending exactly on a tick (0.01, 10) keeps it.
                if v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9) {
                    if labelled.contains(&m) {
                        &mut bold
                    } else {
                        &mut light
                    }
                    .push(v);
                }
            }
        }
        (bold, light)
    }

    /// The plotters coordinate of the axis, with its key points.
    pub fn coord(self) -> Keyed {
        let (bold, light) = self.ticks();
        let (a, b) = self.ends();
        Keyed {
            inner: RangedCoordf64::from(a..b),
            bold: bold.iter().map(|&v| self.at(v)).collect(),
            light: light.iter().map(|&v| self.at(v)).collect(),
        }
    }

    /// The label of drawing coordinate `u`.
    pub fn label(self, u: f64) -> String {
        match self.scale {
            Scale::Log => short4(u.exp()),
            Scale::Linear => short4(u),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(scale: Scale, range: (f64, f64)) -> Vec<String> {
        let axis = Axis { scale, range };
        axis.ticks()
            .0
            .iter()
            .map(|&v| axis.label(axis.at(v)))
            .collect()
    }

    #[test]
    fn log_axes_label_1_2_5_up_to_four_decades_and_decades_beyond() {
        let ticks = Axis {
            scale: Scale::Log,
            range: (0.01, 10.0),
        }
        .ticks();
        assert_eq!(
            labels(Scale::Log, (0.01, 10.0)),
            ["0.01", "0.02", "0.05", "0.1", "0.2", "0.5", "1", "2", "5", "10"]
        );
        // 9 per decade over three decades, plus 10 itself.
        assert_eq!(ticks.0.len() + ticks.1.len(), 28);
        assert_eq!(
            labels(Scale::Log, (1e-3, 1e3)),
            ["0.001", "0.01", "0.1", "1", "10", "100", "1000"]
        );
        // Ω 0.2 → 3 (the strut model's range) is labelled inside.
        assert_eq!(labels(Scale::Log, (0.2, 3.0)), ["0.2", "0.5", "1", "2"]);
    }

    #[test]
    fn linear_steps_are_nice() {
        assert_eq!(
            labels(Scale::Linear, (-62.0, 41.0)),
            ["−60", "−40", "−20", "0", "20", "40"]
        );
        assert_eq!(
            labels(Scale::Linear, (-1.0, 1.0)),
            ["−1", "−0.5", "0", "0.5", "1"]
        );
    }
}
