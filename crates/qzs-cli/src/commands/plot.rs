//! `qzs-cont plot FILE.json [MORE.json …] --out FIG.svg|FIG.png|FIG.html`: redraw from JSON without
//! recomputing; branches and time-domain sweeps of all files together, with the backbone of one
//! `nma --out` file over a model file's amplitudes (or that backbone alone).

use super::AnyDocument;
use crate::atomic::Staged;
use crate::error::CliError;
use crate::plot::Figure;
use crate::PlotArgs;
use qzs_model::response::document::{Document, TimeDomain};

/// Runs the command.
pub fn run(args: PlotArgs) -> Result<(), CliError> {
    let format = crate::figures::format_of("--out", &args.out)?;
    crate::atomic::check_writable("--out", &args.out)?;
    let inputs: Vec<(&str, &std::path::Path)> =
        args.inputs.iter().map(|p| ("FILE", p.as_path())).collect();
    crate::atomic::refuse_overlaps(&[("--out", &args.out)], &inputs)?;
    let (mut docs, mut backbones) = (Vec::new(), Vec::new());
    for path in &args.inputs {
        let arg = format!("FILE {}", path.display());
        match super::read_any_document(&arg, path)? {
            AnyDocument::Response(doc) => docs.push((path.display().to_string(), *doc)),
            AnyDocument::Modes(doc) => backbones.push((arg, *doc)),
        }
    }
    if backbones.len() > 1 {
        return Err(CliError::arg(
            &backbones[1].0,
            "one backbone (`nma --out`) per plot; give the others in plots of their own",
        ));
    }
    let backbone = backbones.pop();
    if docs.is_empty() {
        let (_, backbone) = backbone.expect("FILE is required");
        let bytes = Figure::of_modes(&backbone).render(format)?;
        let mut staged = Staged::default();
        staged.stage("--out", &args.out, &bytes)?;
        return staged.commit();
    }
    let doc = merge("FILE", docs)?;
    if let Some((arg, backbone)) = &backbone {
        if backbone.dofs != doc.dofs || backbone.outputs != doc.outputs {
            return Err(CliError::arg(
                arg,
                format!(
                    "the backbone's DOFs ({}) are not the branches' ({}); draw a backbone over the responses of its own model",
                    backbone.dofs.join(", "),
                    doc.dofs.join(", ")
                ),
            ));
        }
    }
    let dofs = super::parse_dofs(&args.dof, &doc.dofs)?;
    let backbone = backbone.as_ref().map(|(_, b)| b);
    let bytes = crate::figures::render_document(&doc, &dofs, !args.no_linear, backbone, format)?;
    let mut staged = Staged::default();
    staged.stage("--out", &args.out, &bytes)?;
    staged.commit()
}

/// Draws several documents as one: the provenance of the first that holds branches, every
/// branch (renumbered) and every sweep. The documents must have the same DOFs, and those with
/// branches the same coefficients. Each document comes with the name of its file, for errors.
fn merge(arg: &str, mut docs: Vec<(String, Document)>) -> Result<Document, CliError> {
    docs.sort_by_key(|(_, d)| d.branches.is_empty());
    let (first, mut merged) = docs.remove(0);
    for (name, doc) in docs {
        if doc.dofs != merged.dofs {
            return Err(CliError::arg(
                arg,
                format!(
                    "{first} and {name} have different DOFs ({} against {})",
                    merged.dofs.join(", "),
                    doc.dofs.join(", ")
                ),
            ));
        }
        if !doc.branches.is_empty() && doc.coefficients != merged.coefficients {
            return Err(CliError::arg(
                arg,
                format!("the branches of {first} and {name} have different harmonics"),
            ));
        }
        let first_id = merged.branches.len();
        merged
            .branches
            .extend(doc.branches.into_iter().enumerate().map(|(k, mut b)| {
                b.id = first_id + k;
                b
            }));
        if let Some(t) = doc.time_domain {
            merged
                .time_domain
                .get_or_insert(TimeDomain { sweeps: Vec::new() })
                .sweeps
                .extend(t.sweeps);
        }
        merged.linear_counterpart = merged.linear_counterpart.or(doc.linear_counterpart);
    }
    Ok(merged)
}
