//! The monodromy matrix of a harmonic-balance orbit: an independent check of Hill's method.
//!
//! The periodic orbit ū_p(t̄) = Σ_j U_j e_j(Ωt̄) is rebuilt from its HB coefficients, and the
//! variational equations z' = A(t̄) z, z = (y, y'), A = [0 I; −K(t̄) −2ζ], K = ∂F̄_R/∂ū(ū_p(t̄))
//! ([`SecondOrderSystem::restoring_jacobian`]), are integrated from Φ(0) = I over one period T = 2π/Ω
//! with the fixed-step RK4 ([`Rk4`]), in their second-order form: with
//! Φ = [Y; Y'], Y (n × 2n) obeys Y'' = −K(t̄) Y − 2ζ Y' from Y(0) = [I 0], Y'(0) = [0 I]. The 2n
//! eigenvalues of Φ(T) are the Floquet multipliers; the RK4 error is O((T/N)⁴), so N = 2000 steps
//! per period makes it negligible against the HB truncation.

use crate::balance::Operating;
use crate::integrate::{Node, Rk4};
use crate::law::ForceLaw;
use crate::layout::{Coefficient, HarmonicLayout};
use crate::system::SecondOrderSystem;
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
/// `system` at `operating` (its Ω, ζ override and, for a law with a γ, γ), by `steps` RK4 steps.
pub fn monodromy_matrix<L: ForceLaw>(
    system: &SecondOrderSystem<L>,
    layout: HarmonicLayout,
    x: &[f64],
    operating: &Operating,
    steps: usize,
) -> DMatrix<f64> {
    let n = system.dofs();
    let system = match system.law.gamma() {
        Some(_) => system.with_law(system.law.with_gamma(operating.gamma)),
        None => system.clone(),
    };
    let omega = operating.omega;
    let h = TAU / omega / steps as f64;
    let two_zeta: Vec<f64> = (0..n)
        .map(|d| 2.0 * operating.zeta.unwrap_or(system.zeta[d]))
        .collect();
    // Y and Y' column-major (entry (i, c) at i + n c), K(t̄) cached by node: the end of one step
    // is the start of the next, and both midpoint stages share theirs.
    let columns = 2 * n;
    let mut y = vec![0.0; n * columns];
    let mut dy = vec![0.0; n * columns];
    for i in 0..n {
        y[i + n * i] = 1.0;
        dy[i + n * (n + i)] = 1.0;
    }
    let mut rk4 = Rk4::new(&y, &dy);
    let (mut k, mut k_at) = (DMatrix::zeros(n, n), usize::MAX);
    for step in 0..steps {
        rk4.step(
            h,
            step,
            &mut |node: Node, y: &[f64], dy: &[f64], a: &mut [f64]| {
                if node.half_steps() != k_at {
                    k_at = node.half_steps();
                    k = system.restoring_jacobian(&orbit(layout, n, x, omega, node.time(h)));
                }
                for c in 0..columns {
                    for i in 0..n {
                        let coupled: f64 = (0..n).map(|j| k[(i, j)] * y[j + n * c]).sum();
                        a[i + n * c] = -coupled - two_zeta[i] * dy[i + n * c];
                    }
                }
            },
        );
    }
    DMatrix::from_fn(columns, columns, |r, c| {
        if r < n {
            rk4.u[r + n * c]
        } else {
            rk4.v[r - n + n * c]
        }
    })
}

/// The Floquet multipliers (re, im) of the HB solution `x`: eigenvalues of [`monodromy_matrix`].
pub fn monodromy_multipliers<L: ForceLaw>(
    system: &SecondOrderSystem<L>,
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
