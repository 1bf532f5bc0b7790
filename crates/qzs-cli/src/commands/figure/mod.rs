//! `qzs-cont figure N --out DIR`: the paper's Figs. 2-5, each as DIR/figN.svg, DIR/figN.png and
//! DIR/figN.json (schema `qzs-cont/figure`, docs/schema.md).
//!
//! Each figure is built in its own module from *runs*: typed options ([`RunOptions`]) that become
//! the library's requests, as `trace` and `isolas` build them, and the `qzs-cont` command line
//! recorded in the JSON, which reproduces a run's full document exactly (a test parses it back into
//! the same requests). Panels are lists of labelled curves; every
//! branch of a run's document becomes a curve ([`branch_curves`]), drawn solid where stable and
//! dashed where unstable, so detached branches appended to a run show up with no other change.
//! The three files are rendered in memory and written atomically together.

mod fig2;
mod fig3;
mod fig4;
mod fig5;

use crate::atomic::Staged;
use crate::error::CliError;
use crate::figures::schema::{
    round, CurveDoc, CurveKind, CurveStyle, FigureDoc, JumpKey, KeyNumbers, LegendPosition,
    PanelDoc, RunDoc, Scale, Xy,
};
use crate::progress::Progress;
use crate::{FigureArgs, ModelArgs};
use continuation::Settings;
use qzs_model::params::Params;
use qzs_model::response::document::{
    BranchDoc, BranchKind, Document, SpecialType, FIGURE_SCHEMA, FIGURE_SCHEMA_VERSION,
};
use qzs_model::response::isolas::{IsolaRequest, HOMOTOPY_FROM, SHOOT_POINTS};
use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use qzs_model::response::summary;
use qzs_model::stability::Landings;
use qzs_model::time_domain::{Direction, Status};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Frequency range of the transmissibility figures (as the paper's Figs. 3-5).
pub const FROM: f64 = 0.01;
/// Upper end of the range: the high-frequency asymptote is read here.
pub const TO: f64 = 10.0;

/// Colours: first and second run of a panel, linear counterpart, time-domain sweeps.
pub const BLUE: &str = "#1F77B4";
/// Second run.
pub const RED: &str = "#D62728";
/// Linear counterpart and cubic fit.
pub const ORANGE: &str = "#FF7F0E";
/// Up sweep.
pub const BLACK: &str = "#000000";
/// Down sweep (the plots' down-sweep colour, drawn as dots).
pub const MAGENTA: &str = "#C2185B";

/// What every figure needs: the parameter set and where it came from.
#[derive(Clone)]
pub struct Context {
    /// `--params`, passed on to every run.
    pub params_path: Option<PathBuf>,
    /// The parameter set (validated).
    pub params: Params,
    /// `paper` or the path.
    pub params_source: String,
}

/// One traced run behind a figure.
pub struct Run {
    /// Identifier curves refer to.
    pub id: String,
    /// Legend label of its curves.
    pub label: String,
    /// The `qzs-cont trace …` command line.
    pub command: String,
    /// Its document (branches; linear counterpart and sweeps when asked for).
    pub doc: Document,
}

/// A shell word: as is when safe, else single-quoted.
fn shell_word(w: &str) -> String {
    let safe = !w.is_empty()
        && w.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./,:=+".contains(c));
    if safe {
        w.to_string()
    } else {
        format!("'{}'", w.replace('\'', r"'\''"))
    }
}

/// The options of one run: `qzs-cont trace --from 0.01 --to 10 --zeta Z --eta E --landings
/// integrate` (the figures draw where the jumps land) with the defaults of every other option
/// (H = 1, Floquet stability, the engine's default settings), or
/// `isolas` with `--grid` when `isolas_grid` is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// `--zeta`.
    pub zeta: f64,
    /// `--eta`.
    pub eta: f64,
    /// `--compare-linear`.
    pub compare_linear: bool,
    /// `--validate N`.
    pub validate: Option<usize>,
    /// `isolas --grid N` instead of `trace`.
    pub isolas_grid: Option<usize>,
}

impl RunOptions {
    /// `--zeta Z --eta E`, nothing else.
    pub fn new(zeta: f64, eta: f64) -> Self {
        RunOptions {
            zeta,
            eta,
            compare_linear: false,
            validate: None,
            isolas_grid: None,
        }
    }

    /// The command line, word by word: `qzs-cont trace|isolas --from … --to … OPTIONS`, then
    /// `--params FILE` of the figure.
    fn argv(&self, ctx: &Context) -> Vec<String> {
        let subcommand = match self.isolas_grid {
            Some(_) => "isolas",
            None => "trace",
        };
        let mut argv: Vec<String> = vec![
            "qzs-cont".into(),
            subcommand.into(),
            "--from".into(),
            FROM.to_string(),
            "--to".into(),
            TO.to_string(),
            "--zeta".into(),
            self.zeta.to_string(),
            "--eta".into(),
            self.eta.to_string(),
            "--landings".into(),
            "integrate".into(),
        ];
        if self.compare_linear {
            argv.push("--compare-linear".into());
        }
        if let Some(n) = self.validate {
            argv.extend(["--validate".into(), n.to_string()]);
        }
        if let Some(n) = self.isolas_grid {
            argv.extend(["--grid".into(), n.to_string()]);
        }
        if let Some(p) = &ctx.params_path {
            argv.push("--params".into());
            argv.push(p.display().to_string());
        }
        argv
    }

    /// The model options of the command line.
    fn model_args(&self, ctx: &Context) -> ModelArgs {
        ModelArgs {
            zeta: Some(self.zeta),
            eta: Some(self.eta),
            ..ModelArgs::hexapod(ctx.params_path.clone())
        }
    }

    /// The trace request of the command line, as `trace` builds it from these options.
    fn request(&self, ctx: &Context) -> Result<TraceRequest, CliError> {
        let model_args = self.model_args(ctx);
        let (params, source) = super::parameters(&model_args)?;
        Ok(TraceRequest {
            model: Model::Hexapod { params, source },
            overrides: super::overrides(&model_args),
            from: FROM,
            to: TO,
            harmonics: Harmonics::Fixed(1),
            even: false,
            kinematics: StrutKinematics::Small,
            stability: true,
            floquet: None,
            landings: Landings::Integrate,
            linear_counterpart: self.compare_linear,
            time_domain_points: self.validate,
            samples: None,
            settings: Settings::default(),
            vary: None,
        })
    }

    /// The search request of `isolas --grid N` with the defaults of its other options.
    fn isola_request(&self) -> Option<IsolaRequest> {
        self.isolas_grid.map(|grid| IsolaRequest {
            grid,
            random_seeds: 64,
            seed: 1,
            homotopy_from: Some(HOMOTOPY_FROM),
            low_harmonics: Some(1),
            shoot_points: SHOOT_POINTS,
            higher_check: None,
        })
    }
}

impl Run {
    /// Runs `options` (a trace, or the main branch and the detached branches found).
    pub fn new(ctx: &Context, id: &str, label: &str, options: RunOptions) -> Result<Run, CliError> {
        let command = options
            .argv(ctx)
            .iter()
            .map(|w| shell_word(w))
            .collect::<Vec<_>>()
            .join(" ");
        let request = options.request(ctx)?;
        let doc = match options.isola_request() {
            Some(search) => {
                let progress = Progress::new("isolas", "probes")?;
                let mut traced = super::trace::traced(&request)?;
                super::isolas::searched(&mut traced, &search, &progress)?;
                traced.document
            }
            None => super::trace::traced(&request)?.document,
        };
        Ok(Run {
            id: id.into(),
            label: label.into(),
            command,
            doc,
        })
    }

    /// The run's record in the figure document.
    pub fn record(&self) -> RunDoc {
        let p = &self.doc.provenance;
        let params = p.parameters.as_ref().expect("figures trace the hexapod");
        let derived = p.derived.as_ref().expect("figures trace the hexapod");
        RunDoc {
            id: self.id.clone(),
            label: self.label.clone(),
            command: self.command.clone(),
            law: derived.law.clone(),
            zeta: params.zeta[0],
            eta: params.excitation.eta,
            harmonics: p.harmonics.max_harmonic,
            branches: self.doc.branches.len(),
            points: self.doc.branches.iter().map(|b| b.points.len()).sum(),
        }
    }

    /// Index of DOF `name` in the document.
    pub fn dof(&self, name: &str) -> usize {
        self.doc
            .dofs
            .iter()
            .position(|d| d == name)
            .expect("the platform's DOF names")
    }
}

/// The vertex with the largest x.
fn last(x: &[f64], y: &[f64]) -> Xy {
    x.iter()
        .zip(y)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .max_by(|a, b| a.0.total_cmp(b.0))
        .map(|(&x, &y)| Xy { x, y })
        .unwrap_or(Xy { x: 0.0, y: 0.0 })
}

/// The vertex with the largest y.
fn highest(x: &[f64], y: &[f64]) -> Xy {
    x.iter()
        .zip(y)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(&x, &y)| Xy { x, y })
        .unwrap_or(Xy { x: 0.0, y: 0.0 })
}

/// An empty curve of the given kind and style; [`with_points`] fills it in.
pub fn curve(label: String, kind: CurveKind, style: CurveStyle, colour: &str) -> CurveDoc {
    CurveDoc {
        label,
        kind,
        run: None,
        branch: None,
        branch_kind: None,
        direction: None,
        style,
        colour: colour.into(),
        x: Vec::new(),
        y: Vec::new(),
        stability: Vec::new(),
        key: KeyNumbers {
            peak: Xy { x: 0.0, y: 0.0 },
            last: Xy { x: 0.0, y: 0.0 },
            folds: None,
            jumps: None,
        },
    }
}

/// Sets the coordinates of `c` (rounded) and its peak and last vertex (unrounded).
pub fn with_points(mut c: CurveDoc, x: Vec<f64>, y: Vec<f64>) -> CurveDoc {
    c.key.peak = highest(&x, &y);
    c.key.last = last(&x, &y);
    c.x = x.into_iter().map(round).collect();
    c.y = y.into_iter().map(round).collect();
    c
}

/// Legend label of branch `b` of a run, the `k`-th (from 1) of its kind: the run's label for
/// the main branch, `…, isola k` for a detached one, `…, connected branch k` for one found by the
/// search but connected to the main branch.
fn branch_label(run: &Run, b: &BranchDoc, k: usize) -> String {
    match b.kind {
        BranchKind::Main => run.label.clone(),
        BranchKind::Isola => format!("{}, isola {k}", run.label),
        BranchKind::Connected => format!("{}, connected branch {k}", run.label),
    }
}

/// The curve of DOF `d` on one branch: points with located bifurcations between them.
fn branch_curve(run: &Run, b: &BranchDoc, k: usize, d: usize, colour: &str) -> CurveDoc {
    let (mut x, mut y, mut stability) = (Vec::new(), Vec::new(), Vec::new());
    for (i, p) in b.points.iter().enumerate() {
        x.push(p.omega);
        y.push(p.t_db[d]);
        stability.push(Some(p.stability));
        for s in b.special_points.iter().filter(|s| s.after_point == i) {
            if s.kind.is_bifurcation() {
                x.push(s.omega);
                y.push(s.t_db[d]);
                stability.push(None);
            }
        }
    }
    let mut c = with_points(
        curve(
            branch_label(run, b, k),
            CurveKind::HarmonicBalance,
            CurveStyle::ByStability,
            colour,
        ),
        x,
        y,
    );
    c.run = Some(run.id.clone());
    c.branch = Some(b.id);
    c.branch_kind = Some(b.kind);
    c.stability = stability;
    if let Some(peak) = summary::branch_peak(b, d, summary::Quantity::Transmissibility) {
        c.key.peak = Xy {
            x: peak.omega,
            y: peak.value,
        };
    }
    c.key.folds = Some(
        b.special_points
            .iter()
            .filter(|s| s.kind == SpecialType::Fold)
            .map(|s| Xy {
                x: s.omega,
                y: s.t_db[d],
            })
            .collect(),
    );
    let is_first_main = run
        .doc
        .branches
        .iter()
        .find(|m| m.kind == BranchKind::Main)
        .is_some_and(|m| m.id == b.id);
    if is_first_main {
        c.key.jumps = run.doc.predicted_jumps.as_ref().map(|jumps| {
            jumps
                .iter()
                .map(|j| JumpKey {
                    direction: j.direction.clone(),
                    from: j.omega,
                    to: j.lands_at,
                    cause: j.cause.clone(),
                })
                .collect()
        });
    }
    c
}

/// One curve per branch of the run (main first, then detached branches): the main branch in
/// `colour`, each other branch in a colour of its own (the plots' colour per isola and per
/// connected branch), so detached branches are told apart from the main one and each other.
pub fn branch_curves(run: &Run, d: usize, colour: &str) -> Vec<CurveDoc> {
    let mut seen = [0usize; 3];
    run.doc
        .branches
        .iter()
        .map(|b| {
            let k = &mut seen[b.kind as usize];
            *k += 1;
            let own = match b.kind {
                BranchKind::Main => colour.to_string(),
                kind => crate::figures::styles::branch_colour(kind, *k - 1).hex(),
            };
            branch_curve(run, b, *k, d, &own)
        })
        .collect()
}

/// The linear counterpart of DOF `d` (dashed), when the run computed it.
pub fn linear_curve(run: &Run, d: usize, colour: &str) -> Option<CurveDoc> {
    let l = run.doc.linear_counterpart.as_ref()?;
    let mut c = with_points(
        curve(
            "linear counterpart".into(),
            CurveKind::LinearCounterpart,
            CurveStyle::Dashed,
            colour,
        ),
        l.omega.clone(),
        l.t_db.iter().map(|t| t[d]).collect(),
    );
    c.run = Some(run.id.clone());
    Some(c)
}

/// The time-domain sweeps of DOF `d` (markers), when the run computed them: per sweep its curve,
/// and, when some of its points are not period-1, a curve of those points (hollow squares drawn
/// over their markers).
pub fn sweep_curves(run: &Run, d: usize) -> Vec<CurveDoc> {
    let Some(td) = &run.doc.time_domain else {
        return Vec::new();
    };
    td.sweeps
        .iter()
        .flat_map(|s| {
            let (name, colour) = match s.direction {
                Direction::Up => ("up", BLACK),
                Direction::Down => ("down", MAGENTA),
            };
            let mut c = with_points(
                curve(
                    format!("time domain (Eq. 17), {name} sweep"),
                    CurveKind::TimeDomain,
                    CurveStyle::Circles,
                    colour,
                ),
                s.points.iter().map(|p| p.omega).collect(),
                s.points.iter().map(|p| p.t_ns_db[d]).collect(),
            );
            c.run = Some(run.id.clone());
            c.direction = Some(name.into());
            c.key.jumps = Some(
                s.jumps
                    .iter()
                    .map(|j| JumpKey {
                        direction: name.into(),
                        from: j.omega_before,
                        to: Some(j.omega_after),
                        cause: "detected".into(),
                    })
                    .collect(),
            );
            let odd: Vec<_> = s
                .points
                .iter()
                .filter(|p| p.status != Status::Periodic)
                .collect();
            let mut odd_curve = with_points(
                curve(
                    format!("time domain (Eq. 17), {name} sweep, not period-1"),
                    CurveKind::TimeDomain,
                    CurveStyle::Squares,
                    colour,
                ),
                odd.iter().map(|p| p.omega).collect(),
                odd.iter().map(|p| p.t_ns_db[d]).collect(),
            );
            odd_curve.run = Some(run.id.clone());
            odd_curve.direction = Some(name.into());
            std::iter::once(c).chain((!odd.is_empty()).then_some(odd_curve))
        })
        .collect()
}

/// A transmissibility panel: log Ω, T in dB.
pub fn transmissibility_panel(id: &str, dof: &str, curves: Vec<CurveDoc>) -> PanelDoc {
    PanelDoc {
        id: id.into(),
        title: format!("({id}) T({dof})"),
        x_label: "Ω".into(),
        y_label: format!("T({dof}) [dB]"),
        x_scale: Scale::Log,
        legend: LegendPosition::LowerLeft,
        curves,
    }
}

/// Transmissibility panels `(id, DOF)` comparing two runs: the branches of the first in blue,
/// of the second in red.
pub fn comparison_panels(runs: &[Run], panels: &[(&str, &str)]) -> Vec<PanelDoc> {
    panels
        .iter()
        .map(|&(id, dof)| {
            let curves = runs
                .iter()
                .zip([BLUE, RED])
                .flat_map(|(run, colour)| branch_curves(run, run.dof(dof), colour))
                .collect();
            transmissibility_panel(id, dof, curves)
        })
        .collect()
}

/// The figure document with its header filled in.
pub fn figure(ctx: &Context, number: u32, title: String, caption: &str, runs: &[Run]) -> FigureDoc {
    FigureDoc {
        schema: FIGURE_SCHEMA.into(),
        schema_version: FIGURE_SCHEMA_VERSION,
        figure: number,
        title,
        paper_caption: caption.into(),
        tool: "qzs-cont".into(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        params_source: ctx.params_source.clone(),
        facts: BTreeMap::new(),
        runs: runs.iter().map(Run::record).collect(),
        panels: Vec::new(),
    }
}

/// Checks `--out DIR`: an existing directory, or a missing one whose parent exists.
fn check_dir(dir: &Path) -> Result<(), CliError> {
    if dir.is_dir() {
        return Ok(());
    }
    if dir.exists() {
        return Err(CliError::arg(
            "--out",
            format!("{} exists and is not a directory", dir.display()),
        ));
    }
    let parent = crate::atomic::parent_dir(dir);
    if !parent.is_dir() {
        return Err(CliError::arg(
            "--out",
            format!(
                "directory {} does not exist (only the last component is created)",
                parent.display()
            ),
        ));
    }
    Ok(())
}

/// Short text of a number for the terminal.
fn num(v: f64) -> String {
    crate::output::format::sig(v)
}

/// The terminal summary: one line per curve with its key numbers.
fn summary(fig: &FigureDoc, files: &[PathBuf]) -> String {
    let mut out = format!(
        "Fig. {}: {}\n",
        fig.figure,
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (name, v) in &fig.facts {
        out.push_str(&format!("  {name} = {}\n", num(*v)));
    }
    for p in &fig.panels {
        out.push_str(&format!("{}\n", p.title));
        for c in &p.curves {
            let mut line = format!(
                "  {}: peak {} at {} = {}; at {} = {}: {}",
                c.label,
                num(c.key.peak.y),
                p.x_label,
                num(c.key.peak.x),
                p.x_label,
                num(c.key.last.x),
                num(c.key.last.y)
            );
            if let Some(f) = &c.key.folds {
                if !f.is_empty() {
                    let lo = f.iter().map(|f| f.x).fold(f64::INFINITY, f64::min);
                    let hi = f.iter().map(|f| f.x).fold(f64::NEG_INFINITY, f64::max);
                    line.push_str(&format!(
                        "; {} folds in Ω {} … {}",
                        f.len(),
                        num(lo),
                        num(hi)
                    ));
                }
            }
            if let Some(j) = &c.key.jumps {
                for dir in ["up", "down"] {
                    if let Some(j) = j.iter().find(|j| j.direction == dir) {
                        line.push_str(&format!("; {dir} jump at Ω {}", num(j.from)));
                    }
                }
            }
            out.push_str(&line);
            out.push('\n');
        }
    }
    out
}

/// Runs the command.
pub fn run(args: FigureArgs) -> Result<(), CliError> {
    let number: u32 = args
        .figure
        .parse()
        .map_err(|_| CliError::arg("FIGURE", "allowed: 2, 3, 4, 5"))?;
    check_dir(&args.out)?;
    let files: Vec<PathBuf> = ["svg", "png", "json"]
        .iter()
        .map(|ext| args.out.join(format!("fig{number}.{ext}")))
        .collect();
    let outputs: Vec<(&str, Option<&Path>)> =
        files.iter().map(|f| ("--out", Some(f.as_path()))).collect();
    super::refuse_overlaps(&outputs, args.params.as_deref())?;
    let (params, params_source) = super::parameters(&ModelArgs::hexapod(args.params.clone()))?;
    let ctx = Context {
        params_path: args.params.clone(),
        params,
        params_source,
    };
    let fig = match number {
        2 => fig2::build(&ctx),
        3 => fig3::build(&ctx)?,
        4 => fig4::build(&ctx)?,
        5 => fig5::build(&ctx)?,
        other => {
            return Err(CliError::arg(
                "FIGURE",
                format!("{other} is not allowed; allowed: 2, 3, 4, 5"),
            ))
        }
    };
    let json = fig.to_json()?;
    let drawn = crate::plot::Figure::of_figure_doc(&fig);
    let svg = drawn.render(crate::figures::Format::Svg)?;
    let png = drawn.render(crate::figures::Format::Png)?;
    if !args.out.is_dir() {
        std::fs::create_dir(&args.out).map_err(|e| {
            CliError::arg(
                "--out",
                format!("cannot create {}: {e}", args.out.display()),
            )
        })?;
    }
    let mut staged = Staged::default();
    staged.stage("--out", &files[0], &svg)?;
    staged.stage("--out", &files[1], &png)?;
    staged.stage("--out", &files[2], json.as_bytes())?;
    staged.commit()?;
    print!("{}", summary(&fig, &files));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_documents_round_trip_through_their_json() {
        let ctx = Context {
            params_path: None,
            params: Params::paper(),
            params_source: "paper".into(),
        };
        let fig = fig2::build(&ctx);
        let text = fig.to_json().unwrap();
        let back: FigureDoc = serde_json::from_str(&text).unwrap();
        assert_eq!(back, fig);
        assert_eq!(back.to_json().unwrap(), text);
        assert_eq!(fig.panels.len(), 2);
        assert!(fig.panels.iter().all(|p| p.curves.len() == 2));
    }

    /// The command a run records parses, by the command-line parser, into the very requests the
    /// run computes (so the command reproduces the run's document).
    #[test]
    fn recorded_commands_parse_back_into_the_runs_requests() {
        use clap::Parser;
        let paper = Context {
            params_path: None,
            params: Params::paper(),
            params_source: "paper".into(),
        };
        let file = Context {
            params_path: Some(PathBuf::from("../../data/paper.json")),
            ..paper.clone()
        };
        let validated = RunOptions {
            compare_linear: true,
            validate: Some(60),
            ..RunOptions::new(0.1, 0.01)
        };
        let searched = RunOptions {
            isolas_grid: Some(675),
            ..RunOptions::new(0.01, 0.01)
        };
        let words = |o: RunOptions, ctx: &Context| {
            let argv = o.argv(ctx);
            argv.iter()
                .map(|w| shell_word(w))
                .collect::<Vec<_>>()
                .join(" ")
        };
        assert_eq!(
            words(validated, &paper),
            "qzs-cont trace --from 0.01 --to 10 --zeta 0.1 --eta 0.01 --landings integrate --compare-linear --validate 60"
        );
        assert_eq!(
            words(searched, &file),
            "qzs-cont isolas --from 0.01 --to 10 --zeta 0.01 --eta 0.01 --landings integrate --grid 675 --params ../../data/paper.json"
        );
        for ctx in [&paper, &file] {
            for options in [validated, searched, RunOptions::new(0.01, 0.1)] {
                let parsed = crate::Cli::try_parse_from(options.argv(ctx)).unwrap();
                let (trace, search) = match parsed.command {
                    crate::Command::Trace(args) => (super::super::trace::request(&args), None),
                    crate::Command::Isolas(args) => (
                        super::super::trace::request(&args.trace),
                        Some(super::super::isolas::request(&args).unwrap()),
                    ),
                    _ => unreachable!("figures run trace and isolas"),
                };
                assert_eq!(trace.unwrap().0, options.request(ctx).unwrap());
                assert_eq!(search, options.isola_request());
            }
        }
    }

    #[test]
    fn shell_words_are_quoted_when_needed() {
        assert_eq!(shell_word("--zeta"), "--zeta");
        assert_eq!(shell_word("data/paper.json"), "data/paper.json");
        assert_eq!(shell_word("my file.json"), "'my file.json'");
        assert_eq!(shell_word("it's"), r"'it'\''s'");
    }
}
