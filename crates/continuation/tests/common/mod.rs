//! Test problems shared by the integration tests and the benchmark.
#![allow(dead_code)]

use continuation::{MatMut, Monitors, Problem};

/// Single cubic Duffing oscillator x'' + 2ζx' + γx³ = F cos Ωt, first harmonic x = a cos Ωt + b sin Ωt;
/// unknowns (a, b), λ = Ω. Optional monitor A² − level.
pub struct Duffing {
    pub zeta: f64,
    pub gamma: f64,
    pub force: f64,
    pub amplitude_event: Option<f64>,
}

impl Duffing {
    pub fn standard() -> Self {
        Self {
            zeta: 0.01,
            gamma: 1.0,
            force: 0.05,
            amplitude_event: None,
        }
    }
}

impl Problem for Duffing {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let (a, b, w) = (x[0], x[1], p[0]);
        let q = 0.75 * self.gamma * (a * a + b * b);
        out[0] = -w * w * a + 2.0 * self.zeta * w * b + q * a - self.force;
        out[1] = -w * w * b - 2.0 * self.zeta * w * a + q * b;
    }
    fn jacobian(&self, x: &[f64], p: &[f64], mut jx: MatMut<'_, f64>) {
        let (a, b, g, z, w) = (x[0], x[1], self.gamma, self.zeta, p[0]);
        jx[(0, 0)] = -w * w + 0.75 * g * (3.0 * a * a + b * b);
        jx[(0, 1)] = 2.0 * z * w + 1.5 * g * a * b;
        jx[(1, 0)] = -2.0 * z * w + 1.5 * g * a * b;
        jx[(1, 1)] = -w * w + 0.75 * g * (a * a + 3.0 * b * b);
    }
    fn parameter_derivative(&self, x: &[f64], p: &[f64], _k: usize, jl: &mut [f64]) {
        let (a, b, z, w) = (x[0], x[1], self.zeta, p[0]);
        jl[0] = -2.0 * w * a + 2.0 * z * b;
        jl[1] = -2.0 * w * b - 2.0 * z * a;
    }
}

/// The optional monitor A² − level.
impl Monitors for Duffing {
    fn count(&self) -> usize {
        usize::from(self.amplitude_event.is_some())
    }
    fn values(&self, x: &[f64], _p: &[f64], out: &mut [f64]) {
        if let Some(level) = self.amplitude_event {
            out[0] = x[0] * x[0] + x[1] * x[1] - level;
        }
    }
    fn name(&self, _k: usize) -> String {
        "amplitude".into()
    }
}
