//! Two-parameter continuation of folds: the curve of limit points in (λ, μ).
//!
//! Minimally augmented system (Govaerts, *Numerical Methods for Bifurcations of Dynamical
//! Equilibria*, SIAM 2000, §4.3): unknowns z = (x, λ), parameter μ,
//!
//!   F(x, λ, μ) = 0,   g(x, λ, μ) = 0,   where  [F_x b; cᵀ 0] [v; g] = [0; 1].
//!
//! g vanishes exactly where F_x is singular. Its derivatives are g_z = −wᵀ (F_x)_z v with
//! [F_xᵀ c; bᵀ 0] [w; h] = [0; 1]; the second derivatives (F_x)_z v are the central difference
//! (J(x + εv) − J(x − εv)) / 2ε of the full Jacobian J = [F_x F_λ F_μ], ε =
//! [`crate::Settings::fd_step`]·(1 + ‖x‖∞) / ‖v‖∞. The bordering vectors are fixed at the start fold:
//! c its null vector (the x part of the branch tangent there) and b = F_λ, which is outside the
//! range of F_x at a simple fold.
//!
//! Extrema of μ along this curve are where isolas are born or merge with the main branch: the
//! engine's own fold locator finds them when the curve is traced.

use crate::branch::{SpecialKind, SpecialPoint};
use crate::linalg::DenseLu;
use crate::two_parameter::TwoParameterProblem;
use crate::{ContinuationError, Problem};
use nalgebra::DMatrix;
use std::sync::Mutex;

/// The fold curve of a [`TwoParameterProblem`] as a one-parameter [`Problem`] in μ with state
/// (x, λ) of dimension n + 1.
pub struct FoldCurve<'a, Q: TwoParameterProblem + ?Sized> {
    problem: &'a Q,
    b: Vec<f64>,
    c: Vec<f64>,
    start: Vec<f64>,
    fd_step: f64,
    work: Mutex<Work>,
}

/// Buffers of one evaluation, sized at construction.
struct Work {
    bordered: DenseLu,
    transposed: DenseLu,
    jx: DMatrix<f64>,
    jl: Vec<f64>,
    jm: Vec<f64>,
    v: Vec<f64>,
    w: Vec<f64>,
    shifted: Vec<f64>,
    row_plus: Vec<f64>,
    row_minus: Vec<f64>,
}

impl<'a, Q: TwoParameterProblem + ?Sized> FoldCurve<'a, Q> {
    /// The fold curve through `fold`, a fold located on a branch of `problem` traced in λ at
    /// μ = `mu`; `fd_step` as [`crate::Settings::fd_step`].
    pub fn new(
        problem: &'a Q,
        fold: &SpecialPoint,
        mu: f64,
        fd_step: f64,
    ) -> Result<Self, ContinuationError> {
        let n = problem.dim();
        if fold.kind != SpecialKind::Fold || fold.x.len() != n || fold.tangent.len() != n + 1 {
            return Err(ContinuationError::BranchSwitch(
                "not a fold of this problem",
            ));
        }
        let mut jx = DMatrix::zeros(n, n);
        let mut b = vec![0.0; n];
        problem.jacobian(&fold.x, fold.lambda, mu, &mut jx, &mut b);
        let unit = |v: &mut Vec<f64>| {
            let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            v.iter_mut().for_each(|a| *a /= norm);
            norm
        };
        let mut c = fold.tangent[..n].to_vec();
        if !(unit(&mut b) > 0.0 && unit(&mut c) > 0.0) {
            return Err(ContinuationError::BranchSwitch(
                "fold without null vector or with F_λ = 0",
            ));
        }
        let work = Work {
            bordered: DenseLu::new(n + 1),
            transposed: DenseLu::new(n + 1),
            jx,
            jl: vec![0.0; n],
            jm: vec![0.0; n],
            v: vec![0.0; n + 1],
            w: vec![0.0; n + 1],
            shifted: vec![0.0; n],
            row_plus: vec![0.0; n + 2],
            row_minus: vec![0.0; n + 2],
        };
        Ok(Self {
            problem,
            b,
            c,
            start: fold.x.iter().copied().chain([fold.lambda]).collect(),
            fd_step,
            work: Mutex::new(work),
        })
    }

    /// The start point (x, λ) of the curve, the fold, for [`crate::Continuation::run`].
    pub fn start(&self) -> &[f64] {
        &self.start
    }
}

impl Work {
    /// Fills both bordered matrices from `jx` and solves for v (into `v`, with g last) and, when
    /// `left`, for w.
    fn solve(&mut self, b: &[f64], c: &[f64], left: bool) -> bool {
        let n = b.len();
        for (lu, transpose) in [(&mut self.bordered, false), (&mut self.transposed, true)] {
            if transpose && !left {
                continue;
            }
            let m = lu.matrix_mut();
            for j in 0..n {
                for i in 0..n {
                    m[(i, j)] = if transpose {
                        self.jx[(j, i)]
                    } else {
                        self.jx[(i, j)]
                    };
                }
                m[(j, n)] = if transpose { c[j] } else { b[j] };
                m[(n, j)] = if transpose { b[j] } else { c[j] };
            }
            m[(n, n)] = 0.0;
            if lu.factor().is_err() {
                return false;
            }
        }
        let unit_last = |v: &mut Vec<f64>| {
            v.iter_mut().for_each(|a| *a = 0.0);
            v[n] = 1.0;
        };
        unit_last(&mut self.v);
        self.bordered.solve_in_place(&mut self.v);
        if left {
            unit_last(&mut self.w);
            self.transposed.solve_in_place(&mut self.w);
        }
        true
    }

    /// wᵀ[F_x F_λ F_μ] at (x ± εv, λ, μ) into `row_plus` (`plus`) or `row_minus`.
    fn left_row<Q: TwoParameterProblem + ?Sized>(
        &mut self,
        problem: &Q,
        (x, lambda, mu): (&[f64], f64, f64),
        eps: f64,
        plus: bool,
    ) {
        let n = x.len();
        let shift = if plus { eps } else { -eps };
        for ((s, a), v) in self.shifted.iter_mut().zip(x).zip(&self.v) {
            *s = a + shift * v;
        }
        problem.jacobian(&self.shifted, lambda, mu, &mut self.jx, &mut self.jl);
        problem.mu_derivative(&self.shifted, lambda, mu, &mut self.jm);
        let row = if plus {
            &mut self.row_plus
        } else {
            &mut self.row_minus
        };
        let w = &self.w[..n];
        for (j, r) in row[..n].iter_mut().enumerate() {
            *r = w
                .iter()
                .zip(self.jx.column(j).iter())
                .map(|(a, b)| a * b)
                .sum();
        }
        row[n] = w.iter().zip(&self.jl).map(|(a, b)| a * b).sum();
        row[n + 1] = w.iter().zip(&self.jm).map(|(a, b)| a * b).sum();
    }
}

impl<Q: TwoParameterProblem + ?Sized> Problem for FoldCurve<'_, Q> {
    fn dim(&self) -> usize {
        self.problem.dim() + 1
    }

    /// [F; g]; g = NaN where the bordered matrix is singular (the corrector then rejects the step).
    fn residual(&self, z: &[f64], mu: f64, out: &mut [f64]) {
        let n = self.problem.dim();
        let (x, lambda) = (&z[..n], z[n]);
        let mut guard = self.work.lock().expect("fold-curve workspace");
        let work = &mut *guard;
        self.problem.residual_and_jacobian(
            x,
            lambda,
            mu,
            &mut out[..n],
            &mut work.jx,
            &mut work.jl,
        );
        out[n] = if work.solve(&self.b, &self.c, false) {
            work.v[n]
        } else {
            f64::NAN
        };
    }

    fn jacobian(&self, z: &[f64], mu: f64, jz: &mut DMatrix<f64>, jm: &mut [f64]) {
        let n = self.problem.dim();
        let (x, lambda) = (&z[..n], z[n]);
        let mut guard = self.work.lock().expect("fold-curve workspace");
        let work = &mut *guard;
        self.problem
            .jacobian(x, lambda, mu, &mut work.jx, &mut work.jl);
        for j in 0..n {
            for i in 0..n {
                jz[(i, j)] = work.jx[(i, j)];
            }
            jz[(j, n)] = work.jl[j];
        }
        self.problem.mu_derivative(x, lambda, mu, &mut jm[..n]);
        if !work.solve(&self.b, &self.c, true) {
            (0..=n).for_each(|j| jz[(n, j)] = f64::NAN);
            jm[n] = f64::NAN;
            return;
        }
        let vmax = work.v[..n].iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let xmax = x.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        let eps = self.fd_step * (1.0 + xmax) / vmax.max(f64::MIN_POSITIVE);
        let point = (x, lambda, mu);
        work.left_row(self.problem, point, eps, true);
        work.left_row(self.problem, point, eps, false);
        for j in 0..=n {
            jz[(n, j)] = -(work.row_plus[j] - work.row_minus[j]) / (2.0 * eps);
        }
        jm[n] = -(work.row_plus[n + 1] - work.row_minus[n + 1]) / (2.0 * eps);
    }
}
