//! A polynomial restoring force of all DOFs at once (NLvib's
//! System_with_PolynomialStiffnessNonlinearity), not a law of one elongation:
//!
//! f(u) = Eᵀ z(u),  z_j = Π_i u_i^{p_ji},  ∂f_d/∂u_e = Σ_j E_jd p_je u_e^{p_je − 1} Π_{i≠e} u_i^{p_ji},
//!
//! with exponents p and coefficients E, both terms × DOFs. In a
//! [`crate::system::SecondOrderSystem`] it is held mass-normalised, D f(u) = (E Dᵀ)ᵀ z(u)
//! ([`PolynomialStiffness::scaled`]): the same form with coefficients E Dᵀ, for a diagonal or a
//! full D = M⁻¹ (`crate::system::Scaling`). Its total degree p makes the DOF-level AFT over
//! harmonics 0..=H exact with (p + 1)H + 1 samples per period, as for a polynomial element law.

use nalgebra::DMatrix;

/// f(u) = Eᵀ z(u), z_j = Π_i u_i^{p_ji} (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialStiffness {
    dofs: usize,
    /// p, terms × DOFs, row-major.
    exponents: Vec<u32>,
    /// E, terms × DOFs, row-major.
    coefficients: Vec<f64>,
}

impl PolynomialStiffness {
    /// The force of exponents p and coefficients E, each one row per term of `dofs` entries;
    /// `None` when a row's length differs from `dofs` or the two have different numbers of rows.
    pub fn new(dofs: usize, exponents: &[Vec<u32>], coefficients: &[Vec<f64>]) -> Option<Self> {
        if exponents.len() != coefficients.len()
            || exponents.iter().any(|row| row.len() != dofs)
            || coefficients.iter().any(|row| row.len() != dofs)
        {
            return None;
        }
        Some(PolynomialStiffness {
            dofs,
            exponents: exponents.concat(),
            coefficients: coefficients.concat(),
        })
    }

    /// Number of DOFs n.
    pub fn dofs(&self) -> usize {
        self.dofs
    }

    /// Number of terms.
    pub fn terms(&self) -> usize {
        self.exponents.len() / self.dofs.max(1)
    }

    /// The largest total degree Σ_i p_ji over the terms (0 without terms).
    pub fn degree(&self) -> usize {
        self.term_degrees().max().unwrap_or(0)
    }

    /// Whether f(−u) = −f(u) (every term of odd total degree): then a symmetric forcing's orbits
    /// hold odd harmonics only.
    pub fn is_odd(&self) -> bool {
        self.term_degrees().all(|d| d % 2 == 1)
    }

    fn term_degrees(&self) -> impl Iterator<Item = usize> + '_ {
        self.exponents
            .chunks_exact(self.dofs.max(1))
            .map(|p| p.iter().map(|&p| p as usize).sum())
    }

    /// The same form for D f(u) (D = `d`, n × n): coefficients E Dᵀ, i.e. Ē_jd = Σ_e D_de E_je.
    pub fn scaled(&self, d: &DMatrix<f64>) -> Self {
        let n = self.dofs;
        let mut coefficients = vec![0.0; self.coefficients.len()];
        for (scaled, row) in coefficients
            .chunks_exact_mut(n)
            .zip(self.coefficients.chunks_exact(n))
        {
            for (r, s) in scaled.iter_mut().enumerate() {
                *s = (0..n).map(|e| d[(r, e)] * row[e]).sum();
            }
        }
        PolynomialStiffness {
            coefficients,
            ..self.clone()
        }
    }

    /// z_j(u) = Π_i u_i^{p_ji} of term `j`.
    fn monomial(&self, j: usize, u: &[f64]) -> f64 {
        let p = &self.exponents[j * self.dofs..(j + 1) * self.dofs];
        p.iter().zip(u).map(|(&p, &x)| x.powi(p as i32)).product()
    }

    /// ∂z_j/∂u_e = p_je u_e^{p_je − 1} Π_{i≠e} u_i^{p_ji} of term `j`.
    fn monomial_slope(&self, j: usize, e: usize, u: &[f64]) -> f64 {
        let p = &self.exponents[j * self.dofs..(j + 1) * self.dofs];
        if p[e] == 0 {
            return 0.0;
        }
        p.iter()
            .zip(u)
            .enumerate()
            .map(|(i, (&p, &x))| match i == e {
                true => p as f64 * x.powi(p as i32 - 1),
                false => x.powi(p as i32),
            })
            .product()
    }

    /// Adds `factor` f(u) to `out` (n values).
    pub fn add_force(&self, u: &[f64], factor: f64, out: &mut [f64]) {
        let n = self.dofs;
        for (j, e) in self.coefficients.chunks_exact(n).enumerate() {
            let z = factor * self.monomial(j, u);
            for (o, e) in out.iter_mut().zip(e) {
                *o += e * z;
            }
        }
    }

    /// Adds ∂f/∂u (n × n, row-major: entry (d, e) = ∂f_d/∂u_e) to `jacobian`.
    pub fn add_jacobian(&self, u: &[f64], jacobian: &mut [f64]) {
        let n = self.dofs;
        for (j, coefficients) in self.coefficients.chunks_exact(n).enumerate() {
            for e in 0..n {
                let slope = self.monomial_slope(j, e, u);
                if slope == 0.0 {
                    continue;
                }
                for (d, c) in coefficients.iter().enumerate() {
                    jacobian[d * n + e] += c * slope;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// NLvib example 06's p and E (ω₁ = 1.13, ω₂ = 2).
    fn two_springs() -> PolynomialStiffness {
        let (a, b) = (1.13f64.powi(2), 4.0);
        let c = (a + b) / 2.0;
        PolynomialStiffness::new(
            2,
            &[
                vec![2, 0],
                vec![1, 1],
                vec![0, 2],
                vec![3, 0],
                vec![2, 1],
                vec![1, 2],
                vec![0, 3],
            ],
            &[
                vec![1.5 * a, b / 2.0],
                vec![b, a],
                vec![a / 2.0, 1.5 * b],
                vec![c, 0.0],
                vec![0.0, c],
                vec![c, 0.0],
                vec![0.0, c],
            ],
        )
        .unwrap()
    }

    #[test]
    fn force_is_the_two_springs_closed_form() {
        let (a, b) = (1.13f64.powi(2), 4.0);
        let (q1, q2) = (0.3, -0.7);
        let mut f = [0.0; 2];
        two_springs().add_force(&[q1, q2], 1.0, &mut f);
        let r2 = q1 * q1 + q2 * q2;
        let f1 = a / 2.0 * (3.0 * q1 * q1 + q2 * q2) + b * q1 * q2 + (a + b) / 2.0 * q1 * r2;
        let f2 = b / 2.0 * (3.0 * q2 * q2 + q1 * q1) + a * q1 * q2 + (a + b) / 2.0 * q2 * r2;
        assert!(
            (f[0] - f1).abs() < 1e-15 && (f[1] - f2).abs() < 1e-15,
            "{f:?}"
        );
        assert_eq!(two_springs().degree(), 3);
        assert!(!two_springs().is_odd());
    }

    #[test]
    fn jacobian_equals_central_differences_with_a_full_d() {
        let full = DMatrix::from_row_slice(2, 2, &[0.8, -0.3, -0.3, 1.4]);
        for d in [DMatrix::identity(2, 2), full] {
            let p = two_springs().scaled(&d);
            let u = [0.41, -0.23];
            let mut jacobian = vec![0.0; 4];
            p.add_jacobian(&u, &mut jacobian);
            let h = 1e-6;
            for e in 0..2 {
                let (mut up, mut down) = (u, u);
                up[e] += h;
                down[e] -= h;
                let (mut fp, mut fm) = ([0.0; 2], [0.0; 2]);
                p.add_force(&up, 1.0, &mut fp);
                p.add_force(&down, 1.0, &mut fm);
                for r in 0..2 {
                    let fd = (fp[r] - fm[r]) / (2.0 * h);
                    assert!((jacobian[r * 2 + e] - fd).abs() < 1e-8, "{r} {e}: {fd}");
                }
            }
            // D f(u) by the matrix product equals the scaled form.
            let (mut unscaled, mut scaled) = ([0.0; 2], [0.0; 2]);
            two_springs().add_force(&u, 1.0, &mut unscaled);
            p.add_force(&u, 1.0, &mut scaled);
            let product = &d * DVector::from_column_slice(&unscaled);
            for r in 0..2 {
                assert!(
                    (scaled[r] - product[r]).abs() < 1e-15,
                    "{scaled:?} {product:?}"
                );
            }
        }
    }

    #[test]
    fn rows_of_the_wrong_length_are_refused() {
        assert!(PolynomialStiffness::new(2, &[vec![1, 0]], &[vec![1.0]]).is_none());
        assert!(PolynomialStiffness::new(2, &[vec![1, 0]], &[]).is_none());
    }
}
