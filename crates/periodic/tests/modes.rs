//! Nonlinear modes by the EPMC ([`periodic::modes`]): the analytic Jacobian against central
//! differences, the Duffing backbone against its closed forms (first-harmonic ω² = k₁ + ¾k₃a² at
//! H = 1, the exact elliptic-function frequency at H = 15), and the modal damping of a viscously
//! damped oscillator (ξ = c/(2ω) for one DOF, exactly).

use continuation::{Continuation, Problem, Settings};
use nalgebra::DMatrix;
use periodic::balance::{faer_view, HarmonicBalance};
use periodic::law::ForceLaw;
use periodic::layout::HarmonicLayout;
use periodic::modes::{ModalBalance, ModeError};
use periodic::system::SecondOrderSystem;
use std::f64::consts::PI;

/// f(δ) = k₁δ + k₃δ³ in every element.
#[derive(Debug, Clone)]
struct Duffing {
    k1: f64,
    k3: f64,
}

impl ForceLaw for Duffing {
    fn force(&self, _: usize, d: f64) -> f64 {
        d * (self.k1 + self.k3 * d * d)
    }
    fn stiffness(&self, _: usize, d: f64) -> f64 {
        self.k1 + 3.0 * self.k3 * d * d
    }
    fn degree(&self) -> Option<usize> {
        Some(3)
    }
    fn name(&self) -> &'static str {
        "duffing"
    }
}

fn layout(max_harmonic: usize, odd_only: bool) -> HarmonicLayout {
    HarmonicLayout {
        max_harmonic,
        odd_only,
    }
}

/// x'' + 2ζx' + k₁x + k₃x³ = 0 as an EPMC problem.
fn duffing(zeta: f64, k1: f64, k3: f64, harmonics: HarmonicLayout) -> ModalBalance<Duffing> {
    let system = SecondOrderSystem::single_dof(zeta, 0.0, Duffing { k1, k3 });
    ModalBalance::new(HarmonicBalance::new(system, harmonics).unwrap(), 0).unwrap()
}

/// The backbone from a = 10^from to 10^to, starting on the linear mode.
fn backbone<L: ForceLaw>(modal: &ModalBalance<L>, from: f64, to: f64) -> continuation::Branch {
    let (start, _) = modal.linear_mode(1).unwrap();
    let settings = Settings {
        ds_max: 0.05,
        ..Settings::default()
    };
    Continuation::new(modal, settings)
        .and_then(|mut engine| engine.run(&start, from, to))
        .unwrap()
}

/// The complete elliptic integral of the first kind K(m), by the arithmetic-geometric mean
/// (quadratic convergence: 8 iterations reach round-off for m ≤ 0.5).
fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut g) = (1.0f64, (1.0 - m).sqrt());
    for _ in 0..8 {
        (a, g) = (0.5 * (a + g), (a * g).sqrt());
    }
    assert!((a - g).abs() <= 4.0 * f64::EPSILON * a);
    PI / (2.0 * a)
}

#[test]
fn the_jacobian_equals_central_differences() {
    // Two masses (M full), a grounded cubic spring and a coupling one, damping ratios and a
    // coupled damper: every term of the EPMC residual, at an even layout (mean included).
    let j = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 1.0, -1.0]);
    let mass = DMatrix::from_row_slice(2, 2, &[2.0, 0.3, 0.3, 1.0]);
    let damping = DMatrix::from_row_slice(2, 2, &[0.05, -0.01, -0.01, 0.03]);
    let stiffness = DMatrix::from_row_slice(2, 2, &[1.5, -0.5, -0.5, 0.8]);
    let system = SecondOrderSystem::from_matrices(
        &mass,
        &damping,
        &stiffness,
        j,
        &[0.0, 0.0],
        Duffing { k1: 0.2, k3: 0.7 },
    )
    .unwrap();
    let modal =
        ModalBalance::new(HarmonicBalance::new(system, layout(3, false)).unwrap(), 1).unwrap();
    let dim = modal.dim();
    let y: Vec<f64> = (0..dim)
        .map(|i| 0.3 * ((i as f64 * 1.7).sin() + 0.2))
        .collect();
    let p = [-0.4];
    let mut jx = DMatrix::zeros(dim, dim);
    let (mut residual, mut jp) = (vec![0.0; dim], vec![0.0; dim]);
    modal.residual_and_jacobian(&y, &p, 0, &mut residual, faer_view(&mut jx), &mut jp);
    let h = 1e-6;
    let (mut plus, mut minus) = (vec![0.0; dim], vec![0.0; dim]);
    let mut worst: f64 = 0.0;
    for c in 0..=dim {
        let (mut yp, mut ym, mut pp, mut pm) = (y.clone(), y.clone(), p, p);
        if c < dim {
            yp[c] += h;
            ym[c] -= h;
        } else {
            pp[0] += h;
            pm[0] -= h;
        }
        modal.residual(&yp, &pp, &mut plus);
        modal.residual(&ym, &pm, &mut minus);
        for r in 0..dim {
            let fd = (plus[r] - minus[r]) / (2.0 * h);
            let analytic = if c < dim { jx[(r, c)] } else { jp[r] };
            worst = worst.max((fd - analytic).abs() / (1.0 + analytic.abs()));
        }
    }
    assert!(worst < 1e-7, "worst relative difference {worst:e}");
    // The standalone Jacobian and ∂/∂λ are the combined call's.
    let mut alone = DMatrix::zeros(dim, dim);
    modal.jacobian(&y, &p, faer_view(&mut alone));
    let mut jp_alone = vec![0.0; dim];
    modal.parameter_derivative(&y, &p, 0, &mut jp_alone);
    assert_eq!(alone, jx);
    assert_eq!(jp_alone, jp);
}

#[test]
fn a_conservative_duffing_backbone_at_one_harmonic_is_the_first_harmonic_closed_form() {
    let (k1, k3) = (1.0, 0.5);
    let modal = duffing(0.0, k1, k3, layout(1, true));
    let branch = backbone(&modal, -3.0, 0.3);
    assert!(branch.points.len() > 20);
    let last = branch.points.last().unwrap();
    assert!(
        (last.lambda - 0.3).abs() < 1e-12,
        "stopped at λ = {}",
        last.lambda
    );
    for point in &branch.points {
        let a = 10f64.powf(point.lambda);
        let (cos1, sin1, omega, xi) = (point.x[0], point.x[1], point.x[2], point.x[3]);
        // Unit modal mass and the phase: x = a cos ωt.
        assert!((cos1 - 1.0).abs() < 1e-12 && sin1.abs() < 1e-12);
        let expected = (k1 + 0.75 * k3 * a * a).sqrt();
        assert!(
            (omega - expected).abs() < 1e-12 * expected,
            "a = {a}: ω = {omega}, closed form {expected}"
        );
        assert!(xi.abs() < 1e-12, "a conservative mode has ξ = {xi:e}");
    }
}

#[test]
fn the_backbone_converges_with_harmonics_to_the_exact_duffing_frequency() {
    // ω = π√(k₁ + k₃A²) / (2K(m)), m = k₃A²/(2(k₁ + k₃A²)), A = max|x| = |x(0)| (x' = 0 at t = 0).
    let (k1, k3) = (1.0, 0.5);
    let modal = duffing(0.0, k1, k3, layout(15, true));
    let branch = backbone(&modal, -2.0, 0.3);
    let mut worst: f64 = 0.0;
    for point in &branch.points {
        let a = 10f64.powf(point.lambda);
        let len = modal.shape_len();
        // x(0) = a Σ_k a_k: the cos blocks are the even positions of the odd layout.
        let peak = a * (0..len).step_by(2).map(|j| point.x[j]).sum::<f64>().abs();
        let omega0 = (k1 + k3 * peak * peak).sqrt();
        let m = k3 * peak * peak / (2.0 * (k1 + k3 * peak * peak));
        let exact = PI * omega0 / (2.0 * elliptic_k(m));
        worst = worst.max((point.x[len] - exact).abs() / exact);
    }
    let last = branch.points.last().unwrap();
    let peak = 10f64.powf(last.lambda);
    assert!(peak > 1.9, "the branch reaches a = {peak}");
    assert!(worst < 1e-8, "worst relative error {worst:e}");
}

#[test]
fn a_viscously_damped_oscillator_has_modal_damping_c_over_two_omega() {
    // One DOF, c = 2ζ: the EPMC term cancels the damping exactly when 2ωξ = 2ζ, at every amplitude;
    // ω is the conservative backbone's (H = 1 closed form).
    let (zeta, k1, k3) = (0.03, 1.0, 0.5);
    let modal = duffing(zeta, k1, k3, layout(1, true));
    let (start, omega_linear) = modal.linear_mode(1).unwrap();
    assert!((omega_linear - 1.0).abs() < 1e-15 && (start[3] - zeta).abs() < 1e-15);
    let branch = backbone(&modal, -3.0, 0.0);
    for point in &branch.points {
        let a = 10f64.powf(point.lambda);
        let (omega, xi) = (point.x[2], point.x[3]);
        let expected = (k1 + 0.75 * k3 * a * a).sqrt();
        assert!((omega - expected).abs() < 1e-12 * expected);
        assert!(
            (xi - zeta / omega).abs() < 1e-12,
            "ξ = {xi}, ζ/ω = {}",
            zeta / omega
        );
    }
}

#[test]
fn bad_modes_and_phase_dofs_are_refused() {
    let system = SecondOrderSystem::single_dof(0.0, 0.0, Duffing { k1: 1.0, k3: 0.0 });
    let balance = HarmonicBalance::new(system, layout(3, true)).unwrap();
    assert_eq!(
        ModalBalance::new(balance.clone(), 1).unwrap_err(),
        ModeError::NoSuchDof { dof: 1, dofs: 1 }
    );
    let modal = ModalBalance::new(balance, 0).unwrap();
    assert_eq!(
        modal.linear_mode(2).unwrap_err(),
        ModeError::NoSuchMode { mode: 2, modes: 1 }
    );
    assert_eq!(
        modal.linear_mode(2).unwrap_err().to_string(),
        "mode 2 does not exist; the system has modes 1 to 1"
    );
    // A pure cubic spring has no slope at rest: no linear mode to start from.
    let cubic = SecondOrderSystem::single_dof(0.0, 0.0, Duffing { k1: 0.0, k3: 1.0 });
    let balance = HarmonicBalance::new(cubic, layout(3, true)).unwrap();
    assert_eq!(
        ModalBalance::new(balance, 0)
            .unwrap()
            .linear_mode(1)
            .unwrap_err(),
        ModeError::NoStiffness { mode: 1 }
    );
}
