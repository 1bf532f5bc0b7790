//! Systems with two parameters, F(x, λ, μ) = 0, and the one-parameter views of them the engine
//! traces: in λ at fixed μ ([`AtFixedMu`]: the response curve) and in μ at fixed λ
//! ([`AtFixedLambda`]: the homotopy of the isola search). The third view, the fold curve in
//! (λ, μ), is [`crate::FoldCurve`].

use crate::multipliers::Floquet;
use crate::Problem;
use nalgebra::DMatrix;

/// A smooth system F(x, λ, μ) = 0 with state x ∈ Rⁿ and two scalar parameters: λ, the one a
/// response curve is traced in (a frequency), and μ, a second one (a damping ratio, a forcing
/// level). Buffers follow the rules of [`Problem`]: the caller sizes them, implementations
/// overwrite them completely and do not allocate.
pub trait TwoParameterProblem: Sync {
    /// Number of state unknowns n.
    fn dim(&self) -> usize;

    /// Residual F(x, λ, μ), written to `out`.
    fn residual(&self, x: &[f64], lambda: f64, mu: f64, out: &mut [f64]);

    /// ∂F/∂x (n × n) into `jx` and ∂F/∂λ into `jl`.
    fn jacobian(&self, x: &[f64], lambda: f64, mu: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]);

    /// ∂F/∂μ into `out`.
    fn mu_derivative(&self, x: &[f64], lambda: f64, mu: f64, out: &mut [f64]);

    /// F, ∂F/∂x and ∂F/∂λ together; the default calls [`TwoParameterProblem::residual`] and
    /// [`TwoParameterProblem::jacobian`].
    fn residual_and_jacobian(
        &self,
        x: &[f64],
        lambda: f64,
        mu: f64,
        out: &mut [f64],
        jx: &mut DMatrix<f64>,
        jl: &mut [f64],
    ) {
        self.residual(x, lambda, mu, out);
        self.jacobian(x, lambda, mu, jx, jl);
    }

    /// Optional stability of the solution (x, λ, μ), as [`Problem::floquet`].
    fn floquet(&self, _x: &[f64], _lambda: f64, _mu: f64) -> Option<Floquet> {
        None
    }
}

/// F(·, λ, μ) as a problem in λ with μ fixed.
pub struct AtFixedMu<'a, Q: TwoParameterProblem + ?Sized> {
    /// The two-parameter system.
    pub problem: &'a Q,
    /// The fixed μ.
    pub mu: f64,
}

impl<Q: TwoParameterProblem + ?Sized> Problem for AtFixedMu<'_, Q> {
    fn dim(&self) -> usize {
        self.problem.dim()
    }

    fn residual(&self, x: &[f64], lambda: f64, out: &mut [f64]) {
        self.problem.residual(x, lambda, self.mu, out)
    }

    fn jacobian(&self, x: &[f64], lambda: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        self.problem.jacobian(x, lambda, self.mu, jx, jl)
    }

    fn residual_and_jacobian(
        &self,
        x: &[f64],
        lambda: f64,
        out: &mut [f64],
        jx: &mut DMatrix<f64>,
        jl: &mut [f64],
    ) {
        self.problem
            .residual_and_jacobian(x, lambda, self.mu, out, jx, jl)
    }

    fn floquet(&self, x: &[f64], lambda: f64) -> Option<Floquet> {
        self.problem.floquet(x, lambda, self.mu)
    }
}

/// F(·, λ, μ) as a problem in μ with λ fixed, with one monitor μ − μ_target whose zeros the
/// engine locates as events: every solution at μ_target the homotopy path passes.
pub struct AtFixedLambda<'a, Q: TwoParameterProblem + ?Sized> {
    /// The two-parameter system.
    pub problem: &'a Q,
    /// The fixed λ.
    pub lambda: f64,
    /// The μ whose crossings are located.
    pub target: f64,
}

impl<Q: TwoParameterProblem + ?Sized> Problem for AtFixedLambda<'_, Q> {
    fn dim(&self) -> usize {
        self.problem.dim()
    }

    fn residual(&self, x: &[f64], mu: f64, out: &mut [f64]) {
        self.problem.residual(x, self.lambda, mu, out)
    }

    fn jacobian(&self, x: &[f64], mu: f64, jx: &mut DMatrix<f64>, jm: &mut [f64]) {
        // ∂F/∂λ is written to `jm` first and then overwritten by ∂F/∂μ: no scratch needed.
        self.problem.jacobian(x, self.lambda, mu, jx, jm);
        self.problem.mu_derivative(x, self.lambda, mu, jm);
    }

    fn monitor_count(&self) -> usize {
        1
    }

    fn monitors(&self, _x: &[f64], mu: f64, out: &mut [f64]) {
        out[0] = mu - self.target;
    }

    fn monitor_name(&self, _k: usize) -> String {
        "mu=target".into()
    }
}
