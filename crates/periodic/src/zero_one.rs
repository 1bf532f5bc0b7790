//! The 0-1 test for chaos (Gottwald & Melbourne, *Proc. R. Soc. A* 460, 603, 2004; the
//! implementation of *Physica D* 212, 100, 2005 and *SIAM J. Appl. Dyn. Syst.* 8, 129, 2009) on a
//! scalar sequence φ(1), …, φ(N), e.g. one coordinate of the stroboscopic states of a motion:
//!
//! p_c(n) = Σ_{j≤n} φ(j) cos jc,  q_c(n) = Σ_{j≤n} φ(j) sin jc,
//! M_c(n) = mean over j of [p_c(j+n) − p_c(j)]² + [q_c(j+n) − q_c(j)]²,  n ≤ N/10,
//! D_c(n) = M_c(n) − ⟨φ⟩² (1 − cos nc)/(1 − cos c),
//! K_c = corr(n, D_c(n)),  K = median of K_c over c ∈ (π/5, 4π/5).
//!
//! The translation (p_c, q_c) is bounded for regular motion (periodic or quasi-periodic: K ≈ 0)
//! and diffuses like Brownian motion for chaotic motion (M_c grows linearly: K ≈ 1).

/// K of the 0-1 test on `phi` over `frequencies` values of c spread evenly in (π/5, 4π/5), with
/// offsets n = 1 … N/10. None when the sequence has fewer than 100 values, is not finite, or is
/// constant to 1e-12 of its size (then D_c is rounding error and K means nothing).
pub fn zero_one_k(phi: &[f64], frequencies: usize) -> Option<f64> {
    let n = phi.len();
    if n < 100 || frequencies == 0 || phi.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (lo, hi) = phi
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) {
        return None;
    }
    let mean = phi.iter().sum::<f64>() / n as f64;
    let cut = n / 10;
    let (c_lo, c_hi) = (std::f64::consts::PI / 5.0, 4.0 * std::f64::consts::PI / 5.0);
    let mut p = vec![0.0; n + 1];
    let mut q = vec![0.0; n + 1];
    let mut d = vec![0.0; cut];
    let mut ks: Vec<f64> = Vec::with_capacity(frequencies);
    for i in 0..frequencies {
        // Midpoints of `frequencies` equal cells: no c at the ends, none resonant with a period 2.
        let c = c_lo + (c_hi - c_lo) * (i as f64 + 0.5) / frequencies as f64;
        for (j, v) in phi.iter().enumerate() {
            let angle = (j + 1) as f64 * c;
            p[j + 1] = p[j] + v * angle.cos();
            q[j + 1] = q[j] + v * angle.sin();
        }
        for (k, dk) in d.iter_mut().enumerate() {
            let offset = k + 1;
            let count = n - offset;
            let msd = (1..=count)
                .map(|j| (p[j + offset] - p[j]).powi(2) + (q[j + offset] - q[j]).powi(2))
                .sum::<f64>()
                / count as f64;
            *dk = msd - mean * mean * (1.0 - (offset as f64 * c).cos()) / (1.0 - c.cos());
        }
        if let Some(k) = correlation_with_index(&d) {
            ks.push(k);
        }
    }
    if ks.is_empty() {
        return None;
    }
    ks.sort_by(f64::total_cmp);
    let m = ks.len();
    Some(match m % 2 {
        1 => ks[m / 2],
        _ => 0.5 * (ks[m / 2 - 1] + ks[m / 2]),
    })
}

/// Pearson correlation of (1, 2, …, len) with `y`; None when `y` is constant.
fn correlation_with_index(y: &[f64]) -> Option<f64> {
    let m = y.len() as f64;
    let xbar = (m + 1.0) / 2.0;
    let ybar = y.iter().sum::<f64>() / m;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, v) in y.iter().enumerate() {
        let (dx, dy) = (i as f64 + 1.0 - xbar, v - ybar);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    (syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

#[cfg(test)]
mod tests {
    use super::zero_one_k;

    /// The logistic map x ↦ r x (1 − x), the test's own examples (Gottwald & Melbourne 2009):
    /// chaotic at r = 3.97 (Lyapunov exponent ≈ 0.43), period-4 at r = 3.5.
    fn logistic(r: f64, n: usize) -> Vec<f64> {
        let mut x = 0.4;
        (0..n + 500)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .skip(500)
            .collect()
    }

    #[test]
    fn chaotic_logistic_map_gives_one() {
        let k = zero_one_k(&logistic(3.97, 2000), 100).unwrap();
        assert!(k > 0.95, "{k}");
    }

    #[test]
    fn periodic_logistic_map_gives_zero() {
        let k = zero_one_k(&logistic(3.5, 2000), 100).unwrap();
        assert!(k.abs() < 0.05, "{k}");
    }

    /// A torus sampled stroboscopically: two incommensurate rotations (golden mean).
    #[test]
    fn quasi_periodic_sequence_gives_zero() {
        let rho = (5f64.sqrt() - 1.0) / 2.0;
        let tau = std::f64::consts::TAU;
        let phi: Vec<f64> = (0..2000)
            .map(|j| {
                let a = tau * rho * j as f64;
                a.cos() + 0.4 * (2.0 * a).sin() + 0.1
            })
            .collect();
        let k = zero_one_k(&phi, 100).unwrap();
        assert!(k.abs() < 0.05, "{k}");
    }

    #[test]
    fn too_short_or_constant_sequences_give_none() {
        assert_eq!(zero_one_k(&[1.0; 50], 10), None);
        assert_eq!(zero_one_k(&[1.0; 500], 10), None);
        assert_eq!(zero_one_k(&[f64::NAN; 500], 10), None);
    }
}
