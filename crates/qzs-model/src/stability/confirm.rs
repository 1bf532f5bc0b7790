//! A balance orbit confirmed as a true periodic orbit: the project's shooting
//! ([`periodic::shooting::Shooting`], Newton on the RK4 period map x₀ ↦ Φ_Ω(x₀) over one forcing
//! period) from the balance orbit's state (ū, ū') at t̄ = 0, and the multipliers of the
//! converged orbit, the eigenvalues of Φ' (the Jacobian of the period map, by central differences
//! as the shooting forms it) counted outside the unit circle.
//!
//! The residual is relative: ‖Φ(x₀) − x₀‖₂ / max(max|x₀|, 1e-12). Newton must also land on the
//! balance's orbit, not on another one at the same Ω: within `same_orbit` of the balance state
//! (relative, ∞-norm; coexisting orbits differ by O(1)).

use super::time_check::{steps_per_period, system_at};
use crate::strut::StrutLaw;
use continuation::{DenseLu, IterStatus, NewtonOptions, ResidualNorm};
use periodic::balance::HarmonicBalance;
use periodic::shooting::Shooting;

/// Tolerances of [`shoot`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingSettings {
    /// Converged when the relative period-map residual is at most this. Default 1e-10.
    pub tolerance: f64,
    /// Most Newton updates. Default 12.
    pub max_iter: usize,
    /// A multiplier counts as unstable when |μ| > 1 + this. Default 1e-6.
    pub unit_margin: f64,
    /// Largest relative distance of the shot state from the balance's: the same orbit.
    /// Default 1e-2.
    pub same_orbit: f64,
    /// Diverged when the residual exceeds this factor times the first one. Default 10.
    pub divergence_factor: f64,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iter: 12,
            unit_margin: 1e-6,
            same_orbit: 1e-2,
            divergence_factor: 10.0,
        }
    }
}

/// How shooting from one balance point ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shot {
    /// The frequency.
    pub omega: f64,
    /// Why Newton stopped.
    pub status: ShotStatus,
    /// The relative period-map residual at the last iterate.
    pub residual: f64,
    /// Newton updates made.
    pub iterations: usize,
    /// Relative distance of the last iterate from the balance state at t̄ = 0.
    pub distance: f64,
    /// Multipliers outside the unit circle, when converged (and the eigensolver succeeded).
    pub unstable: Option<usize>,
}

/// Why shooting's Newton stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShotStatus {
    /// Residual within the tolerance.
    Converged,
    /// The update budget was spent.
    MaxIterations,
    /// The Jacobian was singular.
    Singular,
    /// The residual became non-finite or grew past `divergence_factor` times the first one.
    Diverged,
}

impl ShotStatus {
    /// The JSON name: `converged`, `max_iterations`, `singular` or `diverged`.
    pub fn name(self) -> &'static str {
        match self {
            ShotStatus::Converged => "converged",
            ShotStatus::MaxIterations => "max_iterations",
            ShotStatus::Singular => "singular",
            ShotStatus::Diverged => "diverged",
        }
    }
}

impl From<IterStatus> for ShotStatus {
    /// The Newton's status (no stall rule is set, so a stall cannot occur; it would count as
    /// out of iterations).
    fn from(status: IterStatus) -> Self {
        match status {
            IterStatus::Converged | IterStatus::RoundOff => ShotStatus::Converged,
            IterStatus::MaxIterations | IterStatus::Stalled => ShotStatus::MaxIterations,
            IterStatus::Singular => ShotStatus::Singular,
            IterStatus::Diverged => ShotStatus::Diverged,
        }
    }
}

impl Shot {
    /// Converged, and to the balance's orbit.
    pub fn confirms(&self, settings: &ShootingSettings) -> bool {
        self.status == ShotStatus::Converged && self.distance <= settings.same_orbit
    }
}

/// ∞-norm of `v`.
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// Shoots the exact periodic orbit from the balance point `x` at Ω (module documentation), with
/// the RK4 steps per period of [`steps_per_period`], by [`Shooting::converge`]: the residual
/// ‖Φ(x₀) − x₀‖₂ / max(max|x₀|, 1e-12) to `settings.tolerance`.
pub fn shoot(
    hb: &HarmonicBalance<StrutLaw>,
    x: &[f64],
    omega: f64,
    settings: &ShootingSettings,
) -> Shot {
    let op = hb.operating_at(omega);
    let shooting = Shooting::new(&system_at(hb, &op), steps_per_period(hb, x, &op));
    let (u, v) = hb.state_at(x, omega, 0.0);
    let balance: Vec<f64> = u.into_iter().chain(v).collect();
    let m = balance.len();
    let options = NewtonOptions {
        max_iter: settings.max_iter,
        residual_tol: settings.tolerance,
        step_tol: f64::INFINITY,
        divergence_factor: settings.divergence_factor,
        divergence_floor: 0.0,
        stall: None,
        accept: None,
        evaluate_last: true,
        norm: ResidualNorm::Relative { floor: 1e-12 },
    };
    let (mut x0, mut lu) = (balance.clone(), DenseLu::new(m));
    let report = shooting.converge(&mut x0, omega, &options, &mut lu);
    let status = ShotStatus::from(report.status);
    // At a converged orbit the period map's Jacobian Φ' = (Φ' − I) + I, from the last
    // evaluation (faer's real eigensolver, which reports a failure rather than iterating on).
    let unstable = (status == ShotStatus::Converged).then(|| {
        let jacobian = lu.matrix_mut();
        let monodromy =
            faer::Mat::<f64>::from_fn(m, m, |a, b| jacobian[(a, b)] + f64::from(u8::from(a == b)));
        monodromy.eigenvalues().ok().map(|values| {
            values
                .iter()
                .filter(|mu| mu.norm() > 1.0 + settings.unit_margin)
                .count()
        })
    });
    Shot {
        omega,
        status,
        residual: report.residual_norm,
        iterations: report.iterations,
        distance: x0
            .iter()
            .zip(&balance)
            .fold(0.0_f64, |d, (a, b)| d.max((a - b).abs()))
            / max_abs(&balance).max(1e-12),
        unstable: unstable.flatten(),
    }
}
