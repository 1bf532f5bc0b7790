//! Hill's method for laws that depend on the elongation rate, against independent derivations:
//! - a linear oscillator written as a rate law, f = δ + 2ζδ̇ (the system's own damping zero): its
//!   exponents are −ζ ± i√(1 − ζ²), closed form;
//! - two masses with regularised dry friction 0.3 tanh(δ̇/0.05) between them: Hill's multipliers
//!   equal the monodromy matrix's to 1e-6 in |μ| and arg μ (RK4 at a target of 1e-8 on
//!   ln|μ|; H = 15, 256 samples), and both meet Liouville's formula.

use nalgebra::DMatrix;
use periodic::balance::{HarmonicBalance, Operating};
use periodic::hill::Hill;
use periodic::law::ForceLaw;
use periodic::layout::HarmonicLayout;
use periodic::liouville;
use periodic::monodromy::Monodromy;
use periodic::system::SecondOrderSystem;

/// f = δ + 2ζδ̇ on every element: a linear spring and dashpot given as a law of the rate.
#[derive(Debug, Clone)]
struct SpringDashpot(f64);

impl ForceLaw for SpringDashpot {
    fn force(&self, _: usize, d: f64) -> f64 {
        d
    }
    fn stiffness(&self, _: usize, _: f64) -> f64 {
        1.0
    }
    fn degree(&self) -> Option<usize> {
        Some(1)
    }
    fn name(&self) -> &'static str {
        "spring-dashpot"
    }
    fn depends_on_rate(&self) -> bool {
        true
    }
    fn force_rate(&self, _: usize, d: f64, v: f64) -> (f64, f64, f64) {
        (d + 2.0 * self.0 * v, 1.0, 2.0 * self.0)
    }
}

/// Elements 0 and 1: unit ground springs; element 2, between the masses: μ tanh(δ̇/ε).
#[derive(Debug, Clone)]
struct Friction {
    limit: f64,
    eps: f64,
}

impl ForceLaw for Friction {
    fn force(&self, element: usize, d: f64) -> f64 {
        self.force_rate(element, d, 0.0).0
    }
    fn stiffness(&self, element: usize, d: f64) -> f64 {
        self.force_rate(element, d, 0.0).1
    }
    fn degree(&self) -> Option<usize> {
        None
    }
    fn name(&self) -> &'static str {
        "tanh friction"
    }
    fn depends_on_rate(&self) -> bool {
        true
    }
    fn force_rate(&self, element: usize, d: f64, v: f64) -> (f64, f64, f64) {
        if element < 2 {
            return (d, 1.0, 0.0);
        }
        let t = (v / self.eps).tanh();
        (self.limit * t, 0.0, self.limit * (1.0 - t * t) / self.eps)
    }
}

fn solved<L: ForceLaw>(hb: &HarmonicBalance<L>, omega: f64) -> (Vec<f64>, Operating) {
    let op = hb.operating_at(omega);
    let x = hb.enriched_start(&op).expect("the balance solves");
    let (x, norm) = hb.solve_at(x, &op).expect("the balance solves");
    assert!(norm < 1e-10, "residual {norm:e}");
    (x, op)
}

#[test]
fn a_linear_oscillator_as_a_rate_law_has_the_closed_form_exponents() {
    for (zeta, omega, h) in [(0.05, 0.7, 3), (0.3, 1.6, 5)] {
        let system = SecondOrderSystem::from_physical(
            &[1.0],
            &[0.0],
            DMatrix::from_element(1, 1, 1.0),
            &[0.2],
            SpringDashpot(zeta),
        )
        .unwrap();
        let layout = HarmonicLayout {
            max_harmonic: h,
            odd_only: true,
        };
        let hb = HarmonicBalance::new(system, layout).unwrap();
        assert!(hb.depends_on_rate());
        let (x, op) = solved(&hb, omega);
        let mut exponents = Hill::new(&hb).unwrap().analyse(&x, &op).exponents();
        exponents.sort_by(|a, b| a.1.total_cmp(&b.1));
        let im = (1.0 - zeta * zeta).sqrt();
        assert_eq!(exponents.len(), 2, "one DOF, H = 1: one pair of exponents");
        for ((re, got_im), want_im) in exponents.iter().zip([-im, im]) {
            assert!((re + zeta).abs() < 1e-10, "ζ = {zeta}: Re s = {re}");
            assert!(
                (got_im - want_im).abs() < 1e-10,
                "ζ = {zeta}: Im s = {got_im}"
            );
        }
    }
}

/// |μ| and arg μ of each multiplier, sorted by modulus then argument.
fn sorted(multipliers: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut polar: Vec<(f64, f64)> = multipliers
        .iter()
        .map(|(re, im)| (re.hypot(*im), im.atan2(*re)))
        .collect();
    polar.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    polar
}

#[test]
fn tanh_friction_multipliers_equal_the_monodromys() {
    let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, -1.0]);
    let law = Friction {
        limit: 0.3,
        eps: 0.05,
    };
    let system =
        SecondOrderSystem::from_physical(&[1.0; 2], &[0.02; 2], j, &[0.5, 0.0], law).unwrap();
    let layout = HarmonicLayout {
        max_harmonic: 15,
        odd_only: true,
    };
    let hb = HarmonicBalance::new(system, layout)
        .unwrap()
        .with_samples(256)
        .unwrap();
    let monodromy = Monodromy::new(&hb);
    for omega in [0.6, 1.2, 1.5] {
        let (x, op) = solved(&hb, omega);
        let log = liouville::log_product(&hb, &x, &op);
        let hill = Hill::new(&hb).unwrap().floquet(&x, &op);
        let reference = monodromy.floquet_to(&x, &op, 1e-8);
        // The smallest multiplier (1e-36 at Ω = 0.6: the stick phases damp hard) is far below
        // the others' rounding, so Liouville's formula is checked at Ω ≥ 1.2 only.
        if omega > 1.0 {
            assert!(liouville::residual(&hill.multipliers, log) < 1e-6);
            assert!(liouville::residual(&reference.multipliers, log) < 1e-6);
        }
        for (a, b) in sorted(&hill.multipliers)
            .iter()
            .zip(sorted(&reference.multipliers))
        {
            assert!(
                (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6,
                "Ω = {omega}: Hill {a:?}, monodromy {b:?}"
            );
        }
    }
}
