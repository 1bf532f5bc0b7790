//! The external forcing of a [`crate::system::SecondOrderSystem`], mass-normalised:
//!
//! f̄_ex(t̄) = η Ω^p [F̄_0 + Σ_k (F̄_k^c cos kΩt̄ + F̄_k^s sin kΩt̄)],
//!
//! a static load, any harmonics and a power p of Ω (p = 2 for an unbalance or a base
//! displacement). Each term is one Fourier coefficient of the layout ([`Coefficient`]) with one
//! amplitude per DOF per unit η. The harmonic balance puts a term into its coefficient's rows
//! (∂/∂η = Ω^p F̄, ∂/∂Ω = η p Ω^{p−1} F̄); the integrator tabulates f̄_ex at its step phases
//! from [`Forcing::basis`].

use crate::layout::{Coefficient, HarmonicLayout};
use nalgebra::Complex;

/// One term of the forcing: the coefficient it drives and its amplitudes per DOF per unit η.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcingTerm {
    /// The Fourier coefficient: the static load, cos kΩt̄ or sin kΩt̄.
    pub coefficient: Coefficient,
    /// Amplitude per DOF per unit η (mass-normalised).
    pub per_eta: Vec<f64>,
}

/// The forcing η Ω^p Σ_terms F̄ e(t̄) (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Forcing {
    /// The terms; a coefficient appears at most once.
    pub terms: Vec<ForcingTerm>,
    /// The power p of Ω that scales every term.
    pub omega_power: i32,
}

impl Forcing {
    /// The paper's forcing F̄ cos Ωt̄ (one term, p = 0) with amplitudes `per_eta` per unit η.
    pub fn cosine(per_eta: Vec<f64>) -> Self {
        Forcing {
            terms: vec![ForcingTerm {
                coefficient: Coefficient::Cos(1),
                per_eta,
            }],
            omega_power: 0,
        }
    }

    /// The forcing with every term's amplitudes v replaced by `map(v)` (e.g. M⁻¹ v, the
    /// mass-normalised forcing of a physical one).
    pub fn mapped(&self, map: impl Fn(&[f64]) -> Vec<f64>) -> Self {
        Forcing {
            terms: self
                .terms
                .iter()
                .map(|t| ForcingTerm {
                    coefficient: t.coefficient,
                    per_eta: map(&t.per_eta),
                })
                .collect(),
            omega_power: self.omega_power,
        }
    }

    /// The factor η Ω^p of every term.
    pub fn scale(&self, omega: f64, eta: f64) -> f64 {
        eta * omega.powi(self.omega_power)
    }

    /// ∂(η Ω^p)/∂Ω = η p Ω^{p−1}.
    pub fn scale_omega_derivative(&self, omega: f64, eta: f64) -> f64 {
        eta * f64::from(self.omega_power) * omega.powi(self.omega_power - 1)
    }

    /// The amplitudes per unit η of `coefficient`, if the forcing has that term.
    pub fn amplitudes(&self, coefficient: Coefficient) -> Option<&[f64]> {
        self.terms
            .iter()
            .find(|t| t.coefficient == coefficient)
            .map(|t| t.per_eta.as_slice())
    }

    /// The first coefficient of the forcing that `layout` does not hold.
    pub fn missing_in(&self, layout: HarmonicLayout) -> Option<Coefficient> {
        self.terms
            .iter()
            .map(|t| t.coefficient)
            .find(|c| layout.index_of(*c).is_none())
    }

    /// The terms that `layout` holds (the forcing of a lower-order approximation).
    pub fn restricted_to(&self, layout: HarmonicLayout) -> Self {
        Forcing {
            terms: self
                .terms
                .iter()
                .filter(|t| layout.index_of(t.coefficient).is_some())
                .cloned()
                .collect(),
            omega_power: self.omega_power,
        }
    }

    /// The cos Ωt̄ amplitudes η Ω^p F̄_1^c per DOF of `dofs` (zeros without that term).
    pub fn cosine_amplitudes(&self, omega: f64, eta: f64, dofs: usize) -> Vec<f64> {
        let scale = self.scale(omega, eta);
        match self.amplitudes(Coefficient::Cos(1)) {
            Some(f) => f.iter().map(|f| scale * f).collect(),
            None => vec![0.0; dofs],
        }
    }

    /// The sin Ωt̄ amplitudes η Ω^p F̄_1^s per DOF of `dofs` (zeros without that term).
    pub fn sine_amplitudes(&self, omega: f64, eta: f64, dofs: usize) -> Vec<f64> {
        let scale = self.scale(omega, eta);
        match self.amplitudes(Coefficient::Sin(1)) {
            Some(f) => f.iter().map(|f| scale * f).collect(),
            None => vec![0.0; dofs],
        }
    }

    /// The first-harmonic phasor per DOF, f̄ = Re(F̂ e^{iΩt̄}) with F̂ = η Ω^p (F̄_1^c − i F̄_1^s).
    pub fn first_harmonic_phasor(&self, omega: f64, eta: f64, dofs: usize) -> Vec<Complex<f64>> {
        let cos = self.cosine_amplitudes(omega, eta, dofs);
        let mut phasor: Vec<Complex<f64>> = cos.iter().map(|c| Complex::new(*c, 0.0)).collect();
        if self.amplitudes(Coefficient::Sin(1)).is_some() {
            for (z, s) in phasor
                .iter_mut()
                .zip(self.sine_amplitudes(omega, eta, dofs))
            {
                z.im -= s;
            }
        }
        phasor
    }

    /// The largest |η Ω^p F̄| over every term and DOF (the forcing's size).
    pub fn largest(&self, omega: f64, eta: f64) -> f64 {
        let scale = self.scale(omega, eta).abs();
        self.terms
            .iter()
            .flat_map(|t| &t.per_eta)
            .fold(0.0_f64, |m, f| m.max(scale * f.abs()))
    }

    /// The basis value of `coefficient` at phase θ = Ωt̄: 1, cos kθ or sin kθ.
    pub fn basis(coefficient: Coefficient, theta: f64) -> f64 {
        match coefficient {
            Coefficient::Constant => 1.0,
            Coefficient::Cos(k) => (k as f64 * theta).cos(),
            Coefficient::Sin(k) => (k as f64 * theta).sin(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_term() -> Forcing {
        Forcing {
            terms: vec![
                ForcingTerm {
                    coefficient: Coefficient::Constant,
                    per_eta: vec![0.5, 0.0],
                },
                ForcingTerm {
                    coefficient: Coefficient::Sin(3),
                    per_eta: vec![0.0, 2.0],
                },
            ],
            omega_power: 2,
        }
    }

    /// η Ω² = 0.9 at η = 0.1, Ω = 3; sin 3θ at θ = 0.2 is sin 0.6; the largest term 0.9 · 2.
    #[test]
    fn scale_basis_and_size() {
        let f = two_term();
        assert!((f.scale(3.0, 0.1) - 0.9).abs() < 1e-15);
        assert!((Forcing::basis(Coefficient::Sin(3), 0.2) - 0.6_f64.sin()).abs() < 1e-15);
        assert_eq!(Forcing::basis(Coefficient::Constant, 0.2), 1.0);
        assert!((f.largest(3.0, 0.1) - 1.8).abs() < 1e-15);
    }

    /// d(η Ω^p)/dΩ against the central difference at Ω = 1.7.
    #[test]
    fn scale_derivative_matches_a_difference() {
        let f = two_term();
        let h = 1e-6;
        let fd = (f.scale(1.7 + h, 0.3) - f.scale(1.7 - h, 0.3)) / (2.0 * h);
        assert!((f.scale_omega_derivative(1.7, 0.3) - fd).abs() < 1e-8);
        assert_eq!(f.scale_omega_derivative(1.7, 0.3), 0.3 * 2.0 * 1.7);
    }

    #[test]
    fn an_odd_layout_lacks_the_static_load() {
        let f = two_term();
        assert_eq!(
            f.missing_in(HarmonicLayout::FIRST),
            Some(Coefficient::Constant)
        );
        let even = HarmonicLayout {
            max_harmonic: 3,
            odd_only: false,
        };
        assert_eq!(f.missing_in(even), None);
        assert_eq!(f.restricted_to(HarmonicLayout::FIRST).terms.len(), 0);
    }
}
