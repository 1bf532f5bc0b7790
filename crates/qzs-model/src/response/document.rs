//! The versioned JSON document of a frequency response (docs/schema.md): what `trace --out`,
//! `sweep --out` and `isolas --out` write and `plot` and `summary` read.
//!
//! Versioned by [`SCHEMA`] and [`SCHEMA_VERSION`]; every struct denies unknown fields so a file of
//! another version fails with a message naming the field (the isola search's engine counters are
//! flattened into [`IsolaSearchDoc`], which checks its keys itself: see there). Output is
//! deterministic: fields in declaration order, floats in the shortest form that round-trips
//! (serde_json/ryu, and the `float_roundtrip` parser so reading and writing again gives the same
//! bytes), no timestamps.

use crate::harmonic_order::OrderStep;
use crate::params::{LawKind, Params};
use crate::stability::motion::MotionKind;
use crate::strut_model::StrutModel;
use crate::time_domain::{Status, SweepResult};
use continuation::isola_search::SearchCounts;
use continuation::Settings;
use periodic::layout::HarmonicLayout;
use periodic::provider::FloquetMethod;
use serde::{Deserialize, Serialize};

/// Identifier of the document type.
pub const SCHEMA: &str = "qzs-cont/trace";
/// Version of the schema; bumped on any incompatible change (docs/schema.md).
pub const SCHEMA_VERSION: u32 = 2;
/// Versions [`Document::from_json`] reads: version 1 files read as version 2 ones with the fields
/// version 2 added absent (docs/schema.md, "Versions").
pub const READABLE_VERSIONS: [u32; 2] = [1, 2];
/// Identifier of the figure document type (the CLI's `figure` command writes it); here so that
/// [`file_kind`] tells the documents apart.
pub const FIGURE_SCHEMA: &str = "qzs-cont/figure";
/// Version of the figure schema; bumped on any incompatible change.
pub const FIGURE_SCHEMA_VERSION: u32 = 1;
/// Identifier of the nonlinear-modes document type (`nma` writes it,
/// [`super::nonlinear_modes`]); here so that [`file_kind`] tells the documents apart.
pub const MODES_SCHEMA: &str = "qzs-cont/nonlinear-modes";

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Document {
    /// Always [`SCHEMA`].
    pub schema: String,
    /// Always [`SCHEMA_VERSION`] for files this version writes.
    pub schema_version: u32,
    /// How the data were made.
    pub provenance: Provenance,
    /// DOF names, the order of every per-DOF array.
    pub dofs: Vec<String>,
    /// With a model file's `[[output]]`s: their names, which follow the DOFs in `amplitude`,
    /// `peak` and `base` of every point.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<String>,
    /// Names of the harmonic-balance coefficient blocks (`cos1`, `sin1`, …), the order of `state`.
    pub coefficients: Vec<String>,
    /// Traced branches.
    pub branches: Vec<BranchDoc>,
    /// Closed-form response of the linear counterpart, when asked for (`--compare-linear`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_counterpart: Option<LinearCurve>,
    /// Time-domain sweeps (paper Eq. 17), from `trace --validate` or `sweep`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeDomain>,
    /// Where slow sweeps leave the stable part of the main branch and land, when stability was
    /// computed (qzs_model::stability::jumps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predicted_jumps: Option<Vec<JumpDoc>>,
    /// Where the prediction of each slow sweep ends, with `predicted_jumps` (absent in files
    /// written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prediction_ends: Option<Vec<PredictionEndDoc>>,
    /// What `qzs-cont isolas` searched, when it made this file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub isola_search: Option<IsolaSearchDoc>,
    /// With `trace --validate`: for every time-domain jump out of periodic motion, where the main
    /// branch's segment that the periodic point lies on ends (qzs_model::stability::sweep_exit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segment_exits: Option<Vec<SegmentExitDoc>>,
    /// What the results should be read with care for (e.g. strut strokes outside the range of
    /// the cubic fit); absent when there is nothing to say.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<WarningDoc>,
}

/// A warning about the results of a document: what, where, and the value behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WarningDoc {
    /// `fit_range`: a strut's elongation leaves the range the cubic law γx̄³ was fitted over
    /// (Eq. 5), where it no longer stands for the magnet law. `stability_unresolved`: the
    /// stability labels of a run of points cannot be trusted at the traced H
    /// (`response::resolution`).
    pub kind: String,
    /// The warning as the summary prints it.
    pub message: String,
    /// Branch and frequency where it is worst.
    pub branch: usize,
    /// See `branch`.
    pub omega: f64,
    /// The value behind it (for `fit_range`: the elongation x̄ farthest outside the range; for
    /// `stability_unresolved`: the largest estimated truncation error relative to the orbit).
    pub value: f64,
    /// The range it leaves, [low, high] (for `stability_unresolved`: the frequencies it covers).
    pub range: [f64; 2],
}

/// Largest |T(branch) − T(time domain)| per DOF (dB) at which a periodic time-domain point counts
/// as on a branch segment (`segment_exits`): above the balance's truncation error where it is
/// trusted (H = 9 at ζ = 0.01: below 0.4 dB), below the gap to the next segment there (1.8 dB).
pub const SEGMENT_MATCH_DB: f64 = 0.5;

/// A time-domain jump out of periodic motion against the end of the branch segment the sweep was
/// on: the periodic point before the jump matched to a segment by its T per DOF, the segment
/// followed in the sweep direction with Hill's method to its first instability or fold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentExitDoc {
    /// `up` or `down`.
    pub direction: String,
    /// The last frequency before the jump (periodic there).
    pub jump_before: f64,
    /// The first frequency after it.
    pub jump_after: f64,
    /// max over DOFs of |T(branch) − T(time domain)| at `jump_before` (dB); null when no stable
    /// segment lies within [`SEGMENT_MATCH_DB`] (or the branch ends before the segment does).
    pub match_db: Option<f64>,
    /// Ω where that segment ends; null without a match or when the branch ends first.
    pub exit: Option<f64>,
    /// What ends it: `fold`, `branch_point`, `period_doubling` or `neimark_sacker`.
    pub cause: Option<String>,
    /// Distance of `exit` from the jump's interval in frequency steps (0 inside, ≤ 1 within one).
    pub steps_away: Option<f64>,
}

/// The extent of an isola search (continuation::isola_search), so that "none found" is evidence.
///
/// Its keys are checked as everywhere else: serde's `deny_unknown_fields` on a struct with a
/// flattened member rejects every key that neither this struct nor [`SearchCounts`] takes (the
/// engine's struct itself cannot deny unknown keys, as it only sees its own).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IsolaSearchDoc {
    /// The parameter of the homotopy (`zeta`).
    pub parameter: String,
    /// Its value, the target of the search.
    pub value: f64,
    /// The connected configuration the homotopy started from, if one was used.
    pub homotopy_from: Option<f64>,
    /// Probe frequencies before refinement.
    pub base_grid_points: usize,
    /// Probe frequencies in all.
    pub grid_points: usize,
    /// Folds of the main branch around which the grid was refined.
    pub refined_at: Vec<f64>,
    /// Smallest and largest relative spacing ΔΩ/Ω of the probes.
    pub spacing: [f64; 2],
    /// Random seeds per probe, and the seed of their streams.
    pub random_seeds_per_probe: usize,
    /// Seed of the random streams.
    pub seed: u64,
    /// The engine's counters as it reports them, flattened here: deflated Newton solves
    /// (`seeds`) and how they ended (`outcomes`), homotopy paths, known (main-branch) roots
    /// deflated, duplicates, untraced roots, branch points switched at, rounds of probing.
    #[serde(flatten)]
    pub counts: SearchCounts,
    /// Branches traced at neighbouring ζ whose crossings were seeds.
    pub neighbour_branches: usize,
    /// For each isola, the curve of its folds continued in ζ upward from the target.
    pub fold_curves: Vec<FoldCurveDoc>,
    /// When the search ran at a lower H first and carried its isolas up: that search and the
    /// carrying (absent for a search at the traced H only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carried: Option<CarriedDoc>,
    /// For each detached branch found, its check as a true periodic orbit and, when asked for,
    /// against the balance at a higher H (absent when no check was made).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub checks: Vec<CurveCheckDoc>,
}

/// The search at a low H whose isolas were carried up to the traced H, and where the traced H
/// was probed itself (qzs_model::response::isolas).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarriedDoc {
    /// The H of the low search.
    pub low_harmonics: usize,
    /// Its probe frequencies.
    pub low_grid_points: usize,
    /// Its counters (the same fields as the search's own, above).
    pub low_counts: SearchCounts,
    /// The ζ its homotopy started from (`null`: none).
    pub low_homotopy_from: Option<f64>,
    /// Its responses at neighbouring ζ whose crossings were seeds.
    pub low_neighbour_branches: usize,
    /// Each isola of the low search, and how its points were carried.
    pub low_isolas: Vec<LowIsolaDoc>,
    /// The Ω windows the deflated search at the traced H probed, each [from, to].
    pub windows: Vec<[f64; 2]>,
    /// Why these windows: the rule that chose them.
    pub window_rule: String,
}

/// One isola of the low search carried up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LowIsolaDoc {
    /// Its Ω span at the low H.
    pub span: [f64; 2],
    /// Points carried to the traced H, of `points_tried`.
    pub points_carried: usize,
    /// Points tried.
    pub points_tried: usize,
    /// For each point not carried, the H whose solve failed.
    pub failed_at: Vec<usize>,
}

/// A detached branch checked as a true periodic orbit (qzs_model::stability::confirm) and
/// against the balance at a higher H.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveCheckDoc {
    /// Id of the branch in `branches`.
    pub branch: usize,
    /// Its Ω span.
    pub span: [f64; 2],
    /// Points shot (evenly spread over the branch).
    pub points_shot: usize,
    /// Of these, the ones whose shooting converged to the balance's orbit.
    pub points_confirmed: usize,
    /// Why each shot's Newton stopped, in the order of the points: `converged`,
    /// `max_iterations`, `singular` or `diverged`.
    pub shot_stops: Vec<String>,
    /// Largest relative period-map residual over the points shot (null when none was shot).
    pub largest_residual: Option<f64>,
    /// Largest relative distance of a shot orbit's state from the balance's.
    pub largest_distance: Option<f64>,
    /// Confirmed points whose count of unstable multipliers equals the balance's (null
    /// without the balance's stability).
    pub stability_agrees: Option<usize>,
    /// Every point shot converged to the balance's orbit with residual ≤ the tolerance; a
    /// branch not confirmed is flagged, not dropped.
    pub confirmed: bool,
    /// The same branch at a higher H, when checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub higher: Option<HigherHarmonicsDoc>,
}

/// A branch carried to a higher H and traced closed there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HigherHarmonicsDoc {
    /// That H.
    pub harmonics: usize,
    /// Its Ω span there (null when it could not be carried or traced closed).
    pub span: Option<[f64; 2]>,
    /// Largest difference of the span's ends from the traced H's.
    pub difference: Option<f64>,
    /// `difference` ≤ `tolerance`.
    pub agrees: bool,
    /// The tolerance on the span's ends.
    pub tolerance: f64,
}

/// Two-parameter continuation of one isola fold in (Ω, ζ) (continuation::FoldCurve).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FoldCurveDoc {
    /// Id of the isola in `branches`.
    pub branch: usize,
    /// Ω of the fold the curve starts from, at the target ζ.
    pub start_omega: f64,
    /// [ζ, Ω] where ζ turns along the curve: the isola's folds meet there, and beyond it
    /// they no longer exist (the isola shrinks to a point or merges with another branch).
    pub turns: Vec<[f64; 2]>,
    /// [ζ, Ω] of the curve's last point, if it could be traced.
    pub end: Option<[f64; 2]>,
    /// Why the continuation stopped (or why it could not start).
    pub stop: String,
}

/// A predicted jump of a slow sweep: exit from the stable segment at a located point, how the
/// motion integrated just past it settles, and the landing when it settles period-1 on a stable
/// solution of the balance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JumpDoc {
    /// `up` or `down`.
    pub direction: String,
    /// Ω of the located point where the sweep leaves its stable segment.
    pub omega: f64,
    /// What ends the segment: `fold`, `branch_point`, `period_doubling` or `neimark_sacker`.
    pub cause: String,
    /// T per DOF at the exit (dB).
    pub t_db: Vec<f64>,
    /// Ω of the landing solution; null when the motion does not settle period-1 on a stable
    /// solution of the balance (see `settled` and `balance_stability`).
    pub lands_at: Option<f64>,
    /// Stability label of the landing solution (`stable` or `marginal`).
    pub landing_stability: Option<Stability>,
    /// T(landing) − T(exit) per DOF (dB); empty without a landing.
    pub delta_t_db: Vec<f64>,
    /// How the motion integrated just past the exit settled (absent in older files, when the
    /// landings were not integrated (`provenance.landings`), and when the integration failed: see
    /// `settle_error`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled: Option<SettledDoc>,
    /// Why the integration failed (e.g. the state became non-finite).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_error: Option<String>,
    /// With period-1 motion: Hill's label of the solution Newton reaches on the balance from the
    /// motion's Fourier coefficients (`unstable`: the balance does not represent the settled motion,
    /// so it is no landing); null when Newton did not converge or the motion is not period-1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub balance_stability: Option<Stability>,
}

/// The time integration past a predicted exit (qzs_model::stability::jumps::Settled).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettledDoc {
    /// Ω of the integration: the exit's Ω · (1 ± 1e-3).
    pub omega: f64,
    /// `{"kind": "periodic"}` (period-1), `{"kind": "subharmonic", "period": k}` or
    /// `{"kind": "not_periodic"}` (no period-k return within the cap), as in `time_domain`.
    pub status: Status,
    /// Periods integrated until the return (the cap when not periodic).
    pub periods: usize,
    /// Last relative stroboscopic change for the k of the status (k = 1 when not periodic); null
    /// if not finite.
    pub strobe_change: Option<f64>,
    /// Fundamental transmissibility per DOF of the settled motion (dB).
    pub t_db: Vec<f64>,
    /// With `not_periodic`: what the motion is, from further periods (absent in older files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionDoc>,
}

/// What motion that settles to no period-k orbit is (qzs_model::stability::motion::Motion).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionDoc {
    /// `{"kind": "periodic", "period": k}`, `{"kind": "transient"}`, `{"kind": "quasi_periodic"}`,
    /// `{"kind": "chaotic"}` or `{"kind": "undetermined"}`.
    pub verdict: MotionKind,
    /// K of the 0-1 test for chaos (≈ 0 regular, ≈ 1 chaotic); null when not needed.
    pub k: Option<f64>,
    /// Strongest stroboscopic frequency, cycles per forcing period; null without the 0-1 test.
    pub frequency: Option<f64>,
    /// Stroboscopic spread of the second half of the further periods over the first.
    pub spread_ratio: Option<f64>,
    /// Further periods integrated.
    pub periods: usize,
}

/// Where the prediction of one slow sweep ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictionEndDoc {
    /// `up` or `down`.
    pub direction: String,
    /// Why nothing more is predicted.
    pub end: SweepEndDoc,
}

/// Why the prediction of a slow sweep ends (qzs_model::stability::jumps::SweepEnd).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum SweepEndDoc {
    /// The sweep follows the branch to its end on the end of the range, Ω.
    RangeEnd {
        /// Ω of that end.
        omega: f64,
    },
    /// The branch does not reach `start`, the range end where the sweep starts; its nearest end
    /// is at Ω, where the trace stopped (`stop`; null: the branch begins there).
    NotEntered {
        /// The range end where the sweep starts.
        start: f64,
        /// Ω of the branch end.
        omega: f64,
        /// Why the trace stopped there.
        stop: Option<StopKind>,
    },
    /// The branch is unstable where the sweep enters it.
    UnstableEntry {
        /// Ω of the entry.
        omega: f64,
    },
    /// The sweep follows the branch to its end at Ω, before the end of the range.
    BranchStopped {
        /// Ω of the branch end.
        omega: f64,
        /// Why the trace stopped there (null: the branch begins there).
        stop: Option<StopKind>,
    },
    /// The branch becomes unstable between two points (Ω, in sweep order) with nothing located
    /// between them.
    UnlocatedChange {
        /// Ω of the last stable and the first unstable point.
        between: [f64; 2],
    },
    /// Ω turns back between two points with no located fold.
    UnlocatedTurn {
        /// Ω of the two points.
        between: [f64; 2],
    },
    /// The last jump does not land on a stable solution on another segment of the branch.
    NotFollowed,
    /// The landing of the last jump was not integrated (`provenance.landings` = `none`).
    LandingNotIntegrated,
    /// `max_jumps` (8) jumps were followed (qzs_model::stability::JumpSettings).
    MaxJumps,
}

fn small_kinematics() -> String {
    "small".into()
}

/// The record of `--harmonics auto`: each H tried with the change of T to the next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicSelection {
    /// The tolerance `--tol` on the change, in dB.
    pub tolerance_db: f64,
    /// The tolerance on the largest move of a fold between H and H + 2, in Ω (absent in older
    /// files, which compared T only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fold_tolerance: Option<f64>,
    /// Whether both changes fell below their tolerances (false: `--max-harmonics` was reached).
    pub converged: bool,
    /// Every H tried: points and folds of its branch, the change in dB to H + 2 and where, the
    /// fold count of H + 2 and the largest move of a fold.
    pub history: Vec<OrderStep>,
}

/// Runge-Kutta frequency sweeps of the equations of motion (qzs_model::time_domain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeDomain {
    /// One sweep per direction: settings, per-frequency steady states, detected jumps.
    pub sweeps: Vec<SweepResult>,
}

/// Tool, parameters, tolerances and harmonics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// `qzs-cont`.
    pub tool: String,
    /// The tool's version (Cargo package version).
    pub tool_version: String,
    /// `paper` for the built-in parameter set, else the `--params` path as given.
    pub params_source: String,
    /// Command-line overrides applied on top of the parameter source.
    pub overrides: Overrides,
    /// The hexapod's complete parameter set, after the overrides (format of data/paper.json);
    /// absent for the strut model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<Params>,
    /// Values derived from the hexapod's parameters; absent for the strut model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derived: Option<Derived>,
    /// The 1-DOF strut model's parameters (format of data/strut.json), after the overrides, when
    /// the document is of `--model strut`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strut_model: Option<StrutModel>,
    /// The model file as read (its keys, as JSON), when the document is of `--model-file`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_file: Option<crate::model_file::spec::Spec>,
    /// The continuation parameter and its range.
    pub continuation: ContinuationInfo,
    /// Harmonic layout of the balance.
    pub harmonics: HarmonicLayout,
    /// AFT samples per period of the balance; absent for a closed-form balance and for
    /// documents without one (sweeps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Strut kinematics: `small` (δ̄ = J ū, the paper's) or `exact`.
    #[serde(default = "small_kinematics")]
    pub kinematics: String,
    /// How `--harmonics auto` chose H, when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub harmonic_selection: Option<HarmonicSelection>,
    /// The Floquet method of the points' stability (`hill` or `monodromy`); absent without
    /// stability, and in files from builds before the field (whose stability is Hill's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floquet: Option<FloquetMethod>,
    /// Whether the landings of the predicted jumps were integrated (`integrate`) or not
    /// (`none`); absent without predicted jumps, and in files from builds before the field
    /// (whose landings were integrated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landings: Option<crate::stability::Landings>,
    /// Every tolerance and step bound of the continuation engine.
    pub settings: Settings,
}

/// Command-line overrides (`null`/`false` when not given).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Overrides {
    /// `--zeta`.
    pub zeta: Option<f64>,
    /// `--eta`.
    pub eta: Option<f64>,
    /// `--linear`.
    pub linear: bool,
    /// `--k1` (strut model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k1: Option<f64>,
    /// `--k3` (strut model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k3: Option<f64>,
    /// `--force` (strut model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<f64>,
    /// `--set KEY=VALUE` (model files), in the order applied.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub set: Vec<String>,
}

/// Quantities derived from the parameter set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derived {
    /// Strut law used: `cubic`, `exact` or `linear`.
    pub law: String,
    /// Magnet coefficient α (α_QZS unless set).
    pub alpha: f64,
    /// Cubic coefficient γ used by the cubic law.
    pub gamma: f64,
    /// Taylor value f̄'''(0)/6 of the exact law, for reference.
    pub gamma_taylor: f64,
    /// Excitation amplitudes F̄_0 per DOF.
    pub excitation: Vec<f64>,
    /// Natural frequencies Ω of the linear counterpart, ascending.
    pub linear_natural_frequencies: Vec<f64>,
}

/// The continuation parameter and its range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContinuationInfo {
    /// `omega`, or for `trace --vary` its key (`forcing.scale`, `zeta`, `gamma`).
    pub parameter: String,
    /// `--from`.
    pub from: f64,
    /// `--to`.
    pub to: f64,
    /// For `trace --vary`: the fixed Ω (`--omega`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega: Option<f64>,
}

/// Kind of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchKind {
    /// Traced from the low-frequency (or start) solution.
    Main,
    /// A branch off the main one (not connected to it in the traced range), closed or open.
    Isola,
    /// Found by `isolas` but connected to the main branch (through a branch point, or crossing
    /// it at a probe frequency): not detached.
    Connected,
}

/// One traced branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BranchDoc {
    /// Index in `branches`.
    pub id: usize,
    /// `main` or `isola`.
    pub kind: BranchKind,
    /// Whether the branch closed on itself.
    pub closed: bool,
    /// Why tracing stopped.
    pub stop: StopDoc,
    /// Points in arclength order.
    pub points: Vec<PointDoc>,
    /// Located special points in arclength order.
    pub special_points: Vec<SpecialDoc>,
    /// With a model file, on the main branch: the located peak of each DOF's first-harmonic
    /// amplitude ([`super::peaks`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peaks: Option<Vec<PeakDoc>>,
}

/// The peak of one DOF's first-harmonic amplitude along a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeakDoc {
    /// The DOF's name.
    pub dof: String,
    /// Ω at the peak.
    pub omega: f64,
    /// The first-harmonic amplitude √(cos1² + sin1²) there.
    pub amplitude: f64,
    /// How it was found.
    pub found: PeakFound,
}

/// How a [`PeakDoc`] was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeakFound {
    /// Located on the branch to the event tolerance.
    Converged,
    /// Located, but the locator's budget ended first.
    Budget,
    /// The locator's corrector failed: the best trial.
    Corrector,
    /// The largest point is an end of the branch (a peak at a bound of the range).
    End,
    /// The locator found nothing above the largest point: that point.
    Point,
}

/// Why tracing stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopDoc {
    /// `parameter_bound`, `max_steps`, `min_step` or `closed_loop`.
    pub reason: StopKind,
    /// The bound reached (for `parameter_bound`).
    pub bound: Option<f64>,
    /// Ω of the last point.
    pub omega: f64,
    /// For `trace --vary`: the continued parameter's value at the last point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<f64>,
    /// Residual norm of the last corrector solve (null if not finite).
    pub residual_norm: Option<f64>,
}

impl StopDoc {
    /// The continued parameter λ at the last point: `parameter` for `trace --vary`, else Ω.
    pub fn lambda(&self) -> f64 {
        self.parameter.unwrap_or(self.omega)
    }
}

/// Stop reasons.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopKind {
    /// The end of the Ω range was reached.
    ParameterBound,
    /// `--max-steps` accepted steps.
    MaxSteps,
    /// The step fell below `--ds-min`.
    MinStep,
    /// The branch came back to its start.
    ClosedLoop,
    /// The path turned back over states it had already passed (it crossed onto a neighbouring
    /// segment and followed it backwards); it stops there, before the end of the range.
    Retraced,
    /// An observer of the accepted points stopped the run (the engine's
    /// `StopReason::Observer`); the points up to there are valid.
    Observer,
}

/// Stability label of a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    /// All Floquet multipliers inside the unit circle.
    Stable,
    /// A multiplier outside the unit circle.
    Unstable,
    /// A multiplier on the unit circle (within tolerance).
    Marginal,
    /// Not computed, or not decided: the checks of the multipliers failed (the point's
    /// `floquet.unresolved` says why).
    Unknown,
}

impl Stability {
    /// The label as written in the JSON and CSV files and printed in the summary.
    pub fn name(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Unstable => "unstable",
            Stability::Marginal => "marginal",
            Stability::Unknown => "unknown",
        }
    }
}

/// Floquet data of a point, when stability was computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Floquet {
    /// Multipliers as [re, im] pairs.
    pub multipliers: Vec<[f64; 2]>,
    /// The method that gave them (`hill` or `monodromy`): the requested one, or the other where
    /// the requested one failed its checks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    /// Relative residual of Liouville's formula, |Π μ_i / exp(−∫₀ᵀ tr(M⁻¹C) dt) − 1|.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub liouville: Option<f64>,
    /// Why the label is `unknown`: the checks that failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unresolved: Option<String>,
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointDoc {
    /// Excitation frequency Ω.
    pub omega: f64,
    /// For `trace --vary`: the value of the continued parameter (`continuation.parameter`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<f64>,
    /// HB coefficients: one array per block of `coefficients`, each with one value per DOF of `dofs`.
    pub state: Vec<Vec<f64>>,
    /// Transmissibility per DOF in dB (Eq. 16).
    pub t_db: Vec<f64>,
    /// With a model file: the first-harmonic amplitude √(cos1² + sin1²) per DOF
    /// ([`super::amplitude`]); absent for the built-in models.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<Vec<f64>>,
    /// With a model file: max over the period of |u| per DOF; absent for the built-in models.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak: Option<Vec<f64>>,
    /// With a base-excited model file: the motion relative to the ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseResponseDoc>,
    /// Stability label.
    pub stability: Stability,
    /// Floquet multipliers, when computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floquet: Option<Floquet>,
    /// Arclength step that reached this point (0 for the first).
    pub ds: f64,
    /// Corrector iterations.
    pub newton_iterations: usize,
    /// ∞-norm of the residual (null if not finite).
    pub residual_norm: Option<f64>,
}

impl PointDoc {
    /// The continued parameter λ here: `parameter` for `trace --vary`, else Ω.
    pub fn lambda(&self) -> f64 {
        self.parameter.unwrap_or(self.omega)
    }
}

/// The absolute motion u_abs = u + r y of a base-excited model file's orbit (y the base
/// displacement, r the influence vector), per DOF and then per output (an output's r is w·r).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseResponseDoc {
    /// The first-harmonic amplitude of u_abs.
    pub absolute_amplitude: Vec<f64>,
    /// max over the period of |u_abs|.
    pub absolute_peak: Vec<f64>,
    /// The displacement transmissibility |u_abs,1| / Y (first harmonic; Y = A/Ω² for an
    /// acceleration base).
    pub transmissibility: Vec<f64>,
}

/// Type of a special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpecialType {
    /// Limit point in Ω (saddle-node): where slow sweeps jump.
    Fold,
    /// Branch point (two branches cross; also a real Floquet multiplier through +1 without a fold,
    /// e.g. symmetry breaking).
    BranchPoint,
    /// A real Floquet multiplier through −1: a period-2 orbit branches off.
    PeriodDoubling,
    /// A complex pair of Floquet multipliers across the unit circle: quasi-periodic motion.
    NeimarkSacker,
    /// T of one DOF crosses 0 dB.
    ZeroDbCrossing,
    /// Another located monitor event.
    Event,
}

impl SpecialType {
    /// Whether stability can change here (the plot splits line styles at these points).
    pub fn is_bifurcation(self) -> bool {
        matches!(
            self,
            Self::Fold | Self::BranchPoint | Self::PeriodDoubling | Self::NeimarkSacker
        )
    }
}

/// A located special point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecialDoc {
    /// Its type.
    #[serde(rename = "type")]
    pub kind: SpecialType,
    /// For `zero_db_crossing`: the DOF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dof: Option<String>,
    /// For `event`: the monitor's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Ω at the point.
    pub omega: f64,
    /// For `trace --vary`: the value of the continued parameter there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameter: Option<f64>,
    /// HB coefficients, as in points.
    pub state: Vec<Vec<f64>>,
    /// Transmissibility per DOF in dB.
    pub t_db: Vec<f64>,
    /// With a model file: the first-harmonic amplitude per DOF at the point (as the points').
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<Vec<f64>>,
    /// With a model file: max over the period of |u| per DOF at the point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak: Option<Vec<f64>>,
    /// With a base-excited model file: the motion relative to the ground at the point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseResponseDoc>,
    /// It lies between `points[after_point]` and `points[after_point + 1]`.
    pub after_point: usize,
    /// Error bound on Ω from the locator (null if not finite).
    pub accuracy: Option<f64>,
    /// Whether the locator converged.
    pub converged: bool,
    /// Coincident crossings at a located stability change (a complex pair counts once): 2 for
    /// two real multipliers through +1 at once. Written only when above 1.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub multiplicity: usize,
}

impl SpecialDoc {
    /// The continued parameter λ here: `parameter` for `trace --vary`, else Ω.
    pub fn lambda(&self) -> f64 {
        self.parameter.unwrap_or(self.omega)
    }
}

fn one() -> usize {
    1
}

fn is_one(m: &usize) -> bool {
    *m == 1
}

/// Closed-form transmissibility of the linear counterpart on a log-spaced Ω grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearCurve {
    /// Grid of Ω.
    pub omega: Vec<f64>,
    /// T in dB: one array per grid point, one value per DOF.
    pub t_db: Vec<Vec<f64>>,
}

/// What a JSON text is, by its top-level keys: "trace file", "figure file", "hexapod parameter
/// file" (data/paper.json) or "strut parameter file" (data/strut.json); None when it is none of
/// them (or not a JSON object).
pub fn file_kind(text: &str) -> Option<&'static str> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    let object = value.as_object()?;
    match object.get("schema").and_then(|s| s.as_str()) {
        Some(SCHEMA) => return Some("trace file"),
        Some(FIGURE_SCHEMA) => return Some("figure file"),
        Some(MODES_SCHEMA) => return Some("nonlinear-modes file"),
        _ => {}
    }
    let has = |keys: &[&str]| keys.iter().any(|k| object.contains_key(*k));
    if has(&["strut", "hexapod", "payload", "excitation"]) {
        Some("hexapod parameter file")
    } else if has(&["k1", "k3", "force"]) {
        Some("strut parameter file")
    } else {
        None
    }
}

/// `Some(v)` when finite, else `None` (JSON has no NaN or infinity).
pub fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The name of a strut law as documents and messages spell it.
pub fn law_name(law: LawKind) -> &'static str {
    match law {
        LawKind::Cubic => "cubic",
        LawKind::Exact => "exact",
        LawKind::Linear => "linear",
    }
}

/// Why a text is not a readable document; the messages name the JSON field.
#[derive(Debug, thiserror::Error)]
pub enum DocumentError {
    /// The text is another of the tool's files (see [`file_kind`]).
    #[error("this is a {0}, not a trace file (written by `trace --out`, `sweep --out` or `isolas --out`)")]
    OtherKind(&'static str),
    /// The JSON does not match the schema; `at` is the JSON path (empty for the whole text).
    #[error("malformed trace file{}: {message}", if at.is_empty() { String::new() } else { format!(" at `{at}`") })]
    Malformed {
        /// The JSON path of the offending field, empty when the whole text is at fault.
        at: String,
        /// What was expected, in the file's terms.
        message: String,
    },
    /// A schema or version this library does not read ([`READABLE_VERSIONS`]).
    #[error("schema {schema} version {version} is not supported; this tool reads {SCHEMA} versions 1 and {SCHEMA_VERSION}")]
    Unsupported {
        /// The document's `schema`.
        schema: String,
        /// The document's `schema_version`.
        version: u32,
    },
    /// Array lengths or values that do not fit together.
    #[error("inconsistent trace file: {0}")]
    Inconsistent(String),
    /// serde_json could not write the document.
    #[error("cannot serialise the JSON document: {0}")]
    Serialise(serde_json::Error),
}

impl Document {
    /// The document as pretty-printed JSON with a trailing newline.
    ///
    /// # Errors
    /// [`DocumentError::Serialise`] when serde_json fails.
    pub fn to_json(&self) -> Result<String, DocumentError> {
        let mut text = serde_json::to_string_pretty(self).map_err(DocumentError::Serialise)?;
        text.push('\n');
        Ok(text)
    }

    /// Parses a document of a version in [`READABLE_VERSIONS`] and checks its array sizes.
    ///
    /// # Errors
    /// [`DocumentError::OtherKind`] for a figure or parameter file, [`DocumentError::Malformed`]
    /// naming the JSON field, [`DocumentError::Unsupported`] for another schema or version, and
    /// [`DocumentError::Inconsistent`] when sizes or values do not fit together.
    pub fn from_json(text: &str) -> Result<Self, DocumentError> {
        if let Some(kind) = file_kind(text).filter(|k| *k != "trace file") {
            return Err(DocumentError::OtherKind(kind));
        }
        let de = &mut serde_json::Deserializer::from_str(text);
        let doc: Document = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            DocumentError::Malformed {
                at: if matches!(path.as_str(), "?" | ".") {
                    String::new()
                } else {
                    path
                },
                message: crate::params::plain_json_message(&e.into_inner().to_string()),
            }
        })?;
        if doc.schema != SCHEMA || !READABLE_VERSIONS.contains(&doc.schema_version) {
            return Err(DocumentError::Unsupported {
                schema: doc.schema,
                version: doc.schema_version,
            });
        }
        doc.check()?;
        Ok(doc)
    }

    /// Consistency of array lengths and values, so plotting and summaries cannot index out of range.
    fn check(&self) -> Result<(), DocumentError> {
        let n = self.dofs.len();
        let m = self.coefficients.len();
        let bad = |what: String| Err(DocumentError::Inconsistent(what));
        if n == 0 {
            return bad("`dofs` is empty".into());
        }
        for b in &self.branches {
            if b.points.is_empty() {
                return bad(format!("branch {} has no points", b.id));
            }
            for (i, p) in b.points.iter().enumerate() {
                let shape_ok =
                    p.t_db.len() == n && p.state.len() == m && p.state.iter().all(|s| s.len() == n);
                if !shape_ok {
                    return bad(format!("branch {} point {i}: `t_db`/`state` sizes differ from `dofs`/`coefficients`", b.id));
                }
                if !(p.omega.is_finite() && p.omega > 0.0) {
                    return bad(format!(
                        "branch {} point {i}: omega must be finite and > 0",
                        b.id
                    ));
                }
            }
            for (i, s) in b.special_points.iter().enumerate() {
                if s.t_db.len() != n
                    || s.after_point >= b.points.len()
                    || !(s.omega.is_finite() && s.omega > 0.0)
                {
                    return bad(format!(
                        "branch {} special point {i}: bad size, index or omega",
                        b.id
                    ));
                }
            }
        }
        if let Some(l) = &self.linear_counterpart {
            if l.omega.len() != l.t_db.len() || l.t_db.iter().any(|t| t.len() != n) {
                return bad("`linear_counterpart` sizes differ".into());
            }
        }
        for (k, sweep) in self.time_domain.iter().flat_map(|t| &t.sweeps).enumerate() {
            let sizes_ok = sweep.points.iter().all(|p| {
                p.t_ns_db.len() == n
                    && p.fundamental_db.len() == n
                    && p.omega.is_finite()
                    && p.omega > 0.0
            });
            if !sizes_ok {
                return bad(format!(
                    "time_domain sweep {k}: a point's size or omega is bad"
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Document {
        let point = |omega: f64, t: f64| PointDoc {
            omega,
            parameter: None,
            state: vec![vec![0.1, 0.2], vec![-0.3, 1e-17]],
            t_db: vec![t, t - 1.0],
            amplitude: None,
            peak: None,
            base: None,
            stability: Stability::Unknown,
            floquet: None,
            ds: 0.01,
            newton_iterations: 2,
            residual_norm: Some(1e-13),
        };
        Document {
            schema: SCHEMA.into(),
            schema_version: SCHEMA_VERSION,
            provenance: Provenance {
                tool: "qzs-cont".into(),
                tool_version: "0".into(),
                params_source: "paper".into(),
                overrides: Overrides {
                    zeta: None,
                    eta: Some(0.01),
                    linear: false,
                    k1: None,
                    k3: None,
                    force: None,
                    set: Vec::new(),
                },
                parameters: Some(Params::paper()),
                derived: Some(Derived {
                    law: "cubic".into(),
                    alpha: 0.1,
                    gamma: 0.067,
                    gamma_taylor: 0.076,
                    excitation: vec![1.0, 2.0],
                    linear_natural_frequencies: vec![0.7, 1.0],
                }),
                strut_model: None,
                model_file: None,
                continuation: ContinuationInfo {
                    parameter: "omega".into(),
                    from: 0.01,
                    to: 10.0,
                    omega: None,
                },
                harmonics: HarmonicLayout::FIRST,
                samples: None,
                kinematics: "small".into(),
                harmonic_selection: None,
                floquet: None,
                landings: None,
                settings: Settings::default(),
            },
            dofs: vec!["Fx".into(), "Fy".into()],
            outputs: Vec::new(),
            coefficients: vec!["cos1".into(), "sin1".into()],
            branches: vec![BranchDoc {
                id: 0,
                kind: BranchKind::Main,
                closed: false,
                stop: StopDoc {
                    reason: StopKind::ParameterBound,
                    bound: Some(10.0),
                    omega: 10.0,
                    parameter: None,
                    residual_norm: None,
                },
                points: vec![point(0.01, 0.3), point(0.1 + 0.2, 3.0), point(10.0, -34.0)],
                special_points: vec![SpecialDoc {
                    kind: SpecialType::ZeroDbCrossing,
                    dof: Some("Fx".into()),
                    name: None,
                    omega: 1.25,
                    parameter: None,
                    state: vec![vec![0.0, 0.0], vec![0.0, 0.0]],
                    t_db: vec![0.0, -1.0],
                    amplitude: None,
                    peak: None,
                    base: None,
                    after_point: 1,
                    accuracy: Some(1e-12),
                    converged: true,
                    multiplicity: 1,
                }],
                peaks: None,
            }],
            linear_counterpart: Some(LinearCurve {
                omega: vec![0.01, 10.0],
                t_db: vec![vec![0.0, 0.0], vec![-30.0, -30.0]],
            }),
            time_domain: None,
            predicted_jumps: None,
            prediction_ends: None,
            isola_search: None,
            segment_exits: None,
            warnings: Vec::new(),
        }
    }

    #[test]
    fn round_trip_is_exact_and_byte_identical() {
        let doc = sample();
        let text = doc.to_json().unwrap();
        let back = Document::from_json(&text).unwrap();
        assert_eq!(back, doc);
        assert_eq!(back.to_json().unwrap(), text);
    }

    /// `provenance.floquet` is written where stability was computed, after `harmonic_selection`
    /// and before `settings`; a file without it (from a build before the field, or without
    /// stability) reads as `None` and writes back to the same bytes; an unknown method is an
    /// error naming the value.
    #[test]
    fn the_floquet_method_is_optional_in_the_provenance() {
        let mut doc = sample();
        let older = doc.to_json().unwrap();
        assert!(!older.contains("\"floquet\": \""), "{older}");
        let read = Document::from_json(&older).unwrap();
        assert_eq!(read.provenance.floquet, None);
        assert_eq!(read.to_json().unwrap(), older);
        doc.provenance.floquet = Some(FloquetMethod::Monodromy);
        let text = doc.to_json().unwrap();
        let at = |key: &str| text.find(key).unwrap_or_else(|| panic!("{key} in {text}"));
        assert!(at("\"kinematics\"") < at("\"floquet\": \"monodromy\""));
        assert!(at("\"floquet\": \"monodromy\"") < at("\"settings\""));
        let back = Document::from_json(&text).unwrap();
        assert_eq!(back.provenance.floquet, Some(FloquetMethod::Monodromy));
        let bad = text.replacen("\"floquet\": \"monodromy\"", "\"floquet\": \"shooting\"", 1);
        let e = Document::from_json(&bad).unwrap_err().to_string();
        assert!(e.contains("shooting"), "{e}");
    }

    #[test]
    fn unknown_fields_and_versions_are_rejected() {
        let text = sample().to_json().unwrap();
        let extra = text.replacen("\"schema_version\"", "\"bogus\": 1, \"schema_version\"", 1);
        let e = Document::from_json(&extra).unwrap_err().to_string();
        assert!(e.contains("bogus"), "{e}");
        let v3 = text.replacen("\"schema_version\": 2", "\"schema_version\": 3", 1);
        assert!(Document::from_json(&v3)
            .unwrap_err()
            .to_string()
            .contains("version 3"));
    }

    /// A search record with every counter distinct, so a key read into the wrong field shows.
    fn searched() -> Document {
        let mut doc = sample();
        doc.isola_search = Some(IsolaSearchDoc {
            parameter: "zeta".into(),
            value: 0.01,
            homotopy_from: Some(0.1),
            base_grid_points: 450,
            grid_points: 470,
            refined_at: vec![0.7],
            spacing: [1e-3, 2e-2],
            random_seeds_per_probe: 64,
            seed: 1,
            counts: SearchCounts {
                seeds: 30_000,
                outcomes: continuation::isola_search::OutcomeCounts {
                    new_roots: 1,
                    known_root: 2,
                    max_iterations: 3,
                    stalled: 4,
                    singular: 5,
                    diverged: 6,
                },
                homotopy_paths: 7,
                known_roots: 8,
                duplicates: 9,
                untraced: 10,
                branch_points: 11,
                rounds: 12,
                starts_traced: 13,
                on_known_branch: 14,
            },
            neighbour_branches: 4,
            fold_curves: Vec::new(),
            carried: None,
            checks: Vec::new(),
        });
        doc
    }

    #[test]
    fn the_engine_counters_sit_flat_in_the_search_record_in_their_order() {
        let doc = searched();
        let text = doc.to_json().unwrap();
        let back = Document::from_json(&text).unwrap();
        assert_eq!(back, doc);
        assert_eq!(back.to_json().unwrap(), text);
        let keys = [
            "parameter",
            "value",
            "homotopy_from",
            "base_grid_points",
            "grid_points",
            "refined_at",
            "spacing",
            "random_seeds_per_probe",
            "\"seed\"",
            "\"seeds\"",
            "outcomes",
            "homotopy_paths",
            "known_roots",
            "duplicates",
            "untraced",
            "branch_points",
            "rounds",
            "starts_traced",
            "on_known_branch",
            "neighbour_branches",
            "fold_curves",
        ];
        let search = &text[text.find("\"isola_search\"").unwrap()..];
        let at: Vec<usize> = keys.iter().map(|k| search.find(k).unwrap()).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{search}");
        assert!(!search.contains("\"counts\""));
    }

    #[test]
    fn unknown_keys_in_the_search_record_are_rejected() {
        let text = searched().to_json().unwrap();
        for (before, label) in [
            ("\"rounds\"", "beside the counters"),
            ("\"neighbour_branches\"", "beside its own keys"),
        ] {
            let extra = text.replacen(before, &format!("\"bogus\": 1, {before}"), 1);
            let e = Document::from_json(&extra).unwrap_err().to_string();
            assert!(e.contains("bogus"), "{label}: {e}");
        }
    }
}
