//! Liouville's formula, the check every Floquet result of a balance orbit passes.
//!
//! For z' = A(t̄) z, A = [0 I; −K(t̄) −(2ζ + C̄ + C(t̄))] (C̄ = M⁻¹C the linear part's damping, C
//! the damping of elements that depend on the elongation rate, C = Σ_i ∂f_i/∂δ̇_i D J_i J_iᵀ),
//! det Φ(T) = exp ∫₀ᵀ tr A dt̄, so the 2n multipliers satisfy
//!
//!   Π_i μ_i = exp(−∫₀ᵀ tr(2ζ + C̄ + C(t̄)) dt̄)
//!           = exp(−T (Σ_d 2ζ_d + tr C̄ + ⟨Σ_i ∂f_i/∂δ̇_i J_iᵀ D J_i⟩)),
//!
//! ⟨·⟩ the mean over the period. A selection of Hill's method that counts one multiplier twice,
//! or a monodromy matrix integrated too coarsely, breaks it. The residual compares the complex
//! product, so a conjugate missing for a copy of its partner (the same modulus, the phase twice)
//! shows as well as a modulus counted twice.

use crate::balance::{HarmonicBalance, Operating};
use crate::law::ForceLaw;
use std::f64::consts::TAU;

/// Samples per period of the mean of the rate-dependent damping's trace, at least; more for a
/// high harmonic order (8 per harmonic): the trapezoid rule of a periodic function is exact for
/// harmonics below the sample count.
const MIN_SAMPLES: usize = 64;

/// ln Π_i μ_i = −∫₀ᵀ tr(M⁻¹C(t̄)) dt̄ for the HB solution `u` of `hb` at `operating` (module
/// documentation): −T (Σ_d 2ζ_d + tr C̄), plus the mean trace of the rate-dependent elements'
/// damping for a law that depends on the rate.
pub fn log_product<L: ForceLaw>(hb: &HarmonicBalance<L>, u: &[f64], operating: &Operating) -> f64 {
    let system = hb.system();
    let zeta: f64 = match operating.zeta {
        Some(z) => z * system.zeta.len() as f64,
        None => system.zeta.iter().sum(),
    };
    let period = TAU / operating.omega;
    let mut trace = 2.0 * zeta;
    if let Some(linear) = &system.linear {
        trace += linear.damping.trace();
    }
    if hb.depends_on_rate() {
        trace += mean_rate_damping(hb, u, operating);
    }
    -period * trace
}

/// ⟨Σ_i ∂f_i/∂δ̇_i(δ_i, δ̇_i) J_iᵀ D J_i⟩ over the period, by the trapezoid rule on equally spaced
/// phases (small kinematics: δ = J ū).
fn mean_rate_damping<L: ForceLaw>(
    hb: &HarmonicBalance<L>,
    u: &[f64],
    operating: &Operating,
) -> f64 {
    let system = hb.system();
    let j = &system.elongation;
    let law = system.law.with_gamma(operating.gamma);
    let (rows, projections) = (system.elongation_rows(), system.projections());
    let n = j.ncols().max(1);
    let weights: Vec<f64> = rows
        .chunks_exact(n)
        .zip(projections.chunks_exact(n))
        .map(|(row, projection)| row.iter().zip(projection).map(|(a, b)| a * b).sum())
        .collect();
    let samples = MIN_SAMPLES.max(8 * hb.layout().max_harmonic);
    let mut sum = 0.0;
    for s in 0..samples {
        let (x, v) = hb.state_at(u, operating.omega, TAU * s as f64 / samples as f64);
        for (i, w) in weights.iter().enumerate() {
            let row = j.row(i);
            let delta: f64 = row.iter().zip(&x).map(|(a, b)| a * b).sum();
            let rate: f64 = row.iter().zip(&v).map(|(a, b)| a * b).sum();
            sum += law.force_rate(i, delta, rate).2 * w;
        }
    }
    sum / samples as f64
}

/// |Π_i μ_i / exp(`log_product`) − 1|: the relative residual of Liouville's formula for the
/// multipliers `multipliers` (re, im), taken over their complex product.
pub fn residual(multipliers: &[(f64, f64)], log_product: f64) -> f64 {
    let (mut log, mut phase) = (0.0, 0.0);
    for &(re, im) in multipliers {
        log += re.hypot(im).ln();
        phase += im.atan2(re);
    }
    let excess = log - log_product;
    let (sin, cos) = phase.sin_cos();
    (excess.exp() * cos - 1.0).hypot(excess.exp() * sin)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A conjugate pair and two real negative multipliers give their product; a pair's
    /// multiplier taken twice (its conjugate missing: the phase doubled) or a real one counted
    /// twice do not.
    #[test]
    fn the_residual_sees_a_missing_conjugate_and_a_double_count() {
        let pair = [(0.3, 0.4), (0.3, -0.4)];
        let negative = [(-0.8, 0.0), (-0.3, 0.0)];
        let all = [pair[0], pair[1], negative[0], negative[1]];
        let log = (0.25f64 * 0.24).ln();
        assert!(residual(&all, log) < 1e-15);
        // (0.3 + 0.4i)² / 0.25 = −0.28 + 0.96i: 1.6 from 1.
        let twice = residual(&[pair[0], pair[0]], 0.25f64.ln());
        assert!((twice - 1.6).abs() < 1e-12, "{twice}");
        let counted_twice = residual(&[negative[0], negative[0]], 0.24f64.ln());
        assert!((counted_twice - (0.64 / 0.24 - 1.0)).abs() < 1e-12);
    }
}
