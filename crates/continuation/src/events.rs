//! Location of zeros of test functions along an accepted step, and the user events built on it.
//!
//! Between accepted points y_a (unit tangent t_a) and y_b = corrected y_a + ds·t_a, a trial at
//! arclength s ∈ [0, ds] is the corrector solution of F = 0 on the hyperplane W t_a·(y − y_a) = s.
//! A test function f(s) that changes sign on [0, ds] is solved by the Illinois variant of regula
//! falsi on s, stopping when two successive iterates differ by less than the tolerance. Since
//! |dλ/ds| ≤ 1 for a unit tangent, that tolerance bounds the error in λ. Folds (f = dλ/ds),
//! branch points (f = det), user monitors (f = g_k) and parameter bounds (f = λ − bound) all
//! use this one locator.

use crate::branch::{SpecialKind, SpecialPoint};
use crate::linalg::Determinant;
use crate::newton::{Corrector, IterStatus, NewtonOptions};
use crate::{Monitors, Problem, Settings};

/// One accepted step: start point, its unit tangent and the arclength to the next point.
pub(crate) struct Arc<'a> {
    pub y: &'a [f64],
    pub t: &'a [f64],
    pub ds: f64,
    /// Index of the start point in the branch.
    pub index: usize,
}

/// A corrected trial point handed to a test function.
pub(crate) struct Trial<'a> {
    pub y: &'a [f64],
    /// The parameter vector at the trial (λ = y[n] in its lens entry).
    pub p: &'a [f64],
    pub tangent: &'a [f64],
    pub det: Determinant,
}

/// A located zero on an arc.
pub(crate) struct Located {
    pub status: IterStatus,
    pub iterations: usize,
    pub s: f64,
    pub y: Vec<f64>,
    pub tangent: Vec<f64>,
    pub accuracy: f64,
}

impl Located {
    pub fn into_special(self, kind: SpecialKind, after_point: usize) -> SpecialPoint {
        let n = self.y.len() - 1;
        SpecialPoint {
            kind,
            lambda: self.y[n],
            x: self.y[..n].to_vec(),
            tangent: self.tangent,
            after_point,
            accuracy: self.accuracy,
            status: self.status,
            iterations: self.iterations,
        }
    }
}

/// Corrects the trial at arclength `s`; on success `y`, `t` hold the point and its tangent.
fn trial<P: Problem + ?Sized>(
    problem: &P,
    corr: &mut Corrector,
    arc: &Arc,
    s: f64,
    opts: &NewtonOptions,
    y: &mut [f64],
    t: &mut [f64],
) -> Result<Determinant, IterStatus> {
    for ((yi, &ya), &ta) in y.iter_mut().zip(arc.y).zip(arc.t) {
        *yi = ya + s * ta;
    }
    corr.set_arclength(arc.y, arc.t, s);
    let report = corr.correct(problem, y, opts);
    if !report.converged() {
        return Err(report.status);
    }
    // A singular bordered matrix at a converged point means det = 0: the test is at its zero
    // (a branch point); the arc's tangent stands in for the undefined one.
    Ok(corr.tangent(t).unwrap_or_else(|_| {
        t.copy_from_slice(arc.t);
        Determinant {
            sign: 0.0,
            log_abs: f64::NEG_INFINITY,
        }
    }))
}

/// The point (x, λ) on `arc` at arclength `s` from its start, corrected as the locators correct
/// their trials; `None` when the corrector does not converge there.
pub(crate) fn point_on_arc<P: Problem + ?Sized>(
    problem: &P,
    corr: &mut Corrector,
    arc: &Arc,
    s: f64,
    settings: &Settings,
) -> Option<Vec<f64>> {
    let m = arc.y.len();
    let (mut y, mut t) = (vec![0.0; m], vec![0.0; m]);
    trial(
        problem,
        corr,
        arc,
        s,
        &NewtonOptions::corrector(settings),
        &mut y,
        &mut t,
    )
    .ok()
    .map(|_| y)
}

/// Solves test(trial(s)) = 0 for s ∈ (0, arc.ds) by Illinois, to |Δs| < `tol`.
/// The test is evaluated at s = 0 first, then at s = ds, then at the iterates.
pub(crate) fn locate_on_arc<P, T>(
    problem: &P,
    corr: &mut Corrector,
    arc: &Arc,
    s: &Settings,
    tol: f64,
    mut test: T,
) -> Located
where
    P: Problem + ?Sized,
    T: FnMut(&Trial) -> f64,
{
    let opts = NewtonOptions::corrector(s);
    let m = arc.y.len();
    let (mut y, mut t) = (vec![0.0; m], vec![0.0; m]);
    let n = m - 1;
    let mut eval = |sv: f64, y: &mut [f64], t: &mut [f64]| {
        trial(problem, corr, arc, sv, &opts, y, t).map(|det| {
            let p = corr.params_at(y[n]);
            test(&Trial {
                y,
                p,
                tangent: t,
                det,
            })
        })
    };
    let fail = |status, y: Vec<f64>, t: Vec<f64>, iterations| Located {
        status,
        iterations,
        s: 0.5 * arc.ds,
        y,
        tangent: t,
        accuracy: arc.ds,
    };
    let (mut a, mut b) = (0.0, arc.ds);
    let mut fa = match eval(a, &mut y, &mut t) {
        Ok(v) => v,
        Err(e) => return fail(e, y, t, 0),
    };
    let mut fb = match eval(b, &mut y, &mut t) {
        Ok(v) => v,
        Err(e) => return fail(e, y, t, 0),
    };
    let mut prev = f64::NAN;
    for it in 1..=s.locator_max_iter {
        let sv = if fb == fa {
            0.5 * (a + b)
        } else {
            (a * fb - b * fa) / (fb - fa)
        };
        let fs = match eval(sv, &mut y, &mut t) {
            Ok(v) => v,
            Err(e) => return fail(e, y, t, it),
        };
        let step = (sv - prev).abs();
        if step < tol || fs == 0.0 {
            let accuracy = if fs == 0.0 { 0.0 } else { step };
            let status = IterStatus::Converged;
            return Located {
                status,
                iterations: it,
                s: sv,
                y,
                tangent: t,
                accuracy,
            };
        }
        prev = sv;
        if fs * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = sv;
        fb = fs;
    }
    let accuracy = (b - a).abs();
    let iterations = s.locator_max_iter;
    Located {
        status: IterStatus::MaxIterations,
        iterations,
        s: b,
        y,
        tangent: t,
        accuracy,
    }
}

/// Locates every monitor g_k whose values `g_a`, `g_b` at the ends of the arc differ in sign.
pub(crate) fn locate_events<P: Problem + ?Sized>(
    problem: &P,
    monitors: &dyn Monitors,
    corr: &mut Corrector,
    arc: &Arc,
    g_a: &[f64],
    g_b: &[f64],
    s: &Settings,
) -> Vec<(f64, SpecialPoint)> {
    let n = arc.y.len() - 1;
    let mut g = vec![0.0; g_a.len()];
    (0..g_a.len())
        .filter(|&k| g_a[k] * g_b[k] < 0.0)
        .map(|k| {
            let located = locate_on_arc(problem, corr, arc, s, s.event_tol, |tr| {
                monitors.values(&tr.y[..n], tr.p, &mut g);
                g[k]
            });
            let kind = SpecialKind::Event {
                index: k,
                name: monitors.name(k),
            };
            (located.s, located.into_special(kind, arc.index))
        })
        .collect()
}
