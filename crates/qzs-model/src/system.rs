//! Nondimensional equations of motion of a second-order system held by struts
//! (paper Eqs. 6-10, docs/model.md §5):
//!
//! ū'' + 2ζ ū' + F̄_R(ū) = F̄_0 cos(Ω t̄),  F̄_R(ū) = D Jᵀ f̄(J ū),
//!
//! with n DOFs, m struts, elongation matrix J (m × n), scaling D = diag(d_1..d_n) and one strut law
//! f̄. The hexapod platform is n = m = 6 ([`crate::platform`]); a single strut oscillator is n = m = 1.

use crate::strut::StrutLaw;
use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// A damped, harmonically forced system whose restoring force comes from struts.
#[derive(Debug, Clone, PartialEq)]
pub struct StrutSystem {
    /// Elongation matrix J (struts × DOFs): strut elongations δ̄ = J ū.
    pub elongation: DMatrix<f64>,
    /// Diagonal of D (one entry per DOF): the inverse generalised masses, e.g. 1/2 and 1/(2Ī).
    pub scaling: Vec<f64>,
    /// Damping ratios ζ_i, one per DOF.
    pub zeta: Vec<f64>,
    /// Excitation amplitudes per unit forcing scale η; F̄_0 = η · this.
    pub excitation_per_eta: Vec<f64>,
    /// Forcing scale η.
    pub eta: f64,
    /// Force law of every strut.
    pub law: StrutLaw,
}

impl StrutSystem {
    /// A single-DOF strut oscillator x'' + 2ζx' + f̄(x) = F cos Ωt (J = D = 1, η = 1).
    pub fn single_dof(zeta: f64, force: f64, law: StrutLaw) -> Self {
        StrutSystem {
            elongation: DMatrix::from_element(1, 1, 1.0),
            scaling: vec![1.0],
            zeta: vec![zeta],
            excitation_per_eta: vec![force],
            eta: 1.0,
            law,
        }
    }

    /// Number of degrees of freedom n.
    pub fn dofs(&self) -> usize {
        self.elongation.ncols()
    }

    /// Number of struts m.
    pub fn struts(&self) -> usize {
        self.elongation.nrows()
    }

    /// The same system with another strut law (e.g. the linear counterpart).
    pub fn with_law(&self, law: StrutLaw) -> Self {
        StrutSystem {
            law,
            ..self.clone()
        }
    }

    /// Excitation amplitudes F̄_0 = η · (F̄_0 per unit η).
    pub fn excitation(&self) -> Vec<f64> {
        self.excitation_per_eta
            .iter()
            .map(|f| f * self.eta)
            .collect()
    }

    /// Restoring force F̄_R(ū) = D Jᵀ f̄(J ū).
    pub fn restoring_force(&self, u: &DVector<f64>) -> DVector<f64> {
        let forces = (&self.elongation * u).map(|d| self.law.force(d));
        self.scale_rows(self.elongation.transpose() * forces)
    }

    /// Jacobian ∂F̄_R/∂ū = D Jᵀ diag(f̄'(J ū)) J.
    pub fn restoring_jacobian(&self, u: &DVector<f64>) -> DMatrix<f64> {
        let stiffness = (&self.elongation * u).map(|d| self.law.stiffness(d));
        let j = &self.elongation;
        self.scale_rows(j.transpose() * DMatrix::from_diagonal(&stiffness) * j)
    }

    /// Stiffness of the linear counterpart K̄ = D JᵀJ.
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
