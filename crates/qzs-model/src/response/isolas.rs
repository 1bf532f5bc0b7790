//! The search for detached branches over a traced response's range (continuation::isola_search),
//! with the harmonic balance as a two-parameter system in (Ω, ζ): deflated multi-start at every
//! probe frequency, homotopy in ζ from a connected configuration, branch switching at the main
//! branch's branch points; each isola's folds continued in ζ (fold curves).
//!
//! **Carried up in H.** A deflated solve costs O(dim³) and dim = n(2H + 1), so at a converged H
//! the search over the whole range is slow. With [`IsolaRequest::low_harmonics`] below the traced
//! H the search runs in three stages:
//!
//! 1. The whole search (every probe, homotopy, neighbouring responses) on the balance at the low
//!    H, around its own main branch.
//! 2. Each isola found there is carried up to the traced H at [`CARRIED_POINTS`] points spread
//!    over it ([`super::carry::Ladder`]: harmonic enrichment at fixed Ω, H + 2 at a time).
//! 3. The search at the traced H traces the carried points first (the engine's given starts:
//!    closed there, each is that isola at the traced H) and runs the deflated multi-start (no
//!    homotopy, no neighbouring responses; [`TARGET_STAGE`] of its seeds) only in windows where
//!    the low-H picture is not to be trusted (`windows`): around every fold of the traced main
//!    branch with no fold of the low-H main branch within [`WINDOW_MARGIN`] (superharmonic
//!    resonances and the folds the higher harmonics move, where the low H misses or misplaces
//!    isolas), and around every low isola not all of whose points carried (a birth, merger or
//!    shift of that isola), each widened by [`WINDOW_MARGIN`].
//!
//! **Checks** of every detached branch found: [`IsolaRequest::shoot_points`] of its points shot
//! as true periodic orbits (crate::stability::confirm), with their multipliers against the
//! balance's labels; with [`IsolaRequest::higher_check`], the branch carried to H + that and
//! traced closed there, its span against the traced H's (to [`SPAN_TOLERANCE`]).

use super::amplitude::add_amplitudes;
use super::carry::Ladder;
use super::document::{
    BranchKind, CarriedDoc, CurveCheckDoc, FoldCurveDoc, HigherHarmonicsDoc, IsolaSearchDoc,
    LowIsolaDoc,
};
use super::error::ResponseError;
use super::trace::{branch_doc, run_from_guesses, start_guesses, Traced};
use super::vary::Continued;
use crate::stability::confirm::{shoot, ShootingSettings};
use crate::strut::StrutLaw;
use continuation::{
    search_isolas, Branch, Continuation, Direction, FloquetProvider, FoldCurve, FoundBranch,
    Homotopy, IsolaSearch, Problem, SearchInput, SearchProgress, SearchSettings, Settings,
    SpecialPoint, StopReason,
};
use periodic::balance::{HarmonicBalance, HbParameter};
use periodic::layout::HarmonicLayout;
use rayon::prelude::*;

/// Default start of the homotopy: a ζ at which the paper's response is connected.
pub const HOMOTOPY_FROM: f64 = 0.1;

/// Points of each low-H isola carried up to the traced H.
pub const CARRIED_POINTS: usize = 8;

/// Default points of each detached branch shot as true periodic orbits
/// ([`IsolaRequest::shoot_points`]).
pub const SHOOT_POINTS: usize = 8;

/// Default probe frequencies ([`IsolaRequest::grid`]), and the allowed range.
pub const GRID: usize = 450;
/// The allowed range of [`IsolaRequest::grid`].
pub const GRID_RANGE: std::ops::RangeInclusive<usize> = 2..=100_000;
/// Default random seeds per probe ([`IsolaRequest::random_seeds`]).
pub const RANDOM_SEEDS: usize = 64;
/// The largest [`IsolaRequest::random_seeds`].
pub const MAX_RANDOM_SEEDS: usize = 1_000_000;
/// Default seed of the random streams ([`IsolaRequest::seed`]).
pub const SEED: u64 = 1;
/// The largest search H, shot count and H + N check ([`IsolaRequest::low_harmonics`],
/// [`IsolaRequest::shoot_points`], [`IsolaRequest::higher_check`]).
pub const MAX_COUNT: usize = 1000;

/// A fold of the traced main branch is new when no low-H fold lies within this fraction of its
/// Ω; each window is widened by this fraction of its Ω on both sides.
pub const WINDOW_MARGIN: f64 = 0.02;

/// The deflated multi-start at the traced H, where every solve costs the most, is lighter than
/// the low-H one: this fraction of the request's random seeds, the known roots not rescaled
/// (`known_root_factors` empty), no refinement probes at folds (the windows are already around
/// the folds), 2 rounds.
pub const TARGET_STAGE: f64 = 0.25;

/// The spans at H and at H + `higher_check` agree when both ends differ by at most this.
pub const SPAN_TOLERANCE: f64 = 1e-4;

/// What to search: the probes, the seeds, the homotopy, the low H, and the checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsolaRequest {
    /// Probe frequencies, log-spaced over the range, before refinement at the main branch's folds.
    pub grid: usize,
    /// Random seeds of the deflated Newton per probe frequency.
    pub random_seeds: usize,
    /// Seed of the random streams (the search is deterministic for a given seed).
    pub seed: u64,
    /// The homotopy in ζ, at every probe frequency, from this uniform ζ (where the response is
    /// connected) to the target ζ; `None`: no homotopy.
    pub homotopy_from: Option<f64>,
    /// Search at this H first and carry its isolas up, when it is below the traced H (module
    /// documentation); `None`: search at the traced H only.
    pub low_harmonics: Option<usize>,
    /// Points of each detached branch shot as true periodic orbits (0: none).
    pub shoot_points: usize,
    /// Carry each detached branch to H + this and compare its span there; `None`: no check.
    pub higher_check: Option<usize>,
}

impl IsolaRequest {
    /// Checks the homotopy start: finite and > 0.
    ///
    /// # Errors
    /// [`ResponseError::HomotopyFrom`].
    pub fn validate(&self) -> Result<(), ResponseError> {
        match self.homotopy_from {
            Some(from) if !(from.is_finite() && from > 0.0) => {
                Err(ResponseError::HomotopyFrom(from))
            }
            _ => Ok(()),
        }
    }
}

/// A solution (Ω, x) known before the search: a start the engine traces first.
type Start = (f64, Vec<f64>);

/// How one run of the engine's search is seeded and where it probes.
struct Stage<'a> {
    /// The request's homotopy in ζ and the responses at neighbouring ζ seed every probe; without,
    /// it is the lighter search of the traced H's windows ([`TARGET_STAGE`]).
    seeding: bool,
    /// Traced first.
    starts: &'a [Start],
    /// The probes' windows (`None`: everywhere).
    windows: Option<Vec<(f64, f64)>>,
    /// The stability of the traced points.
    floquet: Option<&'a (dyn FloquetProvider + Sync)>,
}

/// One run of the engine's search on a balance: what it found, the homotopy start and the
/// neighbouring responses it used.
struct Searched {
    report: IsolaSearch,
    random_seeds: usize,
    homotopy_from: Option<f64>,
    neighbours: usize,
}

/// The engine's search on `hb` at ζ = `target` over `bounds` around `main`, as `stage` says.
fn run_search(
    hb: &HarmonicBalance<StrutLaw>,
    main: &Branch,
    (target, bounds): (f64, (f64, f64)),
    request: &IsolaRequest,
    settings: &Settings,
    stage: Stage,
    progress: Option<&(dyn Fn(&SearchProgress) + Sync)>,
) -> Result<Searched, ResponseError> {
    let Stage {
        seeding,
        starts,
        windows,
        floquet,
    } = stage;
    // Best effort, as the neighbouring responses below: a response that cannot be traced only
    // means fewer seeds.
    let connected = request
        .homotopy_from
        .filter(|from| seeding && *from != target)
        .and_then(|from| response_at(hb, from, bounds, settings).map(|b| (from, b)));
    let neighbours: Vec<Branch> = match seeding {
        true => NEIGHBOURS
            .iter()
            .filter_map(|f| response_at(hb, f * target, bounds, settings))
            .collect(),
        false => Vec::new(),
    };
    let seeds = |omega: f64| start_guesses(hb, &hb.operating_at(omega));
    let full = SearchSettings {
        grid_points: request.grid,
        random_seeds: request.random_seeds,
        seed: request.seed,
        windows,
        continuation: settings.clone(),
        ..SearchSettings::default()
    };
    let search_settings = match seeding {
        true => full,
        false => SearchSettings {
            random_seeds: (TARGET_STAGE * request.random_seeds as f64).round() as usize,
            known_root_factors: Vec::new(),
            fold_refinement: 0,
            rounds: 2,
            ..full
        },
    };
    let parameters = hb.parameters();
    let input = SearchInput {
        parameters: &parameters,
        lenses: LENSES,
        mu: target,
        bounds,
        known: std::slice::from_ref(main),
        homotopy: connected.as_ref().map(|(mu_from, branch)| Homotopy {
            mu_from: *mu_from,
            branch,
        }),
        neighbours: &neighbours,
        floquet,
        seeds: &seeds,
        starts,
        progress,
    };
    let report = search_isolas(hb, &input, &search_settings).map_err(ResponseError::Search)?;
    Ok(Searched {
        report,
        random_seeds: search_settings.random_seeds,
        homotopy_from: connected.as_ref().map(|(from, _)| *from),
        neighbours: neighbours.len(),
    })
}

/// `k` point indices spread evenly over `n` points of a branch (fewer when it has fewer).
fn spread(n: usize, k: usize) -> Vec<usize> {
    let mut picks: Vec<usize> = (0..k).map(|j| j * n.saturating_sub(1) / k.max(1)).collect();
    picks.dedup();
    picks
}

/// The Ω span of a branch's points.
fn span(points: &[continuation::Point]) -> [f64; 2] {
    points
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[a, b], p| {
            [a.min(p.lambda), b.max(p.lambda)]
        })
}

/// Stages 1 and 2 of the module documentation, and the windows of stage 3: the search at
/// `low` harmonics, its isolas carried up to `traced`'s H, and the record.
fn carried_starts(
    traced: &Traced,
    request: &IsolaRequest,
    low: usize,
    (target, bounds): (f64, (f64, f64)),
    progress: Option<&(dyn Fn(&SearchProgress) + Sync)>,
) -> Result<(Vec<Start>, CarriedDoc, Searched), ResponseError> {
    let hb = &traced.balance;
    let layout = HarmonicLayout {
        max_harmonic: low,
        odd_only: hb.layout().odd_only,
    };
    let low_hb =
        HarmonicBalance::with_kinematics(hb.system().clone(), layout, hb.kinematics().clone())?;
    let mut p = low_hb.parameters();
    p[LENSES.1] = target;
    let engine = || Ok(Continuation::new(&low_hb, traced.settings.clone())?.with_parameters(&p));
    let low_main = run_from_guesses(&low_hb, engine, bounds).map_err(ResponseError::Search)?;
    let settings = &traced.settings;
    let low_search = run_search(
        &low_hb,
        &low_main,
        (target, bounds),
        request,
        settings,
        Stage {
            seeding: true,
            starts: &[],
            windows: None,
            floquet: None,
        },
        progress,
    )?;
    let ladder = Ladder::new(layout, hb)?;
    let mut starts = Vec::new();
    let mut low_isolas = Vec::new();
    for isola in low_search.report.isolas() {
        let points = &isola.pieces[0].points;
        let carried: Vec<_> = spread(points.len(), CARRIED_POINTS)
            .par_iter()
            .map(|&i| {
                let p = &points[i];
                ladder.carry(&p.x, p.lambda).map(|x| (p.lambda, x))
            })
            .collect();
        let failed_at: Vec<usize> = carried
            .iter()
            .filter_map(|c| c.as_ref().err().map(|e| e.at_harmonic))
            .collect();
        low_isolas.push(LowIsolaDoc {
            span: span(points),
            points_carried: carried.len() - failed_at.len(),
            points_tried: carried.len(),
            failed_at,
        });
        starts.extend(carried.into_iter().flatten());
    }
    let windows = windows(&traced.branch, &low_main, &low_isolas, bounds);
    let doc = CarriedDoc {
        low_harmonics: low,
        low_grid_points: low_search.report.grid.len(),
        low_counts: low_search.report.counts,
        low_homotopy_from: low_search.homotopy_from,
        low_neighbour_branches: low_search.neighbours,
        low_isolas,
        windows: windows.iter().map(|(a, b)| [*a, *b]).collect(),
        window_rule: format!(
            "around every main-branch fold with no H = {low} main-branch fold within {m} %, and every H = {low} isola not all of whose {CARRIED_POINTS} points carried; each widened by {m} %",
            m = 100.0 * WINDOW_MARGIN
        ),
    };
    Ok((starts, doc, low_search))
}

/// The windows of stage 3 (module documentation), merged where they overlap, within `bounds`.
fn windows(
    main: &Branch,
    low_main: &Branch,
    low_isolas: &[LowIsolaDoc],
    (lo, hi): (f64, f64),
) -> Vec<(f64, f64)> {
    let low_folds: Vec<f64> = low_main.folds().map(|f| f.lambda).collect();
    let new_folds = main
        .folds()
        .map(|f| f.lambda)
        .filter(|w| low_folds.iter().all(|l| (l - w).abs() > WINDOW_MARGIN * w))
        .map(|w| (w, w));
    let shifted = low_isolas
        .iter()
        .filter(|l| l.points_carried < l.points_tried)
        .map(|l| (l.span[0], l.span[1]));
    let mut widened: Vec<(f64, f64)> = new_folds
        .chain(shifted)
        .map(|(a, b)| {
            (
                (a * (1.0 - WINDOW_MARGIN)).max(lo),
                (b * (1.0 + WINDOW_MARGIN)).min(hi),
            )
        })
        .filter(|(a, b)| a < b)
        .collect();
    widened.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for w in widened {
        match merged.last_mut() {
            Some(last) if w.0 <= last.1 => last.1 = last.1.max(w.1),
            _ => merged.push(w),
        }
    }
    merged
}

/// Searches the range of `traced` for detached branches and appends every branch found to its
/// document, with the record of the search and the checks (module documentation); `progress`
/// sees the probes as they are done.
///
/// # Errors
/// [`IsolaRequest::validate`]'s; [`ResponseError::NonUniformZeta`] for a homotopy when the ζ of
/// the DOFs differ, [`ResponseError::Balance`] when a balance at another H cannot be set up, and
/// [`ResponseError::Search`] when the search, a low-H main branch or a fold curve fails.
pub fn search(
    traced: &mut Traced,
    request: &IsolaRequest,
    progress: Option<&(dyn Fn(&SearchProgress) + Sync)>,
) -> Result<(), ResponseError> {
    request.validate()?;
    let hb = &traced.balance;
    let zeta = &hb.system().zeta;
    let target = zeta[0];
    if request.homotopy_from.is_some() && zeta.iter().any(|z| *z != target) {
        return Err(ResponseError::NonUniformZeta);
    }
    let continuation = &traced.document.provenance.continuation;
    let bounds = (
        continuation.from.min(continuation.to),
        continuation.from.max(continuation.to),
    );
    let floquet = traced.floquet.as_ref().map(|f| f as _);
    let low = request
        .low_harmonics
        .filter(|h| *h < hb.layout().max_harmonic);
    // Carried up from a lower H: its isolas' points are traced first and only the windows are
    // probed; the fold curves run as far in ζ as that search's homotopy did.
    let (starts, carried, fold_from) = match low {
        Some(low) => {
            let (starts, doc, low_search) =
                carried_starts(traced, request, low, (target, bounds), progress)?;
            (starts, Some(doc), low_search.homotopy_from)
        }
        None => (Vec::new(), None, None),
    };
    let searched = run_search(
        hb,
        &traced.branch,
        (target, bounds),
        request,
        &traced.settings,
        Stage {
            seeding: carried.is_none(),
            starts: &starts,
            windows: carried
                .as_ref()
                .map(|doc| doc.windows.iter().map(|w| (w[0], w[1])).collect()),
            floquet,
        },
        progress,
    )?;
    let report = &searched.report;
    let fold_limit = match carried {
        Some(_) => fold_from,
        None => searched.homotopy_from,
    }
    .unwrap_or(HOMOTOPY_FROM)
    .max(2.0 * target);
    let doc = &mut traced.document;
    let mut fold_curves = Vec::new();
    let mut detached: Vec<(usize, &Branch)> = Vec::new();
    for found in &report.branches {
        for piece in &found.pieces {
            let mut b = branch_doc((hb, &Continued::omega(hb)), piece, &doc.dofs);
            b.id = doc.branches.len();
            b.kind = kind(found);
            b.closed = found.closed;
            if found.detached {
                detached.push((b.id, piece));
            }
            if found.is_isola() {
                let mut ends: Vec<f64> = Vec::new();
                for fold in piece.folds() {
                    if ends
                        .iter()
                        .any(|e| (e - fold.lambda).abs() <= 1e-6 * fold.lambda)
                    {
                        continue;
                    }
                    let curve = fold_curve(hb, b.id, fold, target, fold_limit, &traced.settings)?;
                    ends.extend(curve.end.map(|e| e[1]));
                    fold_curves.push(curve);
                }
            }
            doc.branches.push(b);
        }
    }
    let checks = check_curves(hb, &detached, request, &traced.settings, (target, bounds))?;
    if doc.provenance.model_file.is_some() {
        add_amplitudes(doc, &hb.layout().coefficients());
    }
    doc.isola_search = Some(IsolaSearchDoc {
        parameter: HbParameter::Zeta.name().into(),
        value: target,
        homotopy_from: searched.homotopy_from,
        base_grid_points: request.grid,
        grid_points: report.grid.len(),
        refined_at: report.refined_at.clone(),
        spacing: [report.spacing.0, report.spacing.1],
        random_seeds_per_probe: searched.random_seeds,
        seed: request.seed,
        counts: report.counts,
        neighbour_branches: searched.neighbours,
        fold_curves,
        carried,
        checks,
    });
    Ok(())
}

/// The checks of the module documentation for every detached branch (document id, branch).
fn check_curves(
    hb: &HarmonicBalance<StrutLaw>,
    detached: &[(usize, &Branch)],
    request: &IsolaRequest,
    settings: &Settings,
    (target, bounds): (f64, (f64, f64)),
) -> Result<Vec<CurveCheckDoc>, ResponseError> {
    if request.shoot_points == 0 && request.higher_check.is_none() {
        return Ok(Vec::new());
    }
    if request.shoot_points > 0 && hb.is_hysteretic() {
        return Err(ResponseError::Hysteretic {
            field: "shoot_points",
        });
    }
    let higher = request
        .higher_check
        .map(|extra| {
            let layout = hb.layout();
            let up = HarmonicLayout {
                max_harmonic: layout.max_harmonic + extra,
                ..layout
            };
            HarmonicBalance::with_kinematics(hb.system().clone(), up, hb.kinematics().clone())
        })
        .transpose()?;
    let shooting = ShootingSettings::default();
    detached
        .iter()
        .map(|&(id, branch)| {
            let picks = spread(branch.points.len(), request.shoot_points);
            let shots: Vec<_> = picks
                .par_iter()
                .map(|&i| {
                    let p = &branch.points[i];
                    (i, shoot(hb, &p.x, p.lambda, &shooting))
                })
                .collect();
            let confirmed: Vec<_> = shots
                .iter()
                .filter(|(_, s)| s.confirms(&shooting))
                .collect();
            let stability_agrees = branch.points[0].floquet.is_some().then(|| {
                confirmed
                    .iter()
                    .filter(|(i, s)| {
                        branch.points[*i].floquet.as_ref().map(|f| f.unstable) == s.unstable
                    })
                    .count()
            });
            let worst = |f: fn(&crate::stability::confirm::Shot) -> f64| {
                shots.iter().map(|(_, s)| f(s)).reduce(f64::max)
            };
            let span = span(&branch.points);
            let higher = match &higher {
                Some(up) => Some(higher_span(
                    hb,
                    up,
                    branch,
                    span,
                    settings,
                    (target, bounds),
                )?),
                None => None,
            };
            Ok(CurveCheckDoc {
                branch: id,
                span,
                points_shot: shots.len(),
                points_confirmed: confirmed.len(),
                shot_stops: shots.iter().map(|(_, s)| s.status.name().into()).collect(),
                largest_residual: worst(|s| s.residual),
                largest_distance: worst(|s| s.distance),
                stability_agrees,
                confirmed: !shots.is_empty() && confirmed.len() == shots.len(),
                higher,
            })
        })
        .collect()
}

/// Points of a branch tried, in turn, to carry it to the higher H of the convergence check.
const HIGHER_TRIES: usize = 4;

/// `branch` (its Ω span `span`) at the balance `up`: carried there from a few of its points in
/// turn until one traces a closed loop, and that loop's span compared.
fn higher_span(
    hb: &HarmonicBalance<StrutLaw>,
    up: &HarmonicBalance<StrutLaw>,
    branch: &Branch,
    span: [f64; 2],
    settings: &Settings,
    (target, bounds): (f64, (f64, f64)),
) -> Result<HigherHarmonicsDoc, ResponseError> {
    let ladder = Ladder::new(hb.layout(), up)?;
    let mut p = up.parameters();
    p[LENSES.1] = target;
    let plain = Settings {
        detect_branch_points: false,
        detect_events: false,
        ..settings.clone()
    };
    let closed = spread(branch.points.len(), HIGHER_TRIES)
        .into_iter()
        .find_map(|i| {
            let point = &branch.points[i];
            let x = ladder.carry(&point.x, point.lambda).ok()?;
            let traced = Continuation::new(up, plain.clone())
                .ok()?
                .with_parameters(&p)
                .with_lens(LENSES.0)
                .run_bounded(&x, point.lambda, Direction::Increasing, bounds)
                .ok()?;
            (traced.stop.reason == StopReason::ClosedLoop).then(|| self::span(&traced.points))
        });
    let difference = closed.map(|c| (c[0] - span[0]).abs().max((c[1] - span[1]).abs()));
    Ok(HigherHarmonicsDoc {
        harmonics: up.layout().max_harmonic,
        span: closed,
        difference,
        agrees: difference.is_some_and(|d| d <= SPAN_TOLERANCE),
        tolerance: SPAN_TOLERANCE,
    })
}

/// The lenses of the search: Ω, the frequency the branches are traced in, and ζ, uniform over
/// the DOFs, held at the target.
const LENSES: (usize, usize) = (HbParameter::Omega as usize, HbParameter::Zeta as usize);

/// The main branch is also traced at these multiples of the target ζ; its crossings of every
/// probe are seeds.
const NEIGHBOURS: [f64; 4] = [0.8, 0.9, 1.1, 1.25];

/// `isola` when detached, else `connected`.
fn kind(found: &FoundBranch) -> BranchKind {
    match found.detached {
        true => BranchKind::Isola,
        false => BranchKind::Connected,
    }
}

/// The fold curve in (Ω, ζ) through `fold` of the isola with document id `id`, continued from
/// the target ζ up to `limit`: where ζ turns, this fold meets another one of the isola and both
/// cease to exist.
fn fold_curve(
    hb: &HarmonicBalance<StrutLaw>,
    id: usize,
    fold: &SpecialPoint,
    target: f64,
    limit: f64,
    settings: &Settings,
) -> Result<FoldCurveDoc, ResponseError> {
    let mut p = hb.parameters();
    p[LENSES.1] = target;
    let curve =
        FoldCurve::new(hb, fold, &p, LENSES, settings.fd_step).map_err(ResponseError::Search)?;
    let s = Settings {
        detect_branch_points: false,
        detect_events: false,
        ..settings.clone()
    };
    let n = curve.start().len() - 1;
    let traced = Continuation::new(&curve, s)
        .map_err(ResponseError::Search)?
        .with_lens(curve.mu_lens())
        .run(curve.start(), target, limit);
    Ok(match traced {
        Ok(b) => FoldCurveDoc {
            branch: id,
            start_omega: fold.lambda,
            turns: b.folds().map(|f| [f.lambda, f.x[n]]).collect(),
            end: Some([b.stop.lambda, b.stop.x[n]]),
            stop: format!("{:?}", b.stop.reason),
        },
        Err(e) => FoldCurveDoc {
            branch: id,
            start_omega: fold.lambda,
            turns: Vec::new(),
            end: None,
            stop: e.to_string(),
        },
    })
}

/// The main branch at another ζ, without stability (only its states are used, as seeds), or
/// `None` when it cannot be started from either guess.
fn response_at(
    hb: &HarmonicBalance<StrutLaw>,
    zeta: f64,
    (lo, hi): (f64, f64),
    settings: &Settings,
) -> Option<Branch> {
    let mut p = hb.parameters();
    p[LENSES.1] = zeta;
    let engine = || Ok(Continuation::new(hb, settings.clone())?.with_parameters(&p));
    run_from_guesses(hb, engine, (lo, hi)).ok()
}
