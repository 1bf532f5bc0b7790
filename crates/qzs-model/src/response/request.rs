//! The typed request of a frequency response: the model, the Ω range, the harmonics, stability,
//! the linear counterpart and the time-domain validation, with the engine's settings; and its
//! validation ([`TraceRequest::validate`]).

use super::document::{law_name, ContinuationInfo, Derived, Overrides, Provenance};
use super::error::ResponseError;
use super::vary::Vary;
use crate::model_file::ModelFile;
use crate::params::Params;
use crate::platform::{platform, DOF_NAMES};
use crate::stability::Landings;
use crate::strut::StrutLaw;
use crate::strut_model::StrutModel;
use continuation::Settings;
use periodic::balance::HbParameter;
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;

/// The model a request runs on, with where its parameters came from (`paper`, `default` or a file
/// path, as the document records it).
#[derive(Debug, Clone, PartialEq)]
pub enum Model {
    /// The paper's platform.
    Hexapod {
        /// The parameter set (validated, overrides applied).
        params: Params,
        /// Where it came from.
        source: String,
    },
    /// The 1-DOF strut model.
    Strut {
        /// Its parameters (validated, overrides applied).
        model: StrutModel,
        /// Where they came from.
        source: String,
    },
    /// A model file ([`crate::model_file`]).
    File {
        /// The validated file.
        model: ModelFile,
        /// Where it came from (its path as given, or e.g. `python`).
        source: String,
    },
}

/// Name of the single DOF of the strut model.
const STRUT_DOF: &str = "x";

impl Model {
    /// The equations of motion.
    pub fn system(&self) -> SecondOrderSystem<StrutLaw> {
        match self {
            Model::Hexapod { params, .. } => platform(params),
            Model::Strut { model, .. } => model.system(),
            Model::File { model, .. } => {
                let system = model.system();
                system.clone().into_law(StrutLaw::File(system.law.clone()))
            }
        }
    }

    /// The equations of motion of a trace continued in `parameter`: [`Model::system`], except
    /// that for η the strut model's forcing is the unit vector with η = F (the same equation),
    /// so that `forcing.scale` is F itself.
    pub fn system_in(&self, parameter: HbParameter) -> SecondOrderSystem<StrutLaw> {
        let mut system = self.system();
        if let (Model::Strut { model, .. }, HbParameter::Eta) = (self, parameter) {
            system.forcing = periodic::forcing::Forcing::cosine(vec![1.0]);
            system.eta = model.force;
        }
        system
    }

    /// The DOF names, in the order of the state.
    pub fn dof_names(&self) -> Vec<String> {
        match self {
            Model::Hexapod { .. } => DOF_NAMES.iter().map(|s| s.to_string()).collect(),
            Model::Strut { .. } => vec![STRUT_DOF.to_string()],
            Model::File { model, .. } => model.dof_names().to_vec(),
        }
    }

    /// How a document of this model was made: tool, model and parameters with `overrides`, the Ω
    /// range, harmonics, settings (small kinematics, no harmonic selection: the trace sets those).
    pub fn provenance(
        &self,
        overrides: &Overrides,
        (from, to): (f64, f64),
        harmonics: HarmonicLayout,
        settings: Settings,
    ) -> Provenance {
        let model_file = match self {
            Model::File { model, .. } => Some(model.spec().clone()),
            _ => None,
        };
        let (params_source, parameters, derived, strut_model) = match self {
            Model::Hexapod { params, source } => {
                let strut = params.magnet_strut();
                let derived = Derived {
                    law: law_name(params.strut.law).into(),
                    alpha: strut.alpha,
                    gamma: params.gamma(),
                    gamma_taylor: strut.gamma_taylor(),
                    excitation: params.excitation_amplitudes().to_vec(),
                    linear_natural_frequencies: platform(params).linear_natural_frequencies(),
                };
                (source.clone(), Some(params.clone()), Some(derived), None)
            }
            Model::Strut { model, source } => (source.clone(), None, None, Some(*model)),
            Model::File { source, .. } => (source.clone(), None, None, None),
        };
        Provenance {
            tool: "qzs-cont".into(),
            tool_version: env!("CARGO_PKG_VERSION").into(),
            params_source,
            overrides: overrides.clone(),
            parameters,
            derived,
            strut_model,
            model_file,
            continuation: ContinuationInfo {
                parameter: HbParameter::Omega.name().into(),
                from,
                to,
                omega: None,
            },
            harmonics,
            samples: None,
            kinematics: "small".into(),
            harmonic_selection: None,
            floquet: None,
            landings: None,
            settings,
        }
    }
}

/// The harmonics of the balance: a fixed H, or the automatic choice
/// ([`crate::harmonic_order::select_harmonics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Harmonics {
    /// H itself.
    Fixed(usize),
    /// Raise H (in steps of 2 with odd harmonics only) up to `max` until T changes by less than
    /// `tolerance_db` between H and the next.
    Auto {
        /// The highest H tried.
        max: usize,
        /// The largest change in T (dB) accepted.
        tolerance_db: f64,
    },
}

/// Default tolerance of [`Harmonics::Auto`] (dB).
pub const AUTO_TOL_DB: f64 = 0.01;
/// Default highest H of [`Harmonics::Auto`].
pub const AUTO_MAX_HARMONICS: usize = 21;

/// The strut kinematics of the hexapod.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrutKinematics {
    /// δ̄ = J ū (the paper's).
    Small,
    /// Strut lengths from the rotated and translated joints (needs the even harmonics).
    Exact,
}

/// A frequency response to trace in Ω from `from` to `to` (downward when `from` > `to`).
#[derive(Debug, Clone, PartialEq)]
pub struct TraceRequest {
    /// The model.
    pub model: Model,
    /// The overrides applied to the model's parameter source, as the document records them.
    pub overrides: Overrides,
    /// Start frequency Ω₀ (finite, > 0); with `vary`, the start value of its parameter.
    pub from: f64,
    /// End frequency Ω₁ (finite, > 0, ≠ `from`); with `vary`, the end value of its parameter.
    pub to: f64,
    /// The harmonics of the balance.
    pub harmonics: Harmonics,
    /// Include the mean and the even harmonics (else odd ones only, which suffice for the
    /// symmetric orbits of odd strut laws).
    pub even: bool,
    /// Strut kinematics (exact only for the hexapod).
    pub kinematics: StrutKinematics,
    /// Floquet stability of every point (and with it the predicted jumps).
    pub stability: bool,
    /// The Floquet method of the stability; `None`: the rule by the size n(2H + 1) of Hill's
    /// eigenproblem (Hill up to 30, the hexapod at H = 1; the monodromy above, and for laws that
    /// depend on the rate unless the monodromy is stiff at rest:
    /// [`periodic::provider::FloquetMethod::default_for`]), applied after
    /// `--harmonics auto` has chosen H.
    pub floquet: Option<periodic::provider::FloquetMethod>,
    /// Whether the landings of the predicted jumps are integrated (the CLI's and Python's
    /// default: [`Landings::None`], the exits only).
    pub landings: Landings,
    /// The closed-form linear counterpart over the range (hexapod only).
    pub linear_counterpart: bool,
    /// Time-domain up and down sweeps at this many log-spaced frequencies over the range.
    pub time_domain_points: Option<usize>,
    /// AFT samples per period of the balance; `None`: the law's default
    /// ([`periodic::balance::ElementBalance::default_samples`]).
    pub samples: Option<usize>,
    /// The continuation engine's settings.
    pub settings: Settings,
    /// When set, the trace runs in this parameter from `from` to `to` at its fixed Ω instead of in
    /// Ω ([`super::vary`]).
    pub vary: Option<Vary>,
}

/// The most AFT samples per period a request takes.
pub const MAX_SAMPLES: i64 = 65536;

/// Checks requested AFT samples per period: only with a fixed H, from 2H + 1 (the fewest that
/// resolve the harmonics) to [`MAX_SAMPLES`]. `harmonics_option` names the front end's option
/// for H in the message.
///
/// # Errors
/// The message, without the name of the samples option (the caller adds it).
pub fn check_samples(
    samples: Option<i64>,
    harmonics: &Harmonics,
    harmonics_option: &str,
) -> Result<Option<usize>, String> {
    let (Some(samples), Harmonics::Fixed(h)) = (samples, harmonics) else {
        return match samples {
            Some(_) => Err(format!(
                "acts only with a fixed {harmonics_option} H (given: {harmonics_option} auto)"
            )),
            None => Ok(None),
        };
    };
    let minimum = 2 * *h as i64 + 1;
    match (minimum..=MAX_SAMPLES).contains(&samples) {
        true => Ok(Some(samples as usize)),
        false => Err(format!(
            "{samples} is not allowed; must be an integer from {minimum} (2H + 1 at H = {h}) to {MAX_SAMPLES}"
        )),
    }
}

/// Checks a frequency range: both ends finite and > 0, and different.
///
/// # Errors
/// [`ResponseError::Frequency`] naming the end, [`ResponseError::EmptyRange`].
pub fn check_range(from: f64, to: f64) -> Result<(), ResponseError> {
    for (end, value) in [("from", from), ("to", to)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ResponseError::Frequency { end, value });
        }
    }
    if from == to {
        return Err(ResponseError::EmptyRange(from));
    }
    Ok(())
}

impl TraceRequest {
    /// The request of `model` from `from` to `to` at `harmonics`, with the CLI's defaults: no
    /// overrides, odd harmonics, small kinematics, stability by the default method with the
    /// exits of the predicted jumps only, no linear counterpart or time-domain sweeps, the
    /// engine's default settings.
    pub fn new(model: Model, (from, to): (f64, f64), harmonics: Harmonics) -> Self {
        TraceRequest {
            model,
            overrides: Overrides::default(),
            from,
            to,
            harmonics,
            even: false,
            kinematics: StrutKinematics::Small,
            stability: true,
            floquet: None,
            landings: Landings::None,
            linear_counterpart: false,
            time_domain_points: None,
            samples: None,
            settings: Settings::default(),
            vary: None,
        }
    }

    /// The continuation of the document's provenance: Ω from `from` to `to`, or the key of
    /// `vary` at its Ω.
    pub fn continuation_info(&self) -> ContinuationInfo {
        ContinuationInfo {
            parameter: match &self.vary {
                Some(vary) => vary.key.name.into(),
                None => HbParameter::Omega.name().into(),
            },
            from: self.from,
            to: self.to,
            omega: self.vary.map(|v| v.omega),
        }
    }

    /// Checks a trace in `vary`'s parameter: Ω finite and > 0; `from` and `to` in the key's
    /// domain and different; a γ only for a law with one; none of the stages that sweep Ω.
    fn check_vary(&self, vary: &Vary) -> Result<(), ResponseError> {
        if !(vary.omega.is_finite() && vary.omega > 0.0) {
            return Err(ResponseError::VaryOmega(vary.omega));
        }
        for (end, value) in [("from", self.from), ("to", self.to)] {
            if !vary.key.domain.contains(value) {
                return Err(ResponseError::VaryRange {
                    end,
                    key: vary.key.name,
                    value,
                    domain: vary.key.domain.text(),
                });
            }
        }
        if self.from == self.to {
            return Err(ResponseError::EmptyRange(self.from));
        }
        if vary.key.parameter == HbParameter::Gamma
            && periodic::law::ForceLaw::gamma(&self.model.system().law).is_none()
        {
            return Err(ResponseError::NoGamma);
        }
        let omega_only = [
            (
                "harmonics",
                matches!(self.harmonics, Harmonics::Auto { .. }),
                "the automatic choice compares traces in Ω",
            ),
            (
                "landings",
                self.landings == Landings::Integrate,
                "the jumps are those of slow sweeps in Ω",
            ),
            (
                "linear_counterpart",
                self.linear_counterpart,
                "the linear counterpart is a curve over Ω",
            ),
            (
                "time_domain_points",
                self.time_domain_points.is_some(),
                "the time-domain validation sweeps Ω",
            ),
        ];
        match omega_only.iter().find(|(_, given, _)| *given) {
            Some(&(field, _, reason)) => Err(ResponseError::OmegaOnly { field, reason }),
            None => Ok(()),
        }
    }

    /// Checks the request: the range ([`check_range`]; with `vary`, its Ω and the key's domain),
    /// then the kinematics and the linear counterpart against the model. The settings are checked
    /// by the engine, the harmonics by the balance.
    ///
    /// # Errors
    /// The first field outside its domain: [`ResponseError::Frequency`],
    /// [`ResponseError::EmptyRange`], with `vary` [`ResponseError::VaryOmega`],
    /// [`ResponseError::VaryRange`], [`ResponseError::NoGamma`] and [`ResponseError::OmegaOnly`]
    /// (a stage that sweeps Ω), [`ResponseError::ExactKinematicsOdd`],
    /// [`ResponseError::HexapodOnly`], [`ResponseError::Unforced`] (a model file without
    /// forcing), [`ResponseError::NotOdd`] (a model file with elements that
    /// are not odd and odd harmonics only), [`ResponseError::ForcingHarmonics`] (a model file's
    /// forcing term outside the harmonics), [`ResponseError::Hysteretic`] (landings or
    /// time-domain sweeps of a model file with elastic dry friction).
    pub fn validate(&self) -> Result<(), ResponseError> {
        match &self.vary {
            Some(vary) => self.check_vary(vary)?,
            None => check_range(self.from, self.to)?,
        }
        let exact = self.kinematics == StrutKinematics::Exact;
        if let Model::File { model, .. } = &self.model {
            if !model.is_forced() {
                return Err(ResponseError::Unforced { stage: "trace" });
            }
            if !self.even && !model.is_odd() {
                return Err(ResponseError::NotOdd);
            }
            let max_harmonic = match self.harmonics {
                Harmonics::Fixed(h) => h,
                Harmonics::Auto { max, .. } => max,
            };
            let layout = HarmonicLayout {
                max_harmonic,
                odd_only: !self.even,
            };
            model
                .check_layout(layout)
                .map_err(ResponseError::ForcingHarmonics)?;
            let integrated = [
                ("landings", self.landings == Landings::Integrate),
                ("time_domain_points", self.time_domain_points.is_some()),
            ];
            if let Some(&(field, _)) = integrated.iter().find(|(_, given)| *given) {
                if model.is_hysteretic() {
                    return Err(ResponseError::Hysteretic { field });
                }
            }
        }
        match self.model {
            Model::Hexapod { .. } if exact && !self.even => Err(ResponseError::ExactKinematicsOdd),
            Model::Hexapod { .. } => Ok(()),
            Model::Strut { .. } | Model::File { .. } => {
                let hexapod_only = [
                    ("kinematics", exact),
                    ("linear_counterpart", self.linear_counterpart),
                ];
                match hexapod_only.iter().find(|(_, given)| *given) {
                    Some(&(field, _)) => Err(ResponseError::HexapodOnly { field }),
                    None => Ok(()),
                }
            }
        }
    }
}
