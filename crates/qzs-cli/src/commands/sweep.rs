//! `qzs-cont sweep --from Ω₀ --to Ω₁`: time-domain frequency sweeps (paper Eq. 17), and the runner
//! `trace --validate` shares.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::json::{Document, TimeDomain, SCHEMA, SCHEMA_VERSION};
use crate::{SweepArgs, SweepDirection};
use continuation::Settings;
use qzs_model::harmonics::HarmonicLayout;
use qzs_model::system::StrutSystem;
use qzs_model::time_domain::{log_spaced, sweep, sweep_both, Direction, SweepError, SweepSettings};
use std::io::IsTerminal;

/// A frequency count given on the command line: an integer >= 2.
pub fn point_count(arg: &str, n: i64) -> Result<usize, CliError> {
    usize::try_from(n)
        .ok()
        .filter(|n| *n >= 2)
        .ok_or_else(|| CliError::arg(arg, format!("{n} is not allowed; must be an integer >= 2")))
}

fn sweep_error(e: SweepError) -> CliError {
    match e {
        SweepError::Invalid { .. } => CliError::arg("sweep", e),
        other => CliError::failure(other),
    }
}

/// Sweeps `system` over `points` log-spaced frequencies in `range` in `direction`, with a
/// progress bar on stderr when it is a terminal.
pub fn run_sweeps(
    system: &StrutSystem,
    range: (f64, f64),
    points: usize,
    direction: SweepDirection,
) -> Result<TimeDomain, CliError> {
    let frequencies = log_spaced(range.0, range.1, points).map_err(sweep_error)?;
    let settings = SweepSettings::default();
    let sweeps_run = if direction == SweepDirection::Both {
        2
    } else {
        1
    };
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new((sweeps_run * points) as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frequencies, time-domain sweep ({elapsed})",
        ) {
            bar.set_style(style);
        }
        bar
    });
    let tick = |_: Direction, _: usize| {
        if let Some(bar) = &bar {
            bar.inc(1);
        }
    };
    let sweeps = match direction {
        SweepDirection::Both => {
            let both =
                sweep_both(system, &frequencies, &settings, Some(&tick)).map_err(sweep_error)?;
            vec![both.up, both.down]
        }
        SweepDirection::Up | SweepDirection::Down => {
            let (dir, ordered) = match direction {
                SweepDirection::Up => (Direction::Up, frequencies),
                _ => (Direction::Down, frequencies.into_iter().rev().collect()),
            };
            vec![sweep(system, &ordered, dir, &settings, Some(&tick)).map_err(sweep_error)?]
        }
    };
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    Ok(TimeDomain { sweeps })
}

/// Runs the command.
pub fn run(args: SweepArgs) -> Result<(), CliError> {
    super::frequency_range(args.from, args.to)?;
    let points = point_count("--points", args.points)?;
    if let Some(p) = &args.out {
        super::check_output("--out", p, &["json"])?;
    }
    let plot_format = super::plot_output(args.plot.as_deref())?;
    let model = super::model(&args.model)?;
    let names = model.dof_names();
    let dofs = super::parse_dofs(&args.dof, &names)?;
    let range = (args.from.min(args.to), args.from.max(args.to));
    let time_domain = run_sweeps(&model.system(), range, points, args.direction)?;
    let doc = Document {
        schema: SCHEMA.into(),
        schema_version: SCHEMA_VERSION,
        provenance: super::trace::provenance(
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
    };
    let mut staged = Staged::default();
    if let Some(p) = &args.out {
        staged.stage("--out", p, doc.to_json()?.as_bytes())?;
    }
    if let (Some(p), Some(format)) = (&args.plot, plot_format) {
        staged.stage(
            "--plot",
            p,
            &crate::plot::render(&doc, &dofs, false, format)?,
        )?;
    }
    staged.commit()?;
    print!("{}", crate::output::summary::render(&doc, &dofs));
    Ok(())
}
