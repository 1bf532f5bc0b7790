//! Dense LU workspace for the bordered systems  [J_x J_λ; cᵀ] δ = r  (and the larger Moore–Spence
//! matrix), factorised in place with partial pivoting.
//!
//! All storage (the column-major matrix, permutations, faer scratch) is allocated once in
//! [`DenseLu::new`]; a factorisation and a solve allocate nothing.
//!
//! Matrices up to [`SMALL`] rows use a plain right-looking kernel: at the bordered size of the
//! first-harmonic hexapod (13 × 13) faer's recursive blocked LU spends about 9,000 instructions per
//! factorisation in dispatch and recursion (measured with callgrind), several times the ~900 FMAs
//! of the elimination itself. Larger matrices go to faer, whose blocking wins there.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{MatMut, MatRef, Par};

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

/// Largest size factorised by the unblocked kernel instead of faer.
pub const SMALL: usize = 48;

/// An m × m matrix with its in-place LU factors and preallocated scratch.
pub struct DenseLu {
    /// Column-major storage, m² entries.
    mat: Vec<f64>,
    m: usize,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    transpositions: usize,
    /// Whether the storage holds the factors of the matrix last filled in (cleared by every
    /// [`DenseLu::matrix_mut`] and on entry to [`DenseLu::factor`], set when a factorisation
    /// succeeds).
    factored: bool,
    work: Vec<f64>,
    mem: MemBuffer,
}

impl DenseLu {
    /// Allocates everything an m × m factorisation and a one-column solve need.
    pub fn new(m: usize) -> Self {
        let req = factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(m, 1, Par::Seq));
        Self {
            mat: vec![0.0; m * m],
            m,
            perm: vec![0; m],
            perm_inv: vec![0; m],
            transpositions: 0,
            factored: false,
            work: vec![0.0; m],
            mem: MemBuffer::new(req),
        }
    }

    /// The matrix to fill before [`DenseLu::factor`] (after it, the storage holds the LU factors).
    /// Any mutable access invalidates the factors.
    pub fn matrix_mut(&mut self) -> MatMut<'_, f64> {
        self.factored = false;
        MatMut::from_column_major_slice_mut(&mut self.mat, self.m, self.m)
    }

    /// ‖A‖∞ = max_i Σ_j |a_ij| of the matrix last filled in (before it is factorised).
    pub fn norm_inf(&mut self) -> f64 {
        let sums = &mut self.work;
        sums.fill(0.0);
        for column in self.mat.chunks_exact(self.m) {
            for (s, a) in sums.iter_mut().zip(column) {
                *s += a.abs();
            }
        }
        sums.iter().fold(0.0_f64, |m, &s| m.max(s))
    }

    /// Order m of the matrix.
    pub fn order(&self) -> usize {
        self.m
    }

    /// Whether the storage holds the factors of a successful [`DenseLu::factor`] of the matrix
    /// last filled in through [`DenseLu::matrix_mut`].
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Factorises P A = L U in place; fails on a zero or non-finite pivot (the storage then holds
    /// a partial elimination, not the matrix).
    pub fn factor(&mut self) -> Result<(), Singular> {
        self.factored = false;
        let m = self.m;
        if m <= SMALL {
            self.factor_small()?;
        } else {
            let a = MatMut::from_column_major_slice_mut(&mut self.mat, m, m);
            let (info, _) = factor::lu_in_place(
                a,
                &mut self.perm,
                &mut self.perm_inv,
                Par::Seq,
                MemStack::new(&mut self.mem),
                Default::default(),
            );
            self.transpositions = info.transposition_count;
        }
        match (0..m)
            .map(|i| self.mat[i * m + i])
            .all(|u| u != 0.0 && u.is_finite())
        {
            true => {
                self.factored = true;
                Ok(())
            }
            false => Err(Singular),
        }
    }

    /// det A of the last successful [`DenseLu::factor`]: (−1)^(transpositions) Π U_ii.
    pub fn determinant(&self) -> Determinant {
        let m = self.m;
        let diagonal = (0..m).map(|i| self.mat[i * m + i]);
        let sign = diagonal.clone().fold(
            if self.transpositions % 2 == 0 {
                1.0
            } else {
                -1.0
            },
            |s, u| s * u.signum(),
        );
        Determinant {
            sign,
            log_abs: diagonal.map(|u| u.abs().ln()).sum(),
        }
    }

    /// Right-looking partial-pivoting elimination on the column-major storage; `perm[i]` is the
    /// original row now at row i.
    fn factor_small(&mut self) -> Result<(), Singular> {
        let m = self.m;
        let a = self.mat.as_mut_slice();
        self.perm.iter_mut().enumerate().for_each(|(i, p)| *p = i);
        self.transpositions = 0;
        for k in 0..m {
            let column = &a[k * m + k..(k + 1) * m];
            let (offset, _) = column.iter().enumerate().fold((0, -1.0), |best, (i, v)| {
                if v.abs() > best.1 {
                    (i, v.abs())
                } else {
                    best
                }
            });
            let pivot_row = k + offset;
            if pivot_row != k {
                for j in 0..m {
                    a.swap(j * m + k, j * m + pivot_row);
                }
                self.perm.swap(k, pivot_row);
                self.transpositions += 1;
            }
            let pivot = a[k * m + k];
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(Singular);
            }
            let (left, right) = a.split_at_mut((k + 1) * m);
            let multipliers = &mut left[k * m + k + 1..(k + 1) * m];
            multipliers.iter_mut().for_each(|l| *l /= pivot);
            for column in right.chunks_exact_mut(m) {
                let factor = column[k];
                if factor != 0.0 {
                    for (entry, l) in column[k + 1..].iter_mut().zip(multipliers.iter()) {
                        *entry -= l * factor;
                    }
                }
            }
        }
        Ok(())
    }

    /// Overwrites `rhs` with A⁻¹ rhs, using the factors of the last successful [`DenseLu::factor`].
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let m = self.m;
        if m <= SMALL {
            self.solve_small(rhs);
            return;
        }
        let lu = MatRef::from_column_major_slice(&self.mat, m, m);
        let perm = PermRef::new_checked(&self.perm, &self.perm_inv, m);
        let b = MatMut::from_column_major_slice_mut(rhs, m, 1);
        solve::solve_in_place(lu, lu, perm, b, Par::Seq, MemStack::new(&mut self.mem));
    }

    /// P b into the work buffer, L y = P b (unit lower) there, then U x = y back into `rhs`
    /// (entry by entry: no copy of the vector).
    fn solve_small(&mut self, rhs: &mut [f64]) {
        let m = self.m;
        let a = self.mat.as_slice();
        let y = &mut self.work;
        for (w, p) in y.iter_mut().zip(&self.perm) {
            *w = rhs[*p];
        }
        for k in 0..m {
            let v = y[k];
            if v != 0.0 {
                for (r, l) in y[k + 1..].iter_mut().zip(&a[k * m + k + 1..(k + 1) * m]) {
                    *r -= l * v;
                }
            }
        }
        for k in (0..m).rev() {
            let x = y[k] / a[k * m + k];
            rhs[k] = x;
            if x != 0.0 {
                for (r, u) in y[..k].iter_mut().zip(&a[k * m..k * m + k]) {
                    *r -= u * x;
                }
            }
        }
    }
}

/// ∞-norm of a vector.
pub fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, &a| {
        if a.abs() > m || a.is_nan() {
            a.abs()
        } else {
            m
        }
    })
}

/// Euclidean norm of a vector.
pub fn norm_2(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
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
    use nalgebra::DMatrix;

    /// Fills the workspace with `a`.
    fn fill(lu: &mut DenseLu, a: &DMatrix<f64>) {
        let mut m = lu.matrix_mut();
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                m[(i, j)] = a[(i, j)];
            }
        }
    }

    #[test]
    fn solves_and_gives_determinant() {
        let mut lu = DenseLu::new(3);
        let a = DMatrix::from_column_slice(3, 3, &[0.0, 1.0, 2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0]);
        fill(&mut lu, &a);
        lu.factor().unwrap();
        let det = lu.determinant();
        let exact = a.determinant();
        assert_eq!(det.sign, exact.signum());
        assert!((det.log_abs - exact.abs().ln()).abs() < 1e-14);
        let mut b = [1.0, 2.0, 3.0];
        lu.solve_in_place(&mut b);
        let r = &a * nalgebra::DVector::from_column_slice(&b);
        assert!((r[0] - 1.0).abs() + (r[1] - 2.0).abs() + (r[2] - 3.0).abs() < 1e-14);
    }

    #[test]
    fn small_kernel_and_faer_path_solve_random_systems() {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for m in [1, 2, 13, SMALL, SMALL + 12] {
            let mut lu = DenseLu::new(m);
            let a = DMatrix::from_fn(m, m, |_, _| next());
            fill(&mut lu, &a);
            lu.factor().unwrap();
            let exact = a.clone().lu().determinant();
            let det = lu.determinant();
            assert_eq!(det.sign, exact.signum(), "m = {m}");
            assert!((det.log_abs - exact.abs().ln()).abs() < 1e-10, "m = {m}");
            let b: Vec<f64> = (0..m).map(|_| next()).collect();
            let mut x = b.clone();
            lu.solve_in_place(&mut x);
            let r = &a * nalgebra::DVector::from_column_slice(&x);
            let error = r
                .iter()
                .zip(&b)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            assert!(error < 1e-12, "m = {m}: residual {error:e}");
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let mut lu = DenseLu::new(3);
        let a = DMatrix::from_column_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 5.0]);
        fill(&mut lu, &a);
        assert_eq!(lu.factor(), Err(Singular));
    }
}
