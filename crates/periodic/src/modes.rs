//! Nonlinear modes by the extended periodic motion concept (EPMC: M. Krack, Computers &
//! Structures 154 (2015) 59–71; NLvib's `HB_residual(…, 'NMA')`).
//!
//! The unforced system with an artificial negative mass-proportional damping −2ωξ M u̇, which
//! balances the dissipation over a period, has a periodic orbit of the mode at every amplitude.
//! In the mass-normalised form of [`crate::system`] the term is −2ωξ ū'. With ū = a Ψ the unknowns
//! are the mode shape Ψ (every harmonic of every DOF, n·len values), the modal frequency ω and the
//! modal damping ratio ξ (NLvib's `del`), continued in λ = log₁₀ a:
//!
//! - S [R_HB(aΨ; Ω = ω, η = 0)/a − ξω Z(Ψ)] = 0 (n·len equations), Z = ∂R_HB/∂ζ the coefficients
//!   of 2ū' (linear in Ψ and in ω), S = M/k̄ on each coefficient block: the balance's rows, which
//!   are forces per mass, as physical forces (M⁻¹ of a consistent mass matrix amplifies the
//!   stiffness rows of rotational DOFs by orders of magnitude) per the mean stiffness at rest
//!   k̄ = mean_d |K₀,dd| (1 without stiffness), so that the corrector's absolute tolerance means
//!   the same for every model (NLvib scales its rows likewise, by mean |Kφ|);
//! - Σ_j ψ_jᵀ M ψ_j = 1 over the coefficient blocks j: the modal mass of all harmonics is one, so
//!   a is the modal amplitude;
//! - Σ_k k b_k\[p] = 0: the velocity of DOF p is zero at t = 0 (the phase).
//!
//! A conservative system has ξ = 0 on its nonlinear normal mode.

use crate::balance::{faer_view, with_scratch, HarmonicBalance, HbParameter, Operating};
use crate::law::ForceLaw;
use crate::layout::Coefficient;
use crate::system::Scaling;
use continuation::Problem;
use faer::MatMut;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use std::f64::consts::LN_10;

/// Why a nonlinear-mode problem cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModeError {
    /// The mode number is not one of the system's.
    #[error("mode {mode} does not exist; the system has modes 1 to {modes}")]
    NoSuchMode {
        /// The mode asked for (from 1).
        mode: usize,
        /// The number of modes (DOFs).
        modes: usize,
    },
    /// The phase DOF is not one of the system's.
    #[error("phase DOF {dof} does not exist; the system has {dofs} DOFs, numbered from 0")]
    NoSuchDof {
        /// The DOF asked for (from 0).
        dof: usize,
        /// The number of DOFs.
        dofs: usize,
    },
    /// The linearised mode has no stiffness (ω = 0: a rigid-body mode, or elements with no slope
    /// at rest), so there is no linear mode to start from.
    #[error("mode {mode} has no stiffness at rest (ω = 0); the modes start from a linearised frequency > 0")]
    NoStiffness {
        /// The mode asked for (from 1).
        mode: usize,
    },
    /// A DOF to fix for the start is not one of the system's.
    #[error("DOF {dof} to fix does not exist; the system has {dofs} DOFs, numbered from 0")]
    NoSuchFixedDof {
        /// The DOF asked for (from 0).
        dof: usize,
        /// The number of DOFs.
        dofs: usize,
    },
    /// Every DOF is fixed for the start: no mode is left.
    #[error("every DOF is fixed; leave at least one free")]
    AllFixed,
    /// The layout has no first harmonic to carry the mode.
    #[error("the harmonic layout has no first harmonic")]
    NoFirstHarmonic,
    /// The mass matrix is not positive definite.
    #[error("the mass matrix is not positive definite")]
    Mass,
}

/// The EPMC balance of one system: a [`Problem`] in y = (Ψ, ω, ξ) over λ = log₁₀ a.
#[derive(Debug, Clone)]
pub struct ModalBalance<L> {
    balance: HarmonicBalance<L>,
    /// The physical mass matrix M = D⁻¹ (n × n).
    mass: DMatrix<f64>,
    /// The row scale S = M/k̄ of the balance's rows (n × n, module documentation).
    row_scale: DMatrix<f64>,
    /// The DOF whose velocity is zero at t = 0.
    phase_dof: usize,
    /// The law's γ, kept as the balance was built.
    gamma: f64,
}

impl<L: ForceLaw> ModalBalance<L> {
    /// The EPMC problem of `balance`'s system (its forcing is ignored), the phase set on
    /// `phase_dof`.
    ///
    /// # Errors
    /// [`ModeError::NoSuchDof`], [`ModeError::NoFirstHarmonic`], [`ModeError::Mass`].
    pub fn new(balance: HarmonicBalance<L>, phase_dof: usize) -> Result<Self, ModeError> {
        let n = balance.dofs();
        if phase_dof >= n {
            return Err(ModeError::NoSuchDof {
                dof: phase_dof,
                dofs: n,
            });
        }
        if balance.layout().index_of(Coefficient::Cos(1)).is_none() {
            return Err(ModeError::NoFirstHarmonic);
        }
        let mass = match &balance.system().scaling {
            Scaling::Diagonal(d) => {
                DMatrix::from_diagonal(&DVector::from_iterator(n, d.iter().map(|d| 1.0 / d)))
            }
            Scaling::Full(d) => (**d).clone().try_inverse().ok_or(ModeError::Mass)?,
        };
        let gamma = balance.operating().gamma;
        let stiffness = &mass * Self::stiffness_at_rest(&balance);
        let mean = stiffness.diagonal().iter().map(|k| k.abs()).sum::<f64>() / n as f64;
        let scale = if mean > 0.0 && mean.is_finite() {
            mean
        } else {
            1.0
        };
        Ok(ModalBalance {
            row_scale: &mass / scale,
            balance,
            mass,
            phase_dof,
            gamma,
        })
    }

    /// K̄₀ = M⁻¹K₀ of the system linearised at u = 0: the linear part and the elements' slopes
    /// f_i'(0).
    fn stiffness_at_rest(balance: &HarmonicBalance<L>) -> DMatrix<f64> {
        let system = balance.system();
        let mut stiffness = system.restoring_jacobian(&DVector::zeros(system.dofs()));
        if let Some(linear) = &system.linear {
            stiffness += &linear.stiffness;
        }
        stiffness
    }

    /// The harmonic balance it is built on.
    pub fn balance(&self) -> &HarmonicBalance<L> {
        &self.balance
    }

    /// Number of mode-shape unknowns n·len (y holds them, then ω and ξ).
    pub fn shape_len(&self) -> usize {
        self.balance.dofs() * self.balance.layout().len()
    }

    /// The start of mode `mode` (1 = the lowest) of the system linearised at u = 0 (the linear
    /// part and the elements' slopes f_i'(0); rate terms left out): the generalised symmetric
    /// eigenproblem K φ = ω² M φ with φᵀ M φ = 1 in the block of cos Ωt, the largest component of
    /// φ positive, ω its frequency and ξ = φᵀ C φ / (2ω) its linear damping ratio. Returns y and ω.
    ///
    /// # Errors
    /// As [`ModalBalance::linear_mode_fixed`]'s.
    pub fn linear_mode(&self, mode: usize) -> Result<(Vec<f64>, f64), ModeError> {
        self.linear_mode_fixed(mode, &[])
    }

    /// [`ModalBalance::linear_mode`] with the DOFs `fixed` clamped (NLvib's start of a friction
    /// mode that sticks at small amplitude): the eigenproblem Bᵀ K B φ_r = ω² Bᵀ M B φ_r of the
    /// free DOFs (B the identity without the fixed columns), φ = B φ_r zero at the fixed DOFs.
    ///
    /// # Errors
    /// [`ModeError::NoSuchFixedDof`], [`ModeError::AllFixed`], [`ModeError::NoSuchMode`] (of the
    /// free DOFs' modes), [`ModeError::Mass`], [`ModeError::NoStiffness`] when ω is not positive.
    pub fn linear_mode_fixed(
        &self,
        mode: usize,
        fixed: &[usize],
    ) -> Result<(Vec<f64>, f64), ModeError> {
        let system = self.balance.system();
        let n = system.dofs();
        if let Some(&dof) = fixed.iter().find(|&&d| d >= n) {
            return Err(ModeError::NoSuchFixedDof { dof, dofs: n });
        }
        let free: Vec<usize> = (0..n).filter(|d| !fixed.contains(d)).collect();
        if free.is_empty() {
            return Err(ModeError::AllFixed);
        }
        if mode == 0 || mode > free.len() {
            return Err(ModeError::NoSuchMode {
                mode,
                modes: free.len(),
            });
        }
        let mut damping = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            system.zeta.iter().map(|z| 2.0 * z),
        ));
        if let Some(linear) = &system.linear {
            damping += &linear.damping;
        }
        let reduce = |m: DMatrix<f64>| m.select_rows(&free).select_columns(&free);
        let k = reduce(&self.mass * Self::stiffness_at_rest(&self.balance));
        let c = reduce(&self.mass * damping);
        let mass = reduce(self.mass.clone());
        let l = mass.cholesky().ok_or(ModeError::Mass)?.unpack();
        let l_inv = l.clone().try_inverse().ok_or(ModeError::Mass)?;
        let a = &l_inv * (0.5 * (&k + k.transpose())) * l_inv.transpose();
        let eigen = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..free.len()).collect();
        order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
        let column = order[mode - 1];
        let mut phi = l_inv.transpose() * eigen.eigenvectors.column(column);
        let largest = phi
            .iter()
            .copied()
            .fold(0.0, |m: f64, v| if v.abs() > m.abs() { v } else { m });
        if largest < 0.0 {
            phi.neg_mut();
        }
        let omega = eigen.eigenvalues[column].max(0.0).sqrt();
        if omega <= 0.0 {
            return Err(ModeError::NoStiffness { mode });
        }
        let xi = (phi.transpose() * c * &phi)[(0, 0)] / (2.0 * omega);
        let mut shape = vec![0.0; n];
        for (&d, v) in free.iter().zip(phi.iter()) {
            shape[d] = *v;
        }
        let cos1 = self
            .balance
            .layout()
            .index_of(Coefficient::Cos(1))
            .expect("checked in new");
        let mut y = vec![0.0; self.shape_len() + 2];
        y[cos1 * n..(cos1 + 1) * n].copy_from_slice(&shape);
        y[self.shape_len()] = omega;
        y[self.shape_len() + 1] = xi;
        Ok((y, omega))
    }

    /// The unforced operating point at modal frequency ω.
    fn operating(&self, omega: f64) -> Operating {
        Operating {
            omega,
            zeta: None,
            eta: 0.0,
            gamma: self.gamma,
        }
    }

    /// Adds the mass and phase rows' residuals (rows N and N + 1) to `out`.
    fn normalisation(&self, psi: &[f64], out: &mut [f64]) {
        let n = self.balance.dofs();
        let len = psi.len();
        // ψ_jᵀ M ψ_j summed over the blocks, by index: this runs in the corrector loop.
        let mut mass = 0.0;
        for block in psi.chunks(n) {
            for (e, v) in block.iter().enumerate() {
                mass += v * (0..n).map(|d| self.mass[(e, d)] * block[d]).sum::<f64>();
            }
        }
        out[len] = mass - 1.0;
        out[len + 1] = self
            .balance
            .harmonic_pairs()
            .map(|(j, k)| k as f64 * psi[(j + 1) * n + self.phase_dof])
            .sum();
    }

    /// The EPMC residual of y at λ into `out`; with `jacobian`, ∂/∂y into its matrix and ∂/∂λ
    /// into its vector (the module's equations).
    fn evaluate(
        &self,
        y: &[f64],
        lambda: f64,
        out: &mut [f64],
        jacobian: Option<(MatMut<'_, f64>, &mut [f64])>,
    ) {
        let len = self.shape_len();
        let (psi, omega, xi) = (&y[..len], y[len], y[len + 1]);
        let a = 10f64.powf(lambda);
        let operating = self.operating(omega);
        with_scratch(3 * len, |scratch| {
            let (x, rest) = scratch.split_at_mut(len);
            let (z, d_omega) = rest.split_at_mut(len);
            for (x, p) in x.iter_mut().zip(psi) {
                *x = a * p;
            }
            self.balance
                .parameter_derivative(psi, &operating, HbParameter::Zeta, z);
            match jacobian {
                None => self
                    .balance
                    .evaluate(x, &operating, Some(&mut out[..len]), None),
                Some((mut jx, jp)) => {
                    jx.fill(0.0);
                    self.balance.evaluate(
                        x,
                        &operating,
                        Some(&mut out[..len]),
                        Some(jx.as_mut().submatrix_mut(0, 0, len, len)),
                    );
                    // ∂/∂λ = ln 10 · (J_HB Ψ − R_HB/a), from J_HB before the EPMC terms enter.
                    for (r, jp) in jp[..len].iter_mut().enumerate() {
                        let j_psi: f64 = (0..len).map(|c| jx[(r, c)] * psi[c]).sum();
                        *jp = LN_10 * (j_psi - out[r] / a);
                    }
                    jp[len..].fill(0.0);
                    self.balance
                        .parameter_derivative(x, &operating, HbParameter::Omega, d_omega);
                    for r in 0..len {
                        jx[(r, len)] = d_omega[r] / a - 2.0 * xi * z[r];
                        jx[(r, len + 1)] = -omega * z[r];
                    }
                    self.add_shape_jacobian(psi, omega, xi, jx.as_mut());
                    with_scratch(len, |column| {
                        for c in 0..len + 2 {
                            for (r, v) in column.iter_mut().enumerate() {
                                *v = jx[(r, c)];
                            }
                            self.scale_rows(column);
                            for (r, v) in column.iter().enumerate() {
                                jx[(r, c)] = *v;
                            }
                        }
                    });
                    self.scale_rows(&mut jp[..len]);
                }
            }
            for (r, z) in out[..len].iter_mut().zip(z.iter()) {
                *r = *r / a - xi * omega * z;
            }
            self.scale_rows(&mut out[..len]);
        });
        self.normalisation(psi, out);
    }

    /// Applies S = M/k̄ to each coefficient block (n rows) of `rows`.
    fn scale_rows(&self, rows: &mut [f64]) {
        let n = self.balance.dofs();
        with_scratch(n, |block| {
            for rows in rows.chunks_mut(n) {
                block.copy_from_slice(rows);
                for (e, row) in rows.iter_mut().enumerate() {
                    *row = (0..n).map(|d| self.row_scale[(e, d)] * block[d]).sum();
                }
            }
        });
    }

    /// Adds −ξω ∂Z/∂Ψ (∂Z_cos,k/∂b_k = 2kω, ∂Z_sin,k/∂a_k = −2kω) to the shape block of `jx`, and
    /// writes the mass and phase rows.
    fn add_shape_jacobian(&self, psi: &[f64], omega: f64, xi: f64, mut jx: MatMut<'_, f64>) {
        let n = self.balance.dofs();
        let len = psi.len();
        for (j, k) in self.balance.harmonic_pairs() {
            let w = 2.0 * k as f64 * omega * xi * omega;
            for d in 0..n {
                let (cos_row, sin_row) = (j * n + d, (j + 1) * n + d);
                jx[(cos_row, sin_row)] -= w;
                jx[(sin_row, cos_row)] += w;
            }
            jx[(len + 1, (j + 1) * n + self.phase_dof)] = k as f64;
        }
        for (b, block) in psi.chunks(n).enumerate() {
            for e in 0..n {
                let m_psi: f64 = (0..n).map(|d| self.mass[(e, d)] * block[d]).sum();
                jx[(len, b * n + e)] = 2.0 * m_psi;
            }
        }
    }
}

impl<L: ForceLaw> Problem for ModalBalance<L> {
    fn dim(&self) -> usize {
        self.shape_len() + 2
    }

    fn parameter_names(&self) -> &[&str] {
        &["log10_amplitude"]
    }

    fn residual(&self, y: &[f64], p: &[f64], out: &mut [f64]) {
        self.evaluate(y, p[0], out, None);
    }

    /// Allocates its residual and ∂/∂λ buffers; the corrector calls
    /// [`Problem::residual_and_jacobian`], which does not.
    fn jacobian(&self, y: &[f64], p: &[f64], jx: MatMut<'_, f64>) {
        let (mut out, mut jp) = (vec![0.0; self.dim()], vec![0.0; self.dim()]);
        self.evaluate(y, p[0], &mut out, Some((jx, &mut jp)));
    }

    /// Allocates a Jacobian (∂/∂λ needs J_HB Ψ); the corrector calls
    /// [`Problem::residual_and_jacobian`], which does not.
    fn parameter_derivative(&self, y: &[f64], p: &[f64], _k: usize, out: &mut [f64]) {
        let mut jx = DMatrix::zeros(self.dim(), self.dim());
        let mut residual = vec![0.0; self.dim()];
        self.evaluate(y, p[0], &mut residual, Some((faer_view(&mut jx), out)));
    }

    fn residual_and_jacobian(
        &self,
        y: &[f64],
        p: &[f64],
        _k: usize,
        out: &mut [f64],
        jx: MatMut<'_, f64>,
        jp: &mut [f64],
    ) {
        self.evaluate(y, p[0], out, Some((jx, jp)));
    }
}
