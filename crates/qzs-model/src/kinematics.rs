//! Strut kinematics of the platform: the paper's small-displacement form δ̄ = J ū, or the exact
//! strut length from the rotated and translated joints.
//!
//! Exact kinematics (docs/model.md §4, an extension of the paper's): with ū = (p, θ),
//! R(θ) = R_z(θ_z) R_y(θ_y) R_x(θ_x) (rotations about the fixed base axes x, then y, then z),
//!
//! δ̄_i(ū) = |R(θ) b̄_i + p − l̄_i| − L̄_i,  L̄_i = |b̄_i − l̄_i|,
//!
//! with b̄_i the upper and l̄_i the lower joint. For small ū, ∂δ̄_i/∂ū = [s_iᵀ, (b̄_i × s_i)ᵀ] = J_i,
//! so the exact form reduces to the paper's. [`ExactKinematics`] is an [`Elongation`]: the
//! restoring force keeps the structure of Eq. 10, F̄_R(ū) = D (∂δ̄/∂ū)ᵀ f̄(δ̄(ū)) (virtual work with θ
//! as generalised coordinates; the inertia stays the paper's diagonal one), and its Jacobian is
//! ∂F̄_R/∂ū = D Σ_i [f̄'(δ̄_i) ∇δ̄_i ∇δ̄_iᵀ + f̄(δ̄_i) ∇²δ̄_i] ([`periodic::elongation::restoring`]),
//! with ∇δ̄_i and ∇²δ̄_i in closed form.
//!
//! δ̄ is not odd in ū (the length is quadratic in the joint displacement), so the exact
//! kinematics excite the mean and the even harmonics: balance them with a full layout.

use crate::hexapod::{Hexapod, N};
use crate::params::Params;
use nalgebra::{Matrix3, Vector3};
use periodic::elongation::Elongation;

/// The joints of a six-strut platform, for the exact strut lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactKinematics {
    upper: Vec<Vector3<f64>>,
    lower: Vec<Vector3<f64>>,
    length: Vec<f64>,
}

/// Elementary rotation about axis `axis` (0 = x, 1 = y, 2 = z) by `angle`, differentiated
/// `order` times (0, 1 or 2) with respect to the angle.
fn elementary(axis: usize, angle: f64, order: usize) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    // d^k/da^k of (c, s): (c, s), (−s, c), (−c, −s); the fixed axis entry is 1, 0, 0.
    let (cc, ss, one) = match order {
        0 => (c, s, 1.0),
        1 => (-s, c, 0.0),
        _ => (-c, -s, 0.0),
    };
    match axis {
        0 => Matrix3::new(one, 0.0, 0.0, 0.0, cc, -ss, 0.0, ss, cc),
        1 => Matrix3::new(cc, 0.0, ss, 0.0, one, 0.0, -ss, 0.0, cc),
        _ => Matrix3::new(cc, -ss, 0.0, ss, cc, 0.0, 0.0, 0.0, one),
    }
}

/// R_z R_y R_x with axis k differentiated `orders[k]` times.
fn rotation(theta: &[f64], orders: [usize; 3]) -> Matrix3<f64> {
    elementary(2, theta[2], orders[2])
        * elementary(1, theta[1], orders[1])
        * elementary(0, theta[0], orders[0])
}

/// One strut's elongation, its gradient and its Hessian with respect to ū.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutGeometry {
    /// δ̄_i.
    pub elongation: f64,
    /// ∂δ̄_i/∂ū.
    pub gradient: [f64; N],
    /// ∂²δ̄_i/∂ū², row-major.
    pub hessian: [[f64; N]; N],
}

impl ExactKinematics {
    /// The joints of a hexapod.
    pub fn from_hexapod(hexapod: &Hexapod) -> Self {
        let upper: Vec<_> = hexapod.struts.iter().map(|s| s.upper).collect();
        let lower: Vec<_> = hexapod.struts.iter().map(|s| s.lower).collect();
        let length = upper
            .iter()
            .zip(&lower)
            .map(|(u, l)| (u - l).norm())
            .collect();
        ExactKinematics {
            upper,
            lower,
            length,
        }
    }

    /// The joints of the platform a parameter set describes (docs/model.md §4).
    pub fn platform(params: &Params) -> Self {
        Self::from_hexapod(&Hexapod::cubic(params.hexapod))
    }

    /// Number of struts.
    pub fn struts(&self) -> usize {
        self.upper.len()
    }

    /// Elongation, gradient and Hessian of strut `i` at ū (6 values).
    pub fn strut(&self, i: usize, u: &[f64]) -> StrutGeometry {
        let theta = &u[3..6];
        let b = self.upper[i];
        let r = rotation(theta, [0, 0, 0]) * b + Vector3::new(u[0], u[1], u[2]) - self.lower[i];
        let rho = r.norm();
        let unit = r / rho;
        let mut columns = [Vector3::zeros(); N];
        for (k, column) in columns.iter_mut().enumerate().take(3) {
            column[k] = 1.0;
        }
        for k in 0..3 {
            let mut orders = [0; 3];
            orders[k] = 1;
            columns[3 + k] = rotation(theta, orders) * b;
        }
        let gradient: [f64; N] = std::array::from_fn(|a| unit.dot(&columns[a]));
        let mut hessian = [[0.0; N]; N];
        for a in 0..N {
            for c in 0..N {
                let mut value = (columns[a].dot(&columns[c]) - gradient[a] * gradient[c]) / rho;
                if a >= 3 && c >= 3 {
                    let mut orders = [0; 3];
                    orders[a - 3] += 1;
                    orders[c - 3] += 1;
                    value += unit.dot(&(rotation(theta, orders) * b));
                }
                hessian[a][c] = value;
            }
        }
        StrutGeometry {
            elongation: rho - self.length[i],
            gradient,
            hessian,
        }
    }

    /// Strut elongations δ̄(ū).
    pub fn elongations(&self, u: &[f64]) -> Vec<f64> {
        (0..self.struts())
            .map(|i| self.strut(i, u).elongation)
            .collect()
    }
}

impl Elongation for ExactKinematics {
    fn dofs(&self) -> usize {
        N
    }

    fn elements(&self) -> usize {
        self.struts()
    }

    fn element(&self, i: usize, u: &[f64], gradient: &mut [f64], hessian: &mut [f64]) -> f64 {
        let g = self.strut(i, u);
        gradient.copy_from_slice(&g.gradient);
        for (row, values) in hessian.chunks_exact_mut(N).zip(&g.hessian) {
            row.copy_from_slice(values);
        }
        g.elongation
    }
}
