//! Issue 16: the stability labels of the converged balance (H = 17, ζ = 0.01, η = 1 %, Ω 0.045 →
//! 0.3, the monodromy of the balance orbit as the Floquet provider) checked against the exact
//! periodic orbit. At sampled branch points the project's shooting (`stability::confirm::shoot`: Newton
//! on the RK4 period map from the balance orbit's state at t̄ = 0) converges a true periodic orbit;
//! the eigenvalues of its period map's Jacobian are the multipliers, counted outside the unit
//! circle. That count must equal the balance's unstable count at ≥ 95 % of the samples, and every
//! disagreement must lie within 1e-4 in Ω of a located stability change. The samples are spread
//! evenly over the branch, plus the two points that bracket every located change (where a wrong
//! label or a misplaced change would show first). Shooting must converge to the balance's orbit,
//! not to another one at the same Ω: within 1e-2 (relative, state at t̄ = 0; coexisting orbits
//! differ by O(1)). Measured: within 1.1e-3, largest next to folds and at Ω = 0.045, where the
//! 17 harmonics truncate the most.

mod common;
use common::converged_h17_branch;
use qzs_model::stability::confirm::{shoot, ShootingSettings, Shot};
use rayon::prelude::*;

/// Samples taken along the branch (evenly in point index).
const SAMPLES: usize = 120;
/// Disagreements are allowed only this close (in Ω) to a located stability change.
const NEAR_CHANGE: f64 = 1e-4;

/// Shooting's settings: Newton to a relative period-map residual of 1e-10 in at most 12
/// updates, a multiplier outside the unit circle when |μ| > 1 + 1e-6, the balance's orbit when
/// the shot state is within 1e-2 of its (relative: coexisting orbits differ by O(1)).
fn settings() -> ShootingSettings {
    let settings = ShootingSettings::default();
    assert_eq!(
        (
            settings.tolerance,
            settings.max_iter,
            settings.unit_margin,
            settings.same_orbit
        ),
        (1e-10, 12, 1e-6, 1e-2)
    );
    settings
}

#[test]
fn converged_balance_labels_agree_with_shooting() {
    let (hb, branch) = converged_h17_branch();
    let n = branch.points.len();
    let changes: Vec<f64> = branch
        .stability_changes
        .iter()
        .map(|c| c.at.lambda)
        .collect();
    let mut samples: Vec<usize> = (0..SAMPLES).map(|k| k * (n - 1) / (SAMPLES - 1)).collect();
    for c in &branch.stability_changes {
        samples.extend([c.at.after_point, c.at.after_point + 1]);
    }
    samples.sort_unstable();
    samples.dedup();
    let settings = settings();
    let results: Vec<(usize, Option<Shot>)> = samples
        .par_iter()
        .map(|&i| {
            let p = &branch.points[i];
            let shot = shoot(&hb, &p.x, p.lambda, &settings);
            (i, shot.unstable.is_some().then_some(shot))
        })
        .collect();
    let (mut agree, mut unstable_samples, mut far) = (0, 0, Vec::new());
    for (i, shot) in &results {
        let p = &branch.points[*i];
        let fast = p.floquet.as_ref().expect("Floquet data").unstable;
        unstable_samples += usize::from(fast > 0);
        match shot {
            Some(exact) if exact.unstable == Some(fast) => agree += 1,
            _ => {
                let distance = changes
                    .iter()
                    .map(|c| (c - p.lambda).abs())
                    .fold(f64::INFINITY, f64::min);
                println!(
                    "Ω = {:.6}: balance {fast} unstable, shooting {shot:?}, {distance:.1e} from a change",
                    p.lambda
                );
                if distance > NEAR_CHANGE {
                    far.push(p.lambda);
                }
            }
        }
    }
    let shots: Vec<Shot> = results.iter().filter_map(|r| r.1).collect();
    let iterations = shots.iter().map(|s| s.iterations).max().unwrap_or(0);
    let distance = shots.iter().map(|s| s.distance).fold(0.0, f64::max);
    let total = samples.len();
    println!(
        "{n} points, {} changes; {agree} of {total} samples agree ({unstable_samples} unstable); shooting: at most {iterations} iterations, orbit within {distance:.1e} of the balance's",
        changes.len()
    );
    assert!(agree * 100 >= 95 * total, "{agree} of {total} agree");
    assert!(unstable_samples >= total / 10, "{unstable_samples}");
    assert!(distance < settings.same_orbit, "{distance:e}");
    assert!(far.is_empty(), "disagreements far from a change: {far:?}");
}
