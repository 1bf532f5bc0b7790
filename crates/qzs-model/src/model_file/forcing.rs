//! The excitation keys of a model file: `[forcing]` (f_ex = Ω^p [F_0 + Σ_k (F_k^c cos kΩt +
//! F_k^s sin kΩt)]), `[base]` (a moving base y(t) with the coordinates relative to it, so that
//! f_ex = −M r ÿ), and `[[output]]` (a linear combination of the DOFs reported like one); their
//! serde form, their checks with one-line errors, and the physical [`Forcing`] they give.

use super::spec::{BaseSpec, ForcingSpec, OutputSpec};
use super::validate::vector;
use super::ModelFileError;
use nalgebra::{DMatrix, DVector};
use periodic::forcing::{Forcing, ForcingTerm};
use periodic::layout::Coefficient;

/// A validated `[base]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BaseMotion {
    /// y = Y cos Ωt.
    Displacement(f64),
    /// ÿ = A cos Ωt, i.e. y = −(A/Ω²) cos Ωt.
    Acceleration(f64),
}

impl BaseMotion {
    /// The cos Ωt coefficient of y at Ω: Y, or −A/Ω².
    pub fn cos_at(self, omega: f64) -> f64 {
        match self {
            BaseMotion::Displacement(y) => y,
            BaseMotion::Acceleration(a) => -a / (omega * omega),
        }
    }
}

impl BaseSpec {
    /// The base motion, checked: one of `displacement`, `acceleration`, finite and nonzero.
    ///
    /// # Errors
    /// Both or neither given, or a value that is not finite or is zero.
    pub fn motion(&self) -> Result<BaseMotion, ModelFileError> {
        let (key, value, motion): (_, f64, fn(f64) -> BaseMotion) =
            match (self.displacement, self.acceleration) {
                (Some(y), None) => ("base.displacement", y, BaseMotion::Displacement),
                (None, Some(a)) => ("base.acceleration", a, BaseMotion::Acceleration),
                (Some(_), Some(_)) => {
                    return Err(error(
                        "base.displacement, base.acceleration",
                        "both given; give one of them",
                    ))
                }
                (None, None) => {
                    return Err(error(
                        "base",
                        "no motion; give displacement = Y (y = Y cos Ωt) or acceleration = A (ÿ = A cos Ωt)",
                    ))
                }
            };
        if !value.is_finite() || value == 0.0 {
            return Err(error(
                key,
                format!("{value} is not allowed; must be finite and nonzero"),
            ));
        }
        Ok(motion(value))
    }
}

fn error(key: impl Into<String>, message: impl Into<String>) -> ModelFileError {
    ModelFileError {
        key: key.into(),
        message: message.into(),
    }
}

/// The physical forcing of `[forcing]` or `[base]` (at most one of them) for the mass matrix
/// `mass`; zero without either (an unforced model: its nonlinear modes only).
///
/// # Errors
/// Both given; a vector of the wrong length or with an entry not finite; a harmonic
/// k = 0 or given twice, or with neither `cos` nor `sin`; `omega_power` above
/// [`super::spec::MAX_OMEGA_POWER`]; a forcing that is zero everywhere; a `[base]` as [`BaseSpec::motion`].
pub fn physical(
    forcing: Option<&ForcingSpec>,
    base: Option<&BaseSpec>,
    mass: &DMatrix<f64>,
) -> Result<Forcing, ModelFileError> {
    match (forcing, base) {
        (Some(_), Some(_)) => Err(error(
            "forcing, base",
            "both given; give one (a base-excited model's forcing is −M r ÿ)",
        )),
        (None, None) => Ok(Forcing::cosine(vec![0.0; mass.nrows()])),
        (Some(spec), None) => written(spec, mass.nrows()),
        (None, Some(spec)) => base_forcing(spec, mass),
    }
}

/// f_ex = −M r ÿ of a base motion: M r Y Ω² cos Ωt (p = 2) or −M r A cos Ωt (p = 0).
fn base_forcing(spec: &BaseSpec, mass: &DMatrix<f64>) -> Result<Forcing, ModelFileError> {
    let influence = vector("base.influence", &spec.influence, mass.nrows())?;
    if influence.iter().all(|r| *r == 0.0) {
        return Err(error(
            "base.influence",
            "all zero; the base would move no DOF (give r_d = 1 for a DOF on the base)",
        ));
    }
    let (amplitude, omega_power) = match spec.motion()? {
        BaseMotion::Displacement(y) => (y, 2),
        BaseMotion::Acceleration(a) => (-a, 0),
    };
    let per_eta = (mass * DVector::from_vec(influence) * amplitude)
        .iter()
        .copied()
        .collect();
    Ok(Forcing {
        terms: vec![ForcingTerm {
            coefficient: Coefficient::Cos(1),
            per_eta,
        }],
        omega_power,
    })
}

/// The terms of `[forcing]` as written.
fn written(spec: &ForcingSpec, n: usize) -> Result<Forcing, ModelFileError> {
    let mut terms = Vec::new();
    let mut push = |key: &str, values: &Option<Vec<f64>>, coefficient| {
        if let Some(values) = values {
            terms.push(ForcingTerm {
                coefficient,
                per_eta: vector(key, values, n)?,
            });
        }
        Ok::<_, ModelFileError>(())
    };
    push("forcing.static", &spec.static_load, Coefficient::Constant)?;
    push("forcing.cos", &spec.cos, Coefficient::Cos(1))?;
    push("forcing.sin", &spec.sin, Coefficient::Sin(1))?;
    for (i, h) in spec.harmonic.iter().enumerate() {
        let key = format!("forcing.harmonic[{i}]");
        let first = spec.harmonic.iter().position(|o| o.k == h.k);
        let repeated = h.k == 1 && (spec.cos.is_some() || spec.sin.is_some());
        if h.k == 0 {
            return Err(error(
                format!("{key}.k"),
                "0 is not allowed; must be >= 1 (the static load is `static`)",
            ));
        }
        if first != Some(i) || repeated {
            return Err(error(
                format!("{key}.k"),
                format!("harmonic {} given twice; give each harmonic once", h.k),
            ));
        }
        if h.cos.is_none() && h.sin.is_none() {
            return Err(error(key, "neither cos nor sin; give one of them or both"));
        }
        push(&format!("{key}.cos"), &h.cos, Coefficient::Cos(h.k))?;
        push(&format!("{key}.sin"), &h.sin, Coefficient::Sin(h.k))?;
    }
    let omega_power = spec.omega_power.unwrap_or(0);
    if omega_power > super::spec::MAX_OMEGA_POWER {
        return Err(error(
            "forcing.omega_power",
            format!(
                "{omega_power} is not allowed; must be 0 to {}",
                super::spec::MAX_OMEGA_POWER
            ),
        ));
    }
    if terms.iter().all(|t| t.per_eta.iter().all(|f| *f == 0.0)) {
        return Err(error(
            "forcing",
            "all zero; the response would be zero (give a nonzero amplitude)",
        ));
    }
    Ok(Forcing {
        terms,
        omega_power: omega_power as i32,
    })
}

/// The key of the forcing term that drives `coefficient` (as [`physical`] names them).
pub fn key_of(spec: Option<&ForcingSpec>, coefficient: Coefficient) -> String {
    let harmonic = |k: usize, part: &str| {
        spec.and_then(|s| s.harmonic.iter().position(|h| h.k == k))
            .map_or(format!("forcing.{part}"), |i| {
                format!("forcing.harmonic[{i}].k")
            })
    };
    match coefficient {
        Coefficient::Constant => "forcing.static".into(),
        Coefficient::Cos(1) => "forcing.cos".into(),
        Coefficient::Sin(1) => "forcing.sin".into(),
        Coefficient::Cos(k) => harmonic(k, "cos"),
        Coefficient::Sin(k) => harmonic(k, "sin"),
    }
}

/// The checked outputs: each name new (no DOF's, no earlier output's), its weights one per DOF
/// and finite.
///
/// # Errors
/// The first output that breaks a rule, naming `output[i].name` or `output[i].weights`.
pub fn outputs(outputs: &[OutputSpec], dofs: &[String]) -> Result<(), ModelFileError> {
    for (i, output) in outputs.iter().enumerate() {
        let key = format!("output[{i}]");
        if dofs.contains(&output.name) {
            return Err(error(
                format!("{key}.name"),
                format!(
                    "`{}` is a DOF's name; give the output a name of its own",
                    output.name
                ),
            ));
        }
        if outputs[..i].iter().any(|o| o.name == output.name) {
            return Err(error(
                format!("{key}.name"),
                format!(
                    "`{}` given twice; give each output a name of its own",
                    output.name
                ),
            ));
        }
        vector(&format!("{key}.weights"), &output.weights, dofs.len())?;
    }
    Ok(())
}
