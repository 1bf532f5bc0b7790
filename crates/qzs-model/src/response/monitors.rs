//! The monitors a frequency response hands the engine beside the harmonic balance: one function
//! per DOF, g_d = T_d(x, Ω) in dB (Eq. 16), so the engine locates every 0 dB crossing of the
//! transmissibility as an event (the isolation onsets).

use crate::strut::StrutLaw;
use crate::transmissibility::Transmissibility;
use continuation::Monitors;
use periodic::balance::{HarmonicBalance, Operating};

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
