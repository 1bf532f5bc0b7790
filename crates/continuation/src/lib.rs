//! Generic numerical continuation of F(x, p) = 0, x ∈ Rⁿ, in one entry λ = `p[k]` of a parameter
//! vector p.
//!
//! The engine knows only the [`Problem`] trait: a residual and its Jacobians with respect to the
//! state and to each parameter. It knows nothing of any physical model. What a run reports
//! besides the branch is handed to the runner ([`Continuation`]) as separate hooks: monitor
//! functions whose zeros are located ([`Monitors`]), a stability provider ([`FloquetProvider`])
//! and an observer of every accepted point ([`Observer`]). The stepping loop is an iterator of
//! [`Event`]s ([`Continuation::trace`]) ending with the stop; [`Continuation::run`] collects it
//! into a [`Branch`], and [`Continuation::extend`] resumes a branch from its last point.
//!
//! Where things are:
//! [`problem`] the trait · [`hooks`] monitors, Floquet provider, observers · [`settings`] tolerances and step bounds · `linalg`
//! bordered LU workspace ([`DenseLu`]) · `newton` Newton's method ([`newton()`], [`IterStatus`])
//! and the bordered corrector · `palc` the stepping loop ([`Continuation`], [`Trace`]) · `step`
//! step-size control · `events` sign-change location on the arclength (shared by all locators)
//! and monitor events · [`extremum`] the largest value of a function along a branch (peaks) · `fold` fold location (Moore–Spence) · `branch_point` branch points and
//! branch switching · [`floquet`] Floquet data and stability changes · [`branch`] the
//! serialisable result · `fold_curve` two-parameter fold continuation ([`FoldCurve`]) ·
//! [`deflation`] deflated Newton · [`isola_search`] the search for detached branches ·
//! [`window`] windowed runs, whose excursions out of the window are kept where they come back.
//!
//! ```
//! use continuation::{Continuation, MatMut, Problem, Settings, StopReason};
//!
//! /// x² − λ = 0 with a slaved second unknown 2y − x = 0: a fold at λ = 0.
//! struct Parabola;
//! impl Problem for Parabola {
//!     fn dim(&self) -> usize { 2 }
//!     fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
//!         out[0] = x[0] * x[0] - p[0];
//!         out[1] = 2.0 * x[1] - x[0];
//!     }
//!     fn jacobian(&self, x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
//!         jx[(0, 0)] = 2.0 * x[0];
//!         jx[(1, 0)] = -1.0;
//!         jx[(0, 1)] = 0.0;
//!         jx[(1, 1)] = 2.0;
//!     }
//!     fn parameter_derivative(&self, _x: &[f64], _p: &[f64], _k: usize, jl: &mut [f64]) {
//!         jl.copy_from_slice(&[-1.0, 0.0]);
//!     }
//! }
//!
//! // From λ = 1 (guess x ≈ 1) towards λ = −1: the branch turns at the fold and comes back to λ = 1.
//! let branch = Continuation::new(&Parabola, Settings::default())?.run(&[0.9, 0.4], 1.0, -1.0)?;
//! let fold = branch.folds().next().expect("one fold");
//! assert!(fold.lambda.abs() < 1e-10);
//! assert_eq!(branch.stop.reason, StopReason::ParameterBound(1.0));
//! assert_eq!(branch.stop.lambda, 1.0);
//! assert!((branch.stop.x[0] + 1.0).abs() < 1e-10);
//! # Ok::<(), continuation::ContinuationError>(())
//! ```
#![warn(missing_docs)]

pub mod branch;
mod branch_point;
mod corner_turns;
pub mod deflation;
mod events;
pub mod extremum;
pub mod floquet;
mod fold;
mod fold_curve;
pub mod hooks;
pub mod isola_search;
mod linalg;
mod multipliers;
mod newton;
mod palc;
pub mod problem;
pub mod settings;
mod step;
pub mod window;

pub use branch::{
    Branch, Located, Point, SpecialKind, SpecialPoint, StabilityChange, Stop, StopReason,
};
pub use branch_point::Side;
pub use deflation::{Deflated, DeflatedReport, DeflationSettings};
pub use extremum::{maximise_between, Extremum, ExtremumStop};
pub use faer::MatMut;
pub use floquet::{ChangeKind, Floquet, Stability, ToleranceCount};
pub use fold::{refine_fold, RefinedFold};
pub use fold_curve::FoldCurve;
pub use hooks::{Control, FloquetProvider, Monitors, Observer};
pub use isola_search::{
    search_isolas, FoundBranch, Homotopy, IsolaSearch, SearchInput, SearchProgress, SearchSettings,
};
pub use linalg::{DenseLu, Determinant, Singular};
pub use newton::{
    damped_newton, newton, Corrector, DampedOptions, IterStatus, NewtonOptions, NewtonReport,
    NewtonSystem, ResidualNorm, Stall,
};
pub use palc::{switch_branch, Continuation, ContinuationError, Direction, Event, Trace};
pub use problem::Problem;
pub use settings::{Settings, SettingsError, CORNER_ANGLE};
