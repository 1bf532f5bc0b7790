//! Fold (limit point) location.
//!
//! Detected by a sign change of the tangent's λ component between accepted points; bracketed on
//! the arclength by the shared locator ([`crate::events`]) with f = dλ/ds, then polished by Newton
//! on the Moore–Spence system in y = (x, λ, v):
//!
//!   F(x, λ) = 0,   J_x(x, λ) v = 0,   ℓᵀv − 1 = 0,
//!
//! with Jacobian [J_x J_λ 0; D_v J_x  D_v J_λ  J_x; 0 0 ℓᵀ], ℓ = v₀ the normalised null vector
//! estimate. The second derivatives D_v J_x = ∂(J_x v)/∂x (symmetry of second derivatives) and
//! D_v J_λ are central differences along v: (J(x + hv) − J(x − hv))/2h with
//! h = `fd_step`·(1 + ‖x‖∞). They only shape the Newton convergence: the converged point solves
//! F = 0, J_x v = 0 exactly. Newton stops when its update is below `fold_tol`, which bounds |Δλ|.

use crate::branch::{SpecialKind, SpecialPoint};
use crate::events::{locate_on_arc, Arc};
use crate::linalg::{norm_inf, DenseLu};
use crate::newton::{newton, Corrector, IterStatus, NewtonOptions, NewtonReport, NewtonSystem};
use crate::{Problem, Settings};
use faer::{Mat, MatMut};

/// The Moore–Spence system and its buffers; λ = p[lens].
struct MooreSpence<'a, P: ?Sized> {
    problem: &'a P,
    p: Vec<f64>,
    lens: usize,
    l: Vec<f64>,
    fd_step: f64,
    jx: Mat<f64>,
    jl: Vec<f64>,
    jx_plus: Mat<f64>,
    jl_plus: Vec<f64>,
    x_shift: Vec<f64>,
}

impl<P: Problem + ?Sized> NewtonSystem for MooreSpence<'_, P> {
    fn eval(&mut self, y: &[f64], r: &mut [f64], mut jac: MatMut<'_, f64>) {
        let n = self.l.len();
        let (x, lambda, v) = (&y[..n], y[n], &y[n + 1..]);
        let k = self.lens;
        self.p[k] = lambda;
        self.problem.residual(x, &self.p, &mut r[..n]);
        self.problem.jacobian(x, &self.p, self.jx.as_mut());
        self.problem
            .parameter_derivative(x, &self.p, k, &mut self.jl);
        for i in 0..n {
            r[n + i] = (0..n).map(|j| self.jx[(i, j)] * v[j]).sum();
        }
        r[2 * n] = self.l.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() - 1.0;

        jac.fill(0.0);
        jac.as_mut().submatrix_mut(0, 0, n, n).copy_from(&self.jx);
        jac.as_mut()
            .submatrix_mut(n, n + 1, n, n)
            .copy_from(&self.jx);
        for i in 0..n {
            jac[(i, n)] = self.jl[i];
            jac[(2 * n, n + 1 + i)] = self.l[i];
        }
        let h = self.fd_step * (1.0 + norm_inf(x)) / norm_inf(v).max(f64::MIN_POSITIVE);
        for (sign, scale) in [(1.0, 0.5 / h), (-1.0, -0.5 / h)] {
            for i in 0..n {
                self.x_shift[i] = x[i] + sign * h * v[i];
            }
            self.problem
                .jacobian(&self.x_shift, &self.p, self.jx_plus.as_mut());
            self.problem
                .parameter_derivative(&self.x_shift, &self.p, k, &mut self.jl_plus);
            for j in 0..n {
                for i in 0..n {
                    jac[(n + i, j)] += scale * self.jx_plus[(i, j)];
                }
            }
            for i in 0..n {
                jac[(n + i, n)] += scale * self.jl_plus[i];
            }
        }
    }
}

/// Locates the fold on `arc` (whose end tangents have dλ/ds of opposite signs); returns its
/// arclength along the arc, the special point, and whether Moore–Spence converged on it. On a
/// `corner` step (`step.rs`) it counts only within the step's length of the bracketed point
/// (∞-norm over (x, λ)): at a corner of a piecewise-smooth branch J_x is regular on both sides,
/// Moore–Spence diverges or finds the fold of a smooth piece's continuation elsewhere, and the
/// point is the bracketed sign change of dλ/ds, the corner.
pub(crate) fn locate_fold<P: Problem + ?Sized>(
    problem: &P,
    corr: &mut Corrector,
    arc: &Arc,
    s: &Settings,
    corner: bool,
) -> (f64, SpecialPoint, bool) {
    let n = arc.y.len() - 1;
    let bracketed = locate_on_arc(problem, corr, arc, s, s.fold_tol, None, |tr| tr.tangent[n]);
    let at = bracketed.s;
    if bracketed.status != IterStatus::Converged {
        return (
            at,
            bracketed.into_special(SpecialKind::Fold, arc.index),
            false,
        );
    }
    let lens = corr.lens();
    let Some(refined) = refine_fold(
        problem,
        &bracketed.y,
        &bracketed.tangent[..n],
        corr.params_at(arc.y[n]),
        lens,
        s,
    )
    .filter(|r| {
        let far = (r.x.iter().chain([&r.lambda]))
            .zip(&bracketed.y)
            .any(|(a, b)| (a - b).abs() > arc.ds);
        r.report.converged() && !(corner && far)
    }) else {
        return (
            at,
            bracketed.into_special(SpecialKind::Fold, arc.index),
            false,
        );
    };
    let mut point = bracketed.into_special(SpecialKind::Fold, arc.index);
    point.x.copy_from_slice(&refined.x);
    point.lambda = refined.lambda;
    point.accuracy = refined.report.last_step;
    point.iterations += refined.report.iterations;
    (at, point, true)
}

/// A fold polished by [`refine_fold`].
#[derive(Debug, Clone, PartialEq)]
pub struct RefinedFold {
    /// The state at the fold.
    pub x: Vec<f64>,
    /// λ at the fold; its error is bounded by `report.last_step`.
    pub lambda: f64,
    /// Why Newton stopped.
    pub report: NewtonReport,
}

/// Newton on the Moore–Spence system (module documentation) from the guess `y` = (x, λ) with
/// the null-vector estimate `null` of F_x, at the parameters `p` (λ = `p[lens]`, replaced by
/// y's), stopping when the update is below `fold_tol` (at most `locator_max_iter` updates).
/// Started from a fold located at other parameters, it is one corrector step of the fold's
/// continuation in them. `None` when `null` is zero or `y` does not fit it; else the last
/// iterate, with why Newton stopped.
pub fn refine_fold<P: Problem + ?Sized>(
    problem: &P,
    y: &[f64],
    null: &[f64],
    p: &[f64],
    lens: usize,
    s: &Settings,
) -> Option<RefinedFold> {
    let n = null.len();
    let norm = null.iter().map(|a| a * a).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) || y.len() != n + 1 {
        return None;
    }
    let l: Vec<f64> = null.iter().map(|a| a / norm).collect();
    let mut z: Vec<f64> = y.iter().chain(&l).copied().collect();
    let mut sys = MooreSpence {
        problem,
        p: p.to_vec(),
        lens,
        l,
        fd_step: s.fd_step,
        jx: Mat::zeros(n, n),
        jl: vec![0.0; n],
        jx_plus: Mat::zeros(n, n),
        jl_plus: vec![0.0; n],
        x_shift: vec![0.0; n],
    };
    let opts = NewtonOptions {
        max_iter: s.locator_max_iter,
        step_tol: s.fold_tol,
        ..NewtonOptions::corrector(s)
    };
    let mut r = vec![0.0; 2 * n + 1];
    let report = newton(
        &mut sys,
        &mut z,
        &mut r,
        &mut DenseLu::new(2 * n + 1),
        &opts,
    );
    Some(RefinedFold {
        x: z[..n].to_vec(),
        lambda: z[n],
        report,
    })
}
