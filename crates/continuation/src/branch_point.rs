//! Branch points: location, and the second tangent used for branch switching.
//!
//! Detection: the sign of det [J_x J_λ; (W t_old)ᵀ] at consecutive accepted points, read off the LU
//! that computes each new tangent. That determinant equals (W t_old)ᵀφ with φ the cofactor
//! (null) vector of [J_x J_λ]; φ passes through zero, and flips, at a simple branch point, but not
//! at a fold. Location: the shared arclength locator ([`crate::events`]) on
//! f(s) = sign·exp(ln|det| − ln|det(0)|), the determinant scaled to avoid overflow at large n.
//! A sign change the locator does not converge on is no branch point but a step onto another
//! segment; the stepping loop rejects that step.
//!
//! Switching: at the branch point [J_x J_λ] has a two-dimensional null space; its basis comes from
//! the SVD of [J_x J_λ; 0] (the two smallest singular values). The second tangent is the null
//! vector W-orthogonal to the traced tangent.

use crate::branch::{SpecialKind, SpecialPoint};
use crate::events::{locate_on_arc, Arc};
use crate::linalg::dot_w;
use crate::newton::Corrector;
use crate::{Problem, Settings};
use faer::MatMut;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Which way along the second branch to start: the orientation of the second tangent φ, whose
/// component of largest magnitude is positive for `Positive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// Along +φ.
    Positive,
    /// Along −φ.
    Negative,
}

/// Locates the branch point on `arc` (determinant signs differ at its ends); returns its
/// arclength along the arc and the special point.
pub(crate) fn locate_branch_point<P: Problem + ?Sized>(
    problem: &P,
    corr: &mut Corrector,
    arc: &Arc,
    s: &Settings,
) -> (f64, SpecialPoint) {
    let mut reference = None;
    let located = locate_on_arc(problem, corr, arc, s, s.branch_point_tol, None, |tr| {
        let r = *reference.get_or_insert(tr.det.log_abs);
        tr.det.sign * (tr.det.log_abs - r).exp()
    });
    (
        located.s,
        located.into_special(SpecialKind::BranchPoint, arc.index),
    )
}

/// The unit (W-norm) tangent of the other branch through the branch point `bp` (parameters `p`
/// with λ = p[lens] = bp.lambda).
pub(crate) fn second_tangent<P: Problem + ?Sized>(
    problem: &P,
    bp: &SpecialPoint,
    (p, lens): (&[f64], usize),
    w: f64,
    side: Side,
) -> Option<Vec<f64>> {
    let n = bp.x.len();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    let mut jl = vec![0.0; n];
    problem.jacobian(
        &bp.x,
        p,
        MatMut::from_column_major_slice_with_stride_mut(a.as_mut_slice(), n, n, n + 1),
    );
    problem.parameter_derivative(&bp.x, p, lens, &mut jl);
    for (i, &v) in jl.iter().enumerate() {
        a[(i, n)] = v;
    }
    let svd = a.svd(false, true);
    let v_t = svd.v_t?;
    let mut order: Vec<usize> = (0..=n).collect();
    order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    let t = &bp.tangent;
    let tt = dot_w(t, t, w);
    let project = |row: usize| -> Vec<f64> {
        let v: Vec<f64> = v_t.row(row).iter().copied().collect();
        let c = dot_w(t, &v, w) / tt;
        v.iter().zip(t).map(|(a, b)| a - c * b).collect()
    };
    let (p0, p1) = (project(order[0]), project(order[1]));
    let mut phi = if dot_w(&p0, &p0, w) >= dot_w(&p1, &p1, w) {
        p0
    } else {
        p1
    };
    let largest = phi
        .iter()
        .copied()
        .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
    let sign = match side {
        Side::Positive => largest.signum(),
        Side::Negative => -largest.signum(),
    };
    let norm = dot_w(&phi, &phi, w).sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return None;
    }
    phi.iter_mut().for_each(|v| *v *= sign / norm);
    Some(phi)
}
