//! Stability of harmonic-balance solutions: Floquet exponents by Hill's method
//! ([`crate::periodic::hill`]), checked by the monodromy matrix of the variational equations
//! ([`crate::periodic::monodromy`]), and the continuation
//! problem that reports them at every accepted point ([`WithStability`]), time-domain checks of
//! the orbits ([`time_check`]), the predicted jumps of slow sweeps ([`jumps`]) and where a sweep
//! measured on a branch segment leaves it ([`sweep_exit`]), both by the one rule of where a slow
//! sweep leaves a branch ([`mod@leaving`]). docs/stability.md.

pub mod jumps;
pub mod leaving;
pub mod sweep_exit;
pub mod time_check;

pub use jumps::{
    predict, JumpSettings, JumpState, PredictedJump, Settled, SweepEnd, SweepPrediction,
};
pub use leaving::{leaving, turns_back, Leaving};
pub use sweep_exit::{jump_exits, sweep_exit, JumpExit, SweepExit};
pub use time_check::{orbit_deviation, OrbitDeviation};

use crate::periodic::balance::HarmonicBalance;
use crate::periodic::hill::Hill;
use crate::strut::StrutLaw;
use continuation::{Floquet, Problem};
use nalgebra::DMatrix;

/// A harmonic balance that also reports Hill's Floquet data of each accepted point to the engine.
#[derive(Debug, Clone)]
pub struct WithStability<'a> {
    /// The balance traced (residual and Jacobians are delegated to it).
    pub hb: &'a HarmonicBalance<StrutLaw>,
    /// Hill's method for its solutions.
    pub hill: Hill<StrutLaw>,
}

impl<'a> WithStability<'a> {
    /// `hb` with Hill's method over all harmonics 0..=H of its layout, eigenvector selection.
    pub fn new(
        hb: &'a HarmonicBalance<StrutLaw>,
    ) -> Result<Self, crate::periodic::balance::HbError> {
        Ok(WithStability {
            hb,
            hill: Hill::new(hb)?,
        })
    }
}

impl Problem for WithStability<'_> {
    fn dim(&self) -> usize {
        self.hb.dim()
    }

    fn residual(&self, x: &[f64], lambda: f64, out: &mut [f64]) {
        self.hb.residual(x, lambda, out)
    }

    fn jacobian(&self, x: &[f64], lambda: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        self.hb.jacobian(x, lambda, jx, jl)
    }

    fn residual_and_jacobian(
        &self,
        x: &[f64],
        lambda: f64,
        out: &mut [f64],
        jx: &mut DMatrix<f64>,
        jl: &mut [f64],
    ) {
        self.hb.residual_and_jacobian(x, lambda, out, jx, jl)
    }

    fn floquet(&self, x: &[f64], lambda: f64) -> Option<Floquet> {
        Some(self.hill.floquet(x, &self.hb.operating_at(lambda)))
    }
}
