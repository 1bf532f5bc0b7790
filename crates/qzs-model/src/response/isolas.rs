//! The search for detached branches over a traced response's range (continuation::isola_search),
//! with the harmonic balance as a two-parameter system in (Ω, ζ): deflated multi-start at every
//! probe frequency, homotopy in ζ from a connected configuration, branch switching at the main
//! branch's branch points; each isola's folds continued in ζ (fold curves).

use super::document::{BranchKind, FoldCurveDoc, IsolaSearchDoc};
use super::error::ResponseError;
use super::trace::{branch_doc, run_from_guesses, start_guesses, Traced};
use crate::strut::StrutLaw;
use continuation::{
    search_isolas, Branch, Continuation, FoldCurve, FoundBranch, Homotopy, Problem, SearchInput,
    SearchProgress, SearchSettings, Settings, SpecialPoint,
};
use periodic::balance::{HarmonicBalance, HbParameter};

/// Default start of the homotopy: a ζ at which the paper's response is connected.
pub const HOMOTOPY_FROM: f64 = 0.1;

/// What to search: the probes, the seeds, and the homotopy.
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

/// Searches the range of `traced` for detached branches and appends every branch found to its
/// document, with the record of the search; `progress` sees the probes as they are done.
///
/// # Errors
/// [`IsolaRequest::validate`]'s; [`ResponseError::NonUniformZeta`] for a homotopy when the ζ of
/// the DOFs differ, and [`ResponseError::Search`] when the search or a fold curve fails.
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
    // Best effort, as the neighbouring responses below: a response that cannot be traced only
    // means fewer seeds.
    let connected = request
        .homotopy_from
        .filter(|from| *from != target)
        .and_then(|from| response_at(hb, from, bounds, &traced.settings).map(|b| (from, b)));
    let homotopy_from = connected.as_ref().map(|(from, _)| *from);
    let neighbours: Vec<Branch> = NEIGHBOURS
        .iter()
        .filter_map(|f| response_at(hb, f * target, bounds, &traced.settings))
        .collect();
    let seeds = |omega: f64| start_guesses(hb, omega);
    let settings = SearchSettings {
        grid_points: request.grid,
        random_seeds: request.random_seeds,
        seed: request.seed,
        continuation: traced.settings.clone(),
        ..SearchSettings::default()
    };
    let parameters = hb.parameters();
    let input = SearchInput {
        parameters: &parameters,
        lenses: LENSES,
        mu: target,
        bounds,
        known: std::slice::from_ref(&traced.branch),
        homotopy: connected.as_ref().map(|(mu_from, branch)| Homotopy {
            mu_from: *mu_from,
            branch,
        }),
        neighbours: &neighbours,
        floquet: traced.floquet.as_ref().map(|f| f as _),
        seeds: &seeds,
        progress,
    };
    let report = search_isolas(hb, &input, &settings).map_err(ResponseError::Search)?;

    let fold_limit = homotopy_from.unwrap_or(HOMOTOPY_FROM).max(2.0 * target);
    let doc = &mut traced.document;
    let mut fold_curves = Vec::new();
    for found in &report.branches {
        for piece in &found.pieces {
            let mut b = branch_doc(hb, piece, &doc.dofs, &traced.settings);
            b.id = doc.branches.len();
            b.kind = kind(found);
            b.closed = found.closed;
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
    doc.isola_search = Some(IsolaSearchDoc {
        parameter: HbParameter::Zeta.name().into(),
        value: target,
        homotopy_from,
        base_grid_points: request.grid,
        grid_points: report.grid.len(),
        refined_at: report.refined_at.clone(),
        spacing: [report.spacing.0, report.spacing.1],
        random_seeds_per_probe: request.random_seeds,
        seed: request.seed,
        counts: report.counts,
        neighbour_branches: neighbours.len(),
        fold_curves,
    });
    Ok(())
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
