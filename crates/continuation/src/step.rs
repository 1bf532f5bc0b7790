//! Step-size control of the pseudo-arclength stepping.
//!
//! * Cap before predicting: ds ≤ r_x·max(‖x‖, floor_x)/‖t_x‖ and ds ≤ r_λ·max(|λ|, floor_λ)/|t_λ|,
//!   so one step changes the state and the parameter by bounded relative amounts.
//! * Acceptance: the corrector converged within `newton_max_iter`, the tangent turned by at most
//!   `max_tangent_angle`, and the secant deviates from the predictor by at most `max_corrector_angle`.
//! * Fold pairs: a step whose end tangents have dλ/ds of the same sign may still cross two folds
//!   close together (a narrow S of the branch, over which the tangent barely turns). Near such a
//!   pair the branch is a graph of λ over the state: with σ the coordinate of x along the step's
//!   state chord δx (σ = δxᵀ(x − x₀)/‖δx‖, 0 to L = ‖δx‖), λ(σ) ≈ cσ³ + bσ² − aσ + λ₀, the
//!   unfolding of the cusp the pair is born at. Its cubic Hermite model from λ(0), λ(L) and the
//!   end slopes dλ/dσ = t_λ/(δxᵀt_x/L) has the quadratic slope λ'(uL) = d₀ + B·u + A·u²,
//!   A = 3(d₀ + d₁ − 2Δ), B = 6Δ − 4d₀ − 2d₁, Δ = (λ(L) − λ(0))/L; when that has two zeros
//!   u₁ < u₂ inside (0, 1), the pair between them is L·|A|·(u₂ − u₁)³/6 wide in λ (the integral
//!   of λ' between its zeros). Wider than `fold_pair_tol`, the step is rejected and retried to
//!   the pair's middle, (u₁ + u₂)/2, so the next point lies between the folds and each following
//!   step crosses one (a retry shorter than `ds_min` is not made: the step is accepted). Only
//!   steps with |dλ/ds| < sin(`max_tangent_angle`) at both ends are checked: from a steeper end
//!   the tangent would have to turn by more than the angle limit inside the step to reach
//!   dλ/ds = 0, and where the state barely moves (|dλ/ds| ≈ 1) σ is no coordinate of the branch
//!   (the model then saw pairs on a fold-free hexapod branch and cut its steps to `ds_min`). Over
//!   the arclength instead of σ, λ(s) is no longer near a cubic once λ itself moves over the step
//!   (s mixes λ into the parameter): that model missed the pair of x³ − 3e-8·x = λ, 4e-12 wide,
//!   on a step of 0.09 (`tests/fold_pairs.rs`), which the model over σ finds.
//! * Corners: where the balance samples a kink of the force law, the branch is piecewise smooth
//!   and its tangent jumps at each corner, however short the step (at NLvib's grazing point by
//!   0.4 rad). A converged step rejected for turning the tangent by θ > `max_tangent_angle` is
//!   halved; when the half step, from the same point, turns it by θ' ≥ `corner_angle_ratio`·θ
//!   (a smooth branch's turn halves with the step) and θ' ≤ `max_corner_angle`, and its secant
//!   lies between the end tangents (∠(t₀, δy) + ∠(δy, t₁) ≤ θ' + `max_corrector_angle`: one
//!   turn inside the step, not a landing on another segment), the step is accepted as a corner
//!   step. The next step is adapted as if the tangent had not turned.
//! * Rejection halves the step; below `ds_min` the run stops.
//! * After acceptance ds ← ds·min(growth, N_target/N, (θ_max/2)/θ): fewer corrector iterations
//!   and a smaller turning angle θ lengthen the step, aiming at half the angle limit.

use crate::Settings;

/// The step to predict with: `ds` reduced by the relative-change caps, kept within [ds_min, ds_max].
pub(crate) fn capped(ds: f64, y: &[f64], t: &[f64], s: &Settings) -> f64 {
    let n = y.len() - 1;
    let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    let (x_norm, tx_norm) = (norm(&y[..n]), norm(&t[..n]));
    let mut ds = ds;
    if tx_norm > 0.0 {
        ds = ds.min(s.max_rel_state_change * x_norm.max(s.state_floor) / tx_norm);
    }
    if t[n] != 0.0 {
        ds = ds.min(s.max_rel_param_change * y[n].abs().max(s.param_floor) / t[n].abs());
    }
    ds.clamp(s.ds_min, s.ds_max)
}

/// Half the failed step, or `None` when that would go below `ds_min`.
pub(crate) fn halved(ds: f64, s: &Settings) -> Option<f64> {
    let h = 0.5 * ds;
    (h >= s.ds_min).then_some(h)
}

/// Whether an attempted step passes the angle tests.
pub(crate) fn acceptable(tangent_angle: f64, corrector_angle: f64, s: &Settings) -> bool {
    tangent_angle <= s.max_tangent_angle && corrector_angle <= s.max_corrector_angle
}

/// The angles of a converged step from y₀ (tangent t₀) to y₁ (tangent t₁), secant δy = y₁ − y₀.
pub(crate) struct StepAngles {
    /// ∠(t₀, t₁).
    pub turn: f64,
    /// ∠(t₀, δy), the corrector's deviation from the predictor.
    pub off: f64,
    /// ∠(δy, t₁).
    pub back: f64,
}

/// Whether the converged step of length `h` with `angles`, rejected for its turn, crosses a
/// corner (module doc): `probe` is the longer step (length, turn) from the same point that was
/// rejected for its turn before it.
pub(crate) fn corner(probe: Option<(f64, f64)>, h: f64, angles: &StepAngles, s: &Settings) -> bool {
    let sharp =
        probe.is_some_and(|(h0, turn0)| h < h0 && angles.turn >= s.corner_angle_ratio * turn0);
    let between = angles.off + angles.back <= angles.turn + s.max_corrector_angle;
    sharp && between && angles.turn <= s.max_corner_angle
}

/// The fold pair inside the step from `y0` (tangent `t0`) to `y1` (tangent `t1`), both (x, λ):
/// the fraction of the step at its middle, by the model of λ over the state chord (module doc),
/// when it is wider than `fold_pair_tol` in λ. `None` also when an end is steeper than
/// sin(`max_tangent_angle`) in λ or the state moves against the chord at an end (λ is not a
/// graph over σ there).
pub(crate) fn fold_pair_on_step(
    (y0, t0): (&[f64], &[f64]),
    (y1, t1): (&[f64], &[f64]),
    s: &Settings,
) -> Option<f64> {
    let n = y0.len() - 1;
    let flat = s.max_tangent_angle.sin();
    if !(t0[n].abs() < flat && t1[n].abs() < flat) {
        return None;
    }
    // The chord y1 − y0 over the state, formed on the fly (no allocation per step).
    let chord = || y1[..n].iter().zip(&y0[..n]).map(|(a, b)| a - b);
    let length = chord().map(|c| c * c).sum::<f64>().sqrt();
    let along = |t: &[f64]| chord().zip(t).map(|(c, v)| c * v).sum::<f64>() / length;
    let (s0, s1) = (along(t0), along(t1));
    if !(s0 > 0.0 && s1 > 0.0) {
        return None;
    }
    let d = (t0[n] / s0, t1[n] / s1);
    fold_pair((y0[n], y1[n]), d, length, s.fold_pair_tol)
}

/// The fraction (u₁ + u₂)/2 of the step at the middle of the fold pair that the cubic Hermite
/// model of λ(σ) on [0, L] predicts between its ends (module doc), when both end slopes
/// `d = (λ'(0), λ'(L))` have the same sign and the pair is wider than `tol` in λ; `lambda` are
/// the end values and `chord` is L.
pub(crate) fn fold_pair(lambda: (f64, f64), d: (f64, f64), chord: f64, tol: f64) -> Option<f64> {
    let (d0, d1) = d;
    if !(d0 * d1 > 0.0 && chord > 0.0) {
        return None;
    }
    let slope = (lambda.1 - lambda.0) / chord;
    let a = 3.0 * (d0 + d1 - 2.0 * slope);
    let b = 6.0 * slope - 4.0 * d0 - 2.0 * d1;
    let disc = b * b - 4.0 * a * d0;
    if !(disc > 0.0 && a != 0.0) {
        return None;
    }
    // Both zeros on (0, 1): the vertex −B/2A inside, and λ' at the ends of the same sign (given).
    let vertex = -b / (2.0 * a);
    let gap = disc.sqrt() / a.abs();
    let (u1, u2) = (vertex - 0.5 * gap, vertex + 0.5 * gap);
    let width = chord * a.abs() * gap.powi(3) / 6.0;
    (u1 > 0.0 && u2 < 1.0 && width > tol).then_some(vertex)
}

/// Next step after an accepted step of length `ds` that took `iterations` corrector iterations and
/// turned the tangent by `angle`.
pub(crate) fn adapted(ds: f64, iterations: usize, angle: f64, s: &Settings) -> f64 {
    let by_newton = s.newton_target_iter as f64 / iterations.max(1) as f64;
    let by_angle = if angle > 0.0 {
        0.5 * s.max_tangent_angle / angle
    } else {
        f64::INFINITY
    };
    (ds * s.max_step_growth.min(by_newton).min(by_angle)).clamp(s.ds_min, s.ds_max)
}

/// Angle between two vectors in the W-inner product.
pub(crate) fn angle_w(a: &[f64], b: &[f64], w: f64) -> f64 {
    use crate::linalg::dot_w;
    let c = dot_w(a, b, w) / (dot_w(a, a, w) * dot_w(b, b, w)).sqrt();
    if c.is_finite() {
        c.clamp(-1.0, 1.0).acos()
    } else {
        std::f64::consts::PI
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// λ(σ) = σ³ − a·σ over σ ∈ [−0.03, 0.07] (chord 0.1): the model is exact for a cubic, so it
    /// puts the pair's middle at s = 0 (u = 0.3) and its width at 4(a/3)^{3/2}, and sees no pair
    /// for a < 0 (λ monotone) or when the tolerance exceeds the width.
    #[test]
    fn the_hermite_model_finds_the_fold_pair_of_a_cubic() {
        let (s0, s1) = (-0.03, 0.07);
        let ends = |a: f64| {
            let lambda = |s: f64| s * s * s - a * s;
            let slope = |s: f64| 3.0 * s * s - a;
            ((lambda(s0), lambda(s1)), (slope(s0), slope(s1)))
        };
        let a = 3e-6;
        let width = 4.0 * (a / 3.0_f64).powf(1.5);
        let (lambda, d) = ends(a);
        let u = fold_pair(lambda, d, 0.1, 0.99 * width).expect("a pair");
        assert!((u - 0.3).abs() < 1e-9, "{u}");
        assert_eq!(fold_pair(lambda, d, 0.1, 1.01 * width), None);
        let (lambda, d) = ends(-a);
        assert_eq!(fold_pair(lambda, d, 0.1, 1e-300), None);
    }

    /// The same cubic as a branch (x, λ) = (1 + σ, σ³ − a·σ), with unit tangents: checked, the
    /// pair is found at the middle; with the λ axis stretched so that |dλ/ds| exceeds
    /// sin(`max_tangent_angle`) at an end, the step is not checked.
    #[test]
    fn only_steps_flat_in_lambda_at_both_ends_are_checked() {
        let a = 3e-6;
        let point = |sig: f64, scale: f64| {
            let y = vec![1.0 + sig, scale * (sig * sig * sig - a * sig)];
            let (tx, tl) = (1.0, scale * (3.0 * sig * sig - a));
            let norm = (tx * tx + tl * tl).sqrt();
            (y, vec![tx / norm, tl / norm])
        };
        let s = Settings::default();
        let check = |scale: f64| {
            let ((y0, t0), (y1, t1)) = (point(-0.03, scale), point(0.07, scale));
            fold_pair_on_step((&y0, &t0), (&y1, &t1), &s)
        };
        let u = check(1.0).expect("a pair");
        assert!((u - 0.3).abs() < 1e-9, "{u}");
        // dλ/ds = 0.0147·scale/√(1 + …) at σ = 0.07: above sin 0.15 ≈ 0.149 for scale 20.
        assert_eq!(check(20.0), None);
    }
}
