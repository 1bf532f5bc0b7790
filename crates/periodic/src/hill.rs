//! Hill's method: Floquet exponents of a harmonic-balance solution from the HB Jacobian.
//!
//! A perturbation y(t̄) = e^{st̄} Σ_j Y_j e_j(t̄) of the periodic solution ū_p, expanded over the
//! perturbation layout P (all harmonics 0..=H, constant, even and odd, whatever the solution's own
//! layout), satisfies the linearised equations ÿ + (2ζ + C̄ + C(t̄))ẏ + (K̄ + K(t̄))y = 0,
//! K = ∂F̄_R/∂ū and C = ∂F̄_R/∂ū̇ along ū_p (C = Σ_i ∂f_i/∂δ̇_i D J_iᵀ J_i, zero unless the law
//! depends on the elongation rate) and K̄, C̄ the linear part. With ẏ = e^{st̄}(sp + ṗ) for
//! y = e^{st̄}p, the rate term C(sp + ṗ) splits into C∇P, which the HB Jacobian already holds (its
//! δ̇ is ∇δ), and s·C, so that
//!
//!   s² Y + s Δ₁ Y + J_P Y = 0,   Δ₁ = 2∇ + 2ζ + C̄ + ⟨C⟩_P,
//!   J_P = ∇² + (2ζ + C̄)∇ + K̄ + ⟨K⟩_P + ⟨C⟩_P∇,
//!
//! where J_P is the Jacobian of the HB residual over P at the solution (the Hill operator at s = 0),
//! ⟨·⟩_P the Toeplitz (product-to-sum) matrix of a periodic coefficient over P
//! ([`HarmonicBalance::add_rate_damping`] for ⟨C⟩_P, from the AFT's ∂f/∂δ̇ samples) and
//! ∇ = d/dt̄ in the cos/sin basis (a_k ↦ kΩ b_k, b_k ↦ −kΩ a_k); C̄ acts on each block. The
//! quadratic problem is linearised to the 2N × 2N companion form (N = n(2H + 1)) s Z = A Z,
//! A = [0 I; −J_P −Δ₁], Z = (Y, sY), and solved by faer's real eigen-decomposition with left and
//! right eigenvectors.
//! For a solution with half-wave symmetry (odd harmonics only, odd strut law) K(t̄) has even
//! harmonics only, so J_P (and ⟨C⟩_P) couple even perturbation harmonics (with the constant) only
//! among themselves, and odd ones among themselves: the two classes are solved as separate
//! eigenproblems of about half the size (a quarter of the cost each). The even class holds the
//! symmetry-breaking modes, the odd class the symmetric ones. The split is made only when every
//! coupling entry between the classes is zero to round-off in both matrices.
//!
//! Of the 2N Hill eigenvalues, 2n are Floquet exponents; the others approximate copies s + ikΩ.
//! [`Selection::Eigenvector`] (Lazarus & Thomas 2010, the default) keeps the 2n eigenvalues whose
//! eigenvector's displacement part Y is most concentrated on the central block (k = 0, the
//! constant coefficient c₀ in the cos/sin basis): the copy s + ikΩ carries the same Floquet
//! function shifted by k harmonics, so the exact exponent's copy is the one centred on k = 0.
//! [`Selection::SmallestImaginary`] keeps the 2n with the smallest |Im s|. Multipliers are
//! μ = exp(sT), T = 2π/Ω (identical for every copy of a well-resolved exponent).
//!
//! Accuracy: each eigenvalue's error is bounded to first order by κ_i ‖E‖, with κ_i =
//! ‖l_i‖‖r_i‖/|l_iᴴ r_i| its condition number (l, r the left and right eigenvectors) and ‖E‖ the
//! backward error of the eigen-solver and of the assembly of A, taken as 2M·ε·‖A‖_F for the 2M × 2M
//! companion matrix A of the eigenvalue's class (the whole one when not split). That bound,
//! times [`Hill::safety`], is the uncertainty of Re s_i used to decide stability (see
//! docs/stability.md).

use crate::balance::{faer_view, ElementBalance, HarmonicBalance, HbError, Operating};
use crate::law::ForceLaw;
use crate::layout::{Coefficient, HarmonicLayout};
use continuation::{Floquet, FloquetProvider};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Mat, Par};
use nalgebra::DMatrix;
use std::f64::consts::TAU;

/// How the 2n Floquet exponents are chosen among the 2n(2H + 1) Hill eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// Lazarus & Thomas: the eigenvectors most centred on harmonic 0 — smallest |m̄|, m̄ the mean
    /// harmonic index Σ m|c_m|²/Σ|c_m|² of the displacement part in the exponential basis
    /// c_m e^{imΩt̄}, m = −H..H (ties: smaller |Im s|, then larger share on m = 0).
    Eigenvector,
    /// Largest share of the displacement part on the constant block alone (the literal k = 0
    /// reading of the criterion; fails at low H, see docs/stability.md).
    CentralBlock,
    /// Smallest |Im s|.
    SmallestImaginary,
}

/// Hill eigenvalues and the selected Floquet exponents of one solution.
#[derive(Debug, Clone, PartialEq)]
pub struct HillResult {
    /// All 2N Hill eigenvalues (re, im).
    pub eigenvalues: Vec<(f64, f64)>,
    /// For each eigenvalue, the share of its eigenvector's displacement part on the central block.
    pub central_share: Vec<f64>,
    /// For each eigenvalue, the mean harmonic index m̄ of its eigenvector's displacement part.
    pub mean_harmonic: Vec<f64>,
    /// For each eigenvalue, the share of its eigenvector's displacement part on the two highest
    /// harmonic orders of the perturbation layout (H − 1 and H: the top of either parity class),
    /// in the exponential basis: where the truncation at H cuts the Floquet function off.
    pub edge_share: Vec<f64>,
    /// For each eigenvalue, the first-order error bound κ_i·2M·ε·‖A‖_F (before the safety factor).
    pub errors: Vec<f64>,
    /// Indices (into `eigenvalues`) of the 2n selected exponents.
    pub selected: Vec<usize>,
    /// Period T = 2π/Ω.
    pub period: f64,
}

impl HillResult {
    /// The selected Floquet exponents s (re, im).
    pub fn exponents(&self) -> Vec<(f64, f64)> {
        self.selected.iter().map(|&i| self.eigenvalues[i]).collect()
    }

    /// The largest [`HillResult::edge_share`] of the selected exponents.
    pub fn edge(&self) -> f64 {
        self.selected
            .iter()
            .map(|&i| self.edge_share[i])
            .fold(0.0, f64::max)
    }

    /// The multipliers μ = exp(sT) of the selected exponents.
    pub fn multipliers(&self) -> Vec<(f64, f64)> {
        self.exponents()
            .into_iter()
            .map(|(re, im)| {
                let r = (re * self.period).exp();
                let phase = im * self.period;
                (r * phase.cos(), r * phase.sin())
            })
            .collect()
    }
}

/// Hill's method over a perturbation layout for the solutions of one harmonic balance.
#[derive(Debug, Clone)]
pub struct Hill<L> {
    /// The balance over the perturbation layout (its Jacobian is J_P).
    perturbation: HarmonicBalance<L>,
    /// Solution layout block j goes to perturbation block `embed[j]`.
    embed: Vec<usize>,
    /// Index of the constant block in the perturbation layout (None for an odd-only perturbation).
    central: Option<usize>,
    selection: Selection,
    safety: f64,
}

impl<L: ForceLaw> Hill<L> {
    /// Hill's method for the solutions of `hb`, perturbations over all harmonics 0..=H of its
    /// layout, eigenvector selection.
    ///
    /// # Errors
    /// As [`Hill::with_layout`].
    pub fn new(hb: &HarmonicBalance<L>) -> Result<Self, HbError> {
        let h = hb.layout().max_harmonic;
        Self::with_layout(
            hb,
            HarmonicLayout {
                max_harmonic: h,
                odd_only: false,
            },
        )
    }

    /// Hill's method with the perturbation expanded over `layout`, which must hold every
    /// coefficient of the solution's layout. An odd-only layout is allowed only to demonstrate
    /// what it misses (symmetry-breaking instabilities).
    ///
    /// # Errors
    /// [`HbError::NoFundamental`] when `layout` misses a coefficient of the solution's layout;
    /// otherwise as [`HarmonicBalance::with_balance`].
    pub fn with_layout(hb: &HarmonicBalance<L>, layout: HarmonicLayout) -> Result<Self, HbError> {
        let system = hb.system().clone();
        let balance = ElementBalance::for_law(&system.law, layout)?;
        let perturbation = HarmonicBalance::with_balance(system, layout, balance)?;
        let embed = hb
            .layout()
            .coefficients()
            .iter()
            .map(|c| layout.index_of(*c).ok_or(HbError::NoFundamental))
            .collect::<Result<Vec<_>, _>>()?;
        let central = layout.index_of(Coefficient::Constant);
        Ok(Hill {
            perturbation,
            embed,
            central,
            selection: Selection::Eigenvector,
            safety: 10.0,
        })
    }

    /// The same with another selection criterion.
    pub fn with_selection(mut self, selection: Selection) -> Self {
        self.selection = selection;
        self
    }

    /// The same with another safety factor on the error bounds (default 10).
    pub fn with_safety(mut self, safety: f64) -> Self {
        self.safety = safety;
        self
    }

    /// The selection criterion in use.
    pub fn selection(&self) -> Selection {
        self.selection
    }

    /// The safety factor on the error bounds.
    pub fn safety(&self) -> f64 {
        self.safety
    }

    /// The perturbation layout.
    pub fn layout(&self) -> HarmonicLayout {
        self.perturbation.layout()
    }

    /// The solution `x` (in the solution's layout) embedded into the perturbation layout.
    pub fn embed(&self, x: &[f64]) -> Vec<f64> {
        let n = self.perturbation.dofs();
        let mut u = vec![0.0; n * self.perturbation.layout().len()];
        for (j, &to) in self.embed.iter().enumerate() {
            u[to * n..(to + 1) * n].copy_from_slice(&x[j * n..(j + 1) * n]);
        }
        u
    }

    /// Hill eigenvalues and selected exponents of the solution `x` at `operating`.
    pub fn analyse(&self, x: &[f64], operating: &Operating) -> HillResult {
        let hp = &self.perturbation;
        let n = hp.dofs();
        let coefficients = hp.layout().coefficients();
        let big = n * coefficients.len();
        let u = self.embed(x);
        let mut jp = DMatrix::zeros(big, big);
        hp.evaluate(&u, operating, None, Some(faer_view(&mut jp)));
        let rate = hp.depends_on_rate().then(|| {
            let mut c = DMatrix::zeros(big, big);
            hp.add_rate_damping(&u, operating, faer_view(&mut c));
            c
        });
        let omega = operating.omega;
        let zeta = |d: usize| operating.zeta.unwrap_or(hp.system().zeta[d]);
        let coupled = hp.system().linear.as_ref().map(|l| &l.damping);

        // Companion matrix A = [0 I; −J_P −Δ₁], one per decoupled parity class of harmonics.
        let dim = 2 * big;
        let mut eigenvalues = Vec::with_capacity(dim);
        let mut central_share = Vec::with_capacity(dim);
        let mut mean_harmonic = Vec::with_capacity(dim);
        let mut edge_share = Vec::with_capacity(dim);
        let mut errors = Vec::with_capacity(dim);
        let matrices: Vec<&DMatrix<f64>> = std::iter::once(&jp).chain(&rate).collect();
        for class in parity_classes(&matrices, &coefficients, n) {
            let m = class.len() * n;
            // Local row/column i of the class's displacement part is global row `global(i)`.
            let global = |i: usize| class[i / n] * n + i % n;
            let mut a = Mat::<f64>::zeros(2 * m, 2 * m);
            for i in 0..m {
                a[(i, m + i)] = 1.0;
                for j in 0..m {
                    a[(m + i, j)] = -jp[(global(i), global(j))];
                }
                if let Some(c) = &rate {
                    for j in 0..m {
                        a[(m + i, m + j)] = -c[(global(i), global(j))];
                    }
                }
            }
            for (b, &j) in class.iter().enumerate() {
                for d in 0..n {
                    let row = m + b * n + d;
                    a[(row, row)] -= 2.0 * zeta(d);
                    if let Some(c) = coupled {
                        for e in 0..n {
                            a[(row, m + b * n + e)] -= c[(d, e)];
                        }
                    }
                    match coefficients[j] {
                        Coefficient::Constant => {}
                        // (Δ₁Y)_a = 2kΩ b + 2ζ a, b stored in the next block (same class).
                        Coefficient::Cos(k) => a[(row, row + n)] -= 2.0 * k as f64 * omega,
                        // (Δ₁Y)_b = −2kΩ a + 2ζ b, a stored in the previous block.
                        Coefficient::Sin(k) => a[(row, row - n)] += 2.0 * k as f64 * omega,
                    }
                }
            }
            let backward = (2 * m) as f64 * f64::EPSILON * a.norm_l2();
            let (values, left, right) = eigen(&a);
            // Back to the full perturbation space (zero on the other classes).
            let full = |v: &[(f64, f64)]| {
                let mut w = vec![(0.0, 0.0); dim];
                for (i, &z) in v.iter().enumerate() {
                    w[if i < m {
                        global(i)
                    } else {
                        big + global(i - m)
                    }] = z;
                }
                w
            };
            for (i, &(re, im)) in values.iter().enumerate() {
                eigenvalues.push((re, im));
                let r = full(&right[i]);
                let norm2 = |v: &[(f64, f64)]| v.iter().map(|(x, y)| x * x + y * y).sum::<f64>();
                let total = norm2(&r[..big]);
                let share = match self.central {
                    Some(c) => norm2(&r[c * n..(c + 1) * n]) / total,
                    None => 0.0,
                };
                central_share.push(if total > 0.0 { share } else { 0.0 });
                let (mean, edge) = harmonic_content(&r, &coefficients, n);
                mean_harmonic.push(mean);
                edge_share.push(edge);
                // κ = ‖l‖‖r‖ / |l^H r| (the class's own vectors: the padding changes nothing).
                let l = &left[i];
                let r = &right[i];
                let (mut pr, mut pi) = (0.0, 0.0);
                for (&(lr, li), &(rr, ri)) in l.iter().zip(r) {
                    pr += lr * rr + li * ri;
                    pi += lr * ri - li * rr;
                }
                let kappa = (norm2(l) * norm2(r)).sqrt() / pr.hypot(pi);
                errors.push(kappa * backward);
            }
        }

        let mut order: Vec<usize> = (0..dim).collect();
        match self.selection {
            Selection::Eigenvector => sort_by_mean_harmonic(&mut order, &mean_harmonic, |i, j| {
                eigenvalues[i]
                    .1
                    .abs()
                    .total_cmp(&eigenvalues[j].1.abs())
                    .then(central_share[j].total_cmp(&central_share[i]))
            }),
            Selection::CentralBlock => order.sort_by(|&i, &j| {
                central_share[j]
                    .total_cmp(&central_share[i])
                    .then(eigenvalues[i].1.abs().total_cmp(&eigenvalues[j].1.abs()))
            }),
            Selection::SmallestImaginary => order.sort_by(|&i, &j| {
                eigenvalues[i]
                    .1
                    .abs()
                    .total_cmp(&eigenvalues[j].1.abs())
                    .then(central_share[j].total_cmp(&central_share[i]))
            }),
        }
        let selected = distinct_exponents(&order, &eigenvalues, omega, 2 * n);
        HillResult {
            eigenvalues,
            central_share,
            mean_harmonic,
            edge_share,
            errors,
            selected,
            period: TAU / omega,
        }
    }

    /// The engine's Floquet data of the solution `x` at `operating`: multipliers, exponents and
    /// the uncertainty of ln|μ| = T·Re s, which is T times the safety factor times the error bound.
    pub fn floquet(&self, x: &[f64], operating: &Operating) -> Floquet {
        self.floquet_of(&self.analyse(x, operating))
    }

    /// The engine's Floquet data of an analysed solution ([`Hill::floquet`]); refused for a
    /// hysteretic element ([`crate::hysteresis::refusal`]).
    pub fn floquet_of(&self, result: &HillResult) -> Floquet {
        if self.perturbation.is_hysteretic() {
            return crate::hysteresis::refusal(self.perturbation.dofs());
        }
        let tolerances = result
            .selected
            .iter()
            .map(|&i| self.safety * result.errors[i] * result.period)
            .collect();
        let mut floquet =
            Floquet::new(result.multipliers(), tolerances).expect("one tolerance per multiplier");
        floquet.exponents = result.exponents();
        floquet
    }
}

/// The first `count` eigenvalues of `ranked` (best first) that are not copies of one taken
/// before: s′ is a copy of s when s′ − s = ikΩ for an integer k ≠ 0, to [`COPY_TOL`] in
/// (s′ − s)T/2π. Copies give the same multiplier exp(sT), so taking two would count one multiplier
/// twice — as for a real negative multiplier, whose exponents σ ± iΩ/2 are each other's copy and
/// conjugate and rank alike (|m̄| ≈ ½ for both), or for a complex pair near −1, whose exponent
/// σ + i(Ω/2 − ε) ranks with its copy σ − i(Ω/2 + ε). Equal eigenvalues (k = 0, a double
/// multiplier) are both taken. When fewer than `count` are distinct, the best-ranked copies fill
/// the selection (Liouville's check then rejects it).
fn distinct_exponents(
    ranked: &[usize],
    eigenvalues: &[(f64, f64)],
    omega: f64,
    count: usize,
) -> Vec<usize> {
    let copy = |i: usize, j: usize| {
        let (a, b) = (eigenvalues[i], eigenvalues[j]);
        let shift = (a.1 - b.1) / omega;
        let k = shift.round();
        k != 0.0 && (shift - k).abs() <= COPY_TOL && ((a.0 - b.0) / omega).abs() <= COPY_TOL
    };
    let mut selected: Vec<usize> = Vec::with_capacity(count);
    for &i in ranked {
        if selected.len() == count {
            break;
        }
        if !selected.iter().any(|&j| copy(i, j)) {
            selected.push(i);
        }
    }
    for &i in ranked {
        if selected.len() == count {
            break;
        }
        if !selected.contains(&i) {
            selected.push(i);
        }
    }
    selected
}

/// Largest distance, in units of Ω (|Δs|T/2π), between two Hill eigenvalues that are copies of one
/// Floquet exponent up to a shift ikΩ.
pub const COPY_TOL: f64 = 1e-4;

/// Sorts `order` by |m̄| ascending, where values within 1e-9 of the first of a run count as equal
/// (conjugate pairs and balanced real vectors), and each such run by `then`. Grouping after a
/// total sort keeps the order a total order (a tolerance inside the comparator would not be
/// transitive, and the standard sort may panic on such a comparator).
fn sort_by_mean_harmonic(
    order: &mut [usize],
    mean_harmonic: &[f64],
    then: impl Fn(usize, usize) -> std::cmp::Ordering,
) {
    let m_abs = |i: usize| mean_harmonic[i].abs();
    order.sort_by(|&i, &j| m_abs(i).total_cmp(&m_abs(j)));
    let mut start = 0;
    while start < order.len() {
        let head = m_abs(order[start]);
        let run = order[start + 1..]
            .iter()
            .take_while(|&&i| m_abs(i) - head <= 1e-9)
            .count();
        let end = start + 1 + run;
        order[start..end].sort_by(|&i, &j| then(i, j));
        start = end;
    }
}

/// Mean harmonic index m̄ = Σ m|c_m|²/Σ|c_m|² of the displacement part of `r` in the exponential
/// basis (a cos kθ + b sin kθ = ½(a − ib) e^{ikθ} + ½(a + ib) e^{−ikθ}), and the share
/// Σ_{|m| ≥ H−1}|c_m|²/Σ|c_m|² on the two highest orders.
fn harmonic_content(r: &[(f64, f64)], coefficients: &[Coefficient], n: usize) -> (f64, f64) {
    let top = coefficients.iter().map(|c| c.order()).max().unwrap_or(0);
    let (mut weight, mut moment, mut edge) = (0.0, 0.0, 0.0);
    for (j, c) in coefficients.iter().enumerate() {
        for d in 0..n {
            let (ar, ai) = r[j * n + d];
            match *c {
                Coefficient::Constant => weight += ar * ar + ai * ai,
                Coefficient::Cos(k) => {
                    let (br, bi) = r[(j + 1) * n + d];
                    let plus = (ar + bi).powi(2) + (ai - br).powi(2);
                    let minus = (ar - bi).powi(2) + (ai + br).powi(2);
                    weight += 0.25 * (plus + minus);
                    moment += 0.25 * k as f64 * (plus - minus);
                    if k + 1 >= top {
                        edge += 0.25 * (plus + minus);
                    }
                }
                Coefficient::Sin(_) => {}
            }
        }
    }
    if weight > 0.0 {
        (moment / weight, edge / weight)
    } else {
        (f64::INFINITY, 1.0)
    }
}

/// The coefficient indices split into classes that J_P does not couple: even harmonics (with the
/// constant) and odd ones, when every entry of J_P between the two is zero to round-off — which
/// holds for a solution with half-wave symmetry (odd harmonics only) of an odd strut law, since
/// K(t̄) then has even harmonics only. Otherwise one class with every coefficient. Each class's
/// eigenproblem is solved on its own: two of half the size cost a quarter as much.
fn parity_classes(
    matrices: &[&DMatrix<f64>],
    coefficients: &[Coefficient],
    n: usize,
) -> Vec<Vec<usize>> {
    let parity = |c: &Coefficient| match *c {
        Coefficient::Constant => 0,
        Coefficient::Cos(k) | Coefficient::Sin(k) => k % 2,
    };
    let mut decoupled = true;
    for jp in matrices {
        let (mut cross, mut top) = (0.0f64, 0.0f64);
        for (bi, ci) in coefficients.iter().enumerate() {
            for (bj, cj) in coefficients.iter().enumerate() {
                for i in bi * n..(bi + 1) * n {
                    for j in bj * n..(bj + 1) * n {
                        let v = jp[(i, j)].abs();
                        top = top.max(v);
                        if parity(ci) != parity(cj) {
                            cross = cross.max(v);
                        }
                    }
                }
            }
        }
        decoupled &= cross <= DECOUPLED * top;
    }
    let classes: Vec<Vec<usize>> = (0..2)
        .map(|p| {
            (0..coefficients.len())
                .filter(|&j| parity(&coefficients[j]) == p)
                .collect()
        })
        .filter(|c: &Vec<usize>| !c.is_empty())
        .collect();
    if classes.len() == 2 && decoupled {
        classes
    } else {
        vec![(0..coefficients.len()).collect()]
    }
}

/// Relative size below which couplings between the parity classes count as round-off.
const DECOUPLED: f64 = 1e-12;

type ComplexVectors = Vec<Vec<(f64, f64)>>;

/// Eigenvalues and left and right eigenvectors of a real square matrix (faer, sequential).
fn eigen(a: &Mat<f64>) -> (Vec<(f64, f64)>, ComplexVectors, ComplexVectors) {
    let n = a.nrows();
    let par = Par::Seq;
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut ul = Mat::<f64>::zeros(n, n);
    let mut ur = Mat::<f64>::zeros(n, n);
    let yes = ComputeEigenvectors::Yes;
    let mut buffer = MemBuffer::new(evd::evd_scratch::<f64>(
        n,
        yes,
        yes,
        par,
        Default::default(),
    ));
    let solved = evd::evd_real(
        a.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        Some(ul.as_mut()),
        Some(ur.as_mut()),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    );
    if solved.is_err() {
        let nan = vec![(f64::NAN, f64::NAN); n];
        return (nan.clone(), vec![nan.clone(); n], vec![nan; n]);
    }
    let mut values = Vec::with_capacity(n);
    let (mut left, mut right) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut j = 0;
    while j < n {
        let column = |m: &Mat<f64>, j: usize, sign: f64| -> Vec<(f64, f64)> {
            (0..n).map(|i| (m[(i, j)], sign * m[(i, j + 1)])).collect()
        };
        if s_im[j] == 0.0 || j + 1 == n {
            values.push((s_re[j], s_im[j]));
            left.push((0..n).map(|i| (ul[(i, j)], 0.0)).collect());
            right.push((0..n).map(|i| (ur[(i, j)], 0.0)).collect());
            j += 1;
        } else {
            values.push((s_re[j], s_im[j]));
            values.push((s_re[j], -s_im[j]));
            left.push(column(&ul, j, 1.0));
            left.push(column(&ul, j, -1.0));
            right.push(column(&ur, j, 1.0));
            right.push(column(&ur, j, -1.0));
            j += 2;
        }
    }
    (values, left, right)
}

/// Hill's method as the engine's stability hook: the Floquet data of the solution `x` at the
/// balance's parameter vector `p` ([`Operating::from_parameters`]).
impl<L: ForceLaw> FloquetProvider for Hill<L> {
    fn floquet(&self, x: &[f64], p: &[f64]) -> Option<Floquet> {
        Some(Hill::floquet(self, x, &Operating::from_parameters(p)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::SecondOrderSystem;

    /// Two unit masses on unit ground springs (elements 0, 1), coupled by 0.5 δ + 0.3 δ³
    /// (element 2): an odd law, so its odd-harmonic solutions have half-wave symmetry.
    #[derive(Debug, Clone)]
    struct Chain;

    impl ForceLaw for Chain {
        fn force(&self, element: usize, d: f64) -> f64 {
            if element < 2 {
                d
            } else {
                d * (0.5 + 0.3 * d * d)
            }
        }
        fn stiffness(&self, element: usize, d: f64) -> f64 {
            if element < 2 {
                1.0
            } else {
                0.5 + 0.9 * d * d
            }
        }
        fn degree(&self) -> Option<usize> {
            Some(3)
        }
        fn name(&self) -> &'static str {
            "chain"
        }
    }

    /// A chain of |m̄| values 0.6e-9 apart (each within 1e-9 of its neighbour, not of the next but
    /// one), with secondary keys that contradict the chain: runs start at the smallest |m̄|, and
    /// within a run the secondary key decides. (A tolerance inside the comparator made the
    /// standard sort panic on such input, seen at H = 5, ζ = 0.01.)
    #[test]
    fn mean_harmonic_order_groups_runs_from_their_first_value() {
        let mean: Vec<f64> = (0..40).map(|i| 1.0 + 0.6e-9 * f64::from(i / 2)).collect();
        let secondary: Vec<f64> = (0..40).map(|i| f64::from(40 - i)).collect();
        let mut order: Vec<usize> = (0..40).rev().collect();
        sort_by_mean_harmonic(&mut order, &mean, |i, j| {
            secondary[i].total_cmp(&secondary[j])
        });
        // Runs: {0..3} (|m̄| within 1e-9 of the head 1.0), then {4..7}, …; each by secondary.
        let expected: Vec<usize> = (0..10).flat_map(|r| (4 * r..4 * r + 4).rev()).collect();
        assert_eq!(order, expected);
    }

    /// Hill eigenvalues of one DOF with two real negative multipliers μ₁ = −e^{σ₁T}, μ₂ = −e^{σ₂T}
    /// (a period-doubled orbit): each appears as the conjugate pair σ ± iΩ/2, which are copies
    /// of each other, and its copies σ ± i3Ω/2 rank behind. The ranking below puts both members of
    /// μ₁'s pair first, as |m̄| ≈ ½ for both; the selection must take one of each multiplier.
    #[test]
    fn a_real_negative_multiplier_is_selected_once() {
        let (omega, s1, s2) = (0.8, -0.01, -0.3);
        let half = 0.5 * omega;
        let eigenvalues = [
            (s1, half),
            (s1, -half),
            (s2, half),
            (s2, -half),
            (s1, 3.0 * half),
            (s2, -3.0 * half),
        ];
        let selected = distinct_exponents(&[0, 1, 2, 3, 4, 5], &eigenvalues, omega, 2);
        assert_eq!(selected, vec![0, 2]);
        // Both multipliers, each once: their product is e^{(σ₁ + σ₂)T}.
        let period = TAU / omega;
        let product: f64 = selected
            .iter()
            .map(|&i| -(eigenvalues[i].0 * period).exp())
            .product();
        assert!((product - ((s1 + s2) * period).exp()).abs() < 1e-15);
    }

    /// A complex pair near −1, μ = e^{σT ± i(π − εT)}: exponents σ ± i(Ω/2 − ε), and the copies
    /// σ ∓ i(Ω/2 + ε) of each, which rank between them. The selection takes the conjugate pair.
    #[test]
    fn a_complex_pair_near_minus_one_is_selected_as_a_pair() {
        let (omega, sigma, eps) = (1.3, -0.02, 1e-3);
        let half = 0.5 * omega;
        let eigenvalues = [
            (sigma, half - eps),
            (sigma, -half - eps),
            (sigma, -(half - eps)),
            (sigma, half + eps),
        ];
        let selected = distinct_exponents(&[0, 1, 2, 3], &eigenvalues, omega, 2);
        assert_eq!(selected, vec![0, 2]);
        // Equal eigenvalues (a double multiplier) are both taken.
        let double = [(sigma, 0.1), (sigma, 0.1), (sigma, 0.1 + omega)];
        assert_eq!(
            distinct_exponents(&[0, 2, 1], &double, omega, 2),
            vec![0, 1]
        );
    }

    /// The eigenvalues of the full 2N × 2N companion matrix, assembled here entry by entry from
    /// J_P, ζ and Ω.
    fn full_spectrum<L: ForceLaw>(hill: &Hill<L>, x: &[f64], op: &Operating) -> Vec<(f64, f64)> {
        let hp = &hill.perturbation;
        let (n, coefficients) = (hp.dofs(), hp.layout().coefficients());
        let big = n * coefficients.len();
        let mut jp = DMatrix::zeros(big, big);
        hp.evaluate(&hill.embed(x), op, None, Some(faer_view(&mut jp)));
        let a = Mat::<f64>::from_fn(2 * big, 2 * big, |i, j| {
            if i < big {
                return f64::from(u8::from(j == big + i));
            }
            let (r, d) = (i - big, (i - big) % n);
            if j < big {
                return -jp[(r, j)];
            }
            let c = j - big;
            let zeta = op.zeta.unwrap_or(hp.system().zeta[d]);
            let mut v = if c == r { -2.0 * zeta } else { 0.0 };
            match coefficients[r / n] {
                Coefficient::Cos(k) if c == r + n => v -= 2.0 * k as f64 * op.omega,
                Coefficient::Sin(k) if c + n == r => v += 2.0 * k as f64 * op.omega,
                _ => {}
            }
            v
        });
        eigen(&a).0
    }

    /// A solution of the chain forced on mass 1 (amplitude 0.5, damping 0.02) at Ω = 0.3, below
    /// both resonances (1 and √2), where it is single-valued, for the layout `h`.
    fn chain_point(h: usize) -> (HarmonicBalance<Chain>, Vec<f64>, Operating) {
        let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, -1.0]);
        let system =
            SecondOrderSystem::from_physical(&[1.0; 2], &[0.02; 2], j, &[0.5, 0.0], Chain).unwrap();
        let layout = HarmonicLayout {
            max_harmonic: h,
            odd_only: true,
        };
        let hb = HarmonicBalance::new(system, layout).unwrap();
        let op = hb.operating_at(0.3);
        let mut x = hb.low_frequency_guess(&op);
        let mut r = vec![0.0; x.len()];
        let mut jx = DMatrix::zeros(x.len(), x.len());
        for _ in 0..30 {
            hb.evaluate(&x, &op, Some(&mut r), Some(faer_view(&mut jx)));
            let dx = jx
                .clone()
                .lu()
                .solve(&nalgebra::DVector::from_column_slice(&r))
                .unwrap();
            x.iter_mut().zip(dx.iter()).for_each(|(a, d)| *a -= d);
        }
        hb.evaluate(&x, &op, Some(&mut r), None);
        assert!(r.iter().all(|v| v.abs() < 1e-10), "not a solution: {r:?}");
        (hb, x, op)
    }

    /// Half-wave symmetry decouples even and odd perturbation harmonics: the two smaller
    /// eigenproblems give the spectrum of the whole companion matrix.
    #[test]
    fn parity_split_gives_the_full_spectrum() {
        for h in [1, 3] {
            let (hb, x, op) = chain_point(h);
            let hill = Hill::new(&hb).unwrap();
            let hp = &hill.perturbation;
            let big = hp.dofs() * hp.layout().coefficients().len();
            let mut jp = DMatrix::zeros(big, big);
            hp.evaluate(&hill.embed(&x), &op, None, Some(faer_view(&mut jp)));
            let classes = parity_classes(&[&jp], &hp.layout().coefficients(), hp.dofs());
            assert_eq!(classes.len(), 2, "H = {h}: the odd solution decouples");
            let split = hill.analyse(&x, &op).eigenvalues;
            let full = full_spectrum(&hill, &x, &op);
            assert_eq!(split.len(), full.len());
            let scale = full.iter().fold(0.0f64, |m, z| m.max(z.0.hypot(z.1)));
            let nearest = |z: &(f64, f64), among: &[(f64, f64)]| {
                among
                    .iter()
                    .map(|w| (z.0 - w.0).hypot(z.1 - w.1))
                    .fold(f64::INFINITY, f64::min)
            };
            for (a, b) in [(&split, &full), (&full, &split)] {
                for z in a.iter() {
                    let d = nearest(z, b);
                    assert!(
                        d < 1e-9 * scale,
                        "H = {h}: {z:?} is {d} from the other spectrum"
                    );
                }
            }
        }
    }

    /// A perturbation Jacobian with a coupling between the parity classes is not split.
    #[test]
    fn coupled_parities_are_not_split() {
        let coefficients = HarmonicLayout {
            max_harmonic: 1,
            odd_only: false,
        }
        .coefficients();
        let mut jp = DMatrix::<f64>::identity(3, 3);
        assert_eq!(parity_classes(&[&jp], &coefficients, 1).len(), 2);
        jp[(0, 1)] = 1e-6;
        assert_eq!(
            parity_classes(&[&jp], &coefficients, 1),
            vec![vec![0, 1, 2]]
        );
    }

    /// Left and right eigenvectors follow l^H A = s l^H and A r = s r.
    #[test]
    fn eigenvector_conventions() {
        let a = Mat::<f64>::from_fn(5, 5, |i, j| {
            ((i * 7 + j * 3) % 5) as f64 - 1.5 + (i == j) as u8 as f64
        });
        let (values, left, right) = eigen(&a);
        for (k, &(sr, si)) in values.iter().enumerate() {
            for i in 0..5 {
                // (A r)_i − s r_i
                let (mut re, mut im) = (0.0, 0.0);
                for j in 0..5 {
                    re += a[(i, j)] * right[k][j].0;
                    im += a[(i, j)] * right[k][j].1;
                }
                let (rr, ri) = right[k][i];
                assert!((re - (sr * rr - si * ri)).abs() < 1e-10);
                assert!((im - (sr * ri + si * rr)).abs() < 1e-10);
                // (A^T l̄)_i − s l̄_i, i.e. (l^H A)_i = s (l^H)_i
                let (mut re, mut im) = (0.0, 0.0);
                for j in 0..5 {
                    re += a[(j, i)] * left[k][j].0;
                    im -= a[(j, i)] * left[k][j].1;
                }
                let (lr, li) = (left[k][i].0, -left[k][i].1);
                assert!((re - (sr * lr - si * li)).abs() < 1e-10, "left {k}");
                assert!((im - (sr * li + si * lr)).abs() < 1e-10, "left {k}");
            }
        }
    }
}
