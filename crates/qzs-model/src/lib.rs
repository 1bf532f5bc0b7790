//! The six-DOF vibration isolation platform on a hexapod of quasi-zero-stiffness struts
//! (Zhou et al., ASME J. Vib. Acoust. 139, 034502, 2017), with the conventions of docs/model.md.
//!
//! The periodic-orbit crate ([`periodic`]: harmonic balance with AFT, Hill, monodromy, shooting,
//! RK4) is generic over the system and its force law; this crate makes the platform one instance:
//!
//! - [`magnet`]: the magnet strut (Eqs. 1-5), α_QZS and the cubic fit γ.
//! - [`strut`]: the strut law as the equations of motion use it, a [`periodic::law::ForceLaw`].
//! - [`model_file`]: model files of any N-DOF oscillator (TOML), validated into a system.
//! - [`hexapod`]: the cubic configuration, strut order and the kinematic Jacobian J.
//! - [`params`]: Tables 1-2 as a validated parameter set, the excitation from η and e.
//! - [`platform`]: the hexapod platform as a [`periodic::system::SecondOrderSystem`].
//! - [`kinematics`]: the exact (joint positions) strut kinematics, a [`periodic::elongation::Elongation`].
//! - [`strut_model`]: the 1-DOF strut model x'' + 2ζx' + k₁x + k₃x³ = F cos Ωt.
//! - [`harmonic_order`]: automatic choice of the number of harmonics H (`--harmonics auto`).
//! - [`transmissibility`]: Eqs. 15-16 and the linear counterpart in closed form.
//! - [`stability`]: Hill's data reported to the engine, time checks, predicted jumps of sweeps.
//! - [`time_domain`]: integration of the equations of motion and frequency sweeps (Eq. 17).
//! - [`response`]: the frequency-response workflow: a typed request traced (and searched, swept)
//!   into the versioned JSON document, and the summary numbers of a document.

#![warn(missing_docs)]

pub mod harmonic_order;
pub mod hexapod;
pub mod kinematics;
pub mod magnet;
pub mod model_file;
pub mod params;
pub mod platform;
pub mod response;
pub mod stability;
pub mod strut;
pub mod strut_model;
pub mod time_domain;
pub mod transmissibility;
