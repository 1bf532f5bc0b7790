//! The amplitudes of a model file's orbits, per DOF, from the balance coefficients of each point
//! of a document: the first-harmonic amplitude A₁ = √(a₁² + b₁²) and the peak max_θ |u(θ)| of
//! u(θ) = c₀ + Σ_k (a_k cos kθ + b_k sin kθ) over one period. Both are even in the state, so a
//! forcing of the other sign (whose orbit is −u) gives the same values. The same for each
//! `[[output]]` (a combination w·u of the DOFs) and, with a moving base, for the absolute motion
//! u + r y with its displacement transmissibility.

use super::document::{BaseResponseDoc, Document};
use crate::model_file::forcing::BaseMotion;
use crate::model_file::spec::Spec;
use periodic::layout::Coefficient;

/// Phases per period and per harmonic of the grid the peak is searched on before refinement.
const SAMPLES_PER_HARMONIC: usize = 64;

/// Newton steps at most in the refinement of the peak (u'(θ) = 0).
const NEWTON_STEPS: usize = 20;

/// The m-th derivative in θ of the basis function of `c` at θ: k^m cos(kθ + mπ/2) for cos kθ,
/// k^m sin(kθ + mπ/2) for sin kθ (the mean: 1, and 0 for m > 0).
fn basis(c: Coefficient, theta: f64, m: i32) -> f64 {
    let shift = f64::from(m) * std::f64::consts::FRAC_PI_2;
    match c {
        Coefficient::Constant => f64::from(u8::from(m == 0)),
        Coefficient::Cos(k) => (k as f64).powi(m) * (k as f64 * theta + shift).cos(),
        Coefficient::Sin(k) => (k as f64).powi(m) * (k as f64 * theta + shift).sin(),
    }
}

/// d^m u_d / dθ^m at θ, with `state[j][d]` the coefficient `coefficients[j]` of DOF d.
fn derivative(
    coefficients: &[Coefficient],
    state: &[Vec<f64>],
    d: usize,
    theta: f64,
    m: i32,
) -> f64 {
    coefficients
        .iter()
        .zip(state)
        .map(|(&c, block)| block[d] * basis(c, theta, m))
        .sum()
}

/// A₁ per DOF: √(a₁² + b₁²) of the `Cos(1)` and `Sin(1)` blocks.
pub fn first_harmonic(coefficients: &[Coefficient], state: &[Vec<f64>]) -> Vec<f64> {
    let block = |want: Coefficient| {
        coefficients
            .iter()
            .position(|&c| c == want)
            .map(|j| state[j].as_slice())
    };
    let dofs = state.first().map_or(0, Vec::len);
    match (block(Coefficient::Cos(1)), block(Coefficient::Sin(1))) {
        (Some(a), Some(b)) => a.iter().zip(b).map(|(a, b)| a.hypot(*b)).collect(),
        _ => vec![0.0; dofs],
    }
}

/// max_θ |u_d(θ)| per DOF: the largest |u| on a grid of 64 (H + 1) phases, refined by Newton's
/// method on u'(θ) = 0 from there (kept when it does not lower |u|).
pub fn peak(coefficients: &[Coefficient], state: &[Vec<f64>]) -> Vec<f64> {
    let top = coefficients
        .iter()
        .map(|c| match c {
            Coefficient::Constant => 0,
            Coefficient::Cos(k) | Coefficient::Sin(k) => *k,
        })
        .max()
        .unwrap_or(0);
    let samples = SAMPLES_PER_HARMONIC * (top + 1);
    let dofs = state.first().map_or(0, Vec::len);
    let u = |d: usize, theta: f64, m: i32| derivative(coefficients, state, d, theta, m);
    (0..dofs)
        .map(|d| {
            let (mut theta, best) = (0..samples)
                .map(|i| {
                    let theta = std::f64::consts::TAU * i as f64 / samples as f64;
                    (theta, u(d, theta, 0).abs())
                })
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((0.0, 0.0));
            for _ in 0..NEWTON_STEPS {
                let step = u(d, theta, 1) / u(d, theta, 2);
                if !step.is_finite() {
                    break;
                }
                theta -= step;
                if step.abs() <= 1e-15 * theta.abs().max(1.0) {
                    break;
                }
            }
            best.max(u(d, theta, 0).abs())
        })
        .collect()
}

/// The channels of a model file's orbit: its DOFs, then each `[[output]]` Σ_d w_d u_d (the
/// default: the DOFs only).
#[derive(Debug, Clone, Default)]
pub(crate) struct Channels {
    /// Per output, its name.
    names: Vec<String>,
    /// Per output, its weights w.
    weights: Vec<Vec<f64>>,
    /// Per channel, its influence r (w·r for an output) and the base motion, for a base.
    base: Option<(Vec<f64>, BaseMotion)>,
}

impl Channels {
    pub(crate) fn of(spec: &Spec) -> Self {
        let names = spec.output.iter().map(|o| o.name.clone()).collect();
        let weights: Vec<Vec<f64>> = spec.output.iter().map(|o| o.weights.clone()).collect();
        let base = spec.base.as_ref().and_then(|b| {
            let motion = b.motion().ok()?;
            let dot = |w: &Vec<f64>| w.iter().zip(&b.influence).map(|(w, r)| w * r).sum();
            let influence = b.influence.iter().copied().chain(weights.iter().map(dot));
            Some((influence.collect(), motion))
        });
        Channels {
            names,
            weights,
            base,
        }
    }

    /// The outputs' names.
    pub(crate) fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The coefficient blocks of the channels from those of the DOFs.
    pub(crate) fn state(&self, state: &[Vec<f64>]) -> Vec<Vec<f64>> {
        state
            .iter()
            .map(|block| {
                let outputs = self
                    .weights
                    .iter()
                    .map(|w| w.iter().zip(block).map(|(w, u)| w * u).sum::<f64>());
                block.iter().copied().chain(outputs).collect()
            })
            .collect()
    }

    /// The absolute motion u + r y of the channels at Ω, y = y_c cos Ωt.
    fn base_response(
        &self,
        coefficients: &[Coefficient],
        channels: &[Vec<f64>],
        omega: f64,
    ) -> Option<BaseResponseDoc> {
        let (influence, motion) = self.base.as_ref()?;
        let y = motion.cos_at(omega);
        let mut absolute = channels.to_vec();
        let cos = coefficients
            .iter()
            .position(|c| *c == Coefficient::Cos(1))?;
        for (u, r) in absolute[cos].iter_mut().zip(influence) {
            *u += r * y;
        }
        let absolute_amplitude = first_harmonic(coefficients, &absolute);
        Some(BaseResponseDoc {
            transmissibility: absolute_amplitude.iter().map(|a| a / y.abs()).collect(),
            absolute_peak: peak(coefficients, &absolute),
            absolute_amplitude,
        })
    }
}

/// Fills `amplitude`, `peak` and, for a base-excited model, `base` of every point and special
/// point of `doc` whose balance holds `coefficients` (the blocks of `doc.coefficients`), and the
/// names of the model file's `[[output]]`s, which follow the DOFs.
pub fn add_amplitudes(doc: &mut Document, coefficients: &[Coefficient]) {
    let Some(spec) = doc.provenance.model_file.as_ref() else {
        return;
    };
    let channels = Channels::of(spec);
    doc.outputs = channels.names();
    for b in &mut doc.branches {
        for p in &mut b.points {
            let state = channels.state(&p.state);
            p.amplitude = Some(first_harmonic(coefficients, &state));
            p.peak = Some(peak(coefficients, &state));
            p.base = channels.base_response(coefficients, &state, p.omega);
        }
        for s in &mut b.special_points {
            let state = channels.state(&s.state);
            s.amplitude = Some(first_harmonic(coefficients, &state));
            s.peak = Some(peak(coefficients, &state));
            s.base = channels.base_response(coefficients, &state, s.omega);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// u = cos(θ − φ) + ½ cos 3(θ − φ) has its maximum 3/2 at θ = φ (u'' = −1 − 9/2 < 0 there,
    /// and |u| ≤ 1 + ½ everywhere); its first harmonic has amplitude 1. A phase off the grid.
    #[test]
    fn peak_and_first_harmonic_of_a_shifted_two_harmonic_orbit() {
        let phi: f64 = 0.123_456_7;
        let coefficients = [
            Coefficient::Cos(1),
            Coefficient::Sin(1),
            Coefficient::Cos(3),
            Coefficient::Sin(3),
        ];
        let state = vec![
            vec![phi.cos(), -2.0 * phi.cos()],
            vec![phi.sin(), -2.0 * phi.sin()],
            vec![0.5 * (3.0 * phi).cos(), -(3.0 * phi).cos()],
            vec![0.5 * (3.0 * phi).sin(), -(3.0 * phi).sin()],
        ];
        let a = first_harmonic(&coefficients, &state);
        let p = peak(&coefficients, &state);
        assert!(
            (a[0] - 1.0).abs() < 1e-15 && (a[1] - 2.0).abs() < 1e-15,
            "{a:?}"
        );
        assert!(
            (p[0] - 1.5).abs() < 1e-14 && (p[1] - 3.0).abs() < 1e-14,
            "{p:?}"
        );
    }
}
