//! Automatic choice of the number of harmonics H (`qzs-cont trace --harmonics auto --tol T`).
//!
//! H is raised through 1, 3, 5, … (odd layouts; 1, 2, 3, … for full layouts) up to a cap. For each H
//! the branch is traced over [Ω_from, Ω_to]; then every point (U_H, Ω) of it is corrected in the
//! balance with H' = H + 2 (H + 1 for full layouts) by Newton from (U_H embedded, Ω), bordered by
//! the plane through the point normal to the H-branch's secant tangent (so that the correction is
//! well posed at folds too). This is Urabe's a-posteriori argument made computable: if the
//! truncated solution is close to the true orbit, Newton in the richer space converges from it and
//! the correction measures the truncation error. The **change** of H is
//!
//! e(H) = max over branch points and DOFs of max(|ΔT₁|, |ΔT_RMS|) in dB,
//!
//! T₁ the fundamental transmissibility (Eq. 16) and T_RMS the RMS one
//! ([`HarmonicBalance::transmissibility_rms`]); a point whose correction fails counts as an
//! infinite change. The branch of H + 2 is traced as well and its fold list compared with that of
//! H: the **fold change** f(H) is the largest |ΔΩ| between the two ascending fold lists, infinite
//! when their lengths differ (a fold resonance that only the richer balance resolves, as at light
//! damping, where the lowest folds belong to the highest harmonic's own resonance until H ≈ 17).
//! The first H with e(H) < T and f(H) ≤ `fold_tolerance` is chosen; each H tried is recorded with
//! both. Every branch is traced by the caller's `trace`, so the choice sees the curve the final
//! trace will (the response workflow passes its windowed start); each H is traced once.

use crate::strut::StrutLaw;
use crate::transmissibility::Transmissibility;
use continuation::{Branch, ContinuationError, Corrector, NewtonOptions, Problem, ResidualNorm};
use periodic::balance::{HarmonicBalance, HbError, HbParameter};
use periodic::elongation::Kinematics;
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;

/// What [`select_harmonics`] needs besides the system.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderSettings {
    /// Tolerance T on the change e(H), in dB.
    pub tolerance_db: f64,
    /// Highest H tried (the cap).
    pub max_harmonic: usize,
    /// Odd harmonics only (H = 1, 3, 5, …); otherwise H = 1, 2, 3, … with the mean.
    pub odd_only: bool,
    /// Largest move of a fold (in Ω) between H and H + 2 accepted.
    pub fold_tolerance: f64,
}

impl OrderSettings {
    /// Tolerance `tolerance_db`, cap 25, odd harmonics, folds to 1e-5 in Ω (the fold-list
    /// convergence of docs/multi-harmonic.md §2).
    pub fn new(tolerance_db: f64) -> Self {
        OrderSettings {
            tolerance_db,
            max_harmonic: 25,
            odd_only: true,
            fold_tolerance: 1e-5,
        }
    }
}

/// One H tried.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrderStep {
    /// H.
    pub max_harmonic: usize,
    /// Points of its branch.
    pub points: usize,
    /// Folds of its branch.
    pub folds: usize,
    /// e(H) in dB (infinite when a correction failed).
    pub change_db: f64,
    /// Ω of the point where e(H) is reached.
    pub worst_omega: f64,
    /// Points whose correction in H' failed.
    pub failed_points: usize,
    /// Folds of the branch of H + 2 (absent in older files).
    #[serde(default)]
    pub richer_folds: Option<usize>,
    /// f(H): the largest move of a fold between H and H + 2 in Ω; null when the fold counts
    /// differ (or in older files).
    #[serde(default)]
    pub fold_change: Option<f64>,
}

/// The outcome of [`select_harmonics`].
#[derive(Debug, Clone)]
pub struct HarmonicOrder {
    /// The layout chosen: the first with e(H) < T, or the cap.
    pub layout: HarmonicLayout,
    /// Whether both were reached (false: the cap was hit).
    pub converged: bool,
    /// Every H tried, in order, with its change.
    pub history: Vec<OrderStep>,
    /// The chosen balance and its branch.
    pub balance: HarmonicBalance<StrutLaw>,
    /// The branch traced with the chosen H.
    pub branch: Branch,
}

/// Why the automatic choice failed.
#[derive(Debug, thiserror::Error)]
pub enum OrderError {
    /// The balance could not be set up.
    #[error(transparent)]
    Balance(#[from] HbError),
    /// A trace failed.
    #[error(transparent)]
    Continuation(#[from] ContinuationError),
}

/// Raises H until the response and its fold list change by less than the tolerances (module
/// docs); `trace` traces the main branch of a balance (its range and continuation settings are
/// the caller's).
pub fn select_harmonics(
    system: &SecondOrderSystem<StrutLaw>,
    kinematics: &Kinematics,
    settings: &OrderSettings,
    trace: &dyn Fn(&HarmonicBalance<StrutLaw>) -> Result<Branch, ContinuationError>,
) -> Result<HarmonicOrder, OrderError> {
    let step = if settings.odd_only { 2 } else { 1 };
    let layout_of = |h: usize| HarmonicLayout {
        max_harmonic: h,
        odd_only: settings.odd_only,
    };
    let build = |h: usize| {
        HarmonicBalance::with_kinematics(system.clone(), layout_of(h), kinematics.clone())
    };
    let mut history = Vec::new();
    // The first H holds every forcing term.
    let mut h = system
        .forcing
        .terms
        .iter()
        .map(|t| t.coefficient.order())
        .fold(1, usize::max);
    let mut hb = build(h)?;
    let mut branch = trace(&hb)?;
    loop {
        let richer = build(h + step)?;
        let (change_db, worst_omega, failed_points) = change(&hb, &branch, &richer);
        let richer_branch = trace(&richer)?;
        let fold_change = fold_list_change(&branch, &richer_branch);
        history.push(OrderStep {
            max_harmonic: h,
            points: branch.points.len(),
            folds: branch.folds().count(),
            change_db,
            worst_omega,
            failed_points,
            richer_folds: Some(richer_branch.folds().count()),
            fold_change,
        });
        let converged = change_db < settings.tolerance_db
            && fold_change.is_some_and(|f| f <= settings.fold_tolerance);
        if converged || h + step > settings.max_harmonic {
            return Ok(HarmonicOrder {
                layout: layout_of(h),
                converged,
                history,
                balance: hb,
                branch,
            });
        }
        h += step;
        hb = richer;
        branch = richer_branch;
    }
}

/// f(H): the largest |ΔΩ| between the ascending fold lists of two branches, None when their
/// lengths differ.
pub fn fold_list_change(a: &Branch, b: &Branch) -> Option<f64> {
    let sorted = |branch: &Branch| {
        let mut folds: Vec<f64> = branch.folds().map(|f| f.lambda).collect();
        folds.sort_by(f64::total_cmp);
        folds
    };
    let (a, b) = (sorted(a), sorted(b));
    (a.len() == b.len()).then(|| {
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    })
}

/// e(H) of `branch` (traced with `hb`) against `richer`: (max change in dB, its Ω, failures).
pub fn change(
    hb: &HarmonicBalance<StrutLaw>,
    branch: &Branch,
    richer: &HarmonicBalance<StrutLaw>,
) -> (f64, f64, usize) {
    let points = &branch.points;
    let (mut worst, mut worst_omega, mut failed) = (0.0_f64, f64::NAN, 0);
    for (p, point) in points.iter().enumerate() {
        let (a, b) = (
            &points[p.saturating_sub(1)],
            &points[(p + 1).min(points.len() - 1)],
        );
        let tangent_x = richer.embed(
            &b.x.iter().zip(&a.x).map(|(u, v)| u - v).collect::<Vec<_>>(),
            hb.layout(),
        );
        let tangent_l = b.lambda - a.lambda;
        let start = richer.embed(&point.x, hb.layout());
        let value = match bordered_newton(richer, &start, point.lambda, &tangent_x, tangent_l) {
            Some((x, lambda)) => {
                let (o0, o1) = (hb.operating_at(point.lambda), richer.operating_at(lambda));
                let t0 = hb.transmissibility(&point.x, &o0);
                let t1 = richer.transmissibility(&x, &o1);
                let r0 = hb.transmissibility_rms(&point.x, &o0);
                let r1 = richer.transmissibility_rms(&x, &o1);
                t0.iter()
                    .zip(&t1)
                    .chain(r0.iter().zip(&r1))
                    .map(|(u, v)| (u - v).abs())
                    .fold(0.0, f64::max)
            }
            None => {
                failed += 1;
                f64::INFINITY
            }
        };
        if value > worst || worst_omega.is_nan() {
            (worst, worst_omega) = (value, point.lambda);
        }
    }
    (worst, worst_omega, failed)
}

/// The engine's bordered corrector on R(x, Ω) = 0, tᵀ(x − x₀) + t_λ(Ω − Ω₀) = 0 from (x₀, Ω₀);
/// `None` unless the residual falls below 1e-10 (relative to the forcing, ∞-norm) within 30
/// iterations.
fn bordered_newton(
    hb: &HarmonicBalance<StrutLaw>,
    x0: &[f64],
    lambda0: f64,
    tangent_x: &[f64],
    tangent_l: f64,
) -> Option<(Vec<f64>, f64)> {
    let n = hb.dim();
    let operating = hb.operating_at(lambda0);
    let forcing = hb.system().forcing.largest(operating.omega, operating.eta);
    let mut corrector = Corrector::new(n, 1.0, hb.parameters(), HbParameter::Omega.index());
    let y0: Vec<f64> = x0.iter().copied().chain([lambda0]).collect();
    let tangent: Vec<f64> = tangent_x.iter().copied().chain([tangent_l]).collect();
    corrector.set_arclength(&y0, &tangent, 0.0);
    let mut y = y0;
    let options = NewtonOptions {
        max_iter: 30,
        residual_tol: 1e-10 * forcing.max(1e-300),
        step_tol: f64::INFINITY,
        divergence_factor: f64::INFINITY,
        divergence_floor: 1e-10 * forcing.max(1e-300),
        stall: None,
        accept: None,
        evaluate_last: true,
        norm: ResidualNorm::Max,
    };
    let report = corrector.correct(hb, &mut y, &options);
    report.converged().then(|| {
        let lambda = y.pop().expect("the state and Ω");
        (y, lambda)
    })
}
