//! The hooks handed to the runner beside the problem: monitor functions ([`Monitors`]), a
//! stability provider ([`FloquetProvider`]) and observers of accepted points ([`Observer`]).

use crate::branch::Point;
use crate::multipliers::Floquet;

/// Named test functions g_k(x, p) whose zero crossings along a branch are located as events.
pub trait Monitors {
    /// Number of monitor functions.
    fn count(&self) -> usize;

    /// Values g_k(x, p), written to `out` (length [`Monitors::count`]).
    fn values(&self, x: &[f64], p: &[f64], out: &mut [f64]);

    /// Name of monitor k, used to label its located events.
    fn name(&self, k: usize) -> String;
}

/// The stability hook: Floquet multipliers of the solution (x, p), their uncertainties and the
/// decision made from them ([`Floquet::new`]), or `None` when it cannot say. Called once per
/// accepted point, outside the corrector loop, and at the trial points of the stability-change
/// locator.
pub trait FloquetProvider {
    /// Floquet data at (x, p).
    fn floquet(&self, x: &[f64], p: &[f64]) -> Option<Floquet>;
}

/// What an [`Observer`] wants after an accepted point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on tracing.
    Continue,
    /// Stop the run here ([`crate::StopReason::Observer`]).
    Stop,
}

/// Sees every accepted point of a run (after its Floquet data is computed), e.g. to show
/// progress, and may stop the run early.
pub trait Observer {
    /// The `index`-th point of the branch was accepted.
    fn accepted(&self, index: usize, point: &Point) -> Control;
}

impl<F: Fn(usize, &Point) -> Control> Observer for F {
    fn accepted(&self, index: usize, point: &Point) -> Control {
        self(index, point)
    }
}
