//! The search for detached branches (isolas) of F(x, λ, μ) = 0 at fixed μ, λ ∈ [λ_lo, λ_hi].
//!
//! Continuation from one start point never leaves its connected component, so solutions off the
//! known branches are looked for at fixed λ on a probe grid, and every new one is traced:
//!
//! 0. **Given starts** ([`SearchInput::starts`]): solutions at μ known from elsewhere (say carried
//!    over from a cheaper model) are traced first, in order, each unless it lies on a branch
//!    already traced, and classified as in 4.
//! 1. **Known branches**: the given ones, plus both sides of every branch point located on them
//!    (branch switching: a curve that looks detached in one projection may hang off the main
//!    branch there).
//! 2. **Probe grid**: `grid_points` values of λ (log-spaced when λ_lo > 0), refined by
//!    `fold_refinement` points on each side of every fold of the known branches, where narrow
//!    isolas sit. With [`SearchSettings::windows`] only the probes inside a window are kept.
//! 3. **At every probe λ, in parallel** (rayon): the known branches' crossings, polished by
//!    Newton, are deflated ([`crate::deflation`]); then deflated Newton runs from (a) the end
//!    points of homotopies in μ that start from every solution of a connected configuration
//!    μ_from, (b) the crossings at λ of branches traced at neighbouring values of μ, the known
//!    crossings at λ and at λ(1 ± δ), δ = 0.5, 1, 2, 4 % (as they are and scaled by
//!    `known_root_factors`), and points on the lines through pairs of known roots at λ, (c) the
//!    problem's own seeds (linear modes, backbones), and (d) `random_seeds` uniform points in
//!    boxes ±r·s, s the componentwise magnitude of the known branches and r log-uniform in
//!    [0.02, 1]·`seed_box`. Every root found is deflated too, so each distinct one is found once.
//!    The random stream of probe k is seeded by (`seed`, k): the search is deterministic and
//!    independent of the thread count.
//! 4. **Tracing**, in probe order: a new root not on an already traced branch is continued in λ
//!    until the branch closes or leaves the range. A branch through a branch point is connected
//!    (kept, not detached); a branch that crosses some λ of the full grid (windows or not) at a
//!    known root *is* that known branch (continuation from a point of it stays on it), however
//!    its root escaped deflation: it is dropped and counted
//!    ([`SearchCounts::on_known_branch`]), kept only to deflate later roots. Every other branch
//!    is `detached`.
//! 5. **Further rounds** (at most `rounds` in all): with every branch so far deflated, deflated
//!    Newton at every probe from the crossings (and scaled crossings) of the branches the last
//!    round found, at λ and λ(1 ± δ); new roots are traced as in 4. Isolas
//!    often come in families close to each other, and one found leads to the next.
//!
//! Progress: [`SearchInput::progress`], when given, is called with a [`SearchProgress`] as each
//! round starts, as each probe finishes (from the rayon threads, one call at a time, so the
//! counts it sees never decrease within a round) and as each root has been traced or dismissed.

use crate::deflation::{Deflated, DeflatedReport, DeflationSettings};
use crate::{Branch, Continuation, ContinuationError, Direction, Settings, Side, SpecialKind};
use crate::{FloquetProvider, Monitors, Problem};
use crate::{IterStatus, SettingsError, StopReason};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::{Mutex, PoisonError};

/// How widely and how finely to search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSettings {
    /// Probe values of λ before fold refinement. Default 120.
    pub grid_points: usize,
    /// Extra probes on each side of every fold of the known branches. Default 4.
    pub fold_refinement: usize,
    /// Half-width of the refined window around a fold, relative to its λ. Default 0.01.
    pub fold_window: f64,
    /// Uniform random seeds per probe. Default 256.
    pub random_seeds: usize,
    /// Half-width of the random-seed box in units of the known branches' magnitude. Default 2.
    pub seed_box: f64,
    /// Each known root at a probe, multiplied by each of these, is a seed. Default 0.5, 1.5, 2.5.
    pub known_root_factors: Vec<f64>,
    /// Seed of the random streams. Default 1.
    pub seed: u64,
    /// Trace both sides of every branch point of the known branches. Default true.
    pub switch_branch_points: bool,
    /// The homotopy in μ runs past [μ_from, μ] by this fraction of |μ − μ_from| on both sides,
    /// so that paths folding back through μ are followed. Default 0.5.
    pub homotopy_overshoot: f64,
    /// Most steps of one homotopy path. Default 2000.
    pub homotopy_max_steps: usize,
    /// Most rounds of probing: after the first, each round is seeded by the branches the
    /// previous round found, with all branches deflated, until a round finds nothing. Default 3.
    pub rounds: usize,
    /// Probe only inside these λ intervals [a, b] (the probes of the grid and of the fold
    /// refinement that fall in one; none at all when empty); `None`: the whole range. Default
    /// `None`.
    pub windows: Option<Vec<(f64, f64)>>,
    /// The deflated Newton.
    pub deflation: DeflationSettings,
    /// Continuation of the branches found and of the homotopy paths.
    pub continuation: Settings,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self {
            grid_points: 120,
            fold_refinement: 4,
            fold_window: 0.01,
            random_seeds: 256,
            seed_box: 2.0,
            known_root_factors: vec![0.5, 1.5, 2.5],
            seed: 1,
            switch_branch_points: true,
            homotopy_overshoot: 0.5,
            homotopy_max_steps: 2000,
            rounds: 3,
            windows: None,
            deflation: DeflationSettings::default(),
            continuation: Settings::default(),
        }
    }
}

impl SearchSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// The first field out of its range, as a [`SettingsError`].
    pub fn validate(&self) -> Result<(), SettingsError> {
        let err = |field, reason| Err(SettingsError { field, reason });
        if self.grid_points < 2 {
            return err("grid_points", "must be ≥ 2");
        }
        if !(self.fold_window.is_finite() && self.fold_window > 0.0 && self.fold_window < 1.0) {
            return err("fold_window", "must be in (0, 1)");
        }
        if !(self.seed_box.is_finite() && self.seed_box > 0.0) {
            return err("seed_box", "must be finite and > 0");
        }
        if !(self.homotopy_overshoot.is_finite() && self.homotopy_overshoot >= 0.0) {
            return err("homotopy_overshoot", "must be finite and ≥ 0");
        }
        let d = &self.deflation;
        for (field, v) in [
            ("deflation.power", d.power),
            ("deflation.shift", d.shift),
            ("deflation.residual_tol", d.residual_tol),
            ("deflation.step_tol", d.step_tol),
            ("deflation.same_root_tol", d.same_root_tol),
            ("deflation.stall_ratio", d.stall_ratio),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return err(field, "must be finite and > 0");
            }
        }
        if self.rounds == 0 {
            return err("rounds", "must be ≥ 1");
        }
        if self
            .windows
            .iter()
            .flatten()
            .any(|(a, b)| !(a.is_finite() && b.is_finite() && a < b))
        {
            return err("windows", "each must be finite with a < b");
        }
        if d.max_iter == 0 {
            return err("deflation.max_iter", "must be ≥ 1");
        }
        if !(d.divergence_factor.is_finite() && d.divergence_factor > 1.0) {
            return err("deflation.divergence_factor", "must be finite and > 1");
        }
        self.continuation.validate()
    }
}

/// Homotopy seeding: a branch traced at μ = `mu_from`, a configuration where the response is
/// connected (say heavier damping), whose every crossing of a probe λ is continued in μ.
#[derive(Debug, Clone, Copy)]
pub struct Homotopy<'a> {
    /// The μ of `branch`.
    pub mu_from: f64,
    /// The branch at μ_from, traced over the search range.
    pub branch: &'a Branch,
}

/// What the search is given besides the problem.
pub struct SearchInput<'a> {
    /// The problem's parameter vector (its λ and μ entries are overwritten).
    pub parameters: &'a [f64],
    /// The lenses: λ = p[lenses.0], the parameter the branches are traced in, and
    /// μ = p[lenses.1], the one held at `mu`.
    pub lenses: (usize, usize),
    /// The target μ.
    pub mu: f64,
    /// The λ range [λ_lo, λ_hi].
    pub bounds: (f64, f64),
    /// Branches already traced at μ (the main branch).
    pub known: &'a [Branch],
    /// Optional homotopy seeding.
    pub homotopy: Option<Homotopy<'a>>,
    /// Branches traced at neighbouring values of μ: their crossings of each probe are seeds (an
    /// isola at μ is often a piece of the main branch at a nearby μ that pinched off).
    pub neighbours: &'a [Branch],
    /// The stability of the traced branches' points, when given.
    pub floquet: Option<&'a (dyn FloquetProvider + Sync)>,
    /// Solutions (λ, x) at μ known from elsewhere (e.g. carried over from a cheaper model),
    /// traced before any probing (step 0 of the module documentation); may be empty.
    pub starts: &'a [(f64, Vec<f64>)],
    /// Problem-specific seeds at a given λ (linear modes, backbones); may return none.
    pub seeds: &'a (dyn Fn(f64) -> Vec<Vec<f64>> + Sync),
    /// Called as the search advances (see the module documentation); `None`: silent.
    pub progress: Option<&'a (dyn Fn(&SearchProgress) + Sync)>,
}

/// How far the search is: what [`SearchInput::progress`] is shown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SearchProgress {
    /// The round of probing (1 for the first).
    pub round: usize,
    /// Probes of this round finished.
    pub probes_done: usize,
    /// Probes of this round: the grid size.
    pub probes: usize,
    /// New roots found so far, over all rounds.
    pub roots: usize,
    /// Of these, the ones traced or found on a branch already traced.
    pub roots_done: usize,
    /// Isolas (closed detached branches) traced so far.
    pub isolas: usize,
}

/// The progress state and the callback; each update calls it with the lock held, so the calls
/// from parallel probes arrive one at a time and in the order of the counts.
struct Reporter<'a> {
    state: Mutex<SearchProgress>,
    callback: Option<&'a (dyn Fn(&SearchProgress) + Sync)>,
}

impl Reporter<'_> {
    fn update(&self, change: impl FnOnce(&mut SearchProgress)) {
        if let Some(callback) = self.callback {
            let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
            change(&mut state);
            callback(&state);
        }
    }

    /// A new round of `probes` probes starts.
    fn round(&self, round: usize, probes: usize) {
        self.update(|p| {
            p.round = round;
            p.probes = probes;
            p.probes_done = 0;
        });
    }

    /// A probe finished with `roots` new roots.
    fn probe(&self, roots: usize) {
        self.update(|p| {
            p.probes_done += 1;
            p.roots += roots;
        });
    }

    /// A root was traced (to an isola or not) or dismissed.
    fn root(&self, isola: bool) {
        self.update(|p| {
            p.roots_done += 1;
            p.isolas += usize::from(isola);
        });
    }
}

/// Where a found branch came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Origin {
    /// Switched onto at the branch point at this λ of a known branch.
    BranchPoint {
        /// λ of the branch point.
        lambda: f64,
    },
    /// Traced from a root found at this probe λ.
    Root {
        /// The probe λ.
        lambda: f64,
    },
}

/// A branch the search traced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoundBranch {
    /// Where it came from.
    pub origin: Origin,
    /// No crossing of a probe λ is a known root (and it is not a branch-point branch).
    pub detached: bool,
    /// The continuation came back to its start ([`StopReason::ClosedLoop`]).
    pub closed: bool,
    /// The traced curve: one run when closed or when it spans the range from bound to bound,
    /// else the runs in both directions from the root.
    pub pieces: Vec<Branch>,
}

impl FoundBranch {
    /// A closed detached branch: an isola.
    pub fn is_isola(&self) -> bool {
        self.detached && self.closed
    }
}

/// How the deflated Newton solves from the seeds ended.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutcomeCounts {
    /// New roots.
    pub new_roots: usize,
    /// Back on a known root.
    pub known_root: usize,
    /// Iteration budget exhausted.
    pub max_iterations: usize,
    /// No progress after `stall_iter` iterations.
    pub stalled: usize,
    /// Singular Jacobian.
    pub singular: usize,
    /// Diverged.
    pub diverged: usize,
}

impl OutcomeCounts {
    fn add(&mut self, o: DeflatedReport) {
        match o.newton.status {
            IterStatus::Converged | IterStatus::RoundOff if o.known_root => self.known_root += 1,
            IterStatus::Converged | IterStatus::RoundOff => self.new_roots += 1,
            IterStatus::MaxIterations => self.max_iterations += 1,
            IterStatus::Stalled => self.stalled += 1,
            IterStatus::Singular => self.singular += 1,
            IterStatus::Diverged => self.diverged += 1,
        }
    }

    fn merge(&mut self, o: &Self) {
        self.new_roots += o.new_roots;
        self.known_root += o.known_root;
        self.max_iterations += o.max_iterations;
        self.stalled += o.stalled;
        self.singular += o.singular;
        self.diverged += o.diverged;
    }
}

/// The counters of a search: seeds, their outcomes, paths, roots and rounds. Serialisable, so
/// that a record of the search (the qzs-model response document) embeds them as they are.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SearchCounts {
    /// Seeds tried in total.
    pub seeds: usize,
    /// Their outcomes.
    pub outcomes: OutcomeCounts,
    /// Homotopy paths continued in μ.
    pub homotopy_paths: usize,
    /// Distinct known roots over all probes.
    pub known_roots: usize,
    /// New roots that lay on a branch already traced from an earlier one.
    pub duplicates: usize,
    /// New roots from which continuation could not start (singular there).
    pub untraced: usize,
    /// Branch points of the known branches switched at.
    pub branch_points: usize,
    /// Rounds of probing run (the first, and each further one seeded by the branches the
    /// previous one found).
    pub rounds: usize,
    /// Given starts ([`SearchInput::starts`]) that were traced (the others lay on a branch
    /// traced before them, or could not be continued: counted in `duplicates`, `untraced`).
    #[serde(default)]
    pub starts_traced: usize,
    /// Traced branches that crossed a known branch at a known root: pieces of it, dropped.
    #[serde(default)]
    pub on_known_branch: usize,
}

/// What was searched and what was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IsolaSearch {
    /// The target μ.
    pub mu: f64,
    /// The λ range.
    pub bounds: (f64, f64),
    /// The probe λ values, increasing.
    pub grid: Vec<f64>,
    /// Folds of the known branches around which the grid was refined.
    pub refined_at: Vec<f64>,
    /// Smallest and largest relative spacing Δλ/λ of the grid (absolute when λ_lo ≤ 0).
    pub spacing: (f64, f64),
    /// How much was tried and how it ended (flattened into this record's serde form).
    #[serde(flatten)]
    pub counts: SearchCounts,
    /// Traced branches: branch-point branches first, then those traced from roots.
    pub branches: Vec<FoundBranch>,
}

impl IsolaSearch {
    /// The closed detached branches.
    pub fn isolas(&self) -> impl Iterator<Item = &FoundBranch> {
        self.branches.iter().filter(|b| b.is_isola())
    }
}

/// What one probe found.
struct Probe {
    known: Vec<Vec<f64>>,
    new: Vec<Vec<f64>>,
    seeds: usize,
    outcomes: OutcomeCounts,
    homotopy_paths: usize,
}

/// The problem at μ = p[lenses.1] fixed: engines continuing it in λ = p[lenses.0], and its
/// parameter vector at a given λ.
struct Fixed<'q, Q: ?Sized> {
    problem: &'q Q,
    p: Vec<f64>,
    lenses: (usize, usize),
    floquet: Option<&'q (dyn FloquetProvider + Sync)>,
}

impl<'q, Q: Problem + ?Sized> Fixed<'q, Q> {
    /// `input`'s parameters with μ at its target.
    fn new(problem: &'q Q, input: &SearchInput<'q>) -> Self {
        let mut p = input.parameters.to_vec();
        p[input.lenses.1] = input.mu;
        Self {
            problem,
            p,
            lenses: input.lenses,
            floquet: input.floquet,
        }
    }

    /// The parameter vector at `lambda`.
    fn at(&self, lambda: f64) -> Vec<f64> {
        let mut p = self.p.clone();
        p[self.lenses.0] = lambda;
        p
    }

    /// A continuation in λ at the fixed μ, with the stability of its points when given.
    fn engine(&self, s: &Settings) -> Result<Continuation<'q, Q>, ContinuationError> {
        let engine = Continuation::new(self.problem, s.clone())?
            .with_parameters(&self.p)
            .with_lens(self.lenses.0);
        Ok(match self.floquet {
            Some(f) => engine.with_floquet(f),
            None => engine,
        })
    }
}

/// The monitor p[lens] − target, whose zeros along the homotopy in μ are the solutions at the
/// target μ.
struct Target {
    lens: usize,
    value: f64,
}

impl Monitors for Target {
    fn count(&self) -> usize {
        1
    }

    fn values(&self, _x: &[f64], p: &[f64], out: &mut [f64]) {
        out[0] = p[self.lens] - self.value;
    }

    fn name(&self, _k: usize) -> String {
        "mu=target".into()
    }
}

/// Runs the search described in the module documentation.
///
/// # Errors
/// [`ContinuationError::Settings`] for settings out of range, [`ContinuationError::InvalidRange`]
/// for a bad λ range, [`ContinuationError::Parameters`] when the parameter vector or the lenses
/// do not fit the problem (or coincide), and the errors of starting a branch-point switch.
pub fn search_isolas<Q: Problem + ?Sized>(
    problem: &Q,
    input: &SearchInput,
    settings: &SearchSettings,
) -> Result<IsolaSearch, ContinuationError> {
    settings.validate()?;
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(ContinuationError::InvalidRange("need finite λ_min < λ_max"));
    }
    let count = problem.parameter_names().len();
    let (l, m) = input.lenses;
    if input.parameters.len() != count || l >= count || m >= count || l == m {
        return Err(ContinuationError::Parameters {
            expected: count,
            got: input.parameters.len(),
            lens: m,
        });
    }
    let fixed = Fixed::new(problem, input);
    let mut switched = Vec::new();
    let mut branch_points = 0;
    if settings.switch_branch_points {
        for bp in input.known.iter().flat_map(Branch::branch_points) {
            branch_points += 1;
            for side in [Side::Positive, Side::Negative] {
                let mut engine = fixed.engine(&settings.continuation)?;
                if let Ok(b) = engine.switch_branch(bp, side, input.bounds) {
                    switched.push(FoundBranch {
                        origin: Origin::BranchPoint { lambda: bp.lambda },
                        detached: false,
                        closed: b.stop.reason == StopReason::ClosedLoop,
                        pieces: vec![b],
                    });
                }
            }
        }
    }
    let mut known: Vec<&Branch> = input.known.iter().collect();
    known.extend(switched.iter().flat_map(|b| &b.pieces));
    let (full_grid, refined_at) = probe_grid(&known, input.bounds, settings);
    let grid = windowed(&full_grid, settings.windows.as_deref());
    let scale = magnitudes(&known, problem.dim());
    let classify = Classify {
        fixed: &fixed,
        known: &known,
        grid: &full_grid,
        scale: &scale,
        settings,
    };
    let report = Reporter {
        state: Mutex::default(),
        callback: input.progress,
    };
    report.round(1, grid.len());
    let probes: Vec<Probe> = (0..grid.len())
        .into_par_iter()
        .map(|k| {
            let found = probe(&fixed, input, &known, &grid, k, &scale, settings);
            report.probe(found.new.len());
            found
        })
        .collect();

    let mut outcomes = OutcomeCounts::default();
    let (mut seeds, mut homotopy_paths, mut known_roots) = (0, 0, 0);
    let (mut duplicates, mut untraced, mut starts_traced) = (0, 0, 0);
    for p in &probes {
        outcomes.merge(&p.outcomes);
        seeds += p.seeds;
        homotopy_paths += p.homotopy_paths;
        known_roots += p.known.len();
    }
    // Every traced branch, and whether it is a piece of a known one (dropped at the end).
    let mut branches: Vec<FoundBranch> = Vec::new();
    let mut on_known: Vec<bool> = Vec::new();
    for (lambda, start) in input.starts {
        let traced: Vec<&Branch> = branches.iter().flat_map(|b| &b.pieces).collect();
        let mut newton = deflated_at(&fixed, *lambda, &traced, &scale, settings);
        let mut x = start.clone();
        if !newton.polish(&mut x).converged() {
            untraced += 1;
            continue;
        }
        if newton.is_known(&x) {
            duplicates += 1;
            continue;
        }
        let Ok(mut found) = trace_root(&fixed, &x, *lambda, input.bounds, settings) else {
            untraced += 1;
            continue;
        };
        starts_traced += 1;
        let class = classify.of(&found);
        found.detached = class == Class::Detached;
        on_known.push(class == Class::OnKnown);
        branches.push(found);
    }
    let mut roots: Vec<(usize, Vec<f64>)> = probes
        .iter()
        .enumerate()
        .flat_map(|(k, p)| p.new.iter().map(move |r| (k, r.clone())))
        .collect();
    let mut rounds = 1;
    // The found branches' crossings at the probe of the root in hand, deflated: kept while the
    // probe stays the same (roots come in probe order), extended by the branches traced since.
    let mut at: Option<(usize, usize, Deflated<Q>)> = None;
    loop {
        let before = branches.len();
        for (k, root) in &roots {
            if at.as_ref().is_some_and(|(probe, ..)| probe != k) {
                at = None;
            }
            let (_, done, newton) = at.get_or_insert_with(|| {
                (*k, 0, deflated_at(&fixed, grid[*k], &[], &scale, settings))
            });
            let traced: Vec<&Branch> = branches[*done..].iter().flat_map(|b| &b.pieces).collect();
            deflate_crossings(newton, grid[*k], &traced);
            *done = branches.len();
            if newton.is_known(root) {
                duplicates += 1;
                report.root(false);
                continue;
            }
            let Ok(mut found) = trace_root(&fixed, root, grid[*k], input.bounds, settings) else {
                untraced += 1;
                report.root(false);
                continue;
            };
            let class = classify.of(&found);
            found.detached = class == Class::Detached;
            report.root(found.is_isola());
            on_known.push(class == Class::OnKnown);
            branches.push(found);
        }
        if branches.len() == before || rounds == settings.rounds {
            break;
        }
        rounds += 1;
        let deflate: Vec<&Branch> = known
            .iter()
            .copied()
            .chain(branches.iter().flat_map(|b| &b.pieces))
            .collect();
        let fresh: Vec<&Branch> = branches[before..].iter().flat_map(|b| &b.pieces).collect();
        report.round(rounds, grid.len());
        let again: Vec<_> = (0..grid.len())
            .into_par_iter()
            .map(|k| {
                let found = reprobe(
                    &fixed,
                    (&deflate, &fresh),
                    input.bounds,
                    &grid,
                    k,
                    &scale,
                    settings,
                );
                report.probe(found.0.len());
                found
            })
            .collect();
        roots = Vec::new();
        for (k, (new, o, count)) in again.into_iter().enumerate() {
            outcomes.merge(&o);
            seeds += count;
            roots.extend(new.into_iter().map(|r| (k, r)));
        }
    }
    let spacing = grid_spacing(&grid);
    let on_known_branch = on_known.iter().filter(|d| **d).count();
    let kept = branches
        .into_iter()
        .zip(on_known)
        .filter_map(|(b, dropped)| (!dropped).then_some(b));
    Ok(IsolaSearch {
        mu: input.mu,
        bounds: input.bounds,
        grid,
        refined_at,
        spacing,
        counts: SearchCounts {
            seeds,
            outcomes,
            homotopy_paths,
            known_roots,
            duplicates,
            untraced,
            branch_points,
            rounds,
            starts_traced,
            on_known_branch,
        },
        branches: switched.into_iter().chain(kept).collect(),
    })
}

/// The probe grid and the folds it was refined around.
fn probe_grid(known: &[&Branch], (lo, hi): (f64, f64), s: &SearchSettings) -> (Vec<f64>, Vec<f64>) {
    let n = s.grid_points;
    let log = lo > 0.0;
    let mut grid: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            if log {
                lo * (hi / lo).powf(t)
            } else {
                lo + t * (hi - lo)
            }
        })
        .collect();
    let folds: Vec<f64> = known
        .iter()
        .flat_map(|b| b.folds().map(|f| f.lambda))
        .filter(|l| s.fold_refinement > 0 && (lo..=hi).contains(l))
        .collect();
    for &f in &folds {
        let half = s.fold_window * f.abs().max(f64::MIN_POSITIVE);
        for j in 1..=s.fold_refinement {
            let d = half * j as f64 / s.fold_refinement as f64;
            grid.extend([f - d, f + d].into_iter().filter(|l| (lo..=hi).contains(l)));
        }
    }
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1e-300));
    (grid, folds)
}

/// The probes of `grid` inside one of `windows` (all of them without windows).
fn windowed(grid: &[f64], windows: Option<&[(f64, f64)]>) -> Vec<f64> {
    grid.iter()
        .copied()
        .filter(|l| windows.is_none_or(|w| w.iter().any(|(a, b)| (*a..=*b).contains(l))))
        .collect()
}

/// Smallest and largest spacing of the grid, relative to λ when the grid is positive.
fn grid_spacing(grid: &[f64]) -> (f64, f64) {
    let rel = grid.first().is_some_and(|g| *g > 0.0);
    grid.windows(2)
        .map(|w| {
            if rel {
                (w[1] - w[0]) / w[0]
            } else {
                w[1] - w[0]
            }
        })
        .fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(d), b.max(d)))
}

/// Componentwise magnitude of the known branches, floored at 1e-3 of the largest (1 if all are 0).
fn magnitudes(known: &[&Branch], n: usize) -> Vec<f64> {
    let mut s = vec![0.0f64; n];
    for p in known.iter().flat_map(|b| &b.points) {
        s.iter_mut()
            .zip(&p.x)
            .for_each(|(s, x)| *s = s.max(x.abs()));
    }
    let top = s.iter().fold(0.0f64, |m, v| m.max(*v));
    let floor = if top > 0.0 { 1e-3 * top } else { 1.0 };
    s.iter_mut().for_each(|v| *v = v.max(floor));
    s
}

/// The random seeds' box has a half-width log-uniform between this fraction of `seed_box` and
/// `seed_box` itself, so that small responses are probed as densely as large ones.
const SMALLEST_BOX: f64 = 0.02;

/// SplitMix64: a small, fast generator with independent streams per probe.
struct SplitMix(u64);

impl SplitMix {
    fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Deflated Newton at `lambda` with the crossings of `branches` there, polished, deflated.
fn deflated_at<'p, Q: Problem + ?Sized>(
    fixed: &Fixed<'p, Q>,
    lambda: f64,
    branches: &[&Branch],
    scale: &[f64],
    s: &SearchSettings,
) -> Deflated<'p, Q> {
    let mut newton = Deflated::new(
        fixed.problem,
        fixed.at(lambda),
        scale.to_vec(),
        s.deflation.clone(),
    )
    .expect("the search checked the parameters and sized the scale");
    deflate_crossings(&mut newton, lambda, branches);
    newton
}

/// Polishes the crossings of `branches` at `lambda` by Newton and deflates those that converge.
fn deflate_crossings<P: Problem + ?Sized>(
    newton: &mut Deflated<P>,
    lambda: f64,
    branches: &[&Branch],
) {
    for mut x in branches.iter().flat_map(|b| b.crossings(lambda)) {
        if newton.polish(&mut x).converged() {
            newton.deflate(&x);
        }
    }
}

/// The crossings of `branches` at λ and at λ(1 ± δ) for δ in [`OFFSETS`] (λ ± δ·(λ_hi − λ_lo)
/// on a linear grid), each also scaled by `factors`: seeds whose spread does not depend on how
/// fine the probe grid is.
fn crossing_seeds(
    branches: &[&Branch],
    lambda: f64,
    (lo, hi): (f64, f64),
    factors: &[f64],
) -> Vec<Vec<f64>> {
    let step = |d: f64| if lo > 0.0 { lambda * d } else { d * (hi - lo) };
    let at = std::iter::once(lambda).chain(
        OFFSETS
            .iter()
            .flat_map(|&d| [lambda - step(d), lambda + step(d)]),
    );
    let mut seeds = Vec::new();
    for l in at {
        for x in branches.iter().flat_map(|b| b.crossings(l)) {
            seeds.extend(factors.iter().map(|f| x.iter().map(|v| f * v).collect()));
            seeds.push(x);
        }
    }
    seeds
}

/// Relative offsets of the neighbouring crossings of [`crossing_seeds`].
const OFFSETS: [f64; 4] = [0.005, 0.01, 0.02, 0.04];

/// Points on the lines through every pair of known roots a, b: a + t(b − a) for t in
/// [`BETWEEN`]; another solution at the same λ often lies between or beyond two known ones.
fn between(roots: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut seeds = Vec::new();
    for (i, a) in roots.iter().enumerate() {
        for b in &roots[i + 1..] {
            for t in BETWEEN {
                seeds.push(a.iter().zip(b).map(|(p, q)| p + t * (q - p)).collect());
            }
        }
    }
    seeds
}

/// Parameters t of the seeds of [`between`].
const BETWEEN: [f64; 5] = [-0.5, 0.25, 0.5, 0.75, 1.5];

/// Runs deflated Newton from every seed; returns the new roots and the outcomes.
fn solve_all<P: Problem + ?Sized>(
    newton: &mut Deflated<P>,
    seeds: Vec<Vec<f64>>,
) -> (Vec<Vec<f64>>, OutcomeCounts) {
    let mut outcomes = OutcomeCounts::default();
    let mut new = Vec::new();
    for mut x in seeds {
        let o = newton.solve(&mut x);
        outcomes.add(o);
        if o.new_root() {
            new.push(x);
        }
    }
    (new, outcomes)
}

/// Step 3 of the module documentation at probe `k`.
fn probe<Q: Problem + ?Sized>(
    fixed: &Fixed<Q>,
    input: &SearchInput,
    known: &[&Branch],
    grid: &[f64],
    k: usize,
    scale: &[f64],
    s: &SearchSettings,
) -> Probe {
    let lambda = grid[k];
    let mut newton = deflated_at(fixed, lambda, known, scale, s);
    let known_roots = newton.roots().to_vec();
    let mut seeds: Vec<Vec<f64>> = Vec::new();
    let mut homotopy_paths = 0;
    if let Some(h) = input.homotopy {
        for start in h.branch.crossings(lambda) {
            homotopy_paths += 1;
            seeds.extend(homotopy_ends(fixed, lambda, &start, h.mu_from, s));
        }
    }
    seeds.extend(crossing_seeds(
        known,
        lambda,
        input.bounds,
        &s.known_root_factors,
    ));
    seeds.extend(between(&known_roots));
    seeds.extend(input.neighbours.iter().flat_map(|b| b.crossings(lambda)));
    seeds.extend((input.seeds)(lambda));
    let mut rng = SplitMix(s.seed ^ (k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    for _ in 0..s.random_seeds {
        let radius = s.seed_box * (SMALLEST_BOX.ln() * rng.next_unit()).exp();
        seeds.push(
            scale
                .iter()
                .map(|m| radius * m * (2.0 * rng.next_unit() - 1.0))
                .collect(),
        );
    }
    let count = seeds.len();
    let (new, outcomes) = solve_all(&mut newton, seeds);
    Probe {
        known: known_roots,
        new,
        seeds: count,
        outcomes,
        homotopy_paths,
    }
}

/// A further round at probe `k`: every known and found branch deflated, seeds from the branches
/// found in the previous round (their crossings at probes k − 1..k + 1, scaled too).
fn reprobe<Q: Problem + ?Sized>(
    fixed: &Fixed<Q>,
    (deflate, fresh): (&[&Branch], &[&Branch]),
    bounds: (f64, f64),
    grid: &[f64],
    k: usize,
    scale: &[f64],
    s: &SearchSettings,
) -> (Vec<Vec<f64>>, OutcomeCounts, usize) {
    let seeds = crossing_seeds(fresh, grid[k], bounds, &s.known_root_factors);
    let count = seeds.len();
    if count == 0 {
        return (Vec::new(), OutcomeCounts::default(), 0);
    }
    let mut newton = deflated_at(fixed, grid[k], deflate, scale, s);
    let (new, outcomes) = solve_all(&mut newton, seeds);
    (new, outcomes, count)
}

/// The states at the target μ of the homotopy path in μ at fixed λ through (`start`, μ_from).
fn homotopy_ends<Q: Problem + ?Sized>(
    fixed: &Fixed<Q>,
    lambda: f64,
    start: &[f64],
    mu_from: f64,
    s: &SearchSettings,
) -> Vec<Vec<f64>> {
    let (mu_lens, mu) = (fixed.lenses.1, fixed.p[fixed.lenses.1]);
    let target = Target {
        lens: mu_lens,
        value: mu,
    };
    let margin = s.homotopy_overshoot * (mu - mu_from).abs();
    let bounds = (mu.min(mu_from) - margin, mu.max(mu_from) + margin);
    let direction = if mu < mu_from {
        Direction::Decreasing
    } else {
        Direction::Increasing
    };
    let settings = Settings {
        max_steps: s.homotopy_max_steps,
        detect_folds: false,
        detect_branch_points: false,
        detect_stability_changes: false,
        ..s.continuation.clone()
    };
    let Ok(engine) = Continuation::new(fixed.problem, settings) else {
        return Vec::new();
    };
    let mut engine = engine
        .with_parameters(&fixed.at(lambda))
        .with_lens(mu_lens)
        .with_monitors(&target);
    match engine.run_bounded(start, mu_from, direction, bounds) {
        Ok(branch) => branch.events().map(|e| e.x.clone()).collect(),
        Err(_) => Vec::new(),
    }
}

/// Traces the branch through the new root `x` at λ = `lambda`.
fn trace_root<Q: Problem + ?Sized>(
    fixed: &Fixed<Q>,
    x: &[f64],
    lambda: f64,
    bounds: (f64, f64),
    s: &SearchSettings,
) -> Result<FoundBranch, ContinuationError> {
    let mut engine = fixed.engine(&s.continuation)?;
    let up = engine.run_bounded(x, lambda, Direction::Increasing, bounds)?;
    let origin = Origin::Root { lambda };
    let pieces = match up.stop.reason {
        StopReason::ClosedLoop => {
            return Ok(FoundBranch {
                origin,
                detached: true,
                closed: true,
                pieces: vec![up],
            })
        }
        StopReason::ParameterBound(b) => {
            vec![engine.run_bounded(&up.stop.x, b, Direction::Decreasing, bounds)?]
        }
        _ => vec![
            engine.run_bounded(x, lambda, Direction::Decreasing, bounds)?,
            up,
        ],
    };
    Ok(FoundBranch {
        origin,
        detached: true,
        closed: false,
        pieces,
    })
}

/// How a traced branch relates to the known ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    /// It passes through a branch point: it meets another branch there.
    Connected,
    /// It crosses some λ of the full grid at a known root: a piece of that known branch.
    OnKnown,
    /// Neither.
    Detached,
}

/// What [`Class`] is decided with: the known branches and the full (unwindowed) grid.
struct Classify<'c, 'q, Q: ?Sized> {
    fixed: &'c Fixed<'q, Q>,
    known: &'c [&'c Branch],
    grid: &'c [f64],
    scale: &'c [f64],
    settings: &'c SearchSettings,
}

impl<Q: Problem + ?Sized> Classify<'_, '_, Q> {
    /// The class of `found`: at every λ of the grid within its λ span, the known branches'
    /// crossings are polished and deflated, and each crossing of `found`, polished, is tested
    /// against them.
    fn of(&self, found: &FoundBranch) -> Class {
        let at_branch_point = found.pieces.iter().any(|b| {
            b.special_points
                .iter()
                .any(|p| p.kind == SpecialKind::BranchPoint)
        });
        if at_branch_point {
            return Class::Connected;
        }
        let lambdas = found
            .pieces
            .iter()
            .flat_map(|b| &b.points)
            .map(|p| p.lambda);
        let (lo, hi) = lambdas.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| {
            (a.min(l), b.max(l))
        });
        let on_known = self
            .grid
            .iter()
            .filter(|l| (lo..=hi).contains(*l))
            .any(|&l| {
                let mut newton = deflated_at(self.fixed, l, self.known, self.scale, self.settings);
                found
                    .pieces
                    .iter()
                    .flat_map(|b| b.crossings(l))
                    .any(|mut x| newton.polish(&mut x).converged() && newton.is_known(&x))
            });
        match on_known {
            true => Class::OnKnown,
            false => Class::Detached,
        }
    }
}
