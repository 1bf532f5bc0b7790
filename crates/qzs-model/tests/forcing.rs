//! The general forcing η Ω^p [F₀ + Σ_k (F_k^c cos kΩt + F_k^s sin kΩt)] in the balance and the
//! integrator, against closed forms of linear systems and the phase shift of a Duffing orbit.

use continuation::Problem;
use nalgebra::{Complex, DMatrix};
use periodic::balance::{HarmonicBalance, Operating};
use periodic::forcing::{Forcing, ForcingTerm};
use periodic::layout::{Coefficient, HarmonicLayout};
use periodic::shooting::Shooting;
use periodic::system::SecondOrderSystem;
use qzs_model::strut::StrutLaw;

fn at(omega: f64) -> Operating {
    Operating {
        omega,
        zeta: None,
        eta: 1.0,
        gamma: 0.0,
    }
}

fn term(coefficient: Coefficient, per_eta: &[f64]) -> ForcingTerm {
    ForcingTerm {
        coefficient,
        per_eta: per_eta.to_vec(),
    }
}

/// The block of coefficient `c` of the solution `u` of `hb`.
fn block<'a>(hb: &HarmonicBalance<StrutLaw>, u: &'a [f64], c: Coefficient) -> &'a [f64] {
    hb.block(u, c).expect("the layout holds the coefficient")
}

/// m₁ = 1, m₂ = 2, springs 1 (ground–x₁) and 1 (x₁–x₂): K = [[2, −1], [−1, 1]], K⁻¹ =
/// [[1, 1], [1, 2]]; damping 0.1 on each DOF.
fn chain(forcing: Forcing) -> SecondOrderSystem<StrutLaw> {
    let j = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 1.0]);
    let masses = [1.0, 2.0];
    let mut system =
        SecondOrderSystem::from_physical(&masses, &[0.1, 0.1], j, &[0.0, 0.0], StrutLaw::Linear)
            .unwrap();
    system.forcing = forcing.mapped(|v| system.scaling.apply(v));
    system
}

/// F sin Ωt = F cos(Ωt − π/2): the orbit is the cos orbit delayed by a quarter period, so
/// harmonic k's (a, b) turn by kπ/2: (a₁, b₁) → (−b₁, a₁), (a₃, b₃) → (b₃, −a₃). A hardening
/// Duffing oscillator below its resonance (one orbit), H = 3.
#[test]
fn sin_forcing_is_cos_forcing_a_quarter_period_later() {
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: true,
    };
    let law = StrutLaw::Duffing { k1: 1.0, k3: 0.5 };
    let cos = SecondOrderSystem::single_dof(0.05, 0.3, law.clone());
    let mut sin = cos.clone();
    sin.forcing = Forcing {
        terms: vec![term(Coefficient::Sin(1), &[0.3])],
        omega_power: 0,
    };
    let solve = |system: SecondOrderSystem<StrutLaw>| {
        let hb = HarmonicBalance::new(system, layout).unwrap();
        let (u, _) = hb.solve_at(vec![0.0; hb.dim()], &at(0.6)).unwrap();
        (hb, u)
    };
    let (hb, u) = solve(cos);
    let (_, v) = solve(sin);
    let (a1, b1, a3, b3) = (u[0], u[1], u[2], u[3]);
    assert!(
        a1.abs() > 0.1 && a3.abs() > 1e-4,
        "a nonlinear orbit: {u:?}"
    );
    let shifted = [-b1, a1, b3, -a3];
    for (x, y) in v.iter().zip(shifted) {
        assert!((x - y).abs() < 1e-12, "{v:?} vs {shifted:?}");
    }
    assert_eq!(block(&hb, &u, Coefficient::Cos(1)), &[a1]);
}

/// A static load F₀ on the linear chain: the mean is K⁻¹F₀ = (0.3 − 0.2, 0.3 − 0.4) whatever
/// the harmonic load beside it, and the first harmonic is the linear response to F cos Ωt.
#[test]
fn a_static_load_on_a_linear_system_gives_the_static_deflection_in_the_mean() {
    let system = chain(Forcing {
        terms: vec![
            term(Coefficient::Constant, &[0.3, -0.2]),
            term(Coefficient::Cos(1), &[0.1, 0.0]),
        ],
        omega_power: 0,
    });
    let layout = HarmonicLayout {
        max_harmonic: 1,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(system.clone(), layout).unwrap();
    let (u, _) = hb.solve_at(vec![0.0; hb.dim()], &at(0.7)).unwrap();
    let mean = block(&hb, &u, Coefficient::Constant);
    assert!(
        (mean[0] - 0.1).abs() < 1e-14 && (mean[1] + 0.1).abs() < 1e-14,
        "{mean:?}"
    );
    let linear = system.linear_response(0.7, 1.0, None);
    let (cos, sin) = (
        block(&hb, &u, Coefficient::Cos(1)),
        block(&hb, &u, Coefficient::Sin(1)),
    );
    for d in 0..2 {
        assert!(
            (cos[d] - linear[d].re).abs() < 1e-14,
            "{cos:?} vs {linear:?}"
        );
        assert!(
            (sin[d] + linear[d].im).abs() < 1e-14,
            "{sin:?} vs {linear:?}"
        );
    }
}

/// An unbalance x'' + 2ζx' + x = Ω² F cos Ωt (omega_power 2): X = Ω²F / (1 − Ω² + 2iζΩ), x =
/// Re(X e^{iΩt}), so a₁ = Re X and b₁ = −Im X, at H = 1 (exact for a linear system).
#[test]
fn omega_power_scales_the_forcing_as_the_closed_form_of_an_unbalance() {
    let (zeta, force) = (0.04, 0.2);
    let mut system = SecondOrderSystem::single_dof(zeta, force, StrutLaw::Linear);
    system.forcing.omega_power = 2;
    let hb = HarmonicBalance::new(system, HarmonicLayout::FIRST).unwrap();
    for omega in [0.3, 0.9, 1.0, 1.7, 4.0] {
        let x = Complex::new(omega * omega * force, 0.0)
            / Complex::new(1.0 - omega * omega, 2.0 * zeta * omega);
        let (u, _) = hb.solve_at(vec![0.0; 2], &at(omega)).unwrap();
        let scale = x.norm();
        assert!(
            (u[0] - x.re).abs() < 1e-12 * scale && (u[1] + x.im).abs() < 1e-12 * scale,
            "Ω = {omega}: {u:?} vs {x}"
        );
    }
}

/// The time-domain forcing is the balance's: the linear chain under a static load, sin Ωt and
/// cos 3Ωt, scaled by Ω (p = 1), starts on its exact HB orbit (H = 3) and returns to it after one
/// RK4 period of 4000 steps (RK4's error there ~1e-12 of the orbit; a forcing term missing or of
/// the wrong phase would leave it by its share of the orbit).
#[test]
fn the_integrated_forcing_returns_the_balanced_orbit_after_a_period() {
    let system = chain(Forcing {
        terms: vec![
            term(Coefficient::Constant, &[0.05, 0.0]),
            term(Coefficient::Sin(1), &[0.1, -0.05]),
            term(Coefficient::Cos(3), &[0.0, 0.08]),
        ],
        omega_power: 1,
    });
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(system.clone(), layout).unwrap();
    let omega = 0.8;
    let (u, _) = hb.solve_at(vec![0.0; hb.dim()], &at(omega)).unwrap();
    let (x, v) = hb.state_at(&u, omega, 0.0);
    let start: Vec<f64> = x.iter().chain(&v).copied().collect();
    let end = Shooting::new(&system, 4000).period_map(&start, omega);
    let size = start.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
    let moved = start
        .iter()
        .zip(&end)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(size > 0.03, "a nontrivial orbit: {start:?}");
    assert!(moved < 1e-10 * size, "moved {moved:e} of {size}");
}

/// A forcing term outside the layout is refused at construction, not dropped.
#[test]
fn a_forcing_harmonic_outside_the_layout_is_an_error() {
    let mut system = SecondOrderSystem::single_dof(0.05, 0.3, StrutLaw::Linear);
    system.forcing.terms.push(term(Coefficient::Cos(2), &[0.1]));
    let error = HarmonicBalance::new(system, HarmonicLayout::FIRST).unwrap_err();
    assert_eq!(
        error.to_string(),
        "the forcing drives harmonic 2 (Cos(2)), which the layout (H = 1, odd only) does not hold"
    );
}
