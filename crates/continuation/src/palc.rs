//! Pseudo-arclength continuation: natural-parameter start, tangent predictor, bordered corrector,
//! step acceptance, special-point detection and the stop conditions.
//!
//! From the accepted point y = (x, λ) with unit tangent t (W-norm), a step of length ds predicts
//! y + ds·t and corrects on F(y) = 0, W t·(y − y_old) = ds. The next tangent solves
//! [J_x J_λ; (W t_old)ᵀ] t = e_{n+1} with the matrix the corrector left at the converged point,
//! so the orientation follows t_old and the same LU gives the branch-point test determinant.
//!
//! That orientation is geometric: it cannot tell a step that stays on its segment from one that
//! lands on a neighbouring, nearly parallel segment of the branch traced the other way (a close
//! pair of legs), which the angle tests pass. Such a step reverses the tangent against the
//! branch's own orientation and so flips the sign of det [J_x J_λ; (W t)ᵀ] with no zero of it
//! between (at H = 17, ζ = 0.01 the 0.3 → 0.045 trace did this at Ω ≈ 0.1188 with a step of
//! 6.1e-3, and retraced the branch back to 0.3). With branch-point detection on (the default),
//! a step whose sign change the locator does not converge on is therefore rejected and halved;
//! with it off (a system whose determinant is not a branch-point test, e.g. a fold curve) sign
//! changes are ignored. Either way a path that runs back over a segment it traced, against it,
//! stops with [`StopReason::Retraced`].

use crate::branch::{Branch, Point, SpecialPoint, StabilityChange, Stop, StopReason};
use crate::branch_point::{locate_branch_point, second_tangent, Side};
use crate::events::{locate_events, locate_on_arc, Arc};
use crate::floquet::{locate_changes, Floquet};
use crate::fold::locate_fold;
use crate::linalg::dot_w;
use crate::newton::{Corrector, IterStatus, NewtonOptions, NewtonReport};
use crate::settings::SettingsError;
use crate::{step, Problem, Settings, SpecialKind};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Initial direction of travel in λ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Direction {
    /// Start with dλ/ds > 0.
    Increasing,
    /// Start with dλ/ds < 0.
    Decreasing,
}

/// Why a run could not produce a branch.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContinuationError {
    /// A setting is out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The initial guess does not have `Problem::dim` entries.
    #[error("initial guess has {got} entries, the problem has dimension {expected}")]
    Dimension {
        /// Problem dimension.
        expected: usize,
        /// Length of the guess.
        got: usize,
    },
    /// Parameter range empty, non-finite, or not containing the start.
    #[error("invalid parameter range: {0}")]
    InvalidRange(&'static str),
    /// Newton at the start parameter did not converge.
    #[error("Newton failed at the start λ = {lambda}: {report:?}")]
    StartFailed {
        /// Start parameter.
        lambda: f64,
        /// The failed solve.
        report: NewtonReport,
    },
    /// J_x is singular at the converged start point (a fold or branch point at λ₀).
    #[error("singular Jacobian at the start point λ = {lambda}")]
    SingularStart {
        /// Start parameter.
        lambda: f64,
    },
    /// Branch switching was asked from something that is not a usable branch point.
    #[error("branch switching failed: {0}")]
    BranchSwitch(&'static str),
}

/// A continuation engine bound to one problem and one set of settings; owns the workspace.
pub struct Continuation<'a, P: Problem + ?Sized> {
    problem: &'a P,
    settings: Settings,
    corr: Corrector,
}

/// Where tracing begins: the points so far, the last one's y, tangent and determinant sign.
struct Start {
    points: Vec<Point>,
    y: Vec<f64>,
    t: Vec<f64>,
    det_sign: f64,
}

impl<'a, P: Problem + ?Sized> Continuation<'a, P> {
    /// Validates the settings and allocates the workspace for `problem.dim()` unknowns.
    pub fn new(problem: &'a P, settings: Settings) -> Result<Self, ContinuationError> {
        settings.validate()?;
        let corr = Corrector::new(problem.dim(), settings.state_weight);
        Ok(Self {
            problem,
            settings,
            corr,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Traces from λ₀ towards λ_end (the direction follows the sign of λ_end − λ₀) and stops on
    /// leaving the interval between them. `x0` is a guess, corrected at fixed λ₀ first.
    pub fn run(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        lambda_end: f64,
    ) -> Result<Branch, ContinuationError> {
        let direction = if lambda_end > lambda0 {
            Direction::Increasing
        } else {
            Direction::Decreasing
        };
        self.run_bounded(
            x0,
            lambda0,
            direction,
            (lambda0.min(lambda_end), lambda0.max(lambda_end)),
        )
    }

    /// Traces from λ₀ in `direction`, stopping when λ leaves `bounds = (λ_min, λ_max)`.
    pub fn run_bounded(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        direction: Direction,
        bounds: (f64, f64),
    ) -> Result<Branch, ContinuationError> {
        check_bounds(bounds, lambda0)?;
        let n = self.problem.dim();
        if x0.len() != n {
            return Err(ContinuationError::Dimension {
                expected: n,
                got: x0.len(),
            });
        }
        let mut y: Vec<f64> = x0.iter().copied().chain([lambda0]).collect();
        self.corr.set_lambda(lambda0);
        let report = self
            .corr
            .correct(self.problem, &mut y, &NewtonOptions::start(&self.settings));
        if !report.converged() {
            return Err(ContinuationError::StartFailed {
                lambda: lambda0,
                report,
            });
        }
        let mut t = vec![0.0; n + 1];
        let det = self
            .corr
            .tangent(&mut t)
            .map_err(|_| ContinuationError::SingularStart { lambda: lambda0 })?;
        let orientation = match direction {
            Direction::Increasing => 1.0,
            Direction::Decreasing => -1.0,
        };
        t.iter_mut().for_each(|v| *v *= orientation);
        let points = vec![self.point(&y, 0.0, &report, 0, None)];
        Ok(self.trace(
            Start {
                points,
                y,
                t,
                det_sign: orientation * det.sign,
            },
            bounds,
        ))
    }

    /// Starts on the other branch through the branch point `bp` (found by a previous run), along
    /// its tangent oriented by `side`, and traces it within `bounds`. The first point is `bp`.
    pub fn switch_branch(
        &mut self,
        bp: &SpecialPoint,
        side: Side,
        bounds: (f64, f64),
    ) -> Result<Branch, ContinuationError> {
        check_bounds(bounds, bp.lambda)?;
        let n = self.problem.dim();
        if bp.kind != SpecialKind::BranchPoint || bp.x.len() != n || bp.tangent.len() != n + 1 {
            return Err(ContinuationError::BranchSwitch(
                "not a branch point of this problem",
            ));
        }
        let phi = second_tangent(self.problem, bp, self.settings.state_weight, side)
            .ok_or(ContinuationError::BranchSwitch("no second null vector"))?;
        let y_bp: Vec<f64> = bp.x.iter().copied().chain([bp.lambda]).collect();
        let opts = NewtonOptions::corrector(&self.settings);
        let mut ds = self.settings.ds_initial;
        let mut y = vec![0.0; n + 1];
        let mut t = vec![0.0; n + 1];
        loop {
            y.iter_mut()
                .zip(&y_bp)
                .zip(&phi)
                .for_each(|((v, a), b)| *v = a + ds * b);
            self.corr.set_arclength(&y_bp, &phi, ds);
            let report = self.corr.correct(self.problem, &mut y, &opts);
            if report.converged() {
                if let Ok(det) = self.corr.tangent(&mut t) {
                    let floquet = self.problem.floquet(&bp.x, bp.lambda);
                    self.problem.accepted(0, &bp.x, bp.lambda);
                    let first = Point {
                        lambda: bp.lambda,
                        x: bp.x.clone(),
                        ds: 0.0,
                        newton_iterations: 0,
                        residual_norm: 0.0,
                        stable: floquet.as_ref().and_then(Floquet::stable),
                        floquet,
                    };
                    let second = self.point(&y, ds, &report, 1, None);
                    let points = vec![first, second];
                    return Ok(self.trace(
                        Start {
                            points,
                            y,
                            t,
                            det_sign: det.sign,
                        },
                        bounds,
                    ));
                }
            }
            ds = step::halved(ds, &self.settings).ok_or(ContinuationError::BranchSwitch(
                "no converged step off the branch point",
            ))?;
        }
    }

    /// The point at `y`, the `index`-th of its branch; `floquet` when already computed there.
    fn point(
        &self,
        y: &[f64],
        ds: f64,
        report: &NewtonReport,
        index: usize,
        floquet: Option<Option<Floquet>>,
    ) -> Point {
        let n = y.len() - 1;
        let floquet = floquet.unwrap_or_else(|| self.problem.floquet(&y[..n], y[n]));
        self.problem.accepted(index, &y[..n], y[n]);
        Point {
            lambda: y[n],
            x: y[..n].to_vec(),
            ds,
            newton_iterations: report.iterations,
            residual_norm: report.residual_norm,
            stable: floquet.as_ref().and_then(Floquet::stable),
            floquet,
        }
    }

    /// The stepping loop.
    fn trace(&mut self, start: Start, (lo, hi): (f64, f64)) -> Branch {
        let Start {
            mut points,
            mut y,
            mut t,
            mut det_sign,
        } = start;
        let s = self.settings.clone();
        let problem = self.problem;
        let n = y.len() - 1;
        let w = s.state_weight;
        let opts = NewtonOptions::corrector(&s);
        let y0 = y.clone();
        let t0 = t.clone();
        let mut y_new = vec![0.0; n + 1];
        let mut t_new = vec![0.0; n + 1];
        let mut secant = vec![0.0; n + 1];
        let m = if s.detect_events {
            problem.monitor_count()
        } else {
            0
        };
        let (mut g, mut g_new) = (vec![0.0; m], vec![0.0; m]);
        if m > 0 {
            problem.monitors(&y[..n], y[n], &mut g);
        }
        let mut special_points = Vec::new();
        let mut stability_changes: Vec<StabilityChange> = Vec::new();
        let mut ds = s.ds_initial;
        let mut left_start = false;
        // The segments [points[k], points[k + 1]] traced so far, by the sign of the determinant at
        // their end (index 0: negative, 1: positive). Running back over a segment reverses the
        // tangent against the branch's own orientation, which flips that sign: only the segments
        // of the other sign can be retraced.
        let mut segments: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
        let first_side = usize::from(det_sign > 0.0);
        segments[first_side].extend(0..points.len() - 1);
        let mut steps = 0;
        let finish =
            |points: Vec<Point>, special_points, stability_changes, reason, residual_norm| {
                let last: &Point = points.last().expect("a branch has its start point");
                let stop = Stop {
                    reason,
                    lambda: last.lambda,
                    x: last.x.clone(),
                    residual_norm,
                };
                Branch {
                    points,
                    special_points,
                    stability_changes,
                    stop,
                }
            };
        loop {
            if steps == s.max_steps {
                let res = points.last().map_or(0.0, |p| p.residual_norm);
                return finish(
                    points,
                    special_points,
                    stability_changes,
                    StopReason::MaxSteps,
                    res,
                );
            }
            let h = step::capped(ds, &y, &t, &s);
            y_new
                .iter_mut()
                .zip(&y)
                .zip(&t)
                .for_each(|((v, a), b)| *v = a + h * b);
            self.corr.set_arclength(&y, &t, h);
            let report = self.corr.correct(problem, &mut y_new, &opts);
            let mut angle = 0.0;
            let det_new = report
                .converged()
                .then(|| self.corr.tangent(&mut t_new).ok())
                .flatten();
            let accepted = det_new.is_some() && {
                angle = step::angle_w(&t, &t_new, w);
                secant
                    .iter_mut()
                    .zip(&y_new)
                    .zip(&y)
                    .for_each(|((v, a), b)| *v = a - b);
                step::acceptable(angle, step::angle_w(&t, &secant, w), &s)
            };
            let arc = Arc {
                y: &y,
                t: &t,
                ds: h,
                index: points.len() - 1,
            };
            // A sign change of det [J_x J_λ; (W t)ᵀ] is a branch point only if det vanishes on the
            // arc; a step that lands on a neighbouring segment traced the other way (a close pair
            // of legs) flips it too, with no zero between. Such a step is rejected and halved.
            let crossing = match det_new {
                Some(d) if s.detect_branch_points && accepted && d.sign != det_sign => {
                    let located = locate_branch_point(problem, &mut self.corr, &arc, &s);
                    Some(located).filter(|l| l.1.status == IterStatus::Converged)
                }
                _ => None,
            };
            let jumped = s.detect_branch_points
                && accepted
                && det_new.is_some_and(|d| d.sign != det_sign)
                && crossing.is_none();
            let Some(det_new) = det_new.filter(|_| accepted && !jumped) else {
                match step::halved(h, &s) {
                    Some(d) => ds = d,
                    None => {
                        return finish(
                            points,
                            special_points,
                            stability_changes,
                            StopReason::MinStep,
                            report.residual_norm,
                        )
                    }
                }
                continue;
            };
            steps += 1;
            let mut found: Vec<(f64, SpecialPoint)> = Vec::new();
            let fold_on_arc = t[n] * t_new[n] < 0.0;
            if s.detect_folds && fold_on_arc {
                found.push(locate_fold(problem, &mut self.corr, &arc, &s));
            }
            if let Some(bp) = crossing {
                found.push(bp);
            }
            if m > 0 {
                problem.monitors(&y_new[..n], y_new[n], &mut g_new);
                found.extend(locate_events(problem, &mut self.corr, &arc, &g, &g_new, &s));
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
            let floquet_new = problem.floquet(&y_new[..n], y_new[n]);
            let mut changes = Vec::new();
            if s.detect_stability_changes {
                let previous = points.last().and_then(|p| p.floquet.as_ref());
                if let (Some(fa), Some(fb)) = (previous, floquet_new.as_ref()) {
                    if fa.unstable != fb.unstable {
                        let ends = (fa, fb);
                        let corr = &mut self.corr;
                        let fold = found.iter().find(|f| f.1.kind == SpecialKind::Fold);
                        let on_arc = (fold_on_arc, fold);
                        changes = locate_changes(problem, corr, &arc, ends, on_arc, &s);
                    }
                }
            }
            let lambda = y_new[n];
            if lambda > hi || lambda < lo {
                let bound = if lambda > hi { hi } else { lo };
                let (at, point) = self.bound_point(&arc, bound, points.len());
                special_points.extend(found.into_iter().filter(|f| f.0 <= at).map(|f| f.1));
                stability_changes.extend(changes.into_iter().filter(|f| f.0 <= at).map(|f| f.1));
                let res = point.residual_norm;
                points.push(point);
                return finish(
                    points,
                    special_points,
                    stability_changes,
                    StopReason::ParameterBound(bound),
                    res,
                );
            }
            special_points.extend(found.into_iter().map(|f| f.1));
            stability_changes.extend(changes.into_iter().map(|f| f.1));
            let index = points.len();
            points.push(self.point(&y_new, h, &report, index, Some(floquet_new)));
            let side = usize::from(det_new.sign > 0.0);
            if let Some(over_point) = retraced(&points, &segments[1 - side], &y_new, &t_new, w) {
                let res = report.residual_norm;
                return finish(
                    points,
                    special_points,
                    stability_changes,
                    StopReason::Retraced { over_point },
                    res,
                );
            }
            segments[side].push(index - 1);
            if s.detect_closed_loop {
                if !left_start {
                    left_start = dist_w(&y_new, &y0, w) > 3.0 * h;
                } else if dot_w(&t_new, &t0, w) > 0.0 && passes_near(&y0, &y, &y_new, w) {
                    let res = report.residual_norm;
                    return finish(
                        points,
                        special_points,
                        stability_changes,
                        StopReason::ClosedLoop,
                        res,
                    );
                }
            }
            ds = step::adapted(h, report.iterations, angle, &s);
            std::mem::swap(&mut y, &mut y_new);
            std::mem::swap(&mut t, &mut t_new);
            std::mem::swap(&mut g, &mut g_new);
            det_sign = det_new.sign;
        }
    }

    /// The point where `arc` crosses λ = `bound`: located on the arclength, then corrected at
    /// λ = bound exactly (natural parameter); the located point is kept if that correction fails.
    fn bound_point(&mut self, arc: &Arc, bound: f64, index: usize) -> (f64, Point) {
        let n = arc.y.len() - 1;
        let s = &self.settings;
        let located = locate_on_arc(self.problem, &mut self.corr, arc, s, s.step_tol, |tr| {
            tr.y[n] - bound
        });
        let mut y = located.y.clone();
        y[n] = bound;
        self.corr.set_lambda(bound);
        let report = self
            .corr
            .correct(self.problem, &mut y, &NewtonOptions::corrector(s));
        if report.converged() {
            y[n] = bound;
            (located.s, self.point(&y, located.s, &report, index, None))
        } else {
            let mut r = vec![0.0; n];
            self.problem.residual(&located.y[..n], located.y[n], &mut r);
            let fallback = NewtonReport {
                residual_norm: crate::linalg::norm_inf(&r),
                ..report
            };
            (
                located.s,
                self.point(&located.y, located.s, &fallback, index, None),
            )
        }
    }
}

/// Convenience: `Continuation::new(problem, settings)?.switch_branch(bp, side, bounds)`.
pub fn switch_branch<P: Problem + ?Sized>(
    problem: &P,
    bp: &SpecialPoint,
    settings: Settings,
    side: Side,
    bounds: (f64, f64),
) -> Result<Branch, ContinuationError> {
    Continuation::new(problem, settings)?.switch_branch(bp, side, bounds)
}

fn check_bounds((lo, hi): (f64, f64), lambda0: f64) -> Result<(), ContinuationError> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(ContinuationError::InvalidRange("need finite λ_min < λ_max"));
    }
    if !(lo..=hi).contains(&lambda0) {
        return Err(ContinuationError::InvalidRange(
            "start parameter outside the bounds",
        ));
    }
    Ok(())
}

/// The earlier segment k, from `points[k]` to `points[k + 1]` (one of `segments`), that the new
/// point `y` lies on, within a quarter of the segment's length (W-norm), while its tangent `t`
/// points against the segment: the path is running back over states it already passed.
fn retraced(points: &[Point], segments: &[usize], y: &[f64], t: &[f64], w: f64) -> Option<usize> {
    let n = y.len() - 1;
    let lambda = y[n];
    let flat = |p: &Point| -> Vec<f64> { p.x.iter().copied().chain([p.lambda]).collect() };
    segments.iter().copied().find(|&k| {
        let (p, q) = (&points[k], &points[k + 1]);
        if lambda < p.lambda.min(q.lambda) || lambda > p.lambda.max(q.lambda) {
            return false;
        }
        let (a, b) = (flat(p), flat(q));
        let d: Vec<f64> = b.iter().zip(&a).map(|(u, v)| u - v).collect();
        dot_w(&d, t, w) < 0.0 && passes_near(y, &a, &b, w)
    })
}

/// W-distance ‖a − b‖_W.
fn dist_w(a: &[f64], b: &[f64], w: f64) -> f64 {
    let n = a.len() - 1;
    let sx: f64 = a[..n]
        .iter()
        .zip(&b[..n])
        .map(|(p, q)| (p - q).powi(2))
        .sum();
    (w * sx + (a[n] - b[n]).powi(2)).sqrt()
}

/// Whether the segment [a, b] passes `p` within a quarter of its length (W-norm): the closed-loop
/// test, applied once the branch has left its start.
fn passes_near(p: &[f64], a: &[f64], b: &[f64], w: f64) -> bool {
    let n = p.len() - 1;
    let wi = |i: usize| if i < n { w } else { 1.0 };
    let (mut dd, mut de, mut ee) = (0.0, 0.0, 0.0);
    for i in 0..=n {
        let (d, e) = (b[i] - a[i], p[i] - a[i]);
        dd += wi(i) * d * d;
        de += wi(i) * d * e;
        ee += wi(i) * e * e;
    }
    let tau = de / dd;
    (0.0..=1.0).contains(&tau) && ee - tau * de <= 0.0625 * dd
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f64, lambda: f64) -> Point {
        Point {
            lambda,
            x: vec![x],
            ds: 0.0,
            newton_iterations: 0,
            residual_norm: 0.0,
            stable: None,
            floquet: None,
        }
    }

    /// Points along x = 2λ for λ = 0, 0.1, …, 0.5: a new point on the segment from λ = 0.2 to 0.3
    /// is a retrace when its tangent points back along the line, not when it points forward (a
    /// closed loop comes back that way) or when it lies beside the segment (a neighbouring leg).
    #[test]
    fn a_point_on_an_earlier_segment_moving_back_along_it_is_a_retrace() {
        let points: Vec<Point> = (0..6)
            .map(|i| point(0.2 * i as f64, 0.1 * i as f64))
            .collect();
        let segments: Vec<usize> = (0..5).collect();
        let norm = 5.0_f64.sqrt();
        let back = [-2.0 / norm, -1.0 / norm];
        let forward = [2.0 / norm, 1.0 / norm];
        let on = [0.5, 0.25];
        assert_eq!(retraced(&points, &segments, &on, &back, 1.0), Some(2));
        assert_eq!(retraced(&points, &segments, &on, &forward, 1.0), None);
        // Across the line, along the unit normal (1, −2)/√5: 0.04 is within a quarter of the
        // segment length √0.05/4 ≈ 0.056, 0.08 is not.
        let across = |d: f64| [0.5 + d / norm, 0.25 - 2.0 * d / norm];
        let (beside, off) = (across(0.04), across(0.08));
        assert_eq!(retraced(&points, &segments, &beside, &back, 1.0), Some(2));
        assert_eq!(retraced(&points, &segments, &off, &back, 1.0), None);
        // Only the segments handed in are candidates.
        assert_eq!(retraced(&points, &[0, 1, 3, 4], &on, &back, 1.0), None);
    }
}
