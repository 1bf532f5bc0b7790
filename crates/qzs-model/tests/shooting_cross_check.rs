//! Issue 16: the stability labels of the converged balance (H = 17, ζ = 0.01, η = 1 %, Ω 0.045 →
//! 0.3, the monodromy of the balance orbit as the Floquet provider) checked against the exact
//! periodic orbit. At sampled branch points the project's shooting (`periodic::shooting`, Newton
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
use continuation::Problem;
use nalgebra::DMatrix;
use periodic::balance::HarmonicBalance;
use periodic::shooting::Shooting;
use qzs_model::stability::time_check::{steps_per_period, system_at};
use qzs_model::strut::StrutLaw;
use rayon::prelude::*;

/// Samples taken along the branch (evenly in point index).
const SAMPLES: usize = 120;
/// Shooting's Newton stops when ‖Φ(x₀) − x₀‖∞ ≤ this · max|x₀|.
const SHOOTING_TOL: f64 = 1e-10;
/// A multiplier counts as outside the unit circle when |μ| > 1 + this.
const UNIT_MARGIN: f64 = 1e-6;
/// Disagreements are allowed only this close (in Ω) to a located stability change.
const NEAR_CHANGE: f64 = 1e-4;
/// Largest relative distance of the shooting orbit's state at t̄ = 0 from the balance's: the same
/// orbit, not a coexisting one.
const ORBIT_DISTANCE: f64 = 1e-2;

/// What shooting gives at one balance point.
#[derive(Debug, Clone, Copy)]
struct Shot {
    /// Multipliers outside the unit circle.
    unstable: usize,
    /// Newton iterations.
    iterations: usize,
    /// max|x₀ − x₀,HB| / max|x₀,HB|.
    distance: f64,
}

/// The exact orbit from the balance point `x` at Ω, None when Newton does not converge in 12
/// iterations.
fn shoot(hb: &HarmonicBalance<StrutLaw>, x: &[f64], omega: f64) -> Option<Shot> {
    let op = hb.operating_at(omega);
    let shooting = Shooting::new(&system_at(hb, &op), steps_per_period(hb, x, &op));
    let (u, v) = hb.state_at(x, omega, 0.0);
    let balance: Vec<f64> = u.into_iter().chain(v).collect();
    let mut x0 = balance.clone();
    let m = x0.len();
    let jacobian = |x0: &[f64]| {
        let mut j = faer::Mat::<f64>::zeros(m, m);
        shooting.jacobian(x0, &[omega], j.as_mut());
        DMatrix::from_fn(m, m, |r, c| j[(r, c)])
    };
    let mut r = vec![0.0; m];
    for iteration in 0..12 {
        shooting.residual(&x0, &[omega], &mut r);
        let scale = x0.iter().fold(1e-12_f64, |s, v| s.max(v.abs()));
        let norm = r.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        let j = jacobian(&x0);
        if norm <= SHOOTING_TOL * scale {
            // The period map's Jacobian Φ' = J + I at the converged orbit.
            let monodromy = j + DMatrix::identity(m, m);
            let unstable = monodromy
                .complex_eigenvalues()
                .iter()
                .filter(|mu| mu.norm() > 1.0 + UNIT_MARGIN)
                .count();
            let distance = x0
                .iter()
                .zip(&balance)
                .fold(0.0_f64, |d, (a, b)| d.max((a - b).abs()))
                / balance.iter().fold(1e-12_f64, |s, v| s.max(v.abs()));
            return Some(Shot {
                unstable,
                iterations: iteration,
                distance,
            });
        }
        let step = j.lu().solve(&nalgebra::DVector::from_column_slice(&r))?;
        x0.iter_mut().zip(step.iter()).for_each(|(x, d)| *x -= d);
    }
    None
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
    let results: Vec<(usize, Option<Shot>)> = samples
        .par_iter()
        .map(|&i| {
            let p = &branch.points[i];
            (i, shoot(&hb, &p.x, p.lambda))
        })
        .collect();
    let (mut agree, mut unstable_samples, mut far) = (0, 0, Vec::new());
    for (i, shot) in &results {
        let p = &branch.points[*i];
        let fast = p.floquet.as_ref().expect("Floquet data").unstable;
        unstable_samples += usize::from(fast > 0);
        match shot {
            Some(exact) if exact.unstable == fast => agree += 1,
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
    assert!(distance < ORBIT_DISTANCE, "{distance:e}");
    assert!(far.is_empty(), "disagreements far from a change: {far:?}");
}
