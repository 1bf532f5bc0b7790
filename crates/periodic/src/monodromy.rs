//! Floquet multipliers of a harmonic-balance orbit from its monodromy matrix: the engine's
//! [`FloquetProvider`] ([`Monodromy`]), and an independent check of Hill's method.
//!
//! The periodic orbit ū_p(t̄) = Σ_j U_j e_j(Ωt̄) is rebuilt from its HB coefficients, and the
//! variational equations z' = A(t̄) z, z = (y, y'), A = [0 I; −K(t̄) −(2ζ + C̄)],
//! K = K̄ + ∂F̄_R/∂ū(ū_p(t̄)) (the balance's kinematics, small or exact, and the polynomial DOF
//! force; K̄, C̄ the linear part),
//! are integrated from Φ(0) = I with the fixed-step RK4 ([`Rk4`]) in their second-order form:
//! with Φ = [Y; Y'], Y (n × 2n) obeys Y'' = −K(t̄) Y − (2ζ + C̄) Y' from Y(0) = [I 0],
//! Y'(0) = [0 I]. The 2n eigenvalues of Φ(T),
//! T = 2π/Ω, are the Floquet multipliers. The RK4 nodes sit at the phases θ = Ωt̄ = πj/N
//! (N steps per period, j half steps), whatever Ω.
//!
//! Half-wave symmetry: for an odd orbit (every even-order coefficient of every elongation zero, to
//! 1e-12 of the largest, so δ(t̄ + T/2) = −δ(t̄); any odd-only layout, and an even layout on its
//! symmetric branch) with small kinematics, K(t̄ + T/2) = K(t̄) whenever every slope f_i' is even
//! at the elongations the orbit passes, and then Φ(T) = Φ(T/2)² exactly: the multipliers are the
//! squares of the eigenvalues of Φ(T/2), half the integration. [`Monodromy::floquet`] checks the
//! evenness at every node of the first half period (f_i'(−δ_i) = f_i'(δ_i) to 1e-12 of the node's
//! largest slope) and otherwise integrates on to T.
//!
//! Accuracy ([`Monodromy::analyse`]): the RK4 error of ln|μ| is O(h⁴). N starts from an
//! a-priori model of that error, e(N) ≈ C (ρT)⁵/N⁴ with ρ = ζ + √(ζ² + ω²), ω² = max ‖S(θ)‖_∞
//! over 2H + 2 phases (the first H + 1 for an odd orbit whose slopes are even there: θ + π
//! repeats θ), S = D^{-½} K D^{½} for a diagonal D, S = K for a full one (similar to K, so
//! ‖S‖_∞ bounds its eigenvalues; for K = D·(symmetric) and a diagonal D S is symmetric, and its
//! row sums are within ~1.2× of λ_max on the hexapod, where those of K itself are 2.4× above),
//! the rate of the fastest linearised motion (C̄'s row sums join ζ as C's do), and
//! C = [`RK4_CONSTANT`] (measured, docs/stability.md), and never below [`ASYMPTOTIC`]·ρT
//! (hρ ≤ 1/4) or [`MIN_STEPS`]. The error of each multiplier is then estimated by Richardson
//! from N and N/r steps (r = 2 at first; the N/2 map reads K from the N map's record of its
//! nodes, every other one of which it steps on),
//! e_i = |ln|λ_i^N| − ln|λ_i^{N/r}||/(r⁴ − 1), λ_i^{N/r} the eigenvalue of the coarser map nearest
//! λ_i^N. Where the O(h⁴) term leads on both maps, the coarser one too at hρ ≤ 1/4
//! (N/r ≥ [`ASYMPTOTIC`]·ρT: every refined pair, and a first pair whose N the error model set),
//! the multiplier reported is the extrapolated one, ln|μ_i| = ln|λ_i^N| ±e_i (towards the limit;
//! its argument λ_i^N's): closer to the converged value, which locating a change needs. On a
//! first pair at the bound (N = 4ρT, the N/2 map at hρ = 1/2) the N map's eigenvalues are
//! reported: there det Φ, whose exact value Liouville's formula gives, fell 18× to 1729× from
//! N/2 to N on the hexapod's H = 17 branch, not 16×; the extrapolation would overshoot by
//! several times its own size, and e_i overestimates the N map's error. Each e_i must meet its
//! requirement: the target
//! ([`Monodromy::with_target`], times |ln|μ_i|| beyond 1), [`RELATIVE`]·|ln|μ_i|| nearer the unit
//! circle, but not below the floor ([`Monodromy::with_floor`]): far from the circle only the
//! label matters, near it the location of a stability change does (the locator's trial points
//! are all near it). Otherwise N grows by the factor the O(h⁴) law asks for, times 1.2, at least
//! 2 and at most 16, with the previous map as the coarser one, at most [`MAX_REFINEMENTS`] times.
//! The uncertainty handed to the engine is τ_i = safety·(e_i + r_i), r_i = 2M·ε·‖Φ‖_F/|λ_i| the
//! rounding of the eigenvalue (M = 2n, κ = 1 assumed: an ill-conditioned eigenvalue shows in
//! e_i, a perturbation 1e6 times larger); both doubled for a squared half-period eigenvalue.
//!
//! Laws that depend on the elongation rate ([`ForceLaw::depends_on_rate`]: nonlinear or
//! non-diagonal damping) add a periodic damping matrix C(θ) = Σ_i ∂f_i/∂δ̇_i D J_i J_iᵀ at
//! δ̇_i(θ) = Ω dδ_i/dθ: Y'' = −K(θ) Y − (2ζ + C(θ)) Y'; its norm joins the rate ρ, and the
//! half-wave symmetry needs both slopes even (f odd in (δ, δ̇)). Small kinematics only.

use crate::balance::{Dynamic, Fixed, HarmonicBalance, Operating, Width};
use crate::elongation::{restoring, ElementBuffers, Kinematics};
use crate::integrate::{Acceleration, Node, Rk4};
use crate::law::ForceLaw;
use crate::layout::Coefficient;
use crate::system::Scaling;
use continuation::{Floquet, FloquetProvider};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Mat, Par};
use nalgebra::DMatrix;
use std::f64::consts::{PI, TAU};
use std::sync::Mutex;

/// C of the a-priori RK4 error model e(N) ≈ C (ρT)⁵/N⁴ of ln|μ| (measured; docs/stability.md).
pub const RK4_CONSTANT: f64 = 3e-4;

/// Most refinements of N after the a-priori choice.
pub const MAX_REFINEMENTS: usize = 3;

/// Near the unit circle a multiplier's error must stay below this fraction of |ln|μ||.
pub const RELATIVE: f64 = 1e-2;

/// Fewest RK4 steps per period.
pub const MIN_STEPS: usize = 32;

/// The most bytes the record of the first period map may take (K, and C for a rate law, at each
/// of its 2N + 1 nodes): the cap on the a-priori RK4 steps per period N. An orbit that needs more
/// (a stiff one, e.g. regularised friction with a tiny ε) is reported
/// [`MonodromyResult::stiff`] instead of being integrated.
pub const MAX_RECORD_BYTES: usize = 1 << 30;

/// Fewest RK4 steps per period per unit of ρT: hρ ≤ 1/4 on the finer map, where the O(h⁴) term
/// leads, and 1/2 on the coarser (at hρ ≈ 0.6 the error of the linear oscillator was seen to
/// change sign between N/2 and N, and Richardson to underestimate it 15 times). A pair is
/// extrapolated only when the coarser map, too, keeps hρ ≤ 1/4 (module documentation).
pub const ASYMPTOTIC: f64 = 4.0;

/// The rate ρ of `orbit`, its a-priori RK4 steps per period N (the error model at `target`, at
/// least [`ASYMPTOTIC`]·ρT and [`MIN_STEPS`]) and whether their record would pass
/// [`MAX_RECORD_BYTES`].
fn a_priori<L: ForceLaw>(
    orbit: &Orbit<'_, L>,
    run: &mut Propagation,
    operating: &Operating,
    target: f64,
) -> (f64, usize, bool) {
    let rate = orbit.rate(&mut run.rhs.k);
    let period = TAU / operating.omega;
    let model = (RK4_CONSTANT * (rate * period).powi(5) / target).powf(0.25);
    let steps = (model.max(ASYMPTOTIC * rate * period).ceil() as usize)
        .max(MIN_STEPS)
        .next_multiple_of(4);
    let node_bytes = std::mem::size_of::<f64>() * run.rhs.stride(orbit.rate);
    let stiff = (2 * steps + 1).saturating_mul(node_bytes) > MAX_RECORD_BYTES;
    (rate, steps, stiff)
}

/// Floquet multipliers of the orbits of one harmonic balance by the monodromy matrix.
#[derive(Debug, Clone)]
pub struct Monodromy<L> {
    hb: HarmonicBalance<L>,
    shared: Shared,
    target: f64,
    floor: f64,
    safety: f64,
    pool: Pool,
}

/// The buffers of finished evaluations, taken by the next ones (as many as evaluate at once):
/// no allocation of RK4 and K buffers per evaluation. Every evaluation restarts what it takes.
#[derive(Default)]
struct Pool(Mutex<Vec<Propagation>>);

impl Pool {
    fn take(&self) -> Option<Propagation> {
        self.0.lock().ok()?.pop()
    }

    fn put(&self, run: Propagation) {
        if let Ok(mut runs) = self.0.lock() {
            runs.push(run);
        }
    }
}

/// A clone starts with no buffers.
impl Clone for Pool {
    fn clone(&self) -> Self {
        Pool::default()
    }
}

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Pool")
    }
}

/// The multipliers of one orbit and how they were obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct MonodromyResult {
    /// The 2n multipliers μ_i (re, im), their moduli extrapolated where `extrapolated`
    /// (module documentation).
    pub multipliers: Vec<(f64, f64)>,
    /// Richardson estimate e_i of the RK4 error of the N-step map's ln|μ_i| (N against the last
    /// coarser N); an extrapolated ln|μ_i| lies e_i from it.
    pub discretisation: Vec<f64>,
    /// Rounding term r_i = 2M·ε·‖Φ‖_F/|λ_i| of ln|μ_i| (M = 2n; doubled for the squared
    /// half-period eigenvalue λ_i).
    pub rounding: Vec<f64>,
    /// RK4 steps per period N.
    pub steps: usize,
    /// The orbit needs more RK4 steps per period than [`MAX_RECORD_BYTES`] allows (N is that
    /// number): no map was computed, the multipliers are NaN and their errors infinite.
    pub stiff: bool,
    /// Whether Φ(T) = Φ(T/2)² was used (half-wave symmetry held at every node).
    pub half_wave: bool,
    /// Whether the moduli are Richardson-extrapolated (both maps at hρ ≤ 1/4), or the N-step
    /// map's own.
    pub extrapolated: bool,
    /// Period T = 2π/Ω.
    pub period: f64,
    /// The rate ρ of the fastest linearised motion the a-priori choice of N used.
    pub rate: f64,
}

impl<L: ForceLaw> Monodromy<L> {
    /// The monodromy provider for the orbits of `hb`: target 1e-3 on the RK4 error of ln|μ|,
    /// floor 3e-7 near the unit circle, safety factor 10 on the uncertainty (module
    /// documentation; the Richardson estimate was found up to 5 times below the error where the
    /// O(h⁴) term is small).
    pub fn new(hb: &HarmonicBalance<L>) -> Self {
        Monodromy {
            hb: hb.clone(),
            shared: Shared::new(hb),
            pool: Pool::default(),
            target: 1e-3,
            floor: 3e-7,
            safety: 10.0,
        }
    }

    /// The same with another target (> 0) on the RK4 error of ln|μ|.
    pub fn with_target(mut self, target: f64) -> Self {
        self.target = target;
        self
    }

    /// The same with another floor (> 0) on the error required near the unit circle.
    pub fn with_floor(mut self, floor: f64) -> Self {
        self.floor = floor;
        self
    }

    /// The same with another safety factor on the uncertainty.
    pub fn with_safety(mut self, safety: f64) -> Self {
        self.safety = safety;
        self
    }

    /// The target on the RK4 error of ln|μ|.
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The floor of the error required near the unit circle.
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// The safety factor on the uncertainty.
    pub fn safety(&self) -> f64 {
        self.safety
    }

    /// The balance whose orbits this provider analyses.
    pub fn balance(&self) -> &HarmonicBalance<L> {
        &self.hb
    }

    /// Φ(T), the monodromy matrix (2n × 2n, state (y, y')) of the HB solution `x` at `operating`
    /// (its Ω, ζ override and, for a law with a γ, γ), integrated over the whole period by `steps`
    /// RK4 steps (no half-wave shortcut: a check).
    pub fn matrix(&self, x: &[f64], operating: &Operating, steps: usize) -> DMatrix<f64> {
        let orbit = Orbit::new(&self.hb, &self.shared, x, operating);
        let mut run = Propagation::new(&orbit, steps);
        run.span(&orbit, 0, steps);
        run.phi()
    }

    /// The multipliers (re, im) of the HB solution `x`: eigenvalues of [`Monodromy::matrix`].
    pub fn multipliers(&self, x: &[f64], operating: &Operating, steps: usize) -> Vec<(f64, f64)> {
        eigenvalues(&self.matrix(x, operating, steps))
    }

    /// The multipliers of the HB solution `x` at `operating` with their error estimates, N chosen
    /// as the module documentation says.
    pub fn analyse(&self, x: &[f64], operating: &Operating) -> MonodromyResult {
        self.analyse_to(x, operating, self.target)
    }

    /// [`Monodromy::analyse`] with another target on the error of ln|μ| (the floor unchanged).
    pub fn analyse_to(&self, x: &[f64], operating: &Operating, target: f64) -> MonodromyResult {
        let orbit = Orbit::new(&self.hb, &self.shared, x, operating);
        // One propagation (its buffers) for the rate and every map of this orbit.
        let mut run = match self.pool.take() {
            Some(mut run) => {
                run.restart(&orbit, MIN_STEPS);
                run
            }
            None => Propagation::new(&orbit, MIN_STEPS),
        };
        let result = self.analyse_with(&orbit, &mut run, operating, target);
        self.pool.put(run);
        result
    }

    /// Whether the orbit at rest (ū = 0) at `operating` is too stiff to integrate: its a-priori
    /// N (module documentation, from the linear part and the elements' slopes at rest) would make
    /// the record pass [`MAX_RECORD_BYTES`]. Known before any orbit is solved.
    pub fn stiff_at_rest(&self, operating: &Operating) -> bool {
        let rest = vec![0.0; self.hb.dofs() * self.hb.layout().len()];
        let orbit = Orbit::new(&self.hb, &self.shared, &rest, operating);
        let mut run = Propagation::new(&orbit, MIN_STEPS);
        a_priori(&orbit, &mut run, operating, self.target).2
    }

    /// [`Monodromy::analyse_to`] of `orbit` with the buffers of `run`.
    fn analyse_with(
        &self,
        orbit: &Orbit<'_, L>,
        run: &mut Propagation,
        operating: &Operating,
        target: f64,
    ) -> MonodromyResult {
        let (rate, mut steps, stiff) = a_priori(orbit, run, operating, target);
        let period = TAU / operating.omega;
        if stiff {
            let m = 2 * self.hb.dofs();
            return MonodromyResult {
                multipliers: vec![(f64::NAN, f64::NAN); m],
                discretisation: vec![f64::INFINITY; m],
                rounding: vec![f64::INFINITY; m],
                steps,
                stiff: true,
                half_wave: false,
                extrapolated: false,
                period,
                rate,
            };
        }
        // The first pair: N steps, recording K at their nodes, then N/2 steps, whose nodes are
        // every other one of those, from the record.
        let (mut fine, mut half_wave) = orbit.period_map(run, steps, true, Record::Write);
        let coarse = orbit.period_map(run, steps / 2, half_wave, Record::Read).0;
        let mut coarse_values = eigenvalues(&coarse);
        let mut ratio = 2.0;
        let mut refinements = 0;
        loop {
            let values = eigenvalues(&fine);
            // Extrapolated only where the coarser map, too, takes the O(h⁴) regime's steps.
            let asymptotic = steps as f64 / ratio >= ASYMPTOTIC * rate * period;
            let (multipliers, discretisation, rounding) = richardson(
                &fine,
                half_wave,
                &values,
                &coarse_values,
                (ratio, asymptotic),
            );
            // The largest factor by which an error exceeds its requirement.
            let excess = multipliers
                .iter()
                .zip(&discretisation)
                .map(|(mu, e)| e / self.required(mu.0.hypot(mu.1).ln(), target))
                .fold(0.0, f64::max);
            if excess <= 1.0 || refinements == MAX_REFINEMENTS {
                return MonodromyResult {
                    multipliers,
                    discretisation,
                    rounding,
                    steps,
                    stiff: false,
                    half_wave,
                    extrapolated: asymptotic,
                    period,
                    rate,
                };
            }
            // e ∝ N⁻⁴: the N that meets every requirement, with 20 % to spare, 2N to 16N.
            let next = (steps as f64 * 1.2 * excess.powf(0.25)).ceil() as usize;
            let next = next.clamp(2 * steps, 16 * steps).next_multiple_of(4);
            ratio = next as f64 / steps as f64;
            refinements += 1;
            steps = next;
            coarse_values = values;
            let (map, symmetric) = orbit.period_map(run, steps, half_wave, Record::Off);
            if symmetric != half_wave {
                // The symmetry failed at a node only the finer grid has: both over the period.
                let coarser = (steps as f64 / ratio).round() as usize;
                let full = orbit.period_map(run, coarser, false, Record::Off).0;
                coarse_values = eigenvalues(&full);
                half_wave = false;
            }
            fine = map;
        }
    }

    /// The error a multiplier with ln|μ| = `log` must meet: `target` (times |ln|μ|| beyond 1),
    /// [`RELATIVE`]·|ln|μ|| nearer the unit circle, but not below the floor (or the target, if
    /// that is lower).
    fn required(&self, log: f64, target: f64) -> f64 {
        (RELATIVE * log.abs())
            .min(target * log.abs().max(1.0))
            .max(self.floor.min(target))
    }

    /// The engine's Floquet data of the solution `x` at `operating`: multipliers, exponents
    /// s_i = ln μ_i / T (principal logarithm) and the uncertainties τ_i = safety·(e_i + r_i).
    pub fn floquet(&self, x: &[f64], operating: &Operating) -> Floquet {
        self.floquet_to(x, operating, self.target)
    }

    /// [`Monodromy::floquet`] with another target on the error of ln|μ|; refused for a
    /// hysteretic element ([`crate::hysteresis::refusal`]).
    pub fn floquet_to(&self, x: &[f64], operating: &Operating, target: f64) -> Floquet {
        if self.hb.is_hysteretic() {
            return crate::hysteresis::refusal(self.hb.dofs());
        }
        let result = self.analyse_to(x, operating, target);
        let tolerances = result
            .discretisation
            .iter()
            .zip(&result.rounding)
            .map(|(e, r)| self.safety * (e + r))
            .collect();
        let exponents = result
            .multipliers
            .iter()
            .map(|&(re, im)| {
                (
                    re.hypot(im).ln() / result.period,
                    im.atan2(re) / result.period,
                )
            })
            .collect();
        let mut floquet =
            Floquet::new(result.multipliers, tolerances).expect("one tolerance per multiplier");
        floquet.exponents = exponents;
        if result.stiff {
            floquet.unresolved = Some(format!(
                "the orbit is too stiff for the monodromy: RK4 would need {} steps per period (more than {} MiB of record)",
                result.steps,
                MAX_RECORD_BYTES >> 20
            ));
        }
        floquet
    }
}

/// The monodromy matrix as the engine's stability hook: the Floquet data of the solution `x` at
/// the balance's parameter vector `p` ([`Operating::from_parameters`]).
impl<L: ForceLaw> FloquetProvider for Monodromy<L> {
    fn floquet(&self, x: &[f64], p: &[f64]) -> Option<Floquet> {
        Some(Monodromy::floquet(self, x, &Operating::from_parameters(p)))
    }
}

/// Multipliers, their Richardson estimates and their rounding terms.
type Estimates = (Vec<(f64, f64)>, Vec<f64>, Vec<f64>);

/// The multipliers of the map `phi` (eigenvalues `values`; squared when `half_wave`, Φ = Φ(T/2))
/// with their Richardson estimates against the eigenvalues `coarse` of the map with `ratio` times
/// fewer steps, e_i = |ln|λ_i| − ln|λ_i^coarse||/(ratio⁴ − 1) (the nearest coarse eigenvalue), and
/// their rounding terms 2M·ε·‖Φ‖_F/|λ_i|; both doubled for a squared eigenvalue. The moduli are
/// extrapolated by e_i towards the limit when the pair is `asymptotic` (module documentation),
/// else the finer map's eigenvalues are reported.
fn richardson(
    phi: &DMatrix<f64>,
    half_wave: bool,
    values: &[(f64, f64)],
    coarse: &[(f64, f64)],
    (ratio, asymptotic): (f64, bool),
) -> Estimates {
    let power = if half_wave { 2.0 } else { 1.0 };
    let m = phi.nrows();
    let backward = (2 * m) as f64 * f64::EPSILON * phi.norm();
    let log = |z: (f64, f64)| z.0.hypot(z.1).ln();
    let mut out: Estimates = (
        Vec::with_capacity(m),
        Vec::with_capacity(m),
        Vec::with_capacity(m),
    );
    for &lambda in values {
        let nearest = coarse
            .iter()
            .min_by(|a, b| distance(**a, lambda).total_cmp(&distance(**b, lambda)))
            .copied()
            .unwrap_or((f64::NAN, f64::NAN));
        // The extrapolated log-modulus: ln|λ| + (ln|λ| − ln|λ_coarse|)/(ratio⁴ − 1).
        let correction = (log(lambda) - log(nearest)) / (ratio.powi(4) - 1.0);
        let scale = if asymptotic && correction.is_finite() {
            correction.exp()
        } else {
            1.0
        };
        let lambda = (scale * lambda.0, scale * lambda.1);
        out.0.push(if half_wave {
            (
                lambda.0 * lambda.0 - lambda.1 * lambda.1,
                2.0 * lambda.0 * lambda.1,
            )
        } else {
            lambda
        });
        out.1.push(power * correction.abs());
        out.2.push(power * backward / lambda.0.hypot(lambda.1));
    }
    out
}

fn distance(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// Eigenvalues (re, im) of a small real matrix (faer's real eigen-solver, as Hill's; a 2 × 2
/// one, the monodromy of one DOF, in closed form); NaN for a matrix with a non-finite entry or
/// where the solver does not converge. (nalgebra's `complex_eigenvalues` iterates without bound
/// and did not return on a 12 × 12 monodromy of the hexapod at H = 17, Ω ≈ 6.2.)
fn eigenvalues(a: &DMatrix<f64>) -> Vec<(f64, f64)> {
    let m = a.nrows();
    let nan = || vec![(f64::NAN, f64::NAN); m];
    if !a.iter().all(|v| v.is_finite()) {
        return nan();
    }
    if m == 2 {
        return eigenvalues_2x2(a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]).to_vec();
    }
    let matrix = Mat::<f64>::from_fn(m, m, |r, c| a[(r, c)]);
    let (mut re, mut im) = (Diag::<f64>::zeros(m), Diag::<f64>::zeros(m));
    let (no, par) = (ComputeEigenvectors::No, Par::Seq);
    let mut buffer = MemBuffer::new(evd::evd_scratch::<f64>(m, no, no, par, Default::default()));
    let solved = evd::evd_real(
        matrix.as_ref(),
        re.as_mut(),
        im.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    );
    if solved.is_err() {
        return nan();
    }
    // A complex pair is stored at j, j + 1: written as λ, λ̄ (as Hill reads it).
    let mut values = Vec::with_capacity(m);
    let mut j = 0;
    while j < m {
        values.push((re[j], im[j]));
        if im[j] != 0.0 && j + 1 < m {
            values.push((re[j], -im[j]));
            j += 1;
        }
        j += 1;
    }
    values
}

/// Eigenvalues of [a b; c d]: the roots of λ² − tλ + δ, t = a + d, δ = ad − bc. With
/// m = t/2 and the discriminant q = ((a − d)/2)² + bc (= m² − δ without its cancellation): a
/// complex pair m ± i√−q for q < 0, else the larger root r = m + sign(m)√q and δ/r (no
/// cancellation between m and √q, so a multiplier near 0 keeps its relative accuracy).
fn eigenvalues_2x2(a: f64, b: f64, c: f64, d: f64) -> [(f64, f64); 2] {
    let m = 0.5 * (a + d);
    let half = 0.5 * (a - d);
    let q = half * half + b * c;
    if q < 0.0 {
        let w = (-q).sqrt();
        return [(m, w), (m, -w)];
    }
    let r = m + q.sqrt().copysign(m);
    let other = if r == 0.0 { 0.0 } else { (a * d - b * c) / r };
    [(r, 0.0), (other, 0.0)]
}

/// What every orbit of one balance shares: the layout's coefficients, the index of each a_k in
/// it (b_k follows), element i's stiffness pattern D J_i J_iᵀ (n × n, column-major) at i·n², the
/// factors √(d_c/d_r) (column-major) that turn K into D^{-½} K D^{½} for a diagonal D (ones for
/// a full D), and the linear part K̄, C̄ (column-major).
#[derive(Debug, Clone)]
struct Shared {
    coefficients: Vec<Coefficient>,
    pairs: Vec<usize>,
    patterns: Vec<f64>,
    similarity: Vec<f64>,
    linear: Option<(Vec<f64>, Vec<f64>)>,
}

impl Shared {
    fn new<L: ForceLaw>(hb: &HarmonicBalance<L>) -> Self {
        let system = hb.system();
        let (n, j) = (hb.dofs(), &system.elongation);
        let projections = system.projections();
        let projections = &projections;
        Shared {
            coefficients: hb.layout().coefficients(),
            pairs: hb.harmonic_pairs().map(|(j, _)| j).collect(),
            patterns: (0..system.elements())
                .flat_map(|i| (0..n * n).map(move |t| projections[i * n + t % n] * j[(i, t / n)]))
                .collect(),
            similarity: match &system.scaling {
                Scaling::Diagonal(d) => (0..n * n).map(|t| (d[t / n] / d[t % n]).sqrt()).collect(),
                Scaling::Full(_) => vec![1.0; n * n],
            },
            linear: system.linear.as_ref().map(|l| {
                (
                    l.stiffness.as_slice().to_vec(),
                    l.damping.as_slice().to_vec(),
                )
            }),
        }
    }
}

/// One orbit of the balance at one operating point: the balance's shared data, the law at the
/// operating γ, 2ζ per DOF and Ω.
struct Orbit<'a, L> {
    hb: &'a HarmonicBalance<L>,
    x: &'a [f64],
    coefficients: &'a [Coefficient],
    law: L,
    two_zeta: Vec<f64>,
    omega: f64,
    /// Small kinematics: element i's elongation coefficients J_i·X_j (j over the layout) at
    /// i·len, so that δ_i(θ) = Σ_j (J_i·X_j) e_j(θ) and K(θ) = Σ_i f_i'(δ_i) D J_i J_iᵀ
    /// (`patterns`).
    elongations: Vec<f64>,
    patterns: &'a [f64],
    /// Number of elements m.
    elements: usize,
    pairs: &'a [usize],
    similarity: &'a [f64],
    /// K̄ and C̄ (column-major), when the system has a linear part.
    linear: Option<(&'a [f64], &'a [f64])>,
    /// The law depends on the elongation rate: C(θ) is evaluated with K(θ).
    rate: bool,
    /// Every even-order coefficient (the constant included) of every elongation is zero, to
    /// [`EVEN`] of the largest: δ(θ + π) = −δ(θ), the orbit's half of the half-wave symmetry.
    odd: bool,
}

impl<'a, L: ForceLaw> Orbit<'a, L> {
    fn new(
        hb: &'a HarmonicBalance<L>,
        shared: &'a Shared,
        x: &'a [f64],
        operating: &Operating,
    ) -> Self {
        let system = hb.system();
        let law = hb.operating_law(operating);
        let (n, j) = (hb.dofs(), &system.elongation);
        let len = shared.coefficients.len();
        let elongations: Vec<f64> = (0..system.elements())
            .flat_map(|i| (0..len).map(move |c| (0..n).map(|d| j[(i, d)] * x[c * n + d]).sum()))
            .collect();
        let largest = elongations.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        let odd = (0..system.elements()).all(|i| {
            shared
                .coefficients
                .iter()
                .enumerate()
                .all(|(c, coefficient)| {
                    coefficient.order() % 2 == 1 || elongations[i * len + c].abs() <= EVEN * largest
                })
        });
        Orbit {
            pairs: &shared.pairs,
            hb,
            x,
            elongations,
            patterns: &shared.patterns,
            elements: system.elements(),
            similarity: &shared.similarity,
            linear: shared.linear.as_ref().map(|(k, c)| (&k[..], &c[..])),
            coefficients: &shared.coefficients,
            rate: law.depends_on_rate(),
            odd,
            law,
            two_zeta: (0..hb.dofs())
                .map(|d| 2.0 * operating.zeta.unwrap_or(system.zeta[d]))
                .collect(),
            omega: operating.omega,
        }
    }

    /// The basis values e_j(θ) of the layout's coefficients (1, cos kθ, sin kθ) into `basis`.
    fn basis(&self, theta: f64, basis: &mut [f64]) {
        basis.fill(1.0);
        for &j in self.pairs {
            let (s, c) = (self.coefficients[j].order() as f64 * theta).sin_cos();
            basis[j] = c;
            basis[j + 1] = s;
        }
    }

    /// δ̇_i(θ) = Ω dδ_i/dθ = Ω Σ_k k (b_k cos kθ − a_k sin kθ) of the element whose elongation
    /// coefficients are `coefficients`, at the phase of `basis` (its e_j(θ)).
    fn elongation_rate(&self, coefficients: &[f64], basis: &[f64]) -> f64 {
        let derivative: f64 = self
            .pairs
            .iter()
            .map(|&j| {
                let order = self.coefficients[j].order() as f64;
                order * (coefficients[j + 1] * basis[j] - coefficients[j] * basis[j + 1])
            })
            .sum();
        self.omega * derivative
    }

    /// ω² bound max ‖D^{-½} K(θ) D^{½}‖_∞ sampled at 2H + 2 phases, turned into the rate
    /// ρ = ζ + √(ζ² + ω²) of the fastest linearised motion (ζ raised by max ‖D^{-½} C(θ) D^{½}‖_∞/2
    /// for a rate law), with the buffers `k` (left at no node). An odd orbit whose slopes are
    /// even at the first half's phases is sampled there only: the phase θ + π repeats θ's K.
    fn rate(&self, k: &mut Stiffness) -> f64 {
        let n = self.hb.dofs();
        let similarity = self.similarity;
        // The phases 2πs/S = πs/(S/2) are the nodes of S/2 steps: rotated from node to node.
        let samples = 2 * self.hb.layout().max_harmonic + 2;
        self.rotation(samples / 2, &mut k.rotation);
        k.check = self.odd && matches!(self.hb.kinematics(), Kinematics::Small);
        k.symmetric = true;
        let mut omega2: f64 = 0.0;
        let mut damping: f64 = 0.0;
        for s in 0..samples {
            if s == samples / 2 && k.check && k.symmetric {
                break;
            }
            k.at_node(Dynamic(n), self, s, samples / 2);
            for r in 0..n {
                let row = |m: &[f64]| -> f64 {
                    (0..n)
                        .map(|c| (m[c * n + r] * similarity[c * n + r]).abs())
                        .sum()
                };
                omega2 = omega2.max(row(&k.k));
                damping = damping.max(row(&k.c));
            }
        }
        (k.node, k.check, k.symmetric) = (usize::MAX, false, true);
        if let Some((_, coupled)) = self.linear {
            damping += (0..n)
                .map(|r| {
                    (0..n)
                        .map(|c| (coupled[c * n + r] * similarity[c * n + r]).abs())
                        .sum::<f64>()
                })
                .fold(0.0, f64::max);
        }
        let zeta = self.two_zeta.iter().fold(0.0, |m: f64, z| m.max(0.5 * z)) + 0.5 * damping;
        zeta + (zeta * zeta + omega2).sqrt()
    }

    /// The rotation of each (cos kθ, sin kθ) pair by one node, kπ/N for N = `steps`, into
    /// `rotation`: (cos kπ/N, sin kπ/N) per harmonic pair.
    fn rotation(&self, steps: usize, rotation: &mut Vec<f64>) {
        rotation.clear();
        rotation.extend(self.pairs.iter().flat_map(|&j| {
            let order = self.coefficients[j].order() as f64;
            let (s, c) = (order * PI / steps as f64).sin_cos();
            [c, s]
        }));
    }

    /// Φ over half a period (when `half_wave` is allowed and the symmetry holds at every node of
    /// the half; the bool says so) or over the whole period, by `steps` RK4 steps per period,
    /// with the buffers of `run`; `record` says whether K is written at the nodes or read from
    /// the record of a map with twice the steps (over the same span: the symmetry is its).
    fn period_map(
        &self,
        run: &mut Propagation,
        steps: usize,
        half_wave: bool,
        record: Record,
    ) -> (DMatrix<f64>, bool) {
        run.restart(self, steps);
        run.rhs.record = record;
        if record == Record::Write {
            let stride = run.rhs.stride(self.rate);
            run.rhs.nodes.resize((2 * steps + 1) * stride, 0.0);
        }
        let half = steps / 2;
        run.rhs.k.check =
            half_wave && self.odd && matches!(self.hb.kinematics(), Kinematics::Small);
        run.span(self, 0, half);
        let symmetric = match record {
            Record::Read => half_wave,
            _ => run.rhs.k.check && run.rhs.k.symmetric,
        };
        if !symmetric {
            run.span(self, half, steps);
        }
        (run.phi(), symmetric)
    }
}

/// K(θ) = ∂F̄_R/∂ū along the orbit (n × n, column-major), with its buffers; for small
/// kinematics, optionally the check f_i'(−δ_i) = f_i'(δ_i).
struct Stiffness {
    k: Vec<f64>,
    /// C(θ) of a rate law (n × n, column-major; zero otherwise).
    c: Vec<f64>,
    row_major: Vec<f64>,
    u: Vec<f64>,
    /// e_j(θ) of the layout's coefficients at the last phase.
    basis: Vec<f64>,
    /// The basis one node on (θ + π/N): the rotation of each (cos kθ, sin kθ) pair.
    rotation: Vec<f64>,
    /// The node the basis is at.
    node: usize,
    force: Vec<f64>,
    elements: ElementBuffers,
    check: bool,
    symmetric: bool,
}

/// Nodes between exact recomputations of the rotated basis (its drift stays ~RESYNC·ε).
const RESYNC: usize = 64;

/// Relative mismatch of f_i'(−δ) and f_i'(δ) below which the slope counts as even.
const EVEN: f64 = 1e-12;

impl Stiffness {
    fn new<L: ForceLaw>(orbit: &Orbit<'_, L>, n: usize) -> Self {
        Stiffness {
            k: vec![0.0; n * n],
            c: vec![0.0; n * n],
            row_major: vec![0.0; n * n],
            u: vec![0.0; n],
            basis: vec![0.0; orbit.coefficients.len()],
            rotation: Vec::new(),
            node: usize::MAX,
            force: vec![0.0; n],
            elements: ElementBuffers::default(),
            check: false,
            symmetric: true,
        }
    }

    /// K at node j (phase θ = πj/N, N = `steps`, the steps `rotation` was set up for): each
    /// (cos kθ, sin kθ) of node j − 1 rotated by kπ/N, recomputed from θ every [`RESYNC`] nodes
    /// and after a jump.
    #[inline]
    fn at_node<W: Width, L: ForceLaw>(
        &mut self,
        width: W,
        orbit: &Orbit<'_, L>,
        j: usize,
        steps: usize,
    ) {
        if j == self.node.wrapping_add(1) && j % RESYNC != 0 {
            // (cos, sin) pairs at (j, j + 1) of each harmonic; the constant stays 1.
            for (pair, by) in orbit.pairs.iter().zip(self.rotation.chunks_exact(2)) {
                let (c, s) = (self.basis[*pair], self.basis[pair + 1]);
                self.basis[*pair] = c * by[0] - s * by[1];
                self.basis[pair + 1] = s * by[0] + c * by[1];
            }
        } else {
            orbit.basis(PI * j as f64 / steps as f64, &mut self.basis);
        }
        self.node = j;
        self.evaluate(width, orbit);
    }

    /// K at the phase of `basis`.
    #[inline]
    fn evaluate<W: Width, L: ForceLaw>(&mut self, width: W, orbit: &Orbit<'_, L>) {
        let n = width.get();
        match orbit.hb.kinematics() {
            Kinematics::Exact(exact) => {
                self.synthesize(orbit.x, n);
                restoring(
                    exact.as_ref(),
                    &orbit.law,
                    &orbit.hb.system().scaling,
                    &self.u,
                    &mut self.elements,
                    &mut self.force,
                    &mut self.row_major,
                );
                for (c, column) in self.k.chunks_exact_mut(n).enumerate() {
                    for (r, k) in column.iter_mut().enumerate() {
                        *k = self.row_major[r * n + c];
                    }
                }
                if let Some((linear, _)) = orbit.linear {
                    for (k, l) in self.k.iter_mut().zip(linear) {
                        *k += l;
                    }
                }
            }
            Kinematics::Small => {
                let k = &mut self.k[..n * n];
                match orbit.linear {
                    Some((linear, _)) => k.copy_from_slice(linear),
                    None => k.fill(0.0),
                }
                let mut largest: f64 = 0.0;
                let mut mismatch: f64 = 0.0;
                let len = self.basis.len();
                if orbit.rate {
                    self.c.fill(0.0);
                }
                // By index: chunks of a run-time length would divide at every node.
                for i in 0..orbit.elements {
                    let coefficients = &orbit.elongations[i * len..][..len];
                    let delta: f64 = coefficients
                        .iter()
                        .zip(&self.basis)
                        .map(|(c, b)| c * b)
                        .sum();
                    let pattern = &orbit.patterns[i * n * n..][..n * n];
                    let slope = if orbit.rate {
                        let rate = orbit.elongation_rate(coefficients, &self.basis);
                        let (_, slope, damping) = orbit.law.force_rate(i, delta, rate);
                        if self.check {
                            let (_, s, d) = orbit.law.force_rate(i, -delta, -rate);
                            largest = largest.max(slope.abs()).max(s.abs());
                            largest = largest.max(damping.abs()).max(d.abs());
                            mismatch = mismatch.max((slope - s).abs()).max((damping - d).abs());
                        }
                        for (ct, pt) in self.c.iter_mut().zip(pattern) {
                            *ct += damping * pt;
                        }
                        slope
                    } else {
                        let slope = orbit.law.stiffness(i, delta);
                        if self.check {
                            let mirrored = orbit.law.stiffness(i, -delta);
                            largest = largest.max(slope.abs()).max(mirrored.abs());
                            mismatch = mismatch.max((slope - mirrored).abs());
                        }
                        slope
                    };
                    for (kt, pt) in k.iter_mut().zip(pattern) {
                        *kt += slope * pt;
                    }
                }
                if mismatch > EVEN * largest {
                    self.symmetric = false;
                }
            }
        }
        if let Some(polynomial) = &orbit.hb.system().polynomial {
            self.synthesize(orbit.x, n);
            self.row_major.fill(0.0);
            polynomial.add_jacobian(&self.u, &mut self.row_major);
            for (c, column) in self.k.chunks_exact_mut(n).enumerate() {
                for (r, k) in column.iter_mut().enumerate() {
                    *k += self.row_major[r * n + c];
                }
            }
            // No half-wave shortcut: the check above covers the elements only.
            self.symmetric = false;
        }
    }

    /// ū_p(θ) = Σ_j X_j e_j(θ) into `u`, at the phase of `basis`.
    fn synthesize(&mut self, x: &[f64], n: usize) {
        self.u.fill(0.0);
        for (xj, b) in x.chunks_exact(n).zip(&self.basis) {
            for (u, x) in self.u.iter_mut().zip(xj) {
                *u += b * x;
            }
        }
    }
}

/// The RK4 run of Y'' = −K Y − (2ζ + C̄ + C) Y' over some steps of a period of N steps.
struct Propagation {
    rk4: Rk4,
    rhs: Nodes,
    h: f64,
}

/// K cached by node (the end of one step is the start of the next, both midpoint stages share
/// theirs) for a period of `steps` steps, and the record of K (and C) by node.
struct Nodes {
    k: Stiffness,
    k_at: usize,
    n: usize,
    steps: usize,
    record: Record,
    /// K (then C, for a rate law) at node j of the recorded map, at j·stride.
    nodes: Vec<f64>,
}

/// What a period map does with the record of K by node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Record {
    Off,
    /// Evaluate K and write it at each node.
    Write,
    /// Read K at node j from node 2j of the record (the map with twice the steps).
    Read,
}

impl Nodes {
    /// Entries per recorded node: K, and C for a rate law.
    fn stride(&self, rate: bool) -> usize {
        let m = self.n * self.n;
        if rate {
            2 * m
        } else {
            m
        }
    }

    /// K (and C) at node `at` of the current map: evaluated, recorded or read back.
    #[inline(always)]
    fn at_node<W: Width, L: ForceLaw>(&mut self, width: W, orbit: &Orbit<'_, L>, at: usize) {
        let m = self.n * self.n;
        let stride = self.stride(orbit.rate);
        match self.record {
            Record::Read => {
                let from = &self.nodes[2 * at * stride..][..stride];
                self.k.k[..m].copy_from_slice(&from[..m]);
                if orbit.rate {
                    self.k.c[..m].copy_from_slice(&from[m..]);
                }
            }
            record => {
                self.k.at_node(width, orbit, at, self.steps);
                if record == Record::Write {
                    let to = &mut self.nodes[at * stride..][..stride];
                    to[..m].copy_from_slice(&self.k.k[..m]);
                    if orbit.rate {
                        to[m..].copy_from_slice(&self.k.c[..m]);
                    }
                }
            }
        }
    }
}

impl Propagation {
    fn new<L: ForceLaw>(orbit: &Orbit<'_, L>, steps: usize) -> Self {
        let n = orbit.hb.dofs();
        let zero = vec![0.0; 2 * n * n];
        let mut run = Propagation {
            rk4: Rk4::new(&zero, &zero),
            rhs: Nodes {
                k: Stiffness::new(orbit, n),
                k_at: usize::MAX,
                n,
                steps,
                record: Record::Off,
                nodes: Vec::new(),
            },
            h: 0.0,
        };
        run.restart(orbit, steps);
        run
    }

    /// Back to Φ(0) = I for a period of `steps` steps (no check, symmetry not yet broken):
    /// Y = [I 0], Y' = [0 I], column-major (entry (i, c) at i + n c).
    fn restart<L: ForceLaw>(&mut self, orbit: &Orbit<'_, L>, steps: usize) {
        let n = self.rhs.n;
        self.rk4.u.fill(0.0);
        self.rk4.v.fill(0.0);
        for i in 0..n {
            self.rk4.u[i + n * i] = 1.0;
            self.rk4.v[i + n * (n + i)] = 1.0;
        }
        let k = &mut self.rhs.k;
        orbit.rotation(steps, &mut k.rotation);
        k.node = usize::MAX;
        k.check = false;
        k.symmetric = true;
        self.rhs.k_at = usize::MAX;
        self.rhs.steps = steps;
        self.h = TAU / orbit.omega / steps as f64;
    }

    /// Steps `from..to` of the period (the hexapod's n = 6 and n = 1 with loops of fixed length).
    fn span<L: ForceLaw>(&mut self, orbit: &Orbit<'_, L>, from: usize, to: usize) {
        match self.rhs.n {
            1 => self.span_with(Fixed::<1>, orbit, from, to),
            6 => self.span_with(Fixed::<6>, orbit, from, to),
            n => self.span_with(Dynamic(n), orbit, from, to),
        }
    }

    fn span_with<W: Width, L: ForceLaw>(
        &mut self,
        width: W,
        orbit: &Orbit<'_, L>,
        from: usize,
        to: usize,
    ) {
        let mut rhs = Variational {
            nodes: &mut self.rhs,
            orbit,
            width,
        };
        for step in from..to {
            self.rk4.step(self.h, step, &mut rhs);
        }
    }

    /// Φ = [Y; Y'] (2n × 2n).
    fn phi(&self) -> DMatrix<f64> {
        let n = self.rhs.n;
        DMatrix::from_fn(2 * n, 2 * n, |r, c| {
            if r < n {
                self.rk4.u[r + n * c]
            } else {
                self.rk4.v[r - n + n * c]
            }
        })
    }
}

/// The right-hand side −K(θ) Y − (2ζ + C̄ + C(θ)) Y' for [`Rk4`].
struct Variational<'r, 'o, 'a, L, W> {
    nodes: &'r mut Nodes,
    orbit: &'o Orbit<'a, L>,
    width: W,
}

impl<L: ForceLaw, W: Width> Acceleration for Variational<'_, '_, '_, L, W> {
    #[inline(always)]
    fn acceleration(&mut self, node: Node, y: &[f64], dy: &[f64], a: &mut [f64]) {
        let nodes = &mut *self.nodes;
        let at = node.half_steps();
        if at != nodes.k_at {
            nodes.k_at = at;
            nodes.at_node(self.width, self.orbit, at);
        }
        let n = self.width.get();
        let two_zeta = &self.orbit.two_zeta[..n];
        let k = &nodes.k.k[..n * n];
        for ((ac, yc), dyc) in a
            .chunks_exact_mut(n)
            .zip(y.chunks_exact(n))
            .zip(dy.chunks_exact(n))
        {
            for i in 0..n {
                ac[i] = -two_zeta[i] * dyc[i];
            }
            // Column by column of K (column-major): a_c −= K_j y_jc.
            for (kj, yj) in k.chunks_exact(n).zip(yc) {
                for i in 0..n {
                    ac[i] -= kj[i] * yj;
                }
            }
            if let Some((_, coupled)) = self.orbit.linear {
                for (cj, dyj) in coupled.chunks_exact(n).zip(dyc) {
                    for i in 0..n {
                        ac[i] -= cj[i] * dyj;
                    }
                }
            }
            if self.orbit.rate {
                for (cj, dyj) in nodes.k.c[..n * n].chunks_exact(n).zip(dyc) {
                    for i in 0..n {
                        ac[i] -= cj[i] * dyj;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::HarmonicLayout;
    use crate::system::SecondOrderSystem;

    /// f(δ) = δ + q δ² + c δ³: odd (slope even) when q = 0.
    #[derive(Debug, Clone)]
    struct Poly {
        q: f64,
        c: f64,
    }

    impl ForceLaw for Poly {
        fn force(&self, _: usize, d: f64) -> f64 {
            d + self.q * d * d + self.c * d * d * d
        }
        fn stiffness(&self, _: usize, d: f64) -> f64 {
            1.0 + 2.0 * self.q * d + 3.0 * self.c * d * d
        }
        fn degree(&self) -> Option<usize> {
            Some(3)
        }
        fn name(&self) -> &'static str {
            "poly"
        }
    }

    fn balance(zeta: f64, law: Poly, h: usize) -> HarmonicBalance<Poly> {
        let layout = HarmonicLayout {
            max_harmonic: h,
            odd_only: true,
        };
        HarmonicBalance::new(SecondOrderSystem::single_dof(zeta, 0.3, law), layout).unwrap()
    }

    /// Any coefficients will do: the variational equations only need the curve ū_p(t̄).
    fn orbit(len: usize) -> Vec<f64> {
        (0..len).map(|j| 0.8 / (1.0 + j as f64)).collect()
    }

    fn logs(m: &[(f64, f64)]) -> Vec<f64> {
        let mut l: Vec<f64> = m.iter().map(|z| z.0.hypot(z.1).ln()).collect();
        l.sort_by(f64::total_cmp);
        l
    }

    /// x'' + 2ζx' + x = 0: μ = exp(sT) with s² + 2ζs + 1 = 0, s = −ζ ± i√(1 − ζ²), so
    /// ln|μ| = −ζT for both and arg μ = ±√(1 − ζ²)T (mod 2π).
    #[test]
    fn linear_oscillator_multipliers_are_the_closed_form() {
        let (zeta, omega) = (0.05, 0.7);
        let hb = balance(zeta, Poly { q: 0.0, c: 0.0 }, 3);
        let x = orbit(hb.layout().len());
        let op = hb.operating_at(omega);
        let t = TAU / omega;
        let wd = (1.0 - zeta * zeta).sqrt();
        // The phase is not controlled (the RK4 phase error exceeds the modulus error).
        for (target, bound, phase_bound) in [(1e-4, 1e-4, 3e-3), (1e-9, 3e-9, 1e-5)] {
            let mono = Monodromy::new(&hb).with_target(target);
            let result = mono.analyse(&x, &op);
            let floquet = mono.floquet(&x, &op);
            assert!(result.half_wave);
            for (i, &(re, im)) in result.multipliers.iter().enumerate() {
                let error = (re.hypot(im).ln() + zeta * t).abs();
                assert!(error < bound, "target {target:e}: ln|μ| error {error:e}");
                let tau = floquet.tolerances[i];
                assert!(error <= tau, "{error:e} > τ {tau:e}");
                let phase = im.atan2(re).abs();
                let exact = (wd * t).rem_euclid(TAU);
                let exact = exact.min(TAU - exact);
                assert!(
                    (phase - exact).abs() < phase_bound,
                    "arg μ {phase} vs {exact}"
                );
            }
            assert_eq!(floquet.unstable, 0);
            assert!(!floquet.marginal);
        }
    }

    /// For an odd law (even slope) on an odd-only orbit K(t̄ + T/2) = K(t̄), and Φ(T/2)² is the
    /// whole-period map of the same RK4 steps; for a law with an even part it is not used. The
    /// reported ln|μ_i| is the map's own, or, extrapolated, exactly e_i from it.
    #[test]
    fn half_wave_shortcut_only_where_exact() {
        for (q, symmetric) in [(0.0, true), (0.4, false)] {
            let hb = balance(0.02, Poly { q, c: 0.5 }, 5);
            let x = orbit(hb.layout().len());
            let op = hb.operating_at(1.3);
            let mono = Monodromy::new(&hb);
            let result = mono.analyse(&x, &op);
            assert_eq!(result.half_wave, symmetric, "q = {q}");
            let full = logs(&mono.multipliers(&x, &op, result.steps));
            let mut reported: Vec<(f64, f64)> = result
                .multipliers
                .iter()
                .zip(&result.discretisation)
                .map(|(m, e)| (m.0.hypot(m.1).ln(), *e))
                .collect();
            reported.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (&(a, e), b) in reported.iter().zip(&full) {
                assert!(e < 1e-3, "q = {q}: e {e:e}");
                let shift = if result.extrapolated { e } else { 0.0 };
                assert!(
                    ((a - b).abs() - shift).abs() < 1e-10,
                    "q = {q}: {a} vs {b}, e {e:e}, extrapolated {}",
                    result.extrapolated
                );
            }
        }
    }

    /// With even harmonics in the layout, an orbit that has them is not half-wave symmetric even
    /// for an odd law, and is integrated over the whole period; one whose even coefficients are
    /// zero is.
    #[test]
    fn half_wave_needs_an_odd_orbit() {
        let layout = HarmonicLayout {
            max_harmonic: 5,
            odd_only: false,
        };
        let law = Poly { q: 0.0, c: 0.5 };
        let hb =
            HarmonicBalance::new(SecondOrderSystem::single_dof(0.02, 0.3, law), layout).unwrap();
        let coefficients = hb.layout().coefficients();
        let mut x = orbit(hb.layout().len());
        let op = hb.operating_at(1.3);
        let mono = Monodromy::new(&hb);
        for even in [true, false] {
            if !even {
                for (xj, c) in x.iter_mut().zip(&coefficients) {
                    if c.order() % 2 == 0 {
                        *xj = 0.0;
                    }
                }
            }
            let result = mono.analyse(&x, &op);
            assert_eq!(result.half_wave, !even);
            let full = mono.multipliers(&x, &op, result.steps);
            let e = result
                .discretisation
                .iter()
                .fold(0.0, |m: f64, e| m.max(*e));
            for &mu in &result.multipliers {
                let nearest = full
                    .iter()
                    .map(|&f| distance(f, mu))
                    .fold(f64::INFINITY, f64::min);
                let bound = 2.0 * e * mu.0.hypot(mu.1) + 1e-10;
                assert!(nearest <= bound, "even {even}: {mu:?} vs {full:?}");
            }
        }
    }

    /// The uncertainty covers the RK4 error of ln|μ| against 16 000 steps per period, and the
    /// estimate meets the floor for a multiplier near the unit circle.
    #[test]
    fn uncertainty_covers_the_error() {
        for omega in [0.4, 1.1, 2.5] {
            let hb = balance(0.01, Poly { q: 0.0, c: 1.0 }, 5);
            let x = orbit(hb.layout().len());
            let op = hb.operating_at(omega);
            let mono = Monodromy::new(&hb);
            let floquet = mono.floquet(&x, &op);
            let reference = logs(&mono.multipliers(&x, &op, 16_000));
            let got = logs(&floquet.multipliers);
            let tolerance = floquet.tolerances.iter().fold(0.0, |m: f64, t| m.max(*t));
            for (a, b) in got.iter().zip(&reference) {
                assert!(
                    (a - b).abs() <= tolerance,
                    "Ω = {omega}: {a} vs {b}, τ {tolerance:e}"
                );
            }
            assert!(tolerance < 2e-3, "Ω = {omega}: τ {tolerance:e}");
        }
    }

    /// The closed-form 2 × 2 eigenvalues against nalgebra's Schur form: a complex pair, two real
    /// ones, and a product of 1e-12 (a strongly damped multiplier next to one near 1), whose
    /// small root keeps its relative accuracy (the determinant over the larger root).
    #[test]
    fn two_by_two_eigenvalues_are_the_schur_ones() {
        let cases = [
            [0.3, -1.2, 0.9, 0.1],
            [2.0, 0.5, 0.25, -1.0],
            [-0.7, 0.0, 0.0, 0.4],
            [1.0, 1e-6, 1e-6 - 1e-12, 1e-12],
        ];
        for [a, b, c, d] in cases {
            let closed = eigenvalues_2x2(a, b, c, d);
            let m = DMatrix::from_row_slice(2, 2, &[a, b, c, d]);
            let schur = m.complex_eigenvalues();
            for (re, im) in closed {
                let nearest = schur
                    .iter()
                    .map(|z| (z.re - re).hypot(z.im - im))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    nearest < 1e-14,
                    "{:?}: ({re}, {im}) off by {nearest:e}",
                    [a, b, c, d]
                );
            }
            let product = closed[0].0 * closed[1].0 - closed[0].1 * closed[1].1;
            let det = a * d - b * c;
            assert!(
                (product - det).abs() <= 1e-15 * det.abs().max(1e-300),
                "{product} vs {det}"
            );
        }
    }

    /// The requirement: the target far from the unit circle (scaled beyond |ln|μ|| = 1), 1 % of
    /// |ln|μ|| nearer, never below the floor.
    #[test]
    fn requirement_tightens_towards_the_circle() {
        let mono = Monodromy::new(&balance(0.01, Poly { q: 0.0, c: 1.0 }, 1));
        assert_eq!(mono.required(-0.5, mono.target()), 1e-3);
        assert!((mono.required(-20.0, mono.target()) - 2e-2).abs() < 1e-17);
        assert!((mono.required(1e-4, mono.target()) - 1e-6).abs() < 1e-20);
        assert_eq!(mono.required(1e-9, mono.target()), 3e-7);
    }
}
