//! A validated [`Spec`] as a [`SecondOrderSystem`]: M ü + C u̇ + K u + Σ_e w_e f_e(w_e·u, w_e·u̇)
//! = f_ex(t) in the mass-normalised form of [`SecondOrderSystem::from_physical`], f_ex of
//! `[forcing]` or `[base]` ([`forcing::physical`]) divided by M.
//!
//! The linear matrices become elements too, so that one element balance carries everything: a
//! symmetric A = K or C is the network Σ_{i<j} (−A_ij)(e_i − e_j)(e_i − e_j)ᵀ + Σ_i (Σ_j A_ij) e_i e_iᵀ,
//! i.e. an element c s (stiffness) or c ṡ (damping) along e_i − e_j with c = −A_ij and along e_i
//! with c = Σ_j A_ij (zero ones left out). A diagonal C stays the system's damping ratios
//! ζ_d = C_dd/(2M_dd) instead, which keeps the model free of rate terms (Hill's method and the
//! monodromy matrix apply).

use super::elements::{ElementLaw, FileLaw};
use super::forcing;
use super::spec::{DampingSpec, Spec};
use super::validate;
use super::ModelFileError;
use nalgebra::DMatrix;
use periodic::system::SecondOrderSystem;

/// The elements (direction, law) of the network of a symmetric matrix `a`; `rate` picks c ṡ
/// (damping) over c s (stiffness).
fn network(a: &DMatrix<f64>, rate: bool) -> Vec<(Vec<f64>, ElementLaw)> {
    let n = a.nrows();
    let law = |c: f64| ElementLaw::Polynomial(vec![if rate { (0, 1, c) } else { (1, 0, c) }]);
    let mut elements = Vec::new();
    for i in 0..n {
        let sum: f64 = a.row(i).iter().sum();
        if sum != 0.0 {
            let mut w = vec![0.0; n];
            w[i] = 1.0;
            elements.push((w, law(sum)));
        }
        for j in i + 1..n {
            if a[(i, j)] != 0.0 {
                let mut w = vec![0.0; n];
                (w[i], w[j]) = (1.0, -1.0);
                elements.push((w, law(-a[(i, j)])));
            }
        }
    }
    elements
}

fn is_diagonal(a: &DMatrix<f64>) -> bool {
    (0..a.nrows()).all(|r| (0..a.ncols()).all(|c| r == c || a[(r, c)] == 0.0))
}

/// Validates `spec` ([`validate`]) and builds its system.
///
/// # Errors
/// The first key outside its domain ([`ModelFileError`]).
pub fn system(spec: &Spec) -> Result<SecondOrderSystem<FileLaw>, ModelFileError> {
    let n = validate::dofs(spec)?;
    let masses = validate::mass(&spec.mass, n)?;
    let stiffness = match &spec.stiffness {
        Some(rows) => validate::symmetric("stiffness", rows, n)?,
        None => DMatrix::zeros(n, n),
    };
    let damping = match (&spec.damping, &spec.modal_damping) {
        (Some(_), Some(_)) => {
            return Err(ModelFileError {
                key: "damping, modal_damping".into(),
                message: "both given; give one of them".into(),
            })
        }
        (Some(DampingSpec::Matrix(rows)), None) => validate::damping(rows, n)?,
        (Some(DampingSpec::Rayleigh { rayleigh }), None) => {
            validate::rayleigh(*rayleigh, &masses, &stiffness)?
        }
        (None, Some(ratios)) => validate::modal_damping(ratios, &masses, &stiffness)?,
        (None, None) => DMatrix::zeros(n, n),
    };
    let forcing = forcing::physical(spec.forcing.as_ref(), spec.base.as_ref(), &masses)?;
    forcing::outputs(&spec.output, &spec.dofs)?;
    let mut elements = network(&stiffness, false);
    let diagonal_damping = if is_diagonal(&damping) {
        damping.diagonal().iter().copied().collect()
    } else {
        elements.extend(network(&damping, true));
        vec![0.0; n]
    };
    for (i, element) in spec.nonlinear.iter().enumerate() {
        elements.push(validate::element(i, element, n)?);
    }
    if elements.is_empty() {
        return Err(ModelFileError {
            key: "stiffness, nonlinear".into(),
            message: "no stiffness and no element; the system needs a restoring force".into(),
        });
    }
    let elongation = DMatrix::from_fn(elements.len(), n, |i, d| elements[i].0[d]);
    let law = FileLaw::new(elements.into_iter().map(|(_, law)| law).collect());
    let cos = forcing.cosine_amplitudes(1.0, 1.0, n);
    let mut system =
        SecondOrderSystem::from_physical(&masses, &diagonal_damping, elongation, &cos, law)
            .map_err(|e| ModelFileError {
                key: e.field,
                message: e.message,
            })?;
    system.forcing = forcing.divided_by(&masses);
    Ok(system)
}
