//! `qzs-cont sweep --from Ω₀ --to Ω₁`: time-domain frequency sweeps (paper Eq. 17), computed by
//! qzs_model::response::sweep.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::{SweepArgs, SweepDirection};
use qzs_model::response::sweep::{first_direction, Directions, SweepRequest, MAX_POINTS};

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

impl From<SweepDirection> for Directions {
    fn from(direction: SweepDirection) -> Self {
        match direction {
            SweepDirection::Up => Directions::Up,
            SweepDirection::Down => Directions::Down,
            SweepDirection::Both => Directions::Both,
        }
    }
}

/// Runs the command.
pub fn run(args: SweepArgs) -> Result<(), CliError> {
    let range = (args.from, args.to);
    super::frequency_range(args.from, args.to)?;
    let directions = Directions::from(args.direction);
    first_direction(range, directions).map_err(|e| super::response_error(e, range))?;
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
    let dofs = super::parse_dofs(&args.dof, &model.dof_names())?;
    let request = SweepRequest {
        model,
        overrides: super::overrides(&args.model),
        from: args.from,
        to: args.to,
        points,
        directions,
    };
    let progress = crate::progress::Progress::new("sweep", "frequencies")?;
    let tick = |done: usize, total: usize| {
        progress.update(done, Some(total), || "time-domain sweep".into());
    };
    let doc = request.run(Some(&tick));
    progress.finish();
    let doc = doc.map_err(|e| super::response_error(e, range))?;
    let mut staged = Staged::default();
    if let Some(p) = &args.out {
        staged.stage(
            "--out",
            p,
            doc.to_json().map_err(CliError::failure)?.as_bytes(),
        )?;
    }
    if let (Some(p), Some(format)) = (&args.plot, plot_format) {
        staged.stage(
            "--plot",
            p,
            &crate::figures::render_document(&doc, &dofs, false, None, format)?,
        )?;
    }
    staged.commit()?;
    print!("{}", crate::output::summary::render(&doc, &dofs));
    Ok(())
}
