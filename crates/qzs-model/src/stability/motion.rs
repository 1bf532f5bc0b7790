//! What a motion is that does not settle to a period-k orbit (k ≤ the sweeps' `max_subharmonic`)
//! within the settling cap: it is integrated further for [`MotionSettings::periods`] forcing
//! periods and its stroboscopic states s_p = (ū, ū'/Ω) at t̄ = pT are classified, in this order:
//!
//! 1. **Periodic** after all: s returns to itself after k ≤ [`MotionSettings::max_period`]
//!    periods (‖s_N − s_{N−k}‖ ≤ `return_tolerance` ‖s_N‖): a period longer than the settling
//!    test looks for, or a transient that ends within the further periods.
//! 2. **Transient**: the stroboscopic spread (RMS distance from its mean) of the second half is
//!    below `transient_ratio` times that of the first half: the motion is still contracting, onto
//!    an orbit the cap did not reach.
//! 3. Otherwise the 0-1 test for chaos ([`periodic::zero_one`]) on the coordinate of s with the
//!    largest variance: K < `regular_below` is **quasi-periodic** (a torus: bounded translation
//!    variables), K > `chaotic_above` **chaotic**, in between **undetermined**. The strongest
//!    frequency of that coordinate (Hann-windowed periodogram, refined by a parabola through the
//!    log powers of the three bins around its peak) is reported in cycles per forcing period,
//!    in (0, ½]: for a torus born at a Neimark–Sacker point with multipliers e^{±iθ} it is θ/2π.

use crate::strut::StrutLaw;
use periodic::system::SecondOrderSystem;
use periodic::zero_one::zero_one_k;
use serde::{Deserialize, Serialize};

use super::time_check::integrate;

/// Settings of [`classify`].
#[derive(Debug, Clone, PartialEq)]
pub struct MotionSettings {
    /// Forcing periods integrated and sampled stroboscopically (≥ 200: the 0-1 test needs ≥ 100
    /// values per half).
    pub periods: usize,
    /// Longest period k looked for.
    pub max_period: usize,
    /// Relative tolerance of a period-k return.
    pub return_tolerance: f64,
    /// Spread ratio (second half / first half) below which the motion counts as a transient.
    pub transient_ratio: f64,
    /// K below this: quasi-periodic.
    pub regular_below: f64,
    /// K above this: chaotic.
    pub chaotic_above: f64,
}

impl Default for MotionSettings {
    /// 1000 periods, k ≤ 50, return to 1e-6, transient below a spread ratio of 0.5, K < 0.2
    /// regular and K > 0.8 chaotic (the test gives K within ~0.1 of 0 or 1 at N = 1000 on its
    /// reference maps; `periodic::zero_one` tests).
    fn default() -> Self {
        MotionSettings {
            periods: 1000,
            max_period: 50,
            return_tolerance: 1e-6,
            transient_ratio: 0.5,
            regular_below: 0.2,
            chaotic_above: 0.8,
        }
    }
}

/// What the motion is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MotionKind {
    /// Periodic with a period of k forcing periods (item 1 of the module docs).
    Periodic {
        /// k.
        period: usize,
    },
    /// Still contracting at the end of the integration: a transient slower than the cap.
    Transient,
    /// Regular but not periodic: motion on a torus.
    QuasiPeriodic,
    /// Chaotic.
    Chaotic,
    /// The 0-1 test lies between the thresholds (or is undefined).
    Undetermined,
}

/// The classification and what it rests on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// The verdict.
    pub kind: MotionKind,
    /// K of the 0-1 test (None when it was not needed or is undefined).
    pub k: Option<f64>,
    /// With the 0-1 test: the strongest stroboscopic frequency, cycles per forcing period.
    pub frequency: Option<f64>,
    /// Stroboscopic spread of the second half over the first.
    pub spread_ratio: f64,
    /// Periods integrated.
    pub periods: usize,
}

/// Integrates `system` at Ω from `state` (ū then ū') for `settings.periods` periods of `steps` RK4
/// steps and classifies the motion (module docs).
pub fn classify(
    system: &SecondOrderSystem<StrutLaw>,
    omega: f64,
    state: &[f64],
    steps: usize,
    settings: &MotionSettings,
) -> Motion {
    let n = state.len() / 2;
    let mut strobe: Vec<Vec<f64>> = Vec::with_capacity(settings.periods + 1);
    integrate(
        system,
        omega,
        &state[..n],
        &state[n..],
        settings.periods,
        steps,
        |_, step, u, v| {
            if step == 0 {
                strobe.push(
                    u.iter()
                        .copied()
                        .chain(v.iter().map(|w| w / omega))
                        .collect(),
                );
            }
        },
    );
    let periods = settings.periods;
    let norm = |a: &[f64]| a.iter().map(|v| v * v).sum::<f64>().sqrt();
    let last = &strobe[strobe.len() - 1];
    let period = (1..=settings.max_period.min(strobe.len() - 1)).find(|&k| {
        let older = &strobe[strobe.len() - 1 - k];
        let gap: Vec<f64> = last.iter().zip(older).map(|(a, b)| a - b).collect();
        norm(&gap) <= settings.return_tolerance * norm(last)
    });
    let half = strobe.len() / 2;
    let spread_ratio = spread(&strobe[half..]) / spread(&strobe[..half]).max(f64::MIN_POSITIVE);
    let verdict = |kind, k, frequency| Motion {
        kind,
        k,
        frequency,
        spread_ratio,
        periods,
    };
    if let Some(period) = period {
        return verdict(MotionKind::Periodic { period }, None, None);
    }
    if spread_ratio < settings.transient_ratio {
        return verdict(MotionKind::Transient, None, None);
    }
    let coordinate = (0..2 * n)
        .map(|c| (c, variance(&strobe, c)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |(c, _)| c);
    let phi: Vec<f64> = strobe.iter().map(|s| s[coordinate]).collect();
    let k = zero_one_k(&phi, 100);
    let kind = match k {
        Some(k) if k < settings.regular_below => MotionKind::QuasiPeriodic,
        Some(k) if k > settings.chaotic_above => MotionKind::Chaotic,
        _ => MotionKind::Undetermined,
    };
    verdict(kind, k, strongest_frequency(&phi))
}

/// The frequency (cycles per sample, in (0, ½]) of the largest peak of the Hann-windowed
/// periodogram of `phi` without its mean, refined by a parabola through the log powers of the
/// peak bin and its neighbours. None for fewer than 8 values or no variation.
fn strongest_frequency(phi: &[f64]) -> Option<f64> {
    let n = phi.len();
    if n < 8 {
        return None;
    }
    let mean = phi.iter().sum::<f64>() / n as f64;
    let tau = std::f64::consts::TAU;
    let windowed: Vec<f64> = phi
        .iter()
        .enumerate()
        .map(|(j, v)| (v - mean) * (0.5 - 0.5 * (tau * j as f64 / (n - 1) as f64).cos()))
        .collect();
    let power = |k: usize| {
        let w = tau * k as f64 / n as f64;
        let (c, s) = windowed
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(c, s), (j, v)| {
                let a = w * j as f64;
                (c + v * a.cos(), s + v * a.sin())
            });
        c * c + s * s
    };
    let powers: Vec<f64> = (0..=n / 2).map(power).collect();
    let peak = (1..powers.len()).max_by(|&a, &b| powers[a].total_cmp(&powers[b]))?;
    if powers[peak] <= 0.0 {
        return None;
    }
    let shift = match (powers.get(peak - 1), powers.get(peak + 1)) {
        (Some(&l), Some(&r)) if peak > 1 && l > 0.0 && r > 0.0 => {
            let (l, c, r) = (l.ln(), powers[peak].ln(), r.ln());
            let curvature = l - 2.0 * c + r;
            if curvature < 0.0 {
                0.5 * (l - r) / curvature
            } else {
                0.0
            }
        }
        _ => 0.0,
    };
    Some((peak as f64 + shift) / n as f64)
}

/// RMS distance of the states from their mean.
fn spread(states: &[Vec<f64>]) -> f64 {
    let dim = states.first().map_or(0, Vec::len);
    (0..dim).map(|c| variance(states, c)).sum::<f64>().sqrt()
}

/// Variance of coordinate `c` over the states.
fn variance(states: &[Vec<f64>], c: usize) -> f64 {
    let m = states.len() as f64;
    let mean = states.iter().map(|s| s[c]).sum::<f64>() / m;
    states.iter().map(|s| (s[c] - mean).powi(2)).sum::<f64>() / m
}
