//! The six-DOF vibration isolation platform on a hexapod of quasi-zero-stiffness struts
//! (Zhou et al., ASME J. Vib. Acoust. 139, 034502, 2017), with the conventions of docs/model.md.
//!
//! - [`strut`]: the magnet strut law (Eqs. 1-5), α_QZS and the cubic fit γ.
//! - [`hexapod`]: the cubic configuration, strut order and the kinematic Jacobian J.
//! - [`params`]: Tables 1-2 as a validated parameter set, the excitation from η and e.
//! - [`system`]: equations of motion ū'' + 2ζū' + D Jᵀ f̄(J ū) = F̄_0 cos Ωt̄ for any strut system.
//! - [`platform`]: the hexapod platform as such a system.
//! - [`harmonics`]: harmonic layouts of the balance unknowns.
//! - [`aft`]: alternating frequency-time balance of one strut, any law, any layout.
//! - [`hb`]: the harmonic-balance residual (Eq. 14) and its analytic Jacobian, as a continuation problem.
//! - [`kinematics`]: small (δ̄ = Jū) or exact (joint positions) strut kinematics.
//! - [`strut_model`]: the 1-DOF strut model x'' + 2ζx' + k₁x + k₃x³ = F cos Ωt.
//! - [`shooting`]: the exact periodic orbit by shooting on the RK4 period map (cross-check of HB).
//! - [`harmonic_order`]: automatic choice of the number of harmonics H (`--harmonics auto`).
//! - [`transmissibility`]: Eqs. 15-16 and the linear counterpart in closed form.
//! - [`stability`]: Floquet exponents and multipliers (Hill's method, monodromy matrix) of HB solutions.
//! - [`time_domain`]: integration of the equations of motion and frequency sweeps (Eq. 17).

pub mod aft;
pub mod harmonic_order;
pub mod harmonics;
pub mod hb;
pub mod hexapod;
pub mod kinematics;
pub mod params;
pub mod platform;
pub mod shooting;
pub mod stability;
pub mod strut;
pub mod strut_model;
pub mod system;
pub mod time_domain;
pub mod transmissibility;
