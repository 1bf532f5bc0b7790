//! Where a sweep that is on a traced branch at a measured frequency leaves it: the point-by-point
//! counterpart of [`super::predict`] (docs/time-domain.md, "Against the predicted jumps").
//!
//! [`super::predict`] enters the branch at its end and follows it while it is stable, so it stops
//! at the first loss of stability; a real sweep may go on through a band of non-periodic motion
//! and come back onto another stable segment of the same branch. Given a periodic time-domain
//! point (its Ω and fundamental transmissibility per DOF), [`sweep_exit`] finds the segment it is
//! on and follows that segment, with the caller's Floquet method point by point, to where it ends.

use super::leaving::{leaving, sweep_end, turns_back, Leaving};
use crate::strut::StrutLaw;
use crate::time_domain::{match_jumps, Direction, Status, SweepResult};
use crate::transmissibility::Transmissibility;
use continuation::{Branch, ChangeKind, SpecialKind, Stability};
use periodic::balance::HarmonicBalance;
use periodic::provider::OrbitFloquet;

/// Where a sweep leaves the branch segment it was found on.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepExit {
    /// The segment the measured point lies on: between `points[segment]` and `points[segment + 1]`.
    pub segment: usize,
    /// max over DOFs of |T₁(branch, interpolated) − T₁(measured)| at the measured Ω (dB).
    pub match_db: f64,
    /// Ω where the sweep leaves: where the largest multiplier modulus reaches 1 (interpolated
    /// linearly between the last stable and the first unstable point), or the located fold where
    /// Ω turns (the turning point's Ω if none was located).
    pub omega: f64,
    /// `Fold` for a turn in Ω (also when a real multiplier crosses +1 on the segment just before
    /// the turn); otherwise by the critical multiplier at the first unstable point: complex
    /// `NeimarkSacker`, negative `PeriodDoubling`, positive `BranchPoint`.
    pub cause: ChangeKind,
    /// Index of the last branch point before the exit (in the walk's order; the branch point
    /// behind the measured Ω when the segment ends at once).
    pub last_point: usize,
}

/// A jump of a time-domain sweep out of periodic motion, against the end of its segment.
#[derive(Debug, Clone, PartialEq)]
pub struct JumpExit {
    /// Index into the sweep's `jumps`.
    pub jump: usize,
    /// [`sweep_exit`] from the periodic point before the jump.
    pub exit: Option<SweepExit>,
    /// Distance of the exit from the jump's interval in frequency steps
    /// ([`match_jumps`]: 0 inside, ≤ 1 within one step).
    pub steps_away: Option<f64>,
}

/// For every jump of `sweep` whose last point before it is periodic: [`sweep_exit`] on `branch`
/// from that point (its Ω and fundamental transmissibility, within `match_db`), and how far the
/// exit is from the jump. Jumps out of non-periodic motion are left out (no periodic-orbit
/// prediction applies). In jump order.
pub fn jump_exits(
    hb: &HarmonicBalance<StrutLaw>,
    provider: &(impl OrbitFloquet + ?Sized),
    branch: &Branch,
    sweep: &SweepResult,
    match_db: f64,
) -> Vec<JumpExit> {
    sweep
        .jumps
        .iter()
        .enumerate()
        .filter_map(|(index, jump)| {
            let before = sweep
                .points
                .iter()
                .find(|p| p.omega == jump.omega_before && p.status == Status::Periodic)?;
            let exit = sweep_exit(
                hb,
                provider,
                branch,
                (before.omega, &before.fundamental_db),
                sweep.direction,
                match_db,
            );
            let steps_away = exit
                .as_ref()
                .map(|e| match_jumps(std::slice::from_ref(jump), &[e.omega])[0].steps_away);
            Some(JumpExit {
                jump: index,
                exit,
                steps_away,
            })
        })
        .collect()
}

fn largest_modulus(multipliers: &[(f64, f64)]) -> (f64, (f64, f64)) {
    multipliers
        .iter()
        .map(|&(re, im)| (re.hypot(im), (re, im)))
        .fold((0.0, (0.0, 0.0)), |a, b| if b.0 > a.0 { b } else { a })
}

/// The exit of a sweep in `direction` that is on `branch` (traced in Ω of `hb`) at `omega`, where
/// its fundamental transmissibility per DOF is `t_db`: of the segments bracketing `omega` whose
/// interpolated T₁ is within `match_db` (max over DOFs), the nearest whose interpolated state is
/// not unstable; from there the branch is followed in the sweep direction while Ω moves that way,
/// the Floquet labels of `provider` point by point, to the first unstable point (Marginal counts as stable) or the
/// fold where Ω turns ([`leaving`]). None when no stable segment matches or when the branch ends
/// first.
pub fn sweep_exit(
    hb: &HarmonicBalance<StrutLaw>,
    provider: &(impl OrbitFloquet + ?Sized),
    branch: &Branch,
    (omega, t_db): (f64, &[f64]),
    direction: Direction,
    match_db: f64,
) -> Option<SweepExit> {
    let points = &branch.points;
    let interpolate = |k: usize| -> Vec<f64> {
        let (a, b) = (&points[k], &points[k + 1]);
        let s = if b.lambda == a.lambda {
            0.5
        } else {
            (omega - a.lambda) / (b.lambda - a.lambda)
        };
        a.x.iter().zip(&b.x).map(|(p, q)| p + s * (q - p)).collect()
    };
    let mut candidates: Vec<(usize, f64)> = (0..points.len().saturating_sub(1))
        .filter(|&k| {
            let (a, b) = (points[k].lambda, points[k + 1].lambda);
            a.min(b) <= omega && omega <= a.max(b)
        })
        .map(|k| {
            let t = hb.transmissibility(&interpolate(k), &hb.operating_at(omega));
            let d = t
                .iter()
                .zip(t_db)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            (k, d)
        })
        .filter(|(_, d)| *d <= match_db)
        .collect();
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    // The nearest segment within the tolerance whose interpolated state is not unstable.
    let (segment, matched, start) = candidates.into_iter().find_map(|(k, d)| {
        let floquet = provider.floquet_at(&interpolate(k), &hb.operating_at(omega));
        (floquet.label() != Stability::Unstable).then_some((k, d, floquet))
    })?;
    let up = direction == Direction::Up;
    let forward = (points[segment + 1].lambda > points[segment].lambda) == up;
    let first = if forward { segment } else { segment + 1 };
    // The Floquet data at each point the walk reaches: the largest multiplier modulus and that multiplier.
    let mut largest_at: Vec<Option<(f64, (f64, f64))>> = vec![None; points.len()];
    let walk = leaving(
        points.len(),
        first,
        forward,
        (direction, sweep_end(points, |p| p.lambda, direction)),
        |i| points[i].lambda,
        |i| {
            let floquet = provider.floquet_at(&points[i].x, &hb.operating_at(points[i].lambda));
            largest_at[i] = Some(largest_modulus(&floquet.multipliers));
            floquet.label() == Stability::Unstable
        },
    );
    // The exit at the located fold next to turning point `turn` (Ω there if none was located).
    let fold_at = |turn: Leaving, omega: f64, last: usize| SweepExit {
        segment,
        match_db: matched,
        omega: turn
            .pick(
                forward,
                branch
                    .special_points
                    .iter()
                    .filter(|s| s.kind == SpecialKind::Fold)
                    .map(|s| (s.after_point, s.lambda)),
            )
            .unwrap_or(omega),
        cause: ChangeKind::Fold,
        last_point: last,
    };
    match walk {
        Leaving::Ends { .. } | Leaving::PassesEnd { .. } => None,
        Leaving::Turns { at, .. } => Some(fold_at(walk, points[at].lambda, at)),
        Leaving::LosesStability { last, next } => {
            let (modulus, (re, im)) = largest_at[next]?;
            let ahead = if forward {
                next + 1
            } else {
                next.wrapping_sub(1)
            };
            let turn = Leaving::Turns {
                at: next,
                next: ahead,
            };
            let turns_next = points
                .get(ahead)
                .is_some_and(|q| turns_back(direction, points[next].lambda, q.lambda));
            if re > 0.0 && im.abs() <= 1e-6 * modulus && turns_next {
                // The real multiplier crosses +1 on the last segment before a turn: the fold itself.
                return Some(fold_at(turn, points[next].lambda, last));
            }
            // The crossing of |μ| = 1 from the measured point or the last point followed; at the
            // last one when it is already there (marginal).
            let (last_omega, last_modulus) = match largest_at[last] {
                Some((m, _)) if last != first => (points[last].lambda, m),
                _ => (omega, largest_modulus(&start.multipliers).0),
            };
            let s = if last_modulus >= 1.0 {
                0.0
            } else {
                (1.0 - last_modulus) / (modulus - last_modulus)
            };
            let cause = if im.abs() > 1e-6 * modulus {
                ChangeKind::NeimarkSacker
            } else if re < 0.0 {
                ChangeKind::PeriodDoubling
            } else {
                ChangeKind::BranchPoint
            };
            Some(SweepExit {
                segment,
                match_db: matched,
                omega: last_omega + s * (points[next].lambda - last_omega),
                cause,
                last_point: last,
            })
        }
    }
}
