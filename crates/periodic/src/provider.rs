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
//! Ω = 0.06). Before the size, the stiffness: where the orbit at rest is too stiff for the
//! monodromy at the range's highest Ω ([`too_stiff_for_the_monodromy`]), Hill's method is chosen
//! up front, for any law (NLvib's beam).

use crate::balance::{HarmonicBalance, HbError, Operating};
use crate::hill::Hill;
use crate::hysteresis;
use crate::law::ForceLaw;
use crate::liouville;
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

    /// The default for the orbits of `hb` up to Ω = `highest`: [`FloquetMethod::Hill`] where the
    /// monodromy would refuse every orbit as stiff ([`too_stiff_for_the_monodromy`]), chosen up
    /// front; else [`FloquetMethod::Monodromy`] for a law that depends on the rate and
    /// [`FloquetMethod::for_balance`] for any other.
    pub fn default_for<L: ForceLaw>(hb: &HarmonicBalance<L>, highest: f64) -> Self {
        if too_stiff_for_the_monodromy(hb, highest) {
            FloquetMethod::Hill
        } else if hb.depends_on_rate() {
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

/// Whether the monodromy would refuse the orbits of `hb` up to Ω = `highest` as stiff, judged
/// before any orbit from the orbit at rest at `highest` ([`Monodromy::stiff_at_rest`]: the rate
/// of the linear part and of the elements' slopes at rest; N grows with T, so a refusal at the
/// highest Ω holds lower down for an orbit as stiff). NLvib's beam is (its linear part alone).
pub fn too_stiff_for_the_monodromy<L: ForceLaw>(hb: &HarmonicBalance<L>, highest: f64) -> bool {
    Monodromy::new(hb).stiff_at_rest(&hb.operating_at(highest))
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

/// What every Floquet result is checked against (docs/stability.md, "Checked labels").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Checks {
    /// Largest relative residual of Liouville's formula ([`liouville::residual`]) of Hill's
    /// multipliers: its exponents are exact eigenvalues of a truncated operator, so a selection
    /// that holds every multiplier once meets the formula to rounding.
    pub hill_liouville: f64,
    /// The same for Hill's multipliers below H = [`EDGE_FROM`], the first approximations, whose
    /// truncation moves the selected exponents' sum off the formula (a multiplier counted twice
    /// still shows: it misses by O(1)).
    pub hill_liouville_first: f64,
    /// The same for the monodromy's multipliers, whose RK4 error enters the product.
    pub monodromy_liouville: f64,
    /// Largest share of a selected Hill eigenvector on the two highest harmonic orders
    /// ([`crate::hill::HillResult::edge`]): above it the truncation at H cuts the Floquet
    /// function off, and the exponent is not that of the orbit. Checked from H = [`EDGE_FROM`].
    pub hill_edge: f64,
}

impl Default for Checks {
    /// 1e-8 (Hill; 1e-3 below H = 3), 1e-4 (monodromy), 1e-3 of an eigenvector's norm on the
    /// highest harmonics.
    fn default() -> Self {
        Checks {
            hill_liouville: 1e-8,
            hill_liouville_first: 1e-3,
            monodromy_liouville: 1e-4,
            hill_edge: 1e-3,
        }
    }
}

/// The Floquet provider of one balance: the chosen method, every result checked
/// ([`Checks`]), and the other method consulted where a check fails; for a balance with a
/// hysteretic element, neither ([`hysteresis::refusal`]).
///
/// A result that fails its checks is replaced by the other method's where that one passes its
/// own (below H = [`EDGE_FROM`], where Hill's labels are the balance's first approximation's,
/// only where the two agree: otherwise Hill's counts stay and the label is `unresolved`); where
/// both fail, the one closer to Liouville's formula is kept, and its label is
/// `unresolved` (with both reasons) unless the two agree on the unstable count and the marginal
/// flag. Every result records its method and Liouville residual.
#[derive(Debug, Clone)]
pub struct Provider<L> {
    method: FloquetMethod,
    hill: Option<Hill<L>>,
    monodromy: Monodromy<L>,
    checks: Checks,
}

/// Lowest H at which Hill's eigenvectors are checked on their highest harmonic orders (at H ≤ 2
/// the two highest orders are the whole perturbation layout but its constant) and its
/// multipliers against Liouville's formula to [`Checks::hill_liouville`].
pub const EDGE_FROM: usize = 3;

/// A checked result: the Floquet data and why it failed its checks, if it did.
type Checked = (Floquet, Option<String>);

impl<L: ForceLaw> Provider<L> {
    /// The provider of `method` for the orbits of `hb`, with each method's default accuracy
    /// and the default [`Checks`]. Hill's method is set up as the second opinion wherever it
    /// applies.
    ///
    /// # Errors
    /// [`Hill::new`]'s, when `method` is Hill's and its perturbation problem cannot be set up.
    pub fn new(method: FloquetMethod, hb: &HarmonicBalance<L>) -> Result<Self, HbError> {
        let hill = match method {
            FloquetMethod::Hill => Some(Hill::new(hb)?),
            FloquetMethod::Monodromy => Hill::new(hb).ok(),
        };
        Ok(Provider {
            method,
            hill,
            monodromy: Monodromy::new(hb),
            checks: Checks::default(),
        })
    }

    /// The same with other checks.
    pub fn with_checks(mut self, checks: Checks) -> Self {
        self.checks = checks;
        self
    }

    /// The method this provider uses first.
    pub fn method(&self) -> FloquetMethod {
        self.method
    }

    /// The checks every result passes.
    pub fn checks(&self) -> Checks {
        self.checks
    }

    /// The engine's Floquet data of the HB solution `x` at `operating`: the chosen method's,
    /// checked, or the other's where the check fails (type documentation).
    pub fn floquet(&self, x: &[f64], operating: &Operating) -> Floquet {
        let hb = self.monodromy.balance();
        if hb.is_hysteretic() {
            return hysteresis::refusal(hb.dofs());
        }
        let log = liouville::log_product(self.monodromy.balance(), x, operating);
        let (first, why) = match (self.method, &self.hill) {
            (FloquetMethod::Hill, Some(hill)) => self.by_hill(hill, x, operating, log),
            _ => self.by_monodromy(x, operating, log),
        };
        let Some(why) = why else {
            return first;
        };
        let second = match (self.method, &self.hill) {
            (FloquetMethod::Monodromy, Some(hill)) => self.by_hill(hill, x, operating, log),
            (FloquetMethod::Hill, _) => self.by_monodromy(x, operating, log),
            (FloquetMethod::Monodromy, None) => {
                return unresolved(first, why);
            }
        };
        let first_approximation = self.monodromy.balance().layout().max_harmonic < EDGE_FROM;
        // Multipliers that are not finite (an orbit too stiff for the monodromy) agree with none.
        let finite = |f: &Floquet| {
            f.multipliers
                .iter()
                .all(|(re, im)| re.is_finite() && im.is_finite())
        };
        let agree = |a: &Floquet, b: &Floquet| {
            a.unstable == b.unstable && a.marginal == b.marginal && finite(a) && finite(b)
        };
        match second {
            // Below H = 3 the monodromy of the balance orbit does not see the balance's folds
            // where they are (docs/stability.md): a disagreement leaves Hill's counts, undecided.
            (second, None) if first_approximation && !agree(&first, &second) => unresolved(
                first,
                format!(
                    "{why}; the monodromy's label differs (a first approximation, H < {EDGE_FROM})"
                ),
            ),
            (second, None) => second,
            (second, Some(other)) => {
                let agree = agree(&first, &second);
                let residual = |f: &Floquet| match f.liouville {
                    Some(r) if !r.is_nan() => r,
                    _ => f64::INFINITY,
                };
                let best = if residual(&second) < residual(&first) {
                    second
                } else {
                    first
                };
                match agree {
                    true => best,
                    false => unresolved(best, format!("{why}; {other}; their labels differ")),
                }
            }
        }
    }

    /// Hill's result, checked by Liouville's formula (`log` the expected ln Π μ) and by the
    /// share of its eigenvectors on the highest harmonics.
    fn by_hill(&self, hill: &Hill<L>, x: &[f64], operating: &Operating, log: f64) -> Checked {
        let result = hill.analyse(x, operating);
        let mut floquet = hill.floquet_of(&result);
        let residual = liouville::residual(&floquet.multipliers, log);
        floquet.liouville = Some(residual);
        floquet.method = Some(FloquetMethod::Hill.name().into());
        let (edge, h) = (result.edge(), hill.layout().max_harmonic);
        let allowed = match h >= EDGE_FROM {
            true => self.checks.hill_liouville,
            false => self.checks.hill_liouville_first,
        };
        // A NaN residual or share fails (it is not within the allowance).
        let within = |value: f64, limit: f64| value <= limit;
        let why = if !within(residual, allowed) {
            Some(format!(
                "Hill's multipliers miss Liouville's formula by {residual:.1e} (allowed {allowed:.0e})"
            ))
        } else if h >= EDGE_FROM && !within(edge, self.checks.hill_edge) {
            Some(format!(
                "Hill's eigenvectors carry {edge:.1e} of their norm on harmonics {} and {h} (allowed {:.0e})",
                h.saturating_sub(1),
                self.checks.hill_edge
            ))
        } else {
            None
        };
        (floquet, why)
    }

    /// The monodromy's result, checked by Liouville's formula; where it misses, integrated
    /// again to the target the miss asks for (half the allowed residual, the error taken as
    /// proportional to the target), and then to the formula's tolerance spread over the 2n
    /// multipliers.
    fn by_monodromy(&self, x: &[f64], operating: &Operating, log: f64) -> Checked {
        let allowed = self.checks.monodromy_liouville;
        let checked = |floquet: Floquet| {
            let residual = liouville::residual(&floquet.multipliers, log);
            let mut floquet = floquet;
            floquet.liouville = Some(residual);
            floquet.method = Some(FloquetMethod::Monodromy.name().into());
            (floquet, residual <= allowed)
        };
        let (mut floquet, mut passed) = checked(self.monodromy.floquet(x, operating));
        if let Some(why) = floquet.unresolved.take() {
            return (floquet, Some(why));
        }
        // First the target the miss asks for (the error ∝ the target), with half to spare, then
        // the formula's tolerance spread over the 2n multipliers.
        let residual = floquet.liouville.unwrap_or(f64::INFINITY);
        let scaled = self.monodromy.target() * (0.5 * allowed / residual).min(1.0);
        let strict = allowed / (4 * self.monodromy.balance().dofs()) as f64;
        let mut target = self.monodromy.target();
        for next in [scaled.max(strict), strict] {
            if passed || next >= target {
                continue;
            }
            target = next;
            (floquet, passed) = checked(self.monodromy.floquet_to(x, operating, target));
        }
        if passed {
            return (floquet, None);
        }
        let residual = floquet.liouville.unwrap_or(f64::NAN);
        let why = format!(
            "the monodromy's multipliers miss Liouville's formula by {residual:.1e} (allowed {allowed:.0e}) at an RK4 target of {target:.0e}"
        );
        (floquet, Some(why))
    }
}

/// `floquet` labelled unresolved, for `why`.
fn unresolved(mut floquet: Floquet, why: String) -> Floquet {
    floquet.unresolved = Some(why);
    floquet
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
