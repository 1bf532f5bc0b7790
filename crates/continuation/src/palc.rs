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
use crate::corner_turns::{CornerTurns, Seen, Turn};
use crate::events::{locate_events, locate_on_arc, Arc};
use crate::floquet::{locate_changes, Floquet};
use crate::fold::locate_fold;
use crate::hooks::{Control, FloquetProvider, Monitors, Observer};
use crate::linalg::dot_w;
use crate::newton::{Corrector, IterStatus, NewtonOptions, NewtonReport};
use crate::settings::SettingsError;
use crate::window::{self, margin, Deferred, Excursion};
use crate::{step, Problem, Settings, SpecialKind};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::rc::Rc;
use thiserror::Error;

/// Initial direction of travel in λ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Direction {
    /// Start with dλ/ds > 0.
    Increasing,
    /// Start with dλ/ds < 0.
    Decreasing,
}

impl Direction {
    /// The direction from λ₀ towards λ_end (increasing when λ_end > λ₀) and the interval
    /// between them.
    pub fn towards(lambda0: f64, lambda_end: f64) -> (Direction, (f64, f64)) {
        let direction = if lambda_end > lambda0 {
            Direction::Increasing
        } else {
            Direction::Decreasing
        };
        (
            direction,
            (lambda0.min(lambda_end), lambda0.max(lambda_end)),
        )
    }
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
    /// The parameter vector does not have one entry per parameter of the problem, or the lens
    /// is not one of them.
    #[error(
        "parameter vector of {got} entries with lens {lens}; the problem has {expected} parameters"
    )]
    Parameters {
        /// Number of parameters of the problem.
        expected: usize,
        /// Length of the vector given.
        got: usize,
        /// The lens given.
        lens: usize,
    },
    /// A branch cannot be resumed.
    #[error("cannot resume the branch: {0}")]
    Resume(&'static str),
}

/// A continuation engine bound to one problem and one set of settings; owns the workspace.
///
/// The problem's parameter vector starts as [`Problem::parameters`] and the lens at 0; the
/// builder methods choose others and hand in the hooks the run reports to: monitor functions
/// whose zeros become events, a Floquet provider for the stability of every point, an observer
/// of every accepted point.
pub struct Continuation<'a, P: Problem + ?Sized> {
    problem: &'a P,
    settings: Settings,
    corr: Corrector,
    parameters: Vec<f64>,
    lens: usize,
    monitors: Option<&'a dyn Monitors>,
    floquet: Option<&'a dyn FloquetProvider>,
    observer: Option<&'a dyn Observer>,
}

/// What a [`Trace`] yields: accepted points and located special points in arclength order, and
/// last the stop.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// An accepted point of the branch.
    Point(Point),
    /// A fold, branch point or monitor zero, located between the previous point and the next.
    Special(SpecialPoint),
    /// A change of the unstable multiplier count, located between the previous point and the next.
    StabilityChange(StabilityChange),
    /// The run ended: why and where. Nothing follows.
    Stop(Stop),
}

/// The points of a branch so far as (x, λ) vectors of length m, stored one after another.
struct Path {
    m: usize,
    data: Vec<f64>,
}

impl Path {
    /// The path of the points `ys`, each of length `m`.
    fn new<'y>(m: usize, ys: impl IntoIterator<Item = &'y [f64]>) -> Self {
        let mut path = Path {
            m,
            data: Vec::new(),
        };
        ys.into_iter().for_each(|y| path.push(y));
        path
    }

    fn len(&self) -> usize {
        self.data.len() / self.m
    }

    fn get(&self, k: usize) -> &[f64] {
        &self.data[k * self.m..(k + 1) * self.m]
    }

    fn last(&self) -> &[f64] {
        self.get(self.len() - 1)
    }

    fn push(&mut self, y: &[f64]) {
        self.data.extend_from_slice(y);
    }
}

/// Where tracing begins: the branch so far, the last point's tangent, determinant sign and
/// Floquet data, and which of its segments may not be retraced.
struct Start {
    path: Path,
    t: Vec<f64>,
    det_sign: f64,
    floquet: Option<Floquet>,
    residual_norm: f64,
    /// Indices of the earlier segments to check for retracing (all of the start's sign).
    checked: std::ops::Range<usize>,
    /// Closed-loop reference: the point and tangent the loop must come back to, and whether the
    /// path has left it already.
    origin: (Vec<f64>, Vec<f64>, bool),
}

impl<'a, P: Problem + ?Sized> Continuation<'a, P> {
    /// Validates the settings and allocates the workspace for `problem.dim()` unknowns.
    ///
    /// # Errors
    /// [`ContinuationError::Settings`] when a setting is out of range.
    pub fn new(problem: &'a P, settings: Settings) -> Result<Self, ContinuationError> {
        settings.validate()?;
        let parameters = problem.parameters();
        let corr = Corrector::new(problem.dim(), settings.state_weight, parameters.clone(), 0);
        Ok(Self {
            problem,
            settings,
            corr,
            parameters,
            lens: 0,
            monitors: None,
            floquet: None,
            observer: None,
        })
    }

    /// The parameter vector p to evaluate the problem at (its lens entry is overwritten by λ).
    pub fn with_parameters(mut self, p: &[f64]) -> Self {
        self.parameters = p.to_vec();
        self
    }

    /// Continues in `p[lens]`.
    pub fn with_lens(mut self, lens: usize) -> Self {
        self.lens = lens;
        self
    }

    /// Locates the zeros of `monitors` along the branch as events.
    pub fn with_monitors(mut self, monitors: &'a dyn Monitors) -> Self {
        self.monitors = Some(monitors);
        self
    }

    /// Computes the Floquet data of every accepted point with `floquet` (and locates the
    /// changes of stability).
    pub fn with_floquet(mut self, floquet: &'a dyn FloquetProvider) -> Self {
        self.floquet = Some(floquet);
        self
    }

    /// Shows every accepted point to `observer`, which may stop the run.
    pub fn with_observer(mut self, observer: &'a dyn Observer) -> Self {
        self.observer = Some(observer);
        self
    }

    /// The index of the parameter continued in ([`Continuation::with_lens`]).
    pub fn lens(&self) -> usize {
        self.lens
    }

    /// The settings in use.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The parameter vector with λ = `lambda` in its lens entry.
    pub fn parameters_at(&self, lambda: f64) -> Vec<f64> {
        let mut p = self.parameters.clone();
        if let Some(v) = p.get_mut(self.lens) {
            *v = lambda;
        }
        p
    }

    /// Traces from λ₀ towards λ_end (the direction follows the sign of λ_end − λ₀) and stops on
    /// leaving the interval between them. `x0` is a guess, corrected at fixed λ₀ first.
    ///
    /// # Errors
    /// As [`Continuation::trace`].
    pub fn run(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        lambda_end: f64,
    ) -> Result<Branch, ContinuationError> {
        let (direction, bounds) = Direction::towards(lambda0, lambda_end);
        self.run_bounded(x0, lambda0, direction, bounds)
    }

    /// Traces from λ₀ in `direction`, stopping when λ leaves `bounds = (λ_min, λ_max)`.
    ///
    /// # Errors
    /// As [`Continuation::trace`].
    pub fn run_bounded(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        direction: Direction,
        bounds: (f64, f64),
    ) -> Result<Branch, ContinuationError> {
        Ok(self.trace(x0, lambda0, direction, bounds)?.branch())
    }

    /// The stepping loop from λ₀ in `direction` within `bounds`, as an iterator of [`Event`]s
    /// ending with [`Event::Stop`]. `x0` is a guess, corrected at fixed λ₀ first; the first
    /// event is that point.
    ///
    /// # Errors
    /// [`ContinuationError::InvalidRange`] for empty or non-finite bounds or λ₀ outside them,
    /// [`ContinuationError::Dimension`] / [`ContinuationError::Parameters`] for a guess or
    /// parameter vector of the wrong length or a lens out of range,
    /// [`ContinuationError::StartFailed`] when Newton at λ₀ does not converge and
    /// [`ContinuationError::SingularStart`] when the start point is singular.
    pub fn trace(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        direction: Direction,
        bounds: (f64, f64),
    ) -> Result<Trace<'_, 'a, P>, ContinuationError> {
        self.start(x0, lambda0, direction, (bounds, bounds))
    }

    /// Traces from λ₀ towards λ_end as [`Continuation::run`] does, over the window between them:
    /// a path that leaves the window and comes back within [`Settings::window_margin`] is kept
    /// whole, one that does not is cut back to where it left ([`crate::window`]).
    ///
    /// # Errors
    /// As [`Continuation::trace_window`].
    pub fn run_window(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        lambda_end: f64,
    ) -> Result<Branch, ContinuationError> {
        let (direction, window) = Direction::towards(lambda0, lambda_end);
        Ok(self.trace_window(x0, lambda0, direction, window)?.branch())
    }

    /// [`Continuation::trace`] over `window = (λ_min, λ_max)`, with the excursions of
    /// [`crate::window`]: the path may leave the window up to [`Settings::window_margin`] and
    /// is kept where it comes back.
    ///
    /// # Errors
    /// As [`Continuation::trace`]; [`ContinuationError::InvalidRange`] also for a window whose
    /// margin bounds are not finite.
    pub fn trace_window(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        direction: Direction,
        window: (f64, f64),
    ) -> Result<Trace<'_, 'a, P>, ContinuationError> {
        check_bounds(window, lambda0)?;
        let bounds = margin(window, self.settings.window_margin);
        self.start(x0, lambda0, direction, (window, bounds))
    }

    /// The stepping loop from the guess `x0` at λ₀ within `window`, cut at `bounds` (its margin).
    fn start(
        &mut self,
        x0: &[f64],
        lambda0: f64,
        direction: Direction,
        (window, bounds): ((f64, f64), (f64, f64)),
    ) -> Result<Trace<'_, 'a, P>, ContinuationError> {
        check_bounds(bounds, lambda0)?;
        let n = self.problem.dim();
        if x0.len() != n {
            return Err(ContinuationError::Dimension {
                expected: n,
                got: x0.len(),
            });
        }
        self.prepare()?;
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
        let (first, control) = self.point(&y, 0.0, &report, 0, None);
        let start = Start {
            path: Path::new(n + 1, [y.as_slice()]),
            origin: (y, t.clone(), false),
            t,
            det_sign: orientation * det.sign,
            floquet: first.floquet.clone(),
            residual_norm: first.residual_norm,
            checked: 0..0,
        };
        Ok(Trace::new(
            self,
            start,
            (window, bounds),
            vec![first],
            control,
        ))
    }

    /// Starts on the other branch through the branch point `bp` (found by a previous run), along
    /// its tangent oriented by `side`, and traces it within `bounds`. The first point is `bp`.
    ///
    /// # Errors
    /// As [`Continuation::trace_switched`].
    pub fn switch_branch(
        &mut self,
        bp: &SpecialPoint,
        side: Side,
        bounds: (f64, f64),
    ) -> Result<Branch, ContinuationError> {
        Ok(self.trace_switched(bp, side, bounds)?.branch())
    }

    /// [`Continuation::switch_branch`] as an iterator of [`Event`]s.
    ///
    /// # Errors
    /// [`ContinuationError::InvalidRange`] for bad bounds, [`ContinuationError::Parameters`]
    /// for a bad parameter vector or lens, [`ContinuationError::BranchSwitch`] when `bp` is not
    /// a branch point of this problem, has no second null vector, or no step off it converges.
    pub fn trace_switched(
        &mut self,
        bp: &SpecialPoint,
        side: Side,
        bounds: (f64, f64),
    ) -> Result<Trace<'_, 'a, P>, ContinuationError> {
        check_bounds(bounds, bp.lambda)?;
        let n = self.problem.dim();
        if bp.kind != SpecialKind::BranchPoint || bp.x.len() != n || bp.tangent.len() != n + 1 {
            return Err(ContinuationError::BranchSwitch(
                "not a branch point of this problem",
            ));
        }
        self.prepare()?;
        let p = self.parameters_at(bp.lambda);
        let w = self.settings.state_weight;
        let phi = second_tangent(self.problem, bp, (&p, self.lens), w, side)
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
                    let start_report = NewtonReport {
                        status: IterStatus::Converged,
                        iterations: 0,
                        residual_norm: 0.0,
                        last_step: 0.0,
                    };
                    let (first, c0) = self.point(&y_bp, 0.0, &start_report, 0, None);
                    let (second, c1) = self.point(&y, ds, &report, 1, None);
                    let control = if c0 == Control::Stop { c0 } else { c1 };
                    let start = Start {
                        path: Path::new(n + 1, [y_bp.as_slice(), y.as_slice()]),
                        origin: (y, t.clone(), false),
                        t,
                        det_sign: det.sign,
                        floquet: second.floquet.clone(),
                        residual_norm: second.residual_norm,
                        checked: 0..1,
                    };
                    return Ok(Trace::new(
                        self,
                        start,
                        (bounds, bounds),
                        vec![first, second],
                        control,
                    ));
                }
            }
            ds = step::halved(ds, &self.settings).ok_or(ContinuationError::BranchSwitch(
                "no converged step off the branch point",
            ))?;
        }
    }

    /// Continues `branch` (traced by this engine's problem, parameters and lens) from its last
    /// point within `bounds`, in the direction it was going, and appends what it finds to it:
    /// points, special points, stability changes, and the new stop.
    ///
    /// # Errors
    /// As [`Continuation::resume`].
    pub fn extend(
        &mut self,
        branch: &mut Branch,
        bounds: (f64, f64),
    ) -> Result<(), ContinuationError> {
        let tail = self.resume(branch, bounds)?.branch();
        branch.points.extend(tail.points);
        branch.special_points.extend(tail.special_points);
        branch.stability_changes.extend(tail.stability_changes);
        branch.stop = tail.stop;
        Ok(())
    }

    /// The stepping loop continuing `branch` from its last point, oriented by the secant of its
    /// last two points; yields the new points (indexed after the branch's own) and events. The
    /// closed-loop test refers to the branch's first point; only segments traced after the
    /// resumption are checked for retracing.
    ///
    /// # Errors
    /// [`ContinuationError::InvalidRange`] for bad bounds or a last point outside them,
    /// [`ContinuationError::Dimension`] / [`ContinuationError::Parameters`] for a branch of
    /// another problem or a bad parameter vector, [`ContinuationError::Resume`] when the branch
    /// has fewer than two distinct points or its last point does not correct.
    pub fn resume(
        &mut self,
        branch: &Branch,
        bounds: (f64, f64),
    ) -> Result<Trace<'_, 'a, P>, ContinuationError> {
        let n = self.problem.dim();
        let flat = |p: &Point| -> Vec<f64> { p.x.iter().copied().chain([p.lambda]).collect() };
        let ys: Vec<Vec<f64>> = branch.points.iter().map(flat).collect();
        if let Some(bad) = ys.iter().find(|y| y.len() != n + 1) {
            return Err(ContinuationError::Dimension {
                expected: n,
                got: bad.len() - 1,
            });
        }
        let [.., before, last] = ys.as_slice() else {
            return Err(ContinuationError::Resume("fewer than two points"));
        };
        check_bounds(bounds, last[n])?;
        self.prepare()?;
        let w = self.settings.state_weight;
        let secant: Vec<f64> = last.iter().zip(before).map(|(a, b)| a - b).collect();
        let length = dot_w(&secant, &secant, w).sqrt();
        if !(length > 0.0 && length.is_finite()) {
            return Err(ContinuationError::Resume("the last two points coincide"));
        }
        let unit: Vec<f64> = secant.iter().map(|v| v / length).collect();
        self.corr.set_arclength(before, &unit, length);
        let mut y = last.clone();
        let report = self.corr.correct(
            self.problem,
            &mut y,
            &NewtonOptions::corrector(&self.settings),
        );
        let mut t = vec![0.0; n + 1];
        let det = match report.converged() {
            true => self.corr.tangent(&mut t).ok(),
            false => None,
        }
        .ok_or(ContinuationError::Resume("the last point does not correct"))?;
        let last_point = branch.points.last().expect("two points at least");
        let first = ys[0].clone();
        let left = dist_w(&y, &first, w) > 3.0 * length;
        let first_tangent = unit_secant(&ys[0], &ys[1], w);
        let start = Start {
            path: Path::new(n + 1, ys.iter().map(Vec::as_slice)),
            origin: (first, first_tangent, left),
            t,
            det_sign: det.sign,
            floquet: last_point.floquet.clone(),
            residual_norm: last_point.residual_norm,
            checked: 0..0,
        };
        Ok(Trace::new(
            self,
            start,
            (bounds, bounds),
            Vec::new(),
            Control::Continue,
        ))
    }

    /// Checks the parameter vector and lens, and hands them to the corrector.
    fn prepare(&mut self) -> Result<(), ContinuationError> {
        let expected = self.problem.parameter_names().len();
        if self.parameters.len() != expected || self.lens >= expected {
            return Err(ContinuationError::Parameters {
                expected,
                got: self.parameters.len(),
                lens: self.lens,
            });
        }
        self.corr.set_parameters(&self.parameters, self.lens);
        Ok(())
    }

    /// The point at `y`, the `index`-th of its branch, shown to the observer; `floquet` when
    /// already computed there.
    fn point(
        &mut self,
        y: &[f64],
        ds: f64,
        report: &NewtonReport,
        index: usize,
        floquet: Option<Option<Floquet>>,
    ) -> (Point, Control) {
        let n = y.len() - 1;
        let floquet = match (floquet, self.floquet) {
            (Some(f), _) => f,
            (None, Some(provider)) => provider.floquet(&y[..n], self.corr.params_at(y[n])),
            (None, None) => None,
        };
        let point = Point {
            lambda: y[n],
            x: y[..n].to_vec(),
            ds,
            newton_iterations: report.iterations,
            residual_norm: report.residual_norm,
            stable: floquet.as_ref().and_then(Floquet::stable),
            floquet,
        };
        let control = self
            .observer
            .map_or(Control::Continue, |o| o.accepted(index, &point));
        (point, control)
    }

    /// The point where `arc` crosses λ = `bound`: located on the arclength, then corrected at
    /// λ = bound exactly (natural parameter); the located point is kept if that correction fails.
    fn bound_point(&mut self, arc: &Arc, bound: f64, index: usize) -> (f64, Point) {
        let n = arc.y.len() - 1;
        let s = &self.settings;
        let located = locate_on_arc(
            self.problem,
            &mut self.corr,
            arc,
            s,
            s.step_tol,
            None,
            |tr| tr.y[n] - bound,
        );
        let mut y = located.y.clone();
        y[n] = bound;
        self.corr.set_lambda(bound);
        let report = self
            .corr
            .correct(self.problem, &mut y, &NewtonOptions::corrector(s));
        if report.converged() {
            y[n] = bound;
            (located.s, self.point(&y, located.s, &report, index, None).0)
        } else {
            let mut r = vec![0.0; n];
            let p = self.corr.params_at(located.y[n]);
            self.problem.residual(&located.y[..n], p, &mut r);
            let fallback = NewtonReport {
                residual_norm: crate::linalg::norm_inf(&r),
                ..report
            };
            let point = self.point(&located.y, located.s, &fallback, index, None).0;
            (located.s, point)
        }
    }
}

/// The stepping loop of a [`Continuation`] as an iterator of [`Event`]s; the last is
/// [`Event::Stop`]. Dropping it early leaves the branch where it is.
pub struct Trace<'c, 'a, P: Problem + ?Sized> {
    engine: &'c mut Continuation<'a, P>,
    /// The engine's settings, shared with each step (they do not change during a run).
    settings: Rc<Settings>,
    /// The window (λ_min, λ_max), and the margin bounds where an excursion out of it is cut
    /// ([`crate::window`]; the same for a run without a window).
    window: (f64, f64),
    bounds: (f64, f64),
    /// The excursion out of the window under way, its events held.
    excursion: Option<Excursion<Event>>,
    pending: VecDeque<Event>,
    /// The events after the corner-turn filter, to yield.
    released: VecDeque<Event>,
    turns: CornerTurns<Event>,
    /// The turn of each fold queued (its point index and λ's bits), for the filter.
    fold_turns: Vec<(usize, u64, Turn)>,
    done: bool,
    path: Path,
    y: Vec<f64>,
    t: Vec<f64>,
    det_sign: f64,
    floquet: Option<Floquet>,
    residual_norm: f64,
    y_new: Vec<f64>,
    t_new: Vec<f64>,
    secant: Vec<f64>,
    g: Vec<f64>,
    g_new: Vec<f64>,
    ds: f64,
    steps: usize,
    /// The last step from the current point rejected for turning the tangent: (length, turn).
    probe: Option<(f64, f64)>,
    origin: (Vec<f64>, Vec<f64>, bool),
    /// The segments [path[k], path[k + 1]] traced so far, by the sign of the determinant at
    /// their end (index 0: negative, 1: positive). Running back over a segment reverses the
    /// tangent against the branch's own orientation, which flips that sign: only the segments
    /// of the other sign can be retraced.
    segments: [Vec<usize>; 2],
}

impl<'c, 'a, P: Problem + ?Sized> Trace<'c, 'a, P> {
    fn new(
        engine: &'c mut Continuation<'a, P>,
        start: Start,
        (window, bounds): ((f64, f64), (f64, f64)),
        first: Vec<Point>,
        control: Control,
    ) -> Self {
        let Start {
            path,
            t,
            det_sign,
            floquet,
            residual_norm,
            checked,
            origin,
        } = start;
        let y = path.last().to_vec();
        let n = y.len() - 1;
        let m = match (engine.settings.detect_events, engine.monitors) {
            (true, Some(monitors)) => monitors.count(),
            _ => 0,
        };
        let (mut g, g_new) = (vec![0.0; m], vec![0.0; m]);
        if let (true, Some(monitors)) = (m > 0, engine.monitors) {
            monitors.values(&y[..n], engine.corr.params_at(y[n]), &mut g);
        }
        let mut segments: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
        segments[usize::from(det_sign > 0.0)].extend(checked);
        let ds = engine.settings.ds_initial;
        let turns = CornerTurns::new(t[n], &engine.settings);
        let settings = Rc::new(engine.settings.clone());
        let mut trace = Trace {
            settings,
            engine,
            window,
            bounds,
            excursion: None,
            pending: first.into_iter().map(Event::Point).collect(),
            released: VecDeque::new(),
            turns,
            fold_turns: Vec::new(),
            done: false,
            path,
            y,
            t,
            det_sign,
            floquet,
            residual_norm,
            y_new: vec![0.0; n + 1],
            t_new: vec![0.0; n + 1],
            secant: vec![0.0; n + 1],
            g,
            g_new,
            ds,
            steps: 0,
            probe: None,
            origin,
            segments,
        };
        if control == Control::Stop {
            trace.finish(StopReason::Observer, residual_norm);
        }
        trace
    }

    /// Runs to the end and collects the branch (the points this trace yields).
    pub fn branch(self) -> Branch {
        let mut points = Vec::new();
        let mut special_points = Vec::new();
        let mut stability_changes = Vec::new();
        let mut stop = None;
        for event in self {
            match event {
                Event::Point(p) => points.push(p),
                Event::Special(s) => special_points.push(s),
                Event::StabilityChange(c) => stability_changes.push(c),
                Event::Stop(s) => stop = Some(s),
            }
        }
        Branch {
            points,
            special_points,
            stability_changes,
            stop: stop.expect("a trace ends with its stop"),
        }
    }

    /// Queues `event`, or holds it while an excursion is under way.
    fn emit(&mut self, event: Event) {
        match &mut self.excursion {
            Some(excursion) => excursion.held.push(event),
            None => self.pending.push_back(event),
        }
    }

    /// Ends the excursion under way, if any, keeping it: its deferred Floquet data computed, its
    /// held events queued.
    fn keep_excursion(&mut self) {
        self.resolve_deferred();
        if let Some(excursion) = self.excursion.take() {
            self.pending.extend(excursion.held);
        }
    }

    /// Computes the Floquet data of the excursion's deferred steps' points, in order, and locates
    /// the stability changes between them (each held before its step's point); the last one's is
    /// then the current point's ([`window::Deferred`]).
    fn resolve_deferred(&mut self) {
        let Some(excursion) = self.excursion.as_mut() else {
            return;
        };
        if excursion.deferred.is_empty() {
            return;
        }
        let deferred = std::mem::take(&mut excursion.deferred);
        let Some(provider) = self.engine.floquet else {
            return;
        };
        let s = Rc::clone(&self.settings);
        let (problem, corr) = (self.engine.problem, &mut self.engine.corr);
        let held = std::mem::take(&mut excursion.held);
        let mut events = Vec::with_capacity(held.len());
        let mut steps = deferred.iter().peekable();
        let mut fa = self.floquet.take();
        for (k, event) in held.into_iter().enumerate() {
            let (step, mut point) = match (steps.next_if(|d| d.at == k), event) {
                (Some(step), Event::Point(point)) => (step, point),
                (_, event) => {
                    events.push(event);
                    continue;
                }
            };
            let fb = provider.floquet(&point.x, corr.params_at(point.lambda));
            if let (true, Some(a), Some(b)) = (s.detect_stability_changes, &fa, &fb) {
                if a.unstable != b.unstable {
                    let arc = Arc {
                        y: &step.y,
                        t: &step.t,
                        ds: step.ds,
                        index: step.index,
                    };
                    let fold = (step.fold_on_arc, step.fold.as_ref());
                    let changes = locate_changes(problem, provider, corr, &arc, (a, b), fold, &s);
                    events.extend(changes.into_iter().map(|c| Event::StabilityChange(c.1)));
                }
            }
            point.stable = fb.as_ref().and_then(Floquet::stable);
            point.floquet = fb;
            fa = point.floquet.clone();
            events.push(Event::Point(point));
        }
        self.floquet = fa;
        excursion.held = events;
    }

    /// Queues the stop at the last point (after an excursion under way, which is kept).
    fn finish(&mut self, reason: StopReason, residual_norm: f64) {
        self.keep_excursion();
        let last = self.path.last();
        let n = last.len() - 1;
        self.pending.push_back(Event::Stop(Stop {
            reason,
            lambda: last[n],
            x: last[..n].to_vec(),
            residual_norm,
        }));
        self.done = true;
    }

    /// Steps until one step is accepted (its events queued) or the run stops.
    fn advance(&mut self) {
        let s = Rc::clone(&self.settings);
        let problem = self.engine.problem;
        let n = self.y.len() - 1;
        let w = s.state_weight;
        let opts = NewtonOptions::corrector(&s);
        let (lo, hi) = self.bounds;
        loop {
            if self.steps == s.max_steps {
                self.finish(StopReason::MaxSteps, self.residual_norm);
                return;
            }
            let (y, t) = (&self.y, &self.t);
            let h = step::capped(self.ds, y, t, &s);
            self.y_new
                .iter_mut()
                .zip(y)
                .zip(t)
                .for_each(|((v, a), b)| *v = a + h * b);
            let corr = &mut self.engine.corr;
            corr.set_arclength(y, t, h);
            let report = corr.correct(problem, &mut self.y_new, &opts);
            let mut angle = 0.0;
            let mut corner = false;
            let det_new = report
                .converged()
                .then(|| corr.tangent(&mut self.t_new).ok())
                .flatten();
            let accepted = det_new.is_some() && {
                angle = step::angle_w(t, &self.t_new, w);
                self.secant
                    .iter_mut()
                    .zip(&self.y_new)
                    .zip(y)
                    .for_each(|((v, a), b)| *v = a - b);
                let off = step::angle_w(t, &self.secant, w);
                if angle > s.max_tangent_angle {
                    let angles = step::StepAngles {
                        turn: angle,
                        off,
                        back: step::angle_w(&self.secant, &self.t_new, w),
                    };
                    corner = step::corner(self.probe, h, &angles, &s);
                    if !corner {
                        self.probe = Some((h, angle));
                    }
                }
                corner || step::acceptable(angle, off, &s)
            };
            // A fold pair inside the step (dλ/ds of one sign at both ends, two zeros between,
            // step.rs): retried to the pair's middle, unless that is below ds_min.
            let pair = (s.detect_folds && accepted)
                .then(|| {
                    let new = (&self.y_new[..], &self.t_new[..]);
                    step::fold_pair_on_step((y, t), new, &s)
                })
                .flatten()
                .map(|u| u * h)
                .filter(|&d| d >= s.ds_min);
            let accepted = accepted && pair.is_none();
            let arc = Arc {
                y,
                t,
                ds: h,
                index: self.path.len() - 1,
            };
            // A sign change of det [J_x J_λ; (W t)ᵀ] is a branch point only if det vanishes on the
            // arc; a step that lands on a neighbouring segment traced the other way (a close pair
            // of legs) flips it too, with no zero between. Such a step is rejected and halved.
            let crossing = match det_new {
                Some(d) if s.detect_branch_points && accepted && d.sign != self.det_sign => {
                    let located = locate_branch_point(problem, corr, &arc, &s);
                    Some(located).filter(|l| l.1.status == IterStatus::Converged)
                }
                _ => None,
            };
            let jumped = s.detect_branch_points
                && accepted
                && det_new.is_some_and(|d| d.sign != self.det_sign)
                && crossing.is_none();
            let Some(det_new) = det_new.filter(|_| accepted && !jumped) else {
                match pair.or_else(|| step::halved(h, &s)) {
                    Some(d) => self.ds = d,
                    None => self.finish(StopReason::MinStep, report.residual_norm),
                }
                if self.done {
                    return;
                }
                continue;
            };
            self.steps += 1;
            self.probe = None;
            let mut found: Vec<(f64, SpecialPoint)> = Vec::new();
            let fold_on_arc = t[n] * self.t_new[n] < 0.0;
            if s.detect_folds && fold_on_arc {
                let (at, fold, refined) = locate_fold(problem, corr, &arc, &s, corner);
                let kind = t[n].signum();
                let turn = match corner && !refined {
                    true => Turn::Corner(kind),
                    false => Turn::Smooth(kind),
                };
                self.fold_turns
                    .push((fold.after_point, fold.lambda.to_bits(), turn));
                found.push((at, fold));
            }
            if let Some(bp) = crossing {
                found.push(bp);
            }
            if let (false, Some(monitors)) = (self.g.is_empty(), self.engine.monitors) {
                let p = corr.params_at(self.y_new[n]);
                monitors.values(&self.y_new[..n], p, &mut self.g_new);
                let (ga, gb) = (&self.g, &self.g_new);
                found.extend(locate_events(problem, monitors, corr, &arc, ga, gb, &s));
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
            let lambda = self.y_new[n];
            // A step that stays beyond the bound an excursion left by: its Floquet data waits
            // for the excursion's decision; any other step needs the deferred ones' first.
            let defer = self.engine.floquet.is_some()
                && self
                    .excursion
                    .as_ref()
                    .is_some_and(|e| window::beyond(self.window, lambda) == Some(e.bound));
            if !defer {
                self.resolve_deferred();
            }
            let (problem, corr) = (self.engine.problem, &mut self.engine.corr);
            let arc = Arc {
                y: &self.y,
                t: &self.t,
                ds: h,
                index: self.path.len() - 1,
            };
            let floquet_new = match defer {
                true => None,
                false => self
                    .engine
                    .floquet
                    .and_then(|f| f.floquet(&self.y_new[..n], corr.params_at(lambda))),
            };
            let mut changes = Vec::new();
            if let (true, false, Some(provider)) =
                (s.detect_stability_changes, defer, self.engine.floquet)
            {
                if let (Some(fa), Some(fb)) = (self.floquet.as_ref(), floquet_new.as_ref()) {
                    if fa.unstable != fb.unstable {
                        let fold = found.iter().find(|f| f.1.kind == SpecialKind::Fold);
                        let on_arc = (fold_on_arc, fold);
                        changes =
                            locate_changes(problem, provider, corr, &arc, (fa, fb), on_arc, &s);
                    }
                }
            }
            let index = self.path.len();
            match window::beyond(self.window, lambda) {
                Some(bound) if self.excursion.as_ref().is_none_or(|e| e.bound != bound) => {
                    // The step leaves the window (an excursion out of the other side, crossed
                    // in one step, is kept): the point on the bound, and what lies before it.
                    self.keep_excursion();
                    let arc = Arc {
                        y: &self.y,
                        t: &self.t,
                        ds: h,
                        index: index - 1,
                    };
                    let (at, exit) = self.engine.bound_point(&arc, bound, index);
                    let (before, after): (Vec<_>, _) = found.into_iter().partition(|f| f.0 <= at);
                    let (changes_before, changes_after): (Vec<_>, _) =
                        changes.into_iter().partition(|f| f.0 <= at);
                    (found, changes) = (after, changes_after);
                    self.pending
                        .extend(before.into_iter().map(|f| Event::Special(f.1)));
                    self.pending.extend(
                        changes_before
                            .into_iter()
                            .map(|f| Event::StabilityChange(f.1)),
                    );
                    self.excursion = Some(Excursion {
                        bound,
                        exit,
                        held: Vec::new(),
                        deferred: Vec::new(),
                    });
                }
                Some(_) => {}
                None => self.keep_excursion(),
            }
            if lambda > hi || lambda < lo {
                // Past the margin: the excursion is cut back to its exit.
                let Excursion { bound, exit, .. } = self
                    .excursion
                    .take()
                    .expect("a step past the margin leaves the window");
                let res = exit.residual_norm;
                let y_bound: Vec<f64> = exit.x.iter().copied().chain([exit.lambda]).collect();
                self.path.push(&y_bound);
                self.pending.push_back(Event::Point(exit));
                self.finish(StopReason::ParameterBound(bound), res);
                return;
            }
            if let (true, Some(excursion)) = (defer, self.excursion.as_mut()) {
                let fold = found.iter().find(|f| f.1.kind == SpecialKind::Fold);
                excursion.deferred.push(Deferred {
                    y: self.y.clone(),
                    t: self.t.clone(),
                    ds: h,
                    index: index - 1,
                    fold_on_arc,
                    fold: fold.cloned(),
                    at: excursion.held.len() + found.len(),
                });
            }
            for f in found {
                self.emit(Event::Special(f.1));
            }
            for f in changes {
                self.emit(Event::StabilityChange(f.1));
            }
            let (point, control) =
                self.engine
                    .point(&self.y_new, h, &report, index, Some(floquet_new));
            if !defer {
                self.floquet = point.floquet.clone();
            }
            self.residual_norm = point.residual_norm;
            self.emit(Event::Point(point));
            self.path.push(&self.y_new);
            let side = usize::from(det_new.sign > 0.0);
            let (y_new, t_new) = (&self.y_new, &self.t_new);
            if let Some(over_point) =
                retraced(&self.path, &self.segments[1 - side], y_new, t_new, w)
            {
                self.finish(StopReason::Retraced { over_point }, report.residual_norm);
                return;
            }
            self.segments[side].push(index - 1);
            if s.detect_closed_loop {
                let (y0, t0, left) = &mut self.origin;
                if !*left {
                    *left = dist_w(y_new, y0, w) > 3.0 * h;
                } else if dot_w(t_new, t0, w) > 0.0 && passes_near(y0, &self.y, y_new, w) {
                    self.finish(StopReason::ClosedLoop, report.residual_norm);
                    return;
                }
            }
            if control == Control::Stop {
                self.finish(StopReason::Observer, report.residual_norm);
                return;
            }
            let turned = if corner { 0.0 } else { angle };
            self.ds = step::adapted(h, report.iterations, turned, &s);
            std::mem::swap(&mut self.y, &mut self.y_new);
            std::mem::swap(&mut self.t, &mut self.t_new);
            std::mem::swap(&mut self.g, &mut self.g_new);
            self.det_sign = det_new.sign;
            return;
        }
    }
}

impl<P: Problem + ?Sized> Iterator for Trace<'_, '_, P> {
    type Item = Event;

    fn next(&mut self) -> Option<Event> {
        while self.released.is_empty() {
            while self.pending.is_empty() && !self.done {
                self.advance();
            }
            let event = self.pending.pop_front()?;
            let seen = match &event {
                Event::Special(p) if p.kind == SpecialKind::Fold => {
                    let key = (p.after_point, p.lambda.to_bits());
                    let k = self.fold_turns.iter().position(|f| (f.0, f.1) == key);
                    k.map_or(Seen::Other, |k| {
                        Seen::Fold(p.lambda, self.fold_turns.swap_remove(k).2)
                    })
                }
                Event::Point(p) => Seen::Point(p.lambda),
                Event::Stop(_) => Seen::Stop,
                _ => Seen::Other,
            };
            self.turns.push(event, seen, &mut self.released);
        }
        self.released.pop_front()
    }
}

/// The unit (W-norm) secant from `a` to `b`.
fn unit_secant(a: &[f64], b: &[f64], w: f64) -> Vec<f64> {
    let d: Vec<f64> = b.iter().zip(a).map(|(p, q)| p - q).collect();
    let norm = dot_w(&d, &d, w).sqrt();
    d.iter().map(|v| v / norm).collect()
}

/// Convenience: `Continuation::new(problem, settings)?.switch_branch(bp, side, bounds)`, for a
/// problem continued in its first parameter at its own parameter values.
///
/// # Errors
/// As [`Continuation::trace_switched`].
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
fn retraced(points: &Path, segments: &[usize], y: &[f64], t: &[f64], w: f64) -> Option<usize> {
    let n = y.len() - 1;
    let lambda = y[n];
    segments.iter().copied().find(|&k| {
        let (a, b) = (points.get(k), points.get(k + 1));
        if lambda < a[n].min(b[n]) || lambda > a[n].max(b[n]) {
            return false;
        }
        let d: Vec<f64> = b.iter().zip(a).map(|(u, v)| u - v).collect();
        dot_w(&d, t, w) < 0.0 && passes_near(y, a, b, w)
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

    fn point(x: f64, lambda: f64) -> Vec<f64> {
        vec![x, lambda]
    }

    /// Points along x = 2λ for λ = 0, 0.1, …, 0.5: a new point on the segment from λ = 0.2 to 0.3
    /// is a retrace when its tangent points back along the line, not when it points forward (a
    /// closed loop comes back that way) or when it lies beside the segment (a neighbouring leg).
    #[test]
    fn a_point_on_an_earlier_segment_moving_back_along_it_is_a_retrace() {
        let ys: Vec<Vec<f64>> = (0..6)
            .map(|i| point(0.2 * i as f64, 0.1 * i as f64))
            .collect();
        let points = Path::new(2, ys.iter().map(Vec::as_slice));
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
