//! Checks of a [`Spec`] with one-line errors naming the key, the problem and what is allowed:
//! shapes against the DOFs, finite entries, symmetric matrices, a positive definite M (by
//! Cholesky), a positive semidefinite C, directions of the right length, the elements' parameters.

use super::elements::{ElementLaw, MonotoneSpline};
use super::spec::{ElementSpec, Spec};
use super::ModelFileError;
use crate::magnet::{MagnetGeometry, MagnetStrut};
use nalgebra::{DMatrix, SymmetricEigen};
use periodic::hysteresis::Jenkins;
#[cfg(doc)]
use periodic::polynomial_stiffness::PolynomialStiffness;

/// The highest power of s or ṡ in a polynomial element (and of their sum in a term).
pub const MAX_POWER: u32 = 9;

fn error(key: impl Into<String>, message: impl Into<String>) -> ModelFileError {
    ModelFileError {
        key: key.into(),
        message: message.into(),
    }
}

/// A finite `value` for `key`.
fn finite(key: &str, value: f64) -> Result<f64, ModelFileError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(error(
            key,
            format!("{value} is not allowed; must be finite"),
        ))
    }
}

/// `value` for `key`, finite and > 0 (or ≥ 0 with `zero_allowed`).
fn positive(key: &str, value: f64, zero_allowed: bool) -> Result<f64, ModelFileError> {
    finite(key, value)?;
    match (value > 0.0, value == 0.0 && zero_allowed) {
        (true, _) | (_, true) => Ok(value),
        _ if zero_allowed => Err(error(key, format!("{value}; must be >= 0"))),
        _ => Err(error(key, format!("{value}; must be > 0"))),
    }
}

/// A vector of `n` finite entries (one per DOF).
pub fn vector(key: &str, values: &[f64], n: usize) -> Result<Vec<f64>, ModelFileError> {
    if values.len() != n {
        return Err(error(
            key,
            format!("{} entries; must be {n}, one per DOF", values.len()),
        ));
    }
    for (i, v) in values.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *v)?;
    }
    Ok(values.to_vec())
}

/// An n × n matrix of finite entries, symmetric.
pub fn symmetric(key: &str, rows: &[Vec<f64>], n: usize) -> Result<DMatrix<f64>, ModelFileError> {
    if rows.len() != n {
        return Err(error(
            key,
            format!("{} rows; must be {n} (square, one per DOF)", rows.len()),
        ));
    }
    for (r, row) in rows.iter().enumerate() {
        if row.len() != n {
            return Err(error(
                format!("{key}[{r}]"),
                format!("{} entries; must be {n} (square, one per DOF)", row.len()),
            ));
        }
        for (c, v) in row.iter().enumerate() {
            finite(&format!("{key}[{r}][{c}]"), *v)?;
        }
    }
    let m = DMatrix::from_fn(n, n, |r, c| rows[r][c]);
    for r in 0..n {
        for c in r + 1..n {
            let (a, b) = (m[(r, c)], m[(c, r)]);
            if (a - b).abs() > 1e-12 * a.abs().max(b.abs()) {
                return Err(error(
                    key,
                    format!("not symmetric (entry [{r}][{c}] = {a}, [{c}][{r}] = {b}); must equal its transpose"),
                ));
            }
        }
    }
    Ok(m)
}

/// A symmetric positive definite mass matrix, full or diagonal, with its Cholesky factor L
/// (M = L Lᵀ).
pub fn mass(rows: &[Vec<f64>], n: usize) -> Result<(DMatrix<f64>, DMatrix<f64>), ModelFileError> {
    let m = symmetric("mass", rows, n)?;
    let root = m
        .clone()
        .cholesky()
        .ok_or_else(|| error("mass", "not positive definite"))?
        .unpack();
    Ok((m, root))
}

/// A damping matrix: symmetric and positive semidefinite (eigenvalues ≥ −1e-12 of the largest
/// entry).
pub fn damping(rows: &[Vec<f64>], n: usize) -> Result<DMatrix<f64>, ModelFileError> {
    semidefinite(symmetric("damping", rows, n)?)
}

/// Rayleigh's C = αM + βK, α and β finite and ≥ 0, positive semidefinite.
pub fn rayleigh(
    [alpha, beta]: [f64; 2],
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ModelFileError> {
    positive("damping.rayleigh[0]", alpha, true)?;
    positive("damping.rayleigh[1]", beta, true)?;
    semidefinite(mass * alpha + stiffness * beta)
}

/// `c` when it is positive semidefinite (eigenvalues ≥ −1e-12 of its largest entry), as the
/// damping.
fn semidefinite(c: DMatrix<f64>) -> Result<DMatrix<f64>, ModelFileError> {
    let scale = c.amax();
    let lowest = SymmetricEigen::new(c.clone())
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if lowest < -1e-12 * scale {
        return Err(error(
            "damping",
            format!("not positive semidefinite (eigenvalue {lowest:.6e}); negative damping is not allowed"),
        ));
    }
    Ok(c)
}

/// C = M Φ diag(2ζ_r ω_r) Φᵀ M from modal damping ratios (ascending modes of K φ = ω² M φ, Φ
/// mass-normalised), through the Cholesky factor `root` of M (M = L Lᵀ): the modes are
/// φ = L⁻ᵀ v for the eigenvectors v of L⁻¹ K L⁻ᵀ, so C = L V diag(2ζ_r ω_r) Vᵀ Lᵀ.
pub fn modal_damping(
    ratios: &[f64],
    root: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ModelFileError> {
    let n = root.nrows();
    let ratios = vector("modal_damping", ratios, n)?;
    for (r, z) in ratios.iter().enumerate() {
        positive(&format!("modal_damping[{r}]"), *z, true)?;
    }
    let inverse_root = root
        .solve_lower_triangular(&DMatrix::identity(n, n))
        .expect("a Cholesky factor has a positive diagonal");
    let eigen = SymmetricEigen::new(&inverse_root * stiffness * inverse_root.transpose());
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|a, b| eigen.eigenvalues[*a].total_cmp(&eigen.eigenvalues[*b]));
    let scale = stiffness.amax().max(f64::MIN_POSITIVE);
    let mut modal = DMatrix::zeros(n, n);
    for (r, &mode) in order.iter().enumerate() {
        let lambda = eigen.eigenvalues[mode];
        if lambda < -1e-12 * scale {
            return Err(error(
                "modal_damping",
                format!("mode {r} has ω² = {lambda:.6e} < 0 (stiffness not positive semidefinite); modal damping needs real frequencies"),
            ));
        }
        let v = eigen.eigenvectors.column(mode);
        modal += (2.0 * ratios[r] * lambda.max(0.0).sqrt()) * v * v.transpose();
    }
    Ok(root * modal * root.transpose())
}

/// A direction of `n` finite entries, not all zero.
fn direction(key: &str, values: &[f64], n: usize) -> Result<Vec<f64>, ModelFileError> {
    let w = vector(key, values, n)?;
    if w.iter().all(|v| *v == 0.0) {
        return Err(error(key, "all zero; must be a nonzero vector"));
    }
    Ok(w)
}

/// The power of a coefficient key ("3").
fn power_key(key: &str, text: &str) -> Result<u32, ModelFileError> {
    match text.trim().parse::<u32>() {
        Ok(p) if (1..=MAX_POWER).contains(&p) => Ok(p),
        _ => Err(error(
            key,
            format!("key \"{text}\" is not a power; must be a whole number 1..={MAX_POWER}"),
        )),
    }
}

/// A validated element: a law along a direction, or a polynomial force of all DOFs.
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// The direction w and the law f(w·u, w·u̇).
    Direction(Vec<f64>, ElementLaw),
    /// The exponents p and coefficients E of f(u) = Eᵀ z ([`PolynomialStiffness`]).
    Polynomial(Vec<Vec<u32>>, Vec<Vec<f64>>),
}

/// A `polynomial_stiffness` (keys `key("exponents")`, `key("coefficients")`): as many rows of
/// coefficients as of exponents, each of n entries; exponents whole numbers 0..=[`MAX_POWER`],
/// each term's total degree 1..=[`MAX_POWER`]; coefficients finite, one of them nonzero.
fn polynomial_stiffness(
    key: &dyn Fn(&str) -> String,
    exponents: &[Vec<f64>],
    coefficients: &[Vec<f64>],
    n: usize,
) -> Result<Element, ModelFileError> {
    if exponents.is_empty() {
        return Err(error(key("exponents"), "no terms; give at least one row"));
    }
    if coefficients.len() != exponents.len() {
        return Err(error(
            key("coefficients"),
            format!(
                "{} rows; must be {}, one per row of exponents",
                coefficients.len(),
                exponents.len()
            ),
        ));
    }
    let mut powers = Vec::with_capacity(exponents.len());
    for (j, (p, e)) in exponents.iter().zip(coefficients).enumerate() {
        vector(&key(&format!("coefficients[{j}]")), e, n)?;
        if p.len() != n {
            return Err(error(
                key(&format!("exponents[{j}]")),
                format!("{} entries; must be {n}, one per DOF", p.len()),
            ));
        }
        let row = p
            .iter()
            .enumerate()
            .map(
                |(i, &x)| match x.fract() == 0.0 && (0.0..=MAX_POWER as f64).contains(&x) {
                    true => Ok(x as u32),
                    false => Err(error(
                        key(&format!("exponents[{j}][{i}]")),
                        format!("{x} is not allowed; must be a whole number 0..={MAX_POWER}"),
                    )),
                },
            )
            .collect::<Result<Vec<u32>, _>>()?;
        let total: u32 = row.iter().sum();
        if !(1..=MAX_POWER).contains(&total) {
            return Err(error(
                key(&format!("exponents[{j}]")),
                format!("total degree {total}; must be 1..={MAX_POWER}"),
            ));
        }
        powers.push(row);
    }
    if coefficients.iter().flatten().all(|c| *c == 0.0) {
        return Err(error(
            key("coefficients"),
            "all zero; give at least one nonzero coefficient",
        ));
    }
    Ok(Element::Polynomial(powers, coefficients.to_vec()))
}

/// Element `index` (key `nonlinear[index]`): its law and direction, or a polynomial force of all
/// DOFs.
pub fn element(index: usize, spec: &ElementSpec, n: usize) -> Result<Element, ModelFileError> {
    let key = |field: &str| format!("nonlinear[{index}].{field}");
    let law = match spec {
        ElementSpec::PolynomialStiffness {
            exponents,
            coefficients,
        } => return polynomial_stiffness(&key, exponents, coefficients, n),
        ElementSpec::Polynomial {
            coefficients,
            terms,
            ..
        } => {
            let mut all = Vec::new();
            for (text, c) in coefficients {
                let p = power_key(&key("coefficients"), text)?;
                all.push((p, 0, finite(&key(&format!("coefficients.{text}")), *c)?));
            }
            for (t, term) in terms.iter().enumerate() {
                let total = term.s + term.rate;
                if !(1..=MAX_POWER).contains(&total) {
                    return Err(error(
                        key(&format!("terms[{t}]")),
                        format!("s + rate = {total}; must be 1..={MAX_POWER}"),
                    ));
                }
                let c = finite(&key(&format!("terms[{t}].coefficient")), term.coefficient)?;
                all.push((term.s, term.rate, c));
            }
            if all.iter().all(|t| t.2 == 0.0) {
                return Err(error(
                    key("coefficients"),
                    "no nonzero coefficient or term; give at least one",
                ));
            }
            ElementLaw::Polynomial(all)
        }
        ElementSpec::Magnet { g, h, l, alpha, .. } => {
            let geometry = MagnetGeometry {
                g: positive(&key("g"), *g, false)?,
                h: positive(&key("h"), *h, false)?,
                l: positive(&key("l"), *l, false)?,
            };
            let alpha = match alpha {
                Some(a) => positive(&key("alpha"), *a, true)?,
                None => geometry.alpha_qzs(),
            };
            ElementLaw::Magnet(MagnetStrut { geometry, alpha })
        }
        ElementSpec::Table {
            deflection, force, ..
        } => {
            if deflection.len() < 2 {
                return Err(error(
                    key("deflection"),
                    format!("{} points; must be >= 2", deflection.len()),
                ));
            }
            if force.len() != deflection.len() {
                return Err(error(
                    key("force"),
                    format!(
                        "{} entries; must be {}, one per deflection",
                        force.len(),
                        deflection.len()
                    ),
                ));
            }
            for (i, (x, f)) in deflection.iter().zip(force).enumerate() {
                finite(&key(&format!("deflection[{i}]")), *x)?;
                finite(&key(&format!("force[{i}]")), *f)?;
            }
            if let Some(i) = deflection.windows(2).position(|w| w[1] <= w[0]) {
                return Err(error(
                    key("deflection"),
                    format!(
                        "not increasing at [{}] = {} after {}; must be strictly increasing",
                        i + 1,
                        deflection[i + 1],
                        deflection[i]
                    ),
                ));
            }
            ElementLaw::Table(MonotoneSpline::new(deflection.clone(), force.clone()))
        }
        ElementSpec::Gap {
            stiffness,
            clearance,
            smoothing,
            ..
        } => ElementLaw::Gap {
            stiffness: positive(&key("stiffness"), *stiffness, false)?,
            clearance: positive(&key("clearance"), *clearance, true)?,
            smoothing: positive(&key("smoothing"), *smoothing, false)?,
        },
        ElementSpec::UnilateralSpring { stiffness, gap, .. } => ElementLaw::UnilateralSpring {
            stiffness: positive(&key("stiffness"), *stiffness, false)?,
            gap: finite(&key("gap"), *gap)?,
        },
        ElementSpec::TanhFriction {
            friction_limit_force,
            eps,
            ..
        } => ElementLaw::TanhFriction {
            limit: positive(&key("friction_limit_force"), *friction_limit_force, false)?,
            eps: positive(&key("eps"), *eps, false)?,
        },
        ElementSpec::ElasticDryFriction {
            stiffness,
            friction_limit_force,
            ..
        } => ElementLaw::ElasticDryFriction(Jenkins {
            stiffness: positive(&key("stiffness"), *stiffness, false)?,
            limit: positive(&key("friction_limit_force"), *friction_limit_force, false)?,
        }),
    };
    let w = direction(&key("direction"), spec.direction().unwrap_or_default(), n)?;
    Ok(Element::Direction(w, law))
}

/// The DOF names: at least one, none empty, no two alike.
pub fn dofs(spec: &Spec) -> Result<usize, ModelFileError> {
    if spec.dofs.is_empty() {
        return Err(error("dofs", "empty; must name at least one DOF"));
    }
    for (i, name) in spec.dofs.iter().enumerate() {
        if name.trim().is_empty() {
            return Err(error(format!("dofs[{i}]"), "empty; must be a name"));
        }
        if spec.dofs[..i].contains(name) {
            return Err(error(
                format!("dofs[{i}]"),
                format!("\"{name}\" appears twice; names must differ"),
            ));
        }
    }
    Ok(spec.dofs.len())
}
