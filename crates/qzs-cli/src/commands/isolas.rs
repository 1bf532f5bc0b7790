//! `qzs-cont isolas`: the main branch as `trace` computes it, then the search for detached
//! branches over the same range (continuation::isola_search) with the harmonic balance as a
//! two-parameter system in (Ω, ζ): deflated multi-start at every probe frequency, homotopy in ζ
//! from a connected configuration, branch switching at the main branch's branch points.

use super::trace::{self, branch_doc, start_guesses, Computed};
use crate::error::CliError;
use crate::output::format::number;
use crate::output::json::{BranchKind, Document, FoldCurveDoc, IsolaSearchDoc};
use crate::progress::Progress;
use crate::IsolasArgs;
use continuation::{
    search_isolas, Branch, Continuation, FoldCurve, FoundBranch, Homotopy, Problem, SearchInput,
    SearchProgress, SearchSettings, Settings, SpecialPoint,
};
use periodic::balance::{HarmonicBalance, HbParameter};
use periodic::hill::Hill;
use qzs_model::strut::StrutLaw;
use std::time::Instant;

/// Default of `--homotopy-from`: a ζ at which the paper's response is connected.
const HOMOTOPY_FROM: f64 = 0.1;

/// Runs the command.
pub fn run(args: IsolasArgs) -> Result<(), CliError> {
    let (computed, times) = compute(&args)?;
    trace::write(&computed, &args.trace)?;
    print!(
        "{}",
        crate::output::summary::render(&computed.doc, &computed.dofs)
    );
    println!(
        "time: main branch {:.2} s; search {:.2} s (seed branches, search, fold curves)",
        times.0, times.1
    );
    Ok(())
}

/// The document `isolas` writes for `args`: the main branch and every branch found (also used
/// by `figure`).
pub fn document(args: &IsolasArgs) -> Result<Document, CliError> {
    compute(args).map(|(c, _)| c.doc)
}

/// The main branch, the search, and the wall times (s) of both.
fn compute(args: &IsolasArgs) -> Result<(Computed, (f64, f64)), CliError> {
    let grid = usize::try_from(args.grid)
        .ok()
        .filter(|g| (2..=100_000).contains(g))
        .ok_or_else(|| {
            CliError::arg("--grid", format!("must be 2 to 100000, got {}", args.grid))
        })?;
    let random_seeds = usize::try_from(args.seeds)
        .ok()
        .filter(|s| *s <= 1_000_000)
        .ok_or_else(|| {
            CliError::arg(
                "--seeds",
                format!("must be 0 to 1000000, got {}", args.seeds),
            )
        })?;
    if args.no_homotopy && args.homotopy_from.is_some() {
        return Err(CliError::arg(
            "--homotopy-from",
            "has no effect with --no-homotopy; give one of the two",
        ));
    }
    let from = args.homotopy_from.unwrap_or(HOMOTOPY_FROM);
    let usable = from.is_finite() && from > 0.0;
    if !args.no_homotopy && !usable {
        return Err(CliError::arg(
            "--homotopy-from",
            format!("must be finite and > 0, got {}", number(from)),
        ));
    }
    let progress = Progress::new("isolas", "probes")?;
    let started = Instant::now();
    let mut computed = trace::compute(&args.trace)?;
    let main_time = started.elapsed().as_secs_f64();
    let hb = &computed.hb;
    let zeta = &hb.system().zeta;
    let target = zeta[0];
    if !args.no_homotopy && zeta.iter().any(|z| *z != target) {
        return Err(CliError::arg(
            "--homotopy-from",
            "the homotopy in ζ needs the same ζ in every DOF; set --zeta or add --no-homotopy",
        ));
    }
    let hill = match args.trace.no_stability {
        true => None,
        false => Some(Hill::new(hb).map_err(|e| CliError::arg("--harmonics", e))?),
    };
    let bounds = (
        args.trace.from.min(args.trace.to),
        args.trace.from.max(args.trace.to),
    );
    // Best effort, as the neighbouring responses below: a response that cannot be traced only
    // means fewer seeds.
    let connected = (!args.no_homotopy && from != target)
        .then(|| response_at(hb, from, bounds, &computed.settings))
        .flatten();
    let homotopy_from = connected.as_ref().map(|_| from);
    let neighbours: Vec<Branch> = NEIGHBOURS
        .iter()
        .filter_map(|f| response_at(hb, f * target, bounds, &computed.settings))
        .collect();
    let seeds = |omega: f64| start_guesses(hb, omega);
    let show = |p: &SearchProgress| {
        progress.update(p.probes_done, Some(p.probes), || {
            format!(
                "round {}, {} roots ({} traced), {} isolas",
                p.round, p.roots, p.roots_done, p.isolas
            )
        })
    };
    let settings = SearchSettings {
        grid_points: grid,
        random_seeds,
        seed: args.seed,
        continuation: computed.settings.clone(),
        ..SearchSettings::default()
    };
    let parameters = hb.parameters();
    let input = SearchInput {
        parameters: &parameters,
        lenses: LENSES,
        mu: target,
        bounds,
        known: std::slice::from_ref(&computed.branch),
        homotopy: connected.as_ref().map(|branch| Homotopy {
            mu_from: from,
            branch,
        }),
        neighbours: &neighbours,
        floquet: hill.as_ref().map(|h| h as _),
        seeds: &seeds,
        progress: Some(&show),
    };
    let report = search_isolas(hb, &input, &settings);
    progress.finish();
    let report = report.map_err(CliError::failure)?;

    let fold_limit = homotopy_from.unwrap_or(HOMOTOPY_FROM).max(2.0 * target);
    let doc = &mut computed.doc;
    let mut fold_curves = Vec::new();
    for found in &report.branches {
        for piece in &found.pieces {
            let mut b = branch_doc(hb, piece, &doc.dofs);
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
                    let curve = fold_curve(hb, b.id, fold, target, fold_limit, &computed.settings)?;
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
        base_grid_points: grid,
        grid_points: report.grid.len(),
        refined_at: report.refined_at.clone(),
        spacing: [report.spacing.0, report.spacing.1],
        random_seeds_per_probe: random_seeds,
        seed: args.seed,
        counts: report.counts,
        neighbour_branches: neighbours.len(),
        fold_curves,
    });
    let search_time = started.elapsed().as_secs_f64() - main_time;
    Ok((computed, (main_time, search_time)))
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
) -> Result<FoldCurveDoc, CliError> {
    let mut p = hb.parameters();
    p[LENSES.1] = target;
    let curve =
        FoldCurve::new(hb, fold, &p, LENSES, settings.fd_step).map_err(CliError::failure)?;
    let s = Settings {
        detect_branch_points: false,
        detect_events: false,
        ..settings.clone()
    };
    let n = curve.start().len() - 1;
    let traced = Continuation::new(&curve, s)
        .map_err(CliError::failure)?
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
    trace::run_from_guesses(hb, engine, (lo, hi)).ok()
}
