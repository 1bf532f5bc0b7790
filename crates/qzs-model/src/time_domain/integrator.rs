//! Classical RK4 for ū'' + 2ζū' + F̄_R(ū) = F̄_0 cos Ωt̄ (docs/model.md §5), with a
//! whole number of steps per forcing period and no allocation per step.

use crate::strut::StrutLaw;
use crate::system::StrutSystem;
use std::f64::consts::PI;

/// The equations of motion in the flat form the integrator needs: J row-major, D Jᵀ row-major by
/// strut, 2ζ and F̄_0 per DOF, and the bound λ_max(D JᵀJ) used to choose the step.
#[derive(Debug, Clone)]
pub(crate) struct Dynamics {
    /// Number of DOFs n.
    pub(crate) n: usize,
    /// J, m × n, row-major: strut i's row at i·n.
    rows: Vec<f64>,
    /// Entry (i, d) = d_d J_id: the share of strut i's force on DOF d, m × n row-major.
    projections: Vec<f64>,
    /// 2ζ_d.
    two_zeta: Vec<f64>,
    /// F̄_0,d = η · F̄_0,d per unit η.
    pub(crate) excitation: Vec<f64>,
    law: StrutLaw,
    /// Largest eigenvalue of D JᵀJ (the square of the linear counterpart's highest Ω).
    lambda_max: f64,
    zeta_max: f64,
}

impl Dynamics {
    /// Flattens a system (validated by the caller: consistent lengths, finite entries).
    pub(crate) fn new(system: &StrutSystem) -> Self {
        let n = system.dofs();
        let j = &system.elongation;
        let rows: Vec<f64> = (0..system.struts())
            .flat_map(|i| (0..n).map(move |d| j[(i, d)]))
            .collect();
        let projections = rows
            .iter()
            .enumerate()
            .map(|(k, v)| system.scaling[k % n] * v)
            .collect();
        let highest = system
            .linear_natural_frequencies()
            .last()
            .copied()
            .unwrap_or(0.0);
        Dynamics {
            n,
            rows,
            projections,
            two_zeta: system.zeta.iter().map(|z| 2.0 * z).collect(),
            excitation: system.excitation(),
            law: system.law,
            lambda_max: highest * highest,
            zeta_max: system.zeta.iter().copied().fold(0.0, f64::max),
        }
    }

    /// Number of struts m.
    pub(crate) fn struts(&self) -> usize {
        self.rows.len() / self.n.max(1)
    }

    /// Strut forces f̄(J ū) into `forces`; returns max_i |δ̄_i|.
    pub(crate) fn strut_forces(&self, u: &[f64], forces: &mut [f64]) -> f64 {
        match self.law {
            StrutLaw::Linear => self.fill_forces(u, forces, |x| x),
            StrutLaw::Cubic { gamma } => self.fill_forces(u, forces, |x| gamma * x * x * x),
            StrutLaw::Exact(strut) => self.fill_forces(u, forces, |x| strut.force(x)),
            StrutLaw::Duffing { k1, k3 } => self.fill_forces(u, forces, |x| x * (k1 + k3 * x * x)),
        }
    }

    fn fill_forces(&self, u: &[f64], forces: &mut [f64], law: impl Fn(f64) -> f64) -> f64 {
        let mut largest: f64 = 0.0;
        for (f, row) in forces.iter_mut().zip(self.rows.chunks_exact(self.n)) {
            let delta: f64 = row.iter().zip(u).map(|(j, x)| j * x).sum();
            largest = largest.max(delta.abs());
            *f = law(delta);
        }
        largest
    }

    /// Acceleration ū'' = F̄_0 cos Ωt̄ − 2ζū' − D Jᵀ f̄(J ū) into `accel` (Eq. 10); returns max |δ̄_i|.
    fn acceleration(
        &self,
        forcing: f64,
        u: &[f64],
        v: &[f64],
        forces: &mut [f64],
        accel: &mut [f64],
    ) -> f64 {
        let largest = self.strut_forces(u, forces);
        for (d, a) in accel.iter_mut().enumerate() {
            *a = self.excitation[d] * forcing - self.two_zeta[d] * v[d];
        }
        for (f, projection) in forces.iter().zip(self.projections.chunks_exact(self.n)) {
            for (a, p) in accel.iter_mut().zip(projection) {
                *a -= p * f;
            }
        }
        largest
    }

    /// Bound on |λ| of the tangent first-order system when every strut elongation stays within
    /// ±`delta_max`: ω² ≤ max|f̄'| · λ_max(D JᵀJ) (since D^½Jᵀ diag(f̄') J D^½ ≼ max|f̄'| D^½JᵀJD^½),
    /// and |λ| ≤ ζ + √(ζ² + ω²). max|f̄'| is sampled on 9 points of [0, 1.25 δ_max], both signs.
    pub(crate) fn rate_bound(&self, delta_max: f64) -> f64 {
        let reach = 1.25 * delta_max;
        let stiffness = (0..=8)
            .map(|k| reach * k as f64 / 8.0)
            .map(|x| {
                self.law
                    .stiffness(x)
                    .abs()
                    .max(self.law.stiffness(-x).abs())
            })
            .fold(0.0, f64::max);
        let omega = (stiffness * self.lambda_max).sqrt();
        self.zeta_max + (self.zeta_max * self.zeta_max + omega * omega).sqrt()
    }
}

/// Per-period sums of the transmitted force F̄_T = 2ζū' + F̄_R(ū) = F̄_0 cos Ωt̄ − ū'' at the N step
/// points of a period: means of F̄_T², F̄_T cos Ωt̄ and F̄_T sin Ωt̄, added once per period. On a
/// periodic signal sampled uniformly over whole periods this rectangle rule is the trapezoid rule,
/// exact for harmonics below N/2.
#[derive(Debug, Clone)]
pub(crate) struct Moments {
    pub(crate) square: Vec<f64>,
    pub(crate) cos: Vec<f64>,
    pub(crate) sin: Vec<f64>,
    pub(crate) periods: usize,
}

impl Moments {
    pub(crate) fn new(n: usize) -> Self {
        Moments {
            square: vec![0.0; n],
            cos: vec![0.0; n],
            sin: vec![0.0; n],
            periods: 0,
        }
    }

    pub(crate) fn clear(&mut self) {
        self.square.fill(0.0);
        self.cos.fill(0.0);
        self.sin.fill(0.0);
        self.periods = 0;
    }
}

/// The RK4 state and its reused buffers.
#[derive(Debug, Clone)]
pub(crate) struct Integrator {
    /// Displacements ū.
    pub(crate) u: Vec<f64>,
    /// Velocities ū'.
    pub(crate) v: Vec<f64>,
    /// Mean of ū over the last period (at its N step starts).
    pub(crate) mean_u: Vec<f64>,
    stage_u: Vec<f64>,
    stage_v: Vec<f64>,
    accel: [Vec<f64>; 4],
    forces: Vec<f64>,
    /// cos(π j / N), j = 0..=2N: the forcing phase at step starts, midpoints and ends.
    cos_half: Vec<f64>,
    /// sin(2π j / N), j = 0..N.
    sin_full: Vec<f64>,
    steps: usize,
}

impl Integrator {
    /// An integrator at state (u, v) for `dynamics`.
    pub(crate) fn new(dynamics: &Dynamics, u: &[f64], v: &[f64]) -> Self {
        let n = dynamics.n;
        Integrator {
            u: u.to_vec(),
            v: v.to_vec(),
            mean_u: vec![0.0; n],
            stage_u: vec![0.0; n],
            stage_v: vec![0.0; n],
            accel: std::array::from_fn(|_| vec![0.0; n]),
            forces: vec![0.0; dynamics.struts()],
            cos_half: Vec::new(),
            sin_full: Vec::new(),
            steps: 0,
        }
    }

    /// Steps per period currently tabulated.
    pub(crate) fn steps(&self) -> usize {
        self.steps
    }

    /// Re-tabulates the forcing phase for `steps` steps per period (only when it changes).
    pub(crate) fn set_steps(&mut self, steps: usize) {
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

    /// Integrates one forcing period 2π/Ω from phase 0 with the tabulated number of steps; adds the
    /// transmitted-force moments when `moments` is given, and the period mean of ū to `mean_u`.
    /// Returns max |δ̄_i| seen at step starts.
    pub(crate) fn period(
        &mut self,
        dynamics: &Dynamics,
        omega: f64,
        mut moments: Option<&mut Moments>,
    ) -> f64 {
        let h = 2.0 * PI / omega / self.steps as f64;
        let weight = 1.0 / self.steps as f64;
        let mut largest: f64 = 0.0;
        self.mean_u.fill(0.0);
        for step in 0..self.steps {
            for (mean, u) in self.mean_u.iter_mut().zip(&self.u) {
                *mean += weight * u;
            }
            largest = largest.max(self.rk4_step(dynamics, h, step));
            if let Some(m) = moments.as_deref_mut() {
                let (c, s) = (self.cos_half[2 * step], self.sin_full[step]);
                for d in 0..dynamics.n {
                    let transmitted = dynamics.excitation[d] * c - self.accel[0][d];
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

    /// One classical RK4 step of length h from step index `step` of the period, written for the
    /// second-order form: with a_k the stage accelerations,
    /// ū ← ū + h ū' + h²/6 (a₁ + a₂ + a₃), ū' ← ū' + h/6 (a₁ + 2a₂ + 2a₃ + a₄).
    /// Returns max |δ̄_i| at the step start; a₁ is left in `accel[0]`.
    fn rk4_step(&mut self, dynamics: &Dynamics, h: f64, step: usize) -> f64 {
        let [a1, a2, a3, a4] = &mut self.accel;
        let (u, v, su, sv, f) = (
            &self.u,
            &self.v,
            &mut self.stage_u,
            &mut self.stage_v,
            &mut self.forces,
        );
        let phase = &self.cos_half[2 * step..2 * step + 3];
        let largest = dynamics.acceleration(phase[0], u, v, f, a1);
        for d in 0..u.len() {
            su[d] = u[d] + 0.5 * h * v[d];
            sv[d] = v[d] + 0.5 * h * a1[d];
        }
        dynamics.acceleration(phase[1], su, sv, f, a2);
        for d in 0..u.len() {
            su[d] = u[d] + 0.5 * h * v[d] + 0.25 * h * h * a1[d];
            sv[d] = v[d] + 0.5 * h * a2[d];
        }
        dynamics.acceleration(phase[1], su, sv, f, a3);
        for d in 0..u.len() {
            su[d] = u[d] + h * v[d] + 0.5 * h * h * a2[d];
            sv[d] = v[d] + h * a3[d];
        }
        dynamics.acceleration(phase[2], su, sv, f, a4);
        for d in 0..self.u.len() {
            self.u[d] += h * self.v[d] + h * h / 6.0 * (a1[d] + a2[d] + a3[d]);
            self.v[d] += h / 6.0 * (a1[d] + 2.0 * a2[d] + 2.0 * a3[d] + a4[d]);
        }
        largest
    }
}
