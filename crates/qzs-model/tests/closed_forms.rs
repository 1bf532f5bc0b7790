//! The harmonic balance against closed forms: the single-DOF cubic oscillator's amplitude
//! equation, the linear counterpart's complex frequency response, and the similarity law of the
//! pure cubic law.

mod common;

use approx::assert_abs_diff_eq;
use common::{newton, Lcg};
use continuation::Problem;
use itertools::Itertools;
use nalgebra::{Complex, DMatrix, SymmetricEigen};
use periodic::balance::{HarmonicBalance, HbParameter, Operating};
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::strut::StrutLaw;
use qzs_model::transmissibility::Transmissibility;

/// x'' + 2ζx' + γx³ = F cos Ωt with x = a cos Ωt + b sin Ωt: balancing cos and sin gives
/// R₁ = −Ω²a + 2ζΩb + ¾γa(a²+b²) − F, R₂ = −Ω²b − 2ζΩa + ¾γb(a²+b²),
/// and on solutions [(¾γA² − Ω²)A]² + (2ζΩA)² = F² with A² = a² + b².
#[test]
fn single_dof_cubic_residual_is_the_closed_form_amplitude_equation() {
    let (zeta, gamma, force) = (0.01, 1.0, 0.05);
    let hb = HarmonicBalance::new(
        SecondOrderSystem::single_dof(zeta, force, StrutLaw::Cubic { gamma }),
        HarmonicLayout::FIRST,
    )
    .unwrap();
    let mut rng = Lcg(11);
    for _ in 0..20 {
        let (a, b, omega) = (rng.next(), rng.next(), 0.1 + 2.0 * rng.next().abs());
        let mut r = [0.0; 2];
        hb.residual(&[a, b], &common::at_omega(&hb, omega), &mut r);
        let r2 = a * a + b * b;
        assert_abs_diff_eq!(
            r[0],
            -omega * omega * a + 2.0 * zeta * omega * b + 0.75 * gamma * a * r2 - force,
            epsilon = 1e-14
        );
        assert_abs_diff_eq!(
            r[1],
            -omega * omega * b - 2.0 * zeta * omega * a + 0.75 * gamma * b * r2,
            epsilon = 1e-14
        );
    }
    // Solutions: choose A, solve the amplitude equation for Ω² (a quadratic), rebuild (a, b).
    for amplitude in [0.05, 0.2, 0.5, 1.0, 2.0] {
        let kappa0 = 0.75 * gamma * amplitude * amplitude;
        // (κ0 − s)² + 4ζ² s = (F/A)², s = Ω²: s² − (2κ0 − 4ζ²) s + κ0² − (F/A)² = 0.
        let p = 2.0 * kappa0 - 4.0 * zeta * zeta;
        let q = kappa0 * kappa0 - (force / amplitude).powi(2);
        let discriminant = p * p - 4.0 * q;
        for s in [
            (p + discriminant.sqrt()) / 2.0,
            (p - discriminant.sqrt()) / 2.0,
        ]
        .into_iter()
        .filter(|s| *s > 0.0 && discriminant >= 0.0)
        {
            let omega = s.sqrt();
            let kappa = kappa0 - s;
            let denominator = kappa * kappa + 4.0 * zeta * zeta * s;
            let (a, b) = (
                force * kappa / denominator,
                force * 2.0 * zeta * omega / denominator,
            );
            assert_abs_diff_eq!(a.hypot(b), amplitude, epsilon = 1e-12);
            let mut r = [0.0; 2];
            hb.residual(&[a, b], &common::at_omega(&hb, omega), &mut r);
            // Terms are O(max(A³, Ω²A)); the tolerance is a few ulps of them.
            let tolerance = 1e-14 * (0.75 * gamma * amplitude.powi(3) + s * amplitude).max(force);
            assert!(
                r[0].abs() < tolerance && r[1].abs() < tolerance,
                "A = {amplitude}, Ω = {omega}: residual {r:?}"
            );
        }
    }
}

/// Modal superposition, independent of the library's direct complex solve: for uniform ζ,
/// K = D JᵀJ = D^{1/2} S D^{-1/2} with S symmetric, so Û = Σ_r φ_r (ψ_rᵀ F̄_0) / (λ_r − Ω² + 2iζΩ).
fn modal_response(
    system: &SecondOrderSystem<StrutLaw>,
    omega: f64,
    eta: f64,
    zeta: f64,
) -> Vec<Complex<f64>> {
    let root: Vec<f64> = system
        .scaling
        .root()
        .unwrap()
        .diagonal()
        .iter()
        .copied()
        .collect();
    let j = &system.elongation;
    let s = DMatrix::from_fn(6, 6, |r, c| root[r] * (j.transpose() * j)[(r, c)] * root[c]);
    let eigen = SymmetricEigen::new(s);
    let mut u = vec![Complex::new(0.0, 0.0); 6];
    for mode in 0..6 {
        let v = eigen.eigenvectors.column(mode);
        let participation: f64 = (0..6)
            .map(|d| v[d] * system.forcing.terms[0].per_eta[d] * eta / root[d])
            .sum();
        let denominator = Complex::new(eigen.eigenvalues[mode] - omega * omega, 2.0 * zeta * omega);
        for d in 0..6 {
            u[d] += Complex::new(root[d] * v[d] * participation, 0.0) / denominator;
        }
    }
    u
}

#[test]
fn linear_transmissibility_equals_modal_closed_form_and_the_linear_hb_solution() {
    let params = Params::paper();
    let system = platform(&params).with_law(StrutLaw::Linear);
    let hb = HarmonicBalance::new(system.clone(), HarmonicLayout::FIRST).unwrap();
    for omega in [0.01, 0.3, 0.7393, 1.0, 2.0, 3.5355, 10.0] {
        let direct = system.linear_response(omega, 0.01, None);
        let modal = modal_response(&system, omega, 0.01, 0.1);
        for (x, y) in direct.iter().zip_eq(&modal) {
            assert!(
                (x - y).norm() < 1e-12 * y.norm().max(1e-6),
                "Ω = {omega}: {x} vs {y}"
            );
        }
        let u: Vec<f64> = direct
            .iter()
            .map(|z| z.re)
            .chain(direct.iter().map(|z| -z.im))
            .collect();
        let mut r = vec![0.0; 12];
        hb.residual(&u, &common::at_omega(&hb, omega), &mut r);
        assert!(
            r.iter().all(|v| v.abs() < 1e-15),
            "Ω = {omega}: HB residual {r:?}"
        );
        let closed = qzs_model::transmissibility::linear_db(&system, omega, 0.01, None);
        let from_modal: Vec<f64> = modal
            .iter()
            .zip_eq(&system.forcing.terms[0].per_eta)
            .map(|(z, f)| {
                20.0 * ((Complex::new(f * 0.01, 0.0) + omega * omega * z).norm() / (f * 0.01))
                    .log10()
            })
            .collect();
        for (a, b) in closed.iter().zip_eq(&from_modal) {
            assert_abs_diff_eq!(*a, *b, epsilon = 1e-9);
        }
    }
}

#[test]
fn linear_counterpart_resonates_at_its_natural_frequencies() {
    let system = platform(&Params::paper()).with_law(StrutLaw::Linear);
    // T_Fz peaks at Ω = 1 (the vertical mode), where |T| ≈ 1/(2ζ) = 5 → 14 dB.
    let peak = qzs_model::transmissibility::linear_db(&system, 1.0, 0.01, None)[2];
    assert!(
        (peak - 20.0 * (1.0f64 + 0.04).sqrt().log10() - 20.0 * 5.0f64.log10()).abs() < 0.05,
        "T_Fz(1) = {peak}"
    );
}

/// Similarity of the pure cubic law: with v(t̄) = u(t̄/c)/c, v'' + 2(ζ/c)v' + F̄_R(v) = (η/c³)F̄_0 cos(Ωt̄/c)
/// because F̄_R is homogeneous of degree 3. Hence R(U/c; Ω/c, ζ/c, η/c³) = R(U; Ω, ζ, η)/c³ for every U,
/// and solutions map to solutions with the same transmissibility.
#[test]
fn similarity_law_of_the_pure_cubic_law() {
    let params = Params::paper();
    let hb = HarmonicBalance::new(platform(&params), HarmonicLayout::FIRST).unwrap();
    let gamma = params.gamma();
    let mut rng = Lcg(5);
    for c in [0.5, 2.0, 3.7] {
        let u = rng.vector(12, 0.3);
        let base = Operating {
            omega: 0.37,
            zeta: Some(0.02),
            eta: 0.01,
            gamma,
        };
        let scaled = Operating {
            omega: 0.37 / c,
            zeta: Some(0.02 / c),
            eta: 0.01 / c.powi(3),
            gamma,
        };
        let (mut r, mut rs) = (vec![0.0; 12], vec![0.0; 12]);
        hb.evaluate(&u, &base, Some(&mut r), None);
        let us: Vec<f64> = u.iter().map(|x| x / c).collect();
        hb.evaluate(&us, &scaled, Some(&mut rs), None);
        for (a, b) in r.iter().zip_eq(&rs) {
            assert_abs_diff_eq!(a / c.powi(3), *b, epsilon = 1e-15);
        }
        // A real solution and its image, each found by Newton from independent guesses.
        let solve = |op: Operating| {
            newton(
                &hb,
                hb.low_frequency_guess(&op.with(HbParameter::Omega, 1e-3)),
                &hb.parameters_of(&op),
            )
        };
        let base = Operating { omega: 2.0, ..base };
        let scaled = Operating {
            omega: 2.0 / c,
            ..scaled
        };
        let (solution, image) = (solve(base), solve(scaled));
        for (x, y) in solution.iter().zip_eq(&image) {
            assert!(
                (x / c - y).abs() < 1e-10 * solution.iter().map(|v| v.abs()).fold(0.0, f64::max)
            );
        }
        let (t, ts) = (
            hb.transmissibility(&solution, &base),
            hb.transmissibility(&image, &scaled),
        );
        for (a, b) in t.iter().zip_eq(&ts) {
            assert_abs_diff_eq!(*a, *b, epsilon = 1e-9);
        }
    }
}

#[test]
fn low_frequency_guess_solves_the_quasi_static_balance() {
    let params = Params::paper();
    let hb = HarmonicBalance::new(platform(&params), HarmonicLayout::FIRST).unwrap();
    let operating = hb.operating_at(0.0);
    let guess = hb.low_frequency_guess(&operating);
    let mut r = vec![0.0; 12];
    hb.evaluate(&guess, &operating, Some(&mut r), None);
    assert!(r.iter().all(|v| v.abs() < 1e-15), "{r:?}");
    assert!(guess.iter().any(|v| v.abs() > 1e-3));
}

/// With one harmonic, strut i elongates as δ_i(t̄) = a_i cos Ωt̄ + b_i sin Ωt̄ with a = J Ū₁ and
/// b = J Ū₂, so its extremes over a period are ±√(a_i² + b_i²): `strut_stroke` must give the
/// largest of them, to the sampling error 1 − cos(π/N) of N phases.
#[test]
fn strut_stroke_of_one_harmonic_is_the_amplitude_of_j_u() {
    let hb = HarmonicBalance::new(platform(&Params::paper()), HarmonicLayout::FIRST).unwrap();
    let j = &hb.system().elongation;
    let mut rng = Lcg(5);
    for _ in 0..10 {
        let u = rng.vector(12, 2.0);
        let amplitude = (0..6)
            .map(|i| {
                let dot = |block: &[f64]| (0..6).map(|d| j[(i, d)] * block[d]).sum::<f64>();
                dot(&u[..6]).hypot(dot(&u[6..]))
            })
            .fold(0.0, f64::max);
        let samples = 720;
        let (min, max) = hb.strut_stroke(&u, 0.3, samples);
        let sampling = amplitude * (1.0 - (std::f64::consts::PI / samples as f64).cos());
        assert!(
            max <= amplitude + 1e-12 && max >= amplitude - sampling - 1e-12,
            "{max} {amplitude}"
        );
        // The orbit is odd in time-shift by half a period: min = −max.
        assert_abs_diff_eq!(min, -max, epsilon = 1e-12);
    }
}
