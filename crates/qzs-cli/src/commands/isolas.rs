//! `qzs-cont isolas`: the main branch as `trace` computes it, then the search for detached
//! branches over the same range (continuation::isola_search) with the harmonic balance as a
//! two-parameter system in (Ω, ζ): deflated multi-start at every probe frequency, homotopy in ζ
//! from a connected configuration, branch switching at the main branch's branch points.

use super::trace::{self, branch_doc, start_guesses, Computed};
use crate::error::CliError;
use crate::output::json::{BranchKind, Document, IsolaSearchDoc};
use crate::IsolasArgs;
use continuation::{
    search_isolas, AtFixedMu, Branch, Continuation, FoundBranch, Homotopy, SearchInput,
    SearchSettings, Settings,
};
use qzs_model::hb::{HarmonicBalance, HbParameter};
use qzs_model::two_parameter::FrequencyAnd;
use std::time::Instant;

/// Runs the command.
pub fn run(args: IsolasArgs) -> Result<(), CliError> {
    let (computed, times) = compute(&args)?;
    trace::write(&computed, &args.trace)?;
    print!(
        "{}",
        crate::output::summary::render(&computed.doc, &computed.dofs)
    );
    println!(
        "time: main branch {:.2} s, search {:.2} s",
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
    let started = Instant::now();
    let mut computed = trace::compute(&args.trace)?;
    let hb = &computed.hb;
    let zeta = &hb.system().zeta;
    let target = zeta[0];
    let homotopy_from = match args.no_homotopy {
        true => None,
        false => {
            let from = args.homotopy_from;
            if !(from.is_finite() && from > 0.0) {
                return Err(CliError::arg(
                    "--homotopy-from",
                    format!("must be finite and > 0, got {from}"),
                ));
            }
            if zeta.iter().any(|z| *z != target) {
                return Err(CliError::arg(
                    "--homotopy-from",
                    "the homotopy in ζ needs the same ζ in every DOF; set --zeta or add --no-homotopy",
                ));
            }
            (from != target).then_some(from)
        }
    };
    let mut problem = FrequencyAnd::new(hb, HbParameter::Zeta).map_err(CliError::failure)?;
    if !args.trace.no_stability {
        problem = problem
            .with_stability()
            .map_err(|e| CliError::arg("--harmonics", e))?;
    }
    let bounds = (
        args.trace.from.min(args.trace.to),
        args.trace.from.max(args.trace.to),
    );
    let connected = homotopy_from
        .map(|from| connected_branch(hb, from, bounds, &computed.settings))
        .transpose()?;
    let seeds = |omega: f64| start_guesses(hb, omega);
    let settings = SearchSettings {
        grid_points: grid,
        random_seeds,
        seed: args.seed,
        continuation: computed.settings.clone(),
        ..SearchSettings::default()
    };
    let input = SearchInput {
        mu: target,
        bounds,
        known: std::slice::from_ref(&computed.branch),
        homotopy: homotopy_from
            .zip(connected.as_ref())
            .map(|(mu_from, branch)| Homotopy { mu_from, branch }),
        seeds: &seeds,
    };
    let searching = Instant::now();
    let report = search_isolas(&problem, &input, &settings).map_err(CliError::failure)?;
    let search_time = searching.elapsed().as_secs_f64();
    let main_time = searching.duration_since(started).as_secs_f64();

    let doc = &mut computed.doc;
    for found in &report.branches {
        for piece in &found.pieces {
            let mut b = branch_doc(hb, piece);
            b.id = doc.branches.len();
            b.kind = kind(found);
            b.closed = found.closed;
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
        seeds: report.seeds,
        outcomes: report.outcomes,
        homotopy_paths: report.homotopy_paths,
        known_roots: report.known_roots,
        duplicates: report.duplicates,
        untraced: report.untraced,
        branch_points: report.branch_points,
    });
    Ok((computed, (main_time, search_time)))
}

/// `isola` when detached, else `connected`.
fn kind(found: &FoundBranch) -> BranchKind {
    match found.detached {
        true => BranchKind::Isola,
        false => BranchKind::Connected,
    }
}

/// The main branch at the homotopy's start ζ (no stability: only its states are used).
fn connected_branch(
    hb: &HarmonicBalance,
    zeta: f64,
    (lo, hi): (f64, f64),
    settings: &Settings,
) -> Result<Branch, CliError> {
    let problem = FrequencyAnd::new(hb, HbParameter::Zeta).map_err(CliError::failure)?;
    let fixed = AtFixedMu {
        problem: &problem,
        mu: zeta,
    };
    let mut last = None;
    for guess in start_guesses(hb, lo) {
        let mut engine = Continuation::new(&fixed, settings.clone()).map_err(CliError::failure)?;
        match engine.run(&guess, lo, hi) {
            Ok(b) => return Ok(b),
            Err(e) => last = Some(e),
        }
    }
    Err(CliError::failure(format!(
        "--homotopy-from: the response at ζ = {zeta} could not be traced: {}",
        last.map_or_else(String::new, |e| e.to_string())
    )))
}
