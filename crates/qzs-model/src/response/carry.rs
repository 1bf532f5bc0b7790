//! Carrying solutions of the balance at a low H up to a higher H by harmonic enrichment at fixed
//! Ω: the state at H is embedded at the next order with the new harmonics zero
//! ([`HarmonicBalance::embed`]) and Newton-corrected at the same Ω
//! ([`HarmonicBalance::solve_at`]), order by order (H + 2, H + 4, … for an odd layout) up to the
//! target. Small steps keep each correction in Newton's basin where the higher harmonics are a
//! few per cent of the fundamental; where they are not, the carrying of that point fails, and
//! says at which order.

use crate::strut::StrutLaw;
use periodic::balance::{HarmonicBalance, HbError};
use periodic::layout::HarmonicLayout;

/// The balances between a low layout and a target one, each order in turn.
pub struct Ladder<'t> {
    /// The layout carried from.
    from: HarmonicLayout,
    /// The balances at the orders strictly between `from` and the target.
    rungs: Vec<HarmonicBalance<StrutLaw>>,
    /// The target balance.
    target: &'t HarmonicBalance<StrutLaw>,
}

/// Why a point could not be carried: Newton failed at this harmonic order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotCarried {
    /// The order H whose solve failed.
    pub at_harmonic: usize,
}

impl<'t> Ladder<'t> {
    /// The ladder from `from` (same system, kinematics and parity as `target`) up to `target`:
    /// no intermediate order when `from` is not below it (the carrying then only truncates or
    /// copies and corrects at the target).
    ///
    /// # Errors
    /// The [`HbError`] of an intermediate balance.
    pub fn new(
        from: HarmonicLayout,
        target: &'t HarmonicBalance<StrutLaw>,
    ) -> Result<Self, HbError> {
        let top = target.layout();
        let step = if top.odd_only { 2 } else { 1 };
        let rungs = (from.max_harmonic + step..top.max_harmonic)
            .step_by(step)
            .map(|max_harmonic| {
                HarmonicBalance::with_kinematics(
                    target.system().clone(),
                    HarmonicLayout {
                        max_harmonic,
                        odd_only: top.odd_only,
                    },
                    target.kinematics().clone(),
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            from,
            rungs,
            target,
        })
    }

    /// The solution `x` of the `from` balance at Ω, carried up to the target balance.
    ///
    /// # Errors
    /// [`NotCarried`] naming the order whose solve failed.
    pub fn carry(&self, x: &[f64], omega: f64) -> Result<Vec<f64>, NotCarried> {
        let mut state = (x.to_vec(), self.from);
        for hb in self.rungs.iter().chain(std::iter::once(self.target)) {
            let guess = hb.embed(&state.0, state.1);
            let layout = hb.layout();
            let (solved, _) = hb
                .solve_at(guess, &hb.operating_at(omega))
                .ok_or(NotCarried {
                    at_harmonic: layout.max_harmonic,
                })?;
            state = (solved, layout);
        }
        Ok(state.0)
    }
}
