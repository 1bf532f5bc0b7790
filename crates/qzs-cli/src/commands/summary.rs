//! `qzs-cont summary FILE.json`: print the summary of a trace (or backbone) file without
//! recomputing.

use super::AnyDocument;
use crate::error::CliError;
use crate::SummaryArgs;

/// Runs the command.
pub fn run(args: SummaryArgs) -> Result<(), CliError> {
    let arg = format!("FILE {}", args.input.display());
    match super::read_any_document(&arg, &args.input)? {
        AnyDocument::Response(doc) => {
            let dofs = super::parse_dofs(&args.dof, &doc.dofs)?;
            print!("{}", crate::output::summary::render(&doc, &dofs));
        }
        AnyDocument::Modes(doc) => {
            let channels: Vec<String> = doc.dofs.iter().chain(&doc.outputs).cloned().collect();
            let dofs = super::parse_dofs(&args.dof, &channels)?;
            print!("{}", crate::output::modes::render(&doc, &dofs));
        }
    }
    Ok(())
}
