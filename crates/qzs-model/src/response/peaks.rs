//! The located peaks of a model file's first-harmonic amplitudes: per DOF, the largest
//! A₁ = √(a₁² + b₁²) along the main branch, found between the neighbours of the branch's
//! largest point by [`continuation::maximise_between`] (golden section on the branch, each trial
//! a corrector solve); a largest point at an end of the branch is the peak as it is.

use super::document::{PeakDoc, PeakFound};
use crate::strut::StrutLaw;
use continuation::{maximise_between, Branch, ExtremumStop, Settings};
use periodic::balance::{HarmonicBalance, HbParameter};
use periodic::layout::Coefficient;
use rayon::prelude::*;

/// A₁ of DOF `d` at the state `x`.
fn amplitude(hb: &HarmonicBalance<StrutLaw>, x: &[f64], d: usize) -> f64 {
    match (
        hb.block(x, Coefficient::Cos(1)),
        hb.block(x, Coefficient::Sin(1)),
    ) {
        (Some(a), Some(b)) => a[d].hypot(b[d]),
        _ => 0.0,
    }
}

/// The located peak of every DOF of `names` on `branch` (module docs); none for a branch of
/// fewer than one point.
pub fn located_peaks(
    hb: &HarmonicBalance<StrutLaw>,
    branch: &Branch,
    names: &[String],
    settings: &Settings,
) -> Vec<PeakDoc> {
    let points = &branch.points;
    let p = hb.parameters_of(&hb.operating());
    let lens = HbParameter::Omega.index();
    names
        .par_iter()
        .enumerate()
        .filter_map(|(d, name)| {
            let (i, top) = points
                .iter()
                .enumerate()
                .max_by(|a, b| amplitude(hb, &a.1.x, d).total_cmp(&amplitude(hb, &b.1.x, d)))?;
            let at_end = PeakDoc {
                dof: name.clone(),
                omega: top.lambda,
                amplitude: amplitude(hb, &top.x, d),
                found: PeakFound::End,
            };
            if i == 0 || i + 1 == points.len() {
                return Some(at_end);
            }
            let g = |x: &[f64], _: f64| amplitude(hb, x, d);
            let located = maximise_between(
                hb,
                (&p, lens),
                (&points[i - 1], &points[i + 1]),
                g,
                settings,
            );
            Some(match located {
                Some(e) if e.value >= at_end.amplitude => PeakDoc {
                    dof: name.clone(),
                    omega: e.lambda,
                    amplitude: e.value,
                    found: match e.stop {
                        ExtremumStop::Converged => PeakFound::Converged,
                        ExtremumStop::Budget => PeakFound::Budget,
                        ExtremumStop::Corrector => PeakFound::Corrector,
                    },
                },
                _ => PeakDoc {
                    found: PeakFound::Point,
                    ..at_end
                },
            })
        })
        .collect()
}
