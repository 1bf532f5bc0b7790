//! Alternating frequency-time (AFT) balance of one element: the Fourier coefficients of f(δ(t̄)) and
//! their Jacobian for any [`ForceLaw`] and any [`HarmonicLayout`].
//!
//! δ(θ) = c₀ + Σ_k (a_k cos kθ + b_k sin kθ) is sampled at θ_s = 2πs/N; f̄ and f̄' are evaluated there
//! and analysed by FFT (rustfft). With ⟨·⟩ the mean over the samples, the force coefficients are
//! F₀ = ⟨f̄⟩, F_cos,j = 2⟨f̄ cos jθ⟩, F_sin,j = 2⟨f̄ sin jθ⟩, and with g = f̄'(δ(θ)), G_c\[k] = ⟨g cos kθ⟩,
//! G_s\[k] = ⟨g sin kθ⟩, product-to-sum identities give the Jacobian from the 2H + 1 harmonics of g:
//!
//! ∂F_cos,j/∂a_q = G_c\[|j−q|] + G_c\[j+q],   ∂F_cos,j/∂b_q = G_s\[j+q] + sgn(q−j) G_s\[|q−j|],
//! ∂F_sin,j/∂a_q = G_s\[j+q] + sgn(j−q) G_s\[|j−q|],   ∂F_sin,j/∂b_q = G_c\[|j−q|] − G_c\[j+q],
//! ∂F_cos,j/∂c₀ = 2G_c\[j], ∂F_sin,j/∂c₀ = 2G_s\[j], ∂F₀/∂c₀ = G_c\[0], ∂F₀/∂a_q = G_c\[q], ∂F₀/∂b_q = G_s\[q].
//!
//! For a polynomial law of degree p, f holds harmonics up to pH and g up to (p − 1)H, so
//! N ≥ (p + 1)H + 1 samples make the balance exact (no aliasing; 4H + 1 for the cubic law); for a
//! law that is not a polynomial the aliasing error falls with N.
//!
//! A law f(δ, δ̇) that depends on the rate ([`Aft::evaluate_rate`]) samples δ̇(θ) =
//! Ω Σ_k k (b_k cos kθ − a_k sin kθ) as well. With R the matrix above for r = ∂f/∂δ̇ in place of
//! g, a_q moves δ̇ by −qΩ sin qθ and b_q by qΩ cos qθ, so the Jacobian gains −qΩ R[·, b_q] in
//! column a_q and qΩ R[·, a_q] in column b_q, and ∂F/∂Ω = Σ_q q (b_q R[·, a_q] − a_q R[·, b_q]).
//! The polynomial degree that sets N is then the total degree in δ and δ̇.
//!
//! A hysteretic element ([`ForceLaw::hysteresis`]) is not sampled pointwise: both evaluations
//! hand it to its march ([`Jenkins::balance`]; no rate terms, ∂F/∂Ω = 0).

use crate::hysteresis::Jenkins;
use crate::law::ForceLaw;
use crate::layout::{Coefficient, HarmonicLayout};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::f64::consts::TAU;
use std::sync::Arc;

/// Sampling of the AFT balance.
#[derive(Clone)]
pub struct Aft {
    coefficients: Vec<Coefficient>,
    samples: usize,
    /// cos kθ_s and sin kθ_s for k = 0..=H, s = 0..N (row k).
    cos: Vec<f64>,
    sin: Vec<f64>,
    fft: Arc<dyn Fft<f64>>,
}

impl std::fmt::Debug for Aft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Aft")
            .field("coefficients", &self.coefficients)
            .field("samples", &self.samples)
            .finish()
    }
}

/// Per-thread sample buffers: f̄(δ(θ_s)), f̄'(δ(θ_s)), ∂f/∂δ̇ and its matrix R (rate laws only),
/// and the FFT's scratch.
#[derive(Default)]
struct Buffers {
    values: Vec<Complex<f64>>,
    slopes: Vec<Complex<f64>>,
    rates: Vec<Complex<f64>>,
    rate_matrix: Vec<f64>,
    scratch: Vec<Complex<f64>>,
}

thread_local! {
    static BUFFERS: RefCell<Buffers> = RefCell::new(Buffers::default());
}

impl Aft {
    /// The fewest samples that make the cubic law's balance exact: 4H + 1.
    pub fn exact_cubic_samples(layout: HarmonicLayout) -> usize {
        Self::exact_samples(layout, 3)
    }

    /// The fewest samples that make the balance of a polynomial of degree p exact (no aliasing):
    /// (p + 1)H + 1.
    pub fn exact_samples(layout: HarmonicLayout, degree: usize) -> usize {
        (degree + 1) * layout.max_harmonic + 1
    }

    /// AFT over `layout` with `samples` points per period; `None` when `samples < 2H + 1`, too few
    /// to resolve the layout's own harmonics.
    pub fn new(layout: HarmonicLayout, samples: usize) -> Option<Self> {
        let h = layout.max_harmonic;
        if samples < 2 * h + 1 || layout.is_empty() {
            return None;
        }
        let table = |f: fn(f64) -> f64| -> Vec<f64> {
            (0..=h)
                .flat_map(|k| (0..samples).map(move |s| f(TAU * (k * s) as f64 / samples as f64)))
                .collect()
        };
        Some(Aft {
            coefficients: layout.coefficients(),
            samples,
            cos: table(f64::cos),
            sin: table(f64::sin),
            fft: FftPlanner::new().plan_fft_forward(samples),
        })
    }

    /// Samples per period N.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The layout's coefficients, in order.
    pub fn coefficients(&self) -> &[Coefficient] {
        &self.coefficients
    }

    /// Force coefficients `force` (layout order) of element `element` and their Jacobian `dforce`
    /// (row-major, m × m) for elongation coefficients `delta` under `law`.
    pub fn evaluate<L: ForceLaw>(
        &self,
        law: &L,
        element: usize,
        delta: &[f64],
        force: &mut [f64],
        dforce: &mut [f64],
    ) {
        if let Some(element) = law.hysteresis(element) {
            return self.march(element, delta, force, dforce);
        }
        let n = self.samples;
        BUFFERS.with(|cell| {
            let Buffers {
                values,
                slopes,
                scratch,
                ..
            } = &mut *cell.borrow_mut();
            values.resize(n, Complex::default());
            slopes.resize(n, Complex::default());
            scratch.resize(self.fft.get_inplace_scratch_len(), Complex::default());
            self.synthesize(delta, false, values);
            for (value, slope) in values.iter_mut().zip(slopes.iter_mut()) {
                let x = value.re;
                *value = Complex::new(law.force(element, x), 0.0);
                *slope = Complex::new(law.stiffness(element, x), 0.0);
            }
            self.fft.process_with_scratch(values, scratch);
            self.fft.process_with_scratch(slopes, scratch);
            self.coefficients_from_spectrum(values, force);
            self.jacobian_from_spectrum(slopes, dforce);
        });
    }

    /// As [`Aft::evaluate`] for a law that depends on the rate ([`ForceLaw::depends_on_rate`]) at
    /// frequency Ω = `omega`: f(δ, δ̇) and both slopes are sampled, `dforce` carries the rate terms
    /// and `domega` (length m) receives ∂F/∂Ω (module documentation).
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_rate<L: ForceLaw>(
        &self,
        law: &L,
        element: usize,
        delta: &[f64],
        omega: f64,
        force: &mut [f64],
        dforce: &mut [f64],
        domega: &mut [f64],
    ) {
        if let Some(element) = law.hysteresis(element) {
            domega.fill(0.0);
            return self.march(element, delta, force, dforce);
        }
        let n = self.samples;
        let m = self.coefficients.len();
        BUFFERS.with(|cell| {
            let Buffers {
                values,
                slopes,
                rates,
                rate_matrix,
                scratch,
            } = &mut *cell.borrow_mut();
            values.resize(n, Complex::default());
            slopes.resize(n, Complex::default());
            rates.resize(n, Complex::default());
            rate_matrix.resize(m * m, 0.0);
            scratch.resize(self.fft.get_inplace_scratch_len(), Complex::default());
            self.synthesize(delta, false, values);
            self.synthesize(delta, true, rates);
            for s in 0..n {
                let (f, g, r) = law.force_rate(element, values[s].re, omega * rates[s].re);
                values[s] = Complex::new(f, 0.0);
                slopes[s] = Complex::new(g, 0.0);
                rates[s] = Complex::new(r, 0.0);
            }
            self.fft.process_with_scratch(values, scratch);
            self.fft.process_with_scratch(slopes, scratch);
            self.fft.process_with_scratch(rates, scratch);
            self.coefficients_from_spectrum(values, force);
            self.jacobian_from_spectrum(slopes, dforce);
            self.jacobian_from_spectrum(rates, rate_matrix);
            domega.fill(0.0);
            for (col, c) in self.coefficients.iter().enumerate() {
                // b_q is stored right after a_q (HarmonicLayout::coefficients).
                let (partner, sign) = match *c {
                    Coefficient::Constant => continue,
                    Coefficient::Cos(_) => (col + 1, -1.0),
                    Coefficient::Sin(_) => (col - 1, 1.0),
                };
                let q = c.order() as f64;
                for row in 0..m {
                    let shift = sign * q * rate_matrix[row * m + partner];
                    dforce[row * m + col] += omega * shift;
                    domega[row] += shift * delta[col];
                }
            }
        });
    }

    /// The m × m matrix R (row-major) of ∂F/∂δ̇: the force coefficients' Jacobian with respect
    /// to the coefficients of a rate perturbation, the matrix of the module documentation with
    /// r = ∂f/∂δ̇(δ(θ), δ̇(θ)) in place of g, for a law that depends on the rate at Ω = `omega`.
    pub fn rate_matrix<L: ForceLaw>(
        &self,
        law: &L,
        element: usize,
        delta: &[f64],
        omega: f64,
        out: &mut [f64],
    ) {
        let n = self.samples;
        BUFFERS.with(|cell| {
            let Buffers {
                values,
                rates,
                scratch,
                ..
            } = &mut *cell.borrow_mut();
            values.resize(n, Complex::default());
            rates.resize(n, Complex::default());
            scratch.resize(self.fft.get_inplace_scratch_len(), Complex::default());
            self.synthesize(delta, false, values);
            self.synthesize(delta, true, rates);
            for (x, r) in values.iter().zip(rates.iter_mut()) {
                *r = Complex::new(law.force_rate(element, x.re, omega * r.re).2, 0.0);
            }
            self.fft.process_with_scratch(rates, scratch);
            self.jacobian_from_spectrum(rates, out);
        });
    }

    /// The balance of a hysteretic element over these samples ([`Jenkins::balance`]).
    fn march(&self, element: Jenkins, delta: &[f64], force: &mut [f64], dforce: &mut [f64]) {
        let n = self.samples;
        let basis = |c: &Coefficient, s: usize| match *c {
            Coefficient::Constant => 1.0,
            Coefficient::Cos(k) => self.cos[k * n + s],
            Coefficient::Sin(k) => self.sin[k * n + s],
        };
        element.balance((n, &self.coefficients), basis, delta, force, dforce);
    }

    /// Forward FFT in place of one or more sample records of N values each (`signals.len()` a
    /// multiple of N), reusing `scratch`.
    pub fn transform(&self, signals: &mut [Complex<f64>], scratch: &mut Vec<Complex<f64>>) {
        scratch.resize(self.fft.get_inplace_scratch_len(), Complex::default());
        self.fft.process_with_scratch(signals, scratch);
    }

    /// The layout's Fourier coefficients (F₀ = ⟨f⟩, F_cos,j = 2⟨f cos jθ⟩, F_sin,j = 2⟨f sin jθ⟩)
    /// of a signal from its FFT `spectrum` (N values).
    pub fn coefficients_from_spectrum(&self, spectrum: &[Complex<f64>], out: &mut [f64]) {
        let n = self.samples;
        let scale = 1.0 / n as f64;
        for (row, c) in self.coefficients.iter().enumerate() {
            out[row] = match *c {
                Coefficient::Constant => spectrum[0].re * scale,
                Coefficient::Cos(j) => 2.0 * spectrum[j % n].re * scale,
                Coefficient::Sin(j) => -2.0 * spectrum[j % n].im * scale,
            };
        }
    }

    /// The m × m matrix (row-major) ∂F/∂δ of the coefficients F of g·δ-perturbations, i.e. of the
    /// balance linearised about a state where the tangent stiffness is g(θ), from the FFT `spectrum`
    /// of g: the product-to-sum identities of the module documentation.
    pub fn jacobian_from_spectrum(&self, spectrum: &[Complex<f64>], out: &mut [f64]) {
        let n = self.samples;
        let scale = 1.0 / n as f64;
        // ⟨x cos kθ⟩ = Re X_k / N and ⟨x sin kθ⟩ = −Im X_k / N, with X_k aliased as X_{k mod N}.
        let gc = |k: usize| spectrum[k % n].re * scale;
        let gs = |k: isize| -(k.signum() as f64) * spectrum[k.unsigned_abs() % n].im * scale;
        let m = self.coefficients.len();
        for (row, c) in self.coefficients.iter().enumerate() {
            for (col, d) in self.coefficients.iter().enumerate() {
                let (j, q) = (c.order(), d.order());
                let (jq, diff) = (j + q, q as isize - j as isize);
                out[row * m + col] = match (*c, *d) {
                    (Coefficient::Constant, Coefficient::Constant) => gc(0),
                    (Coefficient::Constant, Coefficient::Cos(_)) => gc(q),
                    (Coefficient::Constant, Coefficient::Sin(_)) => gs(q as isize),
                    (Coefficient::Cos(_), Coefficient::Constant) => 2.0 * gc(j),
                    (Coefficient::Sin(_), Coefficient::Constant) => 2.0 * gs(j as isize),
                    (Coefficient::Cos(_), Coefficient::Cos(_)) => gc(diff.unsigned_abs()) + gc(jq),
                    (Coefficient::Cos(_), Coefficient::Sin(_)) => gs(jq as isize) + gs(diff),
                    (Coefficient::Sin(_), Coefficient::Cos(_)) => gs(jq as isize) + gs(-diff),
                    (Coefficient::Sin(_), Coefficient::Sin(_)) => gc(diff.unsigned_abs()) - gc(jq),
                };
            }
        }
    }

    /// The value at sample s of the signal whose coefficients (layout order) are read from
    /// `values[offset + j·stride]`: the coefficient-major storage of an n-DOF state uses
    /// stride n and offset d.
    pub fn synthesize_strided(
        &self,
        values: &[f64],
        offset: usize,
        stride: usize,
        s: usize,
    ) -> f64 {
        let n = self.samples;
        self.coefficients
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let value = values[offset + j * stride];
                match *c {
                    Coefficient::Constant => value,
                    Coefficient::Cos(k) => value * self.cos[k * n + s],
                    Coefficient::Sin(k) => value * self.sin[k * n + s],
                }
            })
            .sum()
    }

    /// cos kθ_s and sin kθ_s (k ≤ H).
    pub fn basis(&self, k: usize, s: usize) -> (f64, f64) {
        (
            self.cos[k * self.samples + s],
            self.sin[k * self.samples + s],
        )
    }

    /// δ(θ_s), or with `rate` δ̇(θ_s)/Ω = Σ_k k (b_k cos kθ_s − a_k sin kθ_s), at every sample
    /// into the real parts of `out` (length N), one coefficient's table row at a time.
    fn synthesize(&self, delta: &[f64], rate: bool, out: &mut [Complex<f64>]) {
        let n = self.samples;
        let (cos, sin) = (
            |k: usize| &self.cos[k * n..(k + 1) * n],
            |k: usize| &self.sin[k * n..(k + 1) * n],
        );
        out.fill(Complex::new(-0.0, 0.0));
        for (c, &value) in self.coefficients.iter().zip(delta) {
            // The mean's row is cos 0 = 1.
            let (weight, row) = match (*c, rate) {
                (Coefficient::Constant, false) => (value, cos(0)),
                (Coefficient::Constant, true) => (0.0, cos(0)),
                (Coefficient::Cos(k), false) => (value, cos(k)),
                (Coefficient::Sin(k), false) => (value, sin(k)),
                (Coefficient::Cos(k), true) => (-(k as f64) * value, sin(k)),
                (Coefficient::Sin(k), true) => (k as f64 * value, cos(k)),
            };
            for (o, t) in out.iter_mut().zip(row) {
                o.re += weight * t;
            }
        }
    }
}
