//! `qzs-cont isolas`: the main branch as `trace` computes it, then the search for detached
//! branches over the same range (qzs_model::response::isolas).

use super::trace::{self, Computed};
use crate::error::CliError;
use crate::progress::Progress;
use crate::IsolasArgs;
use continuation::SearchProgress;
use qzs_model::response::isolas::{
    search, IsolaRequest, GRID_RANGE, HOMOTOPY_FROM, MAX_COUNT, MAX_RANDOM_SEEDS,
};
use qzs_model::response::trace::Traced;
use std::time::Instant;

/// Runs the command.
pub fn run(args: IsolasArgs) -> Result<(), CliError> {
    let (computed, times) = compute(&args)?;
    trace::write(&computed, &args.trace)?;
    print!(
        "{}",
        crate::output::summary::render(&computed.traced.document, &computed.dofs)
    );
    println!(
        "time: main branch {:.2} s; search {:.2} s (seed branches, search, fold curves)",
        times.0, times.1
    );
    Ok(())
}

/// The search request of `args`, checked.
pub(crate) fn request(args: &IsolasArgs) -> Result<IsolaRequest, CliError> {
    if args.trace.vary.is_some() {
        return Err(CliError::arg(
            "--vary",
            "only for trace: the isola search probes frequencies over an Ω range",
        ));
    }
    let grid = usize::try_from(args.grid)
        .ok()
        .filter(|g| GRID_RANGE.contains(g))
        .ok_or_else(|| {
            CliError::arg(
                "--grid",
                format!(
                    "must be {} to {}, got {}",
                    GRID_RANGE.start(),
                    GRID_RANGE.end(),
                    args.grid
                ),
            )
        })?;
    let random_seeds = usize::try_from(args.seeds)
        .ok()
        .filter(|s| *s <= MAX_RANDOM_SEEDS)
        .ok_or_else(|| {
            CliError::arg(
                "--seeds",
                format!("must be 0 to {MAX_RANDOM_SEEDS}, got {}", args.seeds),
            )
        })?;
    if args.no_homotopy && args.homotopy_from.is_some() {
        return Err(CliError::arg(
            "--homotopy-from",
            "has no effect with --no-homotopy; give one of the two",
        ));
    }
    let count = |name: &'static str, value: i64, min: usize| {
        usize::try_from(value)
            .ok()
            .filter(|v| (min..=MAX_COUNT).contains(v))
            .ok_or_else(|| {
                CliError::arg(name, format!("must be {min} to {MAX_COUNT}, got {value}"))
            })
    };
    let low_harmonics = count("--search-harmonics", args.search_harmonics, 1)?;
    let shoot_points = count("--shoot", args.shoot, 0)?;
    let higher = count("--check-harmonics", args.check_harmonics, 0)?;
    let request = IsolaRequest {
        grid,
        random_seeds,
        seed: args.seed,
        homotopy_from: (!args.no_homotopy).then(|| args.homotopy_from.unwrap_or(HOMOTOPY_FROM)),
        low_harmonics: Some(low_harmonics),
        shoot_points,
        higher_check: (higher > 0).then_some(higher),
    };
    request
        .validate()
        .map_err(|e| super::response_error(e, (args.trace.from, args.trace.to)))?;
    Ok(request)
}

/// Searches `computed`'s range as `request` asks, with a progress bar on stderr (made by the
/// caller, so that it spans the main branch too).
pub(crate) fn searched(
    traced: &mut Traced,
    request: &IsolaRequest,
    progress: &Progress,
) -> Result<(), CliError> {
    let show = |p: &SearchProgress| {
        progress.update(p.probes_done, Some(p.probes), || {
            format!(
                "round {}, {} roots ({} traced), {} isolas",
                p.round, p.roots, p.roots_done, p.isolas
            )
        })
    };
    let found = search(traced, request, Some(&show));
    progress.finish();
    let continuation = &traced.document.provenance.continuation;
    found.map_err(|e| super::response_error(e, (continuation.from, continuation.to)))
}

/// The main branch, the search, and the wall times (s) of both.
fn compute(args: &IsolasArgs) -> Result<(Computed, (f64, f64)), CliError> {
    let request = request(args)?;
    let progress = Progress::new("isolas", "probes")?;
    let started = Instant::now();
    let mut computed = trace::compute(&args.trace)?;
    let main_time = started.elapsed().as_secs_f64();
    searched(&mut computed.traced, &request, &progress)?;
    let search_time = started.elapsed().as_secs_f64() - main_time;
    Ok((computed, (main_time, search_time)))
}
