//! Predicted jumps of slow frequency sweeps, from the stability labels and folds of a traced
//! branch (docs/stability.md, "Jumps").
//!
//! A slow up-sweep enters the branch at its lowest-Ω end, a down-sweep at its highest-Ω end, and
//! each follows the branch while its points are stable (not [`Stability::Unstable`]; marginal counts
//! as stable) and Ω moves in the sweep direction. It leaves at the first located stability change
//! to an unstable point (fold, branch point, period doubling, Neimark–Sacker) or at a fold where Ω
//! turns back. At Ω_j · (1 ± `offset`) just past the exit, the motion is integrated in time from the
//! exit orbit (perturbed) for `settle_periods` periods (RK4, [`time_check`]), the settled period is
//! Fourier-analysed onto the balance's layout, and Newton on the HB equations at that Ω lands on a
//! solution. Its Hill label is computed and it is matched to the branch segment that holds it
//! (linear interpolation between consecutive points). When it lands stable on the branch, the
//! sweep goes on from there, up to `max_jumps` jumps per direction.

use super::time_check::{self, fourier_coefficients};
use super::Hill;
use crate::hb::HarmonicBalance;
use crate::time_domain::Direction;
use continuation::{Branch, ChangeKind, SpecialKind, Stability};

/// Settings of [`predict`].
#[derive(Debug, Clone, PartialEq)]
pub struct JumpSettings {
    /// Relative offset of the landing frequency past the exit: Ω_j (1 + offset) up, (1 − offset) down.
    pub offset: f64,
    /// Periods integrated to let the motion settle after the jump.
    pub settle_periods: usize,
    /// Relative size of the perturbation of the exit orbit that starts the integration.
    pub perturbation: f64,
    /// Jumps followed per direction.
    pub max_jumps: usize,
    /// A landing solution is on a branch segment when max|x − x_segment| ≤ this · max|x|.
    pub match_tolerance: f64,
}

impl Default for JumpSettings {
    fn default() -> Self {
        JumpSettings {
            offset: 1e-3,
            settle_periods: 400,
            perturbation: 1e-3,
            max_jumps: 8,
            match_tolerance: 2e-2,
        }
    }
}

/// One end of a jump: an HB solution.
#[derive(Debug, Clone, PartialEq)]
pub struct JumpState {
    /// Frequency Ω.
    pub omega: f64,
    /// HB coefficients.
    pub x: Vec<f64>,
    /// Fundamental transmissibility per DOF (dB, Eq. 16).
    pub t_db: Vec<f64>,
    /// Hill label of the solution.
    pub stability: Stability,
    /// Branch segment holding it: it lies between `points[k]` and `points[k + 1]`.
    pub segment: Option<usize>,
    /// Relative distance to that segment (or to the nearest bracketing one when `segment` is None).
    pub distance: f64,
    /// Norm of the HB residual.
    pub residual_norm: f64,
}

/// A predicted jump of a slow sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictedJump {
    /// Sweep direction.
    pub direction: Direction,
    /// Frequency at which the sweep leaves its stable segment.
    pub omega: f64,
    /// What ends the segment: the located stability change, or `Fold` for a turn in Ω without one.
    pub cause: ChangeKind,
    /// The exit lies between `points[after_point]` and `points[after_point + 1]`.
    pub after_point: usize,
    /// The solution at the exit.
    pub from: JumpState,
    /// Where it lands (None if Newton failed from the settled motion).
    pub to: Option<JumpState>,
    /// T(to) − T(from) per DOF (dB); empty when `to` is None.
    pub delta_t_db: Vec<f64>,
    /// Relative change of the stroboscopic state over the last settled period (small: periodic).
    pub settle_change: f64,
}

fn label(branch: &Branch, i: usize) -> Stability {
    branch.points[i]
        .floquet
        .as_ref()
        .map_or(Stability::Stable, |f| f.label())
}

/// Exit of a sweep walking the branch from point `start` (forward or backward in arclength) in
/// `direction`: (after_point, Ω, x, cause), or None at the branch end.
fn exit(
    branch: &Branch,
    start: usize,
    forward: bool,
    direction: Direction,
) -> Option<(usize, f64, Vec<f64>, ChangeKind)> {
    let n = branch.points.len();
    let mut i = start;
    loop {
        let j = if forward {
            (i + 1 < n).then_some(i + 1)?
        } else {
            i.checked_sub(1)?
        };
        let after = i.min(j);
        let (li, lj) = (branch.points[i].lambda, branch.points[j].lambda);
        let turns = match direction {
            Direction::Up => lj < li,
            Direction::Down => lj > li,
        };
        let pick = |v: Vec<(f64, Vec<f64>, ChangeKind)>| {
            if forward {
                v.into_iter().next()
            } else {
                v.into_iter().next_back()
            }
        };
        if label(branch, j) == Stability::Unstable {
            let changes = branch
                .stability_changes
                .iter()
                .filter(|c| c.at.after_point == after)
                .map(|c| (c.at.lambda, c.at.x.clone(), c.at.kind))
                .collect();
            let (l, x, kind) = pick(changes).unwrap_or_else(|| {
                let (a, b) = (&branch.points[i], &branch.points[j]);
                let x = a.x.iter().zip(&b.x).map(|(p, q)| 0.5 * (p + q)).collect();
                (0.5 * (a.lambda + b.lambda), x, ChangeKind::Fold)
            });
            return Some((after, l, x, kind));
        }
        if turns {
            let folds = branch
                .special_points
                .iter()
                .filter(|s| s.after_point == after && s.kind == SpecialKind::Fold)
                .map(|s| (s.lambda, s.x.clone(), ChangeKind::Fold))
                .collect();
            let (l, x, kind) =
                pick(folds).unwrap_or_else(|| (li, branch.points[i].x.clone(), ChangeKind::Fold));
            return Some((after, l, x, kind));
        }
        i = j;
    }
}

/// The branch segment holding `x` at `omega`: (k, relative distance) of the nearest segment whose
/// Ω range brackets `omega`, x interpolated linearly in Ω.
fn nearest_segment(branch: &Branch, x: &[f64], omega: f64) -> Option<(usize, f64)> {
    let scale = x.iter().map(|v| v.abs()).fold(f64::MIN_POSITIVE, f64::max);
    branch
        .points
        .windows(2)
        .enumerate()
        .filter(|(_, w)| {
            let (a, b) = (w[0].lambda, w[1].lambda);
            a.min(b) <= omega && omega <= a.max(b)
        })
        .map(|(k, w)| {
            let (a, b) = (&w[0], &w[1]);
            let s = if b.lambda == a.lambda {
                0.5
            } else {
                (omega - a.lambda) / (b.lambda - a.lambda)
            };
            let d =
                a.x.iter()
                    .zip(&b.x)
                    .zip(x)
                    .map(|((p, q), v)| (p + s * (q - p) - v).abs())
                    .fold(0.0, f64::max);
            (k, d / scale)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

fn state(
    hb: &HarmonicBalance,
    hill: &Hill,
    branch: &Branch,
    x: Vec<f64>,
    omega: f64,
    residual_norm: f64,
    tolerance: f64,
) -> JumpState {
    let op = hb.operating_at(omega);
    let (segment, distance) = match nearest_segment(branch, &x, omega) {
        Some((k, d)) => ((d <= tolerance).then_some(k), d),
        None => (None, f64::INFINITY),
    };
    JumpState {
        omega,
        t_db: hb.transmissibility(&x, &op),
        stability: hill.floquet(&x, &op).label(),
        x,
        segment,
        distance,
        residual_norm,
    }
}

/// Settles the motion at `omega` from the orbit `x` (perturbed) and returns the HB coefficients
/// of the last period and the relative change of the stroboscopic state over it.
fn settle(hb: &HarmonicBalance, x: &[f64], omega: f64, s: &JumpSettings) -> (Vec<f64>, f64) {
    let n = hb.dofs();
    let op = hb.operating_at(omega);
    let system = time_check::system_at(hb, &op);
    let steps = time_check::steps_per_period(hb, x, &op);
    let (mut u, mut v) = hb.state_at(x, omega, 0.0);
    let scale = u.iter().map(|a| a.abs()).fold(1e-12, f64::max);
    for (d, w) in u.iter_mut().enumerate() {
        // A deterministic, DOF-dependent perturbation.
        *w += s.perturbation * scale * (0.7 + 0.3 * (d as f64 * 1.3).sin());
    }
    v.iter_mut()
        .for_each(|w| *w += s.perturbation * scale * omega);
    let (u1, v1) = time_check::integrate(
        &system,
        omega,
        &u,
        &v,
        s.settle_periods.saturating_sub(1),
        steps,
        |_, _, _, _| {},
    );
    let mut samples = vec![vec![0.0; n]; steps];
    let (u2, v2) = time_check::integrate(&system, omega, &u1, &v1, 1, steps, |p, k, u, _| {
        if p == 0 {
            samples[k].copy_from_slice(u);
        }
    });
    let strobe_scale = u2.iter().chain(&v2).map(|a| a.abs()).fold(1e-300, f64::max);
    let change = u1
        .iter()
        .chain(&v1)
        .zip(u2.iter().chain(&v2))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / strobe_scale;
    (fourier_coefficients(hb, &samples), change)
}

/// Predicted jumps of a slow up-sweep and a slow down-sweep along `branch`, traced in Ω (with
/// Floquet data, e.g. by [`super::WithStability`]; a point without it counts as stable, so only
/// folds end segments) of `hb`. Up-sweep jumps first, each direction in sweep order.
pub fn predict(
    hb: &HarmonicBalance,
    branch: &Branch,
    settings: &JumpSettings,
) -> Vec<PredictedJump> {
    let Ok(hill) = Hill::new(hb) else {
        return Vec::new();
    };
    let n = branch.points.len();
    if n < 2 {
        return Vec::new();
    }
    let rising = branch.points[0].lambda <= branch.points[n - 1].lambda;
    let mut out = Vec::new();
    for direction in [Direction::Up, Direction::Down] {
        // Enter at the end of the branch the sweep reaches first.
        let forward = rising == (direction == Direction::Up);
        let mut start = if forward { 0 } else { n - 1 };
        let mut walk_forward = forward;
        if label(branch, start) == Stability::Unstable {
            continue;
        }
        for _ in 0..settings.max_jumps {
            let Some((after, omega, x, cause)) = exit(branch, start, walk_forward, direction)
            else {
                break;
            };
            let from = state(hb, &hill, branch, x.clone(), omega, 0.0, f64::INFINITY);
            let from = JumpState {
                segment: Some(after),
                ..from
            };
            let landing_omega = match direction {
                Direction::Up => omega * (1.0 + settings.offset),
                Direction::Down => omega * (1.0 - settings.offset),
            };
            let (guess, settle_change) = settle(hb, &x, landing_omega, settings);
            let to = hb
                .solve_at(guess, &hb.operating_at(landing_omega))
                .map(|(x, r)| {
                    state(
                        hb,
                        &hill,
                        branch,
                        x,
                        landing_omega,
                        r,
                        settings.match_tolerance,
                    )
                });
            let delta_t_db = to.as_ref().map_or(Vec::new(), |t| {
                t.t_db.iter().zip(&from.t_db).map(|(a, b)| a - b).collect()
            });
            let next = to
                .as_ref()
                .filter(|t| t.stability != Stability::Unstable)
                .and_then(|t| t.segment);
            out.push(PredictedJump {
                direction,
                omega,
                cause,
                after_point: after,
                from,
                to,
                delta_t_db,
                settle_change,
            });
            // Go on along the landing segment in the sweep direction.
            let Some(k) = next.filter(|&k| k != after) else {
                break;
            };
            let increasing = branch.points[k + 1].lambda > branch.points[k].lambda;
            walk_forward = increasing == (direction == Direction::Up);
            start = if walk_forward { k + 1 } else { k };
            if label(branch, start) == Stability::Unstable {
                break;
            }
        }
    }
    out
}
