//! A harmonically forced second-order system whose restoring force comes from elements along
//! directions, in mass-normalised form (docs/model.md §5):
//!
//! ū'' + 2ζ ū' + F̄_R(ū) = f̄_ex(t̄),  F̄_R(ū) = D Jᵀ f(J ū),
//!
//! with n DOFs, m elements, elongation matrix J (m × n), scaling D = diag(d_1..d_n) and the element
//! force law f ([`ForceLaw`], element i's force f_i(δ_i)) and the forcing f̄_ex ([`Forcing`]: a
//! static load and harmonics, scaled by η Ω^p). M ü + C u̇ + Jᵀ f(J u) = F cos Ωt with
//! diagonal M and C is this form with D = M⁻¹, 2ζ = M⁻¹C and F̄_0 = M⁻¹F
//! ([`SecondOrderSystem::from_physical`]); a linear spring is an element with f_i = k_i δ.

use crate::forcing::Forcing;
use crate::law::ForceLaw;
use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};

/// Why a system cannot be built from its physical matrices.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct SystemError {
    /// The offending input, e.g. `masses[1]`.
    pub field: String,
    /// What was wrong and what is allowed.
    pub message: String,
}

/// A damped, harmonically forced system whose restoring force comes from elements.
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderSystem<L> {
    /// Elongation matrix J (elements × DOFs): element elongations δ̄ = J ū.
    pub elongation: DMatrix<f64>,
    /// Diagonal of D (one entry per DOF): the inverse generalised masses, e.g. 1/2 and 1/(2Ī).
    pub scaling: Vec<f64>,
    /// Damping ratios ζ_i, one per DOF (the damping term is 2ζ_i ū_i').
    pub zeta: Vec<f64>,
    /// The forcing f̄_ex per unit forcing scale η.
    pub forcing: Forcing,
    /// Forcing scale η.
    pub eta: f64,
    /// Force law of the elements.
    pub law: L,
}

impl<L: ForceLaw> SecondOrderSystem<L> {
    /// M ü + C u̇ + Jᵀ f(J u) = F cos Ωt with M = diag(`masses`), C = diag(`damping`), J =
    /// `elongation` (elements × DOFs) and F = `forcing`, normalised: D = M⁻¹, ζ_d = c_d/(2m_d),
    /// F̄_0 = M⁻¹F, η = 1.
    ///
    /// # Errors
    /// A [`SystemError`] naming the input when a mass is not positive and finite, a damping or
    /// force not finite, or the lengths disagree with J's n columns.
    pub fn from_physical(
        masses: &[f64],
        damping: &[f64],
        elongation: DMatrix<f64>,
        forcing: &[f64],
        law: L,
    ) -> Result<Self, SystemError> {
        let n = elongation.ncols();
        let error = |field: String, message: &str| SystemError {
            field,
            message: message.into(),
        };
        for (name, values) in [
            ("masses", masses),
            ("damping", damping),
            ("forcing", forcing),
        ] {
            if values.len() != n {
                return Err(error(
                    name.into(),
                    &format!("{} values; must be {n}, one per DOF", values.len()),
                ));
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(error(format!("{name}[{i}]"), "must be finite"));
            }
        }
        if let Some(i) = masses.iter().position(|m| *m <= 0.0) {
            return Err(error(format!("masses[{i}]"), "must be > 0"));
        }
        if elongation.iter().any(|v| !v.is_finite()) {
            return Err(error("elongation".into(), "entries must be finite"));
        }
        Ok(SecondOrderSystem {
            elongation,
            scaling: masses.iter().map(|m| 1.0 / m).collect(),
            zeta: damping
                .iter()
                .zip(masses)
                .map(|(c, m)| c / (2.0 * m))
                .collect(),
            forcing: Forcing::cosine(forcing.iter().zip(masses).map(|(f, m)| f / m).collect()),
            eta: 1.0,
            law,
        })
    }

    /// A single-DOF oscillator x'' + 2ζx' + f(x) = F cos Ωt (J = D = 1, η = 1).
    pub fn single_dof(zeta: f64, force: f64, law: L) -> Self {
        SecondOrderSystem {
            elongation: DMatrix::from_element(1, 1, 1.0),
            scaling: vec![1.0],
            zeta: vec![zeta],
            forcing: Forcing::cosine(vec![force]),
            eta: 1.0,
            law,
        }
    }

    /// The same system under another law type, `law` (e.g. a wrapper of this one's).
    pub fn into_law<M>(self, law: M) -> SecondOrderSystem<M> {
        SecondOrderSystem {
            elongation: self.elongation,
            scaling: self.scaling,
            zeta: self.zeta,
            forcing: self.forcing,
            eta: self.eta,
            law,
        }
    }

    /// Number of degrees of freedom n.
    pub fn dofs(&self) -> usize {
        self.elongation.ncols()
    }

    /// Number of elements m.
    pub fn elements(&self) -> usize {
        self.elongation.nrows()
    }

    /// The same system with another law of the same type (e.g. the linear counterpart).
    pub fn with_law(&self, law: L) -> Self {
        SecondOrderSystem {
            law,
            ..self.clone()
        }
    }

    /// The cos Ωt̄ amplitudes η F̄_1^c at Ω^p = 1 (the paper's F̄_0 of F̄_0 cos Ωt̄).
    pub fn excitation(&self) -> Vec<f64> {
        self.forcing.cosine_amplitudes(1.0, self.eta, self.dofs())
    }

    /// Restoring force F̄_R(ū) = D Jᵀ f(J ū).
    pub fn restoring_force(&self, u: &DVector<f64>) -> DVector<f64> {
        let mut forces = &self.elongation * u;
        for (i, f) in forces.iter_mut().enumerate() {
            *f = self.law.force(i, *f);
        }
        self.scale_rows(self.elongation.transpose() * forces)
    }

    /// Jacobian ∂F̄_R/∂ū = D Jᵀ diag(f'(J ū)) J.
    pub fn restoring_jacobian(&self, u: &DVector<f64>) -> DMatrix<f64> {
        let mut stiffness = &self.elongation * u;
        for (i, k) in stiffness.iter_mut().enumerate() {
            *k = self.law.stiffness(i, *k);
        }
        let j = &self.elongation;
        self.scale_rows(j.transpose() * DMatrix::from_diagonal(&stiffness) * j)
    }

    /// Stiffness of the linear counterpart (f_i = δ for every element) K̄ = D JᵀJ.
    pub fn linear_stiffness(&self) -> DMatrix<f64> {
        self.scale_rows(self.elongation.transpose() * &self.elongation)
    }

    /// Natural frequencies Ω of the linear counterpart, ascending: √eig(D JᵀJ), computed from the
    /// symmetric D^{1/2} JᵀJ D^{1/2}, which has the same eigenvalues.
    pub fn linear_natural_frequencies(&self) -> Vec<f64> {
        let root = DMatrix::from_diagonal(&DVector::from_iterator(
            self.dofs(),
            self.scaling.iter().map(|d| d.sqrt()),
        ));
        let symmetric = &root * self.elongation.transpose() * &self.elongation * &root;
        let mut values: Vec<f64> = SymmetricEigen::new(symmetric)
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt())
            .collect();
        values.sort_by(f64::total_cmp);
        values
    }

    /// Complex amplitudes Û of the linear counterpart (f_i = δ) to the forcing's first harmonic,
    /// ū = Re(Û e^{iΩt̄}): (K̄ − Ω² I + 2iΩ diag ζ) Û = F̂ ([`Forcing::first_harmonic_phasor`]).
    /// `zeta`, when set, replaces every ζ_i; NaN entries when the matrix is singular.
    pub fn linear_response(&self, omega: f64, eta: f64, zeta: Option<f64>) -> Vec<Complex<f64>> {
        let n = self.dofs();
        let stiffness = self.linear_stiffness();
        let dynamic = DMatrix::from_fn(n, n, |r, c| {
            let mut entry = Complex::new(stiffness[(r, c)], 0.0);
            if r == c {
                entry += Complex::new(-omega * omega, 2.0 * omega * zeta.unwrap_or(self.zeta[r]));
            }
            entry
        });
        let load = DVector::from_vec(self.forcing.first_harmonic_phasor(omega, eta, n));
        dynamic
            .lu()
            .solve(&load)
            .map(|u| u.iter().copied().collect())
            .unwrap_or_else(|| vec![Complex::new(f64::NAN, f64::NAN); n])
    }

    fn scale_rows<C: nalgebra::Dim, S: nalgebra::StorageMut<f64, nalgebra::Dyn, C>>(
        &self,
        mut m: nalgebra::Matrix<f64, nalgebra::Dyn, C, S>,
    ) -> nalgebra::Matrix<f64, nalgebra::Dyn, C, S> {
        for (row, d) in self.scaling.iter().enumerate() {
            m.row_mut(row).scale_mut(*d);
        }
        m
    }
}
