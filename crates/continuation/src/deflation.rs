//! Deflated Newton at fixed parameters: finds solutions of F(x, λ) = 0 other than the known ones.
//!
//! Farrell, Birkisson & Funke, "Deflation techniques for finding distinct solutions of nonlinear
//! partial differential equations", SIAM J. Sci. Comput. 37 (2015) A2026: Newton on
//! G(x) = M(x) F(x) with M(x) = Π_i (‖x − r_i‖_s^(−p) + σ), which is nonzero at every known root
//! r_i, so they stop attracting the iteration. With d = −F_x⁻¹F the undeflated step, the
//! deflated step is d / (1 − d·∇ln M) (Sherman–Morrison), one LU per iteration as for plain
//! Newton. The norm is scaled per component, ‖y‖_s² = Σ (y_i / s_i)².

use crate::linalg::DenseLu;
use crate::newton::{newton, NewtonOptions, NewtonReport, NewtonSystem, ResidualNorm, Stall};
use crate::{ContinuationError, Problem};
use faer::MatMut;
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
    /// A deflated solve gives up ([`crate::IterStatus::Stalled`]) when after this many iterations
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

/// How a deflated solve ([`Deflated::solve`]) ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DeflatedReport {
    /// Why the Newton iteration stopped.
    pub newton: NewtonReport,
    /// It converged onto a known root despite the deflation (which is then not added again).
    pub known_root: bool,
}

impl DeflatedReport {
    /// True when the solve found a root not known before.
    pub fn new_root(&self) -> bool {
        self.newton.converged() && !self.known_root
    }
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
        })
    }

    /// Known roots so far.
    pub fn roots(&self) -> &[Vec<f64>] {
        &self.roots
    }

    /// Scaled distance ‖a − b‖_s.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        distance(&self.scale, a, b)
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

    /// Plain Newton (no deflation, no stall rule) from `x` in place: polishes an approximate
    /// root.
    pub fn polish(&mut self, x: &mut [f64]) -> NewtonReport {
        self.iterate(x, false)
    }

    /// Deflated Newton from the seed `x`, in place, stalled by the rule of `stall_iter` and
    /// `stall_ratio`. A new root is added to the known roots.
    pub fn solve(&mut self, x: &mut [f64]) -> DeflatedReport {
        let newton = self.iterate(x, true);
        let known_root = newton.converged() && self.is_known(x);
        if newton.converged() && !known_root {
            self.roots.push(x.to_vec());
        }
        DeflatedReport { newton, known_root }
    }

    /// Newton ([`newton`]) on F from `x`, deflated by the known roots when `deflated`.
    fn iterate(&mut self, x: &mut [f64], deflated: bool) -> NewtonReport {
        let s = &self.settings;
        let opts = NewtonOptions {
            max_iter: s.max_iter,
            residual_tol: s.residual_tol,
            step_tol: s.step_tol,
            divergence_factor: s.divergence_factor,
            divergence_floor: 1.0,
            stall: deflated.then_some(Stall::Slow {
                after: s.stall_iter,
                ratio: s.stall_ratio,
            }),
            accept: None,
            evaluate_last: false,
            norm: ResidualNorm::Max,
        };
        let mut system = System {
            problem: self.problem,
            parameters: &self.parameters,
            jl: &mut self.jl,
            scale: &self.scale,
            roots: if deflated { &self.roots } else { &[] },
            power: s.power,
            shift: s.shift,
        };
        newton(&mut system, x, &mut self.f, &mut self.lu, &opts)
    }
}

/// ‖a − b‖_s.
fn distance(scale: &[f64], a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(scale)
        .map(|((p, q), s)| ((p - q) / s).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// G(x) = M(x) F(x, λ) at fixed parameters, M(x) = Π_i (‖x − r_i‖_s^(−p) + σ) over `roots`
/// (none: G = F), as a [`NewtonSystem`] that evaluates F and F_x and scales the update.
struct System<'s, P: ?Sized> {
    problem: &'s P,
    parameters: &'s [f64],
    jl: &'s mut [f64],
    scale: &'s [f64],
    roots: &'s [Vec<f64>],
    power: f64,
    shift: f64,
}

impl<P: Problem + ?Sized> NewtonSystem for System<'_, P> {
    fn eval(&mut self, x: &[f64], r: &mut [f64], jac: MatMut<'_, f64>) {
        self.problem
            .residual_and_jacobian(x, self.parameters, 0, r, jac, self.jl);
    }

    /// 1 / (1 + δ·∇ln M(x)) with ∇ln M = Σ_i −p ρ_i^(−p−2) S⁻²(x − r_i) / (ρ_i^(−p) + σ),
    /// ρ_i = ‖x − r_i‖_s.
    fn update_factor(&mut self, x: &[f64], delta: &[f64]) -> f64 {
        let (p, sigma) = (self.power, self.shift);
        let mut dot = 0.0;
        for r in self.roots {
            let rho = distance(self.scale, x, r);
            let rp = rho.powf(-p);
            let weight = -p * rp / (rho * rho * (rp + sigma));
            let directional: f64 = x
                .iter()
                .zip(r)
                .zip(delta)
                .zip(self.scale)
                .map(|(((a, b), d), s)| (a - b) * d / (s * s))
                .sum();
            dot += weight * directional;
        }
        1.0 / (1.0 + dot)
    }
}
