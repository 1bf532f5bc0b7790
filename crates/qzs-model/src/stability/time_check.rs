//! Time-domain checks of harmonic-balance orbits: the equations of motion integrated with
//! the crate's fixed-step RK4 (the time-domain sweeps' integrator) from a (perturbed) point of the HB orbit, and the deviation from that orbit
//! period after period. Used to confirm Hill's labels (a stable orbit attracts, an unstable one is
//! left) and by [`crate::stability::jumps`] to let a jump settle.
//!
//! The integration uses the system at the operating point (its ζ override, η and, for the cubic
//! law, γ), phase 0 of the forcing F̄_0 cos Ωt̄ at t̄ = 0, the phase convention of the balance, so
//! ū_HB(t̄) is [`HarmonicBalance::state_at`] at phase Ωt̄.

use crate::strut::StrutLaw;
use periodic::balance::{HarmonicBalance, Operating};
use periodic::integrate::{Dynamics, Integrator};
use periodic::layout::Coefficient;
use periodic::system::SecondOrderSystem;
use std::f64::consts::TAU;

/// The strut system with the parameter values of `operating` (ζ override, η, cubic γ).
pub fn system_at(
    hb: &HarmonicBalance<StrutLaw>,
    operating: &Operating,
) -> SecondOrderSystem<StrutLaw> {
    let mut system = hb.system().clone();
    if let Some(z) = operating.zeta {
        system.zeta.iter_mut().for_each(|v| *v = z);
    }
    system.eta = operating.eta;
    if let StrutLaw::Cubic { .. } = system.law {
        system.law = StrutLaw::Cubic {
            gamma: operating.gamma,
        };
    }
    system
}

/// RK4 steps per forcing period for motion near the HB orbit `x` at `operating`: 60 steps per
/// period of the fastest linearised rate (tangent stiffness at the orbit's largest strut
/// elongation, the bound of the time-domain sweeps), at least 64, a multiple of 8.
pub fn steps_per_period(hb: &HarmonicBalance<StrutLaw>, x: &[f64], operating: &Operating) -> usize {
    let system = system_at(hb, operating);
    let dynamics = Dynamics::new(&system);
    let mut forces = vec![0.0; system.elements()];
    let delta_max = (0..64)
        .map(|j| {
            let (u, _) = hb.state_at(x, operating.omega, TAU * j as f64 / 64.0);
            dynamics.element_forces(&u, &mut forces)
        })
        .fold(0.0, f64::max);
    let rate = dynamics.rate_bound(delta_max.max(1e-3));
    let wanted = (60.0 * rate / operating.omega).ceil() as usize;
    wanted.clamp(64, 200_000).div_ceil(8) * 8
}

/// Integrates ū'' + 2ζū' + F̄_R(ū) = F̄_0 cos Ωt̄ from (u, v) at t̄ = 0 over `periods` forcing
/// periods of `steps` RK4 steps (the time-domain sweeps' integrator); calls
/// `observe(period, step, u, v)` at every step start and once more at the end (period =
/// `periods`, step = 0). Returns the final (u, v).
pub fn integrate(
    system: &SecondOrderSystem<StrutLaw>,
    omega: f64,
    u: &[f64],
    v: &[f64],
    periods: usize,
    steps: usize,
    mut observe: impl FnMut(usize, usize, &[f64], &[f64]),
) -> (Vec<f64>, Vec<f64>) {
    let dynamics = Dynamics::new(system);
    let mut integrator = Integrator::new(&dynamics, u, v);
    integrator.set_steps(steps);
    for p in 0..periods {
        for s in 0..steps {
            observe(p, s, integrator.u(), integrator.v());
            integrator.step(&dynamics, omega, s);
        }
    }
    observe(periods, 0, integrator.u(), integrator.v());
    integrator.into_state()
}

/// Deviation of a time integration from an HB orbit, period by period.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitDeviation {
    /// Per period p: max over its step starts of max_d |u_d(t̄) − u_HB,d(t̄)| / max_{t̄,d} |u_HB,d|.
    pub per_period: Vec<f64>,
    /// The deviation at t̄ = 0 (the perturbation, relative to the same scale).
    pub initial: f64,
    /// RK4 steps per period used.
    pub steps: usize,
}

impl OrbitDeviation {
    /// Max of the per-period deviation over the last `periods` periods.
    pub fn last(&self, periods: usize) -> f64 {
        let from = self.per_period.len().saturating_sub(periods);
        self.per_period[from..].iter().copied().fold(0.0, f64::max)
    }
}

/// Integrates from the HB orbit `x` at phase 0 plus `perturbation` (2n values: ū then ū', absolute)
/// over `periods` periods of `steps` RK4 steps ([`steps_per_period`] when `None`) and measures the
/// deviation from the orbit (see [`OrbitDeviation`]). Stops early once the deviation exceeds 10
/// (the motion has left the orbit for good).
pub fn orbit_deviation(
    hb: &HarmonicBalance<StrutLaw>,
    x: &[f64],
    operating: &Operating,
    perturbation: &[f64],
    periods: usize,
    steps: Option<usize>,
) -> OrbitDeviation {
    let n = hb.dofs();
    let omega = operating.omega;
    let steps = steps.unwrap_or_else(|| steps_per_period(hb, x, operating));
    let orbit: Vec<Vec<f64>> = (0..steps)
        .map(|s| hb.state_at(x, omega, TAU * s as f64 / steps as f64).0)
        .collect();
    let scale = orbit
        .iter()
        .flatten()
        .map(|v| v.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let (u0, v0) = hb.state_at(x, omega, 0.0);
    let u: Vec<f64> = (0..n).map(|d| u0[d] + perturbation[d]).collect();
    let v: Vec<f64> = (0..n).map(|d| v0[d] + perturbation[n + d]).collect();
    let deviation = |s: usize, u: &[f64]| -> f64 {
        u.iter()
            .zip(&orbit[s])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / scale
    };
    let initial = deviation(0, &u);
    let mut per_period = Vec::with_capacity(periods);
    // Integrate period by period so that a departed motion can stop the run.
    let system = system_at(hb, operating);
    let (mut u, mut v) = (u, v);
    for _ in 0..periods {
        let mut worst: f64 = 0.0;
        let (nu, nv) = integrate(&system, omega, &u, &v, 1, steps, |p, s, u, _| {
            if p == 0 {
                worst = worst.max(deviation(s, u));
            }
        });
        per_period.push(if worst.is_finite() {
            worst
        } else {
            f64::INFINITY
        });
        (u, v) = (nu, nv);
        if worst.is_nan() || worst > 10.0 {
            break;
        }
    }
    OrbitDeviation {
        per_period,
        initial,
        steps,
    }
}

/// HB coefficients over the layout of `hb` of one period sampled at `steps` equally spaced phases
/// (`samples[s]` = ū at phase 2πs/steps): the trapezoid rule, exact for harmonics below steps/2.
pub fn fourier_coefficients(hb: &HarmonicBalance<StrutLaw>, samples: &[Vec<f64>]) -> Vec<f64> {
    let n = hb.dofs();
    let steps = samples.len() as f64;
    let coefficients = hb.layout().coefficients();
    let mut x = vec![0.0; n * coefficients.len()];
    for (j, c) in coefficients.iter().enumerate() {
        for (s, u) in samples.iter().enumerate() {
            let phase = TAU * s as f64 / steps;
            let w = match *c {
                Coefficient::Constant => 1.0 / steps,
                Coefficient::Cos(k) => 2.0 / steps * (k as f64 * phase).cos(),
                Coefficient::Sin(k) => 2.0 / steps * (k as f64 * phase).sin(),
            };
            for d in 0..n {
                x[j * n + d] += w * u[d];
            }
        }
    }
    x
}
