//! `qzs-cont summary FILE.json`: print the summary of a trace file without recomputing.

use crate::error::CliError;
use crate::SummaryArgs;

/// Runs the command.
pub fn run(args: SummaryArgs) -> Result<(), CliError> {
    let doc = super::read_document(&format!("FILE {}", args.input.display()), &args.input)?;
    let dofs = super::parse_dofs(&args.dof, &doc.dofs)?;
    print!("{}", crate::output::summary::render(&doc, &dofs));
    Ok(())
}
