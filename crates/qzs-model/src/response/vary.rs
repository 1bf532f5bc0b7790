//! Continuation in a model parameter other than Ω at a fixed Ω (`trace --vary KEY --omega W`):
//! the keys a trace may continue in ([`VARY_KEYS`], one table: name, meaning, domain, the entry of
//! the balance's parameter vector p = (Ω, ζ, η, γ)), and the operating point of a value of the
//! continued parameter ([`Continued`]).

use crate::strut::StrutLaw;
use periodic::balance::{HarmonicBalance, HbParameter, Operating};

/// The values a continued parameter may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
}

impl Domain {
    /// Whether `value` lies in the domain.
    pub fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Domain::Positive => value > 0.0,
                Domain::NonNegative => value >= 0.0,
            }
    }

    /// The domain as error messages state it: `finite and > 0`, `finite and >= 0`.
    pub fn text(self) -> &'static str {
        match self {
            Domain::Positive => "finite and > 0",
            Domain::NonNegative => "finite and >= 0",
        }
    }
}

/// A parameter a trace may continue in at fixed Ω.
#[derive(Debug, PartialEq, Eq)]
pub struct VaryKey {
    /// Its name (`--vary`, `vary=`, the document's `continuation.parameter`).
    pub name: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// The values it may take.
    pub domain: Domain,
    /// The entry of the balance's parameter vector it is.
    pub parameter: HbParameter,
}

/// Every key of `--vary`.
pub const VARY_KEYS: [VaryKey; 3] = [
    VaryKey {
        name: "forcing.scale",
        meaning: "η, the factor on the model's forcing (for the strut model the force amplitude F)",
        domain: Domain::Positive,
        parameter: HbParameter::Eta,
    },
    VaryKey {
        name: "zeta",
        meaning: "ζ, the damping ratio of every DOF",
        domain: Domain::NonNegative,
        parameter: HbParameter::Zeta,
    },
    VaryKey {
        name: "gamma",
        meaning: "γ, the coefficient of the cubic strut law (Eq. 5; --law cubic only)",
        domain: Domain::Positive,
        parameter: HbParameter::Gamma,
    },
];

/// The key named `name`.
pub fn vary_key(name: &str) -> Option<&'static VaryKey> {
    VARY_KEYS.iter().find(|k| k.name == name)
}

/// A trace in `key` at the fixed frequency Ω = `omega`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vary {
    /// The parameter continued in.
    pub key: &'static VaryKey,
    /// The fixed Ω (finite, > 0).
    pub omega: f64,
}

/// The parameter a branch is continued in, and the values of the others: the operating point of
/// each value λ of the continued parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continued {
    /// The parameter λ is.
    pub parameter: HbParameter,
    /// The values of the other parameters.
    pub base: Operating,
}

impl Continued {
    /// Ω continued, the other parameters the balance's own.
    pub fn omega(hb: &HarmonicBalance<StrutLaw>) -> Self {
        Continued {
            parameter: HbParameter::Omega,
            base: hb.operating(),
        }
    }

    /// `vary`'s parameter continued at its Ω, the others the balance's own.
    pub fn vary(hb: &HarmonicBalance<StrutLaw>, vary: &Vary) -> Self {
        Continued {
            parameter: vary.key.parameter,
            base: hb.operating_at(vary.omega),
        }
    }

    /// The operating point at λ = `lambda`.
    pub fn at(&self, lambda: f64) -> Operating {
        self.base.with(self.parameter, lambda)
    }

    /// λ as the document's `parameter` field of a point: none when λ is Ω (the point's `omega`).
    pub fn value(&self, lambda: f64) -> Option<f64> {
        (self.parameter != HbParameter::Omega).then_some(lambda)
    }
}
