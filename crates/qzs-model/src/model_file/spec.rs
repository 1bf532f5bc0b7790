//! The serde form of a model file (TOML, or JSON with the same keys): what is written, before
//! validation ([`super::validate`]).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A model file as written: M ü + C u̇ + K u + Σ_e w_e f_e(w_e·u, w_e·u̇) = f_ex(t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Name of the system (shown in output).
    pub name: String,
    /// Names of the DOFs, in the order of every vector and matrix (used in output and `--dof`).
    pub dofs: Vec<String>,
    /// Mass matrix M (n × n, symmetric positive definite, diagonal), by rows or as a file.
    pub mass: MatrixSpec,
    /// Damping C: a matrix (n × n, symmetric positive semidefinite) or Rayleigh's αM + βK; or
    /// `modal_damping`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingSpec>,
    /// Modal damping ratios ζ_r, one per mode of (K, M) in ascending frequency: C = M Φ
    /// diag(2ζ_r ω_r) Φᵀ M with Φ the mass-normalised modes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modal_damping: Option<Vec<f64>>,
    /// Linear stiffness matrix K (n × n, symmetric), by rows or as a file; zero when left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<MatrixSpec>,
    /// The forcing f_ex (static load, harmonics, a power of Ω); or `base`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forcing: Option<ForcingSpec>,
    /// A moving base (the coordinates relative to it); or `forcing`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseSpec>,
    /// Linear combinations of the DOFs reported like DOFs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub output: Vec<OutputSpec>,
    /// Nonlinear elements, each along a direction w with force f(s, ṡ), s = w·u.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub nonlinear: Vec<ElementSpec>,
    /// Where the model comes from (a reference; shown in output).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

/// A matrix as written: by rows, or `{ file = "beam_M.npy" }` (`.npy` or Matrix Market `.mtx`,
/// relative to the model file; [`super::matrix_file`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum MatrixSpec {
    /// The rows.
    Rows(Vec<Vec<f64>>),
    /// A matrix file.
    File {
        /// Its path, relative to the model file's folder.
        file: String,
    },
}

/// The damping as written: the matrix C, or `{ rayleigh = [α, β] }` for C = αM + βK.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum DampingSpec {
    /// C itself, by rows or as a file.
    Matrix(MatrixSpec),
    /// Rayleigh's proportional damping C = αM + βK.
    Rayleigh {
        /// [α, β], both finite and ≥ 0.
        rayleigh: [f64; 2],
    },
}

/// One term c s^p ṡ^q of a polynomial element in the elongation s and its rate ṡ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermSpec {
    /// Power p of s.
    pub s: u32,
    /// Power q of ṡ.
    pub rate: u32,
    /// Coefficient c.
    pub coefficient: f64,
}

/// A nonlinear element, by kind (the key `kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ElementSpec {
    /// f = Σ_k c_k s^k + Σ c s^p ṡ^q.
    Polynomial {
        /// Direction w (one entry per DOF).
        direction: Vec<f64>,
        /// c_k by power k (keys "1", "3", …).
        #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
        coefficients: BTreeMap<String, f64>,
        /// Terms in s and ṡ (nonlinear damping).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        terms: Vec<TermSpec>,
    },
    /// The paper's magnet strut (Eqs. 1–2): f = s − α[2φ(s) − φ(s + h) − φ(s − h)].
    Magnet {
        /// Direction w.
        direction: Vec<f64>,
        /// Air gap ḡ.
        g: f64,
        /// Magnet height h̄.
        h: f64,
        /// Magnet width l̄.
        l: f64,
        /// Magnet coefficient α; α_QZS (Eq. 3) when left out.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        alpha: Option<f64>,
    },
    /// A measured force–deflection table, interpolated by the monotone cubic (PCHIP) spline.
    Table {
        /// Direction w.
        direction: Vec<f64>,
        /// Deflections s_i, strictly increasing.
        deflection: Vec<f64>,
        /// Forces f_i at the deflections.
        force: Vec<f64>,
    },
    /// A smoothed unilateral spring: k ε [σ((s − c)/ε) − σ(−c/ε)], σ(z) = ln(1 + eᶻ).
    Gap {
        /// Direction w.
        direction: Vec<f64>,
        /// Contact stiffness k.
        stiffness: f64,
        /// Clearance c ≥ 0 before contact.
        clearance: f64,
        /// Smoothing length ε > 0.
        smoothing: f64,
    },
    /// An exact unilateral spring (NLvib's `unilateralSpring`): f = k max(s − gap, 0).
    UnilateralSpring {
        /// Direction w.
        direction: Vec<f64>,
        /// Contact stiffness k.
        stiffness: f64,
        /// The elongation where contact starts.
        gap: f64,
    },
    /// Regularised dry friction (NLvib's `tanhDryFriction`): f = μN tanh(ṡ/ε).
    TanhFriction {
        /// Direction w.
        direction: Vec<f64>,
        /// The friction limit force μN.
        friction_limit_force: f64,
        /// The regularising velocity ε.
        eps: f64,
    },
    /// Elastic dry friction (NLvib's `elasticDryFriction`, a Jenkins element): a spring k in
    /// series with a Coulomb slider of limit μN, hysteretic ([`periodic::hysteresis`]).
    ElasticDryFriction {
        /// Direction w.
        direction: Vec<f64>,
        /// The spring stiffness k.
        stiffness: f64,
        /// The friction limit force μN.
        friction_limit_force: f64,
    },
    /// A polynomial force of all DOFs, no direction (NLvib's
    /// `System_with_PolynomialStiffnessNonlinearity`): f(u) = Eᵀ z, z_j = Π_i u_i^{p_ji}.
    PolynomialStiffness {
        /// p, one row of n whole numbers ≥ 0 per term.
        exponents: Vec<Vec<f64>>,
        /// E, one row of n coefficients per term.
        coefficients: Vec<Vec<f64>>,
    },
}

impl ElementSpec {
    /// The element's direction w; none for a `polynomial_stiffness`.
    pub fn direction(&self) -> Option<&[f64]> {
        match self {
            ElementSpec::Polynomial { direction, .. }
            | ElementSpec::Magnet { direction, .. }
            | ElementSpec::Table { direction, .. }
            | ElementSpec::Gap { direction, .. }
            | ElementSpec::UnilateralSpring { direction, .. }
            | ElementSpec::TanhFriction { direction, .. }
            | ElementSpec::ElasticDryFriction { direction, .. } => Some(direction),
            ElementSpec::PolynomialStiffness { .. } => None,
        }
    }
}

/// The highest power p of Ω in `omega_power`.
pub const MAX_OMEGA_POWER: u32 = 4;

/// `[forcing]` as written: any of the terms, each one amplitude per DOF.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcingSpec {
    /// F_1^c of F_1^c cos Ωt.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cos: Option<Vec<f64>>,
    /// F_1^s of F_1^s sin Ωt.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sin: Option<Vec<f64>>,
    /// The static load F_0.
    #[serde(default, rename = "static", skip_serializing_if = "Option::is_none")]
    pub static_load: Option<Vec<f64>>,
    /// Higher harmonics (`[[forcing.harmonic]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub harmonic: Vec<HarmonicSpec>,
    /// The power p of Ω that scales every term (0 when left out; 2 for an unbalance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_power: Option<u32>,
}

/// One `[[forcing.harmonic]]`: F_k^c cos kΩt + F_k^s sin kΩt.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicSpec {
    /// The harmonic k ≥ 1.
    pub k: usize,
    /// F_k^c.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cos: Option<Vec<f64>>,
    /// F_k^s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sin: Option<Vec<f64>>,
}

/// `[base]` as written: y = Y cos Ωt (`displacement`) or ÿ = A cos Ωt (`acceleration`), moving
/// the DOFs by r y (`influence`, one entry per DOF).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// Y.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub displacement: Option<f64>,
    /// A.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<f64>,
    /// r.
    pub influence: Vec<f64>,
}

/// One `[[output]]`: a linear combination Σ_d w_d u_d of the DOFs, reported like a DOF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Its name (not one of the DOFs').
    pub name: String,
    /// w, one weight per DOF.
    pub weights: Vec<f64>,
}
