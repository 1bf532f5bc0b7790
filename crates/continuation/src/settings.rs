//! Continuation settings: every tolerance and step-control bound, with documented defaults.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Tuning of the pseudo-arclength stepping, the corrector and the special-point locators.
///
/// Arclength is measured in the weighted norm ‖(δx, δλ)‖² = w‖δx‖₂² + δλ², w = [`Settings::state_weight`];
/// tangents are unit vectors in this norm, so |dλ/ds| ≤ 1 and an arclength error bounds the λ error.
///
/// The step-control defaults are chosen to follow convoluted branches with many folds crowded in a
/// small λ range without jumping between neighbouring segments: a step is rejected (and halved)
/// when the tangent turns by more than 0.15 rad, when the corrector moves the point by more than
/// 0.1 rad off the predictor direction, or when the corrector needs more than 8 iterations; and the
/// predictor is capped so the state and the parameter change by at most 20 % per step. A step
/// with dλ/ds of one sign at both ends over which a cubic model of λ predicts two folds (a pair
/// narrower than the step, over which the tangent barely turns) is retried to the pair's middle
/// (`fold_pair_tol`). A step rejected for its tangent angle whose half step turns the tangent
/// about as much meets a corner of a piecewise-smooth branch (a kink of the force law sampled by
/// the balance) and is accepted at the reduced step (`corner_angle_ratio`, `max_corner_angle`);
/// the turns of λ at such corners within a narrow band of λ are one turn (`corner_fold_band`);
/// corners are off by default.
/// On a branch
/// that bends, the tangent-angle limit sets the step to about a tenth of the local radius of
/// curvature, which keeps the predicted point well inside the basin of the right segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Initial arclength step. Default 1e-2.
    pub ds_initial: f64,
    /// Smallest step; halving below it stops with [`crate::StopReason::MinStep`]. Default 1e-10.
    pub ds_min: f64,
    /// Largest step. Default 0.1.
    pub ds_max: f64,
    /// Largest factor by which the step grows after an accepted step. Default 2.
    pub max_step_growth: f64,
    /// Number of accepted steps after which the run stops ([`crate::StopReason::MaxSteps`]). Default 10 000.
    pub max_steps: usize,
    /// Weight w of the state in the arclength norm (the parameter has weight 1). Default 1.
    pub state_weight: f64,
    /// Corrector: most Newton iterations before the step is rejected. Default 8.
    pub newton_max_iter: usize,
    /// Natural-parameter start: most Newton iterations from the user's guess at λ₀, which may be
    /// far from the solution (a crude guess converges slowly before it converges fast). Default 50.
    pub start_max_iter: usize,
    /// Corrector iteration count the step adaptation aims for (fewer → longer steps). Default 4
    /// (a well-predicted step takes 3: two quadratic updates and one below `step_tol`).
    pub newton_target_iter: usize,
    /// Convergence: ∞-norm of the (bordered) residual. Default 1e-10.
    pub residual_tol: f64,
    /// Convergence: ∞-norm of the last Newton update (absolute). Default 1e-10. Once the residual
    /// meets `residual_tol` and is at the round-off level of its terms, an update that does not
    /// shrink ends the solve as [`IterStatus::RoundOff`](crate::IterStatus::RoundOff) (round-off
    /// of a nearly singular J_x).
    pub step_tol: f64,
    /// Newton is declared diverged when the residual exceeds this factor times max(first residual,
    /// `residual_tol`). Default 1e4.
    pub divergence_factor: f64,
    /// Largest angle (rad) between consecutive tangents; larger → reject and halve. Default 0.15.
    pub max_tangent_angle: f64,
    /// Largest angle (rad) between the predictor direction and the secant to the corrected point;
    /// larger → reject and halve (the corrector has wandered, possibly to another segment). Default 0.1.
    pub max_corrector_angle: f64,
    /// Cap on ‖δx‖₂ / max(‖x‖₂, `state_floor`) per step. Default 0.2.
    pub max_rel_state_change: f64,
    /// Floor of the state scale in the relative-change cap. Default 1e-3.
    pub state_floor: f64,
    /// Cap on |δλ| / max(|λ|, `param_floor`) per step. Default 0.2.
    pub max_rel_param_change: f64,
    /// Floor of the parameter scale in the relative-change cap. Default 0.1 (so crossing λ = 0
    /// costs few steps).
    pub param_floor: f64,
    /// Detect and locate folds (sign change of dλ/ds). Default true.
    pub detect_folds: bool,
    /// Detect and locate branch points (sign change of det [J_x J_λ; tᵀ]); a step with a sign
    /// change the locator does not converge on (no zero of det on the step: it crossed onto
    /// another segment) is then rejected and halved. Default true.
    pub detect_branch_points: bool,
    /// Detect and locate zeros of the run's [`crate::Monitors`]. Default true.
    pub detect_events: bool,
    /// Stop when the branch returns to its start point ([`crate::StopReason::ClosedLoop`]). Default true.
    pub detect_closed_loop: bool,
    /// Fold pairs inside one step: a step whose ends have dλ/ds of the same sign, over which the
    /// cubic Hermite model of λ predicts two folds between them at least this far apart in λ,
    /// is rejected and retried to the middle of the pair (the step control, `step.rs`), so both
    /// folds are detected whichever way the pair is approached. Checked are the steps with
    /// |dλ/ds| < sin(`max_tangent_angle`) at both ends; with `detect_folds` off, none. Default
    /// 1e-12. Absent in older files: 1e-12.
    #[serde(default = "default_fold_pair_tol")]
    pub fold_pair_tol: f64,
    /// Corners (the step control, `step.rs`): a converged step rejected for turning the tangent
    /// by θ > `max_tangent_angle` is retried at half the length; when the half step turns it by
    /// θ' ≥ this fraction of θ (on a smooth branch θ' ≈ θ/2), the turn does not shrink with the
    /// step: the branch has a corner there, and the half step is accepted when θ' ≤
    /// `max_corner_angle` and its secant lies between the end tangents. Finite, in (0.5, 1].
    /// Default 0.75. Absent in older files: 0.75.
    #[serde(default = "default_corner_angle_ratio")]
    pub corner_angle_ratio: f64,
    /// Largest turn of the tangent (rad) at an accepted corner; at most `max_tangent_angle` (as
    /// the default 0), no corner is accepted, and a smooth branch whose bend is concentrated
    /// inside a step is not mistaken for one. In [0, π/2). Default 0 (off; the frequency
    /// response of a law with a kink uses [`CORNER_ANGLE`]). Absent in older files: 0.
    #[serde(default = "default_max_corner_angle")]
    pub max_corner_angle: f64,
    /// Turns of λ at corners (dλ/ds changing sign over a corner step, where Moore–Spence does
    /// not converge: no fold of a smooth piece) are one fold per band: a turn is reported once λ
    /// has moved back from it by more than this fraction of max(|λ|, `param_floor`), as the most
    /// extreme turn of its kind since the last reported one; the turns it went back and forth
    /// over in between (a sampled kink's small zigzag of λ) are dropped. Default 1e-3. Absent in
    /// older files: 1e-3.
    #[serde(default = "default_corner_fold_band")]
    pub corner_fold_band: f64,
    /// Fold location: the Moore–Spence Newton stops when its update is below this (so |Δλ| too). Default 1e-10.
    pub fold_tol: f64,
    /// Branch-point location: arclength tolerance of the secant locator (bounds |Δλ|). Default 1e-10.
    pub branch_point_tol: f64,
    /// Event location: arclength tolerance of the secant locator (bounds |Δλ|). Default 1e-10.
    pub event_tol: f64,
    /// Detect and locate changes of the unstable Floquet multiplier count (when the run has a
    /// [`crate::FloquetProvider`]). Default true.
    pub detect_stability_changes: bool,
    /// Stability-change location: arclength tolerance of the secant locator (bounds |Δλ|). Default 1e-10.
    pub stability_tol: f64,
    /// Most iterations of a locator (regula falsi or Moore–Spence Newton). Default 60.
    pub locator_max_iter: usize,
    /// Relative step h = `fd_step`·(1 + ‖x‖∞) of the central difference (J_x(x+hv) − J_x(x−hv))/2h
    /// that gives the second derivatives in the fold locator. Default 1e-6.
    pub fd_step: f64,
    /// Windowed runs ([`crate::Continuation::trace_window`], [`crate::window`]): the factor f by
    /// which a path may leave the window [λ_min, λ_max] and still come back into it, down to
    /// min(λ_min f, λ_min/f) and up to max(λ_max f, λ_max/f); finite and ≥ 1 (1: no excursions).
    /// Default 2. Absent in older files: 2.
    #[serde(default = "default_window_margin")]
    pub window_margin: f64,
}

fn default_window_margin() -> f64 {
    2.0
}

fn default_fold_pair_tol() -> f64 {
    1e-12
}

fn default_corner_angle_ratio() -> f64 {
    0.75
}

fn default_max_corner_angle() -> f64 {
    0.0
}

/// A `max_corner_angle` for branches with corners: above the 0.4 to 0.9 rad the tangent turns
/// by at the corners of NLvib's example 03 (a sampled kink), below π/2.
pub const CORNER_ANGLE: f64 = 1.2;

fn default_corner_fold_band() -> f64 {
    1e-3
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            ds_initial: 1e-2,
            ds_min: 1e-10,
            ds_max: 0.1,
            max_step_growth: 2.0,
            max_steps: 10_000,
            state_weight: 1.0,
            newton_max_iter: 8,
            start_max_iter: 50,
            newton_target_iter: 4,
            residual_tol: 1e-10,
            step_tol: 1e-10,
            divergence_factor: 1e4,
            max_tangent_angle: 0.15,
            max_corrector_angle: 0.1,
            max_rel_state_change: 0.2,
            state_floor: 1e-3,
            max_rel_param_change: 0.2,
            param_floor: 0.1,
            detect_folds: true,
            detect_branch_points: true,
            detect_events: true,
            detect_closed_loop: true,
            fold_pair_tol: default_fold_pair_tol(),
            corner_angle_ratio: default_corner_angle_ratio(),
            max_corner_angle: default_max_corner_angle(),
            corner_fold_band: default_corner_fold_band(),
            fold_tol: 1e-10,
            branch_point_tol: 1e-10,
            event_tol: 1e-10,
            detect_stability_changes: true,
            stability_tol: 1e-10,
            locator_max_iter: 60,
            fd_step: 1e-6,
            window_margin: default_window_margin(),
        }
    }
}

/// A setting out of its admissible range.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid setting `{field}`: {reason}")]
pub struct SettingsError {
    /// Name of the offending field.
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: &'static str,
}

impl Settings {
    /// Checks every field.
    ///
    /// # Errors
    /// The first field out of its range, as a [`SettingsError`].
    pub fn validate(&self) -> Result<(), SettingsError> {
        let positive = [
            ("ds_initial", self.ds_initial),
            ("ds_min", self.ds_min),
            ("ds_max", self.ds_max),
            ("state_weight", self.state_weight),
            ("residual_tol", self.residual_tol),
            ("step_tol", self.step_tol),
            ("max_tangent_angle", self.max_tangent_angle),
            ("max_corrector_angle", self.max_corrector_angle),
            ("max_rel_state_change", self.max_rel_state_change),
            ("state_floor", self.state_floor),
            ("max_rel_param_change", self.max_rel_param_change),
            ("param_floor", self.param_floor),
            ("fold_pair_tol", self.fold_pair_tol),
            ("corner_fold_band", self.corner_fold_band),
            ("fold_tol", self.fold_tol),
            ("branch_point_tol", self.branch_point_tol),
            ("event_tol", self.event_tol),
            ("stability_tol", self.stability_tol),
            ("fd_step", self.fd_step),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(SettingsError {
                    field,
                    reason: "must be finite and > 0",
                });
            }
        }
        let err = |field, reason| Err(SettingsError { field, reason });
        if self.ds_min > self.ds_initial || self.ds_initial > self.ds_max {
            return err("ds_initial", "must satisfy ds_min ≤ ds_initial ≤ ds_max");
        }
        if !(self.max_step_growth.is_finite() && self.max_step_growth >= 1.0) {
            return err("max_step_growth", "must be finite and ≥ 1");
        }
        if !(self.divergence_factor.is_finite() && self.divergence_factor > 1.0) {
            return err("divergence_factor", "must be finite and > 1");
        }
        if self.max_tangent_angle >= std::f64::consts::FRAC_PI_2
            || self.max_corrector_angle >= std::f64::consts::FRAC_PI_2
        {
            return err("max_tangent_angle", "angles must be below π/2");
        }
        if !(self.corner_angle_ratio > 0.5 && self.corner_angle_ratio <= 1.0) {
            return err("corner_angle_ratio", "must be in (0.5, 1]");
        }
        if !(self.max_corner_angle >= 0.0 && self.max_corner_angle < std::f64::consts::FRAC_PI_2) {
            return err("max_corner_angle", "must be in [0, π/2)");
        }
        if self.newton_max_iter == 0 || self.newton_target_iter == 0 || self.start_max_iter == 0 {
            return err("newton_max_iter", "iteration counts must be ≥ 1");
        }
        if !(self.window_margin.is_finite() && self.window_margin >= 1.0) {
            return err("window_margin", "must be finite and ≥ 1");
        }
        if self.locator_max_iter == 0 {
            return err("locator_max_iter", "must be ≥ 1");
        }
        Ok(())
    }
}
