//! Corners: the branch λ = g(x) of F(x, λ) = λ − g(x), g(x) = p(x) + c·δ·w(x/δ) with the
//! triangle wave w(r) = |r mod 2 − 1| (slope ±1) on the tent p(x) = 1 − |x − x₀|/4 (x₀ =
//! 1.00025, inside a piece), is piecewise linear: g' jumps by 2c at every multiple of δ. With
//! c = 0.5 and δ = 5e-4 the tangent turns by atan(3/4) + atan(1/4) ≈ 0.89 rad at each of the
//! 1600 corners from x = 0.6 over the top and back, and since |p'| = 1/4 < c, λ turns back at
//! every one of them, by (c − 1/4)·δ = 1.25e-4 (below the band, 1e-3 relative). The trace goes
//! through them all and reports one fold, at the highest corner: x = 1 (2000δ, where w = 1),
//! λ = 1 − (x₀ − 1)/4 + c·δ = 1.0001875. Without the triangle wave the tent turns at its one
//! corner, λ = 1, and the smooth p(x) = 1 − (x − 1)² at its Moore–Spence fold, λ = 1.

use continuation::{
    Continuation, MatMut, Problem, Settings, SpecialKind, StopReason, CORNER_ANGLE,
};

/// The tent's top, inside a falling piece of the wave (2000.5δ).
const TOP: f64 = 1.00025;

struct Zigzag {
    c: f64,
    delta: f64,
    /// The tent envelope, else the parabola.
    tent: bool,
}

impl Zigzag {
    /// (g(x), g'(x)).
    fn g(&self, x: f64) -> (f64, f64) {
        let r = (x / self.delta).rem_euclid(2.0) - 1.0;
        let w = r.abs();
        let dw = r.signum() / self.delta;
        let (p, dp) = match self.tent {
            true => (1.0 - 0.25 * (x - TOP).abs(), -0.25 * (x - TOP).signum()),
            false => (1.0 - (x - 1.0) * (x - 1.0), -2.0 * (x - 1.0)),
        };
        (p + self.c * self.delta * w, dp + self.c * self.delta * dw)
    }
}

impl Problem for Zigzag {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        out[0] = p[0] - self.g(x[0]).0;
    }
    fn jacobian(&self, x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
        jx[(0, 0)] = -self.g(x[0]).1;
    }
    fn parameter_derivative(&self, _x: &[f64], _p: &[f64], _k: usize, out: &mut [f64]) {
        out[0] = 1.0;
    }
}

/// The folds of the trace of `problem` from x = 0.60075 (inside a rising piece) up and back to
/// λ = g(0.60075).
fn folds(problem: &Zigzag) -> Vec<f64> {
    let settings = Settings {
        max_corner_angle: CORNER_ANGLE,
        ..Settings::default()
    };
    let mut engine = Continuation::new(problem, settings).unwrap();
    let start = problem.g(0.60075).0;
    let branch = engine.run(&[0.60075], start, 1.05).unwrap();
    assert_eq!(branch.stop.reason, StopReason::ParameterBound(start));
    assert!(
        branch.stop.x[0] > 1.2,
        "back at the start's λ past the top: x = {}",
        branch.stop.x[0]
    );
    branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .map(|s| s.lambda)
        .collect()
}

#[test]
fn a_zigzag_of_corners_is_traced_through_with_one_fold_at_its_highest_corner() {
    let folds = folds(&Zigzag {
        c: 0.5,
        delta: 5e-4,
        tent: true,
    });
    assert_eq!(folds.len(), 1, "{folds:?}");
    assert!((folds[0] - 1.0001875).abs() < 1e-9, "{}", folds[0]);
}

#[test]
fn one_corner_is_one_fold_and_a_smooth_fold_stays_one() {
    for tent in [true, false] {
        let folds = folds(&Zigzag {
            c: 0.0,
            delta: 5e-4,
            tent,
        });
        assert_eq!(folds.len(), 1, "tent {tent}: {folds:?}");
        assert!((folds[0] - 1.0).abs() < 1e-9, "tent {tent}: {}", folds[0]);
    }
}
