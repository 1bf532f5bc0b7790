//! How element elongations follow from the DOFs: δ = J u (small kinematics, built into the
//! balance), or any smooth δ(u) a model supplies through [`Elongation`].
//!
//! With δ(u) the restoring force keeps the virtual-work form F̄_R(ū) = D (∂δ/∂ū)ᵀ f(δ(ū)), and its
//! Jacobian is ∂F̄_R/∂ū = D Σ_i [f_i'(δ_i) ∇δ_i ∇δ_iᵀ + f_i(δ_i) ∇²δ_i] ([`restoring`]).

use crate::law::ForceLaw;
use crate::system::Scaling;
use std::fmt::Debug;
use std::sync::Arc;

/// Elongations δ_i(u) of the elements, with gradient and Hessian.
pub trait Elongation: Debug + Send + Sync {
    /// Number of DOFs n of u.
    fn dofs(&self) -> usize;

    /// Number of elements m.
    fn elements(&self) -> usize;

    /// δ_i(u) of element i; writes ∇δ_i (n values) into `gradient` and ∇²δ_i (n × n, row-major)
    /// into `hessian`.
    fn element(&self, i: usize, u: &[f64], gradient: &mut [f64], hessian: &mut [f64]) -> f64;
}

/// Which element kinematics the restoring force uses.
#[derive(Debug, Clone)]
pub enum Kinematics {
    /// δ = J u (the small-displacement form; any system).
    Small,
    /// δ(u) from the model ([`Elongation`]), e.g. exact strut lengths from joint positions.
    Exact(Arc<dyn Elongation>),
}

impl Kinematics {
    /// Short name: `small` or `exact`.
    pub fn name(&self) -> &'static str {
        match self {
            Kinematics::Small => "small",
            Kinematics::Exact(_) => "exact",
        }
    }
}

/// Per-element buffers of [`restoring`]: ∇δ_i and ∇²δ_i, and for a full D unit row scales and
/// the unscaled force and Jacobian.
#[derive(Debug, Clone, Default)]
pub struct ElementBuffers {
    gradient: Vec<f64>,
    hessian: Vec<f64>,
    ones: Vec<f64>,
    unscaled: Vec<f64>,
}

/// F̄_R(ū) = D (∂δ/∂ū)ᵀ f(δ(ū)) into `force` (n) and its Jacobian into `jacobian` (n × n,
/// row-major), for `law`, scaling D = `scaling` and elongations `kinematics`; `buffers` are
/// resized once and reused.
pub fn restoring<L: ForceLaw>(
    kinematics: &dyn Elongation,
    law: &L,
    scaling: &Scaling,
    u: &[f64],
    buffers: &mut ElementBuffers,
    force: &mut [f64],
    jacobian: &mut [f64],
) {
    let n = kinematics.dofs();
    buffers.gradient.resize(n, 0.0);
    buffers.hessian.resize(n * n, 0.0);
    buffers.ones.resize(n, 1.0);
    let (gradient, hessian) = (&mut buffers.gradient, &mut buffers.hessian);
    force.fill(0.0);
    jacobian.fill(0.0);
    // Rows scaled by a diagonal D here; a full D multiplies the sums below.
    let rows = match scaling {
        Scaling::Diagonal(d) => &d[..],
        Scaling::Full(_) => &buffers.ones[..],
    };
    for i in 0..kinematics.elements() {
        let delta = kinematics.element(i, u, gradient, hessian);
        let (f, k) = (law.force(i, delta), law.stiffness(i, delta));
        for d in 0..n {
            force[d] += rows[d] * f * gradient[d];
            for e in 0..n {
                jacobian[d * n + e] +=
                    rows[d] * (k * gradient[d] * gradient[e] + f * hessian[d * n + e]);
            }
        }
    }
    if let Scaling::Full(m) = scaling {
        // D times the unscaled force (column n) and Jacobian (columns 0..n).
        let unscaled = &mut buffers.unscaled;
        unscaled.clear();
        unscaled.extend_from_slice(jacobian);
        unscaled.extend_from_slice(force);
        for d in 0..n {
            force[d] = (0..n).map(|e| m[(d, e)] * unscaled[n * n + e]).sum();
            for c in 0..n {
                jacobian[d * n + c] = (0..n).map(|e| m[(d, e)] * unscaled[e * n + c]).sum();
            }
        }
    }
}
