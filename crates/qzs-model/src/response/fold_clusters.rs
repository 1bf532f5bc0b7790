//! `fold_cluster` warnings: folds crowded into a narrow band of Ω on a model with a sharp
//! element, where they are more likely the sampling's than the response's.
//!
//! A kink (`unilateral_spring`), or a `gap` smoothed over less than [`SHARP_SAMPLES`] samples'
//! worth of motion, is resolved by the balance only at its N samples per period: the branch is
//! piecewise smooth, or bends sharply, at every sample that crosses the contact, and Ω may turn
//! back and forth there. The engine merges such turns at corners (`corner_fold_band`); what is
//! left, more than [`CLUSTER_FOLDS`] folds within [`CLUSTER_WIDTH`] of Ω, makes one warning per
//! band, with the advice to raise `--samples`. A gap's motion per sample is 2π s_max/N, with
//! s_max = Σ_i |w_i| max|u_i| over the branch's points.

use super::document::{BranchDoc, SpecialType, WarningDoc};
use crate::model_file::spec::ElementSpec;
use crate::model_file::ModelFile;

/// Samples' worth of motion below which a gap's smoothing counts as sharp.
pub const SHARP_SAMPLES: f64 = 3.0;

/// More folds than this within [`CLUSTER_WIDTH`] make a cluster.
pub const CLUSTER_FOLDS: usize = 4;

/// Width of a cluster's band, relative to its lowest Ω.
pub const CLUSTER_WIDTH: f64 = 1e-2;

/// The first sharp element of `model` on `branch` at `samples` per period: its index and kind.
fn sharp_element(
    model: &ModelFile,
    branch: &BranchDoc,
    samples: usize,
) -> Option<(usize, &'static str)> {
    let s_max = |w: &[f64]| {
        branch
            .points
            .iter()
            .filter_map(|p| p.peak.as_ref())
            .map(|peak| w.iter().zip(peak).map(|(a, u)| a.abs() * u).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let per_sample = 2.0 * std::f64::consts::PI / samples as f64;
    model
        .spec()
        .nonlinear
        .iter()
        .enumerate()
        .find_map(|(k, e)| match e {
            ElementSpec::UnilateralSpring { .. } => Some((k, "unilateral_spring")),
            ElementSpec::Gap {
                direction,
                smoothing,
                ..
            } if *smoothing < SHARP_SAMPLES * per_sample * s_max(direction) => Some((k, "gap")),
            _ => None,
        })
}

/// The bands of Ω, [lo, hi] and the folds in them, where more than [`CLUSTER_FOLDS`] of the
/// folds at `omegas` lie within [`CLUSTER_WIDTH`] (overlapping windows merged).
pub fn clusters(omegas: &[f64]) -> Vec<([f64; 2], usize)> {
    let mut sorted = omegas.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut bands: Vec<([f64; 2], usize)> = Vec::new();
    for (i, &lo) in sorted.iter().enumerate() {
        let inside = sorted[i..]
            .iter()
            .take_while(|&&w| w <= lo * (1.0 + CLUSTER_WIDTH))
            .count();
        if inside <= CLUSTER_FOLDS {
            continue;
        }
        let hi = sorted[i + inside - 1];
        match bands.last_mut() {
            Some((band, count)) if lo <= band[1] => {
                *count += sorted[..i + inside]
                    .iter()
                    .filter(|&&w| w > band[1])
                    .count();
                band[1] = band[1].max(hi);
            }
            _ => bands.push(([lo, hi], inside)),
        }
    }
    bands
}

/// The warnings of `branch` (number `id`) of `model` sampled at `samples` per period.
pub(super) fn fold_cluster_warnings(
    model: &ModelFile,
    branch: &BranchDoc,
    id: usize,
    samples: usize,
) -> Vec<WarningDoc> {
    let Some((k, kind)) = sharp_element(model, branch, samples) else {
        return Vec::new();
    };
    let folds: Vec<f64> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialType::Fold)
        .map(|s| s.omega)
        .collect();
    clusters(&folds)
        .into_iter()
        .map(|([lo, hi], count)| WarningDoc {
            kind: "fold_cluster".into(),
            message: format!(
                "{count} folds for Ω in [{lo:.5}, {hi:.5}] (branch {id}), where nonlinear[{k}] ({kind}) is sharp at {samples} samples per period: the turns are likely the sampling's, not the response's; raise --samples (now {samples})"
            ),
            branch: id,
            omega: 0.5 * (lo + hi),
            value: count as f64,
            range: [lo, hi],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Five folds within 1 % make a band, four do not; windows that overlap make one band with
    /// every fold in it counted once.
    #[test]
    fn more_than_four_folds_within_one_percent_make_a_band() {
        let five = [1.0, 1.002, 1.004, 1.006, 1.008];
        assert_eq!(clusters(&five), vec![([1.0, 1.008], 5)]);
        assert_eq!(clusters(&five[..4]), vec![]);
        let mut overlapping = five.to_vec();
        overlapping.extend([1.012, 0.5]);
        assert_eq!(clusters(&overlapping), vec![([1.0, 1.012], 6)]);
    }
}
