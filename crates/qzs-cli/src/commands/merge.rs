//! `qzs-cont merge A.json B.json … --out M.json`: the shard documents of `map --shard K/N` joined
//! into the document the unsplit map gives (qzs_model::response::map::merge).

use crate::error::CliError;
use crate::MergeArgs;
use qzs_model::response::map::{merge, MapDocument};

/// Runs the command.
pub fn run(args: MergeArgs) -> Result<(), CliError> {
    super::check_output("--out", &args.out, &["json"])?;
    let plot = args
        .plot
        .as_deref()
        .map(super::map::plot_format)
        .transpose()?;
    let outputs = [
        ("--out", Some(args.out.as_path())),
        ("--plot", args.plot.as_deref()),
    ];
    let inputs: Vec<(&str, &std::path::Path)> =
        args.inputs.iter().map(|p| ("input", p.as_path())).collect();
    let outputs: Vec<(&str, &std::path::Path)> = outputs
        .iter()
        .filter_map(|(a, p)| p.map(|p| (*a, p)))
        .collect();
    crate::atomic::refuse_overlaps(&outputs, &inputs)?;
    let shards = args
        .inputs
        .iter()
        .map(|p| {
            let arg = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| CliError::arg(&arg, format!("cannot read: {e}")))?;
            serde_json::from_str::<MapDocument>(&text)
                .map_err(|e| CliError::arg(&arg, format!("not a map document: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let doc = merge(shards).map_err(|e| super::response_error(e, (0.0, 0.0)))?;
    let plot = args.plot.as_deref().zip(plot);
    super::map::write(&doc, Some(&args.out), plot)?;
    print!("{}", super::map::render(&doc));
    Ok(())
}
