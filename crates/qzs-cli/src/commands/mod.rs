//! Command dispatch, argument parsing into one-line errors, and helpers shared by the commands.

pub mod figure;
pub mod isolas;
pub mod map;
pub mod merge;
pub mod nma;
pub mod plot;
pub mod summary;
pub mod sweep;
pub mod trace;

use crate::error::{CliError, USAGE};
use crate::output::format::number;
use crate::{Cli, Command, ModelArgs, ModelKind};
use clap::error::ErrorKind;
use clap::Parser;
use qzs_model::model_file::ModelFile;
use qzs_model::params::{LawKind, ParamError, Params};
use qzs_model::response::document::{file_kind, Document, Overrides};
use qzs_model::response::error::ResponseError;
use qzs_model::response::nonlinear_modes::ModesDocument;
use qzs_model::response::request::{check_range, Model};
use qzs_model::strut_model::StrutModel;
use qzs_model::time_domain::SweepError;
use std::ffi::OsString;
use std::path::Path;

/// Runs the tool on `args`; returns the exit code. Errors go to stderr as one line.
pub fn main(args: impl IntoIterator<Item = OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.use_stderr() { USAGE } else { 0 };
            }
            eprintln!("{}", first_paragraph(&e.to_string()));
            return USAGE;
        }
    };
    let result = match cli.command {
        Command::Trace(args) => trace::run(args),
        Command::Nma(args) => nma::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Summary(args) => summary::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Isolas(args) => isolas::run(args),
        Command::Map(args) => map::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Figure(args) => figure::run(args),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", e.message);
            e.code
        }
    }
}

/// The first paragraph of a clap error on one line (it names the argument; usage and tips follow).
fn first_paragraph(text: &str) -> String {
    let lines: Vec<&str> = text
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| !l.trim().is_empty())
        .collect();
    let joined = crate::error::one_line(&lines.join(" "));
    if joined.is_empty() {
        "error: invalid arguments".into()
    } else {
        joined
    }
}

/// The parameter set: file or paper, with the overrides applied and validated.
pub fn parameters(args: &ModelArgs) -> Result<(Params, String), CliError> {
    if let Some(z) = args.zeta {
        if !(z.is_finite() && z >= 0.0) {
            return Err(CliError::arg(
                "--zeta",
                format!(
                    "{} is not allowed; damping ratio must be finite and >= 0",
                    number(z)
                ),
            ));
        }
    }
    if let Some(eta) = args.eta {
        if !(eta.is_finite() && eta > 0.0) {
            return Err(CliError::arg(
                "--eta",
                format!(
                    "{} is not allowed; forcing level must be finite and > 0",
                    number(eta)
                ),
            ));
        }
    }
    let (mut params, source) = match &args.params {
        Some(path) => (
            Params::from_file(path).map_err(|e| params_error(path, e, "hexapod"))?,
            path.display().to_string(),
        ),
        None => (Params::paper(), "paper".to_string()),
    };
    if let Some(z) = args.zeta {
        params.zeta = [z; 6];
    }
    if let Some(eta) = args.eta {
        params.excitation.eta = eta;
    }
    if args.linear {
        params.strut.law = LawKind::Linear;
    }
    params
        .validate()
        .map_err(|e| CliError::arg("parameters", e))?;
    Ok((params, source))
}

/// A `--params` error: always names the file, and says so when the file is of another kind (a
/// trace, a figure, the other model's parameters) than the `model` (`hexapod` or `strut`) reads.
fn params_error(path: &Path, e: ParamError, model: &str) -> CliError {
    let kind = std::fs::read_to_string(path)
        .ok()
        .and_then(|text| file_kind(&text));
    let wanted = format!("{model} parameter file");
    match kind {
        Some(kind) if kind != wanted => CliError::arg(
            "--params",
            format!(
                "{}: this is a {kind}, not a {wanted} (see data/{}.json)",
                path.display(),
                if model == "strut" { "strut" } else { "paper" }
            ),
        ),
        // A message about the whole file (unreadable, not JSON) names no field.
        _ if e.field == "parameter file" || e.field == path.display().to_string() => {
            CliError::arg("--params", format!("{}: {}", path.display(), e.message))
        }
        _ => CliError::arg("--params", format!("{}: {e}", path.display())),
    }
}

/// The model of `--model`, its parameter file and overrides, validated; options of the other
/// model are errors naming the option.
pub fn model(args: &ModelArgs) -> Result<Model, CliError> {
    if let Some(path) = &args.model_file {
        return model_file(args, path);
    }
    if !args.set.is_empty() {
        return Err(CliError::arg(
            "--set",
            "only with --model-file (the built-in models have their own options)",
        ));
    }
    let only_strut = [
        ("--k1", args.k1),
        ("--k3", args.k3),
        ("--force", args.force),
    ];
    match args.kind {
        ModelKind::Hexapod => {
            if let Some((arg, _)) = only_strut.iter().find(|(_, v)| v.is_some()) {
                return Err(CliError::arg(arg, "only with --model strut"));
            }
            let (params, source) = parameters(args)?;
            Ok(Model::Hexapod { params, source })
        }
        ModelKind::Strut => strut_model(args),
    }
}

/// `--model-file`: the file read and validated; the options of the built-in models are errors
/// naming the option.
fn model_file(args: &ModelArgs, path: &Path) -> Result<Model, CliError> {
    let given = [
        ("--model", args.kind != ModelKind::Hexapod),
        ("--params", args.params.is_some()),
        ("--zeta", args.zeta.is_some()),
        ("--eta", args.eta.is_some()),
        ("--linear", args.linear),
        ("--k1", args.k1.is_some()),
        ("--k3", args.k3.is_some()),
        ("--force", args.force.is_some()),
    ];
    if let Some((arg, _)) = given.iter().find(|(_, given)| *given) {
        return Err(CliError::arg(
            arg,
            "not with --model-file; the model file gives the whole system (its damping and forcing too)",
        ));
    }
    let source = path.display().to_string();
    // Errors about the whole file (unreadable, a syntax error) already name it.
    // A setting the file cannot take is `--set KEY`'s error.
    let model = ModelFile::from_path_with(path, &args.set).map_err(|e| match e.key.as_str() {
        key if key == source => CliError::arg("--model-file", e),
        key if key.starts_with("--set ") => CliError::arg(key, e.message),
        _ => CliError::arg("--model-file", format!("{source}: {e}")),
    })?;
    Ok(Model::File { model, source })
}

/// `--model strut`: data/strut.json's format (or the defaults), then --zeta, --k1, --k3, --force.
fn strut_model(args: &ModelArgs) -> Result<Model, CliError> {
    if args.eta.is_some() {
        return Err(CliError::arg(
            "--eta",
            "not for --model strut; set the forcing amplitude with --force",
        ));
    }
    if args.linear {
        return Err(CliError::arg(
            "--linear",
            "not for --model strut; set --k3 0 (and --k1 > 0) for the linear oscillator",
        ));
    }
    let (mut model, source) = match &args.params {
        Some(path) => (
            StrutModel::from_file(path).map_err(|e| params_error(path, e, "strut"))?,
            path.display().to_string(),
        ),
        None => (StrutModel::default(), "default".to_string()),
    };
    let overrides = [
        (args.zeta, &mut model.zeta),
        (args.k1, &mut model.k1),
        (args.k3, &mut model.k3),
        (args.force, &mut model.force),
    ];
    for (value, field) in overrides {
        if let Some(v) = value {
            *field = v;
        }
    }
    model.validate().map_err(|e: ParamError| {
        let arg = match e.field.as_str() {
            "zeta" => "--zeta",
            "k1" => "--k1",
            "k3" => "--k3",
            "force" => "--force",
            "k1, k3" => "--k1/--k3",
            _ => "--model strut",
        };
        let given = if args.params.is_some() {
            " (after --params)"
        } else {
            ""
        };
        CliError::arg(arg, format!("{}{given}", e.message))
    })?;
    Ok(Model::Strut { model, source })
}

/// Checks `--from` and `--to`: finite, > 0 and different ([`check_range`]).
pub fn frequency_range(from: f64, to: f64) -> Result<(), CliError> {
    check_range(from, to).map_err(|e| response_error(e, (from, to)))
}

/// The overrides of `args` as the document records them.
pub fn overrides(args: &ModelArgs) -> Overrides {
    Overrides {
        zeta: args.zeta,
        eta: args.eta,
        linear: args.linear,
        k1: args.k1,
        k3: args.k3,
        force: args.force,
        set: args.set.iter().map(ToString::to_string).collect(),
    }
}

/// A library error as the CLI reports it: naming the option behind the request field, or the
/// stage that failed; `(from, to)` are `--from` and `--to` as given.
pub fn response_error(e: ResponseError, (from, to): (f64, f64)) -> CliError {
    match e {
        ResponseError::Frequency { end, value } => CliError::arg(
            if end == "from" { "--from" } else { "--to" },
            format!("{} is not allowed; Ω must be finite and > 0", number(value)),
        ),
        ResponseError::EmptyRange(at) => CliError::arg(
            "--from/--to",
            format!(
                "empty range: --from equals --to ({}); give two different frequencies",
                number(at)
            ),
        ),
        ResponseError::VaryOmega(value) => CliError::arg(
            "--omega",
            format!("{} is not allowed; Ω must be finite and > 0", number(value)),
        ),
        ResponseError::VaryRange {
            end,
            key,
            value,
            domain,
        } => CliError::arg(
            if end == "from" { "--from" } else { "--to" },
            format!(
                "{key} = {} is not allowed; with --vary {key} it must be {domain}",
                number(value)
            ),
        ),
        ResponseError::NoGamma => CliError::arg(
            "--vary",
            "gamma only for a law with a γ: --model hexapod with --law cubic",
        ),
        ResponseError::OmegaOnly { field, reason } => CliError::arg(
            match field {
                "harmonics" => "--harmonics auto",
                "landings" => "--landings integrate",
                "linear_counterpart" => "--compare-linear",
                _ => "--validate",
            },
            format!("only for a trace in Ω ({reason}); drop it or --vary"),
        ),
        ResponseError::ExactKinematicsOdd => CliError::arg(
            "--kinematics",
            "exact kinematics are not odd: they excite the mean and the even harmonics; add --even",
        ),
        ResponseError::HexapodOnly { field } => CliError::arg(
            if field == "kinematics" {
                "--kinematics"
            } else {
                "--compare-linear"
            },
            "only for --model hexapod (the strut model's law is k₁x + k₃x³; set --k1, --k3)",
        ),
        ResponseError::DirectionAgainstRange { asked, start, end } => {
            let needed = if asked == "up" { "below" } else { "above" };
            CliError::arg(
                "--direction",
                format!(
                    "{asked} contradicts --from {} --to {}, which sweeps the other way; give --from {needed} --to, or leave --direction out (default both: --from to --to, then back)",
                    number(start),
                    number(end)
                ),
            )
        }
        ResponseError::Amplitude { end, value } => CliError::arg(
            if end == "from" { "--from" } else { "--to" },
            format!(
                "{} is not allowed; the modal amplitude must be finite and > 0",
                number(value)
            ),
        ),
        ResponseError::EmptyAmplitudeRange(at) => CliError::arg(
            "--from/--to",
            format!(
                "empty range: --from equals --to ({}); give two different modal amplitudes",
                number(at)
            ),
        ),
        ResponseError::Mode(e) => nma::mode_error(e),
        ResponseError::HomotopyFrom(v) => CliError::arg(
            "--homotopy-from",
            format!("must be finite and > 0, got {}", number(v)),
        ),
        ResponseError::NonUniformZeta => CliError::arg(
            "--homotopy-from",
            "the homotopy in ζ needs the same ζ in every DOF; set --zeta or add --no-homotopy",
        ),
        ResponseError::Hysteretic { field } => CliError::arg(
            match field {
                "landings" => "--landings",
                "time_domain_points" => "--validate",
                "shoot_points" => "--shoot",
                _ => "sweep",
            },
            "not available for a model with elastic dry friction: the time integration holds no slider state (for --shoot: give 0)",
        ),
        ResponseError::Unforced { stage } => CliError::arg(
            "--model-file",
            format!("the model file has no [forcing] and no [base]; `{stage}` computes a forced response and needs one (its nonlinear modes: `qzs-cont nma`)"),
        ),
        ResponseError::NotOdd => CliError::arg(
            "--even",
            "the model file's elements are not all odd (a table, a gap, a unilateral spring or even powers): its orbits hold the mean and the even harmonics; add --even",
        ),
        ResponseError::ForcingHarmonics(e) => CliError::arg("--model-file", e),
        ResponseError::Balance(e) => CliError::arg("--harmonics", e),
        // The balance names its key `samples`: the option is `--samples`.
        ResponseError::Samples(e) => CliError {
            message: crate::error::one_line(&format!("--{e}")),
            code: crate::error::USAGE,
        },
        ResponseError::HarmonicSelection(e) => CliError::failure(format!("--harmonics auto: {e}")),
        ResponseError::Trace(e) => trace::engine_error(e, (from, to)),
        ResponseError::Sweep(e @ SweepError::Invalid { .. }) => CliError::arg("sweep", e),
        ResponseError::Sweep(e) => CliError::failure(e),
        ResponseError::Search(e) => CliError::failure(e),
        ResponseError::MapRange { field, lo, hi } => map::range_error(field, lo, hi),
        ResponseError::Merge(e) => CliError::arg("merge", e),
    }
}

/// A document file of either family: a trace, sweep or isola document, or a backbone.
pub enum AnyDocument {
    /// Written by `trace`, `sweep` or `isolas`.
    Response(Box<Document>),
    /// Written by `nma`.
    Modes(Box<ModesDocument>),
}

/// Reads and parses the document file `path` of either family (by its schema); errors name the
/// argument `arg`.
pub fn read_any_document(arg: &str, path: &Path) -> Result<AnyDocument, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::arg(arg, format!("cannot read: {e}")))?;
    match file_kind(&text) {
        Some("nonlinear-modes file") => ModesDocument::from_json(&text)
            .map(|doc| AnyDocument::Modes(Box::new(doc)))
            .map_err(|e| CliError::arg(arg, e)),
        _ => parse_document(arg, &text).map(|doc| AnyDocument::Response(Box::new(doc))),
    }
}

/// Parses a document text; errors name the argument `arg` and the JSON field.
pub fn parse_document(arg: &str, text: &str) -> Result<Document, CliError> {
    Document::from_json(text).map_err(|e| CliError::arg(arg, e))
}

/// The figure format of an optional `--plot` path (by its extension), checked writable.
pub fn plot_output(path: Option<&Path>) -> Result<Option<crate::figures::Format>, CliError> {
    path.map(|p| {
        let format = crate::figures::format_of("--plot", p)?;
        crate::atomic::check_writable("--plot", p)?;
        Ok(format)
    })
    .transpose()
}

/// Resolves `--dof` names against `names` (case-insensitive, comma-separated or repeated, duplicates
/// dropped); empty means all.
pub fn parse_dofs(list: &[String], names: &[String]) -> Result<Vec<usize>, CliError> {
    parse_dofs_of("--dof", list, names)
}

/// [`parse_dofs`] for the option `option`, which its errors name.
pub fn parse_dofs_of(
    option: &str,
    list: &[String],
    names: &[String],
) -> Result<Vec<usize>, CliError> {
    if list.is_empty() {
        return Ok((0..names.len()).collect());
    }
    let mut out = Vec::new();
    for raw in list {
        let name = raw.trim();
        let Some(d) = names.iter().position(|n| n.eq_ignore_ascii_case(name)) else {
            return Err(CliError::arg(
                option,
                format!("unknown DOF '{name}'; allowed: {}", names.join(", ")),
            ));
        };
        if !out.contains(&d) {
            out.push(d);
        }
    }
    Ok(out)
}

/// Refuses outputs of a command (`(option, path)`, absent ones skipped) that name its
/// `--params` file or each other ([`crate::atomic::refuse_overlaps`]).
pub fn refuse_overlaps(
    outputs: &[(&str, Option<&Path>)],
    params: Option<&Path>,
) -> Result<(), CliError> {
    let outputs: Vec<(&str, &Path)> = outputs
        .iter()
        .filter_map(|(arg, p)| p.map(|p| (*arg, p)))
        .collect();
    let inputs: Vec<(&str, &Path)> = params.map(|p| ("--params", p)).into_iter().collect();
    crate::atomic::refuse_overlaps(&outputs, &inputs)
}

/// Checks that `path` ends in one of `allowed` (lower-case, no dot) and can be written.
pub fn check_output(arg: &str, path: &Path, allowed: &[&str]) -> Result<(), CliError> {
    crate::atomic::output_extension(arg, path, allowed)?;
    crate::atomic::check_writable(arg, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dofs_parse() {
        let names: Vec<String> = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(parse_dofs(&[], &names).unwrap(), vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(
            parse_dofs(&["fz".into(), "Mx".into(), "Fz".into()], &names).unwrap(),
            vec![2, 3]
        );
        let e = parse_dofs(&["Fq".into()], &names).unwrap_err();
        assert_eq!(
            e.message,
            "--dof: unknown DOF 'Fq'; allowed: Fx, Fy, Fz, Mx, My, Mz"
        );
    }

    #[test]
    fn document_errors_name_the_argument_and_the_field() {
        let e = parse_document("FILE", "{\"bogus\": 1}").unwrap_err();
        assert!(
            e.message.contains("FILE") && e.message.contains("bogus"),
            "{}",
            e.message
        );
    }

    #[test]
    fn clap_errors_become_one_line() {
        let text = "error: the following required arguments were not provided:\n  --from <OMEGA>\n\nUsage: x\n";
        assert_eq!(
            first_paragraph(text),
            "error: the following required arguments were not provided: --from <OMEGA>"
        );
    }
}
