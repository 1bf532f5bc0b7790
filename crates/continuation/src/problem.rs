//! The problem trait every continuation problem implements.

use crate::multipliers::Floquet;
use nalgebra::DMatrix;

/// A smooth system F(x, λ) = 0 with state x ∈ Rⁿ and one scalar continuation parameter λ.
///
/// Which physical parameter λ stands for is the implementor's business (a frequency, a damping
/// ratio, a forcing scale): the engine only ever sees a scalar.
///
/// Buffers are supplied by the caller and have the right size (`out.len() == dim()`,
/// `jx` is `dim() × dim()`, `jl.len() == dim()`); implementations overwrite them completely and
/// must not allocate, since they run inside the corrector loop.
pub trait Problem: Sync {
    /// Number of state unknowns n.
    fn dim(&self) -> usize;

    /// Residual F(x, λ), written to `out`.
    fn residual(&self, x: &[f64], lambda: f64, out: &mut [f64]);

    /// Jacobians ∂F/∂x (into `jx`, n × n) and ∂F/∂λ (into `jl`) at (x, λ).
    fn jacobian(&self, x: &[f64], lambda: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]);

    /// F(x, λ), ∂F/∂x and ∂F/∂λ together, as the corrector needs them at every iteration. The
    /// default calls [`Problem::residual`] and [`Problem::jacobian`]; a problem whose two share
    /// work (one pass over its elements) overrides it.
    fn residual_and_jacobian(
        &self,
        x: &[f64],
        lambda: f64,
        out: &mut [f64],
        jx: &mut DMatrix<f64>,
        jl: &mut [f64],
    ) {
        self.residual(x, lambda, out);
        self.jacobian(x, lambda, jx, jl);
    }

    /// Number of user monitor functions g_k(x, λ) whose zero crossings are located as events.
    fn monitor_count(&self) -> usize {
        0
    }

    /// Values of the monitor functions at (x, λ), written to `out` (length [`Problem::monitor_count`]).
    fn monitors(&self, _x: &[f64], _lambda: f64, _out: &mut [f64]) {}

    /// Names of the monitor functions, used to label located events.
    fn monitor_name(&self, k: usize) -> String {
        format!("monitor{k}")
    }

    /// Optional stability hook: the Floquet multipliers of the solution (x, λ), their
    /// uncertainties and the decision made from them ([`Floquet::new`]), or `None` when the
    /// problem does not say. Called once per accepted point, outside the corrector loop, and at
    /// the trial points of the stability-change locator.
    fn floquet(&self, _x: &[f64], _lambda: f64) -> Option<Floquet> {
        None
    }

    /// Progress callback: the `index`-th point (x, λ) of the branch was accepted. Called once per
    /// point of the result, after [`Problem::floquet`]; the default does nothing.
    fn accepted(&self, _index: usize, _x: &[f64], _lambda: f64) {}
}
