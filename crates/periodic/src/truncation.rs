//! An a-posteriori estimate of the truncation error of a harmonic-balance orbit: how much the
//! harmonics the balance leaves out would move it.
//!
//! The orbit ū(t̄) = Σ_j U_j e_j(Ωt̄) balances the harmonics of its layout; its restoring force
//! F̄_R(ū(t̄)) = D Jᵀ f(J ū) also has harmonics k above H (and, for an odd-only layout, only odd
//! ones matter by symmetry), which the balance drops. Each drives a correction of the orbit at
//! that harmonic through the dynamic stiffness of the linearised motion,
//!
//!   (K̄ + ⟨K⟩ − k²Ω² I + ikΩ(2ζ + C̄)) δU_k = −F_k,   ⟨K⟩ the mean of K(t̄) = ∂F̄_R/∂ū along
//!   the orbit,
//!
//! to first order (the coupling of δU_k to other harmonics through K's own harmonics is
//! neglected). Near a superharmonic resonance at an order the layout lacks (kΩ at a natural
//! frequency of ⟨K⟩) the correction is large even where the orbit's own highest harmonic is small.
//! [`relative_correction`] is ‖δU‖/‖U‖ over the orders H + 1 ..= 2H + 1 (small kinematics).

use crate::balance::{HarmonicBalance, Operating};
use crate::law::ForceLaw;
use crate::layout::Coefficient;
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::TAU;

/// ‖δU_k‖ over k = H + 1 ..= 2H + 1 (odd k only for an odd-only layout), relative to ‖U‖ (module
/// documentation). The force harmonics are taken from 4(2H + 1) + 4 samples of the period.
pub fn relative_correction<L: ForceLaw>(
    hb: &HarmonicBalance<L>,
    u: &[f64],
    operating: &Operating,
) -> f64 {
    let system = hb.system();
    let layout = hb.layout();
    let (n, h) = (hb.dofs(), layout.max_harmonic);
    let top = 2 * h + 1;
    let samples = 4 * top + 4;
    let j = &system.elongation;
    let m = j.nrows();
    let law = system.law.with_gamma(operating.gamma);
    let orders: Vec<usize> = (h + 1..=top)
        .filter(|k| !layout.odd_only || k % 2 == 1)
        .collect();
    let coefficients = layout.coefficients();
    let mut force = vec![Complex::new(0.0, 0.0); orders.len() * n];
    let mut mean_slope = vec![0.0; m];
    let (mut x, mut fr) = (vec![0.0; n], vec![0.0; n]);
    // e^{ikθ} for k = 0..=2H + 1 at the sample's θ, by powers of e^{iθ}.
    let mut phasor = vec![Complex::new(1.0, 0.0); top + 1];
    for s in 0..samples {
        let unit = Complex::from_polar(1.0, TAU * s as f64 / samples as f64);
        for k in 1..=top {
            phasor[k] = phasor[k - 1] * unit;
        }
        x.fill(0.0);
        for (b, c) in coefficients.iter().enumerate() {
            let basis = match c {
                Coefficient::Constant => 1.0,
                Coefficient::Cos(k) => phasor[*k].re,
                Coefficient::Sin(k) => phasor[*k].im,
            };
            for d in 0..n {
                x[d] += basis * u[b * n + d];
            }
        }
        fr.fill(0.0);
        for (i, slope) in mean_slope.iter_mut().enumerate() {
            let delta: f64 = (0..n).map(|d| j[(i, d)] * x[d]).sum();
            let f = law.force(i, delta);
            *slope += law.stiffness(i, delta);
            for r in 0..n {
                fr[r] += j[(i, r)] * f;
            }
        }
        let scaled = system.scaling.apply(&fr);
        for (o, &k) in orders.iter().enumerate() {
            let phase = phasor[k].conj() * (2.0 / samples as f64);
            for d in 0..n {
                force[o * n + d] += phase * scaled[d];
            }
        }
    }
    // K̄ + ⟨K⟩, ⟨K⟩ = D Σ_i ⟨f_i'⟩ J_i J_iᵀ.
    let mut stiffness = system.scaling.left_multiply(DMatrix::from_fn(n, n, |r, c| {
        (0..m)
            .map(|i| j[(i, r)] * j[(i, c)] * mean_slope[i])
            .sum::<f64>()
            / samples as f64
    }));
    let coupled = system.linear.as_ref().map(|linear| {
        stiffness += &linear.stiffness;
        &linear.damping
    });
    let zeta = |d: usize| operating.zeta.unwrap_or(system.zeta[d]);
    let mut correction = 0.0;
    for (o, &k) in orders.iter().enumerate() {
        let w = k as f64 * operating.omega;
        let a = DMatrix::from_fn(n, n, |r, c| {
            let mut entry = Complex::new(stiffness[(r, c)], 0.0);
            if let Some(damping) = coupled {
                entry += Complex::new(0.0, w * damping[(r, c)]);
            }
            match r == c {
                true => entry + Complex::new(-w * w, 2.0 * zeta(r) * w),
                false => entry,
            }
        });
        let rhs = DVector::from_column_slice(&force[o * n..(o + 1) * n]);
        match a.lu().solve(&rhs) {
            Some(delta) => correction += delta.norm_squared(),
            None => return f64::INFINITY,
        }
    }
    let size = u.iter().map(|v| v * v).sum::<f64>();
    (correction / size.max(f64::MIN_POSITIVE)).sqrt()
}
