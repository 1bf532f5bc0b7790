//! Step-size control of the pseudo-arclength stepping.
//!
//! * Cap before predicting: ds ≤ r_x·max(‖x‖, floor_x)/‖t_x‖ and ds ≤ r_λ·max(|λ|, floor_λ)/|t_λ|,
//!   so one step changes the state and the parameter by bounded relative amounts.
//! * Acceptance: the corrector converged within `newton_max_iter`, the tangent turned by at most
//!   `max_tangent_angle`, and the secant deviates from the predictor by at most `max_corrector_angle`.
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
