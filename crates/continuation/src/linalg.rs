//! Dense LU workspace for the bordered systems  [J_x J_λ; cᵀ] δ = r  (and the larger Moore–Spence
//! matrix), factorised in place with faer's partial-pivoting LU.
//!
//! All storage (matrix, permutations, faer scratch) is allocated once in [`DenseLu::new`]; a
//! factorisation and a solve allocate nothing. The nalgebra matrix is column-major, so the faer
//! view over its storage is free.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{MatMut, MatRef, Par};
use nalgebra::DMatrix;

/// The matrix was exactly singular (a zero or non-finite pivot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singular;

/// Determinant of a factorised matrix as sign and ln|det| (no overflow at n ≈ 300).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Determinant {
    /// +1 or −1: (−1)^(transpositions) · Π sign(U_ii).
    pub sign: f64,
    /// ln |det| = Σ ln |U_ii|.
    pub log_abs: f64,
}

/// An m × m matrix with its in-place LU factors and preallocated scratch.
pub struct DenseLu {
    mat: DMatrix<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
}

impl DenseLu {
    /// Allocates everything an m × m factorisation and a one-column solve need.
    pub fn new(m: usize) -> Self {
        let req = factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(m, 1, Par::Seq));
        Self {
            mat: DMatrix::zeros(m, m),
            perm: vec![0; m],
            perm_inv: vec![0; m],
            mem: MemBuffer::new(req),
        }
    }

    /// The matrix to fill before [`DenseLu::factor`] (after it, the storage holds the LU factors).
    pub fn matrix_mut(&mut self) -> &mut DMatrix<f64> {
        &mut self.mat
    }

    /// Factorises P A = L U in place and returns det A.
    pub fn factor(&mut self) -> Result<Determinant, Singular> {
        let m = self.mat.nrows();
        let a = MatMut::from_column_major_slice_mut(self.mat.as_mut_slice(), m, m);
        let (info, _) = factor::lu_in_place(
            a,
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        let mut sign = if info.transposition_count % 2 == 0 { 1.0 } else { -1.0 };
        let mut log_abs = 0.0;
        for i in 0..m {
            let u = self.mat[(i, i)];
            if u == 0.0 || !u.is_finite() {
                return Err(Singular);
            }
            sign *= u.signum();
            log_abs += u.abs().ln();
        }
        Ok(Determinant { sign, log_abs })
    }

    /// Overwrites `rhs` with A⁻¹ rhs, using the factors of the last successful [`DenseLu::factor`].
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let m = self.mat.nrows();
        let lu = MatRef::from_column_major_slice(self.mat.as_slice(), m, m);
        let perm = PermRef::new_checked(&self.perm, &self.perm_inv, m);
        let b = MatMut::from_column_major_slice_mut(rhs, m, 1);
        solve::solve_in_place(lu, lu, perm, b, Par::Seq, MemStack::new(&mut self.mem));
    }
}

/// ∞-norm of a vector.
pub fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, &a| if a.abs() > m || a.is_nan() { a.abs() } else { m })
}

/// Weighted inner product  w·Σ aᵢbᵢ (i < n) + a_n b_n  of two (x, λ) vectors of length n + 1.
pub fn dot_w(a: &[f64], b: &[f64], w: f64) -> f64 {
    let n = a.len() - 1;
    let sx: f64 = a[..n].iter().zip(&b[..n]).map(|(p, q)| p * q).sum();
    w * sx + a[n] * b[n]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_gives_determinant() {
        let mut lu = DenseLu::new(3);
        lu.matrix_mut()
            .copy_from_slice(&[0.0, 1.0, 2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0]);
        let a = lu.matrix_mut().clone();
        let det = lu.factor().unwrap();
        let exact = a.determinant();
        assert_eq!(det.sign, exact.signum());
        assert!((det.log_abs - exact.abs().ln()).abs() < 1e-14);
        let mut b = [1.0, 2.0, 3.0];
        lu.solve_in_place(&mut b);
        let r = &a * nalgebra::DVector::from_column_slice(&b);
        assert!((r[0] - 1.0).abs() + (r[1] - 2.0).abs() + (r[2] - 3.0).abs() < 1e-14);
    }
}
