//! `refine_fold`: a fold located at one value of a second parameter, moved by Newton on the
//! Moore–Spence system to another, against the closed form of the cubic u³ − μu = λ (u = x − 1),
//! whose folds are at u = ±√(μ/3), λ = ∓2(μ/3)^{3/2}.
use continuation::{refine_fold, MatMut, Problem, Settings};

/// F(x, λ, μ) = u³ − μ·u − λ, u = x − 1; p = [λ, μ].
struct Cubic;

impl Problem for Cubic {
    fn dim(&self) -> usize {
        1
    }
    fn parameter_names(&self) -> &[&str] {
        &["lambda", "mu"]
    }
    fn parameters(&self) -> Vec<f64> {
        vec![0.0, 0.3]
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let u = x[0] - 1.0;
        out[0] = u * u * u - p[1] * u - p[0];
    }
    fn jacobian(&self, x: &[f64], p: &[f64], mut jx: MatMut<'_, f64>) {
        let u = x[0] - 1.0;
        jx[(0, 0)] = 3.0 * u * u - p[1];
    }
    fn parameter_derivative(&self, x: &[f64], _p: &[f64], k: usize, out: &mut [f64]) {
        out[0] = match k {
            0 => -1.0,
            _ => 1.0 - x[0],
        };
    }
}

/// The fold at u = √(μ/3) for μ = 0.3, refined at μ = 0.33 (and at 0.6, a large move), lands on
/// the closed form to 1e-12, converged, and bounds its error in λ by its last update; a zero
/// null vector or a guess of the wrong length is refused.
#[test]
fn a_fold_moves_to_the_closed_form_at_another_parameter() {
    let fold = |mu: f64| ((mu / 3.0).sqrt(), -2.0 * (mu / 3.0).powf(1.5));
    let s = Settings::default();
    let (u0, l0) = fold(0.3);
    for mu in [0.33, 0.6] {
        let refined =
            refine_fold(&Cubic, &[1.0 + u0, l0], &[1.0], &[l0, mu], 0, &s).expect("refined");
        let (u, l) = fold(mu);
        assert!(refined.report.converged(), "{:?}", refined.report);
        assert!((refined.x[0] - 1.0 - u).abs() < 1e-12, "{:?}", refined);
        assert!((refined.lambda - l).abs() < 1e-12, "{:?}", refined);
        assert!(refined.report.last_step <= s.fold_tol);
    }
    assert!(refine_fold(&Cubic, &[1.0 + u0, l0], &[0.0], &[l0, 0.33], 0, &s).is_none());
    assert!(refine_fold(&Cubic, &[1.0 + u0], &[1.0], &[l0, 0.33], 0, &s).is_none());
}
