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
    /// The iteration budget ran out.
    MaxIterations,
    /// A zero pivot in the LU factorisation.
    Singular,
    /// Non-finite values, or the residual grew past the divergence factor.
    Diverged,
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
    /// True when the solve converged.
    pub fn converged(&self) -> bool {
        self.status == IterStatus::Converged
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
        y.iter_mut().zip(r.iter()).for_each(|(yi, di)| *yi -= di);
        last_step = norm_inf(r);
        if res <= opts.residual_tol && last_step <= opts.step_tol {
            return report(IterStatus::Converged, k + 1, last_step);
        }
    }
    unreachable!("the loop returns at k == max_iter")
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
