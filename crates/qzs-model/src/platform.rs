//! The hexapod platform as a [`SecondOrderSystem`] (docs/model.md §4-6), and its DOF names.

use crate::hexapod::{Hexapod, N};
use crate::params::Params;
use crate::strut::StrutLaw;
use nalgebra::DMatrix;
use periodic::forcing::Forcing;
use periodic::system::{Scaling, SecondOrderSystem};

/// Names of the six DOFs, in the order of ū and of the transmissibilities T (Eq. 16).
pub const DOF_NAMES: [&str; N] = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"];

/// The platform a validated parameter set describes:
/// J from the cubic hexapod, D = diag(1/2, 1/2, 1/2, 1/(2Ī_x), 1/(2Ī_y), 1/(2Ī_z)).
pub fn platform(params: &Params) -> SecondOrderSystem<StrutLaw> {
    let hexapod = Hexapod::cubic(params.hexapod);
    let [ix, iy, iz] = params.payload.inertia;
    SecondOrderSystem {
        elongation: DMatrix::from_fn(N, N, |i, j| hexapod.jacobian[(i, j)]),
        scaling: Scaling::Diagonal(vec![0.5, 0.5, 0.5, 0.5 / ix, 0.5 / iy, 0.5 / iz]),
        linear: None,
        zeta: params.zeta.to_vec(),
        forcing: Forcing::cosine(params.excitation_per_eta().to_vec()),
        eta: params.excitation.eta,
        law: params.strut_law(),
        polynomial: None,
    }
}

/// Index of a DOF by its name (`Fx` … `Mz`, case-insensitive).
pub fn dof_index(name: &str) -> Option<usize> {
    DOF_NAMES.iter().position(|d| d.eq_ignore_ascii_case(name))
}
