//! The continuation problem the CLI traces: the model's harmonic balance, delegated, plus
//!
//! * one monitor function per DOF, g_d = T_d(x, Ω) in dB (Eq. 16), so the engine locates every
//!   0 dB crossing of the transmissibility as an event (the isolation onsets), and
//! * a progress tick in the engine's per-accepted-point progress callback
//!   ([`Problem::accepted`]), and
//! * Floquet data of every accepted point by Hill's method, when asked for.

use crate::progress::Progress;
use continuation::{Floquet, Problem};
use nalgebra::DMatrix;
use qzs_model::periodic::balance::HarmonicBalance;
use qzs_model::periodic::hill::Hill;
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

/// Harmonic balance with transmissibility monitors and a progress hook.
pub struct Traced<'a> {
    /// The model's problem, to which residual and Jacobians are delegated.
    pub hb: &'a HarmonicBalance<StrutLaw>,
    /// Spinner ticked at every accepted point, when stderr is a terminal.
    pub progress: &'a Progress,
    /// Hill's method for the Floquet multipliers of each point (`None`: no stability).
    pub hill: Option<Hill<StrutLaw>>,
}

impl Problem for Traced<'_> {
    fn dim(&self) -> usize {
        self.hb.dim()
    }

    fn residual(&self, x: &[f64], lambda: f64, out: &mut [f64]) {
        self.hb.residual(x, lambda, out)
    }

    fn jacobian(&self, x: &[f64], lambda: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        self.hb.jacobian(x, lambda, jx, jl)
    }

    fn residual_and_jacobian(
        &self,
        x: &[f64],
        lambda: f64,
        out: &mut [f64],
        jx: &mut DMatrix<f64>,
        jl: &mut [f64],
    ) {
        self.hb.residual_and_jacobian(x, lambda, out, jx, jl)
    }

    fn monitor_count(&self) -> usize {
        self.hb.dofs()
    }

    fn monitors(&self, x: &[f64], lambda: f64, out: &mut [f64]) {
        let t = self.hb.transmissibility(x, &self.hb.operating_at(lambda));
        for (o, v) in out.iter_mut().zip(t) {
            // A non-finite T (zero excitation component) never changes sign.
            *o = if v.is_finite() { v } else { 1.0 };
        }
    }

    fn monitor_name(&self, k: usize) -> String {
        monitor_name(k)
    }

    fn floquet(&self, x: &[f64], lambda: f64) -> Option<Floquet> {
        let hill = self.hill.as_ref()?;
        Some(hill.floquet(x, &self.hb.operating_at(lambda)))
    }

    fn accepted(&self, index: usize, _x: &[f64], lambda: f64) {
        self.progress
            .update(index + 1, None, || format!("Ω = {lambda:.5}"));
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
