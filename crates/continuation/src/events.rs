//! Location of zeros of test functions along an accepted step, and the user events built on it.
//!
//! Between accepted points y_a (unit tangent t_a) and y_b = corrected y_a + ds·t_a, a trial at
//! arclength s ∈ [0, ds] is the corrector solution of F = 0 on the hyperplane W t_a·(y − y_a) = s.
//! A test function f(s) that changes sign on [0, ds] is solved by the Anderson–Björck variant of
//! regula falsi on s. It stops when the step the next iterate would take is below the tolerance:
//! that step estimates the error of the last iterate, which is returned with it as its accuracy.
//! Since |dλ/ds| ≤ 1 for a unit tangent, the accuracy bounds the error in λ. Folds (f = dλ/ds), branch points (f = det), user
//! monitors (f = g_k), stability changes (f = a Floquet margin) and parameter bounds
//! (f = λ − bound) all use this one locator; where the caller knows f at the arc's ends (the
//! accepted points' monitors and Floquet data) they are not evaluated again.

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

/// Solves test(trial(s)) = 0 for s ∈ (0, arc.ds) by regula falsi (Anderson–Björck), to a next
/// step |Δs| < `tol`. The test is evaluated at s = 0 first, then at s = ds, then at the
/// iterates; `ends`, when the caller has them, are a bracket (s, f(s)) of the zero: its values at
/// s = 0 and s = ds (the same test at the arc's accepted points, whose trials are those points
/// again), or a tighter one, and then the ends are not evaluated.
pub(crate) fn locate_on_arc<P, T>(
    problem: &P,
    corr: &mut Corrector,
    arc: &Arc,
    s: &Settings,
    tol: f64,
    ends: Option<[(f64, f64); 2]>,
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
    let [a, b] = match ends {
        Some(known) => known,
        None => {
            let fa = match eval(0.0, &mut y, &mut t) {
                Ok(v) => v,
                Err(e) => return fail(e, y, t, 0),
            };
            match eval(arc.ds, &mut y, &mut t) {
                Ok(fb) => [(0.0, fa), (arc.ds, fb)],
                Err(e) => return fail(e, y, t, 0),
            }
        }
    };
    let bracket = Bracket::new(a, b);
    match bracket.solve(tol, s.locator_max_iter, |sv| eval(sv, &mut y, &mut t)) {
        Ok(root) => Located {
            status: root.status,
            iterations: root.iterations,
            s: root.s,
            y,
            tangent: t,
            accuracy: root.accuracy,
        },
        Err((e, it)) => fail(e, y, t, it),
    }
}

/// Where [`Bracket::solve`] stopped: the last iterate, how many there were, its accuracy.
#[derive(Debug)]
struct Root {
    status: IterStatus,
    iterations: usize,
    s: f64,
    accuracy: f64,
}

/// A bracket of a sign change of f: the last iterate b and the kept end a, whose value the
/// secant takes scaled as Anderson–Björck asks while a stays.
struct Bracket {
    /// The kept end and the value the secant uses for it.
    a: (f64, f64),
    /// The last iterate and its value.
    b: (f64, f64),
}

impl Bracket {
    /// The bracket of the ends (s, f(s)).
    fn new(a: (f64, f64), b: (f64, f64)) -> Self {
        Bracket { a, b }
    }

    /// Takes the iterate s with value f: the end with f's sign moves to s; the other stays,
    /// its secant value scaled by 1 − f/f(b) (Anderson–Björck; halved where that is ≤ 0).
    fn update(&mut self, s: f64, f: f64) {
        let (b, fb) = self.b;
        if f * fb < 0.0 {
            self.a = (b, fb);
        } else {
            let m = 1.0 - f / fb;
            self.a.1 *= if m > 0.0 { m } else { 0.5 };
        }
        self.b = (s, f);
    }

    /// The next iterate: the secant through the (scaled) ends.
    fn next(&self) -> f64 {
        let ((a, fa), (b, fb)) = (self.a, self.b);
        if fb == fa {
            0.5 * (a + b)
        } else {
            (a * fb - b * fa) / (fb - fa)
        }
    }

    /// Iterates on f (its value at s, or why it could not be evaluated) from this bracket: stops
    /// when the next step is below `tol` (accuracy: that step; 0 at an exact zero), else after
    /// `max_iter` iterates (accuracy: the bracket's width). The root is the last iterate, the one
    /// f was evaluated at last; an error comes with the number of iterates tried.
    fn solve<E>(
        mut self,
        tol: f64,
        max_iter: usize,
        mut f: impl FnMut(f64) -> Result<f64, E>,
    ) -> Result<Root, (E, usize)> {
        let mut s = self.next();
        for iterations in 1..=max_iter {
            let value = f(s).map_err(|e| (e, iterations))?;
            self.update(s, value);
            // The step the next iterate would take estimates the error of this one.
            let next = self.next();
            let step = (next - s).abs();
            if step < tol || value == 0.0 {
                let accuracy = if value == 0.0 { 0.0 } else { step };
                return Ok(Root {
                    status: IterStatus::Converged,
                    iterations,
                    s,
                    accuracy,
                });
            }
            s = next;
        }
        Ok(Root {
            status: IterStatus::MaxIterations,
            iterations: max_iter,
            s: self.b.0,
            accuracy: (self.b.0 - self.a.0).abs(),
        })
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
            let ends = Some([(0.0, g_a[k]), (arc.ds, g_b[k])]);
            let located = locate_on_arc(problem, corr, arc, s, s.event_tol, ends, |tr| {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Solves f on [a, b] to `tol`, counting the evaluations.
    fn solve(
        f: impl Fn(f64) -> f64,
        (a, b): (f64, f64),
        tol: f64,
        max_iter: usize,
    ) -> (Root, usize) {
        let bracket = Bracket::new((a, f(a)), (b, f(b)));
        let mut count = 0;
        let root = bracket
            .solve(tol, max_iter, |s| {
                count += 1;
                Ok::<_, ()>(f(s))
            })
            .expect("no failing evaluation");
        (root, count)
    }

    /// A linear test is solved by its first secant, one evaluation, to round-off.
    #[test]
    fn a_linear_test_takes_one_evaluation() {
        let (root, count) = solve(|s| 3.0 * s - 1.0, (0.0, 1.0), 1e-12, 50);
        assert_eq!((count, root.status), (1, IterStatus::Converged));
        assert!((root.s - 1.0 / 3.0).abs() < 1e-15, "{root:?}");
    }

    /// e^s − 2 on [0, 3] is convex: plain regula falsi keeps the end s = 3 and creeps (more
    /// than 50 iterates to 1e-10); the Anderson–Björck scaling converges in a handful, and the
    /// returned accuracy bounds the error of the root ln 2.
    #[test]
    fn a_convex_test_converges_in_a_few_iterates_to_its_stated_accuracy() {
        let (root, count) = solve(|s| s.exp() - 2.0, (0.0, 3.0), 1e-10, 50);
        assert_eq!(root.status, IterStatus::Converged);
        assert!(count <= 10, "{count} evaluations");
        let error = (root.s - 2f64.ln()).abs();
        assert!(
            error <= root.accuracy.max(1e-15) && root.accuracy < 1e-10,
            "{root:?}, error {error:e}"
        );
    }

    /// Out of iterations, the root is the last evaluated iterate and the accuracy the width.
    #[test]
    fn out_of_iterations_the_last_evaluated_iterate_is_returned() {
        let mut last = f64::NAN;
        let bracket = Bracket::new((0.0, -1.0), (3.0, 3f64.exp() - 2.0));
        let root = bracket
            .solve(0.0, 2, |s| {
                last = s;
                Ok::<_, ()>(s.exp() - 2.0)
            })
            .expect("no failing evaluation");
        assert_eq!(
            (root.status, root.iterations, root.s),
            (IterStatus::MaxIterations, 2, last)
        );
        assert!(root.accuracy > 0.0 && root.accuracy < 3.0);
    }
}
