//! The exact periodic orbit by shooting: Newton on the period map, x(T) − x(0) = 0 with
//! T = 2π/Ω, using the fixed-step RK4 integrator ([`crate::integrate`]).
//!
//! [`Shooting`] is a continuation [`Problem`] in x₀ = (ū(0), ū'(0)) ∈ R²ⁿ and λ = Ω: its residual
//! is Φ_Ω(x₀) − x₀ with Φ_Ω the RK4 map over one forcing period at `steps` steps (phase 0 at
//! t̄ = 0), and its Jacobian is formed by central differences of Φ (relative step 1e-6). The
//! branch's folds are those of the periodic orbit itself, independent of any harmonic truncation;
//! the only discretisation is RK4's O((Ωh)⁴) error, h = T/steps.

use crate::integrate::{Dynamics, Integrator};
use crate::law::ForceLaw;
use crate::system::SecondOrderSystem;
use continuation::{newton, DenseLu, MatMut, NewtonOptions, NewtonReport, NewtonSystem, Problem};

/// Shooting on the RK4 period map of a system.
#[derive(Debug, Clone)]
pub struct Shooting<L> {
    dynamics: Dynamics<L>,
    steps: usize,
}

impl<L: ForceLaw> Shooting<L> {
    /// Shooting for `system` with `steps` RK4 steps per forcing period.
    pub fn new(system: &SecondOrderSystem<L>, steps: usize) -> Self {
        Shooting {
            dynamics: Dynamics::new(system),
            steps,
        }
    }

    /// The state (ū, ū') one forcing period after `x0`, at frequency Ω.
    pub fn period_map(&self, x0: &[f64], omega: f64) -> Vec<f64> {
        let n = self.dynamics.n;
        let mut integrator = Integrator::new(&self.dynamics, &x0[..n], &x0[n..]);
        integrator.set_steps(self.steps);
        integrator.period(&self.dynamics, omega, None);
        let (mut out, v) = integrator.into_state();
        out.extend_from_slice(&v);
        out
    }

    /// The periodic orbit at Ω from the guess `x0`, overwritten by the last iterate: the one
    /// Newton ([`continuation::newton`]) on Φ_Ω(x₀) − x₀ = 0 at fixed Ω with `options`. With
    /// `step_tol` = ∞ a solve stops at the first iterate that meets `residual_tol`, and `lu`'s
    /// matrix then holds the residual's Jacobian Φ_Ω' − I there, unfactorised (the monodromy
    /// matrix less the identity).
    pub fn converge(
        &self,
        x0: &mut [f64],
        omega: f64,
        options: &NewtonOptions,
        lu: &mut DenseLu,
    ) -> NewtonReport {
        let mut r = vec![0.0; x0.len()];
        newton(
            &mut AtFrequency {
                shooting: self,
                omega,
            },
            x0,
            &mut r,
            lu,
            options,
        )
    }
}

/// The period-map residual at one Ω as a Newton system.
struct AtFrequency<'s, L> {
    shooting: &'s Shooting<L>,
    omega: f64,
}

impl<L: ForceLaw> NewtonSystem for AtFrequency<'_, L> {
    fn eval(&mut self, y: &[f64], r: &mut [f64], jac: MatMut<'_, f64>) {
        let p = [self.omega];
        self.shooting.residual(y, &p, r);
        self.shooting.jacobian(y, &p, jac);
    }
}

impl<L: ForceLaw> Problem for Shooting<L> {
    fn dim(&self) -> usize {
        2 * self.dynamics.n
    }

    fn parameter_names(&self) -> &[&str] {
        &["omega"]
    }

    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let image = self.period_map(x, p[0]);
        for ((o, y), x) in out.iter_mut().zip(&image).zip(x) {
            *o = y - x;
        }
    }

    fn jacobian(&self, x: &[f64], p: &[f64], mut jx: MatMut<'_, f64>) {
        let m = self.dim();
        let lambda = p[0];
        let scale = x.iter().fold(1e-3_f64, |s, v| s.max(v.abs()));
        let mut shifted = x.to_vec();
        for q in 0..m {
            let h = 1e-6 * scale;
            shifted[q] = x[q] + h;
            let plus = self.period_map(&shifted, lambda);
            shifted[q] = x[q] - h;
            let minus = self.period_map(&shifted, lambda);
            shifted[q] = x[q];
            for p in 0..m {
                jx[(p, q)] = (plus[p] - minus[p]) / (2.0 * h) - if p == q { 1.0 } else { 0.0 };
            }
        }
    }

    fn parameter_derivative(&self, x: &[f64], p: &[f64], _k: usize, jl: &mut [f64]) {
        let lambda = p[0];
        let h = 1e-6 * lambda.abs().max(1e-3);
        let (plus, minus) = (
            self.period_map(x, lambda + h),
            self.period_map(x, lambda - h),
        );
        for (p, out) in jl.iter_mut().enumerate() {
            *out = (plus[p] - minus[p]) / (2.0 * h);
        }
    }
}
