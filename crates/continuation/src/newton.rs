//! Newton's method with its stop reasons, and the bordered corrector
//!   F(x, λ) = 0,  cᵀ(x, λ) = σ
//! that serves the natural-parameter start (c = e_λ), the pseudo-arclength step (c = W t_old,
//! σ = cᵀy_old + ds) and every locator trial on the arclength.

use crate::linalg::{dot_w, norm_inf, DenseLu, Determinant, Singular};
use crate::{Problem, Settings};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Why an iterative method (Newton corrector, Moore–Spence Newton, secant locator) stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IterStatus {
    /// Residual and update (or bracket) below tolerance.
    Converged,
    /// Residual below tolerance and at the round-off level of its terms, but the update stopped
    /// shrinking before it reached its tolerance: the iterate is at the round-off floor of an
    /// ill-conditioned Jacobian (the update is noise, of the size of round-off / σ_min).
    /// Accepted, like `Converged`; the report's `last_step` is the rejected update.
    RoundOff,
    /// The iteration budget ran out.
    MaxIterations,
    /// A zero pivot in the LU factorisation.
    Singular,
    /// Non-finite values, or the residual grew past the divergence factor.
    Diverged,
}

impl std::fmt::Display for IterStatus {
    /// Why the iteration stopped, in words ("converged", "diverged", …).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            IterStatus::Converged => "converged",
            IterStatus::RoundOff => "converged to round-off",
            IterStatus::MaxIterations => "iteration limit reached",
            IterStatus::Singular => "singular Jacobian",
            IterStatus::Diverged => "diverged",
        })
    }
}

/// Outcome of one Newton solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonReport {
    /// Why it stopped.
    pub status: IterStatus,
    /// Newton updates performed.
    pub iterations: usize,
    /// ∞-norm of the residual at the returned iterate.
    pub residual_norm: f64,
    /// ∞-norm of the last update (∞ if none was made).
    pub last_step: f64,
}

impl NewtonReport {
    /// True when the solve converged (to both tolerances, or to the residual tolerance at the
    /// round-off floor of the update).
    pub fn converged(&self) -> bool {
        matches!(self.status, IterStatus::Converged | IterStatus::RoundOff)
    }
}

/// Stopping rule of a Newton solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NewtonOptions {
    pub max_iter: usize,
    pub residual_tol: f64,
    pub step_tol: f64,
    pub divergence_factor: f64,
}

impl NewtonOptions {
    pub fn corrector(s: &Settings) -> Self {
        Self {
            max_iter: s.newton_max_iter,
            residual_tol: s.residual_tol,
            step_tol: s.step_tol,
            divergence_factor: s.divergence_factor,
        }
    }

    /// The corrector's rule with the start's iteration budget.
    pub fn start(s: &Settings) -> Self {
        Self {
            max_iter: s.start_max_iter,
            ..Self::corrector(s)
        }
    }
}

/// A square system G(y) = 0 with its Jacobian.
pub(crate) trait NewtonSystem {
    /// Writes G(y) into `r` and DG(y) into `jac` (overwriting both completely).
    fn eval(&mut self, y: &[f64], r: &mut [f64], jac: &mut DMatrix<f64>);
}

/// Newton's method y ← y − DG(y)⁻¹G(y). Converged when ‖G(y)‖∞ ≤ residual_tol and the update
/// δ = DG(y)⁻¹G(y) computed there has ‖δ‖∞ ≤ step_tol: y − δ is returned with `lu` holding the
/// factors of DG(y) (so a following solve with the same matrix needs no factorisation; they
/// differ from DG(y − δ) by O(δ)). Also converged, as before, when ‖G‖∞ ≤ residual_tol after an
/// update with ‖δ‖∞ ≤ step_tol (`lu`'s matrix then holds DG at the returned y, unfactorised), or
/// when ‖G‖∞ ≤ residual_tol and DG is exactly singular (`lu` then holds a partial elimination).
/// Stops with [`IterStatus::RoundOff`] when ‖G(y)‖∞ ≤ residual_tol, ‖G(y)‖∞ is at the round-off
/// level of its own terms ([`round_off_floor`]), and the update computed at y is no smaller than
/// the previous one (Newton's updates shrink, round-off noise does not): that update is not
/// applied, so y (with ‖G(y)‖∞ known) is returned with `lu` holding the factors of DG(y).
/// `residual_norm` is ‖G‖∞ at the last evaluated iterate, `iterations` the updates applied.
pub(crate) fn newton<S: NewtonSystem>(
    sys: &mut S,
    y: &mut [f64],
    r: &mut [f64],
    lu: &mut DenseLu,
    opts: &NewtonOptions,
) -> NewtonReport {
    let mut last_step = f64::INFINITY;
    let mut first = None;
    for k in 0..=opts.max_iter {
        sys.eval(y, r, lu.matrix_mut());
        let res = norm_inf(r);
        let report = |status, iterations, last_step| NewtonReport {
            status,
            iterations,
            residual_norm: res,
            last_step,
        };
        let r0: f64 = *first.get_or_insert(res);
        if !res.is_finite() || res > opts.divergence_factor * r0.max(opts.residual_tol) {
            return report(IterStatus::Diverged, k, last_step);
        }
        if res <= opts.residual_tol && last_step <= opts.step_tol {
            return report(IterStatus::Converged, k, last_step);
        }
        if k == opts.max_iter {
            return report(IterStatus::MaxIterations, k, last_step);
        }
        let at_round_off = res <= opts.residual_tol && res <= round_off_floor(lu.matrix_mut(), y);
        if lu.factor().is_err() {
            // A singular Jacobian at a point that already meets the residual tolerance (e.g. exactly
            // at a branch point) cannot be improved on: accept it.
            let converged = res <= opts.residual_tol;
            let status = if converged {
                IterStatus::Converged
            } else {
                IterStatus::Singular
            };
            return report(status, k, last_step);
        }
        lu.solve_in_place(r);
        let step = norm_inf(r);
        if at_round_off && step > opts.step_tol && step >= last_step {
            return report(IterStatus::RoundOff, k, step);
        }
        y.iter_mut().zip(r.iter()).for_each(|(yi, di)| *yi -= di);
        last_step = step;
        if res <= opts.residual_tol && last_step <= opts.step_tol {
            return report(IterStatus::Converged, k + 1, last_step);
        }
    }
    unreachable!("the loop returns at k == max_iter")
}

/// The size of round-off in G(y): 64 m ε ‖DG(y)‖∞ ‖y‖∞ (m unknowns; the terms of G are of the
/// order of DG·y). A residual above it is not noise, so a stalled update there means no root
/// nearby (e.g. past a cusp), not an ill-conditioned one.
fn round_off_floor(jac: &DMatrix<f64>, y: &[f64]) -> f64 {
    let m = y.len() as f64;
    let row_sum = (0..jac.nrows())
        .map(|i| jac.row(i).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    64.0 * m * f64::EPSILON * row_sum * norm_inf(y)
}

/// F(x, λ) = 0 bordered by the hyperplane cᵀy = σ, y = (x, λ):
/// Jacobian [J_x J_λ; cᵀ].
struct Bordered<'a, P: ?Sized> {
    problem: &'a P,
    jx: &'a mut DMatrix<f64>,
    jl: &'a mut [f64],
    row: &'a [f64],
    sigma: f64,
}

impl<P: Problem + ?Sized> NewtonSystem for Bordered<'_, P> {
    fn eval(&mut self, y: &[f64], r: &mut [f64], jac: &mut DMatrix<f64>) {
        let n = self.jl.len();
        let (x, lambda) = (&y[..n], y[n]);
        self.problem
            .residual_and_jacobian(x, lambda, &mut r[..n], self.jx, self.jl);
        r[n] = self.row.iter().zip(y).map(|(c, v)| c * v).sum::<f64>() - self.sigma;
        jac.view_mut((0, 0), (n, n)).copy_from(self.jx);
        for i in 0..n {
            jac[(i, n)] = self.jl[i];
        }
        for (j, &c) in self.row.iter().enumerate() {
            jac[(n, j)] = c;
        }
    }
}

/// Preallocated workspace of the bordered corrector and tangent solve (size n + 1).
pub(crate) struct Corrector {
    n: usize,
    w: f64,
    jx: DMatrix<f64>,
    jl: Vec<f64>,
    r: Vec<f64>,
    /// Border row c of the hyperplane cᵀy = σ.
    pub row: Vec<f64>,
    /// Right-hand side σ of the hyperplane.
    pub sigma: f64,
    lu: DenseLu,
}

impl Corrector {
    pub fn new(n: usize, state_weight: f64) -> Self {
        Self {
            n,
            w: state_weight,
            jx: DMatrix::zeros(n, n),
            jl: vec![0.0; n],
            r: vec![0.0; n + 1],
            row: vec![0.0; n + 1],
            sigma: 0.0,
            lu: DenseLu::new(n + 1),
        }
    }

    /// Sets the hyperplane to W t · (y − y₀) = s, the pseudo-arclength constraint at distance s
    /// along the unit tangent t from y₀ (W = diag(w, …, w, 1)).
    pub fn set_arclength(&mut self, y0: &[f64], t: &[f64], s: f64) {
        let n = self.n;
        for (c, &ti) in self.row.iter_mut().zip(&t[..n]) {
            *c = self.w * ti;
        }
        self.row[n] = t[n];
        self.sigma = self.row.iter().zip(y0).map(|(c, v)| c * v).sum::<f64>() + s;
    }

    /// Sets the hyperplane to λ = λ₀ (natural parameter).
    pub fn set_lambda(&mut self, lambda: f64) {
        self.row.fill(0.0);
        self.row[self.n] = 1.0;
        self.sigma = lambda;
    }

    /// Newton on the bordered system from the guess in `y`.
    pub fn correct<P: Problem + ?Sized>(
        &mut self,
        problem: &P,
        y: &mut [f64],
        opts: &NewtonOptions,
    ) -> NewtonReport {
        let mut sys = Bordered {
            problem,
            jx: &mut self.jx,
            jl: &mut self.jl,
            row: &self.row,
            sigma: self.sigma,
        };
        newton(&mut sys, y, &mut self.r, &mut self.lu, opts)
    }

    /// After a converged [`Corrector::correct`]: factorises [J_x J_λ; cᵀ] at the converged point
    /// (the matrix Newton left behind; already factorised when Newton's last update was computed
    /// from it), solves [J_x J_λ; cᵀ] t = e_{n+1}, normalises t in the W-norm (cᵀt > 0 keeps the
    /// orientation of c) and returns the determinant.
    pub fn tangent(&mut self, t: &mut [f64]) -> Result<Determinant, Singular> {
        if !self.lu.is_factored() {
            self.lu.factor()?;
        }
        let det = self.lu.determinant();
        t.fill(0.0);
        t[self.n] = 1.0;
        self.lu.solve_in_place(t);
        let norm = dot_w(t, t, self.w).sqrt();
        if !norm.is_finite() {
            return Err(Singular);
        }
        t.iter_mut().for_each(|v| *v /= norm);
        Ok(det)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// G(y) = A (y − 1) + ρ(y) e₁ with A = [1 1; 1 1 + 1e-8] (σ_min ≈ 5e-9) and ρ a deterministic
    /// stand-in for round-off that the Jacobian A does not see. With ρ ≈ 1e-16 (the round-off of
    /// terms of order 1) the residual meets any tolerance but the update stays ρ/σ_min ≈ 2e-8,
    /// above `step_tol`; with ρ ≈ 1e-12 the residual is small but not round-off.
    struct IllConditioned {
        noise: f64,
    }

    impl NewtonSystem for IllConditioned {
        fn eval(&mut self, y: &[f64], r: &mut [f64], jac: &mut DMatrix<f64>) {
            let (u, v) = (y[0] - 1.0, y[1] - 1.0);
            r[0] = u + v + self.noise * (1e12 * y[0]).sin();
            r[1] = u + (1.0 + 1e-8) * v;
            jac.copy_from_slice(&[1.0, 1.0, 1.0, 1.0 + 1e-8]);
        }
    }

    fn solve(noise: f64) -> (NewtonReport, [f64; 2]) {
        let opts = NewtonOptions {
            max_iter: 30,
            residual_tol: 1e-10,
            step_tol: 1e-10,
            divergence_factor: 1e4,
        };
        let (mut y, mut r, mut lu) = ([3.0, -2.0], [0.0; 2], DenseLu::new(2));
        let report = newton(
            &mut IllConditioned { noise },
            &mut y,
            &mut r,
            &mut lu,
            &opts,
        );
        (report, y)
    }

    #[test]
    fn a_stalled_update_at_round_off_is_accepted_and_one_above_it_is_not() {
        let (report, y) = solve(1e-16);
        assert_eq!(report.status, IterStatus::RoundOff, "{report:?}");
        assert!(report.converged());
        assert!(report.iterations <= 8, "{report:?}");
        assert!(report.last_step > 1e-10, "{report:?}");
        // The returned iterate is the evaluated one: its residual is the one reported.
        let mut r = [0.0; 2];
        IllConditioned { noise: 1e-16 }.eval(&y, &mut r, &mut DMatrix::zeros(2, 2));
        assert_eq!(r[0].abs().max(r[1].abs()), report.residual_norm);
        assert!(y.iter().all(|v| (v - 1.0).abs() < 1e-6), "{y:?}");
        // A residual below tolerance but far above round-off keeps iterating: no acceptance.
        assert_eq!(solve(1e-12).0.status, IterStatus::MaxIterations);
        // Without the noise the same system converges to both tolerances.
        assert_eq!(solve(0.0).0.status, IterStatus::Converged);
    }
}
