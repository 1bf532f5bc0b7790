//! The harmonic balance as a two-parameter system R(U; Ω, μ) = 0 for the engine's isola search
//! and fold-curve continuation: λ = Ω and μ one of ζ (uniform over the DOFs), η or γ, the others
//! at the balance's operating values. Stability, when asked for, by Hill's method.

use crate::periodic::balance::{HarmonicBalance, HbError, HbParameter, Operating};
use crate::periodic::hill::Hill;
use crate::strut::StrutLaw;
use continuation::{Floquet, TwoParameterProblem};
use nalgebra::DMatrix;

/// R(U; Ω, μ) of a [`HarmonicBalance`].
pub struct FrequencyAnd<'a> {
    hb: &'a HarmonicBalance<StrutLaw>,
    second: HbParameter,
    hill: Option<Hill<StrutLaw>>,
}

impl<'a> FrequencyAnd<'a> {
    /// λ = Ω and μ = `second`, which must not be Ω (γ only for the cubic law).
    pub fn new(hb: &'a HarmonicBalance<StrutLaw>, second: HbParameter) -> Result<Self, HbError> {
        if second == HbParameter::Omega {
            return Err(HbError::SameParameter);
        }
        hb.check_parameter(second)?;
        Ok(Self {
            hb,
            second,
            hill: None,
        })
    }

    /// The same with Hill's method (all harmonics 0..=H) for the stability of every solution.
    pub fn with_stability(mut self) -> Result<Self, HbError> {
        self.hill = Some(Hill::new(self.hb)?);
        Ok(self)
    }

    /// The second parameter.
    pub fn second(&self) -> HbParameter {
        self.second
    }

    /// The operating values at (Ω, μ).
    pub fn operating(&self, omega: f64, mu: f64) -> Operating {
        self.hb
            .operating()
            .with(HbParameter::Omega, omega)
            .with(self.second, mu)
    }
}

impl TwoParameterProblem for FrequencyAnd<'_> {
    fn dim(&self) -> usize {
        continuation::Problem::dim(self.hb)
    }

    fn residual(&self, x: &[f64], omega: f64, mu: f64, out: &mut [f64]) {
        self.hb
            .evaluate(x, &self.operating(omega, mu), Some(out), None);
    }

    fn jacobian(&self, x: &[f64], omega: f64, mu: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        let op = self.operating(omega, mu);
        self.hb.evaluate(x, &op, None, Some(jx));
        self.hb.parameter_derivative(x, &op, HbParameter::Omega, jl);
    }

    fn mu_derivative(&self, x: &[f64], omega: f64, mu: f64, out: &mut [f64]) {
        let op = self.operating(omega, mu);
        self.hb.parameter_derivative(x, &op, self.second, out);
    }

    fn residual_and_jacobian(
        &self,
        x: &[f64],
        omega: f64,
        mu: f64,
        out: &mut [f64],
        jx: &mut DMatrix<f64>,
        jl: &mut [f64],
    ) {
        let op = self.operating(omega, mu);
        self.hb.evaluate(x, &op, Some(out), Some(jx));
        self.hb.parameter_derivative(x, &op, HbParameter::Omega, jl);
    }

    fn floquet(&self, x: &[f64], omega: f64, mu: f64) -> Option<Floquet> {
        let hill = self.hill.as_ref()?;
        Some(hill.floquet(x, &self.operating(omega, mu)))
    }
}
