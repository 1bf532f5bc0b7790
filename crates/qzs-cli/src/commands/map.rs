//! `qzs-cont map --zeta Z0:Z1 --eta E0:E1`: the design map over (ζ, η)
//! (qzs_model::response::map): its curves, codimension-2 brackets and the designer's summary,
//! printed, as JSON and as a log–log plot; `--shard K/N` computes a share of the η samples.

use crate::atomic::Staged;
use crate::error::CliError;
use crate::output::format::number;
use crate::output::format::short4;
use crate::progress::Progress;
use crate::{MapArgs, ModelArgs};
use continuation::Settings;
use qzs_model::response::map::{map, MapDocument, MapPointKind, MapRequest, SummaryRow};
use std::fmt::Write;
use std::path::Path;

/// Runs the command.
pub fn run(args: MapArgs) -> Result<(), CliError> {
    let (request, plot) = request(&args)?;
    let progress = Progress::new("map", "η samples")?;
    let show = |done: usize, total: usize| {
        progress.update(done, Some(total), || "fold curves in (Ω, ζ)".into());
    };
    let doc = map(&request, Some(&show));
    progress.finish();
    let doc = doc.map_err(|e| super::response_error(e, request.omega))?;
    write(&doc, args.out.as_deref(), args.plot.as_deref().zip(plot))?;
    print!("{}", render(&doc));
    Ok(())
}

/// A map range or count outside its domain, naming the option.
pub fn range_error(field: &str, lo: f64, hi: f64) -> CliError {
    match field {
        "eta_points" => CliError::arg("--eta-points", "must be 2 to 10000"),
        "shard" => CliError::arg(
            "--shard",
            format!("K/N needs 1 ≤ K ≤ N, got {}/{}", number(lo), number(hi)),
        ),
        "at_eta" => CliError::arg(
            "--at-eta",
            format!("{} is not allowed; must be finite and > 0", number(lo)),
        ),
        "omega" => CliError::arg(
            "--from/--to",
            format!(
                "{} to {} is not allowed; need 0 < --from < --to, finite",
                number(lo),
                number(hi)
            ),
        ),
        other => CliError::arg(
            &format!("--{other}"),
            format!(
                "{}:{} is not allowed; need 0 < lower < upper, finite",
                number(lo),
                number(hi)
            ),
        ),
    }
}

/// `A:B` of option `arg` as two numbers (their order and sign are checked by the request).
fn pair(arg: &str, text: &str) -> Result<(f64, f64), CliError> {
    let parsed = text
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)));
    parsed.ok_or_else(|| CliError::arg(arg, format!("'{text}' is not A:B (two numbers)")))
}

/// `K/N` of `--shard`, 0-based K.
fn shard(text: &str) -> Result<(usize, usize), CliError> {
    let parsed = text
        .split_once('/')
        .and_then(|(k, n)| Some((k.trim().parse::<usize>().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((k, n)) if k >= 1 && k <= n => Ok((k - 1, n)),
        _ => Err(CliError::arg(
            "--shard",
            format!("'{text}' is not K/N with 1 ≤ K ≤ N"),
        )),
    }
}

/// The typed request of `args` and the plot's format, after every option and output is checked.
fn request(args: &MapArgs) -> Result<(MapRequest, Option<crate::figures::Format>), CliError> {
    let harmonics = usize::try_from(args.harmonics)
        .ok()
        .filter(|h| (1..=25).contains(h))
        .ok_or_else(|| CliError::arg("--harmonics", "must be an integer from 1 to 25"))?;
    let eta_points = usize::try_from(args.eta_points)
        .ok()
        .filter(|n| (2..=10_000).contains(n))
        .ok_or_else(|| range_error("eta_points", 0.0, 0.0))?;
    let shard = args.shard.as_deref().map(shard).transpose()?;
    if let Some(p) = &args.out {
        super::check_output("--out", p, &["json"])?;
    }
    let plot =
        match (&args.plot, shard) {
            (Some(_), Some(_)) => return Err(CliError::arg(
                "--plot",
                "a shard holds part of the map; plot the merged map (`qzs-cont merge … --plot`)",
            )),
            (Some(p), None) => Some(plot_format(p)?),
            (None, _) => None,
        };
    super::refuse_overlaps(
        &[
            ("--out", args.out.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        args.params.as_deref(),
    )?;
    let model = super::model(&ModelArgs::hexapod(args.params.clone()))?;
    let request = MapRequest {
        model,
        omega: (args.from, args.to),
        zeta: pair("--zeta", &args.zeta)?,
        eta: pair("--eta", &args.eta)?,
        eta_points,
        at_eta: args.at_eta.clone(),
        harmonics,
        stability: args.stability,
        settings: Settings::default(),
        shard,
    };
    request
        .validate()
        .map_err(|e| super::response_error(e, request.omega))?;
    Ok((request, plot))
}

/// The format of a map plot: SVG or PNG.
pub(crate) fn plot_format(path: &Path) -> Result<crate::figures::Format, CliError> {
    crate::atomic::output_extension("--plot", path, &["svg", "png"])?;
    crate::atomic::check_writable("--plot", path)?;
    crate::figures::format_of("--plot", path)
}

/// Writes `--out` and `--plot` of `doc`: staged, then committed together.
pub(crate) fn write(
    doc: &MapDocument,
    out: Option<&Path>,
    plot: Option<(&Path, crate::figures::Format)>,
) -> Result<(), CliError> {
    let mut staged = Staged::default();
    if let Some(p) = out {
        let json = serde_json::to_string_pretty(doc).map_err(CliError::failure)?;
        staged.stage("--out", p, format!("{json}\n").as_bytes())?;
    }
    if let Some((p, format)) = plot {
        let bytes = crate::plot::Figure::of_map(doc).render(format)?;
        staged.stage("--plot", p, &bytes)?;
    }
    staged.commit()
}

/// A smallest ζ of the summary: `-` when there is nothing to avoid at the window's lower ζ
/// either, `> Z1` when folds remain at its upper ζ.
fn smallest(value: Option<f64>, above: bool, top: f64) -> String {
    match (value, above) {
        (_, true) => format!("> {}", short4(top)),
        (Some(z), false) => short4(z),
        (None, false) => "-".into(),
    }
}

/// The terminal text of a map: what was computed, the codimension-2 brackets, the summary.
pub fn render(doc: &MapDocument) -> String {
    let p = &doc.provenance;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "qzs-cont {} · design map, harmonics H = {}: ζ {} to {}, η {} to {} % ({} log-spaced samples), Ω {} to {}",
        p.tool_version,
        p.harmonics,
        short4(p.zeta[0]),
        short4(p.zeta[1]),
        short4(100.0 * p.eta[0]),
        short4(100.0 * p.eta[1]),
        p.eta_points,
        short4(p.omega[0]),
        short4(p.omega[1])
    );
    if let Some([k, n]) = doc.shard {
        let _ = writeln!(
            s,
            "shard {k} of {n}: {} samples computed; join the shards with `qzs-cont merge`",
            doc.samples.len()
        );
        return s;
    }
    let count = |kind: MapPointKind| {
        doc.samples
            .iter()
            .flat_map(|x| &x.points)
            .filter(|q| q.kind == kind)
            .count()
    };
    let curves: usize = doc.samples.iter().map(|x| x.fold_curves.len()).sum();
    let worst = doc
        .samples
        .iter()
        .flat_map(|x| &x.points)
        .map(|q| q.accuracy)
        .fold(0.0_f64, f64::max);
    let _ = writeln!(
        s,
        "{curves} fold curves in (Ω, ζ) from the main branch's folds at ζ = {}; turns of ζ located: {} cusps, {} isola births, {} mergers (each to ≤ {:.1e} in ζ); {} curves in (ζ, η)",
        short4(p.zeta[0]),
        count(MapPointKind::Cusp),
        count(MapPointKind::IsolaBirth),
        count(MapPointKind::Merger),
        worst,
        doc.curves.len()
    );
    for c in &doc.codim2 {
        let _ = writeln!(
            s,
            "  {} meets {} ({}): between η = {} and {} %, ζ ≈ {}, Ω ≈ {}",
            c.kinds[0].name(),
            c.kinds[1].name(),
            c.dof,
            short4(100.0 * c.eta[0]),
            short4(100.0 * c.eta[1]),
            short4(0.5 * (c.zeta[0] + c.zeta[1])),
            short4(0.5 * (c.omega[0] + c.omega[1]))
        );
    }
    let _ = writeln!(
        s,
        "smallest ζ for no jumps / no isolas{} (the largest ζ of the cusps and mergers / of the isola births and the mergers with their isola below{}; '-': none at ζ = {}):",
        if p.stability { " / stability lost only at folds" } else { "" },
        if p.stability { " / the upper end of the bisected bracket, the change there" } else { "" },
        short4(p.zeta[0])
    );
    let grid = p.eta_points;
    let wanted: Vec<&SummaryRow> = doc
        .summary
        .iter()
        .filter(|r| {
            p.at_eta.is_empty()
                || doc
                    .samples
                    .iter()
                    .any(|x| x.index >= grid && x.eta == r.eta)
        })
        .collect();
    let mut etas: Vec<f64> = wanted.iter().map(|r| r.eta).collect();
    etas.dedup();
    for eta in etas {
        let rows: Vec<&&SummaryRow> = wanted.iter().filter(|r| r.eta == eta).collect();
        let above = rows.iter().any(|r| r.above_window);
        let max =
            |f: fn(&SummaryRow) -> Option<f64>| rows.iter().filter_map(|r| f(r)).reduce(f64::max);
        let _ = write!(
            s,
            "  η = {} %: all DOFs {} / {}",
            short4(100.0 * eta),
            smallest(max(|r| r.zeta_no_jumps), above, p.zeta[1]),
            smallest(max(|r| r.zeta_no_isolas), above, p.zeta[1])
        );
        if p.stability {
            let bound = doc
                .samples
                .iter()
                .find(|x| x.eta == eta)
                .and_then(|x| x.stability.as_ref());
            let _ = write!(
                s,
                " / {}",
                match bound {
                    Some(b) if b.above_window => format!("> {}", short4(p.zeta[1])),
                    Some(b) => format!(
                        "{} ({} at Ω = {})",
                        short4(b.zeta[1]),
                        b.kind,
                        short4(b.omega)
                    ),
                    None => "-".into(),
                }
            );
        }
        s.push(';');
        for r in rows {
            let _ = write!(
                s,
                "  {} {} / {}",
                r.dof,
                smallest(r.zeta_no_jumps, r.above_window, p.zeta[1]),
                smallest(r.zeta_no_isolas, r.above_window, p.zeta[1])
            );
        }
        s.push('\n');
    }
    s
}
