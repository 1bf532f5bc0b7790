//! Nonlinear modes as a workflow: a typed request ([`ModesRequest`]: model, mode, amplitude
//! range, harmonics) in, a versioned document ([`ModesDocument`], docs/schema.md) out.
//!
//! The backbone of mode r is continued by the extended periodic motion concept
//! ([`periodic::modes::ModalBalance`]: Krack 2015, NLvib's `'NMA'`) in λ = log₁₀ a of the modal
//! amplitude a from the linearised mode at `from` (with the DOFs `start_fixed` clamped, as NLvib
//! starts a friction mode that sticks at small amplitude). Each point holds the modal frequency ω, the
//! modal damping ratio ξ (NLvib's D: the artificial damping −2ωξ M u̇ that makes the unforced
//! orbit periodic; ζ/ω for a linear mode of damping 2ζu̇), the orbit's coefficients a Ψ, and per
//! DOF (and per `[[output]]` of a model file) the first-harmonic amplitude and the peak of |u|.
//! Where the backbone turns back in a (an internal resonance), the turn is located as a fold in
//! λ. The arclength measures the state relative to the linear start y₀ = (φ, ω₀, ξ₀): the
//! engine's state weight is the request's over ‖y₀‖², so that a step means the same whether ω₀ is
//! 1 or 150 rad/s (the provenance records the weight used). The forcing of the model is ignored. Stability is not computed: the EPMC orbit is one of the
//! artificially damped system, not of the forced one.

use super::amplitude::{first_harmonic, peak, Channels};
use super::document::{Overrides, Provenance, StopKind};
use super::error::ResponseError;
use super::request::Model;
use super::trace::{coefficient_name, stop_kind};
use continuation::{Branch, Continuation, Observer, Settings};
use periodic::balance::HarmonicBalance;
use periodic::layout::{Coefficient, HarmonicLayout};
use periodic::modes::{ModalBalance, ModeError};
use serde::{Deserialize, Serialize};

pub use super::document::MODES_SCHEMA;
/// Its version.
pub const MODES_SCHEMA_VERSION: u32 = 1;
/// The name of the continuation parameter λ = log₁₀ a in the provenance.
pub const MODES_PARAMETER: &str = "log10_amplitude";

/// The backbone of one mode of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesRequest {
    /// The model (its forcing is ignored).
    pub model: Model,
    /// The overrides applied to it, as the document records them.
    pub overrides: Overrides,
    /// The mode, from 1 (the lowest linearised frequency).
    pub mode: usize,
    /// The DOF whose velocity is zero at t = 0; `None`: the largest component of the linear mode.
    pub phase_dof: Option<usize>,
    /// The DOFs clamped in the linearised mode the backbone starts from (empty: none).
    pub start_fixed: Vec<usize>,
    /// Modal amplitude a at the start (finite, > 0).
    pub from: f64,
    /// Modal amplitude a at the end (finite, > 0, not `from`).
    pub to: f64,
    /// Highest harmonic H.
    pub harmonics: usize,
    /// Include the mean and the even harmonics.
    pub even: bool,
    /// AFT samples per period (`None`: the balance's default).
    pub samples: Option<usize>,
    /// The engine's settings (steps in λ = log₁₀ a).
    pub settings: Settings,
}

impl ModesRequest {
    /// The request of mode `mode` of `model` from amplitude `from` to `to` at H = `harmonics`,
    /// with the CLI's defaults: no overrides, odd harmonics, the phase on the largest component,
    /// no DOF fixed for the start, the balance's default samples, the engine's default settings.
    pub fn new(model: Model, mode: usize, (from, to): (f64, f64), harmonics: usize) -> Self {
        ModesRequest {
            model,
            overrides: Overrides::default(),
            mode,
            phase_dof: None,
            start_fixed: Vec::new(),
            from,
            to,
            harmonics,
            even: false,
            samples: None,
            settings: Settings::default(),
        }
    }

    /// Checks the amplitude range (finite, > 0, two values) and that a model file's elements
    /// are odd when the harmonics are.
    ///
    /// # Errors
    /// [`ResponseError::Amplitude`], [`ResponseError::EmptyAmplitudeRange`],
    /// [`ResponseError::NotOdd`].
    pub fn validate(&self) -> Result<(), ResponseError> {
        for (end, value) in [("from", self.from), ("to", self.to)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ResponseError::Amplitude { end, value });
            }
        }
        if self.from == self.to {
            return Err(ResponseError::EmptyAmplitudeRange(self.from));
        }
        match &self.model {
            Model::File { model, .. } if !self.even && !model.is_odd() => {
                Err(ResponseError::NotOdd)
            }
            _ => Ok(()),
        }
    }
}

/// The document of one backbone (module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModesDocument {
    /// [`MODES_SCHEMA`].
    pub schema: String,
    /// [`MODES_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it was computed from; the continuation parameter is [`MODES_PARAMETER`].
    pub provenance: Provenance,
    /// The mode, from 1.
    pub mode: usize,
    /// The DOF whose velocity is zero at t = 0.
    pub phase_dof: String,
    /// DOF names.
    pub dofs: Vec<String>,
    /// Names of a model file's `[[output]]`s, which follow the DOFs in `first_harmonic` and
    /// `peak`.
    pub outputs: Vec<String>,
    /// Names of the coefficient blocks of `state` (`const`, `cos1`, `sin1`, …).
    pub coefficients: Vec<String>,
    /// The linearised mode the backbone starts from.
    pub linear: LinearModeDoc,
    /// The backbone's points in arclength order.
    pub points: Vec<ModePointDoc>,
    /// Where the backbone turns back in amplitude (folds in a), in arclength order.
    pub turning_points: Vec<ModePointDoc>,
    /// Why the continuation stopped.
    pub stop: ModesStopDoc,
}

/// The mode of the system linearised at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearModeDoc {
    /// Its natural frequency ω₀.
    pub omega: f64,
    /// Its damping ratio φᵀCφ / (2ω₀) (φᵀMφ = 1).
    pub damping_ratio: f64,
    /// Its shape φ per DOF, the largest component positive.
    pub shape: Vec<f64>,
    /// The DOFs clamped in it (zero in `shape`); absent when none is.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fixed: Vec<String>,
}

/// One point of a backbone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModePointDoc {
    /// The modal amplitude a (Σ_j ψ_jᵀ M ψ_j = 1 over the coefficient blocks of Ψ).
    pub amplitude: f64,
    /// The modal frequency ω.
    pub omega: f64,
    /// The modal damping ratio ξ (NLvib's D).
    pub damping_ratio: f64,
    /// The first-harmonic amplitude √(cos1² + sin1²) of a Ψ per DOF, then per output.
    pub first_harmonic: Vec<f64>,
    /// max over the period of |u| per DOF, then per output.
    pub peak: Vec<f64>,
    /// The orbit's coefficients a Ψ: one array per block of `coefficients`, one value per DOF.
    pub state: Vec<Vec<f64>>,
}

/// Why a backbone's continuation stopped, and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModesStopDoc {
    /// As a trace's: `parameter_bound` (the end of the range), `max_steps`, `min_step`, ….
    pub reason: StopKind,
    /// The modal amplitude of the last point.
    pub amplitude: f64,
    /// Residual norm of the last corrector solve (null if not finite).
    pub residual_norm: Option<f64>,
}

/// What [`nonlinear_modes`] computed.
#[derive(Debug, Clone)]
pub struct Modes {
    /// The document.
    pub document: ModesDocument,
    /// The engine's branch in (Ψ, ω, ξ) over λ = log₁₀ a.
    pub branch: Branch,
}

/// The index of the largest |φ_d| of the cos Ωt block of the linear mode y.
fn largest_component(y: &[f64], cos1: usize, n: usize) -> usize {
    let block = &y[cos1 * n..(cos1 + 1) * n];
    (0..n)
        .max_by(|&a, &b| block[a].abs().total_cmp(&block[b].abs()))
        .unwrap_or(0)
}

/// A point (Ψ, ω, ξ) at λ as the document writes it.
fn point_doc(
    y: &[f64],
    lambda: f64,
    n: usize,
    coefficients: &[Coefficient],
    channels: &Channels,
) -> ModePointDoc {
    let len = n * coefficients.len();
    let a = 10f64.powf(lambda);
    let state: Vec<Vec<f64>> = y[..len]
        .chunks(n)
        .map(|block| block.iter().map(|p| a * p).collect())
        .collect();
    let channel_state = channels.state(&state);
    ModePointDoc {
        amplitude: a,
        omega: y[len],
        damping_ratio: y[len + 1],
        first_harmonic: first_harmonic(coefficients, &channel_state),
        peak: peak(coefficients, &channel_state),
        state,
    }
}

/// The backbone of `request` (module documentation); `observer` sees every accepted point.
///
/// # Errors
/// [`ModesRequest::validate`]'s; [`ResponseError::Balance`] or [`ResponseError::Samples`] when
/// the balance cannot be set up, [`ResponseError::Mode`] for a mode or phase DOF the system does
/// not have or a mode without stiffness at rest, [`ResponseError::Trace`] when the backbone
/// cannot be started or traced.
pub fn nonlinear_modes(
    request: &ModesRequest,
    observer: Option<&dyn Observer>,
) -> Result<Modes, ResponseError> {
    request.validate()?;
    let layout = HarmonicLayout {
        max_harmonic: request.harmonics,
        odd_only: !request.even,
    };
    let balance = HarmonicBalance::new(request.model.system(), layout)?;
    let balance = match request.samples {
        Some(samples) => balance
            .with_samples(samples)
            .map_err(ResponseError::Samples)?,
        None => balance,
    };
    let n = balance.dofs();
    let coefficients = layout.coefficients();
    let cos1 = coefficients
        .iter()
        .position(|&c| c == Coefficient::Cos(1))
        .ok_or(ResponseError::Mode(ModeError::NoFirstHarmonic))?;
    let modal = ModalBalance::new(balance.clone(), 0).map_err(ResponseError::Mode)?;
    let (linear_y, linear_omega) = modal
        .linear_mode_fixed(request.mode, &request.start_fixed)
        .map_err(ResponseError::Mode)?;
    let phase_dof = request
        .phase_dof
        .unwrap_or_else(|| largest_component(&linear_y, cos1, n));
    let modal = ModalBalance::new(balance, phase_dof).map_err(ResponseError::Mode)?;
    let (from, to) = (request.from.log10(), request.to.log10());
    let settings = Settings {
        state_weight: request.settings.state_weight / linear_y.iter().map(|v| v * v).sum::<f64>(),
        ..request.settings.clone()
    };
    let engine = Continuation::new(&modal, settings.clone()).map_err(ResponseError::Trace)?;
    let mut engine = match observer {
        Some(observer) => engine.with_observer(observer),
        None => engine,
    };
    let branch = engine
        .run(&linear_y, from, to)
        .map_err(ResponseError::Trace)?;

    let names = request.model.dof_names();
    let fixed = request
        .start_fixed
        .iter()
        .map(|&d| names[d].clone())
        .collect();
    let channels = match &request.model {
        Model::File { model, .. } => Channels::of(model.spec()),
        _ => Channels::default(),
    };
    let mut provenance = request
        .model
        .provenance(&request.overrides, (from, to), layout, settings);
    provenance.continuation.parameter = MODES_PARAMETER.into();
    provenance.samples = modal.balance().samples();
    let doc_of = |y: &[f64], lambda: f64| point_doc(y, lambda, n, &coefficients, &channels);
    let document = ModesDocument {
        schema: MODES_SCHEMA.into(),
        schema_version: MODES_SCHEMA_VERSION,
        provenance,
        mode: request.mode,
        phase_dof: names[phase_dof].clone(),
        outputs: channels.names(),
        dofs: names,
        coefficients: coefficients.iter().map(|&c| coefficient_name(c)).collect(),
        linear: LinearModeDoc {
            omega: linear_omega,
            damping_ratio: linear_y[modal.shape_len() + 1],
            shape: linear_y[cos1 * n..(cos1 + 1) * n].to_vec(),
            fixed,
        },
        points: branch
            .points
            .iter()
            .map(|p| doc_of(&p.x, p.lambda))
            .collect(),
        turning_points: branch.folds().map(|f| doc_of(&f.x, f.lambda)).collect(),
        stop: ModesStopDoc {
            reason: stop_kind(branch.stop.reason),
            amplitude: 10f64.powf(branch.stop.lambda),
            residual_norm: Some(branch.stop.residual_norm).filter(|r| r.is_finite()),
        },
    };
    Ok(Modes { document, branch })
}

impl ModesDocument {
    /// The document as pretty-printed JSON.
    ///
    /// # Errors
    /// When a value cannot be written (serde_json's error).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }

    /// Reads a document written by [`ModesDocument::to_json`].
    ///
    /// # Errors
    /// Not JSON, another schema or version, or a field missing or unknown (serde_json's message).
    pub fn from_json(text: &str) -> Result<Self, String> {
        let doc: ModesDocument = serde_json::from_str(text).map_err(|e| e.to_string())?;
        match (doc.schema.as_str(), doc.schema_version) {
            (MODES_SCHEMA, MODES_SCHEMA_VERSION) => Ok(doc),
            (schema, version) => Err(format!(
                "schema {schema} version {version} is not a nonlinear-modes document ({MODES_SCHEMA} version {MODES_SCHEMA_VERSION})"
            )),
        }
    }
}
