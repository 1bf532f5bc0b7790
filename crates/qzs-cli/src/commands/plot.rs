//! `qzs-cont plot FILE.json [MORE.json …] --out FIG.svg|FIG.png`: redraw from JSON without
//! recomputing; branches and time-domain sweeps of all files together.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::json::Document;
use crate::PlotArgs;

/// Runs the command.
pub fn run(args: PlotArgs) -> Result<(), CliError> {
    let format = crate::plot::format_of("--out", &args.out)?;
    crate::atomic::check_writable("--out", &args.out)?;
    let inputs: Vec<(&str, &std::path::Path)> =
        args.inputs.iter().map(|p| ("FILE", p.as_path())).collect();
    crate::atomic::refuse_overlaps(&[("--out", &args.out)], &inputs)?;
    let docs = args
        .inputs
        .iter()
        .map(|path| {
            let doc = Document::from_file(&format!("FILE {}", path.display()), path)?;
            Ok((path.display().to_string(), doc))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let doc = Document::merge("FILE", docs)?;
    let dofs = super::parse_dofs(&args.dof, &doc.dofs)?;
    let bytes = crate::plot::Figure::of_document(&doc, &dofs, !args.no_linear).render(format)?;
    let mut staged = Staged::default();
    staged.stage("--out", &args.out, &bytes)?;
    staged.commit()
}
