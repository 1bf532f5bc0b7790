//! Periodic orbits of any harmonically forced second-order system
//!
//! ū'' + 2ζū' + K̄ū + C̄ū' + D Jᵀ f(δ(ū)) = D f_ex(t̄),  δ = J ū or δ(ū),
//!
//! (the mass-normalised form of M ü + C u̇ + K u + Jᵀ f(J u) = F cos Ωt: D = M⁻¹, full or
//! diagonal, K̄ = M⁻¹K, C̄ = M⁻¹C), with a user-supplied element force law. Nothing here knows
//! the hexapod:
//!
//! - [`law`]: the [`law::ForceLaw`] trait (value and slope per element, polynomial degree, γ).
//! - [`forcing`]: the forcing f̄_ex (static load, harmonics, a power of Ω).
//! - [`system`]: the system [`system::SecondOrderSystem`], its scaling and linear part, its
//!   linear counterpart.
//! - [`elongation`]: small (δ = J u) or model-supplied ([`elongation::Elongation`]) kinematics.
//! - [`polynomial_stiffness`]: a polynomial force of all DOFs at once
//!   ([`polynomial_stiffness::PolynomialStiffness`], NLvib's polynomial stiffness), beside the
//!   elements.
//! - [`layout`]: harmonic layouts of the balance unknowns.
//! - [`aft`]: alternating frequency-time balance of one element, aliasing-free sample counts.
//! - [`hysteresis`]: hysteretic elements (elastic dry friction), marched over the samples.
//! - [`balance`]: the harmonic-balance residual and analytic Jacobian as a continuation problem.
//! - [`hill`]: Floquet exponents by Hill's method.
//! - [`modes`]: nonlinear modes by the extended periodic motion concept (EPMC), a continuation
//!   problem in the modal amplitude.
//! - [`monodromy`]: Floquet multipliers from the monodromy matrix of a balanced orbit (a
//!   Floquet provider, and a check of Hill).
//! - [`provider`]: Hill or the monodromy chosen at run time ([`provider::Provider`]), and the
//!   default rule by H.
//! - [`shooting`]: the exact periodic orbit by shooting on the RK4 period map.
//! - [`integrate`]: the one RK4 integrator.
//! - [`zero_one`]: the 0-1 test for chaos on a sequence (e.g. stroboscopic samples).

#![warn(missing_docs)]

pub mod aft;
pub mod balance;
pub mod elongation;
pub mod forcing;
pub mod hill;
pub mod hysteresis;
pub mod integrate;
pub mod law;
pub mod layout;
pub mod liouville;
pub mod modes;
pub mod monodromy;
pub mod polynomial_stiffness;
pub mod provider;
pub mod shooting;
pub mod system;
pub mod truncation;
pub mod zero_one;
