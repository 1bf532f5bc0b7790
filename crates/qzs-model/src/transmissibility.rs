//! Force/moment transmissibility (paper Eqs. 15-16) of harmonic-balance solutions
//! ([`Transmissibility`]) and of the linear counterpart in closed form.

use periodic::balance::{HarmonicBalance, Operating};
use periodic::law::ForceLaw;
use periodic::layout::Coefficient;
use periodic::system::SecondOrderSystem;

/// Eq. 16: T(i) = 20 log10( |(F̄_0(i) + Ω² a₁(i), Ω² b₁(i))| / |F̄_0(i)| ), from the fundamental
/// coefficients a₁ (cos) and b₁ (sin) of ū. By Eq. 15 the transmitted force's fundamental is
/// F̄_0 + Ω² ū₁ whenever the balance holds, for any number of harmonics. A DOF without forcing
/// (a model file's) is referred to the largest forcing amplitude instead ([`references`]).
pub fn fundamental_db(cos: &[f64], sin: &[f64], omega: f64, excitation: &[f64]) -> Vec<f64> {
    phased_db(cos, sin, omega, excitation, &vec![0.0; excitation.len()])
}

/// Eq. 16 for a first-harmonic forcing of any phase, (F̄_c, F̄_s) per DOF: T(i) =
/// 20 log10(|(F̄_c + Ω² a₁, F̄_s + Ω² b₁)| / |(F̄_c, F̄_s)|), a DOF without forcing referred to the
/// largest |(F̄_c, F̄_s)| ([`references`]).
pub fn phased_db(cos: &[f64], sin: &[f64], omega: f64, fc: &[f64], fs: &[f64]) -> Vec<f64> {
    let w2 = omega * omega;
    let magnitude: Vec<f64> = fc.iter().zip(fs).map(|(c, s)| c.hypot(*s)).collect();
    cos.iter()
        .zip(sin)
        .zip(fc.iter().zip(fs))
        .zip(references(&magnitude))
        .map(|(((a, b), (c, s)), reference)| {
            20.0 * ((c + w2 * a).hypot(s + w2 * b) / reference).log10()
        })
        .collect()
}

/// The force each DOF's transmitted force is referred to: its own forcing amplitude |F̄_0(i)| (of
/// either sign of F̄_0(i)), or for a DOF without forcing the largest amplitude max_j |F̄_0(j)| (so
/// that T stays finite); 1 when no DOF has a first-harmonic forcing (a static or higher-harmonic
/// load only: T is then the transmitted first harmonic itself).
pub fn references(excitation: &[f64]) -> Vec<f64> {
    let largest = excitation.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    let largest = if largest > 0.0 { largest } else { 1.0 };
    excitation
        .iter()
        .map(|f| if *f != 0.0 { f.abs() } else { largest })
        .collect()
}

/// Transmissibility in dB of the linear counterpart: 20 log10 |F̄_0 + Ω² Û| / F̄_0 per DOF.
pub fn linear_db<L: ForceLaw>(
    system: &SecondOrderSystem<L>,
    omega: f64,
    eta: f64,
    zeta: Option<f64>,
) -> Vec<f64> {
    let response = system.linear_response(omega, eta, zeta);
    let cos: Vec<f64> = response.iter().map(|z| z.re).collect();
    let sin: Vec<f64> = response.iter().map(|z| -z.im).collect();
    let excitation = system.forcing.cosine_amplitudes(omega, eta, system.dofs());
    fundamental_db(&cos, &sin, omega, &excitation)
}

/// Transmissibilities of a harmonic-balance solution of the platform (Eqs. 15-17).
pub trait Transmissibility {
    /// Fundamental transmissibility in dB per DOF (Eq. 16) of the solution `u` at `operating`.
    fn transmissibility(&self, u: &[f64], operating: &Operating) -> Vec<f64>;

    /// Transmissibility in dB per DOF from the RMS of the transmitted force over a period
    /// (comparable to Eq. 17): T_RMS = 20 log10(RMS[F̄_T] / RMS[F̄_0 cos Ωt̄]), with
    /// F̄_T = 2ζū' + F̄_R(ū) = F̄_0 cos Ωt̄ − ū'' on the balanced orbit. By Parseval, with the
    /// harmonic k of F̄_T equal to (F̄_0 δ_k1 + (kΩ)² a_k, (kΩ)² b_k) and its mean zero (R_0 = 0),
    /// RMS² = ½ Σ_k |·|². For H = 1 it equals [`Transmissibility::transmissibility`].
    fn transmissibility_rms(&self, u: &[f64], operating: &Operating) -> Vec<f64>;
}

impl<L: ForceLaw> Transmissibility for HarmonicBalance<L> {
    fn transmissibility(&self, u: &[f64], operating: &Operating) -> Vec<f64> {
        let cos = self.block(u, Coefficient::Cos(1)).unwrap_or(&[]);
        let sin = self.block(u, Coefficient::Sin(1)).unwrap_or(&[]);
        let fs = self
            .system()
            .forcing
            .sine_amplitudes(operating.omega, operating.eta, self.dofs());
        phased_db(cos, sin, operating.omega, &self.excitation(operating), &fs)
    }

    fn transmissibility_rms(&self, u: &[f64], operating: &Operating) -> Vec<f64> {
        let n = self.dofs();
        let excitation = self.excitation(operating);
        let mut power = vec![0.0; n];
        for (j, k) in self.harmonic_pairs() {
            let w2 = (k as f64 * operating.omega).powi(2);
            for (d, p) in power.iter_mut().enumerate() {
                let forcing = if k == 1 { excitation[d] } else { 0.0 };
                let (c, s) = (forcing + w2 * u[j * n + d], w2 * u[(j + 1) * n + d]);
                *p += c * c + s * s;
            }
        }
        power
            .iter()
            .zip(references(&excitation))
            .map(|(p, f0)| 10.0 * (p / (f0 * f0)).log10())
            .collect()
    }
}
