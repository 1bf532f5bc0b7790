//! What the CLI hands the engine beside the model's harmonic balance:
//!
//! * one monitor function per DOF, g_d = T_d(x, Ω) in dB (Eq. 16), so the engine locates every
//!   0 dB crossing of the transmissibility as an event (the isolation onsets)
//!   ([`OnsetMonitors`]), and
//! * a progress tick at every accepted point ([`Progress`] as the run's observer).
//!
//! Floquet data of every accepted point come from the model's Hill's method, when asked for.

use crate::progress::Progress;
use continuation::{Control, Monitors, Observer, Point};
use periodic::balance::{HarmonicBalance, Operating};
use qzs_model::strut::StrutLaw;
use qzs_model::transmissibility::Transmissibility;

/// Monitor name of the 0 dB crossing of DOF `d` (its index in the state); [`dof_of_monitor`]
/// inverts it.
pub fn monitor_name(d: usize) -> String {
    format!("T[{d}]=0dB")
}

/// The DOF index of a monitor named by [`monitor_name`].
pub fn dof_of_monitor(name: &str) -> Option<usize> {
    let d = name
        .strip_prefix("T[")?
        .strip_suffix("]=0dB")?
        .parse()
        .ok()?;
    (monitor_name(d) == name).then_some(d)
}

/// The transmissibility of every DOF in dB as the engine's monitors.
pub struct OnsetMonitors<'a> {
    /// The balance whose solutions are monitored.
    pub hb: &'a HarmonicBalance<StrutLaw>,
}

impl Monitors for OnsetMonitors<'_> {
    fn count(&self) -> usize {
        self.hb.dofs()
    }

    fn values(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let t = self.hb.transmissibility(x, &Operating::from_parameters(p));
        for (o, v) in out.iter_mut().zip(t) {
            // A non-finite T (zero excitation component) never changes sign.
            *o = if v.is_finite() { v } else { 1.0 };
        }
    }

    fn name(&self, k: usize) -> String {
        monitor_name(k)
    }
}

/// The spinner ticks at every accepted point; it never stops the run.
impl Observer for Progress {
    fn accepted(&self, index: usize, point: &Point) -> Control {
        let lambda = point.lambda;
        self.update(index + 1, None, || format!("Ω = {lambda:.5}"));
        Control::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monitor_names_round_trip() {
        for d in 0..12 {
            assert_eq!(dof_of_monitor(&monitor_name(d)), Some(d));
        }
        for other in ["monitor0", "T[x]=0dB", "T[01]=0dB", "T[1]=0dB "] {
            assert_eq!(dof_of_monitor(other), None, "{other}");
        }
    }
}
