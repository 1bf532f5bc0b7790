//! The QZS strut: magnet pair in parallel with a coil spring (paper Eqs. 1-5).
//!
//! Lengths are in units of the inner magnet radius R, forces in units of k_v R.

pub use crate::magnet::{MagnetGeometry, MagnetStrut};
use crate::model_file::elements::FileLaw;
use periodic::law::{ForceLaw, LawShape};
use serde::{Deserialize, Serialize};

/// The force law of every strut as the equations of motion use it (the same for all struts), or
/// the element laws of a model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "law")]
pub enum StrutLaw {
    /// The paper's cubic approximation f̄ = γ x̄³ (Eq. 5).
    Cubic {
        /// Cubic coefficient γ.
        gamma: f64,
    },
    /// The exact magnet law (Eq. 1 with the strut's α; Eq. 4 when α = α_QZS).
    Exact(MagnetStrut),
    /// The linear counterpart without magnets: f̄ = x̄.
    Linear,
    /// A general hardening/softening strut f̄ = k₁x̄ + k₃x̄³ (the 1-DOF strut model
    /// x'' + 2ζx' + k₁x + k₃x³ = F cos Ωt, [`crate::strut_model`]).
    Duffing {
        /// Linear coefficient k₁.
        k1: f64,
        /// Cubic coefficient k₃.
        k3: f64,
    },
    /// The laws of a model file's elements, one per element ([`crate::model_file`]; shared, so
    /// a clone is cheap); not serialised (a document records the model file instead).
    #[serde(skip)]
    File(FileLaw),
}

impl StrutLaw {
    /// Strut force f̄(x̄) (for a model file, its first element's at zero rate).
    pub fn force(&self, x: f64) -> f64 {
        self.element_force(0, x)
    }

    /// Strut stiffness df̄/dx̄ (for a model file, its first element's at zero rate).
    #[inline]
    pub fn stiffness(&self, x: f64) -> f64 {
        self.element_stiffness(0, x)
    }

    /// f̄ of element `element` (the same for every strut; a model file's own per element), one
    /// match for the inner loops.
    #[inline]
    fn element_force(&self, element: usize, x: f64) -> f64 {
        match self {
            StrutLaw::Cubic { gamma } => gamma * x * x * x,
            StrutLaw::Exact(strut) => strut.force(x),
            StrutLaw::Linear => x,
            StrutLaw::Duffing { k1, k3 } => x * (k1 + k3 * x * x),
            StrutLaw::File(law) => law.force(element, x),
        }
    }

    /// df̄/dx̄ of element `element`, as [`StrutLaw::element_force`].
    #[inline]
    fn element_stiffness(&self, element: usize, x: f64) -> f64 {
        match self {
            StrutLaw::Cubic { gamma } => 3.0 * gamma * x * x,
            StrutLaw::Exact(strut) => strut.stiffness(x),
            StrutLaw::Linear => 1.0,
            StrutLaw::Duffing { k1, k3 } => k1 + 3.0 * k3 * x * x,
            StrutLaw::File(law) => law.stiffness(element, x),
        }
    }
}

impl ForceLaw for StrutLaw {
    fn force(&self, element: usize, delta: f64) -> f64 {
        self.element_force(element, delta)
    }

    #[inline]
    fn stiffness(&self, element: usize, delta: f64) -> f64 {
        self.element_stiffness(element, delta)
    }

    fn depends_on_rate(&self) -> bool {
        matches!(self, StrutLaw::File(law) if law.depends_on_rate())
    }

    fn hysteresis(&self, element: usize) -> Option<periodic::hysteresis::Jenkins> {
        match self {
            StrutLaw::File(law) => law.hysteresis(element),
            _ => None,
        }
    }

    fn is_smooth(&self) -> bool {
        match self {
            StrutLaw::File(law) => law.is_smooth(),
            _ => true,
        }
    }

    fn force_rate(&self, element: usize, delta: f64, rate: f64) -> (f64, f64, f64) {
        match self {
            StrutLaw::File(law) => law.force_rate(element, delta, rate),
            _ => (
                StrutLaw::force(self, delta),
                StrutLaw::stiffness(self, delta),
                0.0,
            ),
        }
    }

    /// The law's formula chosen once for all struts.
    fn force_in_place(&self, values: &mut [f64]) {
        fn apply(values: &mut [f64], law: impl Fn(f64) -> f64) {
            for v in values {
                *v = law(*v);
            }
        }
        match self {
            StrutLaw::Linear => {}
            &StrutLaw::Cubic { gamma } => apply(values, |x| gamma * x * x * x),
            StrutLaw::Exact(strut) => apply(values, |x| strut.force(x)),
            &StrutLaw::Duffing { k1, k3 } => apply(values, |x| x * (k1 + k3 * x * x)),
            StrutLaw::File(law) => law.force_in_place(values),
        }
    }

    /// Every strut has the same law: one evaluation (every element of a model file's).
    fn stiffness_bound(&self, elements: usize, delta: f64) -> f64 {
        match self {
            StrutLaw::File(law) => law.stiffness_bound(elements, delta),
            _ => StrutLaw::stiffness(self, delta)
                .abs()
                .max(StrutLaw::stiffness(self, -delta).abs()),
        }
    }

    /// 3 for the cubic and Duffing laws, 1 for the linear one, none for the magnet law.
    fn degree(&self) -> Option<usize> {
        match self {
            StrutLaw::Cubic { .. } | StrutLaw::Duffing { .. } => Some(3),
            StrutLaw::Linear => Some(1),
            StrutLaw::Exact(_) => None,
            StrutLaw::File(law) => law.degree(),
        }
    }

    /// `cubic`, `exact`, `linear` or `duffing`.
    fn name(&self) -> &'static str {
        match self {
            StrutLaw::Cubic { .. } => "cubic",
            StrutLaw::Exact(_) => "exact",
            StrutLaw::Linear => "linear",
            StrutLaw::Duffing { .. } => "duffing",
            StrutLaw::File(law) => law.name(),
        }
    }

    fn shape(&self) -> LawShape {
        match self {
            StrutLaw::Linear => LawShape::Identity,
            StrutLaw::Cubic { .. } => LawShape::PureCubic,
            _ => LawShape::General,
        }
    }

    /// γ of the cubic law f̄ = γ x̄³ (Eq. 5); the other laws have none.
    fn gamma(&self) -> Option<f64> {
        match self {
            StrutLaw::Cubic { gamma } => Some(*gamma),
            _ => None,
        }
    }

    fn with_gamma(&self, gamma: f64) -> Self {
        match self {
            StrutLaw::Cubic { .. } => StrutLaw::Cubic { gamma },
            other => other.clone(),
        }
    }
}
