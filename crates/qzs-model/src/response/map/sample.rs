//! One η sample of a design map: the main branch at the lowest ζ, every one of its folds
//! continued in (Ω, ζ) up through the ζ window, and each turning point of ζ along those fold
//! curves located and classified (the module documentation of [`super`]).

use super::{
    FoldCurveRecord, MapPoint, MapPointKind, MapRequest, SampleDoc, Side, StabilityDoc,
    FOLD_CURVE_MAX_STEPS, SLOPE_STEP, STABILITY_BISECTIONS,
};
use crate::response::error::ResponseError;
use crate::response::trace::{change_name, run_from_guesses};
use crate::strut::StrutLaw;
use continuation::{
    refine_fold, ChangeKind, Continuation, DenseLu, FoldCurve, Problem, Settings, SpecialPoint,
};
use faer::Mat;
use periodic::balance::{HarmonicBalance, HbParameter};
use periodic::provider::{FloquetMethod, Provider};

const OMEGA: usize = HbParameter::Omega as usize;
const ZETA: usize = HbParameter::Zeta as usize;
const ETA: usize = HbParameter::Eta as usize;

/// A point of a fold curve: its state (x, Ω) and ζ.
type CurvePoint<'a> = (&'a [f64], f64);

/// Two folds of the main branch are the same when their Ω differ by at most this fraction; two
/// turns of one sample are the same when they are of one kind and DOF and their ζ and Ω each
/// differ by at most this fraction (one turn reached along two fold curves, when the curve from
/// one of its folds stopped before it came back to the lowest ζ at the other).
const SAME_FOLD: f64 = 1e-6;

/// The slopes (d ln ζ / d ln η, d ln Ω / d ln η) of the curve in (ζ, η) through the turn `turn`
/// of the fold curve `curve` (traced at the parameters `p`, η = p[ETA]): the turn is a fold of
/// `curve` as a problem in ζ, so [`refine_fold`] (Newton on its Moore–Spence system) moves it to
/// η·(1 ± [`SLOPE_STEP`]), started at the turn with the tangent there as the null vector, and
/// the slopes are the central differences in ln η. A solve counts when it converged, or when its
/// last update is below `fold_tol`, which bounds the moved turn's error, where its residual stays above
/// `residual_tol` (its floor there: the finite-difference second derivatives of the fold curve's
/// border). The slopes' error is O(SLOPE_STEP²) from the curve's bending plus `fold_tol` /
/// (ζ SLOPE_STEP). `None` when a solve does not get there.
fn slopes(
    curve: &FoldCurve<HarmonicBalance<StrutLaw>>,
    turn: &SpecialPoint,
    p: &[f64],
    settings: &Settings,
) -> Option<[f64; 2]> {
    let m = turn.x.len();
    let y: Vec<f64> = turn.x.iter().copied().chain([turn.lambda]).collect();
    let moved = |sign: f64| {
        let mut q = p.to_vec();
        q[ETA] *= 1.0 + sign * SLOPE_STEP;
        q[ZETA] = turn.lambda;
        refine_fold(curve, &y, &turn.tangent[..m], &q, ZETA, settings)
            .filter(|r| r.report.converged() || r.report.last_step <= settings.fold_tol)
            .map(|r| (r.lambda.ln(), r.x[m - 1].ln()))
    };
    let (up, down) = (moved(1.0)?, moved(-1.0)?);
    let span = ((1.0 + SLOPE_STEP) / (1.0 - SLOPE_STEP)).ln();
    let slope = [(up.0 - down.0) / span, (up.1 - down.1) / span];
    slope.iter().all(|s| s.is_finite()).then_some(slope)
}

/// Whether `a` and `b` are one turn ([`SAME_FOLD`]).
fn same_turn(a: &MapPoint, b: &MapPoint) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= SAME_FOLD * x.abs().max(y.abs());
    a.kind == b.kind && a.dof == b.dof && close(a.zeta, b.zeta) && close(a.omega, b.omega)
}

/// The fold coefficients at a fold (x, p) of the balance: with v and w the right and left null
/// vectors of F_x (bordered by `c` and `b`), a = wᵀF_xx[v, v] (the curvature of the branch),
/// b = wᵀF_Ω (how Ω moves the fold), and the DOF whose own motion v changes most,
/// Σ_k v_{k,d}² / Σ_k x_{k,d}² over its harmonic coefficients k (scale-free across translations
/// and rotations).
struct FoldCoefficients {
    a: f64,
    b: f64,
    dof: usize,
}

/// [`FoldCoefficients`] at (x, p); `fd_step` as [`Settings::fd_step`]. `None` where the
/// bordered matrix is singular.
fn fold_coefficients(
    hb: &HarmonicBalance<StrutLaw>,
    x: &[f64],
    p: &[f64],
    fd_step: f64,
) -> Option<FoldCoefficients> {
    let n = Problem::dim(hb);
    let mut jx = Mat::zeros(n, n);
    let mut f_omega = vec![0.0; n];
    Problem::jacobian(hb, x, p, jx.as_mut());
    Problem::parameter_derivative(hb, x, p, OMEGA, &mut f_omega);
    // Border by F_Ω and the smallest-pivot direction's stand-in, the all-ones vector scaled: at a
    // simple fold [F_x b; cᵀ 0] is regular for almost every b and c.
    let border: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
    let solve = |transpose: bool| {
        let mut lu = DenseLu::new(n + 1);
        let mut m = lu.matrix_mut();
        for j in 0..n {
            for i in 0..n {
                m[(i, j)] = if transpose { jx[(j, i)] } else { jx[(i, j)] };
            }
            m[(j, n)] = border[j];
            m[(n, j)] = border[j];
        }
        m[(n, n)] = 0.0;
        lu.factor().ok()?;
        let mut rhs = vec![0.0; n + 1];
        rhs[n] = 1.0;
        lu.solve_in_place(&mut rhs);
        rhs.truncate(n);
        Some(rhs)
    };
    let v = solve(false)?;
    let w = solve(true)?;
    let vmax = v.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let xmax = x.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let eps = fd_step * (1.0 + xmax) / vmax.max(f64::MIN_POSITIVE);
    let jv = |sign: f64| {
        let shifted: Vec<f64> = x.iter().zip(&v).map(|(a, b)| a + sign * eps * b).collect();
        let mut j = Mat::zeros(n, n);
        Problem::jacobian(hb, &shifted, p, j.as_mut());
        (0..n)
            .map(|i| (0..n).map(|k| j[(i, k)] * v[k]).sum::<f64>())
            .collect::<Vec<f64>>()
    };
    let (plus, minus) = (jv(1.0), jv(-1.0));
    let a = (0..n)
        .map(|i| w[i] * (plus[i] - minus[i]) / (2.0 * eps))
        .sum();
    let b = w.iter().zip(&f_omega).map(|(a, b)| a * b).sum();
    let dofs = hb.dofs();
    let square = |u: &[f64], d: usize| u.iter().skip(d).step_by(dofs).map(|a| a * a).sum::<f64>();
    let share = |d: usize| square(&v, d) / square(x, d).max(f64::MIN_POSITIVE);
    let dof = (0..dofs)
        .max_by(|&i, &j| share(i).total_cmp(&share(j)))
        .unwrap_or(0);
    Some(FoldCoefficients { a, b, dof })
}

/// κ = a/b at a point (x, Ω) of a fold curve at ζ: the branch through the fold bends as
/// Ω − Ω_f ≈ −κ s²/2 in its arclength s (κ < 0: an Ω maximum; κ > 0: an Ω minimum).
fn kappa(
    hb: &HarmonicBalance<StrutLaw>,
    z: &[f64],
    p: &[f64],
    zeta: f64,
    fd: f64,
) -> Option<(f64, usize)> {
    let n = Problem::dim(hb);
    let mut q = p.to_vec();
    q[OMEGA] = z[n];
    q[ZETA] = zeta;
    fold_coefficients(hb, &z[..n], &q, fd).map(|c| (c.a / c.b, c.dof))
}

/// The kind of the turning point `turn` of ζ on a fold curve, from κ at it and at the curve's
/// points on either side (`before`, `after`: (state, ζ)): κ passes through 0 at a cusp (a = 0)
/// and through ∞ where b = 0; there the order of the two folds on the side where they exist
/// tells a birth (the left one an Ω minimum, the right one an Ω maximum: a small closed curve)
/// from a merger (the other order: two pieces facing each other).
fn classify(
    hb: &HarmonicBalance<StrutLaw>,
    p: &[f64],
    turn: &SpecialPoint,
    (before, after): (CurvePoint, CurvePoint),
    fd: f64,
) -> Option<(MapPointKind, usize)> {
    let n = Problem::dim(hb);
    let (k_turn, dof) = kappa(hb, &turn.x, p, turn.lambda, fd)?;
    let (k_before, _) = kappa(hb, before.0, p, before.1, fd)?;
    let (k_after, _) = kappa(hb, after.0, p, after.1, fd)?;
    if k_turn.abs() < k_before.abs().min(k_after.abs()) {
        return Some((MapPointKind::Cusp, dof));
    }
    let (left, right) = match before.0[n] < after.0[n] {
        true => (k_before, k_after),
        false => (k_after, k_before),
    };
    let kind = match left > 0.0 && right < 0.0 {
        true => MapPointKind::IsolaBirth,
        false => MapPointKind::Merger,
    };
    Some((kind, dof))
}

/// The side of a turn at ζ `turn` where the fold curve's point at ζ `near` lies (the folds'
/// side).
fn folds_side(turn: f64, near: f64) -> Side {
    match near < turn {
        true => Side::Below,
        false => Side::Above,
    }
}

/// Relative half-width, in Ω, of the window around a merger in which the main branch's folds
/// are counted, in units of the distance from the turn to the fold curve's point next to it.
const MERGER_WINDOW: f64 = 3.0;

/// The side of the merger `turn` where the detached curve lies (module documentation): the main
/// branch at the ζ of the fold curve's point before the turn, counted for folds within
/// [`MERGER_WINDOW`] of the turn's Ω.
fn merger_side(
    hb: &HarmonicBalance<StrutLaw>,
    p: &[f64],
    request: &MapRequest,
    turn: &SpecialPoint,
    (before, _): (CurvePoint, CurvePoint),
) -> Result<Side, ResponseError> {
    let n = hb.dim();
    let omega = turn.x[n];
    let reach = MERGER_WINDOW * (before.0[n] - omega).abs();
    let mut q = p.to_vec();
    q[ZETA] = before.1;
    let engine = || Ok(Continuation::new(hb, request.settings.clone())?.with_parameters(&q));
    let main = run_from_guesses(hb, engine, request.omega).map_err(ResponseError::Trace)?;
    let near = main
        .folds()
        .filter(|f| (f.lambda - omega).abs() <= reach)
        .count();
    let folds = folds_side(turn.lambda, before.1);
    Ok(match (near >= 2, folds) {
        (false, side) => side,
        (true, Side::Below) => Side::Above,
        (true, Side::Above) => Side::Below,
    })
}

/// What one fold curve gave: its turning points, the Ω where it came back to the lowest ζ, and
/// its record.
struct Curve {
    points: Vec<MapPoint>,
    unlocated: usize,
    back_at: Option<f64>,
    record: FoldCurveRecord,
}

/// The fold curve through `fold` (of the main branch at parameters `p`), from the request's
/// lowest ζ up through its window.
fn fold_curve(
    hb: &HarmonicBalance<StrutLaw>,
    fold: &SpecialPoint,
    p: &[f64],
    request: &MapRequest,
    eta: f64,
) -> Result<Curve, ResponseError> {
    let fd = request.settings.fd_step;
    let curve = FoldCurve::new(hb, fold, p, (OMEGA, ZETA), fd).map_err(ResponseError::Search)?;
    let settings = Settings {
        detect_branch_points: false,
        detect_events: false,
        max_steps: FOLD_CURVE_MAX_STEPS,
        ..request.settings.clone()
    };
    let (lo, hi) = request.zeta;
    let n = Problem::dim(hb);
    let traced = Continuation::new(&curve, settings)
        .map_err(ResponseError::Search)?
        .with_lens(curve.mu_lens())
        .run(curve.start(), lo, hi);
    let mut p_fold = p.to_vec();
    p_fold[OMEGA] = fold.lambda;
    let dof = fold_coefficients(hb, &fold.x, &p_fold, fd).map_or(0, |c| c.dof);
    let record = |stop: String, left_above: bool| FoldCurveRecord {
        start_omega: fold.lambda,
        dof,
        stop,
        left_above,
    };
    let branch = match traced {
        Ok(b) => b,
        Err(e) => {
            return Ok(Curve {
                points: Vec::new(),
                unlocated: 0,
                back_at: None,
                record: record(e.to_string(), false),
            })
        }
    };
    let mut points = Vec::new();
    let mut unlocated = 0;
    for turn in branch.folds() {
        let at = |i: usize| {
            let q = &branch.points[i.min(branch.points.len() - 1)];
            (q.x.as_slice(), q.lambda)
        };
        let sides = (at(turn.after_point), at(turn.after_point + 1));
        let located =
            turn.status == continuation::IterStatus::Converged && (lo..=hi).contains(&turn.lambda);
        let classified = classify(hb, p, turn, sides, fd).filter(|_| located);
        let slope = classified.and_then(|_| slopes(&curve, turn, &p_fold, &request.settings));
        match classified.zip(slope) {
            Some(((kind, dof), slope)) => {
                let isola_side = match kind {
                    MapPointKind::Cusp => None,
                    MapPointKind::IsolaBirth => Some(folds_side(turn.lambda, sides.0 .1)),
                    MapPointKind::Merger => Some(merger_side(hb, p, request, turn, sides)?),
                };
                points.push(MapPoint {
                    kind,
                    zeta: turn.lambda,
                    eta,
                    omega: turn.x[n],
                    dof,
                    accuracy: turn.accuracy,
                    isola_side,
                    slope,
                });
            }
            None => unlocated += 1,
        }
    }
    let back_at = (branch.stop.reason == continuation::StopReason::ParameterBound(lo))
        .then(|| branch.stop.x[n]);
    let above = branch.stop.reason == continuation::StopReason::ParameterBound(hi);
    Ok(Curve {
        points,
        unlocated,
        back_at,
        record: record(format!("{:?}", branch.stop.reason), above),
    })
}

/// The first (lowest-Ω) located loss or gain of stability of the main branch at (ζ, η) that is
/// not a fold: a branch point, period doubling or Neimark–Sacker point, with its Ω.
fn loss(
    hb: &HarmonicBalance<StrutLaw>,
    provider: &Provider<StrutLaw>,
    request: &MapRequest,
    p: &[f64],
    zeta: f64,
) -> Result<Option<(f64, ChangeKind)>, ResponseError> {
    let mut q = p.to_vec();
    q[ZETA] = zeta;
    let engine = || {
        Ok(Continuation::new(hb, request.settings.clone())?
            .with_parameters(&q)
            .with_floquet(provider))
    };
    let main = run_from_guesses(hb, engine, request.omega).map_err(ResponseError::Trace)?;
    Ok(main
        .stability_changes
        .iter()
        .filter(|c| c.at.kind != ChangeKind::Fold)
        .map(|c| (c.at.lambda, c.at.kind))
        .min_by(|a, b| a.0.total_cmp(&b.0)))
}

/// The stability bound of the sample at parameters `p` (module documentation of [`super`]):
/// none when the main branch at the window's lowest ζ has no loss of stability but at folds,
/// `above_window` when it has one at its highest; else bisected in ln ζ
/// [`STABILITY_BISECTIONS`] times, assuming one transition.
fn stability_bound(
    hb: &HarmonicBalance<StrutLaw>,
    request: &MapRequest,
    p: &[f64],
) -> Result<Option<StabilityDoc>, ResponseError> {
    let method = FloquetMethod::for_balance(hb.dofs(), request.harmonics);
    let provider = Provider::new(method, hb)?;
    let (lo, hi) = request.zeta;
    let Some(first) = loss(hb, &provider, request, p, lo)? else {
        return Ok(None);
    };
    let mut traces = 1;
    let (mut below, mut above, mut at) = (lo, hi, first);
    match loss(hb, &provider, request, p, hi)? {
        Some(top) => {
            return Ok(Some(StabilityDoc {
                zeta: [hi, hi],
                omega: top.0,
                kind: change_name(top.1).into(),
                above_window: true,
                traces: 2,
            }))
        }
        None => traces += 1,
    }
    for _ in 0..STABILITY_BISECTIONS {
        let mid = (below * above).sqrt();
        traces += 1;
        match loss(hb, &provider, request, p, mid)? {
            Some(found) => {
                below = mid;
                at = found;
            }
            None => above = mid,
        }
    }
    Ok(Some(StabilityDoc {
        zeta: [below, above],
        omega: at.0,
        kind: change_name(at.1).into(),
        above_window: false,
        traces,
    }))
}

/// The sample at η = `eta` (index `index` of the request's η grid).
///
/// # Errors
/// [`ResponseError::Trace`] when the main branch cannot be traced, [`ResponseError::Search`]
/// when a fold curve cannot be set up.
pub(super) fn sample(
    hb: &HarmonicBalance<StrutLaw>,
    request: &MapRequest,
    index: usize,
    eta: f64,
) -> Result<SampleDoc, ResponseError> {
    let mut p = hb.parameters();
    p[ZETA] = request.zeta.0;
    p[ETA] = eta;
    let engine = || Ok(Continuation::new(hb, request.settings.clone())?.with_parameters(&p));
    let main = run_from_guesses(hb, engine, request.omega).map_err(ResponseError::Trace)?;
    let mut points = Vec::new();
    let mut ends: Vec<f64> = Vec::new();
    let mut records = Vec::new();
    let mut unlocated = 0;
    let folds: Vec<&SpecialPoint> = main.folds().collect();
    for fold in &folds {
        if ends
            .iter()
            .any(|e| (e - fold.lambda).abs() <= SAME_FOLD * fold.lambda)
        {
            continue;
        }
        let curve = fold_curve(hb, fold, &p, request, eta)?;
        ends.extend(curve.back_at);
        for point in curve.points {
            if !points.iter().any(|q| same_turn(q, &point)) {
                points.push(point);
            }
        }
        unlocated += curve.unlocated;
        records.push(curve.record);
    }
    let stability = match request.stability {
        true => stability_bound(hb, request, &p)?,
        false => None,
    };
    Ok(SampleDoc {
        index,
        eta,
        stability,
        main_folds: folds.iter().map(|f| f.lambda).collect(),
        fold_curves: records,
        points,
        unlocated,
    })
}
