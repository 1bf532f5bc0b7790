//! Turns of λ at corners, one fold per band ([`Settings::corner_fold_band`]).
//!
//! On a piecewise-smooth branch (a kink of the force law sampled by the balance) dλ/ds may change
//! sign at a corner, where Moore–Spence finds no fold (J_x is regular on both sides). A sampled
//! unilateral spring makes λ zigzag back and forth at many corners: NLvib's example 03 at
//! N = 1024 turns hundreds of times between Ω = 0.5 and 0.8, all but twice (where the curve
//! turns as NLvib's does) by at most 1e-4 relative. This filter sees the events of a trace in order and passes
//! them on, except that it holds them behind a candidate corner turn:
//! - a corner turn in the direction of the trend (a maximum of λ while λ rises) becomes the
//!   candidate, unless the candidate is more extreme (then it is dropped); the old candidate
//!   is dropped and what it held passed on;
//! - a corner turn against the trend, a rebound inside the band, is dropped;
//! - a point beyond the candidate in the trend's direction drops it; a point back from it by
//!   more than the band, max(|λ|, `param_floor`)·`corner_fold_band`, confirms it, as does a
//!   fold of a smooth piece or the stop: the candidate is passed on with what it held, and the
//!   trend reverses (at a smooth fold too).
//!
//! Without corners nothing is held, and the events pass unchanged.

use crate::Settings;
use std::collections::VecDeque;

/// A fold event's turn of λ: +1 a maximum, −1 a minimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Turn {
    /// At a corner step, where Moore–Spence did not converge.
    Corner(f64),
    /// Any other fold.
    Smooth(f64),
}

/// What the filter sees of an event of the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Seen {
    /// An accepted point at λ.
    Point(f64),
    /// A fold at λ and its turn.
    Fold(f64, Turn),
    /// The stop, the last event.
    Stop,
    /// Anything else.
    Other,
}

/// The filter's state (module doc), over the trace's events `E`.
pub(crate) struct CornerTurns<E> {
    band: f64,
    floor: f64,
    /// +1 while λ rises, −1 while it falls.
    trend: f64,
    /// The candidate's λ and event, and the events after it.
    candidate: Option<(f64, E)>,
    held: VecDeque<E>,
}

impl<E> CornerTurns<E> {
    /// The filter of a trace that starts with dλ/ds of the sign of `trend`.
    pub(crate) fn new(trend: f64, s: &Settings) -> Self {
        Self {
            band: s.corner_fold_band,
            floor: s.param_floor,
            trend: if trend < 0.0 { -1.0 } else { 1.0 },
            candidate: None,
            held: VecDeque::new(),
        }
    }

    /// Takes the trace's next `event`, seen as `seen`, and appends what it passes to `out`.
    pub(crate) fn push(&mut self, event: E, seen: Seen, out: &mut VecDeque<E>) {
        match seen {
            Seen::Fold(lambda, Turn::Corner(kind)) => {
                if kind != self.trend {
                    return;
                }
                match &self.candidate {
                    Some((c, _)) if self.trend * (lambda - c) <= 0.0 => {}
                    _ => {
                        self.drop_candidate(out);
                        self.candidate = Some((lambda, event));
                    }
                }
            }
            Seen::Fold(_, Turn::Smooth(kind)) => {
                self.confirm(out);
                self.trend = -kind;
                out.push_back(event);
            }
            Seen::Point(lambda) if self.candidate.is_some() => {
                let c = self.candidate.as_ref().map_or(0.0, |c| c.0);
                let back = self.trend * (c - lambda);
                if back < 0.0 {
                    self.drop_candidate(out);
                    out.push_back(event);
                } else if back > self.band * c.abs().max(self.floor) {
                    self.confirm(out);
                    out.push_back(event);
                } else {
                    self.held.push_back(event);
                }
            }
            Seen::Stop => {
                self.confirm(out);
                out.push_back(event);
            }
            _ if self.candidate.is_some() => self.held.push_back(event),
            _ => out.push_back(event),
        }
    }

    /// Drops the candidate, passing on what it held.
    fn drop_candidate(&mut self, out: &mut VecDeque<E>) {
        self.candidate = None;
        out.extend(self.held.drain(..));
    }

    /// Passes on the candidate and what it held; the trend reverses.
    fn confirm(&mut self, out: &mut VecDeque<E>) {
        if let Some((_, event)) = self.candidate.take() {
            out.push_back(event);
            out.extend(self.held.drain(..));
            self.trend = -self.trend;
        }
    }
}
