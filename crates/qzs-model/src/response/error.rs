//! Why a frequency-response request cannot be computed: a request field outside its domain (named
//! as the request spells it), or a failure of the balance, the engine or a time-domain sweep.

use crate::harmonic_order::OrderError;
use crate::time_domain::SweepError;
use continuation::ContinuationError;
use periodic::balance::HbError;

/// The error of every function of [`crate::response`].
#[derive(Debug, thiserror::Error)]
pub enum ResponseError {
    /// An end of the frequency range (`from` or `to`) is not finite and > 0.
    #[error("{end}: Ω = {value} is not allowed; must be finite and > 0")]
    Frequency {
        /// `from` or `to`.
        end: &'static str,
        /// The value given.
        value: f64,
    },
    /// The fixed Ω of a trace in another parameter is not finite and > 0.
    #[error("vary: Ω = {0} is not allowed; must be finite and > 0")]
    VaryOmega(f64),
    /// An end of a trace in another parameter lies outside the parameter's domain.
    #[error("{end}: {key} = {value} is not allowed; must be {domain}")]
    VaryRange {
        /// `from` or `to`.
        end: &'static str,
        /// The key continued in.
        key: &'static str,
        /// The value given.
        value: f64,
        /// The key's domain.
        domain: &'static str,
    },
    /// `gamma` continued in with a law that has no γ.
    #[error("vary: gamma only for a law with a γ (the hexapod's cubic law)")]
    NoGamma,
    /// A stage that sweeps Ω asked of a trace in another parameter.
    #[error("{field}: only for a trace in Ω ({reason}), not with vary")]
    OmegaOnly {
        /// The field.
        field: &'static str,
        /// Why it needs Ω continued.
        reason: &'static str,
    },
    /// `from` equals `to`.
    #[error("from, to: empty range (both are {0}); give two different frequencies")]
    EmptyRange(f64),
    /// `kinematics` is exact while the harmonics are odd only: exact strut lengths excite the mean
    /// and the even harmonics.
    #[error("kinematics: exact kinematics are not odd: they excite the mean and the even harmonics; set `even`")]
    ExactKinematicsOdd,
    /// A model file whose elements are not all odd (a table, a gap, even powers) traced with odd
    /// harmonics only: its orbits hold the mean and the even harmonics.
    #[error("even: the model file's elements are not all odd (a table, a gap, a unilateral spring or even powers), so its orbits hold the mean and the even harmonics; set `even`")]
    NotOdd,
    /// A forced response (`stage`: a trace or a sweep) of a model file with neither `[forcing]`
    /// nor `[base]`.
    #[error("{stage}: the model file has no [forcing] and no [base]; a forced response needs one (its nonlinear modes do not)")]
    Unforced {
        /// `trace` or `sweep`.
        stage: &'static str,
    },
    /// A model file's forcing term that the harmonics asked for do not hold.
    #[error("{0}")]
    ForcingHarmonics(crate::model_file::ModelFileError),
    /// A time-integration stage asked of a model file with a hysteretic element (elastic dry
    /// friction), whose slider state the integrator does not hold.
    #[error("{field}: not available for a model with elastic dry friction (the time integration holds no slider state)")]
    Hysteretic {
        /// The field that asks for the integration.
        field: &'static str,
    },
    /// A request field that only the hexapod model has (`kinematics` exact, `linear_counterpart`).
    #[error("{field}: only for the hexapod model")]
    HexapodOnly {
        /// The field.
        field: &'static str,
    },
    /// An explicit sweep direction (`up` or `down`) against the order of the range's ends.
    #[error("directions: {asked} contradicts the range from {start} to {end}, which sweeps the other way")]
    DirectionAgainstRange {
        /// `up` or `down`.
        asked: &'static str,
        /// Where the first sweep starts.
        start: f64,
        /// Where it ends.
        end: f64,
    },
    /// An end of a backbone's amplitude range (`from` or `to`) is not finite and > 0.
    #[error("{end}: modal amplitude {value} is not allowed; must be finite and > 0")]
    Amplitude {
        /// `from` or `to`.
        end: &'static str,
        /// The value given.
        value: f64,
    },
    /// A backbone's `from` equals its `to`.
    #[error("from, to: empty range (both are {0}); give two different modal amplitudes")]
    EmptyAmplitudeRange(f64),
    /// The nonlinear mode cannot be set up (the mode, the phase DOF, the mass, no stiffness).
    #[error("mode: {0}")]
    Mode(periodic::modes::ModeError),
    /// The ζ of the isola search's homotopy start is not finite and > 0.
    #[error("homotopy_from: {0} is not allowed; must be finite and > 0")]
    HomotopyFrom(f64),
    /// The homotopy in ζ continues one uniform ζ; the model's differ between DOFs.
    #[error("homotopy_from: the homotopy in ζ needs the same ζ in every DOF")]
    NonUniformZeta,
    /// The balance (or Hill's method over it) cannot be set up for the harmonics asked for.
    #[error("harmonics: {0}")]
    Balance(#[from] HbError),
    /// The balance cannot sample the samples per period asked for.
    #[error("{0}")]
    Samples(HbError),
    /// The automatic choice of H failed.
    #[error("harmonics auto: {0}")]
    HarmonicSelection(#[from] OrderError),
    /// The main branch could not be traced (its start, the settings or the range).
    #[error("main branch: {0}")]
    Trace(ContinuationError),
    /// A time-domain sweep failed (or its input was invalid).
    #[error("time-domain sweep: {0}")]
    Sweep(#[from] SweepError),
    /// The isola search, or a fold curve of an isola, failed.
    #[error("isola search: {0}")]
    Search(ContinuationError),
    /// A range or count of a design map outside its domain (ranges: finite, > 0, lower below
    /// upper; `eta_points` at least 2; a shard k of n with 1 ≤ k ≤ n).
    #[error("{field}: {lo} to {hi} is not allowed")]
    MapRange {
        /// The field.
        field: &'static str,
        /// Its lower value (or the value).
        lo: f64,
        /// Its upper value (or the bound).
        hi: f64,
    },
    /// Map documents that cannot be merged: not shards of one map, or not covering it once.
    #[error("merge: {0}")]
    Merge(String),
}
