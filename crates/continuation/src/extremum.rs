//! The largest value of a scalar function g(x, λ) along a branch between two of its points (a
//! peak of a response amplitude, say): Brent's method (parabolic interpolation safeguarded by
//! golden-section steps) on the position σ along the secant from y_a = (x_a, λ_a) to y_b, each
//! trial y(σ) the branch's point on the hyperplane W t·(y − y_a) = σ normal to the secant t (the
//! bordered corrector, as a pseudo-arclength step). The bracket [0, ‖y_b − y_a‖_W] shrinks until
//! it is within √ε·|σ| + `event_tol`/3 of the best trial; since g is flat at its extremum, σ is
//! resolved to about √ε of the bracket and g to round-off.

use crate::branch::Point;
use crate::newton::{Corrector, NewtonOptions};
use crate::{Problem, Settings};
use serde::{Deserialize, Serialize};

/// Why the search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExtremumStop {
    /// The bracket is within the tolerance of the best trial.
    Converged,
    /// `locator_max_iter` trials were spent first.
    Budget,
    /// A trial's corrector did not converge: the best trial so far is returned.
    Corrector,
}

/// The located extremum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Extremum {
    /// λ at the extremum.
    pub lambda: f64,
    /// The state there.
    pub x: Vec<f64>,
    /// g there.
    pub value: f64,
    /// Trials (corrector solves) spent.
    pub trials: usize,
    /// Why the search stopped.
    pub stop: ExtremumStop,
}

/// The maximum of `g` on the branch of `problem` (parameters `p`, continued in `p[lens]`)
/// between the points `a` and `b` (module docs). Returns `None` when `a` and `b` coincide or
/// the first trials cannot be corrected onto the branch.
pub fn maximise_between<P: Problem + ?Sized>(
    problem: &P,
    (p, lens): (&[f64], usize),
    (a, b): (&Point, &Point),
    g: impl Fn(&[f64], f64) -> f64,
    settings: &Settings,
) -> Option<Extremum> {
    let n = a.x.len();
    let w = settings.state_weight;
    let ya: Vec<f64> = a.x.iter().copied().chain([a.lambda]).collect();
    let yb: Vec<f64> = b.x.iter().copied().chain([b.lambda]).collect();
    let mut t: Vec<f64> = yb.iter().zip(&ya).map(|(b, a)| b - a).collect();
    let length = (w * t[..n].iter().map(|v| v * v).sum::<f64>() + t[n] * t[n]).sqrt();
    if length.is_nan() || length <= 0.0 {
        return None;
    }
    t.iter_mut().for_each(|v| *v /= length);
    let mut corrector = Corrector::new(n, w, p.to_vec(), lens);
    let opts = NewtonOptions::corrector(settings);
    // The branch point at σ, from the secant's point there, and g at it.
    let mut solve = |sigma: f64| -> Option<(Vec<f64>, f64)> {
        corrector.set_arclength(&ya, &t, sigma);
        let mut y: Vec<f64> = ya.iter().zip(&t).map(|(a, t)| a + sigma * t).collect();
        corrector
            .correct(problem, &mut y, &opts)
            .converged()
            .then(|| {
                let value = g(&y[..n], y[n]);
                (y, value)
            })
    };
    // Brent's minimisation of −g(σ) on [0, length] (Brent 1973, `localmin`): parabolic steps
    // through the three best trials, golden-section steps where a parabola would not shrink the
    // bracket; x is the best trial, w the second best, v the previous w.
    let golden = (3.0 - 5f64.sqrt()) / 2.0;
    let (mut lo, mut hi) = (0.0, length);
    let mut x = golden * length;
    let mut best = solve(x)?;
    let (mut w, mut v) = (x, x);
    let (mut fx, mut fw, mut fv) = (-best.1, -best.1, -best.1);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let mut stop = ExtremumStop::Budget;
    let mut trials = 1;
    while trials < settings.locator_max_iter {
        let middle = 0.5 * (lo + hi);
        let tol = f64::EPSILON.sqrt() * x.abs() + settings.event_tol / 3.0;
        if (x - middle).abs() <= 2.0 * tol - 0.5 * (hi - lo) {
            stop = ExtremumStop::Converged;
            break;
        }
        let mut golden_step = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (lo - x) && p < q * (hi - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - lo < 2.0 * tol || hi - u < 2.0 * tol {
                    d = if x < middle { tol } else { -tol };
                }
                golden_step = false;
            }
        }
        if golden_step {
            e = if x < middle { hi - x } else { lo - x };
            d = golden * e;
        }
        let u = x + if d.abs() >= tol { d } else { tol.copysign(d) };
        trials += 1;
        let Some(trial) = solve(u) else {
            stop = ExtremumStop::Corrector;
            break;
        };
        let fu = -trial.1;
        if fu <= fx {
            if u < x {
                hi = x;
            } else {
                lo = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
            best = trial;
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    let (y, value) = best;
    Some(Extremum {
        lambda: y[n],
        x: y[..n].to_vec(),
        value,
        trials,
        stop,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::MatMut;

    /// x² + (λ − 1)² = 1 (a circle through the origin): g = x is largest, 1, at λ = 1.
    struct Circle;
    impl Problem for Circle {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
            out[0] = x[0] * x[0] + (p[0] - 1.0).powi(2) - 1.0;
        }
        fn jacobian(&self, x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
            jx[(0, 0)] = 2.0 * x[0];
        }
        fn parameter_derivative(&self, _x: &[f64], p: &[f64], _k: usize, jl: &mut [f64]) {
            jl[0] = 2.0 * (p[0] - 1.0);
        }
    }

    fn point(angle: f64) -> Point {
        Point {
            lambda: 1.0 - angle.cos(),
            x: vec![angle.sin()],
            ds: 0.0,
            newton_iterations: 0,
            residual_norm: 0.0,
            stable: None,
            floquet: None,
        }
    }

    #[test]
    fn the_top_of_a_circle_is_found_between_two_points_around_it() {
        let settings = Settings::default();
        let (a, b) = (point(1.3), point(2.2));
        let top = maximise_between(&Circle, (&[0.0], 0), (&a, &b), |x, _| x[0], &settings)
            .expect("located");
        assert_eq!(top.stop, ExtremumStop::Converged);
        assert!((top.value - 1.0).abs() < 1e-15, "{}", top.value);
        assert!((top.lambda - 1.0).abs() < 1e-7, "{}", top.lambda);
        // Golden section alone would take about 45 trials to this tolerance.
        assert!(top.trials < 20, "{} trials", top.trials);
    }

    #[test]
    fn a_maximum_at_an_end_of_the_bracket_is_that_end() {
        let settings = Settings::default();
        let (a, b) = (point(0.4), point(1.0));
        let top = maximise_between(&Circle, (&[0.0], 0), (&a, &b), |x, _| x[0], &settings)
            .expect("located");
        // Brent's trials stay inside the bracket: the end is reached to within its tolerance.
        assert!((top.value - 1.0f64.sin()).abs() < 1e-7, "{}", top.value);
        assert!(top.value <= 1.0f64.sin());
    }

    #[test]
    fn coinciding_points_give_none() {
        let a = point(1.0);
        assert!(maximise_between(
            &Circle,
            (&[0.0], 0),
            (&a, &a),
            |x, _| x[0],
            &Settings::default()
        )
        .is_none());
    }
}
