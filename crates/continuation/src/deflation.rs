//! Deflated Newton at fixed parameters: finds solutions of F(x, λ) = 0 other than the known ones.
//!
//! Farrell, Birkisson & Funke, "Deflation techniques for finding distinct solutions of nonlinear
//! partial differential equations", SIAM J. Sci. Comput. 37 (2015) A2026: Newton on
//! G(x) = M(x) F(x) with M(x) = Π_i (‖x − r_i‖_s^(−p) + σ), which is nonzero at every known root
//! r_i, so they stop attracting the iteration. With d = −F_x⁻¹F the undeflated step, the
//! deflated step is d / (1 − d·∇ln M) (Sherman–Morrison), one LU per iteration as for plain
//! Newton. The norm is scaled per component, ‖y‖_s² = Σ (y_i / s_i)².

use crate::linalg::{norm_inf, DenseLu};
use crate::{ContinuationError, Problem};
use serde::{Deserialize, Serialize};

/// Tolerances and the deflation operator's constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeflationSettings {
    /// Power p of the deflation operator. Default 2.
    pub power: f64,
    /// Shift σ of the deflation operator (its value far from every known root). Default 1.
    pub shift: f64,
    /// Most Newton iterations from a seed. Default 40.
    pub max_iter: usize,
    /// Converged when ‖F‖∞ ≤ this and the undeflated update ‖d‖∞ ≤ `step_tol`. Default 1e-10.
    pub residual_tol: f64,
    /// See `residual_tol`. Default 1e-9.
    pub step_tol: f64,
    /// A deflated solve gives up ([`DeflatedOutcome::Stalled`]) when after this many iterations
    /// the residual is still above `stall_ratio` times that of the seed. Default 8.
    pub stall_iter: usize,
    /// See `stall_iter`. Default 0.1.
    pub stall_ratio: f64,
    /// Diverged when ‖F‖∞ exceeds this factor times max(‖F(seed)‖∞, 1). Default 1e6.
    pub divergence_factor: f64,
    /// A converged point within this scaled distance of a known root is that root. Default 1e-6.
    pub same_root_tol: f64,
}

impl Default for DeflationSettings {
    fn default() -> Self {
        Self {
            power: 2.0,
            shift: 1.0,
            max_iter: 40,
            residual_tol: 1e-10,
            step_tol: 1e-9,
            stall_iter: 8,
            stall_ratio: 0.1,
            divergence_factor: 1e6,
            same_root_tol: 1e-6,
        }
    }
}

/// Why a deflated Newton solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DeflatedOutcome {
    /// A new root, after this many iterations.
    Converged(usize),
    /// Converged onto a known root despite the deflation.
    KnownRoot,
    /// The iteration budget ran out.
    MaxIterations,
    /// No progress after `stall_iter` iterations.
    Stalled,
    /// Singular F_x.
    Singular,
    /// Non-finite values, or the residual grew past the divergence factor.
    Diverged,
}

/// Deflated Newton for one problem at fixed parameters; owns its buffers and the list of known
/// roots.
pub struct Deflated<'a, P: Problem + ?Sized> {
    problem: &'a P,
    parameters: Vec<f64>,
    scale: Vec<f64>,
    roots: Vec<Vec<f64>>,
    settings: DeflationSettings,
    lu: DenseLu,
    f: Vec<f64>,
    jl: Vec<f64>,
    d: Vec<f64>,
}

impl<'a, P: Problem + ?Sized> Deflated<'a, P> {
    /// Deflated Newton for `problem` at the parameters `parameters`, distances scaled by `scale`
    /// (positive, one per unknown).
    ///
    /// # Errors
    /// [`ContinuationError::Dimension`] when `scale` does not have one entry per unknown,
    /// [`ContinuationError::Parameters`] when `parameters` does not fit the problem.
    pub fn new(
        problem: &'a P,
        parameters: Vec<f64>,
        scale: Vec<f64>,
        settings: DeflationSettings,
    ) -> Result<Self, ContinuationError> {
        let n = problem.dim();
        if scale.len() != n {
            return Err(ContinuationError::Dimension {
                expected: n,
                got: scale.len(),
            });
        }
        let expected = problem.parameter_names().len();
        if parameters.len() != expected {
            return Err(ContinuationError::Parameters {
                expected,
                got: parameters.len(),
                lens: 0,
            });
        }
        Ok(Self {
            problem,
            parameters,
            scale,
            roots: Vec::new(),
            settings,
            lu: DenseLu::new(n),
            f: vec![0.0; n],
            jl: vec![0.0; n],
            d: vec![0.0; n],
        })
    }

    /// Known roots so far.
    pub fn roots(&self) -> &[Vec<f64>] {
        &self.roots
    }

    /// Scaled distance ‖a − b‖_s.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.scale)
            .map(|((p, q), s)| ((p - q) / s).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// Whether `x` lies within `same_root_tol` of a known root.
    pub fn is_known(&self, x: &[f64]) -> bool {
        self.roots
            .iter()
            .any(|r| self.distance(x, r) <= self.settings.same_root_tol)
    }

    /// Adds `x` to the deflated roots unless it is one already; returns whether it was added.
    pub fn deflate(&mut self, x: &[f64]) -> bool {
        let new = !self.is_known(x);
        if new {
            self.roots.push(x.to_vec());
        }
        new
    }

    /// Plain Newton (no deflation) from `x` in place: polishes an approximate root.
    pub fn polish(&mut self, x: &mut [f64]) -> DeflatedOutcome {
        self.iterate(x, false)
    }

    /// Deflated Newton from the seed `x`, in place. A new root is added to the known roots.
    pub fn solve(&mut self, x: &mut [f64]) -> DeflatedOutcome {
        let outcome = self.iterate(x, true);
        if let DeflatedOutcome::Converged(_) = outcome {
            self.roots.push(x.to_vec());
        }
        outcome
    }

    fn iterate(&mut self, x: &mut [f64], deflated: bool) -> DeflatedOutcome {
        let s = self.settings.clone();
        let (mut limit, mut first) = (f64::INFINITY, f64::INFINITY);
        for it in 0..s.max_iter {
            self.problem.residual_and_jacobian(
                x,
                &self.parameters,
                0,
                &mut self.f,
                self.lu.matrix_mut(),
                &mut self.jl,
            );
            let r = norm_inf(&self.f);
            if !r.is_finite() || r > limit {
                return DeflatedOutcome::Diverged;
            }
            if it == 0 {
                limit = s.divergence_factor * r.max(1.0);
                first = r;
            }
            if deflated && it == s.stall_iter && r > s.stall_ratio * first {
                return DeflatedOutcome::Stalled;
            }
            if self.lu.factor().is_err() {
                return DeflatedOutcome::Singular;
            }
            self.d.iter_mut().zip(&self.f).for_each(|(d, f)| *d = -f);
            self.lu.solve_in_place(&mut self.d);
            if r <= s.residual_tol && norm_inf(&self.d) <= s.step_tol {
                x.iter_mut().zip(&self.d).for_each(|(a, d)| *a += d);
                return if deflated && self.is_known(x) {
                    DeflatedOutcome::KnownRoot
                } else {
                    DeflatedOutcome::Converged(it + 1)
                };
            }
            let factor = if deflated { self.step_factor(x) } else { 1.0 };
            if !factor.is_finite() {
                return DeflatedOutcome::Diverged;
            }
            x.iter_mut()
                .zip(&self.d)
                .for_each(|(a, d)| *a += factor * d);
        }
        DeflatedOutcome::MaxIterations
    }

    /// 1 / (1 − d·∇ln M(x)) with ∇ln M = Σ_i −p ρ_i^(−p−2) S⁻²(x − r_i) / (ρ_i^(−p) + σ).
    fn step_factor(&self, x: &[f64]) -> f64 {
        let (p, sigma) = (self.settings.power, self.settings.shift);
        let mut dot = 0.0;
        for r in &self.roots {
            let rho = self.distance(x, r);
            let rp = rho.powf(-p);
            let weight = -p * rp / (rho * rho * (rp + sigma));
            let directional: f64 = x
                .iter()
                .zip(r)
                .zip(&self.d)
                .zip(&self.scale)
                .map(|(((a, b), d), s)| (a - b) * d / (s * s))
                .sum();
            dot += weight * directional;
        }
        1.0 / (1.0 - dot)
    }
}
