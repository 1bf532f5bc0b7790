//! Windowed runs ([`crate::Continuation::trace_window`]): the branch over a window [λ_min, λ_max]
//! is the path inside it, with the excursions outside that come back into it.
//!
//! A windowed run starts inside the window. Where a step leaves it, the point on the bound is
//! located and corrected at λ = bound exactly (as a run without a window ends), and held; the path
//! goes on outside, up to the margin of [`crate::Settings::window_margin`] f: λ down to
//! min(λ_min·f, λ_min/f) and up to max(λ_max·f, λ_max/f) (λ_min/f and λ_max·f for positive bounds;
//! a bound at 0 has no margin). Then
//! - a path that comes back into the window is kept whole: the points of the excursion, whose λ
//!   lies outside the window, are points of the branch, and so are the special points and
//!   stability changes located on it;
//! - a path that reaches the margin first is cut back to where it left: the held point on the
//!   bound ends the branch with [`crate::StopReason::ParameterBound`] at that bound, and nothing of
//!   the excursion is kept. On the far side that is the end of the range. On the side the run
//!   started from it is a real end too: the path turned back and left the window for good (as a
//!   run without a window that comes back to its start bound);
//! - a run that stops otherwise during an excursion (max steps, min step, retrace, closed loop,
//!   observer) keeps the excursion and that stop.
//!
//! The events of an excursion are held until it is decided, so a kept one yields its events in
//! arclength order and a cut one yields none; the indices of later points do not change (the held
//! point on the bound takes the index of the excursion's first point). An observer sees every
//! accepted point as it is accepted, an excursion's too.
//!
//! The Floquet data of the points beyond the bound, and the stability changes between them, are
//! computed only for a kept excursion, when it is decided (`Deferred`): a cut one costs no
//! Floquet evaluation past its first step (an observer sees those points without it).

use crate::branch::{Point, SpecialPoint};

/// The margin bounds of `window` with factor `f` ≥ 1: (min(λ_min f, λ_min/f), max(λ_max f, λ_max/f)).
pub(crate) fn margin((lo, hi): (f64, f64), f: f64) -> (f64, f64) {
    ((lo * f).min(lo / f), (hi * f).max(hi / f))
}

/// The bound of `window` that `lambda` lies beyond, if any.
pub(crate) fn beyond((lo, hi): (f64, f64), lambda: f64) -> Option<f64> {
    if lambda > hi {
        Some(hi)
    } else if lambda < lo {
        Some(lo)
    } else {
        None
    }
}

/// An excursion under way: the bound it left, the point there, and its events `E` held.
pub(crate) struct Excursion<E> {
    /// The bound the path left the window at.
    pub(crate) bound: f64,
    /// The point on it, which ends the branch if the excursion is cut.
    pub(crate) exit: Point,
    /// The excursion's events so far, in arclength order.
    pub(crate) held: Vec<E>,
    /// Its steps whose Floquet data waits for the decision, in order.
    pub(crate) deferred: Vec<Deferred>,
}

/// A step of an excursion whose end point's Floquet data, and the stability changes on it, are
/// computed only if the excursion is kept: the step's arc and what was found on it.
pub(crate) struct Deferred {
    /// The arc's start point and unit tangent.
    pub(crate) y: Vec<f64>,
    pub(crate) t: Vec<f64>,
    /// Its length, and the branch index of its start point.
    pub(crate) ds: f64,
    pub(crate) index: usize,
    /// Whether dλ/ds changes sign on it, and the fold located there (with its arclength).
    pub(crate) fold_on_arc: bool,
    pub(crate) fold: Option<(f64, SpecialPoint)>,
    /// The position of the step's point among the held events.
    pub(crate) at: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_scale_each_bound_away_from_the_window() {
        assert_eq!(margin((0.045, 0.3), 2.0), (0.0225, 0.6));
        assert_eq!(margin((-1.0, -0.5), 2.0), (-2.0, -0.25));
        assert_eq!(margin((0.0, 1.0), 2.0), (0.0, 2.0));
        assert_eq!(margin((0.5, 1.0), 1.0), (0.5, 1.0));
        assert_eq!(beyond((0.5, 1.0), 1.0), None);
        assert_eq!(beyond((0.5, 1.0), 1.5), Some(1.0));
        assert_eq!(beyond((0.5, 1.0), 0.25), Some(0.5));
    }
}
