//! The result of a continuation run: accepted points, located special points and the stop reason.

use crate::multipliers::{ChangeKind, Floquet};
use crate::IterStatus;
use serde::{Deserialize, Serialize};

/// One accepted point of the branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Continuation parameter λ.
    pub lambda: f64,
    /// State x.
    pub x: Vec<f64>,
    /// Arclength step that reached this point (0 for the first point).
    pub ds: f64,
    /// Corrector iterations spent on it.
    pub newton_iterations: usize,
    /// ∞-norm of the bordered residual at the point.
    pub residual_norm: f64,
    /// Stability from [`Point::floquet`]: `Some(true)` stable, `Some(false)` unstable, `None`
    /// marginal or not computed.
    pub stable: Option<bool>,
    /// Floquet data from the run's [`crate::FloquetProvider`], if it has one.
    #[serde(default)]
    pub floquet: Option<Floquet>,
}

/// What kind of special point was located.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpecialKind {
    /// Limit point: dλ/ds = 0, J_x singular.
    Fold,
    /// Simple branch point: [J_x J_λ] rank-deficient, two branches cross.
    BranchPoint,
    /// Zero of the monitor function with this index and name.
    Event {
        /// Index k of g_k in the run's [`crate::Monitors`].
        index: usize,
        /// [`crate::Monitors::name`] of it.
        name: String,
    },
}

/// A point located on the branch by one of the locators, with what it is (`K`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Located<K> {
    /// Its kind.
    pub kind: K,
    /// λ at the located point.
    pub lambda: f64,
    /// x at the located point.
    pub x: Vec<f64>,
    /// Unit tangent (x, λ components) of the traced branch at the point.
    pub tangent: Vec<f64>,
    /// It lies between `points[after_point]` and `points[after_point + 1]`.
    pub after_point: usize,
    /// Estimated bound on the error in λ (last locator update).
    pub accuracy: f64,
    /// Why the locator stopped (anything but `Converged` means a detected, poorly located point).
    pub status: IterStatus,
    /// Locator iterations.
    pub iterations: usize,
}

/// A located fold, branch point or event.
pub type SpecialPoint = Located<SpecialKind>;

/// A located change of the number of unstable Floquet multipliers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityChange {
    /// Where, and its kind from the critical multiplier.
    #[serde(flatten)]
    pub at: Located<ChangeKind>,
    /// The critical multiplier (re, im) at the located point.
    pub multiplier: (f64, f64),
    /// Unstable multipliers before the change (in arclength order).
    pub unstable_before: usize,
    /// Unstable multipliers after it.
    pub unstable_after: usize,
    /// Crossings that coincide here (a complex pair counts once): 2 for two real multipliers
    /// through +1 at the same point, as a symmetric pair of DOFs gives. Coincident means located
    /// within [`crate::floquet::COINCIDENT`] times the location accuracy (see
    /// [`crate::floquet`]). Absent in older files: 1.
    #[serde(default = "one")]
    pub multiplicity: usize,
}

fn one() -> usize {
    1
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StopReason {
    /// The branch reached this parameter bound; the last point lies on it.
    ParameterBound(f64),
    /// [`crate::Settings::max_steps`] accepted steps.
    MaxSteps,
    /// The step was halved below [`crate::Settings::ds_min`].
    MinStep,
    /// The branch came back to its first point.
    ClosedLoop,
    /// The last point lies on the segment from `points[over_point]` to `points[over_point + 1]`,
    /// traced the other way: the path turned back over states it had already passed (it
    /// crossed from one segment to another it then followed backwards). The points before the
    /// turn are valid; the range beyond was not reached.
    Retraced {
        /// Index of the earlier point where the retraced segment begins.
        over_point: usize,
    },
    /// An [`crate::Observer`] asked to stop after the last point.
    Observer,
}

/// Where and why a run stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stop {
    /// Why.
    pub reason: StopReason,
    /// λ of the last accepted point.
    pub lambda: f64,
    /// x of the last accepted point.
    pub x: Vec<f64>,
    /// Residual norm of the last corrector solve (for `MinStep` the failed attempt).
    pub residual_norm: f64,
}

/// A traced branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// Accepted points in arclength order.
    pub points: Vec<Point>,
    /// Located special points in arclength order.
    pub special_points: Vec<SpecialPoint>,
    /// Located changes of the unstable multiplier count, in arclength order (empty when the
    /// run has no Floquet provider).
    #[serde(default)]
    pub stability_changes: Vec<StabilityChange>,
    /// Why and where the run stopped.
    pub stop: Stop,
}

impl Branch {
    /// Located folds.
    pub fn folds(&self) -> impl Iterator<Item = &SpecialPoint> {
        self.special_points
            .iter()
            .filter(|p| p.kind == SpecialKind::Fold)
    }

    /// Located branch points.
    pub fn branch_points(&self) -> impl Iterator<Item = &SpecialPoint> {
        self.special_points
            .iter()
            .filter(|p| p.kind == SpecialKind::BranchPoint)
    }

    /// States where the polyline through the points crosses λ = `lambda` (linear interpolation
    /// between neighbouring points; a point exactly at `lambda` may appear twice).
    pub fn crossings(&self, lambda: f64) -> Vec<Vec<f64>> {
        self.points
            .windows(2)
            .filter_map(|w| {
                let (p, q) = (&w[0], &w[1]);
                let span = q.lambda - p.lambda;
                let t = (lambda - p.lambda) / span;
                (span != 0.0 && (0.0..=1.0).contains(&t))
                    .then(|| p.x.iter().zip(&q.x).map(|(a, b)| a + t * (b - a)).collect())
            })
            .collect()
    }

    /// Located events.
    pub fn events(&self) -> impl Iterator<Item = &SpecialPoint> {
        self.special_points
            .iter()
            .filter(|p| matches!(p.kind, SpecialKind::Event { .. }))
    }
}
