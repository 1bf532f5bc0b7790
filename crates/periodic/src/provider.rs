//! The Floquet method chosen at run time: Hill's method ([`Hill`]) or the monodromy matrix
//! ([`Monodromy`]) behind one type, [`Provider`], and the rule that picks one from the size of
//! Hill's eigenproblem ([`FloquetMethod::for_balance`]).
//!
//! The rule (docs/stability.md, "Choosing the method"): Hill while its perturbation problem is
//! small, N = n(2H + 1) ≤ [`HILL_MAX_SIZE`] (the hexapod at H = 1, a 1-DOF model up to H = 14):
//! there it costs ~0.2 ms a point and its labels are the balance's own (its multiplier +1 sits
//! at the HB Jacobian's folds and branch points, so a located change coincides with the tangent
//! test's, and a jump's landing is labelled consistently with the branch it left); the
//! monodromy above, where Hill's cost grows as N³ (7 ms a point at H = 7 and 38 ms at H = 17 on
//! the hexapod, against 0.4–1 ms) and its truncation error shows (2e-2 in ln|μ| at H = 17 below
//! Ω = 0.06).

use crate::balance::{HarmonicBalance, HbError, Operating};
use crate::hill::Hill;
use crate::law::ForceLaw;
use crate::monodromy::Monodromy;
use continuation::{Floquet, FloquetProvider};
use serde::{Deserialize, Serialize};

/// How the Floquet multipliers of an orbit are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FloquetMethod {
    /// Hill's method: eigenvalues of the HB Jacobian's perturbation problem ([`Hill`]).
    Hill,
    /// The monodromy matrix of the variational equations along the HB orbit ([`Monodromy`]).
    Monodromy,
}

/// Largest size N = n(2H + 1) of Hill's perturbation problem for which
/// [`FloquetMethod::for_balance`] picks Hill's method.
pub const HILL_MAX_SIZE: usize = 30;

impl FloquetMethod {
    /// The default for a balance of `dofs` DOFs and highest harmonic `max_harmonic`:
    /// [`FloquetMethod::Hill`] when n(2H + 1) ≤ [`HILL_MAX_SIZE`], else
    /// [`FloquetMethod::Monodromy`] (module documentation).
    pub fn for_balance(dofs: usize, max_harmonic: usize) -> Self {
        if dofs * (2 * max_harmonic + 1) <= HILL_MAX_SIZE {
            FloquetMethod::Hill
        } else {
            FloquetMethod::Monodromy
        }
    }

    /// The default for the orbits of `hb`: [`FloquetMethod::Monodromy`] for a law that depends on
    /// the rate (which Hill's method does not hold), else [`FloquetMethod::for_balance`].
    pub fn default_for<L: ForceLaw>(hb: &HarmonicBalance<L>) -> Self {
        if hb.depends_on_rate() {
            FloquetMethod::Monodromy
        } else {
            FloquetMethod::for_balance(hb.dofs(), hb.layout().max_harmonic)
        }
    }

    /// `hill` or `monodromy`, the name in documents and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FloquetMethod::Hill => "hill",
            FloquetMethod::Monodromy => "monodromy",
        }
    }
}

/// The Floquet data of an HB solution at an operating point, by whichever method: what a caller
/// that labels single orbits needs (the engine's [`FloquetProvider`] takes the parameter vector).
pub trait OrbitFloquet {
    /// The engine's Floquet data of the HB solution `x` at `operating`.
    fn floquet_at(&self, x: &[f64], operating: &Operating) -> Floquet;
}

impl<L: ForceLaw> OrbitFloquet for Hill<L> {
    fn floquet_at(&self, x: &[f64], operating: &Operating) -> Floquet {
        self.floquet(x, operating)
    }
}

impl<L: ForceLaw> OrbitFloquet for Monodromy<L> {
    fn floquet_at(&self, x: &[f64], operating: &Operating) -> Floquet {
        self.floquet(x, operating)
    }
}

impl<L: ForceLaw> OrbitFloquet for Provider<L> {
    fn floquet_at(&self, x: &[f64], operating: &Operating) -> Floquet {
        self.floquet(x, operating)
    }
}

/// The Floquet provider of one balance by the chosen method.
#[derive(Debug, Clone)]
pub enum Provider<L> {
    /// Hill's method.
    Hill(Hill<L>),
    /// The monodromy matrix.
    Monodromy(Monodromy<L>),
}

impl<L: ForceLaw> Provider<L> {
    /// The provider of `method` for the orbits of `hb`, with each method's default accuracy.
    ///
    /// # Errors
    /// [`Hill::new`]'s, when Hill's perturbation problem cannot be set up (among them
    /// [`HbError::RateDependentFloquet`] for a law that depends on the rate: the monodromy matrix
    /// holds those terms, Hill's method not yet).
    pub fn new(method: FloquetMethod, hb: &HarmonicBalance<L>) -> Result<Self, HbError> {
        Ok(match method {
            FloquetMethod::Hill => Provider::Hill(Hill::new(hb)?),
            FloquetMethod::Monodromy => Provider::Monodromy(Monodromy::new(hb)),
        })
    }

    /// The method this provider uses.
    pub fn method(&self) -> FloquetMethod {
        match self {
            Provider::Hill(_) => FloquetMethod::Hill,
            Provider::Monodromy(_) => FloquetMethod::Monodromy,
        }
    }

    /// The engine's Floquet data of the HB solution `x` at `operating` ([`Hill::floquet`] or
    /// [`Monodromy::floquet`]).
    pub fn floquet(&self, x: &[f64], operating: &Operating) -> Floquet {
        match self {
            Provider::Hill(hill) => hill.floquet(x, operating),
            Provider::Monodromy(monodromy) => monodromy.floquet(x, operating),
        }
    }
}

/// Either method as the engine's stability hook, at the balance's parameter vector `p`.
impl<L: ForceLaw> FloquetProvider for Provider<L> {
    fn floquet(&self, x: &[f64], p: &[f64]) -> Option<Floquet> {
        Some(Provider::floquet(self, x, &Operating::from_parameters(p)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hexapod (n = 6): Hill at H = 1 and 2 (N = 18, 30), the monodromy from H = 3 (N = 42);
    /// one DOF: Hill up to H = 14 (N = 29), the monodromy from H = 15 (N = 31).
    #[test]
    fn the_rule_is_hill_for_a_small_eigenproblem_and_the_monodromy_above() {
        for (n, h, method) in [
            (6, 1, FloquetMethod::Hill),
            (6, 2, FloquetMethod::Hill),
            (6, 3, FloquetMethod::Monodromy),
            (6, 17, FloquetMethod::Monodromy),
            (1, 7, FloquetMethod::Hill),
            (1, 14, FloquetMethod::Hill),
            (1, 15, FloquetMethod::Monodromy),
        ] {
            assert_eq!(FloquetMethod::for_balance(n, h), method, "n = {n}, H = {h}");
        }
    }

    /// The serde form (a lowercase string) is the name; other strings are rejected.
    #[test]
    fn names_are_the_serde_names() {
        use serde::de::value::{Error, StrDeserializer};
        use serde::de::IntoDeserializer;
        let parse = |name: &str| {
            let de: StrDeserializer<Error> = name.into_deserializer();
            FloquetMethod::deserialize(de).ok()
        };
        for method in [FloquetMethod::Hill, FloquetMethod::Monodromy] {
            assert_eq!(parse(method.name()), Some(method));
        }
        assert_eq!(parse("Hill"), None);
        assert_eq!(parse("auto"), None);
    }
}
