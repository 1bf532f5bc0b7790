//! Jumps in a swept response and their comparison with predicted jump frequencies.

use super::{Status, SweepPoint};
use serde::{Deserialize, Serialize};

/// A step in the fundamental transmissibility between two neighbouring frequencies of a sweep that
/// the local slope does not explain (see [`detect_jumps`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Jump {
    /// The last frequency before the step (in sweep order).
    pub omega_before: f64,
    /// The first frequency after the step.
    pub omega_after: f64,
    /// Change of the fundamental transmissibility per DOF, T₁(Ω_after) − T₁(Ω_before), in dB.
    pub delta_db: Vec<f64>,
    /// Change of T_NS (Eq. 17) per DOF, in dB.
    pub delta_ns_db: Vec<f64>,
    /// Largest excess over the slope-extrapolated step, over the DOFs, in dB.
    pub excess_db: f64,
    /// Steady-state kinds on either side (a jump into or out of a non-periodic band is reported too).
    pub status_before: Status,
    /// See `status_before`.
    pub status_after: Status,
}

/// Jumps of a sweep, in sweep order. The step of DOF d from point j−1 to point j,
/// Δ_d = T₁,d(Ω_j) − T₁,d(Ω_{j−1}) (fundamental transmissibility, dB), is compared with the step the
/// previous interval's slope in dB per ln Ω predicts, Δ_{j−1,d} · ln(Ω_j/Ω_{j−1}) / ln(Ω_{j−1}/Ω_{j−2})
/// (zero for the first interval or after a jump). A jump is reported when some DOF's excess
/// |Δ_d − predicted| exceeds `threshold_db`.
pub fn detect_jumps(points: &[SweepPoint], threshold_db: f64) -> Vec<Jump> {
    let mut jumps = Vec::new();
    let mut previous_step: Option<Vec<f64>> = None;
    for j in 1..points.len() {
        let (before, after) = (&points[j - 1], &points[j]);
        let step: Vec<f64> = after
            .fundamental_db
            .iter()
            .zip(&before.fundamental_db)
            .map(|(a, b)| a - b)
            .collect();
        let ratio = match (&previous_step, j) {
            (Some(_), 2..) => {
                (after.omega / before.omega).ln() / (before.omega / points[j - 2].omega).ln()
            }
            _ => 0.0,
        };
        let excess = step
            .iter()
            .enumerate()
            .map(|(d, s)| (s - previous_step.as_ref().map_or(0.0, |p| p[d] * ratio)).abs())
            .fold(0.0, f64::max);
        if excess > threshold_db {
            jumps.push(Jump {
                omega_before: before.omega,
                omega_after: after.omega,
                delta_db: step,
                delta_ns_db: after
                    .t_ns_db
                    .iter()
                    .zip(&before.t_ns_db)
                    .map(|(a, b)| a - b)
                    .collect(),
                excess_db: excess,
                status_before: before.status,
                status_after: after.status,
            });
            previous_step = None;
        } else {
            previous_step = Some(step);
        }
    }
    jumps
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
