//! The force law of the elements of a [`crate::system::SecondOrderSystem`].
//!
//! Element i of m carries the scalar force f_i(δ_i) of its elongation δ_i (δ = J u for small
//! kinematics, δ(u) for [`crate::elongation::Elongation`]); the balance, Hill's method,
//! the monodromy matrix and the integrator need f_i and its slope f_i' = df_i/dδ only. A law may
//! carry one coefficient γ that every element force is proportional to (f_i = γ g_i(δ)), which
//! then is the continuation parameter `gamma`.
//!
//! A law may also depend on the elongation rate, f_i(δ, δ̇) (nonlinear damping): it says so with
//! [`ForceLaw::depends_on_rate`] and gives value and both slopes with [`ForceLaw::force_rate`].
//! The element-level AFT balance then samples δ̇ as well and its Jacobian gains the ∂f/∂δ̇ terms
//! (and ∂R/∂Ω, since δ̇ scales with Ω), and the integrator (so shooting) passes J u̇; Hill's method
//! and the monodromy matrix refuse such laws. A law without rate dependence pays nothing: every
//! rate term sits behind `depends_on_rate()`.
//!
//! An element may be hysteretic ([`ForceLaw::hysteresis`], NLvib's elastic dry friction): its
//! force depends on the whole sampled elongation history, not on δ_i. The AFT balance marches it
//! ([`crate::hysteresis`]); the monodromy matrix, shooting and the integrator cannot hold its
//! slider state and refuse it. A law without hysteretic elements pays nothing.

use crate::hysteresis::Jenkins;
use std::fmt::Debug;

/// Laws whose balance has a closed form the balance uses instead of sampling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawShape {
    /// f_i(δ) = δ for every element: the balance of the force is the elongation's.
    Identity,
    /// f_i(δ) = γ δ³ for every element, γ = [`ForceLaw::gamma`].
    PureCubic,
    /// Anything else: balanced by alternating frequency-time sampling.
    General,
}

/// The scalar force law of every element: value and slope, and what the balance may exploit.
pub trait ForceLaw: Debug + Clone + Send + Sync {
    /// Force f_i(δ) of element `element` at elongation δ.
    fn force(&self, element: usize, delta: f64) -> f64;

    /// Slope f_i'(δ) = df_i/dδ of element `element`.
    fn stiffness(&self, element: usize, delta: f64) -> f64;

    /// The polynomial degree of f_i in δ (the largest over the elements; for a law that depends
    /// on the rate, the total degree in δ and δ̇), or `None` when f is not a polynomial. A degree p makes the AFT balance over harmonics 0..=H exact with
    /// (p + 1)H + 1 samples per period, and fewer are refused (aliasing).
    fn degree(&self) -> Option<usize>;

    /// Whether every f_i is continuously differentiable (`true` unless overridden). A kink, as in
    /// an exact unilateral spring, leaves harmonics that decay only like 1/k² and an AFT
    /// aliasing error that falls slowly with the samples, so the default sampling takes many
    /// more ([`crate::balance::ElementBalance::default_samples`]).
    fn is_smooth(&self) -> bool {
        true
    }

    /// Short name used in messages, e.g. `cubic`.
    fn name(&self) -> &'static str;

    /// Replaces each elongation δ_i in `values` (element i at index i) by f_i(δ_i). A law may
    /// override it to choose its formula once for all elements (the integrator's inner loop).
    fn force_in_place(&self, values: &mut [f64]) {
        for (i, v) in values.iter_mut().enumerate() {
            *v = self.force(i, *v);
        }
    }

    /// max_i max(|f_i'(δ)|, |f_i'(−δ)|) over the `elements` elements (the integrator's step
    /// bound). A law alike in every element may evaluate one.
    fn stiffness_bound(&self, elements: usize, delta: f64) -> f64 {
        (0..elements)
            .map(|i| {
                self.stiffness(i, delta)
                    .abs()
                    .max(self.stiffness(i, -delta).abs())
            })
            .fold(0.0, f64::max)
    }

    /// Whether f_i depends on the elongation rate δ̇ as well (nonlinear damping); `false` unless
    /// overridden, and then [`ForceLaw::force_rate`] is never called.
    fn depends_on_rate(&self) -> bool {
        false
    }

    /// (f_i(δ, δ̇), ∂f_i/∂δ, ∂f_i/∂δ̇) of element `element`; for a law without rate dependence
    /// (the default) (f_i(δ), f_i'(δ), 0).
    fn force_rate(&self, element: usize, delta: f64, _rate: f64) -> (f64, f64, f64) {
        (
            self.force(element, delta),
            self.stiffness(element, delta),
            0.0,
        )
    }

    /// The hysteretic element that element `element` is, if it is one (its balance is then
    /// [`crate::hysteresis`]'s march, and `force`/`stiffness` are not used by the balance);
    /// `None` unless overridden.
    fn hysteresis(&self, _element: usize) -> Option<Jenkins> {
        None
    }

    /// Whether any of the `elements` elements is hysteretic ([`ForceLaw::hysteresis`]).
    fn is_hysteretic(&self, elements: usize) -> bool {
        (0..elements).any(|i| self.hysteresis(i).is_some())
    }

    /// Whether a closed-form balance applies ([`LawShape`]); `General` unless overridden.
    fn shape(&self) -> LawShape {
        LawShape::General
    }

    /// The coefficient γ every element force is proportional to, when the law has one; it is
    /// then a continuation parameter. `None` unless overridden.
    fn gamma(&self) -> Option<f64> {
        None
    }

    /// The same law with γ replaced (called once per evaluation of a balance continued in γ, so
    /// keep it cheap); laws without γ return themselves.
    fn with_gamma(&self, _gamma: f64) -> Self {
        self.clone()
    }
}
