//! `qzs-cont`: continuation and bifurcation analysis of the 6-DOF QZS hexapod isolation platform.
//!
//! This file holds the command-line definitions only; the work is in [`commands`].

mod atomic;
mod commands;
mod error;
mod figures;
mod output;
mod plot;
mod progress;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Continuation and bifurcation analysis of a 6-DOF vibration-isolation platform on a hexapod of
/// quasi-zero-stiffness struts (Zhou et al. 2017): frequency responses by harmonic balance and
/// pseudo-arclength continuation, transmissibility per DOF, folds and jump frequencies.
#[derive(Debug, Parser)]
#[command(name = "qzs-cont", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Trace the frequency response in Ω from --from to --to; print a summary, write JSON/CSV/plots.
    Trace(TraceArgs),
    /// Backbone of a nonlinear mode (extended periodic motion concept): modal frequency, damping
    /// ratio and amplitudes from modal amplitude --from to --to; print a summary, write JSON/plots.
    Nma(NmaArgs),
    /// Redraw the plot of a JSON file written by `trace --out`, without recomputing.
    Plot(PlotArgs),
    /// Print the summary of a JSON file written by `trace --out`, without recomputing.
    Summary(SummaryArgs),
    /// Time-domain frequency sweeps (Runge-Kutta, paper Eq. 17) to validate the harmonic balance.
    Sweep(SweepArgs),
    /// Trace the main branch, then search the range for detached branches (isolas) and trace them.
    Isolas(IsolasArgs),
    /// Design map over (ζ, η): where slow sweeps jump (cusps) and where isolas are born or merge,
    /// with the smallest ζ that avoids them per η and DOF.
    Map(MapArgs),
    /// Join the documents of `map --shard K/N` runs into the document of the unsplit map.
    Merge(MergeArgs),
    /// Regenerate one of the paper's figures (2 to 5): DIR/figN.svg, DIR/figN.png, DIR/figN.json.
    Figure(FigureArgs),
}

/// Which model a command runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelKind {
    /// The paper's six-DOF platform on a hexapod of QZS struts.
    Hexapod,
    /// The 1-DOF strut model x'' + 2ζx' + k₁x + k₃x³ = F cos Ωt (the Duffing oscillator).
    Strut,
}

/// The model: parameter set and overrides, shared by `trace` and `sweep`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// The model: the paper's hexapod platform, or the 1-DOF strut model
    /// x'' + 2ζx' + k₁x + k₃x³ = F cos Ωt (defaults ζ = 0.01, k₁ = 0, k₃ = 1, F = 0.05).
    #[arg(long = "model", value_enum, default_value_t = ModelKind::Hexapod)]
    pub kind: ModelKind,
    /// Parameter file (JSON): for the hexapod the format of data/paper.json (default: the paper's
    /// Tables 1-2), for the strut model that of data/strut.json.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Damping ratio ζ for every DOF (finite, >= 0); overrides the parameter set.
    #[arg(long, value_name = "ZETA", allow_negative_numbers = true)]
    pub zeta: Option<f64>,
    /// Forcing level η as a fraction of the payload weight (finite, > 0; 0.01 = 1 %).
    #[arg(long, value_name = "ETA", allow_negative_numbers = true)]
    pub eta: Option<f64>,
    /// Use the linear counterpart (magnets removed, f̄(x̄) = x̄) instead of the parameter set's law.
    #[arg(long)]
    pub linear: bool,
    /// Strut model: linear stiffness k₁ (finite; k₁ and k₃ not both zero).
    #[arg(long, value_name = "K1", allow_negative_numbers = true)]
    pub k1: Option<f64>,
    /// Strut model: cubic stiffness k₃ (finite).
    #[arg(long, value_name = "K3", allow_negative_numbers = true)]
    pub k3: Option<f64>,
    /// Strut model: forcing amplitude F (finite, > 0).
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    pub force: Option<f64>,
    /// A model file (TOML, or JSON with the same keys; docs/models.md): any N-DOF oscillator
    /// M ü + C u̇ + K u + Σ w f(w·u, w·u̇) = F cos Ωt, instead of --model.
    #[arg(long, value_name = "FILE")]
    pub model_file: Option<PathBuf>,
    /// Only with --model-file: replace the numeric value at a TOML path of the file before it is
    /// read (keys and 0-based indices joined by `.`), e.g. `--set nonlinear.0.coefficients.3=0.8`
    /// or `--set forcing.cos.1=0.2`; repeatable, applied in order, recorded in the output's
    /// provenance (overrides.set)
    #[arg(long = "set", value_name = "KEY=VALUE", allow_negative_numbers = true)]
    pub set: Vec<qzs_model::model_file::Setting>,
}

impl ModelArgs {
    /// The paper's hexapod from the parameter file `params` (the paper's set when `None`), with no
    /// other model option: what `map` and `figure` build on.
    pub fn hexapod(params: Option<PathBuf>) -> Self {
        ModelArgs {
            kind: ModelKind::Hexapod,
            params,
            zeta: None,
            eta: None,
            linear: false,
            k1: None,
            k3: None,
            force: None,
            model_file: None,
            set: Vec::new(),
        }
    }
}

/// Strut law of `trace --law`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LawArg {
    /// f̄ = γ x̄³ (Eq. 5).
    Cubic,
    /// The magnet law itself (Eq. 4).
    Exact,
    /// f̄ = x̄ (magnets removed).
    Linear,
}

/// Floquet method of `trace --floquet`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FloquetArg {
    /// Hill's method when n(2H + 1) ≤ 30 (the hexapod at H = 1, the strut model up to H = 14),
    /// else the monodromy matrix (also for a law that depends on the rate); Hill whatever the
    /// size where the monodromy would be too stiff for the orbit at rest.
    Auto,
    /// Hill's method over all perturbation harmonics 0..H.
    Hill,
    /// The monodromy matrix of the variational equations along the HB orbit (RK4).
    Monodromy,
}

/// Landings of the predicted jumps, `trace --landings`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LandingsArg {
    /// Integrate the motion past every exit until it settles, to find where the sweep lands.
    Integrate,
    /// The exits only: no time integration.
    None,
}

/// Strut kinematics of `trace --kinematics`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum KinematicsArg {
    /// δ̄ = J ū (paper).
    Small,
    /// Strut lengths from the rotated and translated joints.
    Exact,
}

/// Direction of a time-domain sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SweepDirection {
    /// Increasing Ω.
    Up,
    /// Decreasing Ω.
    Down,
    /// From --from to --to and back, in parallel.
    Both,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// One end of the frequency range (nondimensional Ω, > 0).
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    pub from: f64,
    /// The other end of the frequency range (Ω > 0, different from --from).
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    pub to: f64,
    /// Number of log-spaced frequencies (>= 2).
    #[arg(
        long,
        value_name = "N",
        default_value_t = qzs_model::response::sweep::POINTS as i64,
        allow_negative_numbers = true
    )]
    pub points: i64,
    /// Which sweeps: the first runs from --from to --to, `both` adds the return sweep; `up` and
    /// `down` must agree with the order of --from and --to. Each frequency starts from the last
    /// state of the previous one.
    #[arg(long, value_enum, default_value_t = SweepDirection::Both)]
    pub direction: SweepDirection,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Write the sweeps as JSON (the trace schema with `time_domain` set: docs/schema.md).
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Write a plot of the swept transmissibility (.svg, .png, or .html: an interactive page).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// DOFs to summarise and plot: any of Fx Fy Fz Mx My Mz (x for --model strut; comma-separated or
    /// repeated).
    #[arg(long, value_name = "DOF", value_delimiter = ',')]
    pub dof: Vec<String>,
}

#[derive(Debug, Args)]
pub struct TraceArgs {
    /// Start frequency Ω (nondimensional, > 0). Above --to, the trace runs downward.
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    pub from: f64,
    /// End frequency Ω (nondimensional, > 0, different from --from).
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    pub to: f64,
    /// Continue in this parameter from --from to --to at the fixed Ω of --omega instead of in Ω:
    /// forcing.scale (η; F for --model strut), zeta or gamma (docs/guide.md).
    #[arg(long, value_name = "KEY")]
    pub vary: Option<String>,
    /// With --vary: the fixed excitation frequency Ω (nondimensional, > 0).
    #[arg(long, value_name = "OMEGA", allow_negative_numbers = true)]
    pub omega: Option<f64>,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Harmonics of the balance: H (1 to 25; 1 is the paper's first approximation, Eq. 11), or
    /// `auto` to raise H until the response changes by less than --tol dB.
    #[arg(
        long,
        value_name = "H|auto",
        default_value = "1",
        allow_negative_numbers = true
    )]
    pub harmonics: String,
    /// Include the mean and the even harmonics (odd harmonics suffice for the symmetric orbit of
    /// odd strut laws; exact kinematics need them).
    #[arg(long)]
    pub even: bool,
    /// Only with --harmonics auto: largest change in T (dB) between H and H + 2 accepted
    /// (default 0.01).
    #[arg(long, value_name = "DB", allow_negative_numbers = true)]
    pub tol: Option<f64>,
    /// Only with --harmonics auto: the highest H tried (default 21).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub max_harmonics: Option<i64>,
    /// AFT samples per period of the balance (2H + 1 to 65536; only with a fixed --harmonics).
    /// Default: by the elements (docs/models.md, "Samples").
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub samples: Option<i64>,
    /// Strut law: the cubic fit (Eq. 5, the paper's), the exact magnet law (Eq. 4), or linear.
    #[arg(long, value_enum)]
    pub law: Option<LawArg>,
    /// Strut kinematics: small displacements (the paper's) or exact strut lengths.
    #[arg(long, value_enum, default_value_t = KinematicsArg::Small)]
    pub kinematics: KinematicsArg,
    /// Also compute the linear counterpart in closed form and overlay it on the plot.
    #[arg(long)]
    pub compare_linear: bool,
    /// Skip the Floquet stability of the points; without it every point is labelled `unknown` and
    /// drawn solid.
    #[arg(long)]
    pub no_stability: bool,
    /// Floquet method of the stability: auto is Hill's method while its eigenproblem is small,
    /// n(2H + 1) ≤ 30 for n DOFs (the hexapod at H = 1, the strut model up to H = 14: the
    /// balance's own labels), else the monodromy matrix (cheaper and more accurate at large H:
    /// docs/stability.md), which also takes a law that depends on the elongation rate; Hill
    /// whatever the size where the monodromy would be too stiff for the orbit at rest at the
    /// range's highest Ω.
    #[arg(long, value_enum, default_value_t = FloquetArg::Auto)]
    pub floquet: FloquetArg,
    /// Landings of the predicted jumps (default none): `none` predicts where each slow sweep
    /// leaves the branch, its first exit, without time integration; `integrate` also integrates
    /// the motion past every exit until it settles (up to 2000 periods, and 1000 more to classify
    /// motion that does not) to say where the sweep lands, and follows it on from there.
    #[arg(long, value_enum, value_name = "integrate|none")]
    pub landings: Option<LandingsArg>,
    /// Validate with time-domain up and down sweeps at N log-spaced frequencies over the range
    /// (paper Eq. 17): hollow circles on the plot, sweeps in the JSON, jumps in the summary.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub validate: Option<i64>,
    /// Write the branches as JSON (schema: docs/schema.md).
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Write a plot; the format follows the extension (.svg, .png, or .html: an interactive page).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// Write the points as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// DOFs to summarise, plot and export to CSV: any of Fx Fy Fz Mx My Mz (x for --model strut;
    /// comma-separated or repeated).
    #[arg(long, value_name = "DOF", value_delimiter = ',')]
    pub dof: Vec<String>,
    #[command(flatten)]
    pub engine: EngineArgs,
}

#[derive(Debug, Args)]
pub struct NmaArgs {
    /// The mode, from 1 (the lowest natural frequency of the system linearised at rest; at most
    /// the number of DOFs).
    #[arg(
        long,
        value_name = "R",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub mode: i64,
    /// Modal amplitude a where the backbone starts from the linearised mode (finite, > 0; small
    /// enough for the mode to be nearly linear there). a² is the modal mass of the orbit: the
    /// sum over its harmonics of ψᵀMψ with the shape Ψ normalised to 1.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub from: f64,
    /// Modal amplitude a where it ends (finite, > 0, different from --from).
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub to: f64,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Highest harmonic H of the balance (1 to 25).
    #[arg(
        long,
        value_name = "H",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub harmonics: i64,
    /// Include the mean and the even harmonics (needed by elements that are not odd).
    #[arg(long)]
    pub even: bool,
    /// AFT samples per period of the balance (2H + 1 to 65536). Default: by the elements
    /// (docs/models.md, "Samples").
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub samples: Option<i64>,
    /// The DOF whose velocity is zero at t = 0 (the phase of the orbit). Default: the largest
    /// component of the linearised mode.
    #[arg(long, value_name = "DOF")]
    pub phase_dof: Option<String>,
    /// DOFs clamped in the linearised mode the backbone starts from (comma-separated or
    /// repeated; at least one DOF stays free). For dry friction that sticks at small amplitude,
    /// as NLvib starts its friction modes. Default: none.
    #[arg(long, value_name = "DOF", value_delimiter = ',')]
    pub start_fixed: Vec<String>,
    /// Write the backbone as JSON (schema: docs/schema.md, "Nonlinear modes").
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Write a plot of ω and of the modal damping ratio against the modal amplitude; the
    /// format follows the extension (.svg or .png).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
    /// DOFs whose first-harmonic amplitude the summary shows (default: all; comma-separated or
    /// repeated).
    #[arg(long, value_name = "DOF", value_delimiter = ',')]
    pub dof: Vec<String>,
    #[command(flatten)]
    pub engine: EngineArgs,
}

/// The continuation engine's tolerance and step bounds, shared by `trace` and `nma`.
#[derive(Debug, Args)]
pub struct EngineArgs {
    /// Corrector tolerance: residual and Newton-update ∞-norms (engine: residual_tol, step_tol).
    #[arg(
        long,
        value_name = "TOL",
        default_value = "1e-10",
        allow_negative_numbers = true
    )]
    pub newton_tol: f64,
    /// Initial arclength step (engine: ds_initial).
    #[arg(
        long,
        value_name = "DS",
        default_value = "0.01",
        allow_negative_numbers = true
    )]
    pub ds: f64,
    /// Smallest arclength step; below it the run stops (engine: ds_min).
    #[arg(
        long,
        value_name = "DS",
        default_value = "1e-10",
        allow_negative_numbers = true
    )]
    pub ds_min: f64,
    /// Largest arclength step (engine: ds_max).
    #[arg(
        long,
        value_name = "DS",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    pub ds_max: f64,
    /// Most accepted continuation steps (engine: max_steps).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 10_000,
        allow_negative_numbers = true
    )]
    pub max_steps: i64,
}

#[derive(Debug, Args)]
pub struct IsolasArgs {
    #[command(flatten)]
    pub trace: TraceArgs,
    /// Probe frequencies (log-spaced over the range) before refinement at the main branch's folds.
    #[arg(
        long,
        value_name = "N",
        default_value_t = qzs_model::response::isolas::GRID as i64,
        allow_negative_numbers = true
    )]
    pub grid: i64,
    /// Random seeds of the deflated Newton per probe frequency.
    #[arg(
        long,
        value_name = "N",
        default_value_t = qzs_model::response::isolas::RANDOM_SEEDS as i64,
        allow_negative_numbers = true
    )]
    pub seeds: i64,
    /// Seed of the random streams (the search is deterministic for a given seed).
    #[arg(long, value_name = "N", default_value_t = qzs_model::response::isolas::SEED)]
    pub seed: u64,
    /// Homotopy seeding: continue in ζ, at every probe frequency, from this (uniform) ζ, where the
    /// response is connected, down or up to the target ζ (default 0.1).
    #[arg(long, value_name = "ZETA", allow_negative_numbers = true)]
    pub homotopy_from: Option<f64>,
    /// Skip the homotopy seeding.
    #[arg(long)]
    pub no_homotopy: bool,
    /// Search the whole range at this H first and carry its isolas up to --harmonics, probing
    /// there only where this H is not trusted; at or above --harmonics: search there directly.
    #[arg(
        long,
        value_name = "H",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub search_harmonics: i64,
    /// Points of each detached branch shot as true periodic orbits (0: none).
    #[arg(
        long,
        value_name = "N",
        default_value_t = qzs_model::response::isolas::SHOOT_POINTS as i64,
        allow_negative_numbers = true
    )]
    pub shoot: i64,
    /// Also carry each detached branch to H + N and compare its span there (0: no check).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0,
        allow_negative_numbers = true
    )]
    pub check_harmonics: i64,
}

#[derive(Debug, Args)]
pub struct MapArgs {
    /// Lower end of the Ω range of the main branch.
    #[arg(
        long,
        value_name = "OMEGA",
        default_value_t = 0.01,
        allow_negative_numbers = true
    )]
    pub from: f64,
    /// Upper end of the Ω range of the main branch.
    #[arg(
        long,
        value_name = "OMEGA",
        default_value_t = 2.0,
        allow_negative_numbers = true
    )]
    pub to: f64,
    /// The ζ window Z0:Z1 (0 < Z0 < Z1): the main branch is traced at Z0, its folds continued
    /// in ζ up to Z1.
    #[arg(long, value_name = "Z0:Z1", default_value = "0.005:0.05")]
    pub zeta: String,
    /// The η range E0:E1 (fractions of the payload weight, 0 < E0 < E1; 0.01 = 1 %).
    #[arg(long, value_name = "E0:E1", default_value = "0.002:0.2")]
    pub eta: String,
    /// η samples, log-spaced over --eta (2 to 10000).
    #[arg(long, value_name = "N", default_value_t = qzs_model::response::map::ETA_POINTS as i64, allow_negative_numbers = true)]
    pub eta_points: i64,
    /// Also answer at these η (comma-separated or repeated; not part of the curves).
    #[arg(
        long,
        value_name = "ETA",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub at_eta: Vec<f64>,
    /// Harmonics H of the balance (odd harmonics up to H; 1 to 25).
    #[arg(
        long,
        value_name = "H",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub harmonics: i64,
    /// Parameter file (JSON, the format of data/paper.json) instead of the paper's Tables 1-2.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Also bound, per η, the largest ζ at which the main branch loses stability other than at
    /// a fold (branch point, period doubling, Neimark–Sacker), by bisection with stability
    /// traces (about 10 per η sample).
    #[arg(long)]
    pub stability: bool,
    /// Compute only shard K of N (1 ≤ K ≤ N): the η samples whose index is K − 1 mod N; join the
    /// shards with `qzs-cont merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Write the map as JSON (docs/maps.md).
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Write the map's plot (.svg or .png; not for a shard).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard documents written by `map --shard K/N --out`, one per K.
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// The merged map (JSON).
    #[arg(long, value_name = "FILE.json")]
    pub out: PathBuf,
    /// Also write its plot (.svg or .png).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// JSON files written by `qzs-cont trace --out` or `sweep --out`; their branches and sweeps
    /// are drawn together (e.g. `plot branch.json sweep.json`). At most one backbone of
    /// `nma --out` among them is drawn over a model file's amplitudes (or alone).
    #[arg(required = true, num_args = 1..)]
    pub inputs: Vec<PathBuf>,
    /// Output figure; the format follows the extension (.svg, .png, or .html: an interactive page).
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub out: PathBuf,
    /// DOFs to plot: any of the file's DOF names (Fx Fy Fz Mx My Mz, or x for the strut model;
    /// comma-separated or repeated); default all.
    #[arg(long, value_name = "DOF", value_delimiter = ',')]
    pub dof: Vec<String>,
    /// Leave out the linear-counterpart overlay even when the file holds one.
    #[arg(long)]
    pub no_linear: bool,
}

#[derive(Debug, Args)]
pub struct FigureArgs {
    /// The paper's figure: 2 (strut law), 3 (six transmissibilities), 4 (damping), 5 (excitation).
    #[arg(value_name = "FIGURE", value_parser = ["2", "3", "4", "5"])]
    pub figure: String,
    /// Output directory (created if missing; its parent must exist).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Parameter file (JSON, the format of data/paper.json) instead of the paper's Tables 1-2;
    /// each figure still sets its own ζ and η.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct SummaryArgs {
    /// JSON file written by `qzs-cont trace --out`.
    pub input: PathBuf,
    /// DOFs to summarise; default all.
    #[arg(long, value_name = "DOF", value_delimiter = ',')]
    pub dof: Vec<String>,
}

fn main() {
    std::process::exit(commands::main(std::env::args_os()));
}
