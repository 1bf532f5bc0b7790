//! `qzs-cont nma --mode r --from a₀ --to a₁`: the backbone of a nonlinear mode by the extended
//! periodic motion concept (qzs_model::response::nonlinear_modes).
//!
//! Every argument and output is checked before anything is computed; the outputs are rendered in
//! memory, staged and renamed into place together.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::format::number;
use crate::progress::Progress;
use crate::NmaArgs;
use continuation::{ContinuationError, Control, Point};
use periodic::modes::ModeError;
use qzs_model::response::error::ResponseError;
use qzs_model::response::nonlinear_modes::{nonlinear_modes, ModesRequest};
use qzs_model::response::request::{check_samples, Harmonics};

/// A mode-setup error as the CLI reports it, naming the option behind it.
pub fn mode_error(e: ModeError) -> CliError {
    match e {
        ModeError::NoSuchMode { .. } | ModeError::NoStiffness { .. } => CliError::arg("--mode", e),
        ModeError::NoSuchDof { .. } => CliError::arg("--phase-dof", e),
        ModeError::NoSuchFixedDof { .. } | ModeError::AllFixed => CliError::arg("--start-fixed", e),
        ModeError::NoFirstHarmonic => CliError::arg("--harmonics", e),
        ModeError::Mass => CliError::arg("--model-file", e),
    }
}

/// An engine failure of the backbone, naming the option to change.
fn engine_error(e: ResponseError) -> CliError {
    match e {
        ResponseError::Trace(ContinuationError::StartFailed { lambda, report }) => {
            CliError::failure(format!(
                "--from: Newton did not converge to the mode at modal amplitude {} ({} after {} iterations, residual {:.3e}); start nearer the linear mode with a smaller --from",
                number(10f64.powf(lambda)),
                report.status,
                report.iterations,
                report.residual_norm
            ))
        }
        ResponseError::Trace(ContinuationError::SingularStart { lambda }) => {
            CliError::failure(format!(
                "--from: the start at modal amplitude {} is singular; move --from slightly",
                number(10f64.powf(lambda))
            ))
        }
        other => super::response_error(other, (f64::NAN, f64::NAN)),
    }
}

/// The typed request of `args` and the DOFs of `--dof`, after every option and output is checked.
fn request(args: &NmaArgs) -> Result<(ModesRequest, Vec<usize>), CliError> {
    let settings = super::trace::settings(&args.engine)?;
    let harmonics = usize::try_from(args.harmonics)
        .ok()
        .filter(|h| (1..=25).contains(h))
        .ok_or_else(|| {
            CliError::arg(
                "--harmonics",
                format!(
                    "{} is not allowed; must be an integer from 1 to 25",
                    args.harmonics
                ),
            )
        })?;
    let samples = check_samples(args.samples, &Harmonics::Fixed(harmonics), "--harmonics")
        .map_err(|e| CliError::arg("--samples", e))?;
    let mode = usize::try_from(args.mode)
        .ok()
        .filter(|&m| m >= 1)
        .ok_or_else(|| {
            CliError::arg(
                "--mode",
                format!("{} is not allowed; must be an integer >= 1", args.mode),
            )
        })?;
    if let Some(p) = &args.out {
        super::check_output("--out", p, &["json"])?;
    }
    if let Some(p) = &args.plot {
        crate::atomic::output_extension("--plot", p, &["svg", "png"])?;
        crate::atomic::check_writable("--plot", p)?;
    }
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
    let phase_dof = args
        .phase_dof
        .as_ref()
        .map(|name| {
            super::parse_dofs_of("--phase-dof", std::slice::from_ref(name), &names).map(|d| d[0])
        })
        .transpose()?;
    let start_fixed = match args.start_fixed.as_slice() {
        [] => Vec::new(),
        list => super::parse_dofs_of("--start-fixed", list, &names)?,
    };
    if start_fixed.len() == names.len() {
        return Err(mode_error(ModeError::AllFixed));
    }
    let request = ModesRequest {
        overrides: super::overrides(&args.model),
        phase_dof,
        start_fixed,
        even: args.even,
        samples,
        settings,
        ..ModesRequest::new(model, mode, (args.from, args.to), harmonics)
    };
    request
        .validate()
        .map_err(|e| super::response_error(e, (args.from, args.to)))?;
    Ok((request, dofs))
}

/// Runs the command.
pub fn run(args: NmaArgs) -> Result<(), CliError> {
    let (request, dofs) = request(&args)?;
    let progress = Progress::counter("backbone", "points")?;
    let observer = |index: usize, point: &Point| {
        let a = 10f64.powf(point.lambda);
        progress.update(index + 1, None, || format!("modal amplitude {a:.5e}"));
        Control::Continue
    };
    let modes = nonlinear_modes(&request, Some(&observer));
    progress.finish();
    let doc = modes.map_err(engine_error)?.document;
    let mut staged = Staged::default();
    if let Some(p) = &args.out {
        let json = doc.to_json().map_err(CliError::failure)?;
        staged.stage("--out", p, json.as_bytes())?;
    }
    if let Some(p) = &args.plot {
        let format = crate::figures::format_of("--plot", p)?;
        let bytes = crate::plot::Figure::of_modes(&doc).render(format)?;
        staged.stage("--plot", p, &bytes)?;
    }
    staged.commit()?;
    print!("{}", crate::output::modes::render(&doc, &dofs));
    Ok(())
}
