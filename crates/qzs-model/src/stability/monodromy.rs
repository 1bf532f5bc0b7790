//! The monodromy matrix of a harmonic-balance orbit: an independent check of Hill's method.
//!
//! The periodic orbit ū_p(t̄) = Σ_j U_j e_j(Ωt̄) is rebuilt from its HB coefficients, and the
//! variational equations z' = A(t̄) z, z = (y, y'), A = [0 I; −K(t̄) −2ζ], K = ∂F̄_R/∂ū(ū_p(t̄))
//! ([`StrutSystem::restoring_jacobian`]), are integrated from Φ(0) = I over one period T = 2π/Ω
//! with the classical fixed-step RK4 scheme (the linear counterpart of the stepping in
//! `time_domain`'s integrator, which integrates the nonlinear equations and cannot be reused for
//! a matrix ODE). The 2n eigenvalues of Φ(T) are the Floquet multipliers; the RK4 error is
//! O((T/N)⁴), so N = 2000 steps per period makes it negligible against the HB truncation.

use crate::harmonics::{Coefficient, HarmonicLayout};
use crate::hb::Operating;
use crate::strut::StrutLaw;
use crate::system::StrutSystem;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::TAU;

/// The orbit ū_p(t̄) of the HB coefficients `x` (over `layout`) at frequency `omega`.
fn orbit(layout: HarmonicLayout, n: usize, x: &[f64], omega: f64, t: f64) -> DVector<f64> {
    let mut u = DVector::zeros(n);
    for (j, c) in layout.coefficients().iter().enumerate() {
        let w = match *c {
            Coefficient::Constant => 1.0,
            Coefficient::Cos(k) => (k as f64 * omega * t).cos(),
            Coefficient::Sin(k) => (k as f64 * omega * t).sin(),
        };
        for d in 0..n {
            u[d] += w * x[j * n + d];
        }
    }
    u
}

/// Φ(T), the monodromy matrix (2n × 2n, state (y, y')) of the HB solution `x` over `layout` of
/// `system` at `operating` (its Ω, ζ override and, for the cubic law, γ), by `steps` RK4 steps.
pub fn monodromy_matrix(
    system: &StrutSystem,
    layout: HarmonicLayout,
    x: &[f64],
    operating: &Operating,
    steps: usize,
) -> DMatrix<f64> {
    let n = system.dofs();
    let system = match system.law {
        StrutLaw::Cubic { .. } => system.with_law(StrutLaw::Cubic {
            gamma: operating.gamma,
        }),
        _ => system.clone(),
    };
    let omega = operating.omega;
    let h = TAU / omega / steps as f64;
    let two_zeta: Vec<f64> = (0..n)
        .map(|d| 2.0 * operating.zeta.unwrap_or(system.zeta[d]))
        .collect();
    let a_at = |t: f64| -> DMatrix<f64> {
        let k = system.restoring_jacobian(&orbit(layout, n, x, omega, t));
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            a[(n + i, n + i)] = -two_zeta[i];
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)];
            }
        }
        a
    };
    let mut phi = DMatrix::<f64>::identity(2 * n, 2 * n);
    let mut a_start = a_at(0.0);
    for step in 0..steps {
        let t = step as f64 * h;
        let a_mid = a_at(t + 0.5 * h);
        let a_end = a_at(t + h);
        let k1 = &a_start * &phi;
        let k2 = &a_mid * (&phi + 0.5 * h * &k1);
        let k3 = &a_mid * (&phi + 0.5 * h * &k2);
        let k4 = &a_end * (&phi + h * &k3);
        phi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        a_start = a_end;
    }
    phi
}

/// The Floquet multipliers (re, im) of the HB solution `x`: eigenvalues of [`monodromy_matrix`].
pub fn monodromy_multipliers(
    system: &StrutSystem,
    layout: HarmonicLayout,
    x: &[f64],
    operating: &Operating,
    steps: usize,
) -> Vec<(f64, f64)> {
    monodromy_matrix(system, layout, x, operating, steps)
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect()
}
