//! Harmonic balance of a [`SecondOrderSystem`] (paper Eqs. 11-14), for any [`ForceLaw`] and any
//! [`HarmonicLayout`].
//!
//! With ū = Σ_j U_j e_j(t̄) over the layout's coefficients, balancing each coefficient of
//! ū'' + 2ζū' + K̄ū + C̄ū' + F̄_R(ū) = f̄_ex(t̄) gives, for every harmonic k and DOF d (Eq. 14
//! for k = 1, where K̄ = C̄ = 0):
//!
//! R_cos = −(kΩ)² a_k + 2ζ_d kΩ b_k + (K̄a_k + kΩ C̄b_k)_d + Γ_cos,k − η Ω^p F̄_k^c,
//! R_sin = −(kΩ)² b_k − 2ζ_d kΩ a_k + (K̄b_k − kΩ C̄a_k)_d + Γ_sin,k − η Ω^p F̄_k^s,
//! R_0 = (K̄a_0)_d + Γ_0 − η Ω^p F̄_0,
//!
//! where Γ are the Fourier coefficients of F̄_R(ū(t̄)) = D Jᵀ f(J ū(t̄)). Per element i, the elongation
//! coefficients are δ_i = J_i U_j and the element force coefficients come from an
//! [`ElementBalance`]; hence ∂Γ/∂U = Σ_i D J_iᵀ (∂f_i/∂δ_i) J_i, block by block. More harmonics
//! extend this through another element balance (alternating frequency-time), not another residual.
//! The forcing terms ([`crate::forcing::Forcing`]) go into their own coefficient's rows.

use crate::aft::Aft;
use crate::elongation::{restoring, ElementBuffers, Kinematics};
use crate::law::{ForceLaw, LawShape};
use crate::layout::{Coefficient, HarmonicLayout};
use crate::system::SecondOrderSystem;
use continuation::{damped_newton, DampedOptions, MatMut, Problem};
use nalgebra::{DMatrix, DVector};
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Why a harmonic-balance problem cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HbError {
    /// Too few AFT samples to resolve the layout's harmonics.
    #[error("samples: {samples} per period is too few; must be >= {minimum} (2H + 1)")]
    TooFewSamples {
        /// Samples asked for.
        samples: usize,
        /// The least allowed.
        minimum: usize,
    },
    /// The layout lacks the first harmonic, which carries the excitation.
    #[error("the harmonic layout must hold the first harmonic, which carries the excitation")]
    NoFundamental,
    /// A forcing term drives a coefficient the layout does not hold.
    #[error("the forcing drives harmonic {order} ({coefficient:?}), which the layout (H = {max_harmonic}{}) does not hold", if *odd_only { ", odd only" } else { "" })]
    ForcingOutsideLayout {
        /// The coefficient.
        coefficient: Coefficient,
        /// Its harmonic order (0 for the static load).
        order: usize,
        /// The layout's H.
        max_harmonic: usize,
        /// Whether the layout holds odd harmonics only.
        odd_only: bool,
    },
    /// Too few AFT samples for a polynomial law: its balance would alias.
    #[error("{field}: {samples} per period alias the degree-{degree} law; must be >= {minimum} ((degree + 1)H + 1)")]
    Aliasing {
        /// The input that sets the samples, e.g. `samples`.
        field: &'static str,
        /// Samples asked for.
        samples: usize,
        /// The least allowed, (degree + 1)H + 1.
        minimum: usize,
        /// Polynomial degree of the law.
        degree: usize,
    },
    /// The exact kinematics and the system disagree in DOFs or elements.
    #[error("exact kinematics have {kinematics_dofs} DOFs and {kinematics_elements} elements; the system has {dofs} DOFs and {struts} elements")]
    KinematicsMismatch {
        /// DOFs of the kinematics.
        kinematics_dofs: usize,
        /// Elements of the kinematics.
        kinematics_elements: usize,
        /// DOFs of the system.
        dofs: usize,
        /// Elements of the system.
        struts: usize,
    },
    /// A law that depends on the rate needs the element-level balance of small kinematics.
    #[error("a law that depends on the elongation rate is balanced element by element only (small kinematics, no DOF-level AFT)")]
    RateDependentDofLevel,
    /// A hysteretic element is marched over the elongation samples, element by element only.
    #[error("a hysteretic element (elastic dry friction) is balanced element by element only (small kinematics, no DOF-level AFT)")]
    HystereticDofLevel,
}

/// A model parameter: an entry of the balance's parameter vector p = (Ω, ζ, η, γ), which the
/// engine continues in through its index ([`HbParameter::index`]) as the lens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HbParameter {
    /// Excitation frequency Ω.
    Omega,
    /// Damping ratio ζ, the same for every DOF.
    Zeta,
    /// Forcing scale η (f̄_ex = η Ω^p Σ F̄ e(t̄)).
    Eta,
    /// The law's coefficient γ ([`ForceLaw::gamma`]; the cubic strut law's, Eq. 5).
    Gamma,
}

/// Names of the entries of the parameter vector, in order (γ only for the cubic law).
const PARAMETER_NAMES: [&str; 4] = ["omega", "zeta", "eta", "gamma"];

impl HbParameter {
    /// Every parameter, in the order of the parameter vector p = (Ω, ζ, η, γ).
    pub const ALL: [HbParameter; 4] = [
        HbParameter::Omega,
        HbParameter::Zeta,
        HbParameter::Eta,
        HbParameter::Gamma,
    ];

    /// Its index in the parameter vector p = (Ω, ζ, η, γ).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Name used in output: `omega`, `zeta`, `eta`, `gamma`.
    pub fn name(self) -> &'static str {
        PARAMETER_NAMES[self.index()]
    }
}

/// The values of the model parameters at which the residual is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Operating {
    /// Excitation frequency Ω.
    pub omega: f64,
    /// When set, every DOF uses this ζ instead of the system's own ζ_i.
    pub zeta: Option<f64>,
    /// Forcing scale η.
    pub eta: f64,
    /// The law's coefficient γ ([`ForceLaw::gamma`]; unused by laws without one).
    pub gamma: f64,
}

impl Operating {
    /// The same values with the one named by `parameter` set to `value`.
    pub fn with(mut self, parameter: HbParameter, value: f64) -> Self {
        match parameter {
            HbParameter::Omega => self.omega = value,
            HbParameter::Zeta => self.zeta = Some(value),
            HbParameter::Eta => self.eta = value,
            HbParameter::Gamma => self.gamma = value,
        }
        self
    }

    /// The parameter vector p = (Ω, ζ, η, γ) of these values; ζ is NaN when each DOF keeps its
    /// own ζ_i. γ is left out for a law without it (`with_gamma` false).
    pub fn parameters(&self, with_gamma: bool) -> Vec<f64> {
        let all = [
            self.omega,
            self.zeta.unwrap_or(f64::NAN),
            self.eta,
            self.gamma,
        ];
        all[..if with_gamma { 4 } else { 3 }].to_vec()
    }

    /// The values of the parameter vector `p` ([`Operating::parameters`]): a NaN ζ keeps each
    /// DOF's own ζ_i; a missing γ is 0.
    pub fn from_parameters(p: &[f64]) -> Self {
        Operating {
            omega: p[0],
            zeta: Some(p[1]).filter(|z| !z.is_nan()),
            eta: p[2],
            gamma: p.get(3).copied().unwrap_or(0.0),
        }
    }

    /// The value of `parameter`; for ζ with no uniform override, the first DOF's ζ of `system`.
    pub fn get<L>(&self, parameter: HbParameter, system: &SecondOrderSystem<L>) -> f64 {
        match parameter {
            HbParameter::Omega => self.omega,
            HbParameter::Zeta => self.zeta.unwrap_or(system.zeta[0]),
            HbParameter::Eta => self.eta,
            HbParameter::Gamma => self.gamma,
        }
    }
}

/// Fourier coefficients of one element's force f(δ(t̄)) from those of its elongation δ(t̄).
#[derive(Debug, Clone)]
pub enum ElementBalance<L> {
    /// f = δ: the coefficients pass through unchanged (any layout).
    Linear,
    /// f = γδ³ with δ = a cos + b sin and the first harmonic only (docs/model.md §7):
    /// f_cos = ¾γ a (a² + b²), f_sin = ¾γ b (a² + b²).
    CubicFirstHarmonic,
    /// Alternating frequency-time balance of any law over any layout ([`Aft`]); for a law with a
    /// γ, its γ is the operating γ.
    Aft {
        /// The law sampled.
        law: L,
        /// The sampling.
        aft: Aft,
    },
}

impl<L: ForceLaw> ElementBalance<L> {
    /// Samples per period used by default: for a polynomial law of degree p the exact
    /// (p + 1)H + 1 (4H + 1 for the cubic and Duffing laws); for a law that is not a polynomial
    /// (the exact magnet law, whose harmonics never end) 16H + 1, where the aliasing error of the
    /// paper's strut at |x̄| ≲ 2 is below 5e-10 of the force (measured 1.5e-10 at H = 1, below
    /// 3e-12 for H ≥ 3 against 256H + 1 samples; see the AFT tests); for a law with a kink
    /// ([`ForceLaw::is_smooth`]) the power of two at or above 16(2H + 1), 1024 at H = 21 as in
    /// NLvib's example 03 (a unilateral spring).
    pub fn default_samples(law: &L, layout: HarmonicLayout) -> usize {
        match (law.degree(), law.is_smooth()) {
            (Some(degree), _) => Aft::exact_samples(layout, degree),
            (None, true) => 16 * layout.max_harmonic + 1,
            (None, false) => (16 * (2 * layout.max_harmonic + 1)).next_power_of_two(),
        }
    }

    /// The cheapest exact balance for a law and layout: closed forms where they exist
    /// ([`LawShape::Identity`]; [`LawShape::PureCubic`] with the first harmonic only), AFT
    /// otherwise.
    ///
    /// # Errors
    /// As [`ElementBalance::aft`].
    pub fn for_law(law: &L, layout: HarmonicLayout) -> Result<Self, HbError> {
        match law.shape() {
            _ if law.depends_on_rate() => {
                Self::aft(law, layout, Self::default_samples(law, layout))
            }
            LawShape::Identity => Ok(ElementBalance::Linear),
            LawShape::PureCubic if layout == HarmonicLayout::FIRST => {
                Ok(ElementBalance::CubicFirstHarmonic)
            }
            _ => Self::aft(law, layout, Self::default_samples(law, layout)),
        }
    }

    /// The AFT balance of `law` over `layout` with `samples` points per period.
    ///
    /// # Errors
    /// [`HbError::TooFewSamples`] below 2H + 1; [`HbError::Aliasing`] for a polynomial law of
    /// degree p below (p + 1)H + 1.
    pub fn aft(law: &L, layout: HarmonicLayout, samples: usize) -> Result<Self, HbError> {
        check_aliasing(law.degree(), layout, samples)?;
        let aft = Aft::new(layout, samples).ok_or(HbError::TooFewSamples {
            samples,
            minimum: 2 * layout.max_harmonic + 1,
        })?;
        Ok(ElementBalance::Aft {
            law: law.clone(),
            aft,
        })
    }

    /// Whether the force is γ times a fixed function ([`ForceLaw::gamma`]), so that γ is a
    /// parameter.
    pub fn has_gamma(&self) -> bool {
        match self {
            ElementBalance::Linear => false,
            ElementBalance::CubicFirstHarmonic => true,
            ElementBalance::Aft { law, .. } => law.gamma().is_some(),
        }
    }

    /// Force coefficients `force` of element `element` and their Jacobian `dforce` (row-major,
    /// ∂force_p/∂δ_q at p·m + q) for elongation coefficients `delta` (length m) and the law's
    /// coefficient `gamma`.
    pub fn evaluate(
        &self,
        gamma: f64,
        element: usize,
        delta: &[f64],
        force: &mut [f64],
        dforce: &mut [f64],
    ) {
        match self {
            ElementBalance::Linear => {
                let m = delta.len();
                force.copy_from_slice(delta);
                dforce.fill(0.0);
                for p in 0..m {
                    dforce[p * m + p] = 1.0;
                }
            }
            ElementBalance::CubicFirstHarmonic => {
                let (a, b) = (delta[0], delta[1]);
                let c = 0.75 * gamma;
                let r2 = a * a + b * b;
                force[0] = c * a * r2;
                force[1] = c * b * r2;
                dforce[0] = c * (3.0 * a * a + b * b);
                dforce[1] = c * 2.0 * a * b;
                dforce[2] = dforce[1];
                dforce[3] = c * (a * a + 3.0 * b * b);
            }
            ElementBalance::Aft { law, aft } => {
                if law.gamma().is_some() {
                    aft.evaluate(&law.with_gamma(gamma), element, delta, force, dforce);
                } else {
                    aft.evaluate(law, element, delta, force, dforce);
                }
            }
        }
    }
}

impl<L: ForceLaw> ElementBalance<L> {
    /// As [`ElementBalance::evaluate`] for a law that depends on the rate, at frequency `omega`:
    /// `domega` (length m) receives ∂force/∂Ω ([`Aft::evaluate_rate`]). Only the AFT balance
    /// holds such a law ([`ElementBalance::for_law`]); the closed forms give ∂force/∂Ω = 0.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate_rate(
        &self,
        gamma: f64,
        omega: f64,
        element: usize,
        delta: &[f64],
        force: &mut [f64],
        dforce: &mut [f64],
        domega: &mut [f64],
    ) {
        match self {
            ElementBalance::Aft { law, aft } if law.gamma().is_some() => aft.evaluate_rate(
                &law.with_gamma(gamma),
                element,
                delta,
                omega,
                force,
                dforce,
                domega,
            ),
            ElementBalance::Aft { law, aft } => {
                aft.evaluate_rate(law, element, delta, omega, force, dforce, domega)
            }
            _ => {
                self.evaluate(gamma, element, delta, force, dforce);
                domega.fill(0.0);
            }
        }
    }

    /// The matrix R = ∂force/∂δ̇ (m × m, row-major) of element `element` at frequency `omega`
    /// ([`Aft::rate_matrix`]); zero for the closed forms, which hold no rate.
    pub fn rate_matrix(
        &self,
        gamma: f64,
        omega: f64,
        element: usize,
        delta: &[f64],
        out: &mut [f64],
    ) {
        match self {
            ElementBalance::Aft { law, aft } if law.gamma().is_some() => {
                aft.rate_matrix(&law.with_gamma(gamma), element, delta, omega, out)
            }
            ElementBalance::Aft { law, aft } => aft.rate_matrix(law, element, delta, omega, out),
            _ => out.fill(0.0),
        }
    }
}

/// Adds element i's blocks to `jx`: block (j, q) gains c_jq·P_i, c = `blocks` (m × m, row-major),
/// P_i = (D J_i) J_iᵀ, whose column e is J_ie·D J_i (`row` = J_i, `projection` = D J_i).
#[inline(always)]
fn add_element_blocks<W: Width>(
    width: W,
    row: &[f64],
    projection: &[f64],
    blocks: &[f64],
    m: usize,
    mut jx: MatMut<'_, f64>,
) {
    let n = width.get();
    for (jq, &c) in blocks.iter().enumerate().filter(|(_, c)| **c != 0.0) {
        let (j, q) = (jq / m, jq % m);
        for (e, row_e) in row.iter().enumerate() {
            let column = &mut jx
                .as_mut()
                .col_mut(q * n + e)
                .try_as_col_major_mut()
                .expect("the Jacobian has contiguous columns")
                .as_slice_mut()[j * n..(j + 1) * n];
            let weight = c * row_e;
            for d in 0..n {
                column[d] += weight * projection[d];
            }
        }
    }
}

/// [`HbError::Aliasing`] (naming `field` "samples") when a force is a polynomial of degree p
/// (`degree`) and `samples` < (p + 1)H + 1.
fn check_aliasing(
    degree: Option<usize>,
    layout: HarmonicLayout,
    samples: usize,
) -> Result<(), HbError> {
    match degree {
        Some(degree) if samples < Aft::exact_samples(layout, degree) => Err(HbError::Aliasing {
            field: "samples",
            samples,
            minimum: Aft::exact_samples(layout, degree),
            degree,
        }),
        _ => Ok(()),
    }
}

/// A loop length known at compile time ([`Fixed`]) or only at run time ([`Dynamic`]).
pub(crate) trait Width: Copy {
    /// The length.
    fn get(self) -> usize;
}

/// A length known at compile time.
#[derive(Clone, Copy)]
pub(crate) struct Fixed<const N: usize>;

impl<const N: usize> Width for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

/// A length known at run time.
#[derive(Clone, Copy)]
pub(crate) struct Dynamic(pub(crate) usize);

impl Width for Dynamic {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

thread_local! {
    static SCRATCH: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
    static DOF_SAMPLES: RefCell<DofSamples> = RefCell::new(DofSamples::default());
}

/// Per-thread buffers of the DOF-level AFT: F̄_R and ∂F̄_R/∂ū at every sample, and FFT scratch.
#[derive(Default)]
struct DofSamples {
    values: Vec<Complex<f64>>,
    slopes: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    state: Vec<f64>,
    force: Vec<f64>,
    jacobian: Vec<f64>,
    coefficients: Vec<f64>,
    block: Vec<f64>,
    elements: ElementBuffers,
}

/// The faer view of an nalgebra matrix's column-major storage, to hand to [`HarmonicBalance::evaluate`]
/// or [`Problem::jacobian`] (the model keeps nalgebra for its small dense algebra).
pub fn faer_view(m: &mut nalgebra::DMatrix<f64>) -> MatMut<'_, f64> {
    let (rows, cols) = m.shape();
    MatMut::from_column_major_slice_mut(m.as_mut_slice(), rows, cols)
}

/// Runs `f` on a thread-local buffer of at least `len` values (zeros when first grown): each
/// buffer grows once and is reused, so the corrector loop does not allocate. Calls nest (a
/// problem built on the balance uses one around the balance's own).
pub(crate) fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    let mut buffer = SCRATCH
        .with(|cell| cell.borrow_mut().pop())
        .unwrap_or_default();
    if buffer.len() < len {
        buffer.resize(len, 0.0);
    }
    let result = f(&mut buffer[..len]);
    SCRATCH.with(|cell| cell.borrow_mut().push(buffer));
    result
}

/// The harmonic-balance equations of a system as a continuation [`Problem`] in one parameter.
#[derive(Debug, Clone)]
pub struct HarmonicBalance<L> {
    system: SecondOrderSystem<L>,
    layout: HarmonicLayout,
    coefficients: Vec<Coefficient>,
    balance: ElementBalance<L>,
    /// Per forcing term, the index of its coefficient block.
    forcing_blocks: Vec<usize>,
    /// Rows J_i of the elongation matrix, element after element (m × n, row-major).
    rows: Vec<f64>,
    /// Rows of (D Jᵀ)ᵀ: entry (i, d) is (D J_iᵀ)_d, the share of element i's force on DOF d.
    projections: Vec<f64>,
    /// The system's own parameter values (Ω = 1), the default parameter vector.
    operating: Operating,
    kinematics: Kinematics,
    /// When set, Γ is computed at the DOF level: ū(t̄) is sampled, F̄_R(ū) and ∂F̄_R/∂ū are
    /// evaluated at every sample and Fourier-analysed (needed by exact kinematics).
    dof_aft: Option<Aft>,
    /// Whether the law depends on the elongation rate ([`ForceLaw::depends_on_rate`]).
    rate: bool,
}

impl<L: ForceLaw> HarmonicBalance<L> {
    /// Sets up the balance of `system` over `layout` with the cheapest exact element balance
    /// ([`ElementBalance::for_law`]), at the system's own parameter values.
    ///
    /// # Errors
    /// As [`ElementBalance::for_law`] and [`HarmonicBalance::with_balance`].
    pub fn new(system: SecondOrderSystem<L>, layout: HarmonicLayout) -> Result<Self, HbError> {
        let balance = ElementBalance::for_law(&system.law, layout)?;
        Self::with_balance(system, layout, balance)
    }

    /// Sets up the balance of `system` over `layout` with the given element balance; a system
    /// with a polynomial DOF force ([`SecondOrderSystem::with_polynomial_stiffness`]) goes through
    /// the DOF-level AFT, with the exact samples of the larger degree of it and the law (or the
    /// law's default samples when those are more).
    ///
    /// # Errors
    /// [`HbError::NoFundamental`] when the layout lacks the first harmonic;
    /// [`HbError::ForcingOutsideLayout`] when a forcing term's coefficient is not in it; with a
    /// polynomial DOF force, as [`HarmonicBalance::with_dof_level_aft`].
    pub fn with_balance(
        system: SecondOrderSystem<L>,
        layout: HarmonicLayout,
        balance: ElementBalance<L>,
    ) -> Result<Self, HbError> {
        let coefficients = layout.coefficients();
        if !coefficients.contains(&Coefficient::Cos(1)) {
            return Err(HbError::NoFundamental);
        }
        if let Some(coefficient) = system.forcing.missing_in(layout) {
            return Err(HbError::ForcingOutsideLayout {
                coefficient,
                order: coefficient.order(),
                max_harmonic: layout.max_harmonic,
                odd_only: layout.odd_only,
            });
        }
        let forcing_blocks = system
            .forcing
            .terms
            .iter()
            .filter_map(|t| layout.index_of(t.coefficient))
            .collect();
        let rows = system.elongation_rows();
        let projections = system.projections();
        let gamma = system.law.gamma().unwrap_or(0.0);
        let rate = system.law.depends_on_rate();
        let operating = Operating {
            omega: 1.0,
            zeta: None,
            eta: system.eta,
            gamma,
        };
        let hb = HarmonicBalance {
            system,
            layout,
            coefficients,
            balance,
            forcing_blocks,
            rows,
            projections,
            operating,
            kinematics: Kinematics::Small,
            dof_aft: None,
            rate,
        };
        match &hb.system.polynomial {
            Some(polynomial) => {
                let samples = ElementBalance::default_samples(&hb.system.law, layout)
                    .max(Aft::exact_samples(layout, polynomial.degree()));
                hb.with_dof_level_aft(samples)
            }
            None => Ok(hb),
        }
    }

    /// Sets up the balance of `system` over `layout` with the given kinematics. Small kinematics
    /// are [`HarmonicBalance::new`]; exact kinematics go through the DOF-level AFT with
    /// [`HarmonicBalance::default_dof_samples`] samples (they excite the mean and even harmonics:
    /// use a layout with `odd_only: false`).
    ///
    /// # Errors
    /// [`HbError::KinematicsMismatch`] when the kinematics' DOFs or elements differ from the
    /// system's; otherwise as [`HarmonicBalance::new`].
    pub fn with_kinematics(
        system: SecondOrderSystem<L>,
        layout: HarmonicLayout,
        kinematics: Kinematics,
    ) -> Result<Self, HbError> {
        let exact = matches!(kinematics, Kinematics::Exact(_));
        if let Kinematics::Exact(k) = &kinematics {
            if system.dofs() != k.dofs() || system.elements() != k.elements() {
                return Err(HbError::KinematicsMismatch {
                    kinematics_dofs: k.dofs(),
                    kinematics_elements: k.elements(),
                    dofs: system.dofs(),
                    struts: system.elements(),
                });
            }
        }
        let mut hb = Self::new(system, layout)?;
        hb.kinematics = kinematics;
        if exact {
            hb = hb.with_dof_level_aft(Self::default_dof_samples(layout))?;
        }
        Ok(hb)
    }

    /// Samples per period of the DOF-level AFT by default: 16H + 1 (the exact strut length and
    /// the exact magnet law are not polynomials; see [`ElementBalance::default_samples`]).
    pub fn default_dof_samples(layout: HarmonicLayout) -> usize {
        16 * layout.max_harmonic + 1
    }

    /// Computes Γ through the DOF-level AFT with `samples` points per period, whatever the
    /// kinematics (for small kinematics this equals the element-level balance; a check).
    ///
    /// # Errors
    /// [`HbError::TooFewSamples`] below 2H + 1; [`HbError::Aliasing`] for a polynomial law with
    /// small kinematics, or a polynomial DOF force, of degree p below (p + 1)H + 1.
    pub fn with_dof_level_aft(mut self, samples: usize) -> Result<Self, HbError> {
        if self.system.law.depends_on_rate() {
            return Err(HbError::RateDependentDofLevel);
        }
        if self.is_hysteretic() {
            return Err(HbError::HystereticDofLevel);
        }
        if let Kinematics::Small = self.kinematics {
            check_aliasing(self.system.law.degree(), self.layout, samples)?;
        }
        if let Some(polynomial) = &self.system.polynomial {
            check_aliasing(Some(polynomial.degree()), self.layout, samples)?;
        }
        let aft = Aft::new(self.layout, samples).ok_or(HbError::TooFewSamples {
            samples,
            minimum: 2 * self.layout.max_harmonic + 1,
        })?;
        self.dof_aft = Some(aft);
        Ok(self)
    }

    /// Samples `samples` points per period in the AFT of this balance: the DOF-level one when
    /// set, else the element balance (replacing a closed form too).
    ///
    /// # Errors
    /// As [`ElementBalance::aft`] and [`HarmonicBalance::with_dof_level_aft`].
    pub fn with_samples(mut self, samples: usize) -> Result<Self, HbError> {
        if self.dof_aft.is_some() {
            return self.with_dof_level_aft(samples);
        }
        self.balance = ElementBalance::aft(&self.system.law, self.layout, samples)?;
        Ok(self)
    }

    /// The AFT samples per period of this balance (the DOF-level AFT's when set); `None` for a
    /// closed-form element balance.
    pub fn samples(&self) -> Option<usize> {
        match (&self.dof_aft, &self.balance) {
            (Some(aft), _) | (None, ElementBalance::Aft { aft, .. }) => Some(aft.samples()),
            (None, _) => None,
        }
    }

    /// The strut kinematics.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The system balanced.
    pub fn system(&self) -> &SecondOrderSystem<L> {
        &self.system
    }

    /// The harmonic layout.
    pub fn layout(&self) -> HarmonicLayout {
        self.layout
    }

    /// The system's own parameter values (at Ω = 1).
    pub fn operating(&self) -> Operating {
        self.operating
    }

    /// The system's own parameter values at frequency Ω = `omega`.
    pub fn operating_at(&self, omega: f64) -> Operating {
        self.operating.with(HbParameter::Omega, omega)
    }

    /// The parameter vector ([`Operating::parameters`]) of `operating` for this balance.
    pub fn parameters_of(&self, operating: &Operating) -> Vec<f64> {
        operating.parameters(self.balance.has_gamma())
    }

    /// Number of DOFs n.
    pub fn dofs(&self) -> usize {
        self.system.dofs()
    }

    /// The coefficient block (n values) `coefficient` of `u`, if the layout holds it.
    pub fn block<'a>(&self, u: &'a [f64], coefficient: Coefficient) -> Option<&'a [f64]> {
        let n = self.dofs();
        self.layout
            .index_of(coefficient)
            .map(|j| &u[j * n..(j + 1) * n])
    }

    fn zeta(&self, operating: &Operating, dof: usize) -> f64 {
        operating.zeta.unwrap_or(self.system.zeta[dof])
    }

    /// Pairs (index of a_k, k) of the layout's harmonics: b_k is stored right after a_k.
    pub fn harmonic_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.coefficients
            .iter()
            .enumerate()
            .filter_map(|(j, c)| match c {
                Coefficient::Cos(k) => Some((j, *k)),
                _ => None,
            })
    }

    /// Residual R(U) (Eq. 14 and its multi-harmonic form) and, when asked, ∂R/∂U, at `operating`.
    ///
    /// # Panics
    /// If `jacobian` does not have contiguous columns (the engine's and faer's own matrices do).
    pub fn evaluate(
        &self,
        u: &[f64],
        operating: &Operating,
        mut residual: Option<&mut [f64]>,
        mut jacobian: Option<MatMut<'_, f64>>,
    ) {
        let n = self.dofs();
        if let Some(r) = residual.as_deref_mut() {
            r.fill(0.0);
        }
        if let Some(jx) = jacobian.as_mut() {
            jx.fill(0.0);
        }
        self.add_elements(
            u,
            operating,
            residual.as_deref_mut(),
            jacobian.as_mut().map(|j| j.as_mut()),
        );
        self.add_linear_part(
            u,
            operating,
            residual.as_deref_mut(),
            jacobian.as_mut().map(|j| j.as_mut()),
        );
        for (j, k) in self.harmonic_pairs() {
            let w = k as f64 * operating.omega;
            for d in 0..n {
                let (cos_row, sin_row) = (j * n + d, (j + 1) * n + d);
                let damping = 2.0 * self.zeta(operating, d) * w;
                if let Some(r) = residual.as_deref_mut() {
                    let (a, b) = (u[cos_row], u[sin_row]);
                    r[cos_row] += -w * w * a + damping * b;
                    r[sin_row] += -w * w * b - damping * a;
                }
                if let Some(jx) = jacobian.as_mut() {
                    jx[(cos_row, cos_row)] -= w * w;
                    jx[(sin_row, sin_row)] -= w * w;
                    jx[(cos_row, sin_row)] += damping;
                    jx[(sin_row, cos_row)] -= damping;
                }
            }
        }
        if let Some(r) = residual {
            let scale = self.system.forcing.scale(operating.omega, operating.eta);
            self.add_forcing_rows(-scale, r);
        }
    }

    /// Adds `factor` times every forcing term's amplitudes to its coefficient's rows of `out`.
    fn add_forcing_rows(&self, factor: f64, out: &mut [f64]) {
        let n = self.dofs();
        for (term, block) in self.system.forcing.terms.iter().zip(&self.forcing_blocks) {
            for (o, f) in out[block * n..(block + 1) * n]
                .iter_mut()
                .zip(&term.per_eta)
            {
                *o += factor * f;
            }
        }
    }

    /// Adds Γ to `residual` and ∂Γ/∂U to `jacobian`: the DOF-level AFT when set, else element by
    /// element.
    fn add_elements(
        &self,
        u: &[f64],
        operating: &Operating,
        residual: Option<&mut [f64]>,
        jacobian: Option<MatMut<'_, f64>>,
    ) {
        match &self.dof_aft {
            Some(aft) => self.assemble_dof_level(aft, u, operating, residual, jacobian),
            None => self.assemble_small(u, operating, residual, jacobian),
        }
    }

    /// Adds the linear part's rows to `residual` and its blocks to `jacobian`, harmonic by
    /// harmonic: K̄U₀ on the constant, and on harmonic k
    /// R_cos += K̄a_k + kΩ C̄b_k, R_sin += K̄b_k − kΩ C̄a_k.
    fn add_linear_part(
        &self,
        u: &[f64],
        operating: &Operating,
        mut residual: Option<&mut [f64]>,
        mut jacobian: Option<MatMut<'_, f64>>,
    ) {
        let Some(linear) = &self.system.linear else {
            return;
        };
        let n = self.dofs();
        let (k, c) = (&linear.stiffness, &linear.damping);
        for j in 0..self.coefficients.len() {
            let block = j * n;
            for d in 0..n {
                if let Some(r) = residual.as_deref_mut() {
                    r[block + d] += (0..n).map(|e| k[(d, e)] * u[block + e]).sum::<f64>();
                }
                if let Some(jx) = jacobian.as_mut() {
                    for e in 0..n {
                        jx[(block + d, block + e)] += k[(d, e)];
                    }
                }
            }
        }
        if let Some(r) = residual {
            self.add_damping_rows(c, u, operating.omega, r);
        }
        if let Some(jx) = jacobian.as_mut() {
            for (j, order) in self.harmonic_pairs() {
                let w = order as f64 * operating.omega;
                let (cos, sin) = (j * n, (j + 1) * n);
                for d in 0..n {
                    for e in 0..n {
                        jx[(cos + d, sin + e)] += w * c[(d, e)];
                        jx[(sin + d, cos + e)] -= w * c[(d, e)];
                    }
                }
            }
        }
    }

    /// ∂/∂Ω of the linear part's rows added to `out`: R_cos += k C̄b_k, R_sin −= k C̄a_k.
    fn add_linear_omega_derivative(&self, u: &[f64], out: &mut [f64]) {
        if let Some(linear) = &self.system.linear {
            self.add_damping_rows(&linear.damping, u, 1.0, out);
        }
    }

    /// Adds `factor`·k (C̄b_k, −C̄a_k) to the (cos, sin) rows of every harmonic k of `out`, for
    /// C̄ = `c`.
    fn add_damping_rows(&self, c: &DMatrix<f64>, u: &[f64], factor: f64, out: &mut [f64]) {
        let n = self.dofs();
        for (j, order) in self.harmonic_pairs() {
            let (cos, sin, w) = (j * n, (j + 1) * n, factor * order as f64);
            for d in 0..n {
                let (mut ca, mut cb) = (0.0, 0.0);
                for e in 0..n {
                    ca += c[(d, e)] * u[cos + e];
                    cb += c[(d, e)] * u[sin + e];
                }
                out[cos + d] += w * cb;
                out[sin + d] -= w * ca;
            }
        }
    }

    /// Γ and ∂Γ/∂U of the small-kinematics balance, element by element ([`ElementBalance`]).
    fn assemble_small(
        &self,
        u: &[f64],
        operating: &Operating,
        residual: Option<&mut [f64]>,
        jacobian: Option<MatMut<'_, f64>>,
    ) {
        let n = self.dofs();
        let m = self.coefficients.len();
        with_scratch(3 * m + m * m, |scratch| match n {
            6 => self.assemble_struts(Fixed::<6>, u, operating, scratch, residual, jacobian),
            _ => self.assemble_struts(Dynamic(n), u, operating, scratch, residual, jacobian),
        });
    }

    /// The law with the operating γ, for a law with a γ.
    pub(crate) fn operating_law(&self, operating: &Operating) -> L {
        match self.system.law.gamma() {
            Some(_) => self.system.law.with_gamma(operating.gamma),
            None => self.system.law.clone(),
        }
    }

    /// F̄_R(ū) and ∂F̄_R/∂ū (n × n row-major) at one state ū, for the balance's kinematics, with
    /// the polynomial DOF force when the system has one.
    fn restoring_at(
        &self,
        law: &L,
        u: &[f64],
        buffers: &mut ElementBuffers,
        force: &mut [f64],
        jacobian: &mut [f64],
    ) {
        match &self.kinematics {
            Kinematics::Exact(exact) => restoring(
                exact.as_ref(),
                law,
                &self.system.scaling,
                u,
                buffers,
                force,
                jacobian,
            ),
            Kinematics::Small => {
                let n = u.len();
                force.fill(0.0);
                jacobian.fill(0.0);
                for i in 0..self.system.elements() {
                    let row = &self.rows[i * n..(i + 1) * n];
                    let projection = &self.projections[i * n..(i + 1) * n];
                    let delta: f64 = row.iter().zip(u).map(|(j, x)| j * x).sum();
                    let (f, k) = (law.force(i, delta), law.stiffness(i, delta));
                    for d in 0..n {
                        force[d] += projection[d] * f;
                        for e in 0..n {
                            jacobian[d * n + e] += k * projection[d] * row[e];
                        }
                    }
                }
            }
        }
        if let Some(polynomial) = &self.system.polynomial {
            polynomial.add_force(u, 1.0, force);
            polynomial.add_jacobian(u, jacobian);
        }
    }

    /// Adds Γ to `residual` and ∂Γ/∂U to `jacobian` through the DOF-level AFT: ū(θ_s) is
    /// synthesised, F̄_R and G = ∂F̄_R/∂ū are evaluated at every sample, and the same spectral
    /// formulas as the strut-level AFT ([`Aft::coefficients_from_spectrum`],
    /// [`Aft::jacobian_from_spectrum`]) give Γ_d and the block ∂Γ_d/∂U_e from G_de(θ).
    fn assemble_dof_level(
        &self,
        aft: &Aft,
        u: &[f64],
        operating: &Operating,
        residual: Option<&mut [f64]>,
        jacobian: Option<MatMut<'_, f64>>,
    ) {
        let n = self.dofs();
        let m = self.coefficients.len();
        let samples = aft.samples();
        let law = self.operating_law(operating);
        DOF_SAMPLES.with(|cell| {
            let buffers = &mut *cell.borrow_mut();
            buffers.values.resize(n * samples, Complex::default());
            buffers.slopes.resize(n * n * samples, Complex::default());
            buffers.state.resize(n, 0.0);
            buffers.force.resize(n, 0.0);
            buffers.jacobian.resize(n * n, 0.0);
            buffers.coefficients.resize(m, 0.0);
            buffers.block.resize(m * m, 0.0);
            for s in 0..samples {
                for d in 0..n {
                    buffers.state[d] = aft.synthesize_strided(u, d, n, s);
                }
                self.restoring_at(
                    &law,
                    &buffers.state,
                    &mut buffers.elements,
                    &mut buffers.force,
                    &mut buffers.jacobian,
                );
                for d in 0..n {
                    buffers.values[d * samples + s] = Complex::new(buffers.force[d], 0.0);
                }
                for de in 0..n * n {
                    buffers.slopes[de * samples + s] = Complex::new(buffers.jacobian[de], 0.0);
                }
            }
            if let Some(r) = residual {
                aft.transform(&mut buffers.values, &mut buffers.scratch);
                for d in 0..n {
                    let spectrum = &buffers.values[d * samples..(d + 1) * samples];
                    aft.coefficients_from_spectrum(spectrum, &mut buffers.coefficients);
                    for (j, c) in buffers.coefficients.iter().enumerate() {
                        r[j * n + d] += c;
                    }
                }
            }
            if let Some(mut jx) = jacobian {
                aft.transform(&mut buffers.slopes, &mut buffers.scratch);
                for d in 0..n {
                    for e in 0..n {
                        let de = d * n + e;
                        let spectrum = &buffers.slopes[de * samples..(de + 1) * samples];
                        if spectrum.iter().all(|z| z.re == 0.0 && z.im == 0.0) {
                            continue;
                        }
                        aft.jacobian_from_spectrum(spectrum, &mut buffers.block);
                        for j in 0..m {
                            for q in 0..m {
                                jx[(j * n + d, q * n + e)] += buffers.block[j * m + q];
                            }
                        }
                    }
                }
            }
        });
    }

    /// Element i's row J_i and projection D J_i, with its elongation coefficients δ_j = J_i·U_j
    /// (j over the layout) written to `delta`.
    #[inline(always)]
    fn element_elongations<W: Width>(
        &self,
        width: W,
        i: usize,
        u: &[f64],
        delta: &mut [f64],
    ) -> (&[f64], &[f64]) {
        let n = width.get();
        let row = &self.rows[i * n..(i + 1) * n];
        for (j, dj) in delta.iter_mut().enumerate() {
            let uj = &u[j * n..(j + 1) * n];
            *dj = (0..n).fold(0.0, |sum, d| sum + row[d] * uj[d]);
        }
        (row, &self.projections[i * n..(i + 1) * n])
    }

    /// Adds Γ (the elements' share of Eq. 14) to `residual` and ∂Γ/∂U to `jacobian`, element by
    /// element.
    /// `width` is n, known at compile time for the hexapod so the length-n loops unroll.
    fn assemble_struts<W: Width>(
        &self,
        width: W,
        u: &[f64],
        operating: &Operating,
        scratch: &mut [f64],
        mut residual: Option<&mut [f64]>,
        mut jacobian: Option<MatMut<'_, f64>>,
    ) {
        let n = width.get();
        let m = self.coefficients.len();
        let (delta, rest) = scratch.split_at_mut(m);
        let (force, rest) = rest.split_at_mut(m);
        let (domega, dforce) = rest.split_at_mut(m);
        let rate = self.rate;
        for i in 0..self.system.elements() {
            let (row, projection) = self.element_elongations(width, i, u, delta);
            if rate {
                self.balance.evaluate_rate(
                    operating.gamma,
                    operating.omega,
                    i,
                    delta,
                    force,
                    dforce,
                    domega,
                );
            } else {
                self.balance
                    .evaluate(operating.gamma, i, delta, force, dforce);
            }
            if let Some(r) = residual.as_deref_mut() {
                for (j, fj) in force.iter().enumerate() {
                    let rj = &mut r[j * n..(j + 1) * n];
                    for d in 0..n {
                        rj[d] += projection[d] * fj;
                    }
                }
            }
            if let Some(jx) = jacobian.as_mut() {
                add_element_blocks(width, row, projection, dforce, m, jx.as_mut());
            }
        }
    }

    /// Adds the elements' rate damping C_P = Σ_i D J_iᵀ R_i J_i to `out` (block (j, q) gains
    /// R_i[j, q]·(D J_i) J_iᵀ, R_i = ∂force_i/∂δ̇_i of [`Aft::rate_matrix`]): the coefficients of
    /// ∂Γ/∂Ẏ for a perturbation Y whose rate is not ∇Y (Hill's method). Nothing for a law
    /// without rate.
    pub fn add_rate_damping(&self, u: &[f64], operating: &Operating, mut out: MatMut<'_, f64>) {
        if !self.rate {
            return;
        }
        let n = self.dofs();
        let m = self.coefficients.len();
        with_scratch(m + m * m, |scratch| {
            let (delta, block) = scratch.split_at_mut(m);
            for i in 0..self.system.elements() {
                let (row, projection) = self.element_elongations(Dynamic(n), i, u, delta);
                self.balance
                    .rate_matrix(operating.gamma, operating.omega, i, delta, block);
                add_element_blocks(Dynamic(n), row, projection, block, m, out.as_mut());
            }
        });
    }

    /// ∂R/∂p for one model parameter p at (U, operating), written to `out`.
    pub fn parameter_derivative(
        &self,
        u: &[f64],
        operating: &Operating,
        parameter: HbParameter,
        out: &mut [f64],
    ) {
        let n = self.dofs();
        out.fill(0.0);
        if parameter == HbParameter::Gamma {
            // Γ is linear in γ: its value at γ = 1.
            if self.balance.has_gamma() {
                let unit_gamma = Operating {
                    gamma: 1.0,
                    ..*operating
                };
                self.add_elements(u, &unit_gamma, Some(out), None);
            }
            return;
        }
        for (j, k) in self.harmonic_pairs() {
            let kf = k as f64;
            for d in 0..n {
                let (cos_row, sin_row) = (j * n + d, (j + 1) * n + d);
                let (a, b) = (u[cos_row], u[sin_row]);
                let zeta = self.zeta(operating, d);
                let w = kf * operating.omega;
                match parameter {
                    HbParameter::Omega => {
                        out[cos_row] = -2.0 * kf * w * a + 2.0 * zeta * kf * b;
                        out[sin_row] = -2.0 * kf * w * b - 2.0 * zeta * kf * a;
                    }
                    HbParameter::Zeta => {
                        out[cos_row] = 2.0 * w * b;
                        out[sin_row] = -2.0 * w * a;
                    }
                    HbParameter::Eta | HbParameter::Gamma => {}
                }
            }
        }
        let forcing = &self.system.forcing;
        match parameter {
            HbParameter::Eta => self.add_forcing_rows(-forcing.scale(operating.omega, 1.0), out),
            HbParameter::Omega if forcing.omega_power != 0 => {
                let slope = forcing.scale_omega_derivative(operating.omega, operating.eta);
                self.add_forcing_rows(-slope, out);
            }
            _ => {}
        }
        if parameter == HbParameter::Omega {
            self.add_linear_omega_derivative(u, out);
            if self.rate {
                self.add_rate_omega_derivative(u, operating, out);
            }
        }
    }

    /// Adds the elements' ∂Γ/∂Ω to `out`, for a law that depends on the rate (δ̇ scales with Ω).
    fn add_rate_omega_derivative(&self, u: &[f64], operating: &Operating, out: &mut [f64]) {
        let n = self.dofs();
        let m = self.coefficients.len();
        with_scratch(3 * m + m * m, |scratch| {
            let (delta, rest) = scratch.split_at_mut(m);
            let (force, rest) = rest.split_at_mut(m);
            let (domega, dforce) = rest.split_at_mut(m);
            for i in 0..self.system.elements() {
                let (_, projection) = self.element_elongations(Dynamic(n), i, u, delta);
                self.balance.evaluate_rate(
                    operating.gamma,
                    operating.omega,
                    i,
                    delta,
                    force,
                    dforce,
                    domega,
                );
                for (j, g) in domega.iter().enumerate() {
                    for d in 0..n {
                        out[j * n + d] += projection[d] * g;
                    }
                }
            }
        });
    }

    /// Whether the law depends on the elongation rate (then Hill's method carries the rate
    /// damping ⟨C⟩_P, [`HarmonicBalance::add_rate_damping`]).
    pub fn depends_on_rate(&self) -> bool {
        self.rate
    }

    /// Whether an element is hysteretic ([`ForceLaw::hysteresis`]): then no Floquet method and
    /// no time integration applies ([`crate::hysteresis::refusal`]).
    pub fn is_hysteretic(&self) -> bool {
        self.system.law.is_hysteretic(self.system.elements())
    }

    /// A starting guess at Ω → 0, where inertia and damping vanish and each strut carries a static
    /// share f = J⁻ᵀ D⁻¹ F̄_0 of the load: the linear law's exact frequency response (with the
    /// linear part); for a system with a linear part and other elements, the linear part's own
    /// response (the elements left out) where it is finite; otherwise per element the
    /// first-harmonic amplitude a with F_cos,1(a cos θ) = f (for the cubic law a = ∛(4f/(3γ))),
    /// found by safeguarded Newton on the balance itself; zeros when J is not square and
    /// invertible.
    pub fn low_frequency_guess(&self, operating: &Operating) -> Vec<f64> {
        let n = self.dofs();
        let mut u = vec![0.0; n * self.coefficients.len()];
        let cos = self.layout.index_of(Coefficient::Cos(1)).unwrap_or(0);
        let sin = self.layout.index_of(Coefficient::Sin(1)).unwrap_or(cos);
        let (omega, eta, zeta) = (operating.omega, operating.eta, operating.zeta);
        let response = match (&self.balance, &self.system.linear) {
            (ElementBalance::Linear, _) => Some(self.system.linear_response(omega, eta, zeta)),
            (_, Some(_)) => Some(self.system.linear_part_response(omega, eta, zeta))
                .filter(|r| r.iter().all(|z| z.re.is_finite() && z.im.is_finite())),
            _ => None,
        };
        if let Some(response) = response {
            for (d, z) in response.iter().enumerate() {
                u[cos * n + d] = z.re;
                u[sin * n + d] = -z.im;
            }
            return u;
        }
        let j = &self.system.elongation;
        if !j.is_square() {
            return u;
        }
        let load = DVector::from_vec(self.system.scaling.solve(&self.excitation(operating)));
        let Some(forces) = j.transpose().lu().solve(&load) else {
            return u;
        };
        let mut amplitudes = forces;
        for (i, a) in amplitudes.iter_mut().enumerate() {
            *a = self.fundamental_amplitude(i, *a, cos, operating.gamma);
        }
        if let Some(displacement) = j.clone().lu().solve(&amplitudes) {
            u[cos * n..(cos + 1) * n].copy_from_slice(displacement.as_slice());
        }
        u
    }

    /// The engine's damped Newton ([`damped_newton`], default [`DampedOptions`]) on the balance
    /// at fixed `operating`: backtracking (halving, down to 1e-4) on ‖G‖₂, at most 60 updates.
    /// With m = max(max|x|, 1e-3), returns the solution and ‖G‖₂ when ‖G‖₂ ≤ 1e-12 m, or when
    /// the update has stalled below 1e-14 max|x| or the budget is spent with ‖G‖₂ ≤ 1e-9 m;
    /// None otherwise.
    pub fn solve_at(&self, mut x: Vec<f64>, operating: &Operating) -> Option<(Vec<f64>, f64)> {
        let p = self.parameters_of(operating);
        let report = damped_newton(self, &p, &mut x, &DampedOptions::default());
        report.converged().then(|| {
            let mut r = vec![0.0; x.len()];
            self.residual(&x, &p, &mut r);
            let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            (x, norm)
        })
    }

    /// A start at `operating` by harmonic enrichment: the first approximation solved from
    /// [`Self::low_frequency_guess`], then the balance with each next harmonic order (H = 3, 5, …
    /// for an odd layout, 2, 3, … otherwise) solved by [`Self::solve_at`] from the previous
    /// solution embedded (an order whose solve fails is skipped), the last on this balance itself;
    /// a lower order keeps the forcing terms it holds. None when that last solve fails. Serves
    /// starts where the low-frequency guess is too far for Newton (light damping, many harmonics,
    /// a high harmonic near a resonance).
    pub fn enriched_start(&self, operating: &Operating) -> Option<Vec<f64>> {
        let odd_only = self.layout.odd_only;
        let mut previous: Option<(Vec<f64>, HarmonicLayout)> = None;
        let lower = (1..self.layout.max_harmonic).step_by(if odd_only { 2 } else { 1 });
        for max_harmonic in lower {
            let layout = HarmonicLayout {
                max_harmonic,
                odd_only,
            };
            let system = SecondOrderSystem {
                forcing: self.system.forcing.restricted_to(layout),
                ..self.system.clone()
            };
            let hb =
                HarmonicBalance::with_kinematics(system, layout, self.kinematics.clone()).ok()?;
            let guess = match &previous {
                None => hb.low_frequency_guess(operating),
                Some((x, from)) => hb.embed(x, *from),
            };
            // An order near its own resonance may fail; the next starts from the last solved.
            if let Some((x, _)) = hb.solve_at(guess, operating) {
                previous = Some((x, layout));
            }
        }
        let guess = match &previous {
            None => self.low_frequency_guess(operating),
            Some((x, from)) => self.embed(x, *from),
        };
        self.solve_at(guess, operating).map(|(x, _)| x)
    }

    /// The amplitude a ≥ 0 (sign of f) with F_cos,1(a cos θ) = f for element `element`
    /// ([`increasing_root`]; zero if the balance never reaches f).
    fn fundamental_amplitude(&self, element: usize, target: f64, cos: usize, gamma: f64) -> f64 {
        let m = self.coefficients.len();
        let (sign, target) = (target.signum(), target.abs());
        with_scratch(2 * m + m * m, |scratch| {
            let (delta, rest) = scratch.split_at_mut(m);
            let (force, dforce) = rest.split_at_mut(m);
            let balance = |a: f64| {
                delta.fill(0.0);
                delta[cos] = a;
                self.balance.evaluate(gamma, element, delta, force, dforce);
                (force[cos] - target, dforce[cos * m + cos])
            };
            sign * increasing_root(balance).unwrap_or(0.0)
        })
    }

    /// The unknowns of this balance holding the solution `u` of a balance over `from`: shared
    /// coefficients are copied, the others are zero (e.g. to start H + 2 from H).
    pub fn embed(&self, u: &[f64], from: HarmonicLayout) -> Vec<f64> {
        let n = self.dofs();
        let mut out = vec![0.0; n * self.coefficients.len()];
        for (j, c) in from.coefficients().iter().enumerate() {
            if let Some(i) = self.layout.index_of(*c) {
                out[i * n..(i + 1) * n].copy_from_slice(&u[j * n..(j + 1) * n]);
            }
        }
        out
    }

    /// The extreme element elongations (min, max) of the solution `u` over one period, in the
    /// small-displacement kinematics δ̄ = J ū(t̄) (Eq. 6), sampled at `samples` equally spaced
    /// phases: what to compare with the range a law holds over (the γ fit, Eq. 5).
    pub fn strut_stroke(&self, u: &[f64], omega: f64, samples: usize) -> (f64, f64) {
        let j = &self.system.elongation;
        let mut range = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..samples {
            let phase = std::f64::consts::TAU * k as f64 / samples as f64;
            let (x, _) = self.state_at(u, omega, phase);
            for row in j.row_iter() {
                let delta: f64 = row.iter().zip(&x).map(|(a, b)| a * b).sum();
                range = (range.0.min(delta), range.1.max(delta));
            }
        }
        range
    }

    /// The periodic motion ū(t̄) and ū'(t̄) at phase Ωt̄ = `phase` of the solution `u`.
    pub fn state_at(&self, u: &[f64], omega: f64, phase: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.dofs();
        let (mut x, mut v) = (vec![0.0; n], vec![0.0; n]);
        for (j, c) in self.coefficients.iter().enumerate() {
            let k = c.order() as f64;
            let (sin, cos) = (k * phase).sin_cos();
            for d in 0..n {
                let value = u[j * n + d];
                match c {
                    Coefficient::Constant => x[d] += value,
                    Coefficient::Cos(_) => {
                        x[d] += value * cos;
                        v[d] -= value * k * omega * sin;
                    }
                    Coefficient::Sin(_) => {
                        x[d] += value * sin;
                        v[d] += value * k * omega * cos;
                    }
                }
            }
        }
        (x, v)
    }

    /// The cos Ωt̄ amplitudes η Ω^p F̄_1^c of the forcing at `operating` (the paper's F̄_0).
    pub fn excitation(&self, operating: &Operating) -> Vec<f64> {
        self.system
            .forcing
            .cosine_amplitudes(operating.omega, operating.eta, self.dofs())
    }
}

/// The balance over p = (Ω, ζ, η, γ) ([`Operating::from_parameters`]; γ only for a law with a γ):
/// every model parameter is continued in by its [`HbParameter::index`] as the lens.
impl<L: ForceLaw> Problem for HarmonicBalance<L> {
    fn dim(&self) -> usize {
        self.dofs() * self.coefficients.len()
    }

    fn parameter_names(&self) -> &[&str] {
        &PARAMETER_NAMES[..if self.balance.has_gamma() { 4 } else { 3 }]
    }

    fn parameters(&self) -> Vec<f64> {
        self.parameters_of(&self.operating)
    }

    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        self.evaluate(x, &Operating::from_parameters(p), Some(out), None);
    }

    fn jacobian(&self, x: &[f64], p: &[f64], jx: MatMut<'_, f64>) {
        self.evaluate(x, &Operating::from_parameters(p), None, Some(jx));
    }

    fn parameter_derivative(&self, x: &[f64], p: &[f64], k: usize, out: &mut [f64]) {
        let operating = Operating::from_parameters(p);
        self.parameter_derivative(x, &operating, HbParameter::ALL[k], out);
    }

    /// One pass over the struts for the residual and both Jacobians.
    fn residual_and_jacobian(
        &self,
        x: &[f64],
        p: &[f64],
        k: usize,
        out: &mut [f64],
        jx: MatMut<'_, f64>,
        jp: &mut [f64],
    ) {
        let operating = Operating::from_parameters(p);
        self.evaluate(x, &operating, Some(out), Some(jx));
        Problem::parameter_derivative(self, x, p, k, jp);
    }
}

/// The root x ≥ 0 of an increasing g with g(0) ≤ 0 (`g` gives value and slope): a bracket grown by
/// doubling from 1e-3, then Newton guarded by bisection until the bracket or the Newton update is
/// below 1e-14 relative (or g = 0 exactly), 100 iterations at most. None when g is still negative
/// at 1e6.
fn increasing_root(mut g: impl FnMut(f64) -> (f64, f64)) -> Option<f64> {
    let (mut lo, mut hi) = (0.0, 1e-3);
    while g(hi).0 < 0.0 {
        if hi > 1e6 {
            return None;
        }
        (lo, hi) = (hi, 2.0 * hi);
    }
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let (value, slope) = g(x);
        if value == 0.0 {
            break;
        }
        if value < 0.0 {
            lo = x
        } else {
            hi = x
        }
        let newton = x - value / slope;
        if hi - lo <= 1e-14 * hi || (newton - x).abs() <= 1e-14 * x {
            break;
        }
        x = if slope > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    Some(x)
}
