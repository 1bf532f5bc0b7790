//! `qzs-cont sweep --from Ω₀ --to Ω₁`: time-domain frequency sweeps (paper Eq. 17), and the runner
//! `trace --validate` shares.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::format::number;
use crate::output::json::{Document, TimeDomain, SCHEMA, SCHEMA_VERSION};
use crate::{SweepArgs, SweepDirection};
use continuation::Settings;
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;
use qzs_model::strut::StrutLaw;
use qzs_model::time_domain::{log_spaced, sweep, sweep_both, Direction, SweepError, SweepSettings};

/// Most frequencies of one sweep: each costs at least one settled steady state.
const MAX_POINTS: usize = 100_000;

/// A frequency count given on the command line: an integer from 2 to [`MAX_POINTS`].
pub fn point_count(arg: &str, n: i64) -> Result<usize, CliError> {
    usize::try_from(n)
        .ok()
        .filter(|n| (2..=MAX_POINTS).contains(n))
        .ok_or_else(|| {
            CliError::arg(
                arg,
                format!("{n} is not allowed; must be an integer from 2 to {MAX_POINTS}"),
            )
        })
}

fn sweep_error(e: SweepError) -> CliError {
    match e {
        SweepError::Invalid { .. } => CliError::arg("sweep", e),
        other => CliError::failure(other),
    }
}

/// The direction of the first sweep from `start` to `end`, checked against an explicit
/// `--direction`: `up` needs `start < end`, `down` needs `start > end`.
pub fn first_direction(
    (start, end): (f64, f64),
    direction: SweepDirection,
) -> Result<Direction, CliError> {
    let first = if start < end {
        Direction::Up
    } else {
        Direction::Down
    };
    let (asked, name, needed) = match direction {
        SweepDirection::Both => return Ok(first),
        SweepDirection::Up => (Direction::Up, "up", "below"),
        SweepDirection::Down => (Direction::Down, "down", "above"),
    };
    if asked == first {
        Ok(first)
    } else {
        Err(CliError::arg(
            "--direction",
            format!(
                "{name} contradicts --from {} --to {}, which sweeps the other way; give --from {needed} --to, or leave --direction out (default both: --from to --to, then back)",
                number(start),
                number(end)
            ),
        ))
    }
}

/// Sweeps `system` over `points` log-spaced frequencies between `start` and `end` (either
/// order): the first sweep runs from `start` to `end`, and [`SweepDirection::Both`] adds the
/// return sweep from `end` to `start`, run in parallel, each from rest at its first frequency.
/// An explicit up or down must agree with the order ([`first_direction`]). A progress bar shows on
/// stderr when it is a terminal.
pub fn run_sweeps(
    system: &SecondOrderSystem<StrutLaw>,
    (start, end): (f64, f64),
    points: usize,
    direction: SweepDirection,
) -> Result<TimeDomain, CliError> {
    let first = first_direction((start, end), direction)?;
    let frequencies = log_spaced(start.min(end), start.max(end), points).map_err(sweep_error)?;
    let settings = SweepSettings::default();
    let sweeps_run = if direction == SweepDirection::Both {
        2
    } else {
        1
    };
    let total = sweeps_run * points;
    let progress = crate::progress::Progress::new("sweep", "frequencies")?;
    // Counted and shown under one lock, so the two parallel sweeps' lines count up in order.
    let done = std::sync::Mutex::new(0_usize);
    let tick = |_: Direction, _: usize| {
        let mut n = done
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *n += 1;
        progress.update(*n, Some(total), || "time-domain sweep".into());
    };
    let sweeps = match (direction, first) {
        (SweepDirection::Both, first) => {
            let both =
                sweep_both(system, &frequencies, &settings, Some(&tick)).map_err(sweep_error)?;
            match first {
                Direction::Up => vec![both.up, both.down],
                Direction::Down => vec![both.down, both.up],
            }
        }
        (_, Direction::Up) => {
            vec![
                sweep(system, &frequencies, Direction::Up, &settings, Some(&tick))
                    .map_err(sweep_error)?,
            ]
        }
        (_, Direction::Down) => {
            let descending: Vec<f64> = frequencies.into_iter().rev().collect();
            vec![
                sweep(system, &descending, Direction::Down, &settings, Some(&tick))
                    .map_err(sweep_error)?,
            ]
        }
    };
    progress.finish();
    Ok(TimeDomain { sweeps })
}

/// Runs the command.
pub fn run(args: SweepArgs) -> Result<(), CliError> {
    super::frequency_range(args.from, args.to)?;
    let range = (args.from, args.to);
    first_direction(range, args.direction)?;
    let points = point_count("--points", args.points)?;
    if let Some(p) = &args.out {
        super::check_output("--out", p, &["json"])?;
    }
    let plot_format = super::plot_output(args.plot.as_deref())?;
    super::refuse_overlaps(
        &[
            ("--out", args.out.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        args.model.params.as_deref(),
    )?;
    let model = super::model(&args.model)?;
    let names = model.dof_names();
    let dofs = super::parse_dofs(&args.dof, &names)?;
    let time_domain = run_sweeps(&model.system(), range, points, args.direction)?;
    let doc = Document {
        schema: SCHEMA.into(),
        schema_version: SCHEMA_VERSION,
        provenance: super::provenance::provenance(
            &model,
            &args.model,
            range,
            HarmonicLayout::FIRST,
            Settings::default(),
        ),
        dofs: names,
        coefficients: Vec::new(),
        branches: Vec::new(),
        linear_counterpart: None,
        time_domain: Some(time_domain),
        predicted_jumps: None,
        prediction_ends: None,
        isola_search: None,
        segment_exits: None,
        warnings: Vec::new(),
    };
    let mut staged = Staged::default();
    if let Some(p) = &args.out {
        staged.stage("--out", p, doc.to_json()?.as_bytes())?;
    }
    if let (Some(p), Some(format)) = (&args.plot, plot_format) {
        staged.stage(
            "--plot",
            p,
            &crate::plot::Figure::of_document(&doc, &dofs, false).render(format)?,
        )?;
    }
    staged.commit()?;
    print!("{}", crate::output::summary::render(&doc, &dofs));
    Ok(())
}
