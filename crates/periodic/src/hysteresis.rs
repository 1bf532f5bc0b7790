//! Hysteretic elements: NLvib's elastic dry friction (Jenkins) element, a spring k in series
//! with a Coulomb slider of limit force μN, whose sampled force depends on the whole sampled
//! elongation sequence, not on each sample's δ.
//!
//! The AFT balance of such an element follows NLvib's HB_residual (case `elasticdryfriction`):
//! the elongation is sampled over two periods (2N samples δ_s, δ_{s+N} = δ_s), starting from
//! NLvib's state f_0 = 0, slider at 0, stuck (∂f_0/∂X = k ∂δ_0/∂X); at each next sample the
//! predictor f_s = k(δ_s − q_{s−1}) (q the slider position) is corrected to ±μN where
//! |f_s| ≥ μN (slip: q_s = δ_s − f_s/k, ∂f_s/∂X = 0), else kept (stick: q_s = q_{s−1},
//! ∂f_s/∂X = k(∂δ_s/∂X − ∂δ_{s−1}/∂X) + ∂f_{s−1}/∂X). The second period is analysed to the
//! layout's harmonics. The stick recursion telescopes to ∂f_s/∂X = k(∂δ_s/∂X − ∂δ_a/∂X) with a the
//! last slip sample before s (∂δ_a = 0 when there was none), which is how it is evaluated
//! ([`Tangent`]).
//!
//! Stability: the slider position is a state of its own, held in stick and slaved to δ in slip.
//! A perturbation e^{st̄}p(t̄) of the orbit perturbs the force by k(Δδ(t̄) − Δδ(t̄_a)) in stick,
//! t̄_a the last slip, which carries the factor e^{s(t̄_a − t̄)}: Hill's quadratic eigenproblem,
//! whose operator does not depend on s, holds it only at s = 0 (the HB Jacobian), and the time
//! integration behind the monodromy matrix and shooting has no slider state. So the Floquet
//! data of a balance with such an element are not computed: [`refusal`] (label `unknown`).

use crate::aft::Aft;
use crate::layout::Coefficient;
use continuation::Floquet;

/// Why the Floquet data of an orbit with a hysteretic element are not computed.
pub const REFUSAL: &str = "a hysteretic element (elastic dry friction) holds a slider state that neither Hill's method nor the monodromy matrix represents; stability not computed";

/// The Floquet data of an orbit of `dofs` DOFs with a hysteretic element: 2n NaN multipliers,
/// infinite tolerances, unresolved for [`REFUSAL`].
pub fn refusal(dofs: usize) -> Floquet {
    let m = 2 * dofs;
    let mut floquet = Floquet::new(vec![(f64::NAN, f64::NAN); m], vec![f64::INFINITY; m])
        .expect("one tolerance per multiplier");
    floquet.unresolved = Some(REFUSAL.into());
    floquet
}

/// The elastic dry friction element: stiffness k > 0 in series with a slider of limit μN > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jenkins {
    /// Spring stiffness k.
    pub stiffness: f64,
    /// Friction limit force μN.
    pub limit: f64,
}

/// The tangent ∂f_s/∂X of one sample of the march.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tangent {
    /// Slipping: ∂f_s/∂X = 0.
    Slip,
    /// Stuck since the slip at sample `anchor` (of the period, 0..N), or since the start when
    /// `None`: ∂f_s/∂X = k(∂δ_s/∂X − ∂δ_anchor/∂X).
    Stick(Option<usize>),
}

impl Jenkins {
    /// Marches the element over two periods of the N samples `delta` (module documentation) and
    /// writes the second period's forces to `force` and tangents to `tangent` (N each).
    pub fn march(&self, delta: &[f64], force: &mut [f64], tangent: &mut [Tangent]) {
        let n = delta.len();
        let (k, limit) = (self.stiffness, self.limit);
        // The start (step 0, f = 0) is the first period's and not kept.
        let (mut slider, mut state) = (0.0, Tangent::Stick(None));
        for step in 1..2 * n {
            let s = step % n;
            let mut f = k * (delta[s] - slider);
            if f.abs() >= limit {
                f = limit.copysign(f);
                slider = delta[s] - f / k;
                state = Tangent::Slip;
            } else if state == Tangent::Slip {
                state = Tangent::Stick(Some((step - 1) % n));
            }
            if step >= n {
                force[s] = f;
                tangent[s] = state;
            }
        }
    }

    /// The force coefficients `force` (layout order of `aft`) of the element under the
    /// elongation coefficients `delta` and their Jacobian `dforce` (row-major, m × m): the march
    /// over `aft`'s samples, then F₀ = ⟨f⟩, F_cos,j = 2⟨f cos jθ⟩, F_sin,j = 2⟨f sin jθ⟩ of the
    /// samples and of each column ∂f_s/∂δ_q = k(e_q(θ_s) − e_q(θ_a)) in stick (e_q the basis
    /// function of coefficient q).
    pub fn balance(&self, aft: &Aft, delta: &[f64], force: &mut [f64], dforce: &mut [f64]) {
        let n = aft.samples();
        let coefficients = aft.coefficients();
        let m = coefficients.len();
        let basis = |c: &Coefficient, s: usize| match *c {
            Coefficient::Constant => 1.0,
            Coefficient::Cos(j) => aft.basis(j, s).0,
            Coefficient::Sin(j) => aft.basis(j, s).1,
        };
        // Weight of sample s in coefficient c: 1/N for the constant, 2/N for cos and sin.
        let weight = |c: &Coefficient| match c {
            Coefficient::Constant => 1.0 / n as f64,
            _ => 2.0 / n as f64,
        };
        let elongation: Vec<f64> = (0..n)
            .map(|s| aft.synthesize_strided(delta, 0, 1, s))
            .collect();
        let mut forces = vec![0.0; n];
        let mut tangents = vec![Tangent::Slip; n];
        self.march(&elongation, &mut forces, &mut tangents);
        force.fill(0.0);
        dforce.fill(0.0);
        let mut column = vec![0.0; m];
        for s in 0..n {
            for (row, c) in coefficients.iter().enumerate() {
                force[row] += weight(c) * basis(c, s) * forces[s];
            }
            let anchor = match tangents[s] {
                Tangent::Slip => continue,
                Tangent::Stick(anchor) => anchor,
            };
            for (q, d) in coefficients.iter().enumerate() {
                let from = anchor.map_or(0.0, |a| basis(d, a));
                column[q] = self.stiffness * (basis(d, s) - from);
            }
            for (row, c) in coefficients.iter().enumerate() {
                let w = weight(c) * basis(c, s);
                for q in 0..m {
                    dforce[row * m + q] += w * column[q];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::HarmonicLayout;
    use std::f64::consts::PI;

    const ELEMENT: Jenkins = Jenkins {
        stiffness: 20.0,
        limit: 1.0,
    };

    fn aft(max_harmonic: usize, samples: usize) -> Aft {
        let layout = HarmonicLayout {
            max_harmonic,
            odd_only: false,
        };
        Aft::new(layout, samples).unwrap()
    }

    fn balance(aft: &Aft, delta: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let m = delta.len();
        let (mut force, mut dforce) = (vec![0.0; m], vec![0.0; m * m]);
        ELEMENT.balance(aft, delta, &mut force, &mut dforce);
        (force, dforce)
    }

    /// Under δ = A cos θ with kA > μN the steady loop is: slip at +μN up to θ = 0, stick
    /// f = μN − kA(1 − cos θ) until f = −μN at θ = φ, cos φ = 1 − 2μN/(kA), slip at −μN to θ = π,
    /// and the mirror image f(θ + π) = −f(θ). Integrating f cos θ and f sin θ over the half
    /// period (the other half adds the same) gives the describing function
    /// a₁ = (kA/π)(φ − sin 2φ/2), b₁ = −(4μN/π)(1 − μN/(kA)) (π A b₁ is minus the energy
    /// 4μN(A − μN/k) the slider dissipates per cycle), and no even harmonic. The samples are the
    /// loop's values exactly; what is left is the O(N⁻²) quadrature error of the kink at φ, whose
    /// slope jump kA sin φ grows with A: at N = 4096 below 1e-7 of |F₁| for kA = 1.2 … 12
    /// (measured), 1e-6 at kA = 40.
    #[test]
    fn the_first_harmonic_is_the_describing_function() {
        let aft = aft(3, 4096);
        for amplitude in [0.06, 0.1, 0.3, 0.6] {
            let mut delta = vec![0.0; 7];
            delta[1] = amplitude;
            let (force, _) = balance(&aft, &delta);
            let (k, mu) = (ELEMENT.stiffness, ELEMENT.limit);
            let ka = k * amplitude;
            let phi = (1.0 - 2.0 * mu / ka).acos();
            let a1 = ka / PI * (phi - (2.0 * phi).sin() / 2.0);
            let b1 = -4.0 * mu / PI * (1.0 - mu / ka);
            let scale = a1.hypot(b1);
            assert!(
                (force[1] - a1).abs() < 1e-6 * scale,
                "A = {amplitude}: a1 {} vs {a1}",
                force[1]
            );
            assert!(
                (force[2] - b1).abs() < 1e-6 * scale,
                "A = {amplitude}: b1 {} vs {b1}",
                force[2]
            );
            for even in [0, 3, 4] {
                assert!(force[even].abs() < 1e-12 * scale, "{even}: {}", force[even]);
            }
        }
    }

    /// Without slip (kA < μN) the element is the spring k: F = kδ, ∂F/∂δ = k I.
    #[test]
    fn below_the_limit_it_is_the_spring() {
        let aft = aft(2, 64);
        let delta = [0.01, 0.02, -0.01, 0.005, 0.003];
        let (force, dforce) = balance(&aft, &delta);
        for (q, (f, d)) in force.iter().zip(delta).enumerate() {
            assert!((f - 20.0 * d).abs() < 1e-14, "{q}: {f}");
            for p in 0..5 {
                let expected = if p == q { 20.0 } else { 0.0 };
                assert!((dforce[p * 5 + q] - expected).abs() < 1e-12);
            }
        }
    }

    /// The Jacobian of the march is the central difference of its force coefficients, at
    /// multi-harmonic elongations that stick and slip several times a period.
    #[test]
    fn the_jacobian_is_the_central_difference() {
        let aft = aft(3, 1024);
        let states = [
            [0.05, 0.3, -0.1, 0.08, 0.02, -0.04, 0.03],
            [-0.02, 0.12, 0.2, -0.06, 0.09, 0.05, -0.07],
        ];
        for delta in states {
            let (_, dforce) = balance(&aft, &delta);
            for q in 0..7 {
                let h = 1e-7;
                let shifted = |sign: f64| {
                    let mut d = delta;
                    d[q] += sign * h;
                    balance(&aft, &d).0
                };
                let (plus, minus) = (shifted(1.0), shifted(-1.0));
                for p in 0..7 {
                    let fd = (plus[p] - minus[p]) / (2.0 * h);
                    assert!(
                        (dforce[p * 7 + q] - fd).abs() < 1e-6 * 20.0,
                        "∂F{p}/∂δ{q}: {} vs {fd}",
                        dforce[p * 7 + q]
                    );
                }
            }
        }
    }
}
