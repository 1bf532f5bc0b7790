//! The force laws of a model file's elements, f(s, ṡ) with s = w·u: one [`ElementLaw`] per
//! element, together a [`periodic::law::ForceLaw`] ([`FileLaw`]). The linear stiffness and
//! damping matrices are the system's linear part, not elements ([`super::build`]).

use crate::magnet::MagnetStrut;
use periodic::hysteresis::Jenkins;
use periodic::law::ForceLaw;
use std::sync::Arc;

/// The law of one element.
#[derive(Debug, Clone, PartialEq)]
pub enum ElementLaw {
    /// f = Σ c s^p ṡ^q over the terms (p, q, c).
    Polynomial(Vec<(u32, u32, f64)>),
    /// The magnet strut law of Eq. 1 ([`MagnetStrut`]).
    Magnet(MagnetStrut),
    /// The monotone cubic spline through a table.
    Table(MonotoneSpline),
    /// k ε [σ((s − c)/ε) − σ(−c/ε)] with σ(z) = ln(1 + eᶻ): zero at s = 0, slope k σ'((s − c)/ε)
    /// (→ 0 below the clearance c, → k past it).
    Gap {
        /// Contact stiffness k.
        stiffness: f64,
        /// Clearance c.
        clearance: f64,
        /// Smoothing length ε.
        smoothing: f64,
    },
    /// k max(s − g, 0), exact: slope k where s > g, 0 elsewhere (a kink at s = g).
    UnilateralSpring {
        /// Contact stiffness k.
        stiffness: f64,
        /// Contact elongation g.
        gap: f64,
    },
    /// μN tanh(ṡ/ε): slope ∂f/∂ṡ = (μN/ε)(1 − tanh²(ṡ/ε)), none in s.
    TanhFriction {
        /// Friction limit force μN.
        limit: f64,
        /// Regularising velocity ε.
        eps: f64,
    },
    /// Elastic dry friction: hysteretic, balanced by its march ([`Jenkins`]); as a function of
    /// s alone it is the loading curve from rest, k s clipped to ±μN (slope k inside), which
    /// nothing that needs the true force uses (the integrator refuses the element).
    ElasticDryFriction(Jenkins),
}

/// ln(1 + eᶻ) without overflow.
fn softplus(z: f64) -> f64 {
    z.max(0.0) + (-z.abs()).exp().ln_1p()
}

/// The logistic function 1/(1 + e⁻ᶻ) = d ln(1 + eᶻ)/dz, without overflow.
fn logistic(z: f64) -> f64 {
    if z >= 0.0 {
        1.0 / (1.0 + (-z).exp())
    } else {
        let e = z.exp();
        e / (1.0 + e)
    }
}

/// x^p for a small whole p (x⁰ = 1).
fn power(x: f64, p: u32) -> f64 {
    x.powi(p as i32)
}

impl ElementLaw {
    /// (f(s, ṡ), ∂f/∂s, ∂f/∂ṡ).
    pub fn evaluate(&self, s: f64, rate: f64) -> (f64, f64, f64) {
        match self {
            ElementLaw::Polynomial(terms) => {
                terms
                    .iter()
                    .fold((0.0, 0.0, 0.0), |(f, fs, fr), &(p, q, c)| {
                        let (sp, rq) = (power(s, p), power(rate, q));
                        let ds = if p == 0 {
                            0.0
                        } else {
                            c * p as f64 * power(s, p - 1) * rq
                        };
                        let dr = if q == 0 {
                            0.0
                        } else {
                            c * q as f64 * sp * power(rate, q - 1)
                        };
                        (f + c * sp * rq, fs + ds, fr + dr)
                    })
            }
            ElementLaw::Magnet(strut) => (strut.force(s), strut.stiffness(s), 0.0),
            ElementLaw::Table(spline) => {
                let (f, k) = spline.evaluate(s);
                (f, k, 0.0)
            }
            ElementLaw::Gap {
                stiffness,
                clearance,
                smoothing,
            } => {
                let z = (s - clearance) / smoothing;
                let offset = softplus(-clearance / smoothing);
                (
                    stiffness * smoothing * (softplus(z) - offset),
                    stiffness * logistic(z),
                    0.0,
                )
            }
            ElementLaw::UnilateralSpring { stiffness, gap } => match s > *gap {
                true => (stiffness * (s - gap), *stiffness, 0.0),
                false => (0.0, 0.0, 0.0),
            },
            ElementLaw::TanhFriction { limit, eps } => {
                let t = (rate / eps).tanh();
                (limit * t, 0.0, limit / eps * (1.0 - t * t))
            }
            ElementLaw::ElasticDryFriction(Jenkins { stiffness, limit }) => {
                match (stiffness * s).abs() < *limit {
                    true => (stiffness * s, *stiffness, 0.0),
                    false => (limit.copysign(s), 0.0, 0.0),
                }
            }
        }
    }

    /// Whether f depends on ṡ.
    pub fn depends_on_rate(&self) -> bool {
        match self {
            ElementLaw::Polynomial(terms) => terms.iter().any(|t| t.1 > 0 && t.2 != 0.0),
            ElementLaw::TanhFriction { .. } => true,
            _ => false,
        }
    }

    /// Whether f is continuously differentiable; the unilateral spring and the stick–slip
    /// transitions of elastic dry friction are kinks.
    pub fn is_smooth(&self) -> bool {
        !matches!(
            self,
            ElementLaw::UnilateralSpring { .. } | ElementLaw::ElasticDryFriction(_)
        )
    }

    /// The total degree in (s, ṡ) of a polynomial; `None` for the other laws.
    pub fn degree(&self) -> Option<usize> {
        match self {
            ElementLaw::Polynomial(terms) => Some(
                terms
                    .iter()
                    .map(|t| (t.0 + t.1) as usize)
                    .max()
                    .unwrap_or(1),
            ),
            _ => None,
        }
    }

    /// Whether f(−s, −ṡ) = −f(s, ṡ): then the orbits of a symmetric forcing hold odd harmonics
    /// only (for elastic dry friction, its steady loop under −s is the negated loop). The table
    /// and the contact elements are not taken as odd.
    pub fn is_odd(&self) -> bool {
        match self {
            ElementLaw::Polynomial(terms) => terms.iter().all(|t| (t.0 + t.1) % 2 == 1),
            ElementLaw::Magnet(_)
            | ElementLaw::TanhFriction { .. }
            | ElementLaw::ElasticDryFriction(_) => true,
            ElementLaw::Table(_) | ElementLaw::Gap { .. } | ElementLaw::UnilateralSpring { .. } => {
                false
            }
        }
    }
}

/// The laws of all elements of a model file, element i at index i.
#[derive(Debug, Clone, PartialEq)]
pub struct FileLaw {
    elements: Arc<[ElementLaw]>,
    rate: bool,
    degree: Option<usize>,
}

impl FileLaw {
    /// The laws of `elements`, in order.
    pub fn new(elements: Vec<ElementLaw>) -> Self {
        let rate = elements.iter().any(ElementLaw::depends_on_rate);
        let degree = elements
            .iter()
            .map(ElementLaw::degree)
            .try_fold(1, |d, e| e.map(|e| d.max(e)));
        FileLaw {
            elements: elements.into(),
            rate,
            degree,
        }
    }

    /// The element laws.
    pub fn elements(&self) -> &[ElementLaw] {
        &self.elements
    }

    /// Whether every element is odd ([`ElementLaw::is_odd`]).
    pub fn is_odd(&self) -> bool {
        self.elements.iter().all(ElementLaw::is_odd)
    }
}

impl ForceLaw for FileLaw {
    /// f_i(δ, 0).
    fn force(&self, element: usize, delta: f64) -> f64 {
        self.elements[element].evaluate(delta, 0.0).0
    }

    /// ∂f_i/∂δ at δ̇ = 0.
    fn stiffness(&self, element: usize, delta: f64) -> f64 {
        self.elements[element].evaluate(delta, 0.0).1
    }

    /// The largest total degree of the elements, when all are polynomials.
    fn degree(&self) -> Option<usize> {
        self.degree
    }

    fn name(&self) -> &'static str {
        "model_file"
    }

    fn depends_on_rate(&self) -> bool {
        self.rate
    }

    fn is_smooth(&self) -> bool {
        self.elements.iter().all(ElementLaw::is_smooth)
    }

    fn force_rate(&self, element: usize, delta: f64, rate: f64) -> (f64, f64, f64) {
        self.elements[element].evaluate(delta, rate)
    }

    fn hysteresis(&self, element: usize) -> Option<Jenkins> {
        match self.elements[element] {
            ElementLaw::ElasticDryFriction(jenkins) => Some(jenkins),
            _ => None,
        }
    }
}

/// The monotone piecewise-cubic Hermite interpolant (Fritsch–Carlson, in the PCHIP form of
/// Fritsch and Butland): C¹, monotone on every interval where the data are, extended linearly
/// with the end slopes beyond the table.
#[derive(Debug, Clone, PartialEq)]
pub struct MonotoneSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    slopes: Vec<f64>,
}

impl MonotoneSpline {
    /// The spline through (x_i, y_i); `x` strictly increasing with at least two points (checked
    /// by the caller).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let secant: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let mut slopes = vec![0.0; n];
        if n == 2 {
            slopes = vec![secant[0]; 2];
        } else {
            for i in 1..n - 1 {
                let (a, b) = (secant[i - 1], secant[i]);
                if a * b > 0.0 {
                    let (w1, w2) = (2.0 * h[i] + h[i - 1], h[i] + 2.0 * h[i - 1]);
                    slopes[i] = (w1 + w2) / (w1 / a + w2 / b);
                }
            }
            slopes[0] = end_slope(h[0], h[1], secant[0], secant[1]);
            slopes[n - 1] = end_slope(h[n - 2], h[n - 3], secant[n - 2], secant[n - 3]);
        }
        MonotoneSpline { x, y, slopes }
    }

    /// (value, slope) at `s`.
    pub fn evaluate(&self, s: f64) -> (f64, f64) {
        let n = self.x.len();
        if s <= self.x[0] {
            return (self.y[0] + self.slopes[0] * (s - self.x[0]), self.slopes[0]);
        }
        if s >= self.x[n - 1] {
            let last = n - 1;
            return (
                self.y[last] + self.slopes[last] * (s - self.x[last]),
                self.slopes[last],
            );
        }
        let i = self.x.partition_point(|x| *x <= s) - 1;
        let h = self.x[i + 1] - self.x[i];
        let t = (s - self.x[i]) / h;
        let (y0, y1, d0, d1) = (self.y[i], self.y[i + 1], self.slopes[i], self.slopes[i + 1]);
        let (t2, t3) = (t * t, t * t * t);
        let value = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * h * d0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * h * d1;
        let slope = (6.0 * t2 - 6.0 * t) / h * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (-6.0 * t2 + 6.0 * t) / h * y1
            + (3.0 * t2 - 2.0 * t) * d1;
        (value, slope)
    }
}

/// The shape-preserving one-sided three-point end slope of PCHIP: from the end interval h₀ with
/// secant δ₀ and the next h₁, δ₁; zero when its sign differs from δ₀'s, limited to 3δ₀ when the
/// secants change sign.
fn end_slope(h0: f64, h1: f64, d0: f64, d1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if d * d0 <= 0.0 {
        0.0
    } else if d0 * d1 <= 0.0 && d.abs() > 3.0 * d0.abs() {
        3.0 * d0
    } else {
        d
    }
}
