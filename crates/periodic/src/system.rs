//! A harmonically forced second-order system whose restoring force comes from a linear part and
//! elements along directions, in mass-normalised form (docs/model.md §5):
//!
//! ū'' + 2ζ ū' + K̄ū + C̄ū' + F̄_R(ū) = f̄_ex(t̄),  F̄_R(ū) = D Jᵀ f(J ū),
//!
//! with n DOFs, m elements, elongation matrix J (m × n), scaling D = M⁻¹ (diagonal or full,
//! [`Scaling`]), the linear part K̄ = M⁻¹K, C̄ = M⁻¹C ([`LinearPart`], absent for the hexapod),
//! the element force law f ([`ForceLaw`], element i's force f_i(δ_i)) and the forcing f̄_ex
//! ([`Forcing`]: a static load and harmonics, scaled by η Ω^p, mass-normalised).
//! M ü + C u̇ + K u + Jᵀ f(J u) = F cos Ωt is this form with f̄_ex = M⁻¹F cos Ωt̄
//! ([`SecondOrderSystem::from_matrices`]): a diagonal M and C give D = diag(1/m_d) and
//! 2ζ_d = c_d/m_d ([`SecondOrderSystem::from_physical`]), a coupled C gives C̄.

use crate::forcing::Forcing;
use crate::law::ForceLaw;
use crate::polynomial_stiffness::PolynomialStiffness;
use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};

/// The scaling D = M⁻¹ of the element forces: diagonal (a diagonal M, the hexapod's) or full.
#[derive(Debug, Clone, PartialEq)]
pub enum Scaling {
    /// D = diag(d_1..d_n), e.g. 1/2 and 1/(2Ī).
    Diagonal(Vec<f64>),
    /// D = M⁻¹ of a full symmetric positive definite M (n × n; boxed, so that a system with a
    /// diagonal D stays small).
    Full(Box<DMatrix<f64>>),
}

impl Scaling {
    /// D as a dense n × n matrix.
    pub fn matrix(&self) -> DMatrix<f64> {
        match self {
            Scaling::Diagonal(d) => DMatrix::from_diagonal(&DVector::from_column_slice(d)),
            Scaling::Full(d) => (**d).clone(),
        }
    }

    /// D v.
    pub fn apply(&self, v: &[f64]) -> Vec<f64> {
        match self {
            Scaling::Diagonal(d) => d.iter().zip(v).map(|(d, v)| d * v).collect(),
            Scaling::Full(d) => (&**d * DVector::from_column_slice(v))
                .iter()
                .copied()
                .collect(),
        }
    }

    /// D⁻¹ v.
    pub fn solve(&self, v: &[f64]) -> Vec<f64> {
        match self {
            Scaling::Diagonal(d) => v.iter().zip(d).map(|(v, d)| v / d).collect(),
            Scaling::Full(d) => d
                .clone()
                .cholesky()
                .map(|c| {
                    c.solve(&DVector::from_column_slice(v))
                        .iter()
                        .copied()
                        .collect()
                })
                .unwrap_or_else(|| vec![f64::NAN; v.len()]),
        }
    }

    /// D A: the rows of a diagonal D scaled in place, a full D multiplied.
    pub fn left_multiply(&self, mut a: DMatrix<f64>) -> DMatrix<f64> {
        match self {
            Scaling::Diagonal(d) => {
                for (row, d) in d.iter().enumerate() {
                    a.row_mut(row).scale_mut(*d);
                }
                a
            }
            Scaling::Full(d) => &**d * a,
        }
    }

    /// A factor L with D = L Lᵀ: diag(√d_d) for a diagonal D, the Cholesky factor of a full one
    /// (None when it is not positive definite).
    pub fn root(&self) -> Option<DMatrix<f64>> {
        match self {
            Scaling::Diagonal(d) => Some(DMatrix::from_diagonal(&DVector::from_iterator(
                d.len(),
                d.iter().map(|d| d.sqrt()),
            ))),
            Scaling::Full(d) => (**d).clone().cholesky().map(|c| c.unpack()),
        }
    }
}

/// The linear part of the mass-normalised system: K̄ = M⁻¹K and C̄ = M⁻¹C (n × n, dense),
/// entering as K̄ū + C̄ū'.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPart {
    /// K̄ = M⁻¹K.
    pub stiffness: DMatrix<f64>,
    /// C̄ = M⁻¹C (zero when the damping is the ratios ζ alone).
    pub damping: DMatrix<f64>,
}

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
    /// D = M⁻¹, which scales the element forces.
    pub scaling: Scaling,
    /// K̄ and C̄ (none for a system whose restoring force is the elements' alone; boxed, so that
    /// such a system stays small).
    pub linear: Option<Box<LinearPart>>,
    /// Damping ratios ζ_i, one per DOF (the damping term is 2ζ_i ū_i').
    pub zeta: Vec<f64>,
    /// The forcing f̄_ex per unit forcing scale η.
    pub forcing: Forcing,
    /// Forcing scale η.
    pub eta: f64,
    /// Force law of the elements.
    pub law: L,
    /// A polynomial force of all DOFs beside the elements, held mass-normalised as D f(ū)
    /// ([`SecondOrderSystem::with_polynomial_stiffness`]); boxed, so that a system without one
    /// stays small.
    pub polynomial: Option<Box<PolynomialStiffness>>,
}

impl<L: ForceLaw> SecondOrderSystem<L> {
    /// M ü + C u̇ + Jᵀ f(J u) = F cos Ωt with M = diag(`masses`), C = diag(`damping`), J =
    /// `elongation` (elements × DOFs) and F = `forcing`, normalised as
    /// [`SecondOrderSystem::from_matrices`]: D = M⁻¹, ζ_d = c_d/(2m_d), F̄_0 = M⁻¹F, η = 1.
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
        for (name, values) in [
            ("masses", masses),
            ("damping", damping),
            ("forcing", forcing),
        ] {
            if values.len() != n {
                return Err(error(
                    name,
                    &format!("{} values; must be {n}, one per DOF", values.len()),
                ));
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(error(&format!("{name}[{i}]"), "must be finite"));
            }
        }
        if let Some(i) = masses.iter().position(|m| *m <= 0.0) {
            return Err(error(&format!("masses[{i}]"), "must be > 0"));
        }
        let diagonal = |v: &[f64]| DMatrix::from_diagonal(&DVector::from_column_slice(v));
        Self::from_matrices(
            &diagonal(masses),
            &diagonal(damping),
            &DMatrix::zeros(n, n),
            elongation,
            forcing,
            law,
        )
    }

    /// M ü + C u̇ + K u + Jᵀ f(J u) = F cos Ωt with symmetric n × n `mass` (positive definite),
    /// `damping` and `stiffness`, J = `elongation` (elements × DOFs, possibly none) and
    /// F = `forcing`, normalised: D = M⁻¹ (diagonal for a diagonal M), F̄_0 = M⁻¹F, η = 1,
    /// K̄ = M⁻¹K; a diagonal C with a diagonal M gives ζ_d = c_d/(2m_d), any other C gives
    /// C̄ = M⁻¹C (and ζ = 0).
    ///
    /// # Errors
    /// A [`SystemError`] naming the input when a matrix or the forcing has the wrong shape or a
    /// non-finite entry, or M is not positive definite (`mass: not positive definite`).
    pub fn from_matrices(
        mass: &DMatrix<f64>,
        damping: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
        elongation: DMatrix<f64>,
        forcing: &[f64],
        law: L,
    ) -> Result<Self, SystemError> {
        let n = elongation.ncols();
        for (name, m) in [
            ("mass", mass),
            ("damping", damping),
            ("stiffness", stiffness),
        ] {
            if m.shape() != (n, n) {
                return Err(error(
                    name,
                    &format!(
                        "{} × {}; must be {n} × {n}, one row and column per DOF",
                        m.nrows(),
                        m.ncols()
                    ),
                ));
            }
            if m.iter().any(|v| !v.is_finite()) {
                return Err(error(name, "entries must be finite"));
            }
        }
        if forcing.len() != n {
            return Err(error(
                "forcing",
                &format!("{} values; must be {n}, one per DOF", forcing.len()),
            ));
        }
        if let Some(i) = forcing.iter().position(|v| !v.is_finite()) {
            return Err(error(&format!("forcing[{i}]"), "must be finite"));
        }
        if elongation.iter().any(|v| !v.is_finite()) {
            return Err(error("elongation", "entries must be finite"));
        }
        let cholesky = mass
            .clone()
            .cholesky()
            .ok_or_else(|| error("mass", "not positive definite"))?;
        let diagonal_mass = is_diagonal(mass);
        let (scaling, excitation_per_eta) = if diagonal_mass {
            let m = mass.diagonal();
            (
                Scaling::Diagonal(m.iter().map(|m| 1.0 / m).collect()),
                forcing.iter().zip(m.iter()).map(|(f, m)| f / m).collect(),
            )
        } else {
            let d = cholesky.inverse();
            let f = (&d * DVector::from_column_slice(forcing))
                .iter()
                .copied()
                .collect();
            (Scaling::Full(Box::new(d)), f)
        };
        let (zeta, coupled) = if diagonal_mass && is_diagonal(damping) {
            let ratios = (0..n).map(|d| damping[(d, d)] / (2.0 * mass[(d, d)]));
            (ratios.collect(), DMatrix::zeros(n, n))
        } else {
            (vec![0.0; n], scaling.left_multiply(damping.clone()))
        };
        let linear_stiffness = scaling.left_multiply(stiffness.clone());
        let zero = |m: &DMatrix<f64>| m.iter().all(|v| *v == 0.0);
        let linear = (!zero(&linear_stiffness) || !zero(&coupled)).then(|| {
            Box::new(LinearPart {
                stiffness: linear_stiffness,
                damping: coupled,
            })
        });
        Ok(SecondOrderSystem {
            elongation,
            scaling,
            linear,
            zeta,
            forcing: Forcing::cosine(excitation_per_eta),
            eta: 1.0,
            law,
            polynomial: None,
        })
    }

    /// The same system with the polynomial force f(u) = Eᵀ z(u) of `polynomial` (physical, as
    /// M ü + … + f(u)) added to the elements, held as D f(ū) ([`PolynomialStiffness::scaled`]).
    ///
    /// # Errors
    /// A [`SystemError`] on `polynomial` when its DOFs differ from the system's.
    pub fn with_polynomial_stiffness(
        mut self,
        polynomial: &PolynomialStiffness,
    ) -> Result<Self, SystemError> {
        if polynomial.dofs() != self.dofs() {
            return Err(error(
                "polynomial",
                &format!(
                    "{} DOFs; must be {}, one per DOF of the system",
                    polynomial.dofs(),
                    self.dofs()
                ),
            ));
        }
        self.polynomial = Some(Box::new(polynomial.scaled(&self.scaling.matrix())));
        Ok(self)
    }

    /// A single-DOF oscillator x'' + 2ζx' + f(x) = F cos Ωt (J = D = 1, η = 1).
    pub fn single_dof(zeta: f64, force: f64, law: L) -> Self {
        SecondOrderSystem {
            elongation: DMatrix::from_element(1, 1, 1.0),
            scaling: Scaling::Diagonal(vec![1.0]),
            linear: None,
            zeta: vec![zeta],
            forcing: Forcing::cosine(vec![force]),
            eta: 1.0,
            law,
            polynomial: None,
        }
    }

    /// The same system under another law type, `law` (e.g. a wrapper of this one's).
    pub fn into_law<M>(self, law: M) -> SecondOrderSystem<M> {
        SecondOrderSystem {
            elongation: self.elongation,
            scaling: self.scaling,
            linear: self.linear,
            zeta: self.zeta,
            forcing: self.forcing,
            eta: self.eta,
            law,
            polynomial: self.polynomial,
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

    /// The rows J_i of J, element after element (m × n, row-major).
    pub fn elongation_rows(&self) -> Vec<f64> {
        let (m, n) = self.elongation.shape();
        let j = &self.elongation;
        (0..m)
            .flat_map(|i| (0..n).map(move |d| j[(i, d)]))
            .collect()
    }

    /// The columns D J_iᵀ of D Jᵀ, element after element (m × n, row-major): entry (i, d) is the
    /// share of element i's force on DOF d.
    pub fn projections(&self) -> Vec<f64> {
        let (m, n) = self.elongation.shape();
        let j = &self.elongation;
        match &self.scaling {
            Scaling::Diagonal(d) => (0..m)
                .flat_map(|i| (0..n).map(move |c| d[c] * j[(i, c)]))
                .collect(),
            // D Jᵀ (n × m) column-major: column i, D J_iᵀ, is contiguous.
            Scaling::Full(d) => (&**d * j.transpose()).as_slice().to_vec(),
        }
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

    /// Restoring force of the elements and the polynomial force F̄_R(ū) = D Jᵀ f(J ū) + D f_P(ū)
    /// (the linear part K̄ū not included).
    pub fn restoring_force(&self, u: &DVector<f64>) -> DVector<f64> {
        let mut forces = &self.elongation * u;
        for (i, f) in forces.iter_mut().enumerate() {
            *f = self.law.force(i, *f);
        }
        let mut force = self
            .scaling
            .apply((self.elongation.transpose() * forces).as_slice());
        if let Some(polynomial) = &self.polynomial {
            polynomial.add_force(u.as_slice(), 1.0, &mut force);
        }
        DVector::from_vec(force)
    }

    /// Jacobian ∂F̄_R/∂ū = D Jᵀ diag(f'(J ū)) J + D ∂f_P/∂ū.
    pub fn restoring_jacobian(&self, u: &DVector<f64>) -> DMatrix<f64> {
        let mut stiffness = &self.elongation * u;
        for (i, k) in stiffness.iter_mut().enumerate() {
            *k = self.law.stiffness(i, *k);
        }
        let j = &self.elongation;
        let elements = self
            .scaling
            .left_multiply(j.transpose() * DMatrix::from_diagonal(&stiffness) * j);
        match &self.polynomial {
            Some(polynomial) => {
                let n = self.dofs();
                let mut row_major = elements.transpose().as_slice().to_vec();
                polynomial.add_jacobian(u.as_slice(), &mut row_major);
                DMatrix::from_row_slice(n, n, &row_major)
            }
            None => elements,
        }
    }

    /// Stiffness of the linear counterpart (f_i = δ for every element) K̄ + D JᵀJ.
    pub fn linear_stiffness(&self) -> DMatrix<f64> {
        let elements = self
            .scaling
            .left_multiply(self.elongation.transpose() * &self.elongation);
        match &self.linear {
            Some(linear) => elements + &linear.stiffness,
            None => elements,
        }
    }

    /// Natural frequencies Ω of the linear counterpart, ascending: the generalised symmetric
    /// eigenproblem (K + JᵀJ) φ = Ω² M φ, i.e. √eig(K̄ + D JᵀJ), computed from the symmetric
    /// Lᵀ JᵀJ L + L⁻¹ K̄ L (D = L Lᵀ, [`Scaling::root`]; L⁻¹K̄L = Lᵀ K L), which has the same
    /// eigenvalues.
    pub fn linear_natural_frequencies(&self) -> Vec<f64> {
        let (mut symmetric, linear) = self.symmetric_stiffness();
        if let Some(k) = linear {
            symmetric += k;
        }
        let mut values: Vec<f64> = SymmetricEigen::new(symmetric)
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt())
            .collect();
        values.sort_by(f64::total_cmp);
        values
    }

    /// The largest eigenvalues of D JᵀJ (the elements at unit slope) and of K̄ (0 without a linear
    /// part), each the square of its highest frequency: ω² ≤ max|f'| λ₁ + λ₂ bounds the
    /// linearised motion (Weyl, on the symmetric forms).
    pub fn largest_stiffness_eigenvalues(&self) -> (f64, f64) {
        let largest = |m: DMatrix<f64>| {
            let highest = SymmetricEigen::new(m)
                .eigenvalues
                .iter()
                .map(|l| l.max(0.0).sqrt())
                .fold(0.0, f64::max);
            highest * highest
        };
        let (elements, linear) = self.symmetric_stiffness();
        (largest(elements), linear.map_or(0.0, largest))
    }

    /// The symmetric forms Lᵀ JᵀJ L of D JᵀJ and L⁻¹ K̄ L = Lᵀ K L of K̄ (D = L Lᵀ,
    /// [`Scaling::root`]), similar to them.
    fn symmetric_stiffness(&self) -> (DMatrix<f64>, Option<DMatrix<f64>>) {
        let root = self
            .scaling
            .root()
            .expect("D = M⁻¹ is positive definite (from_matrices checks M)");
        let elements = root.transpose() * self.elongation.transpose() * &self.elongation * &root;
        let linear = self.linear.as_ref().map(|linear| {
            let k = root
                .solve_lower_triangular(&(&linear.stiffness * &root))
                .expect("L has a positive diagonal");
            0.5 * (&k + k.transpose())
        });
        (elements, linear)
    }

    /// Complex amplitudes Û of the linear counterpart (f_i = δ) to the forcing's first harmonic,
    /// ū = Re(Û e^{iΩt̄}): (K̄ + D JᵀJ − Ω² I + iΩ(2 diag ζ + C̄)) Û = F̂
    /// ([`Forcing::first_harmonic_phasor`]). `zeta`, when set, replaces every ζ_i; NaN entries
    /// when the matrix is singular.
    pub fn linear_response(&self, omega: f64, eta: f64, zeta: Option<f64>) -> Vec<Complex<f64>> {
        self.response_of(&self.linear_stiffness(), omega, eta, zeta)
    }

    /// As [`SecondOrderSystem::linear_response`] for the linear part alone (the elements left
    /// out): (K̄ − Ω² I + iΩ(2 diag ζ + C̄)) Û = F̂. Zeros without a linear part.
    pub fn linear_part_response(
        &self,
        omega: f64,
        eta: f64,
        zeta: Option<f64>,
    ) -> Vec<Complex<f64>> {
        match &self.linear {
            Some(linear) => self.response_of(&linear.stiffness, omega, eta, zeta),
            None => vec![Complex::new(0.0, 0.0); self.dofs()],
        }
    }

    /// (`stiffness` − Ω² I + iΩ(2 diag ζ + C̄)) Û = F̂, NaN when singular.
    fn response_of(
        &self,
        stiffness: &DMatrix<f64>,
        omega: f64,
        eta: f64,
        zeta: Option<f64>,
    ) -> Vec<Complex<f64>> {
        let n = self.dofs();
        let dynamic = DMatrix::from_fn(n, n, |r, c| {
            let mut entry = Complex::new(stiffness[(r, c)], 0.0);
            if let Some(linear) = &self.linear {
                entry += Complex::new(0.0, omega * linear.damping[(r, c)]);
            }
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
}

/// Whether every entry off the diagonal of `a` is zero.
pub fn is_diagonal(a: &DMatrix<f64>) -> bool {
    (0..a.nrows()).all(|r| (0..a.ncols()).all(|c| r == c || a[(r, c)] == 0.0))
}

fn error(field: &str, message: &str) -> SystemError {
    SystemError {
        field: field.into(),
        message: message.into(),
    }
}
