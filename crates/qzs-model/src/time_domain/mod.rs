//! Time-domain integration of the equations of motion and frequency sweeps (paper Eq. 17,
//! docs/model.md §9): the check the paper makes of its harmonic-balance curves.
//!
//! The full equations ū'' + 2ζū' + F̄_R(ū) = η F̄_0 cos Ωt̄ of a [`SecondOrderSystem`] (any n, any strut
//! law) are integrated with the classical fourth-order Runge-Kutta scheme at a whole number N of
//! fixed steps per forcing period. N is the larger of [`SweepSettings::min_steps_per_period`] and
//! [`SweepSettings::steps_per_natural_period`] times the fastest rate of the motion over Ω, where the
//! rate is bounded from the largest strut elongation of the previous period (the tangent stiffness
//! there, times λ_max(D JᵀJ), plus damping). Fixed steps make the stroboscopic (once-per-period)
//! state exact in phase and turn the Fourier integrals of the transmitted force into the trapezoid
//! rule over whole periods, which is exact for harmonics below N/2. docs/time-domain.md gives the
//! measured accuracy (4e-6 dB against the linear closed form with the defaults).
//!
//! A [`sweep`] visits the frequencies in order, each starting from the last state of the previous
//! one. At each frequency the transient ends when the stroboscopic state returns to itself after k
//! periods, k = 1 ..= [`SweepSettings::max_subharmonic`], to the relative tolerance
//! [`SweepSettings::settle_tolerance`], or when [`SweepSettings::max_transient_periods`] is reached
//! (reported as [`Settle::PeriodCap`] and [`Status::NotPeriodic`]: quasi-periodic or chaotic motion,
//! or a transient slower than the cap). Then, over a window of whole periods, per DOF i:
//!
//! - T_NS,i = 20 log10( RMS[F̄_T,i] / RMS[η F̄_0,i cos Ωt̄] ) (Eq. 17), F̄_T = 2ζū' + F̄_R(ū);
//! - T₁,i = 20 log10( |F̄_T,i at Ω| / η F̄_0,i ), the fundamental Fourier coefficient (compare Eq. 16).
//!
//! Changes of solution between neighbouring frequencies are found by [`detect_jumps`]: a step whose
//! fundamental transmissibility changes by more than [`SweepSettings::jump_threshold_db`] is
//! re-solved at intermediate frequencies from the state before it, bisecting in ln Ω down to
//! [`SweepSettings::jump_resolution`], and kept only if the change stays in one sub-interval. They
//! are compared with predicted jump frequencies (harmonic-balance folds) by [`match_jumps`].
//! [`sweep_both`] runs the up and down sweeps in parallel.
//!
//! ```no_run
//! use qzs_model::{params::Params, platform::platform, time_domain::*};
//! let system = platform(&Params::paper());
//! let omegas = log_spaced(0.01, 10.0, 200).unwrap();
//! let both = sweep_both(&system, &omegas, &SweepSettings::default(), None).unwrap();
//! for (up, down) in both.up.points.iter().zip(both.down.points.iter().rev()) {
//!     println!("{} {:?} {:?}", up.omega, up.fundamental_db, down.fundamental_db);
//! }
//! ```

mod jumps;

pub use jumps::{
    detect_jumps, match_jumps, Confirmation, Jump, JumpKind, JumpMatch, JumpRule, Refinement,
};

use crate::strut::StrutLaw;
use nalgebra::DMatrix;
use periodic::integrate::{Dynamics, Integrator, Moments};
use periodic::system::SecondOrderSystem;
use serde::{Deserialize, Serialize};

/// Sweep direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Ascending frequencies.
    Up,
    /// Descending frequencies.
    Down,
}

/// Integration, settling and measuring settings of a sweep. [`SweepSettings::default`] is what
/// docs/time-domain.md measures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepSettings {
    /// Fewest RK4 steps per forcing period (≥ 8); resolves the forcing and its harmonics.
    pub min_steps_per_period: usize,
    /// RK4 steps per period of the fastest motion of the system (≥ 8); resolves the natural modes
    /// when they are faster than the forcing.
    pub steps_per_natural_period: usize,
    /// Most steps per forcing period (≥ `min_steps_per_period`): caps the cost of one period.
    pub max_steps_per_period: usize,
    /// Relative tolerance on the stroboscopic state (0 < tol < 1): settled when
    /// ‖s_p − s_{p−k}‖ ≤ tol ‖s_p‖ with s = (ū − ⟨ū⟩, ū'/Ω) sampled once per period, ⟨ū⟩ the mean
    /// of ū over that period. Removing the mean ignores the slow drift of the mean position along
    /// the quasi-zero-stiffness directions, which the odd strut laws feel only to second order.
    pub settle_tolerance: f64,
    /// Fewest transient periods at each frequency (≥ 2).
    pub min_transient_periods: usize,
    /// Most transient periods at each frequency (≥ `min_transient_periods`); reaching it means
    /// [`Status::NotPeriodic`].
    pub max_transient_periods: usize,
    /// Periods measured after a periodic steady state (≥ 1; rounded up to a multiple of k for a
    /// period-k response).
    pub measure_periods: usize,
    /// Periods measured after a non-periodic steady state (≥ 1): the long RMS window.
    pub nonperiodic_window: usize,
    /// Largest k of the period-k return test (≥ 1; 1 tests period-1 only).
    pub max_subharmonic: usize,
    /// A period-k return (k ≥ 2) counts only if the k stroboscopic points are at least this far
    /// apart, relative to ‖s‖ (0 ≤ sep < 1): a slowly converging period-1 orbit that alternates
    /// sides is not taken for a period-2 one.
    pub subharmonic_separation: f64,
    /// Jump threshold in dB (> 0): a step between neighbouring frequencies is a jump candidate
    /// when some DOF's fundamental transmissibility changes by more than this (see
    /// [`detect_jumps`]).
    pub jump_threshold_db: f64,
    /// Resolution of the jump refinement (0 < r < 1): a candidate is bisected in ln Ω until its
    /// interval satisfies |ln(Ω_after/Ω_before)| ≤ r (≈ relative width), and confirmed only if
    /// the change still exceeds `jump_threshold_db` there.
    pub jump_resolution: f64,
    /// State (ū, ū') at the first frequency, 2n values; `None` starts from rest.
    pub initial_state: Option<Vec<f64>>,
}

impl Default for SweepSettings {
    fn default() -> Self {
        SweepSettings {
            min_steps_per_period: 128,
            steps_per_natural_period: 40,
            max_steps_per_period: 1 << 20,
            settle_tolerance: 1e-8,
            min_transient_periods: 2,
            max_transient_periods: 2000,
            measure_periods: 4,
            nonperiodic_window: 200,
            max_subharmonic: 8,
            subharmonic_separation: 1e-4,
            jump_threshold_db: 3.0,
            jump_resolution: 1e-3,
            initial_state: None,
        }
    }
}

/// Why a sweep cannot run, or why it stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// An input outside its allowed range.
    #[error("{field}: {message}")]
    Invalid {
        /// The offending input, e.g. `settings.settle_tolerance` or `frequencies[3]`.
        field: String,
        /// What was wrong and what is allowed.
        message: String,
    },
    /// The state became non-finite: the step was too long for the motion.
    #[error("the state became non-finite at omega = {omega} after {periods} periods with {steps_per_period} steps per period; raise settings.steps_per_natural_period")]
    Diverged {
        /// Frequency Ω.
        omega: f64,
        /// Periods integrated at that frequency.
        periods: usize,
        /// Steps per period in use.
        steps_per_period: usize,
    },
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// The kind of steady state found at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Status {
    /// Period-1: the stroboscopic state returned to itself after one period.
    Periodic,
    /// Period-k (k ≥ 2), e.g. after a period-doubling bifurcation.
    Subharmonic {
        /// k: the response repeats every k forcing periods.
        period: usize,
    },
    /// No period-k return within the cap: quasi-periodic or chaotic (or a transient slower than
    /// the cap).
    NotPeriodic,
}

/// Why the transient phase at one frequency stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Settle {
    /// A period-k return within the tolerance.
    Converged,
    /// `max_transient_periods` reached.
    PeriodCap,
}

/// The steady state at one frequency of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Excitation frequency Ω.
    pub omega: f64,
    /// Periodic, subharmonic or not periodic.
    pub status: Status,
    /// Why the transient phase stopped.
    pub settle: Settle,
    /// Transient periods integrated.
    pub transient_periods: usize,
    /// Periods in the measuring window.
    pub measured_periods: usize,
    /// RK4 steps per period at the end.
    pub steps_per_period: usize,
    /// Last relative stroboscopic change ‖s_p − s_{p−k}‖/‖s_p‖ for the k of the status (k = 1 when
    /// not periodic).
    pub strobe_change: f64,
    /// T_NS per DOF (Eq. 17), dB.
    pub t_ns_db: Vec<f64>,
    /// Fundamental-harmonic transmissibility per DOF, dB (comparable to Eq. 16).
    pub fundamental_db: Vec<f64>,
    /// State (ū, ū') at the end of the window, 2n values: where the next frequency starts.
    pub final_state: Vec<f64>,
}

/// One sweep: the points in sweep order, the jumps seen, and the work done.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// Up or down.
    pub direction: Direction,
    /// The settings used.
    pub settings: SweepSettings,
    /// One point per frequency, in sweep order.
    pub points: Vec<SweepPoint>,
    /// Jumps by [`detect_jumps`] with `settings.jump_threshold_db` and `settings.jump_resolution`.
    pub jumps: Vec<Jump>,
    /// Forcing periods integrated (transients and windows), refinement included.
    pub periods_integrated: u64,
    /// RK4 steps taken, refinement included.
    pub steps_integrated: u64,
    /// Of `periods_integrated`, those spent re-solving jump candidates.
    #[serde(default)]
    pub refinement_periods: u64,
}

/// An up and a down sweep over the same frequencies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BothSweeps {
    /// Ascending.
    pub up: SweepResult,
    /// Descending.
    pub down: SweepResult,
}

/// Progress callback: called after each frequency with the direction and the number of frequencies
/// done in that sweep.
pub type Progress<'a> = &'a (dyn Fn(Direction, usize) + Sync);

/// `points` log-spaced frequencies from `from` to `to` inclusive (0 < from < to, points ≥ 2).
pub fn log_spaced(from: f64, to: f64, points: usize) -> Result<Vec<f64>, SweepError> {
    if !(from.is_finite() && from > 0.0) {
        return Err(invalid(
            "from",
            format!("{from} is not allowed; must be finite and > 0"),
        ));
    }
    if !(to.is_finite() && to > from) {
        return Err(invalid(
            "to",
            format!("{to} is not allowed; must be finite and > from = {from}"),
        ));
    }
    if points < 2 {
        return Err(invalid(
            "points",
            format!("{points} is not allowed; must be >= 2"),
        ));
    }
    let ratio = (to / from).ln() / (points - 1) as f64;
    Ok((0..points)
        .map(|j| {
            if j + 1 == points {
                to
            } else {
                from * (ratio * j as f64).exp()
            }
        })
        .collect())
}

/// Sweeps `frequencies` (strictly ascending for [`Direction::Up`], descending for
/// [`Direction::Down`]), each frequency starting from the last state of the previous one.
pub fn sweep(
    system: &SecondOrderSystem<StrutLaw>,
    frequencies: &[f64],
    direction: Direction,
    settings: &SweepSettings,
    progress: Option<Progress>,
) -> Result<SweepResult, SweepError> {
    validate_system(system)?;
    validate_settings(settings, system.dofs())?;
    validate_frequencies(frequencies, direction)?;
    let dynamics = Dynamics::new(system);
    let start = settings
        .initial_state
        .clone()
        .unwrap_or_else(|| vec![0.0; 2 * dynamics.n]);
    let mut run = Run::new(&dynamics, settings, &start);
    let mut points = Vec::with_capacity(frequencies.len());
    for (done, &omega) in frequencies.iter().enumerate() {
        points.push(run.frequency(omega)?);
        if let Some(report) = progress {
            report(direction, done + 1);
        }
    }
    let (mut refinement_periods, mut refinement_steps) = (0, 0);
    let rule = JumpRule {
        threshold_db: settings.jump_threshold_db,
        resolution: settings.jump_resolution,
    };
    let jumps = detect_jumps(&points, rule, |state, omega| {
        let mut again = Run::new(&dynamics, settings, state);
        let point = again.frequency(omega);
        refinement_periods += again.periods;
        refinement_steps += again.steps;
        point
    })?;
    Ok(SweepResult {
        direction,
        settings: settings.clone(),
        points,
        jumps,
        periods_integrated: run.periods + refinement_periods,
        steps_integrated: run.steps + refinement_steps,
        refinement_periods,
    })
}

/// The up sweep over `frequencies` (strictly ascending) and the down sweep over the same values
/// reversed, run in parallel (rayon::join).
pub fn sweep_both(
    system: &SecondOrderSystem<StrutLaw>,
    frequencies: &[f64],
    settings: &SweepSettings,
    progress: Option<Progress>,
) -> Result<BothSweeps, SweepError> {
    validate_frequencies(frequencies, Direction::Up)?;
    let descending: Vec<f64> = frequencies.iter().rev().copied().collect();
    let (up, down) = rayon::join(
        || sweep(system, frequencies, Direction::Up, settings, progress),
        || sweep(system, &descending, Direction::Down, settings, progress),
    );
    Ok(BothSweeps {
        up: up?,
        down: down?,
    })
}

fn validate_system(system: &SecondOrderSystem<StrutLaw>) -> Result<(), SweepError> {
    let n = system.dofs();
    if n == 0 || system.elements() == 0 {
        return Err(invalid(
            "system.elongation",
            "must have at least one strut and one DOF",
        ));
    }
    let lengths = [("system.zeta", system.zeta.len())];
    for (field, len) in lengths {
        if len != n {
            return Err(invalid(
                field,
                format!("has {len} entries; must have one per DOF ({n})"),
            ));
        }
    }
    if let Some(k) = system.elongation.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!("system.elongation[{k}]"), "must be finite"));
    }
    if !(system.eta.is_finite() && system.eta > 0.0) {
        return Err(invalid(
            "system.eta",
            format!("{} is not allowed; must be finite and > 0", system.eta),
        ));
    }
    let scaling = system.scaling.matrix();
    let definite = |l: DMatrix<f64>| l.diagonal().iter().all(|v| v.is_finite() && *v > 0.0);
    if scaling.shape() != (n, n) || !system.scaling.root().is_some_and(definite) {
        return Err(invalid(
            "system.scaling",
            format!("must be {n} × {n} (one per DOF), finite and positive definite"),
        ));
    }
    for d in 0..n {
        let z = system.zeta[d];
        if !(z.is_finite() && z >= 0.0) {
            return Err(invalid(
                format!("system.zeta[{d}]"),
                format!("{z} is not allowed; must be finite and >= 0"),
            ));
        }
    }
    for (t, term) in system.forcing.terms.iter().enumerate() {
        if term.per_eta.len() != n {
            return Err(invalid(
                format!("system.forcing.terms[{t}]"),
                format!(
                    "has {} entries; must have one per DOF ({n})",
                    term.per_eta.len()
                ),
            ));
        }
        if let Some(d) = term.per_eta.iter().position(|f| !f.is_finite()) {
            return Err(invalid(
                format!("system.forcing.terms[{t}][{d}]"),
                format!("{} is not allowed; must be finite", term.per_eta[d]),
            ));
        }
    }
    // Eq. 17 divides by the cos Ωt̄ forcing: an unforced DOF is referred to the largest
    // (transmissibility::references), so one DOF at least must be forced.
    if system.excitation().iter().all(|f| *f == 0.0) {
        return Err(invalid(
            "system.forcing",
            "no cos Ωt forcing; at least one DOF must be forced by cos Ωt (Eq. 17 divides by it)",
        ));
    }
    Ok(())
}

fn at_least(field: &str, value: usize, least: usize, what: &str) -> Result<(), SweepError> {
    if value >= least {
        Ok(())
    } else {
        Err(invalid(
            format!("settings.{field}"),
            format!("{value} is not allowed; must be >= {least}{what}"),
        ))
    }
}

fn validate_settings(s: &SweepSettings, n: usize) -> Result<(), SweepError> {
    at_least("min_steps_per_period", s.min_steps_per_period, 8, "")?;
    at_least(
        "steps_per_natural_period",
        s.steps_per_natural_period,
        8,
        "",
    )?;
    at_least(
        "max_steps_per_period",
        s.max_steps_per_period,
        s.min_steps_per_period,
        " (min_steps_per_period)",
    )?;
    at_least(
        "min_transient_periods",
        s.min_transient_periods,
        2,
        " (a period-1 return needs two periods)",
    )?;
    at_least(
        "max_transient_periods",
        s.max_transient_periods,
        s.min_transient_periods,
        " (min_transient_periods)",
    )?;
    at_least("measure_periods", s.measure_periods, 1, "")?;
    at_least("nonperiodic_window", s.nonperiodic_window, 1, "")?;
    at_least("max_subharmonic", s.max_subharmonic, 1, "")?;
    let tol = s.settle_tolerance;
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        return Err(invalid(
            "settings.settle_tolerance",
            format!("{tol} is not allowed; must be in (0, 1)"),
        ));
    }
    let sep = s.subharmonic_separation;
    if !(sep.is_finite() && (0.0..1.0).contains(&sep)) {
        return Err(invalid(
            "settings.subharmonic_separation",
            format!("{sep} is not allowed; must be in [0, 1)"),
        ));
    }
    let jump = s.jump_threshold_db;
    if !(jump.is_finite() && jump > 0.0) {
        return Err(invalid(
            "settings.jump_threshold_db",
            format!("{jump} is not allowed; must be finite and > 0"),
        ));
    }
    let resolution = s.jump_resolution;
    if !(resolution.is_finite() && resolution > 0.0 && resolution < 1.0) {
        return Err(invalid(
            "settings.jump_resolution",
            format!("{resolution} is not allowed; must be in (0, 1)"),
        ));
    }
    if let Some(state) = &s.initial_state {
        if state.len() != 2 * n {
            return Err(invalid(
                "settings.initial_state",
                format!("has {} values; must have 2n = {}", state.len(), 2 * n),
            ));
        }
        if let Some(k) = state.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                format!("settings.initial_state[{k}]"),
                "must be finite",
            ));
        }
    }
    Ok(())
}

fn validate_frequencies(frequencies: &[f64], direction: Direction) -> Result<(), SweepError> {
    if frequencies.is_empty() {
        return Err(invalid(
            "frequencies",
            "is empty; give at least one frequency",
        ));
    }
    for (k, &omega) in frequencies.iter().enumerate() {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(invalid(
                format!("frequencies[{k}]"),
                format!("{omega} is not allowed; must be finite and > 0"),
            ));
        }
        if k > 0 {
            let previous = frequencies[k - 1];
            let ordered = match direction {
                Direction::Up => omega > previous,
                Direction::Down => omega < previous,
            };
            if !ordered {
                let order = if direction == Direction::Up {
                    "ascending"
                } else {
                    "descending"
                };
                return Err(invalid(format!("frequencies[{k}]"), format!("{omega} after {previous}: a {direction:?} sweep needs strictly {order} frequencies")));
            }
        }
    }
    Ok(())
}

/// The state carried from frequency to frequency, and the reused buffers.
struct Run<'a> {
    dynamics: &'a Dynamics<StrutLaw>,
    settings: &'a SweepSettings,
    integrator: Integrator,
    /// Largest strut elongation over the last period: sets the step of the next.
    delta_max: f64,
    /// Stroboscopic states s = (ū − ⟨ū⟩, ū'/Ω), newest last; max_subharmonic + 1 kept.
    history: Vec<Vec<f64>>,
    moments: Moments,
    periods: u64,
    steps: u64,
}

impl<'a> Run<'a> {
    /// A run starting from `state` (ū, ū'), 2n values: rest or `settings.initial_state` for a
    /// sweep, a settled point's `final_state` when refining a jump.
    fn new(dynamics: &'a Dynamics<StrutLaw>, settings: &'a SweepSettings, state: &[f64]) -> Self {
        let n = dynamics.n;
        let integrator = Integrator::new(dynamics, &state[..n], &state[n..]);
        let start_delta = Self::elongation_bound(dynamics, &state[..n]);
        Run {
            dynamics,
            settings,
            integrator,
            delta_max: start_delta,
            history: (0..settings.max_subharmonic + 1)
                .map(|_| vec![0.0; 2 * n])
                .collect(),
            moments: Moments::new(n),
            periods: 0,
            steps: 0,
        }
    }

    /// Elongation bound for the first period: the larger of the initial |J ū|∞ and 1 (the magnet
    /// radius, the scale of the strut law), so that the first step is short enough.
    fn elongation_bound(dynamics: &Dynamics<StrutLaw>, u: &[f64]) -> f64 {
        let mut forces = vec![0.0; dynamics.elements()];
        dynamics.element_forces(u, &mut forces).max(1.0)
    }

    /// Steps per period for Ω from the last period's elongations (see the module doc).
    fn choose_steps(&mut self, omega: f64) {
        let s = self.settings;
        let rate = self.dynamics.rate_bound(self.delta_max);
        let wanted = (s.steps_per_natural_period as f64 * rate / omega).ceil();
        let needed =
            (wanted.min(s.max_steps_per_period as f64) as usize).max(s.min_steps_per_period);
        let current = self.integrator.steps();
        if needed > current || (needed as f64) < 0.7 * current as f64 {
            self.integrator.set_steps(needed.div_ceil(8) * 8);
        }
    }

    /// Integrates one period at Ω (adding moments when measuring); errors on a non-finite state.
    fn period(&mut self, omega: f64, measure: bool, periods_here: usize) -> Result<(), SweepError> {
        self.choose_steps(omega);
        let moments = if measure {
            Some(&mut self.moments)
        } else {
            None
        };
        self.delta_max = self.integrator.period(self.dynamics, omega, moments);
        self.periods += 1;
        self.steps += self.integrator.steps() as u64;
        if self
            .integrator
            .u()
            .iter()
            .chain(self.integrator.v())
            .all(|x| x.is_finite())
        {
            Ok(())
        } else {
            Err(SweepError::Diverged {
                omega,
                periods: periods_here,
                steps_per_period: self.integrator.steps(),
            })
        }
    }

    /// Pushes the stroboscopic state s = (ū − ⟨ū⟩, ū'/Ω) into the history ring (newest last), with
    /// ⟨ū⟩ the mean of ū over the period just integrated.
    fn record_strobe(&mut self, omega: f64) {
        self.history.rotate_left(1);
        let n = self.dynamics.n;
        let newest = self
            .history
            .last_mut()
            .expect("history holds at least one state");
        for ((s, u), mean) in newest[..n]
            .iter_mut()
            .zip(self.integrator.u())
            .zip(&self.integrator.mean_u)
        {
            *s = u - mean;
        }
        for (s, v) in newest[n..].iter_mut().zip(self.integrator.v()) {
            *s = v / omega;
        }
    }

    /// ‖s_p − s_{p−k}‖ / ‖s_p‖ for the newest state s_p (k < number of states recorded).
    fn strobe_change(&self, k: usize) -> f64 {
        let newest = &self.history[self.history.len() - 1];
        let older = &self.history[self.history.len() - 1 - k];
        let distance: f64 = newest
            .iter()
            .zip(older)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        let norm: f64 = newest.iter().map(|a| a * a).sum::<f64>().sqrt();
        distance / norm.max(f64::MIN_POSITIVE)
    }

    /// The smallest k ≤ max_subharmonic (k ≤ periods recorded) with a period-k return, if any;
    /// for k ≥ 2 the k points must be `subharmonic_separation` apart (no shorter period).
    fn period_return(&self, recorded: usize) -> Option<(usize, f64)> {
        let s = self.settings;
        let most = s.max_subharmonic.min(recorded.saturating_sub(1));
        (1..=most).find_map(|k| {
            let change = self.strobe_change(k);
            let separated = (1..k).all(|i| self.strobe_change(i) >= s.subharmonic_separation);
            (change <= s.settle_tolerance && separated).then_some((k, change))
        })
    }

    /// Transient, classification and measurement at one frequency.
    fn frequency(&mut self, omega: f64) -> Result<SweepPoint, SweepError> {
        let s = self.settings;
        let mut found = None;
        let mut transient = 0;
        while transient < s.max_transient_periods {
            self.period(omega, false, transient)?;
            transient += 1;
            self.record_strobe(omega);
            if transient >= s.min_transient_periods {
                found = self.period_return(transient);
                if found.is_some() {
                    break;
                }
            }
        }
        let (status, settle, strobe_change, window) = match found {
            Some((1, change)) => (
                Status::Periodic,
                Settle::Converged,
                change,
                s.measure_periods,
            ),
            Some((k, change)) => (
                Status::Subharmonic { period: k },
                Settle::Converged,
                change,
                s.measure_periods.div_ceil(k) * k,
            ),
            None => (
                Status::NotPeriodic,
                Settle::PeriodCap,
                self.strobe_change(1),
                s.nonperiodic_window,
            ),
        };
        self.moments.clear();
        for measured in 0..window {
            self.period(omega, true, transient + measured)?;
        }
        Ok(self.point(omega, status, settle, transient, strobe_change))
    }

    /// T_NS (Eq. 17) and the fundamental transmissibility from the window's moments.
    fn point(
        &self,
        omega: f64,
        status: Status,
        settle: Settle,
        transient: usize,
        strobe_change: f64,
    ) -> SweepPoint {
        let m = &self.moments;
        let periods = m.periods as f64;
        // A DOF without forcing is referred to the largest forcing (as the balance's T).
        let references = crate::transmissibility::references(&self.dynamics.excitation(omega));
        let excitation = references.iter().map(|f| f.abs());
        let (t_ns_db, fundamental_db) = excitation
            .enumerate()
            .map(|(d, f0)| {
                let rms = (m.square[d] / periods).sqrt();
                let first = 2.0 * (m.cos[d] / periods).hypot(m.sin[d] / periods);
                (
                    20.0 * (rms * std::f64::consts::SQRT_2 / f0).log10(),
                    20.0 * (first / f0).log10(),
                )
            })
            .unzip();
        SweepPoint {
            omega,
            status,
            settle,
            transient_periods: transient,
            measured_periods: m.periods,
            steps_per_period: self.integrator.steps(),
            strobe_change,
            t_ns_db,
            fundamental_db,
            final_state: self
                .integrator
                .u()
                .iter()
                .chain(self.integrator.v())
                .copied()
                .collect(),
        }
    }
}
