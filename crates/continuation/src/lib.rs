//! Generic numerical continuation of F(x, λ) = 0, x ∈ Rⁿ.
//!
//! The engine knows only the [`Problem`] trait: a residual, its Jacobians with respect to the state
//! and to the continuation parameter, and optional hooks. It knows nothing of any physical model.
//!
//! Where things are:
//! [`problem`] the trait · [`settings`] tolerances and step bounds · `linalg` bordered LU workspace ·
//! `newton` corrector and [`IterStatus`] · `palc` the stepping loop ([`Continuation`]) ·
//! `step` step-size control · `events` sign-change location on the arclength (shared by all
//! locators) and monitor events · `fold` fold location (Moore–Spence) · `branch_point` branch
//! points and branch switching · [`floquet`] Floquet data and stability changes · [`branch`] the
//! serialisable result · [`two_parameter`] systems F(x, λ, μ) and their one-parameter views ·
//! `fold_curve` two-parameter fold continuation ([`FoldCurve`]) · [`deflation`] deflated Newton ·
//! [`isola_search`] the search for detached branches.
//!
//! ```
//! use continuation::{Continuation, Problem, Settings, StopReason};
//! use nalgebra::DMatrix;
//!
//! /// x² − λ = 0 with a slaved second unknown 2y − x = 0: a fold at λ = 0.
//! struct Parabola;
//! impl Problem for Parabola {
//!     fn dim(&self) -> usize { 2 }
//!     fn residual(&self, x: &[f64], l: f64, out: &mut [f64]) {
//!         out[0] = x[0] * x[0] - l;
//!         out[1] = 2.0 * x[1] - x[0];
//!     }
//!     fn jacobian(&self, x: &[f64], _l: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
//!         jx.copy_from_slice(&[2.0 * x[0], -1.0, 0.0, 2.0]); // column-major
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

pub mod branch;
mod branch_point;
pub mod deflation;
mod events;
pub mod floquet;
mod fold;
mod fold_curve;
pub mod isola_search;
mod linalg;
mod multipliers;
mod newton;
mod palc;
pub mod problem;
pub mod settings;
mod step;
pub mod two_parameter;

pub use branch::{
    Branch, Located, Point, SpecialKind, SpecialPoint, StabilityChange, Stop, StopReason,
};
pub use branch_point::Side;
pub use deflation::{Deflated, DeflatedOutcome, DeflationSettings};
pub use floquet::{ChangeKind, Floquet, Stability};
pub use fold_curve::FoldCurve;
pub use isola_search::{
    search_isolas, FoundBranch, Homotopy, IsolaSearch, SearchInput, SearchProgress, SearchSettings,
};
pub use newton::{IterStatus, NewtonReport};
pub use palc::{switch_branch, Continuation, ContinuationError, Direction};
pub use problem::Problem;
pub use settings::{Settings, SettingsError};
pub use two_parameter::{AtFixedLambda, AtFixedMu, TwoParameterProblem};
