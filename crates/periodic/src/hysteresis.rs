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

    /// The force coefficients `force` (layout order of `coefficients`) of the element under the
    /// elongation coefficients `delta` and their Jacobian `dforce` (row-major, m × m), over
    /// `samples` samples per period, `basis(c, s)` the basis function of coefficient c at sample
    /// s: the march, then F₀ = ⟨f⟩, F_cos,j = 2⟨f cos jθ⟩, F_sin,j = 2⟨f sin jθ⟩ of the samples
    /// and of each column ∂f_s/∂δ_q = k(e_q(θ_s) − e_q(θ_a)) in stick (e_q = basis(q, ·)).
    pub fn balance(
        &self,
        (n, coefficients): (usize, &[Coefficient]),
        basis: impl Fn(&Coefficient, usize) -> f64,
        delta: &[f64],
        force: &mut [f64],
        dforce: &mut [f64],
    ) {
        let m = coefficients.len();
        // Weight of sample s in coefficient c: 1/N for the constant, 2/N for cos and sin.
        let weight = |c: &Coefficient| match c {
            Coefficient::Constant => 1.0 / n as f64,
            _ => 2.0 / n as f64,
        };
        let elongation: Vec<f64> = (0..n)
            .map(|s| {
                coefficients
                    .iter()
                    .zip(delta)
                    .map(|(c, d)| d * basis(c, s))
                    .sum()
            })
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
