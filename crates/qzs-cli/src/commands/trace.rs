//! `qzs-cont trace --from Ω₀ --to Ω₁`: continuation of the harmonic-balance frequency response.
//!
//! Every argument is checked before anything is computed; every output is rendered in memory,
//! staged in a temporary file and renamed into place only when all of them are ready.

use super::Model;
use crate::atomic::Staged;
use crate::error::CliError;
use crate::hooks::{dof_of_monitor, OnsetMonitors};
use crate::output::format::number;
use crate::output::json::{
    finite, BranchDoc, BranchKind, Document, Floquet, HarmonicSelection, JumpDoc, LinearCurve,
    PointDoc, PredictionEndDoc, SegmentExitDoc, SettledDoc, SpecialDoc, SpecialType, Stability,
    StopDoc, StopKind, SweepEndDoc, TimeDomain, WarningDoc, SCHEMA, SCHEMA_VERSION,
    SEGMENT_MATCH_DB,
};
use crate::{KinematicsArg, LawArg, TraceArgs};
use continuation::floquet::COINCIDENT;
use continuation::{
    Branch, ChangeKind, Continuation, ContinuationError, IterStatus, Located, Problem, Settings,
    SpecialKind, SpecialPoint, Stability as FloquetLabel, StopReason,
};
use periodic::balance::{HarmonicBalance, HbError};
use periodic::elongation::Kinematics;
use periodic::hill::Hill;
use periodic::layout::{Coefficient, HarmonicLayout};
use qzs_model::harmonic_order::{select_harmonics, OrderSettings};
use qzs_model::kinematics::ExactKinematics;
use qzs_model::params::{LawKind, Params};
use qzs_model::platform::platform;
use qzs_model::stability::{jump_exits, predict, JumpSettings, PredictedJump, SweepEnd};
use qzs_model::strut::StrutLaw;
use qzs_model::time_domain::Direction;
use qzs_model::transmissibility::linear_db;
use qzs_model::transmissibility::Transmissibility;

/// Points of the linear-counterpart overlay (log-spaced).
const LINEAR_SAMPLES: usize = 400;

fn positive(arg: &str, v: f64) -> Result<(), CliError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CliError::arg(
            arg,
            format!("{} is not allowed; must be finite and > 0", number(v)),
        ))
    }
}

/// Engine settings from the options, validated; errors name the option.
fn settings(args: &TraceArgs) -> Result<Settings, CliError> {
    positive("--newton-tol", args.newton_tol)?;
    positive("--ds", args.ds)?;
    positive("--ds-min", args.ds_min)?;
    positive("--ds-max", args.ds_max)?;
    if args.max_steps < 1 {
        return Err(CliError::arg(
            "--max-steps",
            format!("{} is not allowed; must be an integer >= 1", args.max_steps),
        ));
    }
    if !(args.ds_min <= args.ds && args.ds <= args.ds_max) {
        return Err(CliError::arg(
            "--ds",
            format!(
                "must satisfy --ds-min <= --ds <= --ds-max (got {:e} <= {:e} <= {:e})",
                args.ds_min, args.ds, args.ds_max
            ),
        ));
    }
    let s = Settings {
        residual_tol: args.newton_tol,
        step_tol: args.newton_tol,
        ds_initial: args.ds,
        ds_min: args.ds_min,
        ds_max: args.ds_max,
        max_steps: args.max_steps as usize,
        ..Settings::default()
    };
    s.validate().map_err(|e| {
        let arg = match e.field {
            "residual_tol" | "step_tol" => "--newton-tol",
            "ds_initial" => "--ds",
            "ds_min" => "--ds-min",
            "ds_max" => "--ds-max",
            other => other,
        };
        CliError::arg(arg, e.reason)
    })?;
    Ok(s)
}

fn coefficient_name(c: Coefficient) -> String {
    match c {
        Coefficient::Constant => "const".into(),
        Coefficient::Cos(k) => format!("cos{k}"),
        Coefficient::Sin(k) => format!("sin{k}"),
    }
}

impl From<LawArg> for LawKind {
    fn from(law: LawArg) -> Self {
        match law {
            LawArg::Cubic => LawKind::Cubic,
            LawArg::Exact => LawKind::Exact,
            LawArg::Linear => LawKind::Linear,
        }
    }
}

/// ∞-norm of the residual of `x` at Ω.
fn residual_norm(hb: &HarmonicBalance<StrutLaw>, x: &[f64], omega: f64) -> f64 {
    let mut r = vec![0.0; hb.dim()];
    hb.evaluate(x, &hb.operating_at(omega), Some(&mut r), None);
    r.iter().fold(0.0_f64, |m, v| {
        if v.is_finite() {
            m.max(v.abs())
        } else {
            f64::INFINITY
        }
    })
}

/// Start guesses at Ω₀, the better first: the model's low-frequency guess, and the mass-dominated
/// high-frequency response Ū₁ = −F̄₀/Ω², which serves traces that start high (`--from` > `--to`).
pub(crate) fn start_guesses(hb: &HarmonicBalance<StrutLaw>, omega: f64) -> Vec<Vec<f64>> {
    let op = hb.operating_at(omega);
    let low = hb.low_frequency_guess(&op);
    let mut high = vec![0.0; hb.dim()];
    let n = hb.dofs();
    if let Some(cos) = hb.layout().index_of(Coefficient::Cos(1)) {
        for (d, f) in hb.excitation(&op).iter().enumerate() {
            high[cos * n + d] = -f / (omega * omega);
        }
    }
    let mut guesses = vec![low, high];
    guesses.sort_by(|a, b| residual_norm(hb, a, omega).total_cmp(&residual_norm(hb, b, omega)));
    guesses
}

fn engine_error(e: ContinuationError, args: &TraceArgs) -> CliError {
    match e {
        ContinuationError::StartFailed { lambda, report } if !report.residual_norm.is_finite() => {
            CliError::failure(format!(
                "--from: the balance cannot be evaluated at Ω = {} (its residual overflows: {} after {} iterations); the values of --from, --eta and --zeta are too large for the model to be computed",
                number(lambda),
                report.status,
                report.iterations
            ))
        }
        ContinuationError::StartFailed { lambda, report } => CliError::failure(format!(
            "--from: Newton did not converge to a periodic solution at Ω = {} ({} after {} iterations, residual {:.3e}); try another --from or a looser --newton-tol",
            number(lambda),
            report.status,
            report.iterations,
            report.residual_norm
        )),
        ContinuationError::SingularStart { lambda } => CliError::failure(format!(
            "--from: the start point Ω = {} is singular (a fold or branch point); move --from slightly",
            number(lambda)
        )),
        ContinuationError::Settings(s) => CliError::arg(s.field, s.reason),
        ContinuationError::InvalidRange(r) => {
            CliError::arg("--from/--to", format!("{r} (got {} to {})", args.from, args.to))
        }
        other => CliError::failure(other),
    }
}

/// Traces `hb` in Ω from `from` to `to` with the engine `engine` makes (its parameters, hooks
/// and settings), starting from the better of `hb`'s two start guesses and falling back to the
/// other when the start fails, then (H > 1) to the start by harmonic enrichment (H = 1, 3, …
/// solved in turn, which serves many harmonics at light damping); the first start failure when
/// all do.
pub(crate) fn run_from_guesses<'a>(
    hb: &'a HarmonicBalance<StrutLaw>,
    engine: impl Fn() -> Result<Continuation<'a, HarmonicBalance<StrutLaw>>, ContinuationError>,
    (from, to): (f64, f64),
) -> Result<Branch, ContinuationError> {
    let mut first_error = None;
    let enriched = || {
        (hb.layout().max_harmonic > 1)
            .then(|| hb.enriched_start(&hb.operating_at(from)))
            .flatten()
    };
    for guess in start_guesses(hb, from)
        .into_iter()
        .chain(std::iter::once_with(enriched).flatten())
    {
        match engine()?.run(&guess, from, to) {
            Ok(branch) => return Ok(branch),
            Err(
                e @ (ContinuationError::StartFailed { .. }
                | ContinuationError::SingularStart { .. }),
            ) => {
                first_error.get_or_insert(e);
            }
            Err(e) => return Err(e),
        }
    }
    Err(first_error.expect("two guesses were tried"))
}

fn blocks(x: &[f64], n: usize) -> Vec<Vec<f64>> {
    x.chunks(n).map(<[f64]>::to_vec).collect()
}

/// The document of a located point: what it is (type, DOF, event name), where, of how many
/// coinciding crossings, and T there; `last` is the index of the branch's last point.
fn special_doc<K>(
    hb: &HarmonicBalance<StrutLaw>,
    at: &Located<K>,
    (kind, dof, name): (SpecialType, Option<String>, Option<String>),
    (multiplicity, last): (usize, usize),
) -> SpecialDoc {
    SpecialDoc {
        kind,
        dof,
        name,
        omega: at.lambda,
        state: blocks(&at.x, hb.dofs()),
        t_db: hb.transmissibility(&at.x, &hb.operating_at(at.lambda)),
        after_point: at.after_point.min(last),
        accuracy: finite(at.accuracy),
        converged: matches!(at.status, IterStatus::Converged | IterStatus::RoundOff),
        multiplicity,
    }
}

/// The document of `branch`; `names` are the DOF names (for the 0 dB crossings).
pub(crate) fn branch_doc(
    hb: &HarmonicBalance<StrutLaw>,
    branch: &Branch,
    names: &[String],
) -> BranchDoc {
    let n = hb.dofs();
    let t = |x: &[f64], w: f64| hb.transmissibility(x, &hb.operating_at(w));
    let points = branch
        .points
        .iter()
        .map(|p| PointDoc {
            omega: p.lambda,
            state: blocks(&p.x, n),
            t_db: t(&p.x, p.lambda),
            stability: p
                .floquet
                .as_ref()
                .map_or(Stability::Unknown, |f| stability_doc(f.label())),
            floquet: p.floquet.as_ref().map(|f| Floquet {
                multipliers: f.multipliers.iter().map(|&(re, im)| [re, im]).collect(),
            }),
            ds: p.ds,
            newton_iterations: p.newton_iterations,
            residual_norm: finite(p.residual_norm),
        })
        .collect();
    let last = branch.points.len().saturating_sub(1);
    // A branch point that both the tangent test and a Floquet crossing located (a symmetry-breaking
    // one, which the bordered determinant sees too) is one point: the Floquet one, which carries
    // the multiplicity.
    let floquet_located = |s: &SpecialPoint| {
        branch.stability_changes.iter().any(|c| {
            let accuracy = s
                .accuracy
                .max(c.at.accuracy)
                .max(f64::EPSILON * s.lambda.abs());
            c.at.kind == ChangeKind::BranchPoint
                && c.at.after_point == s.after_point
                && (c.at.lambda - s.lambda).abs() <= COINCIDENT * accuracy
        })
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
            special_doc(hb, s, what, (1, last))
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
            hb,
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
            omega: branch.stop.lambda,
            residual_norm: finite(branch.stop.residual_norm),
        },
        points,
        special_points,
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

/// The JSON name of a stability change.
fn change_name(kind: ChangeKind) -> &'static str {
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
    branch: &Branch,
    td: &TimeDomain,
) -> Result<Vec<SegmentExitDoc>, CliError> {
    let hill = Hill::new(hb).map_err(|e| CliError::arg("--harmonics", e))?;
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
fn stop_kind(reason: StopReason) -> StopKind {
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
        settled: j.settled.as_ref().ok().map(|s| SettledDoc {
            omega: s.omega,
            status: s.status,
            periods: s.periods,
            strobe_change: finite(s.strobe_change),
            t_db: s.t_db.clone(),
        }),
        settle_error: j.settled.as_ref().err().map(|e| e.to_string()),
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
        SweepEnd::MaxJumps => SweepEndDoc::MaxJumps,
    }
}

/// Slow-sweep jumps over `range` from the stability labels, with their landings, and where each
/// sweep's prediction ends (qzs_model::stability::jumps).
fn predicted_jumps(
    hb: &HarmonicBalance<StrutLaw>,
    branch: &Branch,
    range: (f64, f64),
) -> (Vec<JumpDoc>, Vec<PredictionEndDoc>) {
    let mut jumps = Vec::new();
    let mut ends = Vec::new();
    for sweep in predict(hb, branch, range, &JumpSettings::default()) {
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
    hb: &HarmonicBalance<StrutLaw>,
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
            let (min, max) = hb.strut_stroke(&p.x, p.lambda, STROKE_SAMPLES);
            let (below, above) = (lo - min, max - hi);
            if above >= below {
                (above, max, p.lambda)
            } else {
                (below, min, p.lambda)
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

/// `--harmonics`: a fixed H, or the automatic choice up to `max`.
enum Harmonics {
    Fixed(usize),
    Auto { max: usize },
}

/// Default of `--tol` (dB).
const AUTO_TOL_DB: f64 = 0.01;
/// Default of `--max-harmonics`.
const AUTO_MAX_HARMONICS: i64 = 11;

/// Parses `--harmonics` (1 to 25, or `auto` with `--max-harmonics` 1 to 25 and `--tol` > 0;
/// those two only with `auto`).
fn harmonics(args: &TraceArgs) -> Result<Harmonics, CliError> {
    let in_range = |arg: &str, text: &str, or: &str| -> Result<usize, CliError> {
        text.trim()
            .parse::<usize>()
            .ok()
            .filter(|h| (1..=25).contains(h))
            .ok_or_else(|| {
                CliError::arg(
                    arg,
                    format!("{text} is not allowed; must be an integer from 1 to 25{or}"),
                )
            })
    };
    if args.harmonics.trim().eq_ignore_ascii_case("auto") {
        positive("--tol", args.tol.unwrap_or(AUTO_TOL_DB))?;
        let max = args.max_harmonics.unwrap_or(AUTO_MAX_HARMONICS);
        let max = in_range("--max-harmonics", &max.to_string(), "")?;
        return Ok(Harmonics::Auto { max });
    }
    let only_auto = [
        ("--tol", args.tol.is_some()),
        ("--max-harmonics", args.max_harmonics.is_some()),
    ];
    if let Some((arg, _)) = only_auto.iter().find(|(_, given)| *given) {
        return Err(CliError::arg(
            arg,
            format!(
                "acts only with --harmonics auto (given: --harmonics {}){}",
                args.harmonics.trim(),
                if *arg == "--tol" {
                    "; the corrector tolerance is --newton-tol"
                } else {
                    ""
                }
            ),
        ));
    }
    in_range("--harmonics", &args.harmonics, " (or auto)").map(Harmonics::Fixed)
}

/// What `trace` computed, before anything is written.
pub(crate) struct Computed {
    /// The document of the main branch.
    pub doc: Document,
    /// The balance traced (Ω is its continuation parameter).
    pub hb: HarmonicBalance<StrutLaw>,
    /// The main branch.
    pub branch: Branch,
    /// The continuation settings.
    pub settings: Settings,
    /// Indices of the DOFs asked for by --dof.
    pub dofs: Vec<usize>,
    plot_format: Option<crate::plot::Format>,
}

/// Runs the command.
pub fn run(args: TraceArgs) -> Result<(), CliError> {
    let computed = compute(&args)?;
    write(&computed, &args)?;
    print!(
        "{}",
        crate::output::summary::render(&computed.doc, &computed.dofs)
    );
    Ok(())
}

/// The document `trace` writes for `args` (also used by `figure`).
pub fn document(args: &TraceArgs) -> Result<Document, CliError> {
    compute(args).map(|c| c.doc)
}

/// Checks every argument, then traces the main branch and builds its document.
pub(crate) fn compute(args: &TraceArgs) -> Result<Computed, CliError> {
    // 1. Every argument, before any computation.
    super::frequency_range(args.from, args.to)?;
    let settings = settings(args)?;
    let harmonics = harmonics(args)?;
    let validate = args
        .validate
        .map(|n| super::sweep::point_count("--validate", n))
        .transpose()?;
    if let Some(p) = &args.out {
        super::check_output("--out", p, &["json"])?;
    }
    if let Some(p) = &args.csv {
        super::check_output("--csv", p, &["csv"])?;
    }
    let plot_format = super::plot_output(args.plot.as_deref())?;
    super::refuse_overlaps(
        &[
            ("--out", args.out.as_deref()),
            ("--csv", args.csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        args.model.params.as_deref(),
    )?;
    let mut model = super::model(&args.model)?;
    let names = model.dof_names();
    let dofs = super::parse_dofs(&args.dof, &names)?;
    let kinematics = match &mut model {
        Model::Hexapod { params, .. } => {
            if let (true, Some(law)) = (args.model.linear, args.law) {
                return Err(CliError::arg(
                    "--linear",
                    format!(
                        "conflicts with --law {}; --linear is --law linear, give one of the two",
                        super::provenance::law_name(law.into())
                    ),
                ));
            }
            if let Some(law) = args.law {
                params.strut.law = law.into();
            }
            if args.kinematics == KinematicsArg::Exact && !args.even {
                return Err(CliError::arg(
                    "--kinematics",
                    "exact kinematics are not odd: they excite the mean and the even harmonics; add --even",
                ));
            }
            match args.kinematics {
                KinematicsArg::Small => Kinematics::Small,
                KinematicsArg::Exact => {
                    Kinematics::Exact(std::sync::Arc::new(ExactKinematics::platform(params)))
                }
            }
        }
        Model::Strut { .. } => {
            let hexapod_only = [
                ("--law", args.law.is_some()),
                ("--kinematics", args.kinematics == KinematicsArg::Exact),
                ("--compare-linear", args.compare_linear),
            ];
            if let Some((arg, _)) = hexapod_only.iter().find(|(_, given)| *given) {
                return Err(CliError::arg(
                    arg,
                    "only for --model hexapod (the strut model's law is k₁x + k₃x³; set --k1, --k3)",
                ));
            }
            Kinematics::Small
        }
    };
    let system = model.system();
    let (layout, selection) = match harmonics {
        Harmonics::Fixed(h) => (
            HarmonicLayout {
                max_harmonic: h,
                odd_only: !args.even,
            },
            None,
        ),
        Harmonics::Auto { max } => {
            let order = OrderSettings {
                max_harmonic: max,
                odd_only: !args.even,
                from: args.from,
                to: args.to,
                continuation: settings.clone(),
                ..OrderSettings::new(args.tol.unwrap_or(AUTO_TOL_DB))
            };
            let chosen = select_harmonics(&system, &kinematics, &order)
                .map_err(|e| CliError::failure(format!("--harmonics auto: {e}")))?;
            let selection = HarmonicSelection {
                tolerance_db: args.tol.unwrap_or(AUTO_TOL_DB),
                converged: chosen.converged,
                history: chosen.history,
            };
            (chosen.layout, Some(selection))
        }
    };
    let hb = HarmonicBalance::with_kinematics(system, layout, kinematics)
        .map_err(|e: HbError| CliError::arg("--harmonics", e))?;

    // The continuation, with a spinner on a terminal and heartbeat lines otherwise.
    let progress = crate::progress::Progress::counter("tracing", "points")?;
    let hill = match args.no_stability {
        true => None,
        false => Some(Hill::new(&hb).map_err(|e| CliError::arg("--harmonics", e))?),
    };
    let monitors = OnsetMonitors { hb: &hb };
    let engine = || {
        let engine = Continuation::new(&hb, settings.clone())?
            .with_monitors(&monitors)
            .with_observer(&progress);
        Ok(match &hill {
            Some(hill) => engine.with_floquet(hill),
            None => engine,
        })
    };
    let branch =
        run_from_guesses(&hb, engine, (args.from, args.to)).map_err(|e| engine_error(e, args));
    progress.finish();
    let branch = branch?;

    // The document.
    let system = hb.system();
    let mut doc = Document {
        schema: SCHEMA.into(),
        schema_version: SCHEMA_VERSION,
        provenance: super::provenance::provenance(
            &model,
            &args.model,
            (args.from, args.to),
            layout,
            settings.clone(),
        ),
        dofs: names.clone(),
        coefficients: layout
            .coefficients()
            .into_iter()
            .map(coefficient_name)
            .collect(),
        branches: vec![branch_doc(&hb, &branch, &names)],
        linear_counterpart: match &model {
            Model::Hexapod { params, .. } if args.compare_linear => {
                Some(linear_curve(params, args.from, args.to))
            }
            _ => None,
        },
        predicted_jumps: None,
        prediction_ends: None,
        isola_search: None,
        segment_exits: None,
        warnings: Vec::new(),
        time_domain: validate
            .map(|n| {
                super::sweep::run_sweeps(
                    system,
                    (args.from.min(args.to), args.from.max(args.to)),
                    n,
                    crate::SweepDirection::Both,
                )
            })
            .transpose()?,
    };
    doc.segment_exits = doc
        .time_domain
        .as_ref()
        .map(|td| segment_exits(&hb, &branch, td))
        .transpose()?;
    doc.provenance.kinematics = hb.kinematics().name().into();
    if hill.is_some() {
        let (jumps, ends) = predicted_jumps(&hb, &branch, (args.from, args.to));
        doc.predicted_jumps = Some(jumps);
        doc.prediction_ends = Some(ends);
    }
    doc.provenance.harmonic_selection = selection;
    if let Model::Hexapod { params, .. } = &model {
        doc.warnings
            .extend(fit_range_warning(&hb, params, &branch, 0));
    }
    Ok(Computed {
        doc,
        hb,
        branch,
        settings,
        dofs,
        plot_format,
    })
}

/// Writes the --out, --csv and --plot files of `computed`: staged, then committed together.
pub(crate) fn write(computed: &Computed, args: &TraceArgs) -> Result<(), CliError> {
    let (doc, dofs) = (&computed.doc, &computed.dofs);
    let mut staged = Staged::default();
    if let Some(p) = &args.out {
        staged.stage("--out", p, doc.to_json()?.as_bytes())?;
    }
    if let Some(p) = &args.csv {
        staged.stage("--csv", p, crate::output::csv::render(doc, dofs).as_bytes())?;
    }
    if let (Some(p), Some(format)) = (&args.plot, computed.plot_format) {
        let bytes =
            crate::plot::Figure::of_document(doc, dofs, args.compare_linear).render(format)?;
        staged.stage("--plot", p, &bytes)?;
    }
    staged.commit()
}
