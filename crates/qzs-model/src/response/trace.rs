//! The main-branch workflow: the harmonic balance of a [`TraceRequest`] (with the automatic choice
//! of H when asked for), traced in Ω (or, with [`TraceRequest::vary`], in another parameter at a
//! fixed Ω) from the better of two start guesses (falling back to the other, then to harmonic
//! enrichment), with the 0 dB onset monitors and the Floquet stability of
//! the request's method (by default Hill's for a small eigenproblem, the monodromy above and for
//! laws that depend on the rate unless they are too stiff for it: [`FloquetMethod::default_for`]); then its
//! document: the branch with its special points, the predicted jumps of slow sweeps (in Ω only), the
//! time-domain validation with the segment exits, fit-range and fold-cluster warnings and the linear counterpart,
//! and for a model file the amplitudes of every point ([`super::amplitude`]).

use super::amplitude::add_amplitudes;
use super::document::{
    finite, BranchDoc, BranchKind, Document, Floquet, HarmonicSelection, JumpDoc, LinearCurve,
    MotionDoc, PointDoc, PredictionEndDoc, SegmentExitDoc, SettledDoc, SpecialDoc, SpecialType,
    Stability, StopDoc, StopKind, SweepEndDoc, TimeDomain, WarningDoc, SCHEMA, SCHEMA_VERSION,
    SEGMENT_MATCH_DB,
};
use super::error::ResponseError;
use super::fold_clusters::fold_cluster_warnings;
use super::monitors::{dof_of_monitor, OnsetMonitors};
use super::peaks::located_peaks;
use super::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use super::resolution::stability_warnings;
use super::sweep::{run_sweeps, Directions, SweepTick};
use super::vary::Continued;
use crate::harmonic_order::{select_harmonics, OrderSettings};
use crate::kinematics::ExactKinematics;
use crate::params::{LawKind, Params};
use crate::platform::platform;
use crate::stability::{jump_exits, predict, JumpSettings, Landings, PredictedJump, SweepEnd};
use crate::strut::StrutLaw;
use crate::time_domain::Direction;
use crate::transmissibility::{linear_db, Transmissibility};
use continuation::{
    Branch, ChangeKind, Continuation, ContinuationError, Event, IterStatus, Located, Observer,
    Problem, Settings, SpecialKind, SpecialPoint, Stability as FloquetLabel, StopReason,
    CORNER_ANGLE,
};
use periodic::balance::{HarmonicBalance, HbParameter, Operating};
use periodic::elongation::Kinematics;
use periodic::law::ForceLaw;
use periodic::layout::{Coefficient, HarmonicLayout};
use periodic::provider::{FloquetMethod, Provider};

/// Points of the linear-counterpart overlay (log-spaced).
const LINEAR_SAMPLES: usize = 400;

pub(crate) fn coefficient_name(c: Coefficient) -> String {
    match c {
        Coefficient::Constant => "const".into(),
        Coefficient::Cos(k) => format!("cos{k}"),
        Coefficient::Sin(k) => format!("sin{k}"),
    }
}

/// ∞-norm of the residual of `x` at `op`.
fn residual_norm(hb: &HarmonicBalance<StrutLaw>, x: &[f64], op: &Operating) -> f64 {
    let mut r = vec![0.0; hb.dim()];
    hb.evaluate(x, op, Some(&mut r), None);
    r.iter().fold(0.0_f64, |m, v| {
        if v.is_finite() {
            m.max(v.abs())
        } else {
            f64::INFINITY
        }
    })
}

/// Start guesses at `op`, the better first: the model's low-frequency guess, and the
/// mass-dominated high-frequency response Ū₁ = −F̄₀/Ω², which serves traces that start high
/// (`from` > `to`).
pub(super) fn start_guesses(hb: &HarmonicBalance<StrutLaw>, op: &Operating) -> Vec<Vec<f64>> {
    let (op, omega) = (*op, op.omega);
    let low = hb.low_frequency_guess(&op);
    let mut high = vec![0.0; hb.dim()];
    let n = hb.dofs();
    if let Some(cos) = hb.layout().index_of(Coefficient::Cos(1)) {
        for (d, f) in hb.excitation(&op).iter().enumerate() {
            high[cos * n + d] = -f / (omega * omega);
        }
    }
    let mut guesses = vec![low, high];
    guesses.sort_by(|a, b| residual_norm(hb, a, &op).total_cmp(&residual_norm(hb, b, &op)));
    guesses
}

/// Most doublings of the distance to `from` tried for the entry start: Ω₀ = `from`/2^j upward,
/// `from`·2^j downward, j = 1 … `ENTRY_DOUBLINGS`.
pub const ENTRY_DOUBLINGS: u32 = 4;

/// The start by harmonic enrichment at `op` (H = 1, 3, … solved in turn, which serves many
/// harmonics at light damping), for H > 1.
fn enriched(hb: &HarmonicBalance<StrutLaw>, op: &Operating) -> Option<Vec<f64>> {
    (hb.layout().max_harmonic > 1)
        .then(|| hb.enriched_start(op))
        .flatten()
}

/// Where the start guesses of the runs of `engine` are made at λ: the balance's own parameter
/// values, at the engine's Ω, with λ in the engine's lens entry (for a run in Ω, the balance's
/// own values at Ω = λ, whatever other values the engine runs at).
fn operating_of(
    hb: &HarmonicBalance<StrutLaw>,
    engine: &Continuation<'_, HarmonicBalance<StrutLaw>>,
) -> impl Fn(f64) -> Operating + Copy {
    let (omega, parameter) = (
        engine.parameters_at(0.0)[0],
        HbParameter::ALL[engine.lens()],
    );
    let own = hb.operating();
    move |lambda| own.with(HbParameter::Omega, omega).with(parameter, lambda)
}

/// The candidate starts at the values `lambdas` of the continued parameter (operating points
/// `at`), cheapest first: [`start_guesses`] at each, then the enriched start at each (made only
/// when reached).
fn candidates<'h>(
    hb: &'h HarmonicBalance<StrutLaw>,
    at: impl Fn(f64) -> Operating + Copy + 'h,
    lambdas: impl Iterator<Item = f64> + Clone + 'h,
) -> impl Iterator<Item = (f64, Vec<f64>)> + 'h {
    let plain = lambdas
        .clone()
        .flat_map(move |l| start_guesses(hb, &at(l)).into_iter().map(move |g| (l, g)));
    plain.chain(lambdas.filter_map(move |l| enriched(hb, &at(l)).map(|g| (l, g))))
}

/// Largest difference max|x − x_entry| (relative to max(max|x_entry|, 1e-3)) at which a direct
/// start at `from` is the entry's solution.
const SAME_START: f64 = 1e-6;

/// The windowed run from `entry`, the state where the branch enters the window at `from`: from
/// the first of [`start_guesses`] at `from` whose start converges, when it converges to `entry`
/// (to [`SAME_START`]; so a trace whose start at `from` lay on the entry's sheet anyway is the same
/// to the last digit), else from `entry` itself.
fn from_entry<'a>(
    hb: &'a HarmonicBalance<StrutLaw>,
    engine: &impl Fn() -> Result<Continuation<'a, HarmonicBalance<StrutLaw>>, ContinuationError>,
    entry: &[f64],
    (from, to): (f64, f64),
) -> Result<Branch, ContinuationError> {
    let (direction, window) = continuation::Direction::towards(from, to);
    let scale = entry.iter().fold(1e-3_f64, |m, v| m.max(v.abs()));
    let at = operating_of(hb, &engine()?);
    for guess in start_guesses(hb, &at(from)) {
        let mut direct = engine()?;
        let mut trace = match direct.trace_window(&guess, from, direction, window) {
            Ok(trace) => trace,
            Err(
                ContinuationError::StartFailed { .. } | ContinuationError::SingularStart { .. },
            ) => continue,
            Err(e) => return Err(e),
        };
        if let Some(Event::Point(first)) = trace.next() {
            let gap = first
                .x
                .iter()
                .zip(entry)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            if gap <= SAME_START * scale {
                let mut branch = trace.branch();
                branch.points.insert(0, first);
                return Ok(branch);
            }
        }
        break;
    }
    engine()?.run_window(entry, from, to)
}

/// The main branch of `hb` over the window between `from` and `to`, traced from `from` towards
/// `to` with the engine `engine` makes (its parameters, hooks and settings) as a windowed run
/// ([`Continuation::run_window`]: excursions out of the window that come back into it are kept,
/// the path is cut where it leaves for good).
///
/// It starts where the branch enters the window, from outside, where the response is
/// single-valued: at Ω₀ = `from`/2^j for an upward trace, `from`·2^j for a downward one (j = 1 …
/// [`ENTRY_DOUBLINGS`]), a run of the engine's settings and parameters without hooks goes from a
/// candidate guess at Ω₀ to `from`; where it reaches `from` (its first crossing, landed on it
/// exactly) the branch starts (`from_entry`). The candidates, in turn until one enters: the better of the low-
/// and high-frequency guesses (`start_guesses`) and the other at each Ω₀, j = 1 first, then
/// (H > 1) the start by harmonic enrichment at each. A candidate whose start fails, or whose path
/// does not reach `from` (it began on a sheet that turns back), gives way to the next. Only when
/// none enters does it start at `from` itself, from the same candidates there: inside a
/// multivalued range that may begin on any sheet (a superharmonic resonance at `from`), so it is
/// not tried first.
///
/// # Errors
/// When every start fails, the first failure of a start at `from` itself; else the first other
/// engine error.
pub fn run_from_guesses<'a>(
    hb: &'a HarmonicBalance<StrutLaw>,
    engine: impl Fn() -> Result<Continuation<'a, HarmonicBalance<StrutLaw>>, ContinuationError>,
    (from, to): (f64, f64),
) -> Result<Branch, ContinuationError> {
    // A start failure is kept (the first of each kind), any other error returned.
    let note = |first: &mut Option<ContinuationError>, e: ContinuationError| match e {
        ContinuationError::StartFailed { .. } | ContinuationError::SingularStart { .. } => {
            first.get_or_insert(e);
            Ok(())
        }
        e => Err(e),
    };
    let (mut entry_error, mut direct_error) = (None, None);
    let factor: f64 = if to > from { 0.5 } else { 2.0 };
    let entries = (1..=ENTRY_DOUBLINGS)
        .map(move |j| from * factor.powi(j as i32))
        .filter(move |&entry| entry != from);
    let at = operating_of(hb, &engine()?);
    for (omega0, guess) in candidates(hb, at, entries) {
        let full = engine()?;
        let mut approach = Continuation::new(hb, full.settings().clone())?
            .with_parameters(&full.parameters_at(omega0))
            .with_lens(full.lens());
        match approach.run(&guess, omega0, from) {
            Ok(entry) if entry.stop.reason == StopReason::ParameterBound(from) => {
                match from_entry(hb, &engine, &entry.stop.x, (from, to)) {
                    Ok(branch) => return Ok(branch),
                    Err(e) => note(&mut entry_error, e)?,
                }
            }
            Ok(_) => {}
            Err(e) => note(&mut entry_error, e)?,
        }
    }
    for (_, guess) in candidates(hb, at, std::iter::once(from)) {
        match engine()?.run_window(&guess, from, to) {
            Ok(branch) => return Ok(branch),
            Err(e) => note(&mut direct_error, e)?,
        }
    }
    Err(direct_error.or(entry_error).expect("every start was tried"))
}

fn blocks(x: &[f64], n: usize) -> Vec<Vec<f64>> {
    x.chunks(n).map(<[f64]>::to_vec).collect()
}

/// The document of a located point: what it is (type, DOF, event name), where (λ of
/// `continued`), of how many coinciding crossings, and T there; `last` is the index of the
/// branch's last point.
fn special_doc<K>(
    (hb, continued): (&HarmonicBalance<StrutLaw>, &Continued),
    at: &Located<K>,
    (kind, dof, name): (SpecialType, Option<String>, Option<String>),
    (multiplicity, last): (usize, usize),
) -> SpecialDoc {
    SpecialDoc {
        kind,
        dof,
        name,
        omega: continued.at(at.lambda).omega,
        parameter: continued.value(at.lambda),
        state: blocks(&at.x, hb.dofs()),
        t_db: hb.transmissibility(&at.x, &continued.at(at.lambda)),
        amplitude: None,
        peak: None,
        base: None,
        after_point: at.after_point.min(last),
        accuracy: finite(at.accuracy),
        converged: matches!(at.status, IterStatus::Converged | IterStatus::RoundOff),
        multiplicity,
    }
}

/// The document of `branch`, continued in the parameter of `continued`; `names` are the DOF
/// names (for the 0 dB crossings).
pub(super) fn branch_doc(
    (hb, continued): (&HarmonicBalance<StrutLaw>, &Continued),
    branch: &Branch,
    names: &[String],
) -> BranchDoc {
    let n = hb.dofs();
    let points = branch
        .points
        .iter()
        .map(|p| PointDoc {
            omega: continued.at(p.lambda).omega,
            parameter: continued.value(p.lambda),
            state: blocks(&p.x, n),
            t_db: hb.transmissibility(&p.x, &continued.at(p.lambda)),
            amplitude: None,
            peak: None,
            base: None,
            stability: p
                .floquet
                .as_ref()
                .map_or(Stability::Unknown, |f| stability_doc(f.label())),
            floquet: p.floquet.as_ref().map(|f| Floquet {
                multipliers: f.multipliers.iter().map(|&(re, im)| [re, im]).collect(),
                method: f.method.clone(),
                liouville: f.liouville,
                unresolved: f.unresolved.clone(),
            }),
            ds: p.ds,
            newton_iterations: p.newton_iterations,
            residual_norm: finite(p.residual_norm),
        })
        .collect();
    let last = branch.points.len().saturating_sub(1);
    // A branch point that both the tangent test and a Floquet crossing located on the same arc (a
    // symmetry-breaking one, which the bordered determinant sees too) is one point: the Floquet
    // one, which carries the multiplicity. Where the balance's own multipliers gave the label
    // (Hill's), the two coincide to their locators' tolerances; where the checks took the
    // monodromy's (the orbit's), the crossing lies where the orbit's multiplier crosses, up to
    // the truncation error from the balance's singular point (1.3e-4 in Ω for the strut model at
    // H = 7 with even harmonics).
    let floquet_located = |s: &SpecialPoint| {
        branch
            .stability_changes
            .iter()
            .any(|c| c.at.kind == ChangeKind::BranchPoint && c.at.after_point == s.after_point)
    };
    let mut special_points: Vec<SpecialDoc> = branch
        .special_points
        .iter()
        .filter(|s| s.lambda.is_finite() && s.lambda > 0.0 && s.x.iter().all(|v| v.is_finite()))
        .filter(|s| !(s.kind == SpecialKind::BranchPoint && floquet_located(s)))
        .map(|s| {
            let what = match &s.kind {
                SpecialKind::Fold => (SpecialType::Fold, None, None),
                SpecialKind::BranchPoint => (SpecialType::BranchPoint, None, None),
                SpecialKind::Event { name, .. } => match dof_of_monitor(name) {
                    Some(d) => (SpecialType::ZeroDbCrossing, names.get(d).cloned(), None),
                    None => (SpecialType::Event, None, Some(name.clone())),
                },
            };
            special_doc((hb, continued), s, what, (1, last))
        })
        .collect();
    // Stability changes other than folds (which the tangent test already located).
    special_points.extend(branch.stability_changes.iter().filter_map(|c| {
        let kind = match c.at.kind {
            ChangeKind::Fold => return None,
            ChangeKind::BranchPoint => SpecialType::BranchPoint,
            ChangeKind::PeriodDoubling => SpecialType::PeriodDoubling,
            ChangeKind::NeimarkSacker => SpecialType::NeimarkSacker,
        };
        Some(special_doc(
            (hb, continued),
            &c.at,
            (kind, None, None),
            (c.multiplicity, last),
        ))
    }));
    special_points.sort_by_key(|s| s.after_point);
    let reason = stop_kind(branch.stop.reason);
    let bound = match branch.stop.reason {
        StopReason::ParameterBound(b) => Some(b),
        _ => None,
    };
    BranchDoc {
        id: 0,
        kind: BranchKind::Main,
        closed: reason == StopKind::ClosedLoop,
        stop: StopDoc {
            reason,
            bound,
            omega: continued.at(branch.stop.lambda).omega,
            parameter: continued.value(branch.stop.lambda),
            residual_norm: finite(branch.stop.residual_norm),
        },
        points,
        special_points,
        peaks: None,
    }
}

fn linear_curve(params: &Params, from: f64, to: f64) -> LinearCurve {
    let system = platform(params);
    let (lo, hi) = (from.min(to).ln(), from.max(to).ln());
    let omega: Vec<f64> = (0..LINEAR_SAMPLES)
        .map(|i| (lo + (hi - lo) * i as f64 / (LINEAR_SAMPLES - 1) as f64).exp())
        .collect();
    let t_db = omega
        .iter()
        .map(|&w| linear_db(&system, w, params.excitation.eta, None))
        .collect();
    LinearCurve { omega, t_db }
}

/// The JSON name of a stability change (trace documents and design maps).
pub(crate) fn change_name(kind: ChangeKind) -> &'static str {
    match kind {
        ChangeKind::Fold => "fold",
        ChangeKind::BranchPoint => "branch_point",
        ChangeKind::PeriodDoubling => "period_doubling",
        ChangeKind::NeimarkSacker => "neimark_sacker",
    }
}

/// For every jump of the sweeps out of periodic motion: where the segment of `branch` that the
/// periodic point lies on ends, in frequency steps from the jump (qzs_model::stability::jump_exits).
fn segment_exits(
    hb: &HarmonicBalance<StrutLaw>,
    method: FloquetMethod,
    branch: &Branch,
    td: &TimeDomain,
) -> Result<Vec<SegmentExitDoc>, ResponseError> {
    let hill = Provider::new(method, hb)?;
    let mut out = Vec::new();
    for sweep in &td.sweeps {
        for found in jump_exits(hb, &hill, branch, sweep, SEGMENT_MATCH_DB) {
            let (jump, exit) = (&sweep.jumps[found.jump], found.exit.as_ref());
            out.push(SegmentExitDoc {
                direction: direction_name(sweep.direction).into(),
                jump_before: jump.omega_before,
                jump_after: jump.omega_after,
                match_db: exit.map(|e| e.match_db),
                exit: exit.map(|e| e.omega),
                cause: exit.map(|e| change_name(e.cause).into()),
                steps_away: found.steps_away,
            });
        }
    }
    Ok(out)
}

/// `up` or `down`.
fn direction_name(direction: Direction) -> &'static str {
    match direction {
        Direction::Up => "up",
        Direction::Down => "down",
    }
}

/// The document's stop kind of a branch stop reason.
pub(crate) fn stop_kind(reason: StopReason) -> StopKind {
    match reason {
        StopReason::ParameterBound(_) => StopKind::ParameterBound,
        StopReason::MaxSteps => StopKind::MaxSteps,
        StopReason::MinStep => StopKind::MinStep,
        StopReason::ClosedLoop => StopKind::ClosedLoop,
        StopReason::Retraced { .. } => StopKind::Retraced,
        StopReason::Observer => StopKind::Observer,
    }
}

/// A Hill label as the document's stability label.
fn stability_doc(s: FloquetLabel) -> Stability {
    match s {
        FloquetLabel::Stable => Stability::Stable,
        FloquetLabel::Unstable => Stability::Unstable,
        FloquetLabel::Marginal => Stability::Marginal,
        FloquetLabel::Unresolved => Stability::Unknown,
    }
}

fn jump_doc(j: PredictedJump) -> JumpDoc {
    let landing = j.landing();
    JumpDoc {
        direction: direction_name(j.direction).into(),
        omega: j.omega,
        cause: change_name(j.cause).into(),
        t_db: j.from.t_db.clone(),
        lands_at: landing.map(|to| to.omega),
        landing_stability: landing.map(|to| stability_doc(to.stability)),
        settled: j.settled.as_ref().map(|s| SettledDoc {
            omega: s.omega,
            status: s.status,
            periods: s.periods,
            strobe_change: finite(s.strobe_change),
            t_db: s.t_db.clone(),
            motion: s.motion.map(|m| MotionDoc {
                verdict: m.kind,
                k: m.k,
                frequency: m.frequency,
                spread_ratio: finite(m.spread_ratio),
                periods: m.periods,
            }),
        }),
        settle_error: j.settle_error.as_ref().map(|e| e.to_string()),
        balance_stability: j.balance.as_ref().map(|b| stability_doc(b.stability)),
        delta_t_db: j.delta_t_db,
    }
}

fn end_doc(end: SweepEnd) -> SweepEndDoc {
    match end {
        SweepEnd::RangeEnd { omega } => SweepEndDoc::RangeEnd { omega },
        SweepEnd::NotEntered {
            start,
            omega,
            reason,
        } => SweepEndDoc::NotEntered {
            start,
            omega,
            stop: reason.map(stop_kind),
        },
        SweepEnd::UnstableEntry { omega } => SweepEndDoc::UnstableEntry { omega },
        SweepEnd::BranchStopped { omega, reason } => SweepEndDoc::BranchStopped {
            omega,
            stop: reason.map(stop_kind),
        },
        SweepEnd::Unlocated {
            between: (a, b),
            turn: false,
        } => SweepEndDoc::UnlocatedChange { between: [a, b] },
        SweepEnd::Unlocated {
            between: (a, b),
            turn: true,
        } => SweepEndDoc::UnlocatedTurn { between: [a, b] },
        SweepEnd::NotFollowed => SweepEndDoc::NotFollowed,
        SweepEnd::LandingNotIntegrated => SweepEndDoc::LandingNotIntegrated,
        SweepEnd::MaxJumps => SweepEndDoc::MaxJumps,
    }
}

/// Slow-sweep jumps over `range` from the stability labels, with their landings when `landings`
/// integrates them, and where each sweep's prediction ends (qzs_model::stability::jumps), the
/// landings labelled by `method`.
fn predicted_jumps(
    hb: &HarmonicBalance<StrutLaw>,
    (method, landings): (FloquetMethod, Landings),
    branch: &Branch,
    range: (f64, f64),
) -> (Vec<JumpDoc>, Vec<PredictionEndDoc>) {
    let mut jumps = Vec::new();
    let mut ends = Vec::new();
    let settings = JumpSettings {
        floquet: method,
        landings,
        ..JumpSettings::default()
    };
    for sweep in predict(hb, branch, range, &settings) {
        jumps.extend(sweep.jumps.into_iter().map(jump_doc));
        ends.push(PredictionEndDoc {
            direction: direction_name(sweep.direction).into(),
            end: end_doc(sweep.end),
        });
    }
    (jumps, ends)
}

/// Phases per period at which strut strokes are sampled for [`fit_range_warning`].
const STROKE_SAMPLES: usize = 64;

/// With the cubic law: a warning when a strut of `branch` (number `id`) leaves the range the cubic
/// was fitted over (Eq. 5, `strut.gamma_fit_range`), where γx̄³ no longer stands for the magnet
/// law; it names the worst elongation and where it occurs.
fn fit_range_warning(
    (hb, continued): (&HarmonicBalance<StrutLaw>, &Continued),
    params: &Params,
    branch: &Branch,
    id: usize,
) -> Option<WarningDoc> {
    if params.strut.law != LawKind::Cubic {
        return None;
    }
    let [lo, hi] = params.strut.gamma_fit_range;
    let (excess, value, omega) = branch
        .points
        .iter()
        .map(|p| {
            let omega = continued.at(p.lambda).omega;
            let (min, max) = hb.strut_stroke(&p.x, omega, STROKE_SAMPLES);
            let (below, above) = (lo - min, max - hi);
            if above >= below {
                (above, max, omega)
            } else {
                (below, min, omega)
            }
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))?;
    (excess > 0.0).then(|| WarningDoc {
        kind: "fit_range".into(),
        message: format!(
            "strut elongation reaches x̄ = {value:.3} at Ω = {omega:.5} (branch {id}), outside [{lo}, {hi}], the range the cubic law γx̄³ was fitted over (Eq. 5); there it no longer stands for the magnet law: compare --law exact"
        ),
        branch: id,
        omega,
        value,
        range: [lo, hi],
    })
}

/// What a computation reports while it runs (the CLI's progress display); the library knows no
/// terminal.
#[derive(Clone, Copy, Default)]
pub struct Hooks<'a> {
    /// Sees every accepted point of the main branch, and may stop the run.
    pub observer: Option<&'a dyn Observer>,
    /// Called as the frequencies of the time-domain validation settle ([`SweepTick`]).
    pub sweep: Option<&'a SweepTick<'a>>,
}

/// A traced frequency response: its document, and what further work on it (the isola search)
/// starts from.
pub struct Traced {
    /// The document of the main branch.
    pub document: Document,
    /// The balance traced (Ω is its continuation parameter).
    pub balance: HarmonicBalance<StrutLaw>,
    /// The main branch.
    pub branch: Branch,
    /// The continuation settings.
    pub settings: Settings,
    /// The Floquet provider over the balance, when stability was asked for.
    pub floquet: Option<Provider<StrutLaw>>,
}

/// The harmonic layout of `request`, and the record of the automatic choice when it made one.
fn layout(
    request: &TraceRequest,
    system: &periodic::system::SecondOrderSystem<StrutLaw>,
    kinematics: &Kinematics,
) -> Result<(HarmonicLayout, Option<HarmonicSelection>), ResponseError> {
    let odd_only = !request.even;
    Ok(match request.harmonics {
        Harmonics::Fixed(h) => (
            HarmonicLayout {
                max_harmonic: h,
                odd_only,
            },
            None,
        ),
        Harmonics::Auto { max, tolerance_db } => {
            let order = OrderSettings {
                max_harmonic: max,
                odd_only,
                ..OrderSettings::new(tolerance_db)
            };
            let settings = &request.settings;
            let trace = |hb: &HarmonicBalance<StrutLaw>| {
                let engine = || Continuation::new(hb, settings.clone());
                run_from_guesses(hb, engine, (request.from, request.to))
            };
            let chosen = select_harmonics(system, kinematics, &order, &trace)?;
            let selection = HarmonicSelection {
                tolerance_db,
                fold_tolerance: Some(order.fold_tolerance),
                converged: chosen.converged,
                history: chosen.history,
            };
            (chosen.layout, Some(selection))
        }
    })
}

/// Traces the main branch of `request` and builds its document (module docs).
///
/// # Errors
/// [`TraceRequest::validate`]'s; [`ResponseError::HarmonicSelection`] when the automatic choice
/// of H fails, [`ResponseError::Balance`] when the balance or Hill's method (when chosen) cannot
/// be set up,
/// [`ResponseError::Trace`] when the branch cannot be started or traced, and
/// [`ResponseError::Sweep`] when a validation sweep fails.
pub fn trace(request: &TraceRequest, hooks: Hooks) -> Result<Traced, ResponseError> {
    request.validate()?;
    let (from, to) = (request.from, request.to);
    let model = &request.model;
    let kinematics = match (model, request.kinematics) {
        (Model::Hexapod { params, .. }, StrutKinematics::Exact) => {
            Kinematics::Exact(std::sync::Arc::new(ExactKinematics::platform(params)))
        }
        _ => Kinematics::Small,
    };
    let system = match &request.vary {
        Some(vary) => model.system_in(vary.key.parameter),
        None => model.system(),
    };
    let (layout, selection) = layout(request, &system, &kinematics)?;
    let hb = HarmonicBalance::with_kinematics(system, layout, kinematics)?;
    let hb = match request.samples {
        Some(samples) => hb.with_samples(samples).map_err(ResponseError::Samples)?,
        None => hb,
    };
    let mut settings = request.settings.clone();
    // A kink sampled by the balance makes the branch piecewise smooth: corners on.
    if !hb.system().law.is_smooth() && settings.max_corner_angle == 0.0 {
        settings.max_corner_angle = CORNER_ANGLE;
    }
    let continued = match &request.vary {
        Some(vary) => Continued::vary(&hb, vary),
        None => Continued::omega(&hb),
    };
    let highest_omega = match &request.vary {
        Some(vary) => vary.omega,
        None => from.max(to),
    };
    let method = request
        .floquet
        .unwrap_or(FloquetMethod::default_for(&hb, highest_omega));
    let floquet = match request.stability {
        true => Some(Provider::new(method, &hb)?),
        false => None,
    };
    let monitors = OnsetMonitors { hb: &hb };
    let engine = || {
        let engine = Continuation::new(&hb, settings.clone())?
            .with_parameters(&hb.parameters_of(&continued.base))
            .with_lens(continued.parameter.index())
            .with_monitors(&monitors);
        let engine = match hooks.observer {
            Some(observer) => engine.with_observer(observer),
            None => engine,
        };
        Ok(match &floquet {
            Some(provider) => engine.with_floquet(provider),
            None => engine,
        })
    };
    let branch = run_from_guesses(&hb, engine, (from, to)).map_err(ResponseError::Trace)?;

    let names = model.dof_names();
    let system = hb.system();
    let mut doc = Document {
        schema: SCHEMA.into(),
        schema_version: SCHEMA_VERSION,
        provenance: model.provenance(&request.overrides, (from, to), layout, settings.clone()),
        dofs: names.clone(),
        outputs: Vec::new(),
        coefficients: layout
            .coefficients()
            .into_iter()
            .map(coefficient_name)
            .collect(),
        branches: vec![branch_doc((&hb, &continued), &branch, &names)],
        linear_counterpart: match model {
            Model::Hexapod { params, .. } if request.linear_counterpart => {
                Some(linear_curve(params, from, to))
            }
            _ => None,
        },
        predicted_jumps: None,
        prediction_ends: None,
        isola_search: None,
        segment_exits: None,
        warnings: Vec::new(),
        time_domain: request
            .time_domain_points
            .map(|n| {
                run_sweeps(
                    system,
                    (from.min(to), from.max(to)),
                    n,
                    Directions::Both,
                    hooks.sweep,
                )
            })
            .transpose()?,
    };
    doc.segment_exits = doc
        .time_domain
        .as_ref()
        .map(|td| segment_exits(&hb, method, &branch, td))
        .transpose()?;
    doc.provenance.continuation = request.continuation_info();
    doc.provenance.kinematics = hb.kinematics().name().into();
    doc.provenance.samples = hb.samples();
    doc.provenance.floquet = floquet.as_ref().map(Provider::method);
    // The jumps of slow sweeps, the spot checks of the labels at 2H + 1 and the located peaks
    // follow Ω along the branch: a trace in another parameter has none of them.
    let in_omega = request.vary.is_none();
    if floquet.is_some() && in_omega {
        doc.warnings.extend(stability_warnings(&hb, &branch, 0));
        doc.provenance.landings = Some(request.landings);
        let (jumps, ends) = predicted_jumps(&hb, (method, request.landings), &branch, (from, to));
        doc.predicted_jumps = Some(jumps);
        doc.prediction_ends = Some(ends);
    }
    doc.provenance.harmonic_selection = selection;
    if let Model::Hexapod { params, .. } = model {
        doc.warnings
            .extend(fit_range_warning((&hb, &continued), params, &branch, 0));
    }
    if let Model::File { model, .. } = model {
        add_amplitudes(&mut doc, &layout.coefficients());
        if in_omega {
            doc.branches[0].peaks = Some(located_peaks(&hb, &branch, &names, &settings));
        }
        if let (Some(samples), true) = (hb.samples(), in_omega) {
            let clusters = fold_cluster_warnings(model, &doc.branches[0], 0, samples);
            doc.warnings.extend(clusters);
        }
    }
    Ok(Traced {
        document: doc,
        balance: hb,
        branch,
        settings,
        floquet,
    })
}
