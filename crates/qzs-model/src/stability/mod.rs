//! Stability of harmonic-balance solutions: Floquet exponents by Hill's method ([`hill`]), checked
//! by the monodromy matrix of the variational equations ([`monodromy`]), reported to the engine at
//! every accepted point by [`Hill`] as its [`FloquetProvider`], time-domain checks of
//! the orbits ([`time_check`]), the predicted jumps of slow sweeps ([`jumps`]) and where a sweep
//! measured on a branch segment leaves it ([`sweep_exit`]). docs/stability.md.

pub mod hill;
pub mod jumps;
pub mod monodromy;
pub mod sweep_exit;
pub mod time_check;

pub use hill::{Hill, HillResult, Selection};
pub use jumps::{
    predict, JumpSettings, JumpState, PredictedJump, Settled, SweepEnd, SweepPrediction,
};
pub use monodromy::{monodromy_matrix, monodromy_multipliers};
pub use sweep_exit::{jump_exits, sweep_exit, JumpExit, SweepExit};
pub use time_check::{orbit_deviation, OrbitDeviation};

use crate::hb::Operating;
use continuation::{Floquet, FloquetProvider};

/// Hill's method as the engine's stability hook: the Floquet data of the solution `x` at the
/// balance's parameter vector `p` ([`Operating::from_parameters`]).
impl FloquetProvider for Hill {
    fn floquet(&self, x: &[f64], p: &[f64]) -> Option<Floquet> {
        Some(Hill::floquet(self, x, &Operating::from_parameters(p)))
    }
}
