//! A validated [`Spec`] as a [`SecondOrderSystem`]: M ü + C u̇ + K u + Σ_e w_e f_e(w_e·u, w_e·u̇)
//! = f_ex(t) in the mass-normalised form of [`SecondOrderSystem::from_matrices`]: K and C (written,
//! Rayleigh's or modal) are the linear part K̄ = M⁻¹K, C̄ = M⁻¹C (a diagonal C with a diagonal M
//! the damping ratios ζ_d = C_dd/(2M_dd) instead), the nonlinear elements the rows of J (every
//! `polynomial_stiffness` one DOF force f(u) = Eᵀ z, their terms summed, held as D f), and
//! f_ex of `[forcing]` or `[base]` ([`forcing::physical`]) is M⁻¹f_ex.

use super::elements::FileLaw;
use super::forcing;
use super::matrix_file;
use super::spec::{DampingSpec, Spec};
use super::validate::{self, Element};
use super::ModelFileError;
use nalgebra::DMatrix;
use periodic::polynomial_stiffness::PolynomialStiffness;
use periodic::system::SecondOrderSystem;
use std::path::Path;

/// Validates `spec` ([`validate`]) and builds its system; matrix files are read from `dir`.
///
/// # Errors
/// The first key outside its domain ([`ModelFileError`]).
pub fn system(spec: &Spec, dir: &Path) -> Result<SecondOrderSystem<FileLaw>, ModelFileError> {
    let n = validate::dofs(spec)?;
    let (mass, root) = validate::mass(&matrix_file::rows("mass", &spec.mass, dir)?, n)?;
    let stiffness = match &spec.stiffness {
        Some(matrix) => validate::symmetric(
            "stiffness",
            &matrix_file::rows("stiffness", matrix, dir)?,
            n,
        )?,
        None => DMatrix::zeros(n, n),
    };
    let damping = match (&spec.damping, &spec.modal_damping) {
        (Some(_), Some(_)) => {
            return Err(ModelFileError {
                key: "damping, modal_damping".into(),
                message: "both given; give one of them".into(),
            })
        }
        (Some(DampingSpec::Matrix(matrix)), None) => {
            validate::damping(&matrix_file::rows("damping", matrix, dir)?, n)?
        }
        (Some(DampingSpec::Rayleigh { rayleigh }), None) => {
            validate::rayleigh(*rayleigh, &mass, &stiffness)?
        }
        (None, Some(ratios)) => validate::modal_damping(ratios, &root, &stiffness)?,
        (None, None) => DMatrix::zeros(n, n),
    };
    let forcing = forcing::physical(spec.forcing.as_ref(), spec.base.as_ref(), &mass)?;
    forcing::outputs(&spec.output, &spec.dofs)?;
    let (mut elements, mut exponents, mut coefficients) = (Vec::new(), Vec::new(), Vec::new());
    for (i, element) in spec.nonlinear.iter().enumerate() {
        match validate::element(i, element, n)? {
            Element::Direction(w, law) => elements.push((w, law)),
            Element::Polynomial(p, e) => {
                exponents.extend(p);
                coefficients.extend(e);
            }
        }
    }
    if elements.is_empty() && exponents.is_empty() && stiffness.iter().all(|k| *k == 0.0) {
        return Err(ModelFileError {
            key: "stiffness, nonlinear".into(),
            message: "no stiffness and no element; the system needs a restoring force".into(),
        });
    }
    let elongation = DMatrix::from_fn(elements.len(), n, |i, d| elements[i].0[d]);
    let law = FileLaw::new(elements.into_iter().map(|(_, law)| law).collect());
    let cos = forcing.cosine_amplitudes(1.0, 1.0, n);
    let mut system =
        SecondOrderSystem::from_matrices(&mass, &damping, &stiffness, elongation, &cos, law)
            .map_err(|e| ModelFileError {
                key: e.field,
                message: e.message,
            })?;
    system.forcing = forcing.mapped(|v| system.scaling.apply(v));
    if exponents.is_empty() {
        return Ok(system);
    }
    let polynomial = PolynomialStiffness::new(n, &exponents, &coefficients)
        .expect("validate::element checks the rows against the DOFs");
    system
        .with_polynomial_stiffness(&polynomial)
        .map_err(|e| ModelFileError {
            key: e.field,
            message: e.message,
        })
}
