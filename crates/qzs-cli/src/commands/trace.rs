//! `qzs-cont trace --from Ω₀ --to Ω₁`: continuation of the harmonic-balance frequency response.
//!
//! Every argument is checked before anything is computed; the options become a typed request
//! (qzs_model::response::request), which the library traces; every output is rendered in memory,
//! staged in a temporary file and renamed into place only when all of them are ready.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::format::number;
use crate::progress::Progress;
use crate::{EngineArgs, FloquetArg, KinematicsArg, LandingsArg, LawArg, TraceArgs};
use continuation::{ContinuationError, Settings};
use periodic::provider::FloquetMethod;
use qzs_model::params::LawKind;
use qzs_model::response::document::law_name;
use qzs_model::response::request::{
    check_samples, Harmonics, Model, StrutKinematics, TraceRequest, AUTO_MAX_HARMONICS, AUTO_TOL_DB,
};
use qzs_model::response::trace::{trace, Hooks, Traced};
use qzs_model::response::vary::{vary_key, Vary, VARY_KEYS};
use qzs_model::stability::Landings;
use std::sync::OnceLock;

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
pub(crate) fn settings(args: &EngineArgs) -> Result<Settings, CliError> {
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

impl From<LawArg> for LawKind {
    fn from(law: LawArg) -> Self {
        match law {
            LawArg::Cubic => LawKind::Cubic,
            LawArg::Exact => LawKind::Exact,
            LawArg::Linear => LawKind::Linear,
        }
    }
}

/// An engine failure of the main branch as the CLI reports it; `(from, to)` as given.
pub fn engine_error(e: ContinuationError, (from, to): (f64, f64)) -> CliError {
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
            CliError::arg("--from/--to", format!("{r} (got {from} to {to})"))
        }
        other => CliError::failure(other),
    }
}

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
        let tolerance_db = args.tol.unwrap_or(AUTO_TOL_DB);
        positive("--tol", tolerance_db)?;
        let max = args
            .max_harmonics
            .map_or(AUTO_MAX_HARMONICS.to_string(), |m| m.to_string());
        let max = in_range("--max-harmonics", &max, "")?;
        return Ok(Harmonics::Auto { max, tolerance_db });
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

/// Parses `--samples` ([`check_samples`]).
fn samples(args: &TraceArgs, harmonics: &Harmonics) -> Result<Option<usize>, CliError> {
    check_samples(args.samples, harmonics, "--harmonics").map_err(|e| CliError::arg("--samples", e))
}

/// What `trace` computed, before anything is written.
pub(crate) struct Computed {
    /// The library's result: the document, the balance, the main branch.
    pub traced: Traced,
    /// Indices of the DOFs asked for by --dof.
    pub dofs: Vec<usize>,
    plot_format: Option<crate::figures::Format>,
}

/// Runs the command.
pub fn run(args: TraceArgs) -> Result<(), CliError> {
    let computed = compute(&args)?;
    write(&computed, &args)?;
    print!(
        "{}",
        crate::output::summary::render(&computed.traced.document, &computed.dofs)
    );
    Ok(())
}

/// The progress of a trace: a spinner over the main branch's points, then (with the time-domain
/// validation) a bar over the sweeps' frequencies, made when the first one settles.
struct TraceProgress {
    tracing: Progress,
    sweeping: OnceLock<Option<Progress>>,
}

impl TraceProgress {
    /// One more settled frequency of `total`; the spinner is done by then.
    fn sweep(&self, done: usize, total: usize) {
        let bar = self.sweeping.get_or_init(|| {
            self.tracing.finish();
            // The heartbeat setting was read without error for the spinner.
            Progress::new("sweep", "frequencies").ok()
        });
        if let Some(bar) = bar {
            bar.update(done, Some(total), || "time-domain sweep".into());
        }
    }

    fn finish(&self) {
        self.tracing.finish();
        if let Some(Some(bar)) = self.sweeping.get() {
            bar.finish();
        }
    }
}

/// Traces `request` with the progress shown on stderr; errors name the options.
pub(crate) fn traced(request: &TraceRequest) -> Result<Traced, CliError> {
    let progress = TraceProgress {
        tracing: Progress::counter("tracing", "points")?,
        sweeping: OnceLock::new(),
    };
    let tick = |done: usize, total: usize| progress.sweep(done, total);
    let hooks = Hooks {
        observer: Some(&progress.tracing),
        sweep: Some(&tick),
    };
    let traced = trace(request, hooks);
    progress.finish();
    traced.map_err(|e| super::response_error(e, (request.from, request.to)))
}

/// The landings of `--landings` (none when not given); refused with `--no-stability`, which
/// predicts no jumps.
fn landings(args: &TraceArgs) -> Result<Landings, CliError> {
    match (args.landings, args.no_stability) {
        (Some(_), true) => Err(CliError::arg(
            "--landings",
            "needs the stability (the predicted jumps); drop --no-stability or --landings",
        )),
        (Some(LandingsArg::Integrate), false) => Ok(Landings::Integrate),
        (Some(LandingsArg::None) | None, _) => Ok(Landings::None),
    }
}

/// The trace in another parameter of `--vary KEY --omega W`, or none without `--vary`; the key
/// from [`VARY_KEYS`], `--omega` given with `--vary` and only with it.
fn vary(args: &TraceArgs) -> Result<Option<Vary>, CliError> {
    match (&args.vary, args.omega) {
        (None, None) => Ok(None),
        (None, Some(_)) => Err(CliError::arg(
            "--omega",
            "acts only with --vary (a trace in Ω runs from --from to --to)",
        )),
        (Some(_), None) => Err(CliError::arg(
            "--vary",
            "needs --omega, the fixed Ω of a trace in another parameter",
        )),
        (Some(name), Some(omega)) => {
            let key = vary_key(name).ok_or_else(|| {
                CliError::arg(
                    "--vary",
                    format!(
                        "unknown key {name:?}; must be one of {}",
                        VARY_KEYS.map(|k| k.name).join(", ")
                    ),
                )
            })?;
            Ok(Some(Vary { key, omega }))
        }
    }
}

/// The typed request of `args` with the DOFs of `--dof` and the format of `--plot`, after every
/// option and output is checked.
pub(crate) fn request(
    args: &TraceArgs,
) -> Result<(TraceRequest, Vec<usize>, Option<crate::figures::Format>), CliError> {
    let vary = vary(args)?;
    if vary.is_none() {
        super::frequency_range(args.from, args.to)?;
    }
    let settings = settings(&args.engine)?;
    let harmonics = harmonics(args)?;
    let samples = samples(args, &harmonics)?;
    let time_domain_points = args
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
    if let (Some(_), Some(crate::figures::Format::Html)) = (&vary, plot_format) {
        return Err(CliError::arg(
            "--plot",
            "an .html page plots over Ω only; with --vary write .svg or .png",
        ));
    }
    let landings = landings(args)?;
    super::refuse_overlaps(
        &[
            ("--out", args.out.as_deref()),
            ("--csv", args.csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        args.model.params.as_deref(),
    )?;
    let mut model = super::model(&args.model)?;
    let dofs = super::parse_dofs(&args.dof, &model.dof_names())?;
    match &mut model {
        Model::Hexapod { params, .. } => {
            if let (true, Some(law)) = (args.model.linear, args.law) {
                return Err(CliError::arg(
                    "--linear",
                    format!(
                        "conflicts with --law {}; --linear is --law linear, give one of the two",
                        law_name(law.into())
                    ),
                ));
            }
            if let Some(law) = args.law {
                params.strut.law = law.into();
            }
        }
        Model::File { .. } => {
            if args.law.is_some() {
                return Err(CliError::arg(
                    "--law",
                    "only for --model hexapod (a model file gives the law of each element)",
                ));
            }
        }
        Model::Strut { .. } => {
            if args.law.is_some() {
                return Err(CliError::arg(
                    "--law",
                    "only for --model hexapod (the strut model's law is k₁x + k₃x³; set --k1, --k3)",
                ));
            }
        }
    }
    let request = TraceRequest {
        model,
        overrides: super::overrides(&args.model),
        from: args.from,
        to: args.to,
        harmonics,
        even: args.even,
        kinematics: match args.kinematics {
            KinematicsArg::Small => StrutKinematics::Small,
            KinematicsArg::Exact => StrutKinematics::Exact,
        },
        stability: !args.no_stability,
        floquet: match args.floquet {
            FloquetArg::Auto => None,
            FloquetArg::Hill => Some(FloquetMethod::Hill),
            FloquetArg::Monodromy => Some(FloquetMethod::Monodromy),
        },
        landings,
        linear_counterpart: args.compare_linear,
        time_domain_points,
        samples,
        settings,
        vary,
    };
    request
        .validate()
        .map_err(|e| super::response_error(e, (args.from, args.to)))?;
    Ok((request, dofs, plot_format))
}

/// Checks every argument and output, then traces the main branch and builds its document.
pub(crate) fn compute(args: &TraceArgs) -> Result<Computed, CliError> {
    let (request, dofs, plot_format) = request(args)?;
    Ok(Computed {
        traced: traced(&request)?,
        dofs,
        plot_format,
    })
}

/// Writes the --out, --csv and --plot files of `computed`: staged, then committed together.
pub(crate) fn write(computed: &Computed, args: &TraceArgs) -> Result<(), CliError> {
    let (doc, dofs) = (&computed.traced.document, &computed.dofs);
    let mut staged = Staged::default();
    if let Some(p) = &args.out {
        staged.stage(
            "--out",
            p,
            doc.to_json().map_err(CliError::failure)?.as_bytes(),
        )?;
    }
    if let Some(p) = &args.csv {
        staged.stage("--csv", p, crate::output::csv::render(doc, dofs).as_bytes())?;
    }
    if let (Some(p), Some(format)) = (&args.plot, computed.plot_format) {
        let bytes = crate::figures::render_document(doc, dofs, args.compare_linear, None, format)?;
        staged.stage("--plot", p, &bytes)?;
    }
    staged.commit()
}
