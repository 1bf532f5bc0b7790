//! Parameter sets (paper Tables 1-2), their validation, and the excitation derived from η and e
//! (docs/model.md §6).

use crate::hexapod::{HexapodGeometry, N};
use crate::strut::{MagnetGeometry, MagnetStrut, StrutLaw};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// An error in a parameter set: which field, and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ParamError {
    /// Dotted path of the offending field, e.g. `payload.mass_kg`.
    pub field: String,
    /// What was wrong and which range is allowed.
    pub message: String,
}

impl ParamError {
    /// An error for `field` with the explanation `message`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Which strut law the equations of motion use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawKind {
    /// The cubic fit f̄ = γ x̄³ (Eq. 5), the paper's.
    Cubic,
    /// The exact magnet law (Eq. 4).
    Exact,
    /// The linear counterpart f̄ = x̄ (magnets removed).
    Linear,
}

/// The strut: magnets, tuning and the cubic fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrutParams {
    /// Magnet dimensions ḡ, h̄, l̄.
    pub magnets: MagnetGeometry,
    /// Magnet coefficient α; `null` means α_QZS of Eq. 3.
    #[serde(default)]
    pub alpha: Option<f64>,
    /// Cubic coefficient γ; `null` means the least-squares fit over `gamma_fit_range`.
    #[serde(default)]
    pub gamma: Option<f64>,
    /// Range [lo, hi] of x̄ for the least-squares fit of γ (docs/model.md §3: [−1, 1]).
    pub gamma_fit_range: [f64; 2],
    /// The law used in the equations of motion.
    pub law: LawKind,
}

/// The payload: mass and nondimensional moments of inertia Ī = I/(m R²).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadParams {
    /// Mass m in kg (Table 1: 30). Enters only dimensional output.
    pub mass_kg: f64,
    /// Inner magnet radius R in mm (paper: 10), the length unit. Enters only dimensional output.
    pub magnet_radius_mm: f64,
    /// Ī_x, Ī_y, Ī_z (Table 1: 57.33, 57.33, 98).
    pub inertia: [f64; 3],
}

/// The excitation: all six components in phase (docs/model.md §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationParams {
    /// Force amplitude as a fraction η of the payload weight (paper: 0.01 and 0.1).
    pub eta: f64,
    /// Payload weight in force units, W̄ = m g/(2 k_v R): F̄_x0 = F̄_y0 = F̄_z0 = η W̄.
    /// Table 2 (60.773e-5 at η = 1 %) gives W̄ = 0.060773.
    pub weight: f64,
    /// Eccentricity e of the forces as a fraction of the radius of gyration about z (paper: 0.1);
    /// ē = e_ratio·√Ī_z and M̄_j0 = √2 F̄_0 ē / Ī_j.
    pub eccentricity_ratio: f64,
}

/// A complete parameter set, as stored in `data/*.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The strut.
    pub strut: StrutParams,
    /// The hexapod.
    pub hexapod: HexapodGeometry,
    /// The payload.
    pub payload: PayloadParams,
    /// The excitation.
    pub excitation: ExcitationParams,
    /// Damping ratios ζ_1..ζ_6 (Table 2: 0.1 for all).
    pub zeta: [f64; N],
}

/// The paper's parameter set, `data/paper.json` (Tables 1-2, ζ = 0.1, η = 1 %).
pub const PAPER_JSON: &str = include_str!("../../../data/paper.json");

/// Deserialises `text`; an error names the JSON field (`parameter file` for the whole text) and
/// says what was expected in the file's terms ([`plain_json_message`]).
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ParamError> {
    // serde would read a struct from an array too, field by field in order: a parameter file is
    // an object.
    let first = text.trim_start().chars().next();
    if first.is_some_and(|c| c != '{') {
        return Err(ParamError::new(
            "parameter file",
            "malformed JSON: expected a JSON object ({ \"key\": value, … })",
        ));
    }
    let deserializer = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let path = e.path().to_string();
        let message = plain_json_message(&e.into_inner().to_string());
        match path.as_str() {
            "." | "?" => ParamError::new("parameter file", format!("malformed JSON: {message}")),
            _ => ParamError::new(path, message),
        }
    })
}

/// A serde_json message in the words of the file, not of the Rust types behind it: "expected
/// struct StrutParams" becomes "expected a JSON object", "expected f64" "expected a number".
pub fn plain_json_message(message: &str) -> String {
    const NAMED: [(&str, &str); 3] = [
        ("expected struct ", "expected a JSON object"),
        ("expected map ", "expected a JSON object"),
        ("expected enum ", "expected one of the allowed names"),
    ];
    const PLAIN: [(&str, &str); 8] = [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected usize", "expected a whole number"),
        ("expected u64", "expected a whole number"),
        ("expected u32", "expected a whole number"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected u8", "expected a whole number"),
    ];
    let mut text = message.to_string();
    for (prefix, plain) in NAMED {
        while let Some(at) = text.find(prefix) {
            let rest = &text[at + prefix.len()..];
            let name_len = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            text = format!("{}{plain}{}", &text[..at], &rest[name_len..]);
        }
    }
    for (rust, plain) in PLAIN {
        text = text.replace(rust, plain);
    }
    text
}

fn check(field: &str, value: f64, ok: bool, allowed: &str) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("{value} is not allowed; must be {allowed}"),
        ))
    }
}

fn positive(field: &str, value: f64) -> Result<(), ParamError> {
    check(field, value, value > 0.0, "finite and > 0")
}

impl Params {
    /// The paper's parameters (Tables 1-2).
    pub fn paper() -> Self {
        Self::from_json(PAPER_JSON).expect("data/paper.json is valid")
    }

    /// Parses and validates a parameter set; errors name the field (`strut.magnets.g: ...`).
    pub fn from_json(text: &str) -> Result<Self, ParamError> {
        let params: Params = parse_json(text)?;
        params.validate()?;
        Ok(params)
    }

    /// Reads, parses and validates a parameter file.
    pub fn from_file(path: &Path) -> Result<Self, ParamError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            ParamError::new(path.display().to_string(), format!("cannot read: {e}"))
        })?;
        Self::from_json(&text)
    }

    /// Checks every field: finite, and in its physical range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let m = &self.strut.magnets;
        positive("strut.magnets.g", m.g)?;
        positive("strut.magnets.h", m.h)?;
        positive("strut.magnets.l", m.l)?;
        if let Some(alpha) = self.strut.alpha {
            check("strut.alpha", alpha, alpha >= 0.0, "finite and >= 0")?;
        }
        if let Some(gamma) = self.strut.gamma {
            positive("strut.gamma", gamma)?;
        }
        let [lo, hi] = self.strut.gamma_fit_range;
        check("strut.gamma_fit_range[0]", lo, true, "finite")?;
        check(
            "strut.gamma_fit_range[1]",
            hi,
            hi > lo,
            "finite and > gamma_fit_range[0]",
        )?;
        positive("hexapod.edge_length", self.hexapod.edge_length)?;
        check(
            "hexapod.plate_offset",
            self.hexapod.plate_offset,
            true,
            "finite",
        )?;
        positive("payload.mass_kg", self.payload.mass_kg)?;
        positive("payload.magnet_radius_mm", self.payload.magnet_radius_mm)?;
        for (j, &inertia) in self.payload.inertia.iter().enumerate() {
            positive(&format!("payload.inertia[{j}]"), inertia)?;
        }
        positive("excitation.eta", self.excitation.eta)?;
        positive("excitation.weight", self.excitation.weight)?;
        positive(
            "excitation.eccentricity_ratio",
            self.excitation.eccentricity_ratio,
        )?;
        for (j, &zeta) in self.zeta.iter().enumerate() {
            check(&format!("zeta[{j}]"), zeta, zeta >= 0.0, "finite and >= 0")?;
        }
        if self.strut.law != LawKind::Linear && self.gamma() <= 0.0 {
            return Err(ParamError::new(
                "strut.gamma",
                format!("the fitted cubic coefficient is {} ; it must be > 0 (check the magnets and alpha)", self.gamma()),
            ));
        }
        Ok(())
    }

    /// The strut with its magnet coefficient (α_QZS of Eq. 3 unless `strut.alpha` is set).
    pub fn magnet_strut(&self) -> MagnetStrut {
        let geometry = self.strut.magnets;
        MagnetStrut {
            geometry,
            alpha: self.strut.alpha.unwrap_or_else(|| geometry.alpha_qzs()),
        }
    }

    /// The cubic coefficient γ: the value set, else the least-squares fit (docs/model.md §3).
    pub fn gamma(&self) -> f64 {
        let [lo, hi] = self.strut.gamma_fit_range;
        self.strut
            .gamma
            .unwrap_or_else(|| self.magnet_strut().gamma_least_squares(lo, hi))
    }

    /// The strut law the equations of motion use.
    pub fn strut_law(&self) -> StrutLaw {
        match self.strut.law {
            LawKind::Cubic => StrutLaw::Cubic {
                gamma: self.gamma(),
            },
            LawKind::Exact => StrutLaw::Exact(self.magnet_strut()),
            LawKind::Linear => StrutLaw::Linear,
        }
    }

    /// Excitation amplitudes F̄_0 = (F̄_x0, …, M̄_z0) (docs/model.md §6, Table 2):
    /// forces η W̄, moments √2 F̄_0 ē / Ī_j with ē = e_ratio·√Ī_z.
    pub fn excitation_amplitudes(&self) -> [f64; N] {
        self.excitation_per_eta().map(|f| f * self.excitation.eta)
    }

    /// ∂F̄_0/∂η: the excitation amplitudes per unit η.
    pub fn excitation_per_eta(&self) -> [f64; N] {
        let force = self.excitation.weight;
        let inertia = self.payload.inertia;
        let eccentricity = self.excitation.eccentricity_ratio * inertia[2].sqrt();
        let moment = |j: usize| std::f64::consts::SQRT_2 * force * eccentricity / inertia[j];
        [force, force, force, moment(0), moment(1), moment(2)]
    }
}
