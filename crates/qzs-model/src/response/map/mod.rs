//! Design maps over (ζ, η): where in the plane of damping and excitation level the main branch
//! folds (slow sweeps jump), and where detached branches (isolas) are born or merge with it.
//!
//! **What is computed.** For each η of a log-spaced grid (and each `at_eta` asked for), the main
//! branch in Ω at the lowest ζ of the window, then every one of its folds continued in (Ω, ζ)
//! ([`continuation::FoldCurve`], the minimally augmented system F = 0, g = 0 with g the border
//! of [F_x b; cᵀ 0]) from that ζ up through the window. Along such a curve, ζ turns where two
//! folds meet and vanish; the engine's fold locator (Moore–Spence on the fold curve) finds each
//! turn, to its `accuracy` in ζ (recorded per point; the corrector tolerance of the settings).
//! Two folds that meet on one curve are traced once: a curve that comes back to the lowest ζ
//! at another fold of the main branch covers that fold too.
//!
//! **Which turn is which.** With v, w the right and left null vectors of F_x at a fold, the
//! branch through it bends as Ω − Ω_f ≈ −κ s²/2, κ = a/b, a = wᵀF_xx[v, v], b = wᵀF_Ω. At a
//! turn of ζ the augmented Jacobian [F_x F_Ω; g_x g_Ω] is singular, so either its null vector
//! has no Ω part, F_x v = 0 and g_x v = −a = 0: a **cusp** (hysteresis point: the pair of folds
//! of a hysteresis loop is born, and at larger ζ a slow sweep does not jump there); or
//! F_Ω ∈ range F_x, b = 0: a point where the branch touches another piece of the response
//! (Golubitsky–Schaeffer's bifurcation set). κ passes through 0 at the first and through ∞ at
//! the second, which tells them apart (κ at the turn against κ at the fold curve's points on
//! either side). At b = 0 the order of the two folds on the side where they exist tells an
//! **isola birth** (the lower-Ω fold an Ω minimum, the upper an Ω maximum: a small closed curve,
//! the isola centre) from a **merger** (the other order: two pieces facing each other, which
//! join across the turn). The DOF of a point is the one whose own motion the null vector v
//! changes most, relative to its amplitude (the resonance it belongs to).
//!
//! **Curves in (ζ, η).** Each turn is also moved a little in η ([`SLOPE_STEP`]; Newton on its
//! Moore–Spence system, one corrector step of its continuation in η), which gives the slopes
//! s = (d ln ζ/d ln η, d ln Ω/d ln η) of its curve there. A curve's last point a and a turn q of
//! a later sample, of one kind and DOF, join when q lies where the trapezoid rule along the
//! curve puts it, ln q − ln a = (s_a + s_q)/2 · (ln η_q − ln η_a) in ζ and in Ω, to within
//! [`JOIN_TOL`] plus |s_q − s_a| |ln η_q − ln η_a| / 2 (best fit first). The rule's error is
//! (Δ ln η)³/12 times the third derivative, so crowded turns, of one kind a fraction of a per cent
//! apart, are told apart where a comparison of positions alone cannot. A curve not matched at a sample stays open for later ones (a turn
//! the main branch's trace missed at one η does not split the curve). The curve's points are
//! located in ζ to their `accuracy`; between samples it is drawn straight in log–log. Where a
//! curve of one kind ends at one sample, one of another kind begins at the next, and their
//! tangents meet in between, their meeting (a codimension-2 point) is bracketed between the two
//! η samples. A curve can also end because its turn is no longer reached from the main branch's
//! folds at the lowest ζ (**Reach** below); the tangents tell that apart.
//!
//! **Which side holds the isola.** A merger always has a detached curve on one side: where the
//! two folds exist the response is two pieces facing each other (⊃ ⊂), across the turn they
//! are reconnected (upper and lower pieces). If the main branch at a ζ on the folds' side
//! (the fold curve's point next to the turn) has both folds, both pieces are the main branch
//! and the reconnection pinches a closed curve off it: the isola lies across the turn. Else
//! one piece is detached there: the isola lies on the folds' side. An isola birth's isola lies
//! on its folds' side.
//!
//! **The summary** per η: the smallest ζ with no fold pair left on the main branch (the largest
//! ζ of its cusps and mergers), and with no isola (the largest ζ of the isola births and of the
//! mergers whose isola lies below them), per DOF.
//!
//! **Stability** (with [`MapRequest::stability`]). Per sample, the largest ζ at which the main
//! branch loses or gains stability other than at a fold (a branch point, period doubling or
//! Neimark–Sacker point located on its Floquet multipliers), bracketed by bisection in ln ζ
//! between a trace with such a change and one without ([`STABILITY_BISECTIONS`] steps; one
//! transition in the window assumed). Above it, every stability change of the main branch is a
//! fold: the motion near it is periodic wherever the branch is stable.
//!
//! **Reach.** Only fold curves through the main branch's folds at the lowest ζ are followed, so
//! an isola whose folds never reach the main branch within the window (through a merger) is not
//! on the map; the isola search (`super::isolas`) finds those at one ζ.
//!
//! **Shards.** Samples are independent: `shard` (k of N) computes the samples whose index is k
//! mod N; [`merge`] joins shard documents and assembles the curves and the summary as the
//! unsplit run does (byte-identical documents).

mod assemble;
mod sample;

pub use assemble::merge;

use super::error::ResponseError;
use super::request::Model;
use continuation::Settings;
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Schema name of a map document.
pub const MAP_SCHEMA: &str = "qzs-cont/map";
/// Its version.
pub const MAP_SCHEMA_VERSION: u32 = 1;

/// A turn joins a curve when ln ζ and ln Ω each differ from the trapezoid rule's prediction from
/// the curve's last point by at most this plus half the change of their slope times the step in
/// ln η (module documentation): 10⁻⁴, above the slopes' error times the step and the turns'
/// accuracy, below the distance between distinct turns of one kind and DOF at H = 3 (1.3e-3).
pub const JOIN_TOL: f64 = 1e-4;

/// A curve's end and a curve's start at the next sample bracket a codimension-2 point only when
/// their tangents' ln Ω differ by at most this where their tangents' ln ζ cross.
pub const CODIM2_LOG: f64 = 0.1;

/// Relative step in η of a turn's slopes (central differences at η·(1 ± this)).
pub const SLOPE_STEP: f64 = 1e-3;

/// Codimension-2 brackets keep this relative distance from the window's ζ ends.
pub const WINDOW_MARGIN: f64 = 0.05;

/// Most accepted steps of one fold curve.
pub const FOLD_CURVE_MAX_STEPS: usize = 3000;

/// Bisections in ln ζ of the stability bound: the bracket is (Z1/Z0)^(2^−7) wide, 1.8 % for a
/// decade.
pub const STABILITY_BISECTIONS: usize = 7;

/// Default number of η samples.
pub const ETA_POINTS: usize = 25;

/// A design map to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRequest {
    /// The model (its own ζ and η are replaced by the map's).
    pub model: Model,
    /// The Ω range of the main branch (lower, upper).
    pub omega: (f64, f64),
    /// The ζ window (lower, upper): the main branch is traced at the lower end.
    pub zeta: (f64, f64),
    /// The η range of the grid (lower, upper).
    pub eta: (f64, f64),
    /// Log-spaced η samples over `eta` (≥ 2).
    pub eta_points: usize,
    /// Extra η values summarised (not part of the curves).
    pub at_eta: Vec<f64>,
    /// Harmonics H of the balance (odd harmonics up to H).
    pub harmonics: usize,
    /// The engine's settings.
    pub settings: Settings,
    /// Also bound, per sample, where the main branch loses stability other than at folds (Floquet
    /// multipliers by the balance's default method: Hill at H = 1), by bisection in ζ.
    pub stability: bool,
    /// Compute only the samples whose index is `k` mod `n` (`(k, n)`, 0 ≤ k < n).
    pub shard: Option<(usize, usize)>,
}

/// What a map point is (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum MapPointKind {
    /// A fold pair of the main branch is born (a = 0).
    Cusp,
    /// A small closed curve is born (b = 0, isola centre).
    IsolaBirth,
    /// Two pieces of the response touch and join (b = 0).
    Merger,
}

impl MapPointKind {
    /// Its name in documents and summaries.
    pub fn name(self) -> &'static str {
        match self {
            MapPointKind::Cusp => "cusp",
            MapPointKind::IsolaBirth => "isola_birth",
            MapPointKind::Merger => "merger",
        }
    }
}

/// A located turn of ζ on a fold curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapPoint {
    /// What it is.
    pub kind: MapPointKind,
    /// ζ at the turn.
    pub zeta: f64,
    /// η of the sample.
    pub eta: f64,
    /// Ω of the fold there.
    pub omega: f64,
    /// Index of the DOF whose resonance it belongs to.
    pub dof: usize,
    /// The locator's bound on the error in ζ.
    pub accuracy: f64,
    /// For isola births and mergers, the side of ζ where the detached curve exists (`None` for
    /// a cusp).
    pub isola_side: Option<Side>,
    /// The slopes (d ln ζ/d ln η, d ln Ω/d ln η) of its curve in (ζ, η) here.
    pub slope: [f64; 2],
}

/// A side of a turn in ζ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// ζ below the turn.
    Below,
    /// ζ above the turn.
    Above,
}

/// One η sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleDoc {
    /// Index in the η grid; the `at_eta` samples follow the grid's.
    pub index: usize,
    /// η.
    pub eta: f64,
    /// Ω of the main branch's folds at the lowest ζ.
    pub main_folds: Vec<f64>,
    /// The fold curves followed.
    pub fold_curves: Vec<FoldCurveRecord>,
    /// The turns located on them (converged and inside the window).
    pub points: Vec<MapPoint>,
    /// Where the main branch stops losing stability other than at folds (with `stability`).
    pub stability: Option<StabilityDoc>,
    /// Turns detected whose locator did not converge or landed outside the window, or whose
    /// slopes in η could not be computed (dropped).
    pub unlocated: usize,
}

/// The stability bound of a sample: the largest ζ at which the main branch loses (or gains)
/// stability at a branch point, period doubling or Neimark–Sacker point, bracketed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityDoc {
    /// The bracket [ζ with such a change, ζ without]; both the window's top when
    /// `above_window`.
    pub zeta: [f64; 2],
    /// Ω of the lowest such change at the bracket's lower ζ.
    pub omega: f64,
    /// Its kind: `branch_point`, `period_doubling` or `neimark_sacker`.
    pub kind: String,
    /// The main branch has such a change at the window's top ζ too.
    pub above_window: bool,
    /// Main-branch traces with stability spent on it.
    pub traces: usize,
}

/// One fold curve of a sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoldCurveRecord {
    /// Ω of the main-branch fold it starts from.
    pub start_omega: f64,
    /// The DOF of that fold.
    pub dof: usize,
    /// Why the continuation stopped.
    pub stop: String,
    /// It left the window at its upper ζ (folds remain there).
    pub left_above: bool,
}

/// A curve of the map: turns of one kind and DOF over neighbouring η samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapCurve {
    /// The kind of its points.
    pub kind: MapPointKind,
    /// The DOF name.
    pub dof: String,
    /// Its points in increasing η.
    pub points: Vec<MapPoint>,
}

/// Where a curve of one kind ends beside one of another kind beginning and their tangents meet
/// in between: a codimension-2 point, bracketed in η between two samples. Not where a curve
/// leaves the window: both bracketing
/// points lie inside it by [`WINDOW_MARGIN`], and no fold curve of their DOF left the window at
/// either sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Codim2Doc {
    /// The kinds of the two curves (ending, beginning).
    pub kinds: [MapPointKind; 2],
    /// The DOF name.
    pub dof: String,
    /// The η bracket.
    pub eta: [f64; 2],
    /// ζ and Ω of the two bracketing points.
    pub zeta: [f64; 2],
    /// Ω of the two bracketing points.
    pub omega: [f64; 2],
}

/// The designer's answer at one η, per DOF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// η.
    pub eta: f64,
    /// The DOF name.
    pub dof: String,
    /// Smallest ζ without folds on the main branch from this DOF's resonance (`None`: none at
    /// the lowest ζ of the window either).
    pub zeta_no_jumps: Option<f64>,
    /// Smallest ζ without isolas from it (`None`: none found).
    pub zeta_no_isolas: Option<f64>,
    /// Some fold curve of this DOF left the window at its upper ζ: the answers are lower bounds.
    pub above_window: bool,
}

/// What the map was computed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapProvenance {
    /// `qzs-cont`.
    pub tool: String,
    /// Its version.
    pub tool_version: String,
    /// Where the parameters came from.
    pub params_source: String,
    /// The Ω range.
    pub omega: [f64; 2],
    /// The ζ window.
    pub zeta: [f64; 2],
    /// The η range.
    pub eta: [f64; 2],
    /// η samples.
    pub eta_points: usize,
    /// Extra η values summarised.
    pub at_eta: Vec<f64>,
    /// H.
    pub harmonics: usize,
    /// Whether the stability bound was computed.
    pub stability: bool,
    /// The engine's settings.
    pub settings: Settings,
}

/// A design map document (docs/maps.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapDocument {
    /// [`MAP_SCHEMA`].
    pub schema: String,
    /// [`MAP_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it was computed from.
    pub provenance: MapProvenance,
    /// DOF names.
    pub dofs: Vec<String>,
    /// `[k, n]` (1-based k) for a shard; `None` for a whole map.
    pub shard: Option<[usize; 2]>,
    /// The samples computed, by index.
    pub samples: Vec<SampleDoc>,
    /// The curves (empty in a shard).
    pub curves: Vec<MapCurve>,
    /// The codimension-2 points (empty in a shard).
    pub codim2: Vec<Codim2Doc>,
    /// The designer's summary (empty in a shard).
    pub summary: Vec<SummaryRow>,
}

impl MapRequest {
    /// The η of sample `i`: the grid's log-spaced values, then `at_eta`.
    pub fn eta_of(&self, i: usize) -> f64 {
        let (lo, hi) = self.eta;
        match i < self.eta_points {
            true => lo * (hi / lo).powf(i as f64 / (self.eta_points - 1) as f64),
            false => self.at_eta[i - self.eta_points],
        }
    }

    /// Checks the ranges (finite, > 0, lower < upper), the grid (≥ 2 samples) and the shard.
    ///
    /// # Errors
    /// [`ResponseError::MapRange`] naming the field.
    pub fn validate(&self) -> Result<(), ResponseError> {
        for (field, (lo, hi)) in [
            ("omega", self.omega),
            ("zeta", self.zeta),
            ("eta", self.eta),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
                return Err(ResponseError::MapRange { field, lo, hi });
            }
        }
        if self.eta_points < 2 {
            return Err(ResponseError::MapRange {
                field: "eta_points",
                lo: self.eta_points as f64,
                hi: 2.0,
            });
        }
        if let Some(&e) = self.at_eta.iter().find(|e| !(e.is_finite() && **e > 0.0)) {
            return Err(ResponseError::MapRange {
                field: "at_eta",
                lo: e,
                hi: e,
            });
        }
        match self.shard {
            Some((k, n)) if n == 0 || k >= n => Err(ResponseError::MapRange {
                field: "shard",
                lo: k as f64 + 1.0,
                hi: n as f64,
            }),
            _ => Ok(()),
        }
    }

    fn provenance(&self) -> MapProvenance {
        let source = match &self.model {
            Model::Hexapod { source, .. }
            | Model::Strut { source, .. }
            | Model::File { source, .. } => source.clone(),
        };
        MapProvenance {
            tool: "qzs-cont".into(),
            tool_version: env!("CARGO_PKG_VERSION").into(),
            params_source: source,
            omega: [self.omega.0, self.omega.1],
            zeta: [self.zeta.0, self.zeta.1],
            eta: [self.eta.0, self.eta.1],
            eta_points: self.eta_points,
            at_eta: self.at_eta.clone(),
            harmonics: self.harmonics,
            stability: self.stability,
            settings: self.settings.clone(),
        }
    }
}

/// Computes the map of `request` (module documentation), its samples in parallel; `progress`
/// is called with (samples done, samples to do) as they finish.
///
/// # Errors
/// [`MapRequest::validate`]'s; [`ResponseError::Balance`] when the balance cannot be set up;
/// a sample's error ([`ResponseError::Trace`], [`ResponseError::Search`]).
pub fn map(
    request: &MapRequest,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<MapDocument, ResponseError> {
    request.validate()?;
    let layout = HarmonicLayout {
        max_harmonic: request.harmonics,
        odd_only: true,
    };
    let hb = HarmonicBalance::new(request.model.system(), layout)?;
    let total = request.eta_points + request.at_eta.len();
    let mine: Vec<usize> = (0..total)
        .filter(|i| request.shard.is_none_or(|(k, n)| i % n == k))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let samples = mine
        .par_iter()
        .map(|&i| {
            let s = sample::sample(&hb, request, i, request.eta_of(i));
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            if let Some(progress) = progress {
                progress(d, mine.len());
            }
            s
        })
        .collect::<Result<Vec<_>, _>>()?;
    let doc = MapDocument {
        schema: MAP_SCHEMA.into(),
        schema_version: MAP_SCHEMA_VERSION,
        provenance: request.provenance(),
        dofs: request.model.dof_names(),
        shard: request.shard.map(|(k, n)| [k + 1, n]),
        samples,
        curves: Vec::new(),
        codim2: Vec::new(),
        summary: Vec::new(),
    };
    Ok(match request.shard {
        Some(_) => doc,
        None => assemble::assembled(doc),
    })
}
