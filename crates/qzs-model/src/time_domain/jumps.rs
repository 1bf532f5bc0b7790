//! Jumps in a swept response (changes of solution, confirmed by re-solving at intermediate
//! frequencies) and their comparison with predicted jump frequencies.
//!
//! A step between neighbouring sweep frequencies is a *candidate* when some DOF's fundamental
//! transmissibility changes by more than the threshold, |ΔT₁,d| > `jump_threshold_db`, and not
//! both of its states are non-periodic (the T of a non-periodic state is a window average, not a
//! point of a solution curve). A candidate is *confirmed* only if its change does not shrink when
//! the frequency step shrinks: the interval is bisected in ln Ω, re-solving from the settled state
//! before it as a slow sweep would (the midpoint from the state before, the far end from the
//! midpoint's state); of the two sub-steps, the one whose change still exceeds the threshold is
//! kept (the larger if both do), until the interval is no wider than `jump_resolution` in ln Ω.
//! A smooth steep response spreads its change over the sub-steps, so none keeps more than the
//! threshold and the candidate is dropped; a jump keeps its change in one sub-interval. A
//! candidate is also confirmed when the slower sweep reaches the interval's far end on a periodic
//! state whose T₁ differs by more than the threshold from the periodic state there that the faster
//! one reached: two solutions coexist at that frequency, and the faster sweep left the first one
//! early (a step too long for the shrinking basin near a fold). A smooth
//! response is therefore taken for a jump only if it is steeper than
//! `jump_threshold_db / jump_resolution` dB per unit ln Ω (3000 with the defaults; a linear
//! resonance is at most (20 / ln 10) / (2ζ) steep, 434 at ζ = 0.01).
//!
//! The states inside the interval may be of any kind: a sweep that leaves a periodic state may
//! first pass through non-periodic motion close to it and change only there (the up sweep at
//! ζ = 0.01 loses its periodic orbit at a Neimark–Sacker point near Ω = 0.0726 and falls by 19 dB
//! in Fz near 0.0742, docs/time-domain.md). The kind of a confirmed change is set by the sweep's
//! own states on either side of the step ([`JumpKind`]): between two periodic (period-1 or
//! period-k) states a jump, from a periodic state into non-periodic motion an entry, the other way
//! an exit. A step between two non-periodic states is never reported.

use super::{Status, SweepError, SweepPoint};
use serde::{Deserialize, Serialize};

/// What changed at a confirmed step (by the sweep's states on either side of it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JumpKind {
    /// A jump between two periodic (period-1 or period-k) states.
    #[default]
    Jump,
    /// From a periodic state into non-periodic motion.
    IntoNonPeriodic,
    /// From non-periodic motion onto a periodic state.
    OutOfNonPeriodic,
}

/// How a candidate was confirmed (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Confirmation {
    /// The change stays in one interval no wider than `jump_resolution`.
    #[default]
    Resolved,
    /// A slower sweep from the state before reaches a different periodic state at `omega_after`:
    /// two solutions coexist there.
    Coexisting,
}

/// Where a candidate step's change stays when its frequency step shrinks (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Refinement {
    /// The last frequency before the change (in sweep order).
    pub omega_before: f64,
    /// The first frequency after the change; |ln(Ω_after/Ω_before)| ≤ `jump_resolution` when
    /// `confirmation` is `Resolved`.
    pub omega_after: f64,
    /// How the change was confirmed.
    #[serde(default)]
    pub confirmation: Confirmation,
    /// The change that confirmed it, per DOF, dB: `Resolved`, T₁(Ω_after) − T₁(Ω_before) over the
    /// refined interval; `Coexisting`, T₁ of the faster sweep's state at Ω_after minus T₁ of the
    /// slower sweep's state there.
    pub delta_db: Vec<f64>,
    /// Steady-state kinds at the refined interval's ends.
    pub status_before: Status,
    /// See `status_before`.
    pub status_after: Status,
    /// Frequencies re-solved to refine (two per bisection; 0 when the sweep's own step was
    /// already within the resolution).
    pub solves: usize,
}

impl Refinement {
    /// The DOF whose |ΔT₁| over the refined interval is largest, and that ΔT₁ (signed, dB).
    pub fn largest(&self) -> (usize, f64) {
        largest(&self.delta_db)
    }
}

/// A confirmed change of solution between two neighbouring frequencies of a sweep (see
/// [`detect_jumps`]). The ΔT that made the step a candidate is `delta_db`; its largest entry
/// ([`Jump::largest`]) exceeds the threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Jump {
    /// Jump between periodic states, or entry into / exit from non-periodic motion.
    #[serde(default)]
    pub kind: JumpKind,
    /// The last frequency before the step (in sweep order).
    pub omega_before: f64,
    /// The first frequency after the step.
    pub omega_after: f64,
    /// Change of the fundamental transmissibility per DOF over the sweep's step,
    /// T₁(Ω_after) − T₁(Ω_before), in dB: the change that made the step a candidate.
    pub delta_db: Vec<f64>,
    /// Change of T_NS (Eq. 17) per DOF, in dB.
    pub delta_ns_db: Vec<f64>,
    /// Steady-state kinds on either side.
    pub status_before: Status,
    /// See `status_before`.
    pub status_after: Status,
    /// The refined interval holding the change (always present in files this version writes).
    #[serde(default)]
    pub refined: Option<Refinement>,
}

impl Jump {
    /// The DOF whose |ΔT₁| over the sweep's step is largest, and that ΔT₁ (signed, dB).
    pub fn largest(&self) -> (usize, f64) {
        largest(&self.delta_db)
    }
}

/// Index and signed value of the entry of largest magnitude (NaN for an empty slice).
pub(crate) fn largest(delta: &[f64]) -> (usize, f64) {
    delta
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap_or((0, f64::NAN))
}

fn periodic(point: &SweepPoint) -> bool {
    point.status != Status::NotPeriodic
}

fn fundamental_step(before: &SweepPoint, after: &SweepPoint) -> Vec<f64> {
    after
        .fundamental_db
        .iter()
        .zip(&before.fundamental_db)
        .map(|(a, b)| a - b)
        .collect()
}

/// The step's ΔT₁ per DOF when some DOF's |ΔT₁| exceeds `threshold_db`.
fn exceeds(before: &SweepPoint, after: &SweepPoint, threshold_db: f64) -> Option<Vec<f64>> {
    let delta = fundamental_step(before, after);
    (largest(&delta).1.abs() > threshold_db).then_some(delta)
}

/// The rule that turns a step of the sweep into a candidate: not both states non-periodic, and
/// some DOF's |ΔT₁| above `threshold_db`. Returns the step's ΔT₁ per DOF when it is one.
fn candidate(before: &SweepPoint, after: &SweepPoint, threshold_db: f64) -> Option<Vec<f64>> {
    exceeds(before, after, threshold_db).filter(|_| periodic(before) || periodic(after))
}

/// Jump detection settings: the candidate threshold and the refinement resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpRule {
    /// A step is a candidate when some DOF's |ΔT₁| exceeds this (dB, > 0).
    pub threshold_db: f64,
    /// Bisection stops when the interval is no wider than this in ln Ω (> 0).
    pub resolution: f64,
}

/// Bisects the candidate step `before` → `after` (where `after` was solved from
/// `before.final_state`) down to `rule.resolution`; `solve(state, Ω)` is the steady state at Ω
/// reached from `state`. None when the change spreads over the sub-steps (not a jump).
/// Each bisection solves the midpoint from `lo` and the far end `hi` again from the midpoint.
fn refine(
    before: &SweepPoint,
    after: &SweepPoint,
    delta: Vec<f64>,
    rule: JumpRule,
    solve: &mut impl FnMut(&[f64], f64) -> Result<SweepPoint, SweepError>,
) -> Result<Option<Refinement>, SweepError> {
    let (mut lo, mut hi, mut delta) = (before.clone(), after.clone(), delta);
    let mut solves = 0;
    while (hi.omega / lo.omega).ln().abs() > rule.resolution {
        let mid = solve(&lo.final_state, (lo.omega * hi.omega).sqrt())?;
        let end = solve(&mid.final_state, hi.omega)?;
        solves += 2;
        if periodic(&hi) && periodic(&end) {
            if let Some(delta) = exceeds(&end, &hi, rule.threshold_db) {
                return Ok(Some(Refinement {
                    omega_before: lo.omega,
                    omega_after: hi.omega,
                    confirmation: Confirmation::Coexisting,
                    delta_db: delta,
                    status_before: lo.status,
                    status_after: hi.status,
                    solves,
                }));
            }
        }
        let first = exceeds(&lo, &mid, rule.threshold_db);
        let second = exceeds(&mid, &end, rule.threshold_db);
        (lo, hi, delta) = match (first, second) {
            (None, None) => return Ok(None),
            (Some(a), Some(b)) if largest(&b).1.abs() > largest(&a).1.abs() => (mid, end, b),
            (Some(a), _) => (lo, mid, a),
            (None, Some(b)) => (mid, end, b),
        };
    }
    Ok(Some(Refinement {
        omega_before: lo.omega,
        omega_after: hi.omega,
        confirmation: Confirmation::Resolved,
        delta_db: delta,
        status_before: lo.status,
        status_after: hi.status,
        solves,
    }))
}

/// Confirmed changes of solution of a sweep, in sweep order (rule in the module doc).
/// `points` are in sweep order, each solved from the previous one's `final_state`; `solve(state,
/// Ω)` re-solves the steady state at Ω from `state` exactly as the sweep does, and is called only
/// at candidates.
pub fn detect_jumps(
    points: &[SweepPoint],
    rule: JumpRule,
    mut solve: impl FnMut(&[f64], f64) -> Result<SweepPoint, SweepError>,
) -> Result<Vec<Jump>, SweepError> {
    let mut jumps = Vec::new();
    for pair in points.windows(2) {
        let (before, after) = (&pair[0], &pair[1]);
        let Some(delta) = candidate(before, after, rule.threshold_db) else {
            continue;
        };
        let Some(refined) = refine(before, after, delta.clone(), rule, &mut solve)? else {
            continue;
        };
        let kind = match (before.status, after.status) {
            (Status::NotPeriodic, _) => JumpKind::OutOfNonPeriodic,
            (_, Status::NotPeriodic) => JumpKind::IntoNonPeriodic,
            _ => JumpKind::Jump,
        };
        jumps.push(Jump {
            kind,
            omega_before: before.omega,
            omega_after: after.omega,
            delta_db: delta,
            delta_ns_db: after
                .t_ns_db
                .iter()
                .zip(&before.t_ns_db)
                .map(|(a, b)| a - b)
                .collect(),
            status_before: before.status,
            status_after: after.status,
            refined: Some(refined),
        });
    }
    Ok(jumps)
}

/// How a predicted jump frequency (e.g. a harmonic-balance fold) compares with the detected jumps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JumpMatch {
    /// The predicted frequency Ω.
    pub predicted: f64,
    /// Index into the jump list of the nearest detected jump, if any was detected.
    pub nearest: Option<usize>,
    /// Distance from the predicted Ω to that jump's interval [Ω_before, Ω_after], in units of the
    /// interval's own width in ln Ω: 0 when the prediction lies inside it, ≤ 1 when within one
    /// frequency step. Infinite when no jump was detected.
    pub steps_away: f64,
}

/// For each predicted jump frequency, the nearest detected jump and its distance in frequency steps.
pub fn match_jumps(jumps: &[Jump], predicted: &[f64]) -> Vec<JumpMatch> {
    predicted
        .iter()
        .map(|&omega| {
            let nearest = jumps
                .iter()
                .map(|jump| steps_away(jump, omega))
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1));
            JumpMatch {
                predicted: omega,
                nearest: nearest.map(|(index, _)| index),
                steps_away: nearest.map_or(f64::INFINITY, |(_, distance)| distance),
            }
        })
        .collect()
}

fn steps_away(jump: &Jump, omega: f64) -> f64 {
    let (lo, hi) = (
        jump.omega_before.min(jump.omega_after).ln(),
        jump.omega_before.max(jump.omega_after).ln(),
    );
    let x = omega.ln();
    let outside = (lo - x).max(x - hi).max(0.0);
    if outside == 0.0 {
        0.0
    } else {
        outside / (hi - lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time_domain::Settle;

    const RULE: JumpRule = JumpRule {
        threshold_db: 3.0,
        resolution: 1e-3,
    };

    /// A one-DOF steady state with T₁ = `t_db`, the "branch" it is on stored as its state.
    fn point(omega: f64, status: Status, t_db: f64, branch: f64) -> SweepPoint {
        SweepPoint {
            omega,
            status,
            settle: Settle::Converged,
            transient_periods: 2,
            measured_periods: 4,
            steps_per_period: 128,
            strobe_change: 0.0,
            t_ns_db: vec![t_db],
            fundamental_db: vec![t_db],
            final_state: vec![branch, 0.0],
        }
    }

    /// The points of a sweep over `omegas` with the model `solve`, each from the previous state.
    fn sweep_with(
        omegas: &[f64],
        start: f64,
        solve: &mut impl FnMut(&[f64], f64) -> Result<SweepPoint, SweepError>,
    ) -> Vec<SweepPoint> {
        let mut state = vec![start, 0.0];
        omegas
            .iter()
            .map(|&w| {
                let p = solve(&state, w).unwrap();
                state = p.final_state.clone();
                p
            })
            .collect()
    }

    /// A single-valued response falling 40 dB per unit ln Ω: 20 dB per grid step, no jump.
    #[test]
    fn a_steep_smooth_response_is_no_jump() {
        let mut solve = |_: &[f64], w: f64| Ok(point(w, Status::Periodic, -40.0 * w.ln(), 0.0));
        let points = sweep_with(&[1.0, 1.65, 2.72], 0.0, &mut solve);
        assert!((points[1].fundamental_db[0] - points[0].fundamental_db[0]).abs() > 19.0);
        assert_eq!(detect_jumps(&points, RULE, solve).unwrap(), vec![]);
    }

    /// Hysteresis: the upper state (branch 1, T = 20 dB) exists below Ω_f = 1.234; an up sweep
    /// stays on it until Ω_f and falls to the lower state (T = 0). The jump is refined to an
    /// interval of at most the resolution that holds Ω_f.
    #[test]
    fn a_fold_jump_is_refined_to_the_fold() {
        let fold = 1.234;
        let mut calls = 0;
        let mut solve = |s: &[f64], w: f64| {
            calls += 1;
            Ok(if s[0] == 1.0 && w < fold {
                point(w, Status::Periodic, 20.0, 1.0)
            } else {
                point(w, Status::Periodic, 0.0, 0.0)
            })
        };
        let points = sweep_with(&[1.0, 1.1, 1.3, 1.5], 1.0, &mut solve);
        let jumps = detect_jumps(&points, RULE, &mut solve).unwrap();
        assert_eq!(jumps.len(), 1, "{jumps:?}");
        let (jump, refined) = (&jumps[0], jumps[0].refined.as_ref().unwrap());
        assert_eq!((jump.omega_before, jump.omega_after), (1.1, 1.3));
        assert_eq!((jump.kind, jump.largest()), (JumpKind::Jump, (0, -20.0)));
        assert_eq!(refined.confirmation, Confirmation::Resolved);
        assert!(refined.omega_before < fold && fold <= refined.omega_after);
        assert!((refined.omega_after / refined.omega_before).ln() <= RULE.resolution);
        // ln(1.3/1.1) = 0.167 halves to ≤ 1e-3 in 8 bisections, two solves each.
        assert_eq!(refined.solves, 16);
        assert_eq!(refined.delta_db, vec![-20.0]);
    }

    /// The upper state's basin shrinks: a step longer than 0.05 in ln Ω leaves it even below the
    /// fold. The grid's step of 0.18 falls early; the slower sweep is still on the upper state at
    /// the step's end: two states coexist there.
    #[test]
    fn an_early_fall_is_confirmed_by_the_coexisting_state() {
        let fold = 1.5;
        let mut solve = |s: &[f64], w: f64| {
            let from = s[1];
            Ok(if s[0] == 1.0 && w < fold && (w / from).ln() < 0.05 {
                SweepPoint {
                    final_state: vec![1.0, w],
                    ..point(w, Status::Periodic, 20.0, 1.0)
                }
            } else {
                SweepPoint {
                    final_state: vec![0.0, w],
                    ..point(w, Status::Periodic, 0.0, 0.0)
                }
            })
        };
        let mut state = vec![1.0, 1.0];
        let points: Vec<SweepPoint> = [1.0, 1.04, 1.25]
            .iter()
            .map(|&w| {
                let p = solve(&state, w).unwrap();
                state = p.final_state.clone();
                p
            })
            .collect();
        let jumps = detect_jumps(&points, RULE, &mut solve).unwrap();
        assert_eq!(jumps.len(), 1, "{jumps:?}");
        let refined = jumps[0].refined.as_ref().unwrap();
        assert_eq!(refined.confirmation, Confirmation::Coexisting);
        assert_eq!(refined.delta_db, vec![-20.0]);
    }

    /// Between two non-periodic states nothing is reported, however large the step; a step from
    /// a periodic state into non-periodic motion that stays is an entry.
    #[test]
    fn non_periodic_steps_are_never_jumps_and_entries_have_their_own_kind() {
        let np = Status::NotPeriodic;
        let points = [point(1.0, np, 0.0, 0.0), point(1.1, np, 30.0, 0.0)];
        let never = |_: &[f64], _: f64| -> Result<SweepPoint, SweepError> {
            panic!("no candidate may be refined")
        };
        assert_eq!(detect_jumps(&points, RULE, never).unwrap(), vec![]);

        let mut solve = |_: &[f64], w: f64| {
            Ok(if w < 1.05 {
                point(w, Status::Periodic, 0.0, 0.0)
            } else {
                point(w, np, 10.0, 0.0)
            })
        };
        let points = sweep_with(&[1.0, 1.1], 0.0, &mut solve);
        let jumps = detect_jumps(&points, RULE, &mut solve).unwrap();
        assert_eq!(jumps.len(), 1);
        assert_eq!(jumps[0].kind, JumpKind::IntoNonPeriodic);
        let refined = jumps[0].refined.as_ref().unwrap();
        assert!(refined.omega_before < 1.05 && 1.05 <= refined.omega_after);
    }
}
