//! The magnet pair of the QZS strut in parallel with its coil spring: the exact strut law of
//! Eq. 1 with φ of Eq. 2, α_QZS (Eq. 3) and the cubic fits of Eq. 5 ([`MagnetStrut`]); used by
//! the strut law ([`crate::strut`]) and by model files' `magnet` elements.
//!
//! Lengths are in units of the inner magnet radius R, forces in units of k_v R.

use serde::{Deserialize, Serialize};

/// Magnet dimensions of one strut, nondimensional (paper Fig. 1(c)): air gap ḡ, height h̄, width l̄.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MagnetGeometry {
    /// Air gap ḡ = g / R.
    pub g: f64,
    /// Magnet height h̄ = h / R.
    pub h: f64,
    /// Magnet width l̄ = l / R.
    pub l: f64,
}

impl MagnetGeometry {
    /// The paper's magnets: ḡ = 1, h̄ = 5, l̄ = 2.
    pub const PAPER: MagnetGeometry = MagnetGeometry {
        g: 1.0,
        h: 5.0,
        l: 2.0,
    };

    /// A = 2l̄ + ḡ.
    fn a(&self) -> f64 {
        2.0 * self.l + self.g
    }

    /// B = l̄ + ḡ.
    fn b(&self) -> f64 {
        self.l + self.g
    }

    /// The logarithmic bracket of Eq. 2: ln(A² + a²) − 2 ln(B²) + ln(ḡ² + a²).
    fn log_bracket(&self, a: f64) -> f64 {
        let (big_a, big_b, g) = (self.a(), self.b(), self.g);
        (big_a * big_a + a * a).ln() - 2.0 * (big_b * big_b).ln() + (g * g + a * a).ln()
    }

    /// φ(a) of Eq. 2.
    ///
    /// Written with atan(c/a) = sign(a)·π/2 − atan(a/c): the ±π/2 parts carry the factor
    /// A − 2B + ḡ = 0 and cancel, so this form is smooth and odd through a = 0 with no 0/0.
    pub fn phi(&self, a: f64) -> f64 {
        let (big_a, big_b, g) = (self.a(), self.b(), self.g);
        -(big_a * (a / big_a).atan() - 2.0 * big_b * (a / big_b).atan() + g * (a / g).atan())
            - 0.5 * a * self.log_bracket(a)
    }

    /// φ'(a) = 2B²/(B² + a²) − 2 − ½·[ln(A² + a²) − 2 ln(B²) + ln(ḡ² + a²)].
    pub fn phi_prime(&self, a: f64) -> f64 {
        let b2 = self.b() * self.b();
        2.0 * b2 / (b2 + a * a) - 2.0 - 0.5 * self.log_bracket(a)
    }

    /// φ'''(a) = −4B²(B² − 3a²)/(B² + a²)³ − (A² − a²)/(A² + a²)² − (ḡ² − a²)/(ḡ² + a²)².
    pub fn phi_third(&self, a: f64) -> f64 {
        let a2 = a * a;
        let (big_a2, b2, g2) = (self.a().powi(2), self.b().powi(2), self.g * self.g);
        -4.0 * b2 * (b2 - 3.0 * a2) / (b2 + a2).powi(3)
            - (big_a2 - a2) / (big_a2 + a2).powi(2)
            - (g2 - a2) / (g2 + a2).powi(2)
    }

    /// The zero-stiffness magnet coefficient α_QZS of Eq. 3:
    /// 1/α = 4h̄²/(h̄² + B²) + ln[(A² + h̄²)(ḡ² + h̄²)/(A² ḡ²)].
    pub fn alpha_qzs(&self) -> f64 {
        let (a2, b2, g2, h2) = (
            self.a().powi(2),
            self.b().powi(2),
            self.g * self.g,
            self.h * self.h,
        );
        1.0 / (4.0 * h2 / (h2 + b2) + ((a2 + h2) * (g2 + h2) / (a2 * g2)).ln())
    }
}

/// The exact strut law of Eq. 1: f̄(x̄) = x̄ − α[2φ(x̄) − φ(x̄ + h̄) − φ(x̄ − h̄)].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MagnetStrut {
    /// Magnet dimensions.
    pub geometry: MagnetGeometry,
    /// Magnet coefficient α (α_QZS of Eq. 3 for quasi-zero stiffness, Eq. 4).
    pub alpha: f64,
}

impl MagnetStrut {
    /// The strut tuned to zero stiffness at x̄ = 0 (Eq. 4: α = α_QZS).
    pub fn qzs(geometry: MagnetGeometry) -> Self {
        MagnetStrut {
            geometry,
            alpha: geometry.alpha_qzs(),
        }
    }

    /// Restoring force f̄(x̄), Eq. 1.
    pub fn force(&self, x: f64) -> f64 {
        let (g, h) = (&self.geometry, self.geometry.h);
        x - self.alpha * (2.0 * g.phi(x) - g.phi(x + h) - g.phi(x - h))
    }

    /// Stiffness df̄/dx̄ = 1 − α[2φ'(x̄) − φ'(x̄ + h̄) − φ'(x̄ − h̄)].
    pub fn stiffness(&self, x: f64) -> f64 {
        let (g, h) = (&self.geometry, self.geometry.h);
        1.0 - self.alpha * (2.0 * g.phi_prime(x) - g.phi_prime(x + h) - g.phi_prime(x - h))
    }

    /// The Taylor cubic coefficient f̄'''(0)/6 = −α[2φ'''(0) − 2φ'''(h̄)]/6.
    pub fn gamma_taylor(&self) -> f64 {
        let g = &self.geometry;
        -self.alpha * (2.0 * g.phi_third(0.0) - 2.0 * g.phi_third(g.h)) / 6.0
    }

    /// The continuous least-squares cubic fit of Eq. 5 over x̄ ∈ [lo, hi]:
    /// γ = ∫x̄³f̄(x̄)dx̄ / ∫x̄⁶dx̄ (docs/model.md §3). Composite Simpson rule with 4000 panels;
    /// the integrand is analytic, so the quadrature error is below 1e-13 relative for |x̄| ≤ 5.
    pub fn gamma_least_squares(&self, lo: f64, hi: f64) -> f64 {
        const PANELS: usize = 4000;
        let step = (hi - lo) / PANELS as f64;
        let integrand = |x: f64| x.powi(3) * self.force(x);
        let interior: f64 = (1..PANELS)
            .map(|k| {
                let weight = if k % 2 == 1 { 4.0 } else { 2.0 };
                weight * integrand(lo + k as f64 * step)
            })
            .sum();
        let numerator = (integrand(lo) + interior + integrand(hi)) * step / 3.0;
        let denominator = (hi.powi(7) - lo.powi(7)) / 7.0;
        numerator / denominator
    }
}
