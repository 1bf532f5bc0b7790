//! Harmonic balance of a [`StrutSystem`] (paper Eqs. 11-14), for any [`HarmonicLayout`].
//!
//! With ū = Σ_j U_j e_j(t̄) over the layout's coefficients, balancing each coefficient of
//! ū'' + 2ζū' + F̄_R(ū) = F̄_0 cos Ωt̄ gives, for every harmonic k and DOF d (Eq. 14 for k = 1):
//!
//! R_cos = −(kΩ)² a_k + 2ζ_d kΩ b_k + Γ_cos,k − F̄_0 δ_k1,
//! R_sin = −(kΩ)² b_k − 2ζ_d kΩ a_k + Γ_sin,k,   R_0 = Γ_0,
//!
//! where Γ are the Fourier coefficients of F̄_R(ū(t̄)) = D Jᵀ f̄(J ū(t̄)). Per strut i, the elongation
//! coefficients are δ_i = J_i U_j and the strut force coefficients come from a [`StrutBalance`]; hence
//! ∂Γ/∂U = Σ_i D J_iᵀ (∂f_i/∂δ_i) J_i, block by block. More harmonics extend this through another
//! strut balance (alternating frequency-time), not another residual.

use crate::harmonics::{Coefficient, HarmonicLayout};
use crate::strut::StrutLaw;
use crate::system::StrutSystem;
use continuation::Problem;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Why a harmonic-balance problem cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HbError {
    /// The strut law has no balance for this layout yet.
    #[error("strut law '{law}' with harmonics up to {max_harmonic} (odd only: {odd_only}) is not available; use the cubic law with the first harmonic, or the linear law")]
    Unsupported {
        /// Law name.
        law: &'static str,
        /// Highest harmonic asked for.
        max_harmonic: usize,
        /// Whether only odd harmonics were asked for.
        odd_only: bool,
    },
    /// The layout lacks the first harmonic, which carries the excitation.
    #[error("the harmonic layout must hold the first harmonic, which carries the excitation")]
    NoFundamental,
    /// γ can be a continuation parameter only for the cubic law.
    #[error("gamma is a parameter of the cubic strut law only, not of the '{0}' law")]
    NoGamma(&'static str),
}

/// The model parameter a continuation parameter λ stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HbParameter {
    /// Excitation frequency Ω.
    Omega,
    /// Damping ratio ζ, the same for every DOF.
    Zeta,
    /// Forcing scale η (F̄_0 = η · F̄_0 per unit η).
    Eta,
    /// Cubic coefficient γ of the strut law (Eq. 5).
    Gamma,
}

impl HbParameter {
    /// Name used in output: `omega`, `zeta`, `eta`, `gamma`.
    pub fn name(self) -> &'static str {
        match self {
            HbParameter::Omega => "omega",
            HbParameter::Zeta => "zeta",
            HbParameter::Eta => "eta",
            HbParameter::Gamma => "gamma",
        }
    }
}

/// The values of the model parameters at which the residual is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Operating {
    /// Excitation frequency Ω.
    pub omega: f64,
    /// When set, every DOF uses this ζ instead of the system's own ζ_i.
    pub zeta: Option<f64>,
    /// Forcing scale η.
    pub eta: f64,
    /// Cubic coefficient γ (unused by the linear law).
    pub gamma: f64,
}

impl Operating {
    /// The same values with the one named by `parameter` set to `value`.
    pub fn with(mut self, parameter: HbParameter, value: f64) -> Self {
        match parameter {
            HbParameter::Omega => self.omega = value,
            HbParameter::Zeta => self.zeta = Some(value),
            HbParameter::Eta => self.eta = value,
            HbParameter::Gamma => self.gamma = value,
        }
        self
    }

    /// The value of `parameter`; for ζ with no uniform override, the first DOF's ζ of `system`.
    pub fn get(&self, parameter: HbParameter, system: &StrutSystem) -> f64 {
        match parameter {
            HbParameter::Omega => self.omega,
            HbParameter::Zeta => self.zeta.unwrap_or(system.zeta[0]),
            HbParameter::Eta => self.eta,
            HbParameter::Gamma => self.gamma,
        }
    }
}

/// Fourier coefficients of one strut's force f̄(δ(t̄)) from those of its elongation δ(t̄).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrutBalance {
    /// f̄ = δ: the coefficients pass through unchanged (any layout).
    Linear,
    /// f̄ = γδ³ with δ = a cos + b sin and the first harmonic only (MODEL.md §5):
    /// f_cos = ¾γ a (a² + b²), f_sin = ¾γ b (a² + b²).
    CubicFirstHarmonic,
}

impl StrutBalance {
    /// The balance for a law and layout, if one exists.
    pub fn for_law(law: &StrutLaw, layout: HarmonicLayout) -> Result<Self, HbError> {
        match law {
            StrutLaw::Linear => Ok(StrutBalance::Linear),
            StrutLaw::Cubic { .. } if layout == HarmonicLayout::FIRST => Ok(StrutBalance::CubicFirstHarmonic),
            _ => Err(HbError::Unsupported {
                law: law.name(),
                max_harmonic: layout.max_harmonic,
                odd_only: layout.odd_only,
            }),
        }
    }

    /// Force coefficients `force` and their Jacobian `dforce` (row-major, ∂force_p/∂δ_q at p·m + q)
    /// for elongation coefficients `delta` (length m) and cubic coefficient `gamma`.
    pub fn evaluate(&self, gamma: f64, delta: &[f64], force: &mut [f64], dforce: &mut [f64]) {
        match self {
            StrutBalance::Linear => {
                let m = delta.len();
                force.copy_from_slice(delta);
                dforce.fill(0.0);
                for p in 0..m {
                    dforce[p * m + p] = 1.0;
                }
            }
            StrutBalance::CubicFirstHarmonic => {
                let (a, b) = (delta[0], delta[1]);
                let c = 0.75 * gamma;
                let r2 = a * a + b * b;
                force[0] = c * a * r2;
                force[1] = c * b * r2;
                dforce[0] = c * (3.0 * a * a + b * b);
                dforce[1] = c * 2.0 * a * b;
                dforce[2] = dforce[1];
                dforce[3] = c * (a * a + 3.0 * b * b);
            }
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on a thread-local buffer of `len` zeros; it grows once and is reused, so the
/// corrector loop does not allocate.
fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    SCRATCH.with(|cell| {
        let mut buffer = cell.borrow_mut();
        if buffer.len() < len {
            buffer.resize(len, 0.0);
        }
        f(&mut buffer[..len])
    })
}

/// The harmonic-balance equations of a strut system as a continuation [`Problem`] in one parameter.
#[derive(Debug, Clone)]
pub struct HarmonicBalance {
    system: StrutSystem,
    layout: HarmonicLayout,
    coefficients: Vec<Coefficient>,
    balance: StrutBalance,
    /// Rows J_i of the elongation matrix, strut after strut (m × n, row-major).
    rows: Vec<f64>,
    /// Rows of (D Jᵀ)ᵀ: entry (i, d) is d_d J_id, the share of strut i's force on DOF d.
    projections: Vec<f64>,
    /// P_i = D J_iᵀ J_i per strut, n × n column-major, strut after strut.
    strut_stiffness: Vec<f64>,
    operating: Operating,
    parameter: HbParameter,
}

impl HarmonicBalance {
    /// Sets up the balance of `system` over `layout`, continued in Ω from the system's own values.
    pub fn new(system: StrutSystem, layout: HarmonicLayout) -> Result<Self, HbError> {
        let coefficients = layout.coefficients();
        if !coefficients.contains(&Coefficient::Cos(1)) {
            return Err(HbError::NoFundamental);
        }
        let balance = StrutBalance::for_law(&system.law, layout)?;
        let n = system.dofs();
        let j = &system.elongation;
        let rows: Vec<f64> = (0..system.struts()).flat_map(|i| (0..n).map(move |d| j[(i, d)])).collect();
        let projections: Vec<f64> = rows.iter().enumerate().map(|(k, v)| system.scaling[k % n] * v).collect();
        let mut strut_stiffness = Vec::with_capacity(system.struts() * n * n);
        for i in 0..system.struts() {
            for e in 0..n {
                for d in 0..n {
                    strut_stiffness.push(system.scaling[d] * j[(i, d)] * j[(i, e)]);
                }
            }
        }
        let gamma = match system.law {
            StrutLaw::Cubic { gamma } => gamma,
            _ => 0.0,
        };
        let operating = Operating { omega: 1.0, zeta: None, eta: system.eta, gamma };
        Ok(HarmonicBalance {
            system,
            layout,
            coefficients,
            balance,
            rows,
            projections,
            strut_stiffness,
            operating,
            parameter: HbParameter::Omega,
        })
    }

    /// Chooses the continuation parameter; the others keep the values in `operating`.
    pub fn with_parameter(mut self, parameter: HbParameter, operating: Operating) -> Result<Self, HbError> {
        if parameter == HbParameter::Gamma && self.balance != StrutBalance::CubicFirstHarmonic {
            return Err(HbError::NoGamma(self.system.law.name()));
        }
        self.parameter = parameter;
        self.operating = operating;
        Ok(self)
    }

    /// The system balanced.
    pub fn system(&self) -> &StrutSystem {
        &self.system
    }

    /// The harmonic layout.
    pub fn layout(&self) -> HarmonicLayout {
        self.layout
    }

    /// The continuation parameter.
    pub fn parameter(&self) -> HbParameter {
        self.parameter
    }

    /// The fixed parameter values (the continuation parameter's entry is replaced by λ).
    pub fn operating(&self) -> Operating {
        self.operating
    }

    /// The parameter values at continuation parameter λ.
    pub fn operating_at(&self, lambda: f64) -> Operating {
        self.operating.with(self.parameter, lambda)
    }

    /// Number of DOFs n.
    pub fn dofs(&self) -> usize {
        self.system.dofs()
    }

    /// The coefficient block (n values) `coefficient` of `u`, if the layout holds it.
    pub fn block<'a>(&self, u: &'a [f64], coefficient: Coefficient) -> Option<&'a [f64]> {
        let n = self.dofs();
        self.layout.index_of(coefficient).map(|j| &u[j * n..(j + 1) * n])
    }

    fn zeta(&self, operating: &Operating, dof: usize) -> f64 {
        operating.zeta.unwrap_or(self.system.zeta[dof])
    }

    /// Pairs (index of a_k, k): b_k is stored right after a_k.
    fn harmonic_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.coefficients.iter().enumerate().filter_map(|(j, c)| match c {
            Coefficient::Cos(k) => Some((j, *k)),
            _ => None,
        })
    }

    /// Residual R(U) (Eq. 14 and its multi-harmonic form) and, when asked, ∂R/∂U, at `operating`.
    pub fn evaluate(&self, u: &[f64], operating: &Operating, mut residual: Option<&mut [f64]>, mut jacobian: Option<&mut DMatrix<f64>>) {
        let n = self.dofs();
        let m = self.coefficients.len();
        let dim = n * m;
        if let Some(r) = residual.as_deref_mut() {
            r.fill(0.0);
        }
        if let Some(jx) = jacobian.as_deref_mut() {
            jx.fill(0.0);
        }
        with_scratch(2 * m + m * m, |scratch| {
            let (delta, rest) = scratch.split_at_mut(m);
            let (force, dforce) = rest.split_at_mut(m);
            let strut_data = self.rows.chunks_exact(n).zip(self.projections.chunks_exact(n)).zip(self.strut_stiffness.chunks_exact(n * n));
            for ((row, projection), p) in strut_data {
                for (dj, uj) in delta.iter_mut().zip(u.chunks_exact(n)) {
                    *dj = row.iter().zip(uj).map(|(jd, ud)| jd * ud).sum();
                }
                self.balance.evaluate(operating.gamma, delta, force, dforce);
                if let Some(r) = residual.as_deref_mut() {
                    for (rj, fj) in r.chunks_exact_mut(n).zip(force.iter()) {
                        for (rd, pd) in rj.iter_mut().zip(projection) {
                            *rd += pd * fj;
                        }
                    }
                }
                if let Some(jx) = jacobian.as_deref_mut() {
                    let storage = jx.as_mut_slice();
                    for j in 0..m {
                        for q in 0..m {
                            let c = dforce[j * m + q];
                            if c == 0.0 {
                                continue;
                            }
                            for e in 0..n {
                                let column = &mut storage[(q * n + e) * dim + j * n..(q * n + e) * dim + (j + 1) * n];
                                for (entry, pde) in column.iter_mut().zip(&p[e * n..(e + 1) * n]) {
                                    *entry += c * pde;
                                }
                            }
                        }
                    }
                }
            }
        });
        for (j, k) in self.harmonic_pairs() {
            let w = k as f64 * operating.omega;
            for d in 0..n {
                let (cos_row, sin_row) = (j * n + d, (j + 1) * n + d);
                let damping = 2.0 * self.zeta(operating, d) * w;
                if let Some(r) = residual.as_deref_mut() {
                    let (a, b) = (u[cos_row], u[sin_row]);
                    r[cos_row] += -w * w * a + damping * b;
                    r[sin_row] += -w * w * b - damping * a;
                    if k == 1 {
                        r[cos_row] -= operating.eta * self.system.excitation_per_eta[d];
                    }
                }
                if let Some(jx) = jacobian.as_deref_mut() {
                    jx[(cos_row, cos_row)] -= w * w;
                    jx[(sin_row, sin_row)] -= w * w;
                    jx[(cos_row, sin_row)] += damping;
                    jx[(sin_row, cos_row)] -= damping;
                }
            }
        }
    }

    /// ∂R/∂p for one model parameter p at (U, operating), written to `out`.
    pub fn parameter_derivative(&self, u: &[f64], operating: &Operating, parameter: HbParameter, out: &mut [f64]) {
        let n = self.dofs();
        out.fill(0.0);
        if parameter == HbParameter::Gamma {
            // Γ is linear in γ; at Ω = 0 and η = 0 the residual is Γ alone.
            if self.balance == StrutBalance::CubicFirstHarmonic {
                let unit_gamma = Operating { gamma: 1.0, eta: 0.0, omega: 0.0, ..*operating };
                self.evaluate(u, &unit_gamma, Some(out), None);
            }
            return;
        }
        for (j, k) in self.harmonic_pairs() {
            let kf = k as f64;
            for d in 0..n {
                let (cos_row, sin_row) = (j * n + d, (j + 1) * n + d);
                let (a, b) = (u[cos_row], u[sin_row]);
                let zeta = self.zeta(operating, d);
                let w = kf * operating.omega;
                match parameter {
                    HbParameter::Omega => {
                        out[cos_row] = -2.0 * kf * w * a + 2.0 * zeta * kf * b;
                        out[sin_row] = -2.0 * kf * w * b - 2.0 * zeta * kf * a;
                    }
                    HbParameter::Zeta => {
                        out[cos_row] = 2.0 * w * b;
                        out[sin_row] = -2.0 * w * a;
                    }
                    HbParameter::Eta if k == 1 => out[cos_row] = -self.system.excitation_per_eta[d],
                    HbParameter::Eta | HbParameter::Gamma => {}
                }
            }
        }
    }

    /// A starting guess at Ω → 0, where inertia and damping vanish and each strut balances a static
    /// share of the load: the linear law's exact frequency response, or, for the cubic law, the
    /// first-harmonic amplitude a_i = ∛(4 f_i / (3γ)) of the strut forces f = J⁻ᵀ D⁻¹ F̄_0
    /// (zeros when J is not square and invertible).
    pub fn low_frequency_guess(&self, operating: &Operating) -> Vec<f64> {
        let n = self.dofs();
        let mut u = vec![0.0; n * self.coefficients.len()];
        let cos = self.layout.index_of(Coefficient::Cos(1)).unwrap_or(0);
        let sin = self.layout.index_of(Coefficient::Sin(1)).unwrap_or(cos);
        match self.balance {
            StrutBalance::Linear => {
                let response = crate::transmissibility::linear_response(&self.system, operating.omega, operating.eta, operating.zeta);
                for (d, z) in response.iter().enumerate() {
                    u[cos * n + d] = z.re;
                    u[sin * n + d] = -z.im;
                }
            }
            StrutBalance::CubicFirstHarmonic => {
                let j = &self.system.elongation;
                let load = DVector::from_iterator(n, (0..n).map(|d| operating.eta * self.system.excitation_per_eta[d] / self.system.scaling[d]));
                if let Some(forces) = j.transpose().lu().solve(&load) {
                    let amplitudes = forces.map(|f| (4.0 * f / (3.0 * operating.gamma)).cbrt());
                    if let Some(displacement) = j.clone().lu().solve(&amplitudes) {
                        u[cos * n..(cos + 1) * n].copy_from_slice(displacement.as_slice());
                    }
                }
            }
        }
        u
    }

    /// Fundamental transmissibility in dB per DOF (Eq. 16) of the solution `u` at `operating`.
    pub fn transmissibility(&self, u: &[f64], operating: &Operating) -> Vec<f64> {
        let cos = self.block(u, Coefficient::Cos(1)).unwrap_or(&[]);
        let sin = self.block(u, Coefficient::Sin(1)).unwrap_or(&[]);
        crate::transmissibility::fundamental_db(cos, sin, operating.omega, &self.excitation(operating))
    }

    /// Excitation amplitudes F̄_0 at `operating`.
    pub fn excitation(&self, operating: &Operating) -> Vec<f64> {
        self.system.excitation_per_eta.iter().map(|f| f * operating.eta).collect()
    }
}

impl Problem for HarmonicBalance {
    fn dim(&self) -> usize {
        self.dofs() * self.coefficients.len()
    }

    fn residual(&self, x: &[f64], lambda: f64, out: &mut [f64]) {
        self.evaluate(x, &self.operating_at(lambda), Some(out), None);
    }

    fn jacobian(&self, x: &[f64], lambda: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        let operating = self.operating_at(lambda);
        self.evaluate(x, &operating, None, Some(jx));
        self.parameter_derivative(x, &operating, self.parameter, jl);
    }
}
