//! Force/moment transmissibility (paper Eqs. 15-16) and the linear counterpart in closed form.

use crate::system::StrutSystem;
use nalgebra::{Complex, DMatrix, DVector};

/// Eq. 16: T(i) = 20 log10( |(F̄_0(i) + Ω² a₁(i), Ω² b₁(i))| / F̄_0(i) ), from the fundamental
/// coefficients a₁ (cos) and b₁ (sin) of ū. By Eq. 15 the transmitted force's fundamental is
/// F̄_0 + Ω² ū₁ whenever the balance holds, for any number of harmonics.
pub fn fundamental_db(cos: &[f64], sin: &[f64], omega: f64, excitation: &[f64]) -> Vec<f64> {
    let w2 = omega * omega;
    cos.iter()
        .zip(sin)
        .zip(excitation)
        .map(|((a, b), f0)| 20.0 * ((f0 + w2 * a).hypot(w2 * b) / f0).log10())
        .collect()
}

/// Complex amplitudes Û of the linear counterpart (f̄ = x̄), ū = Re(Û e^{iΩt̄}):
/// (K̄ − Ω² I + 2iΩ diag ζ) Û = η F̄_0/η. `zeta`, when set, replaces every ζ_i.
pub fn linear_response(
    system: &StrutSystem,
    omega: f64,
    eta: f64,
    zeta: Option<f64>,
) -> Vec<Complex<f64>> {
    let n = system.dofs();
    let stiffness = system.linear_stiffness();
    let dynamic = DMatrix::from_fn(n, n, |r, c| {
        let mut entry = Complex::new(stiffness[(r, c)], 0.0);
        if r == c {
            entry += Complex::new(-omega * omega, 2.0 * omega * zeta.unwrap_or(system.zeta[r]));
        }
        entry
    });
    let load = DVector::from_iterator(
        n,
        system
            .excitation_per_eta
            .iter()
            .map(|f| Complex::new(f * eta, 0.0)),
    );
    dynamic
        .lu()
        .solve(&load)
        .map(|u| u.iter().copied().collect())
        .unwrap_or_else(|| vec![Complex::new(f64::NAN, f64::NAN); n])
}

/// Transmissibility in dB of the linear counterpart: 20 log10 |F̄_0 + Ω² Û| / F̄_0 per DOF.
pub fn linear_db(system: &StrutSystem, omega: f64, eta: f64, zeta: Option<f64>) -> Vec<f64> {
    let response = linear_response(system, omega, eta, zeta);
    let cos: Vec<f64> = response.iter().map(|z| z.re).collect();
    let sin: Vec<f64> = response.iter().map(|z| -z.im).collect();
    let excitation: Vec<f64> = system.excitation_per_eta.iter().map(|f| f * eta).collect();
    fundamental_db(&cos, &sin, omega, &excitation)
}
