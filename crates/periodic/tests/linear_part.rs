//! The linear part of the system (a full M, a coupled C, K) against independent derivations: the
//! balance of a linear 3-DOF system is the complex solve (K − Ω²M + iΩC)⁻¹F, and the RK4 period
//! map returns that orbit's state; its natural
//! frequencies make K − Ω²M singular; with a cubic element the analytic ∂R/∂U and ∂R/∂Ω equal
//! finite differences; Hill's method and the monodromy matrix give the same multipliers, and both
//! meet Liouville's formula with tr(M⁻¹C) computed here.

use continuation::Problem;
use nalgebra::{Complex, DMatrix, DVector};
use periodic::balance::{faer_view, HarmonicBalance, HbParameter, Operating};
use periodic::hill::Hill;
use periodic::law::ForceLaw;
use periodic::layout::HarmonicLayout;
use periodic::liouville;
use periodic::monodromy::Monodromy;
use periodic::shooting::Shooting;
use periodic::system::{Scaling, SecondOrderSystem};
use std::f64::consts::TAU;

/// f_i(δ) = c_i δ³.
#[derive(Debug, Clone)]
struct Cubic(Vec<f64>);

impl ForceLaw for Cubic {
    fn force(&self, element: usize, d: f64) -> f64 {
        self.0[element] * d * d * d
    }
    fn stiffness(&self, element: usize, d: f64) -> f64 {
        3.0 * self.0[element] * d * d
    }
    fn degree(&self) -> Option<usize> {
        Some(3)
    }
    fn name(&self) -> &'static str {
        "cubic"
    }
}

fn mass() -> DMatrix<f64> {
    DMatrix::from_row_slice(3, 3, &[2.0, 0.5, 0.1, 0.5, 1.5, 0.3, 0.1, 0.3, 1.0])
}

fn stiffness() -> DMatrix<f64> {
    DMatrix::from_row_slice(3, 3, &[3.0, -1.0, 0.2, -1.0, 2.5, -0.8, 0.2, -0.8, 1.8])
}

fn damping() -> DMatrix<f64> {
    DMatrix::from_row_slice(
        3,
        3,
        &[0.06, -0.02, 0.01, -0.02, 0.05, -0.015, 0.01, -0.015, 0.04],
    )
}

const FORCING: [f64; 3] = [0.1, -0.05, 0.2];

/// The 3-DOF system with the elements `elongation` (rows) of laws `cubic`.
fn system(elongation: DMatrix<f64>, cubic: Vec<f64>) -> SecondOrderSystem<Cubic> {
    SecondOrderSystem::from_matrices(
        &mass(),
        &damping(),
        &stiffness(),
        elongation,
        &FORCING,
        Cubic(cubic),
    )
    .unwrap()
}

/// (K − Ω²M + iΩC)⁻¹F with the physical matrices.
fn complex_solve(omega: f64) -> Vec<Complex<f64>> {
    let (m, k, c) = (mass(), stiffness(), damping());
    let dynamic = DMatrix::from_fn(3, 3, |r, s| {
        Complex::new(k[(r, s)] - omega * omega * m[(r, s)], omega * c[(r, s)])
    });
    let load = DVector::from_iterator(3, FORCING.iter().map(|f| Complex::new(*f, 0.0)));
    dynamic.lu().solve(&load).unwrap().iter().copied().collect()
}

#[test]
fn the_balance_of_a_linear_system_is_the_complex_solve() {
    let linear = system(DMatrix::zeros(0, 3), vec![]);
    assert!(matches!(linear.scaling, Scaling::Full(_)));
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(linear, layout).unwrap();
    for omega in [0.2, 0.9, 1.3, 1.7, 2.6] {
        let op = hb.operating_at(omega);
        let (x, _) = hb.solve_at(vec![0.0; hb.dim()], &op).unwrap();
        let exact = complex_solve(omega);
        let scale = exact.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for (d, z) in exact.iter().enumerate() {
            // ū = Re(Û e^{iΩt}) = a cos + b sin with a = Re Û, b = −Im Û; nothing else moves.
            assert!(
                (x[3 + d] - z.re).abs() < 1e-12 * scale,
                "Ω = {omega}, a_{d}"
            );
            assert!(
                (x[6 + d] + z.im).abs() < 1e-12 * scale,
                "Ω = {omega}, b_{d}"
            );
        }
        let others = x[..3]
            .iter()
            .chain(&x[9..])
            .fold(0.0, |m: f64, v| m.max(v.abs()));
        assert!(others < 1e-12 * scale, "Ω = {omega}: {others}");
        let response = hb.system().linear_response(omega, 1.0, None);
        for (z, e) in response.iter().zip(&exact) {
            assert!((z - e).norm() < 1e-12 * scale);
        }
    }
}

#[test]
fn the_rk4_period_map_returns_the_state_of_the_complex_solve() {
    let linear = system(DMatrix::zeros(0, 3), vec![]);
    let shooting = Shooting::new(&linear, 800);
    for omega in [0.4, 1.2, 2.1] {
        let exact = complex_solve(omega);
        // u(0) = Re Û, u'(0) = Re(iΩÛ) = −Ω Im Û.
        let x0: Vec<f64> = exact
            .iter()
            .map(|z| z.re)
            .chain(exact.iter().map(|z| -omega * z.im))
            .collect();
        let image = shooting.period_map(&x0, omega);
        let scale = x0.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        let error = image
            .iter()
            .zip(&x0)
            .fold(0.0, |m: f64, (a, b)| m.max((a - b).abs()));
        assert!(error < 1e-8 * scale, "Ω = {omega}: {error}");
    }
}

#[test]
fn the_natural_frequencies_make_k_minus_omega_squared_m_singular() {
    let frequencies = system(DMatrix::zeros(0, 3), vec![]).linear_natural_frequencies();
    assert_eq!(frequencies.len(), 3);
    let (m, k) = (mass(), stiffness());
    for w in &frequencies {
        let singular = (&k - w * w * &m).svd(false, false).singular_values.min();
        assert!(singular < 1e-12 * k.norm(), "Ω = {w}: σ_min = {singular}");
    }
    // The trace of M⁻¹K is the sum of the squares.
    let sum: f64 = frequencies.iter().map(|w| w * w).sum();
    let trace = m.lu().solve(&k).unwrap().trace();
    assert!((sum - trace).abs() < 1e-12 * trace, "{sum} vs {trace}");
}

/// The 3-DOF system with two cubic elements, between DOFs 0 and 1 and along (0, 1, 0.5).
fn nonlinear() -> SecondOrderSystem<Cubic> {
    let j = DMatrix::from_row_slice(2, 3, &[1.0, -1.0, 0.0, 0.0, 1.0, 0.5]);
    system(j, vec![0.4, 0.7])
}

#[test]
fn the_jacobians_with_a_full_mass_and_a_coupled_damping_are_finite_differences() {
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(nonlinear(), layout).unwrap();
    let n = hb.dim();
    let u: Vec<f64> = (0..n)
        .map(|i| 0.3 * ((i * 7 % 11) as f64 / 11.0 - 0.4))
        .collect();
    let residual = |x: &[f64], op: &Operating| {
        let mut r = vec![0.0; n];
        hb.evaluate(x, op, Some(&mut r), None);
        r
    };
    let op = hb.operating_at(1.3);
    let mut jx = DMatrix::zeros(n, n);
    hb.evaluate(&u, &op, None, Some(faer_view(&mut jx)));
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let (mut plus, mut minus) = (u.clone(), u.clone());
        plus[k] += h;
        minus[k] -= h;
        let (rp, rm) = (residual(&plus, &op), residual(&minus, &op));
        for r in 0..n {
            worst = worst.max((jx[(r, k)] - (rp[r] - rm[r]) / (2.0 * h)).abs());
        }
    }
    assert!(worst < 1e-8, "∂R/∂U: {worst}");
    for parameter in [HbParameter::Omega, HbParameter::Eta, HbParameter::Zeta] {
        let value = op.get(parameter, hb.system());
        let (rp, rm) = (
            residual(&u, &op.with(parameter, value + h)),
            residual(&u, &op.with(parameter, value - h)),
        );
        let mut analytic = vec![0.0; n];
        hb.parameter_derivative(&u, &op, parameter, &mut analytic);
        let error = (0..n)
            .map(|r| (analytic[r] - (rp[r] - rm[r]) / (2.0 * h)).abs())
            .fold(0.0, f64::max);
        assert!(error < 1e-8, "∂R/∂{}: {error}", parameter.name());
    }
}

#[test]
fn hill_and_the_monodromy_agree_and_meet_liouville() {
    let layout = HarmonicLayout {
        max_harmonic: 7,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(nonlinear(), layout).unwrap();
    let hill = Hill::new(&hb).unwrap();
    let monodromy = Monodromy::new(&hb);
    let c_over_m = mass().lu().solve(&damping()).unwrap().trace();
    for omega in [0.6, 1.1, 2.0] {
        let op = hb.operating_at(omega);
        let (x, _) = hb.solve_at(hb.low_frequency_guess(&op), &op).unwrap();
        let by_hill = hill.analyse(&x, &op).multipliers();
        let by_monodromy = monodromy.multipliers(&x, &op, 4000);
        assert_eq!(by_hill.len(), 6);
        for mu in &by_hill {
            let nearest = by_monodromy
                .iter()
                .map(|m| (m.0 - mu.0).hypot(m.1 - mu.1))
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-6,
                "Ω = {omega}: {mu:?} is {nearest} from the monodromy's"
            );
        }
        // Π μ = exp(−T tr(M⁻¹C)): no ζ, no rate terms.
        let log = -TAU / omega * c_over_m;
        assert!((liouville::log_product(&hb, &x, &op) - log).abs() < 1e-12 * log.abs());
        for multipliers in [&by_hill, &by_monodromy] {
            let residual = liouville::residual(multipliers, log);
            assert!(residual < 1e-6, "Ω = {omega}: Liouville {residual}");
        }
    }
}
