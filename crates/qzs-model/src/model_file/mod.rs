//! Model files: any N-DOF forced oscillator M ü + C u̇ + K u + Σ_e w_e f_e(w_e·u, w_e·u̇) =
//! f_ex(t) (a force of any harmonics, or a moving base), written in TOML (or JSON with the same keys), validated with one-line errors and
//! built into a [`SecondOrderSystem`] (docs/models.md):
//!
//! - [`spec`]: the serde form (`deny_unknown_fields`).
//! - [`elements`]: the element laws (polynomial in s and ṡ, magnet, table, gap, unilateral spring,
//!   tanh friction) as one [`periodic::law::ForceLaw`]; a `polynomial_stiffness` is a force of
//!   all DOFs instead ([`PolynomialStiffness`]).
//! - [`validate`]: the checks of every key.
//! - [`forcing`]: `[forcing]`, `[base]` and `[[output]]`: the excitation and the reported
//!   combinations.
//! - [`build`]: the system, M, K and C as its linear part.
//! - [`matrix_file`]: matrices given as `.npy` or Matrix Market files.
//! - [`settings`]: `--set KEY=VALUE`, a numeric value replaced at its TOML path.

pub mod build;
pub mod elements;
pub mod forcing;
pub mod matrix_file;
pub mod spec;
pub mod validate;

pub mod settings;

use elements::FileLaw;
use periodic::layout::HarmonicLayout;
use periodic::polynomial_stiffness::PolynomialStiffness;
use periodic::system::SecondOrderSystem;
pub use settings::Setting;
use spec::Spec;
use std::path::Path;

/// Why a model file was refused: the key and the problem with what is allowed, on one line (e.g.
/// `mass: not symmetric (entry [0][1] = 0.2, [1][0] = 0.1); must equal its transpose`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct ModelFileError {
    /// The offending key, e.g. `nonlinear[1].direction`.
    pub key: String,
    /// What was wrong and what is allowed.
    pub message: String,
}

/// A validated model file and its system.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFile {
    spec: Box<Spec>,
    system: SecondOrderSystem<FileLaw>,
    settings: Vec<Setting>,
}

impl ModelFile {
    /// Reads a model file: TOML, or JSON when the name ends in `.json`.
    ///
    /// # Errors
    /// [`ModelFileError`] naming the file when it cannot be read, else as
    /// [`ModelFile::from_toml_str`] / [`ModelFile::from_json_str`].
    pub fn from_path(path: &Path) -> Result<ModelFile, ModelFileError> {
        Self::from_path_with(path, &[])
    }

    /// Reads a model file with `settings` applied ([`settings`]): each replaces a numeric value
    /// at its TOML path before the file is validated.
    ///
    /// # Errors
    /// As [`ModelFile::from_path`]; a setting whose path the file does not have, or whose value
    /// there is not a number ([`settings::apply`]).
    pub fn from_path_with(path: &Path, settings: &[Setting]) -> Result<ModelFile, ModelFileError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ModelFileError {
            key: source.clone(),
            message: format!("cannot read: {e}"),
        })?;
        let json = path.extension().and_then(|e| e.to_str()) == Some("json");
        let dir = path.parent().unwrap_or(Path::new(""));
        let spec = |text: &str| match json {
            true => json_spec(text, &source),
            false => toml_spec(text, &source),
        };
        let read = |text: &str| Self::from_spec_in(spec(text)?, dir);
        if settings.is_empty() {
            return read(&text);
        }
        let parsed = match json {
            true => serde_json::from_str::<serde_json::Value>(&text).ok(),
            false => toml::from_str::<serde_json::Value>(&text).ok(),
        };
        // A text that does not parse: its reader says where.
        let Some(value) = parsed else {
            return read(&text);
        };
        Self::from_value_with(value, settings, &source, dir)
    }

    /// Parses and validates JSON text (as [`ModelFile::from_json_str`]) with `settings` applied
    /// before it is validated (as [`ModelFile::from_path_with`]).
    ///
    /// # Errors
    /// As [`ModelFile::from_json_str`] and [`settings::apply`].
    pub fn from_json_str_with(
        text: &str,
        source: &str,
        settings: &[Setting],
    ) -> Result<ModelFile, ModelFileError> {
        match serde_json::from_str::<serde_json::Value>(text) {
            Ok(value) if !settings.is_empty() => {
                Self::from_value_with(value, settings, source, Path::new(""))
            }
            // No settings, or a text that does not parse: its reader says where.
            _ => Self::from_json_str(text, source),
        }
    }

    /// The model of the value tree `value` with `settings` applied, matrix files relative to
    /// `dir`; the settings are recorded.
    fn from_value_with(
        mut value: serde_json::Value,
        settings: &[Setting],
        source: &str,
        dir: &Path,
    ) -> Result<ModelFile, ModelFileError> {
        settings::apply(&mut value, settings)?;
        let mut model = Self::from_spec_in(json_spec(&value.to_string(), source)?, dir)?;
        model.settings = settings.to_vec();
        Ok(model)
    }

    /// Parses and validates TOML text; `source` names it in syntax errors.
    ///
    /// # Errors
    /// A syntax error (`source: line L: …`), an unknown or missing key, or a value outside its
    /// domain ([`build::system`]).
    pub fn from_toml_str(text: &str, source: &str) -> Result<ModelFile, ModelFileError> {
        Self::from_spec(toml_spec(text, source)?)
    }

    /// Parses and validates JSON text with the keys of the TOML form (a Python dict); `source`
    /// names it in syntax errors.
    ///
    /// # Errors
    /// As [`ModelFile::from_toml_str`].
    pub fn from_json_str(text: &str, source: &str) -> Result<ModelFile, ModelFileError> {
        Self::from_spec(json_spec(text, source)?)
    }

    /// Validates a parsed spec and builds its system; matrix files are relative to the working
    /// directory.
    ///
    /// # Errors
    /// As [`build::system`].
    pub fn from_spec(spec: Spec) -> Result<ModelFile, ModelFileError> {
        Self::from_spec_in(spec, Path::new(""))
    }

    /// As [`ModelFile::from_spec`], with matrix files relative to `dir` (the model file's folder).
    ///
    /// # Errors
    /// As [`build::system`].
    pub fn from_spec_in(spec: Spec, dir: &Path) -> Result<ModelFile, ModelFileError> {
        let system = build::system(&spec, dir)?;
        Ok(ModelFile {
            spec: Box::new(spec),
            system,
            settings: Vec::new(),
        })
    }

    /// The spec as written, with the settings applied.
    pub fn spec(&self) -> &Spec {
        &self.spec
    }

    /// The settings applied to the file as read ([`ModelFile::from_path_with`]).
    pub fn settings(&self) -> &[Setting] {
        &self.settings
    }

    /// The system's name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The DOF names, in the order of the state.
    pub fn dof_names(&self) -> &[String] {
        &self.spec.dofs
    }

    /// The equations of motion (mass-normalised, [`build`]).
    pub fn system(&self) -> &SecondOrderSystem<FileLaw> {
        &self.system
    }

    /// The base motion and its influence vector r, for a base-excited model.
    pub fn base(&self) -> Option<(forcing::BaseMotion, &[f64])> {
        let base = self.spec.base.as_ref()?;
        base.motion().ok().map(|m| (m, base.influence.as_slice()))
    }

    /// Whether the file has a `[forcing]` or a `[base]`: a forced response needs one, its
    /// nonlinear modes do not.
    pub fn is_forced(&self) -> bool {
        self.spec.forcing.is_some() || self.spec.base.is_some()
    }

    /// The `[[output]]` combinations, in the order of the file.
    pub fn outputs(&self) -> &[spec::OutputSpec] {
        &self.spec.output
    }

    /// Checks that a balance over `layout` holds every forcing term: an even harmonic or the
    /// static load needs the even harmonics, a harmonic above H a higher H.
    ///
    /// # Errors
    /// The key of the first term outside the layout ([`forcing::key_of`]).
    pub fn check_layout(&self, layout: HarmonicLayout) -> Result<(), ModelFileError> {
        let Some(c) = self.system.forcing.missing_in(layout) else {
            return Ok(());
        };
        let what = match c.order() {
            0 => "the static load".to_string(),
            k => format!("harmonic {k}"),
        };
        let message = if layout.odd_only && c.order() % 2 == 0 {
            format!("{what} is even and the harmonics are odd only; use --even")
        } else {
            format!(
                "{what} is above H = {}; use --harmonics {} or more",
                layout.max_harmonic,
                c.order()
            )
        };
        Err(ModelFileError {
            key: forcing::key_of(self.spec.forcing.as_ref(), c),
            message,
        })
    }

    /// Whether every element is odd, so that odd harmonics suffice
    /// ([`elements::ElementLaw::is_odd`], [`PolynomialStiffness::is_odd`]).
    pub fn is_odd(&self) -> bool {
        let polynomial = self.system.polynomial.as_deref();
        self.system.law.is_odd() && polynomial.is_none_or(PolynomialStiffness::is_odd)
    }

    /// Whether an element depends on the rate (nonlinear or non-diagonal damping): then stability
    /// is by shooting only.
    pub fn depends_on_rate(&self) -> bool {
        periodic::law::ForceLaw::depends_on_rate(&self.system.law)
    }

    /// Whether an element is hysteretic (elastic dry friction): no time integration holds it.
    pub fn is_hysteretic(&self) -> bool {
        periodic::law::ForceLaw::is_hysteretic(&self.system.law, self.system.elements())
    }
}

/// A TOML error as `source: line L: message` on one line.
fn syntax(text: &str, source: &str, e: &toml::de::Error) -> ModelFileError {
    let line = e
        .span()
        .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
    ModelFileError {
        key: source.into(),
        message: match line {
            Some(line) => format!("line {line}: {}", one_line(e.message())),
            None => one_line(e.message()),
        },
    }
}

/// A deserialization message in the file's terms: a key of several forms names them.
fn forms(message: String) -> String {
    if message.contains("untagged enum DampingSpec") {
        "must be a matrix (one row of n numbers per DOF), { file = \"C.npy\" } (.npy or .mtx) or { rayleigh = [α, β] } with α, β ≥ 0 (C = αM + βK)".into()
    } else if message.contains("untagged enum MatrixSpec") {
        "must be a matrix (one row of n numbers per DOF) or { file = \"M.npy\" } (.npy or .mtx, relative to the model file)".into()
    } else {
        message
    }
}

/// A message on one line.
fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The spec of TOML text; `source` names it in syntax errors.
fn toml_spec(text: &str, source: &str) -> Result<Spec, ModelFileError> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| syntax(text, source, &e))?;
    let spec: Spec = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        match path.as_str() {
            "." | "?" => syntax(text, source, &inner),
            _ => ModelFileError {
                key: path,
                message: forms(one_line(inner.message())),
            },
        }
    })?;
    Ok(spec)
}

/// The spec of JSON text; `source` names it in syntax errors.
fn json_spec(text: &str, source: &str) -> Result<Spec, ModelFileError> {
    // serde would read a struct from an array too, field by field: a model is an object.
    if text.trim_start().chars().next().is_some_and(|c| c != '{') {
        return Err(ModelFileError {
            key: source.into(),
            message: "malformed JSON: expected a JSON object ({ \"key\": value, … })".into(),
        });
    }
    let deserializer = &mut serde_json::Deserializer::from_str(text);
    let spec: Spec = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let message = forms(crate::params::plain_json_message(
            &e.into_inner().to_string(),
        ));
        match path.as_str() {
            "." | "?" => ModelFileError {
                key: source.into(),
                message: format!("malformed JSON: {message}"),
            },
            _ => ModelFileError { key: path, message },
        }
    })?;
    Ok(spec)
}
