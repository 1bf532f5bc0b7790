//! The one time integrator: fixed-step classical RK4 for second-order systems
//! ü = a(t, u, u̇) of any size ([`Rk4`], no allocation per step), and its use for
//! ū'' + 2ζū' + K̄ū + C̄ū' + F̄_R(ū) = f̄_ex(t̄) (docs/model.md §5) with a whole number of steps per forcing
//! period ([`Integrator`]). The time-domain sweeps, shooting, the time checks of HB orbits and the
//! monodromy matrix all step with [`Rk4`].

use crate::forcing::Forcing;
use crate::law::ForceLaw;
use crate::polynomial_stiffness::PolynomialStiffness;
use crate::system::SecondOrderSystem;
use std::f64::consts::PI;

/// The equations of motion in the flat form the integrator needs: J row-major, D Jᵀ row-major by
/// element, 2ζ per DOF, K̄ and C̄ row-major, the forcing at η, and the bounds λ_max(D JᵀJ),
/// λ_max(K̄) used to choose the step.
#[derive(Debug, Clone)]
pub struct Dynamics<L> {
    /// Number of DOFs n.
    pub n: usize,
    /// J, m × n, row-major: element i's row at i·n.
    rows: Vec<f64>,
    /// Entry (i, d) = (D J_iᵀ)_d: the share of element i's force on DOF d, m × n row-major.
    projections: Vec<f64>,
    /// 2ζ_d.
    two_zeta: Vec<f64>,
    /// K̄ and C̄, n × n row-major, when the system has a linear part.
    linear: Option<(Vec<f64>, Vec<f64>)>,
    forcing: Forcing,
    /// Forcing scale η.
    eta: f64,
    law: L,
    /// Largest eigenvalue of D JᵀJ (the elements at unit slope).
    lambda_max: f64,
    /// Largest eigenvalue of K̄ (0 without a linear part).
    lambda_linear: f64,
    /// max ζ_d, plus ½‖C̄‖_∞.
    zeta_max: f64,
    /// Whether the law depends on the elongation rate ([`ForceLaw::depends_on_rate`]).
    rate: bool,
    /// The polynomial DOF force D f_P(ū), when the system has one.
    polynomial: Option<PolynomialStiffness>,
}

impl<L: ForceLaw> Dynamics<L> {
    /// Flattens a system (validated by the caller: consistent lengths, finite entries).
    pub fn new(system: &SecondOrderSystem<L>) -> Self {
        let (lambda_max, lambda_linear) = system.largest_stiffness_eigenvalues();
        let row_major = |m: &nalgebra::DMatrix<f64>| m.transpose().as_slice().to_vec();
        let coupled = system.linear.as_ref().map_or(0.0, |l| {
            l.damping
                .row_iter()
                .map(|r| r.iter().map(|c| c.abs()).sum::<f64>())
                .fold(0.0, f64::max)
        });
        Dynamics {
            n: system.dofs(),
            rows: system.elongation_rows(),
            projections: system.projections(),
            two_zeta: system.zeta.iter().map(|z| 2.0 * z).collect(),
            linear: system
                .linear
                .as_ref()
                .map(|l| (row_major(&l.stiffness), row_major(&l.damping))),
            forcing: system.forcing.clone(),
            eta: system.eta,
            law: system.law.clone(),
            lambda_max,
            lambda_linear,
            zeta_max: system.zeta.iter().copied().fold(0.0, f64::max) + 0.5 * coupled,
            rate: system.law.depends_on_rate(),
            polynomial: system.polynomial.as_deref().cloned(),
        }
    }

    /// Number of elements m.
    pub fn elements(&self) -> usize {
        self.rows.len() / self.n.max(1)
    }

    /// The cos Ωt̄ amplitudes η Ω^p F̄_1^c per DOF at `omega` (the paper's F̄_0).
    pub fn excitation(&self, omega: f64) -> Vec<f64> {
        self.forcing.cosine_amplitudes(omega, self.eta, self.n)
    }

    /// Element forces f(J ū) into `forces` (m); returns max_i |δ̄_i|.
    pub fn element_forces(&self, u: &[f64], forces: &mut [f64]) -> f64 {
        let mut largest: f64 = 0.0;
        for (f, row) in forces.iter_mut().zip(self.rows.chunks_exact(self.n)) {
            let delta: f64 = row.iter().zip(u).map(|(j, x)| j * x).sum();
            largest = largest.max(delta.abs());
            *f = delta;
        }
        self.law.force_in_place(forces);
        largest
    }

    /// Element forces f(J ū, J ū') of a law that depends on the rate into `forces` (m); returns
    /// max_i |δ̄_i|.
    fn element_forces_rate(&self, u: &[f64], v: &[f64], forces: &mut [f64]) -> f64 {
        let mut largest: f64 = 0.0;
        for (i, (f, row)) in forces
            .iter_mut()
            .zip(self.rows.chunks_exact(self.n))
            .enumerate()
        {
            let delta: f64 = row.iter().zip(u).map(|(j, x)| j * x).sum();
            let rate: f64 = row.iter().zip(v).map(|(j, x)| j * x).sum();
            largest = largest.max(delta.abs());
            *f = self.law.force_rate(i, delta, rate).0;
        }
        largest
    }

    /// Acceleration ū'' = f̄_ex − 2ζū' − K̄ū − C̄ū' − D Jᵀ f̄(J ū, J ū') − D f_P(ū) into `accel`
    /// (Eq. 10, with the polynomial DOF force when the system has one),
    /// with the forcing f̄_ex per DOF at this time in `forcing`; returns max |δ̄_i|.
    fn acceleration(
        &self,
        forcing: &[f64],
        u: &[f64],
        v: &[f64],
        forces: &mut [f64],
        accel: &mut [f64],
    ) -> f64 {
        let largest = if self.rate {
            self.element_forces_rate(u, v, forces)
        } else {
            self.element_forces(u, forces)
        };
        for (d, a) in accel.iter_mut().enumerate() {
            *a = forcing[d] - self.two_zeta[d] * v[d];
        }
        for (f, projection) in forces.iter().zip(self.projections.chunks_exact(self.n)) {
            for (a, p) in accel.iter_mut().zip(projection) {
                *a -= p * f;
            }
        }
        if let Some((stiffness, damping)) = &self.linear {
            let rows = stiffness
                .chunks_exact(self.n)
                .zip(damping.chunks_exact(self.n));
            for (a, (k, c)) in accel.iter_mut().zip(rows) {
                let kc: f64 = k.iter().zip(u).map(|(k, u)| k * u).sum();
                let cv: f64 = c.iter().zip(v).map(|(c, v)| c * v).sum();
                *a -= kc + cv;
            }
        }
        if let Some(polynomial) = &self.polynomial {
            polynomial.add_force(u, -1.0, accel);
        }
        largest
    }

    /// Bound on |λ| of the tangent first-order system when every element elongation stays within
    /// ±`delta_max`: ω² ≤ max|f'| · λ_max(D JᵀJ) + λ_max(K̄) (since LᵀJᵀ diag(f') J L ≼
    /// max|f'| LᵀJᵀJL, D = LLᵀ, and Weyl's inequality for the sum), and |λ| ≤ ζ + √(ζ² + ω²),
    /// ζ = max ζ_d + ½‖C̄‖_∞. max|f'| is sampled on 9 points of [0, 1.25 δ_max], both signs,
    /// over every element. A law that depends on the rate adds ½ max|∂f/∂δ̇| λ_max(D JᵀJ) to ζ,
    /// sampled on the same δ grid with δ̇ = ±max(ω, 1)·δ (a heuristic: the rate range of an
    /// orbit of that stroke near its resonance).
    pub fn rate_bound(&self, delta_max: f64) -> f64 {
        let reach = 1.25 * delta_max;
        let grid = (0..=8).map(|k| reach * k as f64 / 8.0);
        let stiffness = grid
            .clone()
            .map(|x| self.law.stiffness_bound(self.elements(), x))
            .fold(0.0, f64::max);
        let omega = (stiffness * self.lambda_max + self.lambda_linear).sqrt();
        let zeta = if self.rate {
            let speed = omega.max(1.0);
            let slope = grid
                .flat_map(|x| [(x, speed * x), (x, -speed * x), (-x, speed * x)])
                .flat_map(|(x, v)| (0..self.elements()).map(move |i| (i, x, v)))
                .map(|(i, x, v)| self.law.force_rate(i, x, v).2.abs())
                .fold(0.0, f64::max);
            self.zeta_max + 0.5 * slope * self.lambda_max
        } else {
            self.zeta_max
        };
        zeta + (zeta * zeta + omega * omega).sqrt()
    }
}

/// Per-period sums of the transmitted force F̄_T = 2ζū' + F̄_R(ū) = f̄_ex − ū'' at the N step
/// points of a period: means of F̄_T², F̄_T cos Ωt̄ and F̄_T sin Ωt̄, added once per period. On a
/// periodic signal sampled uniformly over whole periods this rectangle rule is the trapezoid rule,
/// exact for harmonics below N/2.
#[derive(Debug, Clone)]
pub struct Moments {
    /// Mean of F̄_T,d² per DOF d.
    pub square: Vec<f64>,
    /// Mean of F̄_T,d cos Ωt̄.
    pub cos: Vec<f64>,
    /// Mean of F̄_T,d sin Ωt̄.
    pub sin: Vec<f64>,
    /// Periods added.
    pub periods: usize,
}

impl Moments {
    /// Zero moments of n DOFs.
    pub fn new(n: usize) -> Self {
        Moments {
            square: vec![0.0; n],
            cos: vec![0.0; n],
            sin: vec![0.0; n],
            periods: 0,
        }
    }

    /// Back to zero.
    pub fn clear(&mut self) {
        self.square.fill(0.0);
        self.cos.fill(0.0);
        self.sin.fill(0.0);
        self.periods = 0;
    }
}

/// Where [`Rk4`] evaluates the right-hand side: stage `stage` (0 to 3) of step `step`, at
/// t = t₀ + (step + c_stage) h with the classical nodes c = (0, ½, ½, 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Node {
    /// Step index from t₀.
    pub step: usize,
    /// Stage index, 0 to 3.
    pub stage: usize,
}

impl Node {
    /// The node as a number of half steps from t₀: 2·step + 2c_stage.
    pub fn half_steps(self) -> usize {
        2 * self.step + [0, 1, 1, 2][self.stage]
    }

    /// t − t₀ = (step + c_stage) h.
    pub fn time(self, h: f64) -> f64 {
        self.half_steps() as f64 * 0.5 * h
    }
}

/// The right-hand side a(t, u, u̇) of a second-order system ü = a(t, u, u̇) as [`Rk4`] calls it:
/// the acceleration at `node` and state (u, u̇) into `a`. Closures
/// `FnMut(Node, &[f64], &[f64], &mut [f64])` are right-hand sides.
pub trait Acceleration {
    /// Writes a(t, u, u̇) at the time of `node` into `a`.
    fn acceleration(&mut self, node: Node, u: &[f64], v: &[f64], a: &mut [f64]);
}

impl<F: FnMut(Node, &[f64], &[f64], &mut [f64])> Acceleration for F {
    fn acceleration(&mut self, node: Node, u: &[f64], v: &[f64], a: &mut [f64]) {
        self(node, u, v, a)
    }
}

/// Classical fixed-step RK4 for ü = a(t, u, u̇) with u ∈ Rᵐ, any m: the state (u, u̇) and the
/// stage buffers, reused from step to step.
#[derive(Debug, Clone)]
pub struct Rk4 {
    /// Positions u.
    pub u: Vec<f64>,
    /// Velocities u̇.
    pub v: Vec<f64>,
    stage_u: Vec<f64>,
    stage_v: Vec<f64>,
    accel: [Vec<f64>; 4],
}

impl Rk4 {
    /// The integrator at state (u, v) (equal lengths).
    pub fn new(u: &[f64], v: &[f64]) -> Self {
        let m = u.len();
        Rk4 {
            u: u.to_vec(),
            v: v.to_vec(),
            stage_u: vec![0.0; m],
            stage_v: vec![0.0; m],
            accel: std::array::from_fn(|_| vec![0.0; m]),
        }
    }

    /// The stage-1 acceleration a₁ = a(t, u, u̇) at the start of the last step.
    pub fn start_acceleration(&self) -> &[f64] {
        &self.accel[0]
    }

    /// Step `step` of length h: classical RK4 applied to (u, u̇)' = (u̇, a), written for the
    /// second-order form. With a_k the stage accelerations from `rhs` (at the nodes of [`Node`]),
    /// u ← u + h u̇ + h²/6 (a₁ + a₂ + a₃), u̇ ← u̇ + h/6 (a₁ + 2a₂ + 2a₃ + a₄). Allocates nothing.
    #[inline(always)]
    pub fn step(&mut self, h: f64, step: usize, rhs: &mut impl Acceleration) {
        let node = |stage| Node { step, stage };
        let [a1, a2, a3, a4] = &mut self.accel;
        let (u, v, su, sv) = (&self.u, &self.v, &mut self.stage_u, &mut self.stage_v);
        rhs.acceleration(node(0), u, v, a1);
        for d in 0..u.len() {
            su[d] = u[d] + 0.5 * h * v[d];
            sv[d] = v[d] + 0.5 * h * a1[d];
        }
        rhs.acceleration(node(1), su, sv, a2);
        for d in 0..u.len() {
            su[d] = u[d] + 0.5 * h * v[d] + 0.25 * h * h * a1[d];
            sv[d] = v[d] + 0.5 * h * a2[d];
        }
        rhs.acceleration(node(2), su, sv, a3);
        for d in 0..u.len() {
            su[d] = u[d] + h * v[d] + 0.5 * h * h * a2[d];
            sv[d] = v[d] + h * a3[d];
        }
        rhs.acceleration(node(3), su, sv, a4);
        for d in 0..self.u.len() {
            self.u[d] += h * self.v[d] + h * h / 6.0 * (a1[d] + a2[d] + a3[d]);
            self.v[d] += h / 6.0 * (a1[d] + 2.0 * a2[d] + 2.0 * a3[d] + a4[d]);
        }
    }
}

/// RK4 for the system's equations of motion over whole forcing periods: the state, the
/// tabulated forcing phase and the element-force buffer, reused.
#[derive(Debug, Clone)]
pub struct Integrator {
    rk4: Rk4,
    /// Mean of ū over the last period (at its N step starts).
    pub mean_u: Vec<f64>,
    forces: Vec<f64>,
    /// The forcing f̄_ex per DOF at θ = πj/N, j = 0..=2N ((2N + 1) × n, row j at j·n), for
    /// `load_steps` steps at frequency `load_omega`.
    load: Vec<f64>,
    load_steps: usize,
    load_omega: f64,
    /// cos(π j / N), j = 0..=2N: the forcing phase at step starts, midpoints and ends.
    cos_half: Vec<f64>,
    /// sin(2π j / N), j = 0..N.
    sin_full: Vec<f64>,
    steps: usize,
}

impl Integrator {
    /// An integrator at state (u, v) for `dynamics`.
    pub fn new<L: ForceLaw>(dynamics: &Dynamics<L>, u: &[f64], v: &[f64]) -> Self {
        Integrator {
            rk4: Rk4::new(u, v),
            mean_u: vec![0.0; dynamics.n],
            forces: vec![0.0; dynamics.elements()],
            load: Vec::new(),
            load_steps: 0,
            load_omega: f64::NAN,
            cos_half: Vec::new(),
            sin_full: Vec::new(),
            steps: 0,
        }
    }

    /// Displacements ū.
    pub fn u(&self) -> &[f64] {
        &self.rk4.u
    }

    /// Velocities ū'.
    pub fn v(&self) -> &[f64] {
        &self.rk4.v
    }

    /// The state (ū, ū').
    pub fn into_state(self) -> (Vec<f64>, Vec<f64>) {
        (self.rk4.u, self.rk4.v)
    }

    /// Steps per period currently tabulated.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Re-tabulates the forcing phase for `steps` steps per period (only when it changes).
    pub fn set_steps(&mut self, steps: usize) {
        if steps == self.steps {
            return;
        }
        self.steps = steps;
        let n = steps as f64;
        self.cos_half.clear();
        self.cos_half
            .extend((0..=2 * steps).map(|j| (PI * j as f64 / n).cos()));
        self.sin_full.clear();
        self.sin_full
            .extend((0..steps).map(|j| (2.0 * PI * j as f64 / n).sin()));
    }

    /// Tabulates the forcing Σ_terms η Ω^p F̄ e(θ) at the half steps θ = πj/N for frequency
    /// `omega` (only when N changes, or Ω does and p ≠ 0).
    fn tabulate_load<L>(&mut self, dynamics: &Dynamics<L>, omega: f64) {
        let forcing = &dynamics.forcing;
        let same_omega = forcing.omega_power == 0 || omega == self.load_omega;
        if self.load_steps == self.steps && same_omega {
            return;
        }
        (self.load_steps, self.load_omega) = (self.steps, omega);
        let (n, steps) = (dynamics.n, self.steps as f64);
        let scale = forcing.scale(omega, dynamics.eta);
        self.load.clear();
        self.load.resize((2 * self.steps + 1) * n, 0.0);
        for (j, row) in self.load.chunks_exact_mut(n).enumerate() {
            let theta = PI * j as f64 / steps;
            for (t, term) in forcing.terms.iter().enumerate() {
                let e = Forcing::basis(term.coefficient, theta);
                for (l, f) in row.iter_mut().zip(&term.per_eta) {
                    let value = scale * f * e;
                    *l = if t == 0 { value } else { *l + value };
                }
            }
        }
    }

    /// Integrates one forcing period 2π/Ω from phase 0 with the tabulated number of steps; adds the
    /// transmitted-force moments when `moments` is given, and the period mean of ū to `mean_u`.
    /// Returns max |δ̄_i| seen at step starts.
    pub fn period<L: ForceLaw>(
        &mut self,
        dynamics: &Dynamics<L>,
        omega: f64,
        mut moments: Option<&mut Moments>,
    ) -> f64 {
        let weight = 1.0 / self.steps as f64;
        let mut largest: f64 = 0.0;
        self.mean_u.fill(0.0);
        for step in 0..self.steps {
            for (mean, u) in self.mean_u.iter_mut().zip(&self.rk4.u) {
                *mean += weight * u;
            }
            largest = largest.max(self.step(dynamics, omega, step));
            if let Some(m) = moments.as_deref_mut() {
                let (c, s) = (self.cos_half[2 * step], self.sin_full[step]);
                let load = &self.load[2 * step * dynamics.n..];
                let a1 = self.rk4.start_acceleration();
                for (d, a) in a1.iter().enumerate() {
                    let transmitted = load[d] - a;
                    m.square[d] += weight * transmitted * transmitted;
                    m.cos[d] += weight * transmitted * c;
                    m.sin[d] += weight * transmitted * s;
                }
            }
        }
        if let Some(m) = moments {
            m.periods += 1;
        }
        largest
    }

    /// One RK4 step of length h = 2π/(ΩN) from step index `step` of the period (0 ≤ step < the
    /// tabulated N steps) at frequency Ω = `omega`, the forcing phase taken from the table.
    /// Returns max |δ̄_i| at the step start.
    pub fn step<L: ForceLaw>(&mut self, dynamics: &Dynamics<L>, omega: f64, step: usize) -> f64 {
        self.tabulate_load(dynamics, omega);
        let h = 2.0 * PI / omega / self.steps as f64;
        let mut forced = Forced {
            dynamics,
            load: &self.load,
            forces: &mut self.forces,
            largest: 0.0,
        };
        self.rk4.step(h, step, &mut forced);
        forced.largest
    }
}

/// The system's acceleration (Eq. 10) over one step of a period, the forcing phase taken
/// from the table; keeps max |δ̄_i| at the step start.
struct Forced<'a, L> {
    dynamics: &'a Dynamics<L>,
    /// The tabulated forcing ([`Integrator::tabulate_load`]).
    load: &'a [f64],
    forces: &'a mut [f64],
    largest: f64,
}

impl<L: ForceLaw> Acceleration for Forced<'_, L> {
    fn acceleration(&mut self, node: Node, u: &[f64], v: &[f64], a: &mut [f64]) {
        let n = self.dynamics.n;
        let half = node.half_steps();
        let delta =
            self.dynamics
                .acceleration(&self.load[half * n..(half + 1) * n], u, v, self.forces, a);
        if node.stage == 0 {
            self.largest = delta;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// u'' + u = cos 2t from rest: u(t) = (cos t − cos 2t)/3. Returns |u − u_exact| at t = 3
    /// (not a whole period, where the leading error terms cancel) after `steps` steps; the
    /// forcing is evaluated at each stage's node time.
    fn error_at_three(steps: usize) -> f64 {
        let h = 3.0 / steps as f64;
        let mut rk4 = Rk4::new(&[0.0], &[0.0]);
        for step in 0..steps {
            rk4.step(
                h,
                step,
                &mut |node: Node, u: &[f64], _: &[f64], a: &mut [f64]| {
                    a[0] = (2.0 * node.time(h)).cos() - u[0];
                },
            );
        }
        let t = steps as f64 * h;
        (rk4.u[0] - ((t.cos() - (2.0 * t).cos()) / 3.0)).abs()
    }

    #[test]
    fn rk4_is_fourth_order_on_a_forced_oscillator() {
        let (coarse, fine) = (error_at_three(50), error_at_three(100));
        assert!(fine < 1e-6, "error {fine:e} with 100 steps");
        let order = (coarse / fine).log2();
        assert!((3.8..4.2).contains(&order), "observed order {order}");
    }

    #[test]
    fn nodes_are_the_classical_ones() {
        for (stage, t) in [0.3, 0.35, 0.35, 0.4].into_iter().enumerate() {
            let node = Node { step: 3, stage };
            assert!((node.time(0.1) - t).abs() < 1e-15, "{node:?}");
        }
    }
}
