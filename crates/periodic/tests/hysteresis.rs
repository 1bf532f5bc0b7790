//! The elastic dry friction element's AFT balance (periodic::hysteresis): its first harmonic
//! against the closed-form describing function, the stuck spring, and its Jacobian against
//! central differences.

use periodic::aft::Aft;
use periodic::hysteresis::Jenkins;
use periodic::law::ForceLaw;
use periodic::layout::HarmonicLayout;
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

/// A law of one element, [`ELEMENT`].
#[derive(Debug, Clone)]
struct Slider;

impl ForceLaw for Slider {
    fn force(&self, _: usize, _: f64) -> f64 {
        unreachable!("the balance marches the element")
    }
    fn stiffness(&self, _: usize, _: f64) -> f64 {
        unreachable!("the balance marches the element")
    }
    fn degree(&self) -> Option<usize> {
        None
    }
    fn name(&self) -> &'static str {
        "slider"
    }
    fn hysteresis(&self, _: usize) -> Option<Jenkins> {
        Some(ELEMENT)
    }
}

fn balance(aft: &Aft, delta: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let m = delta.len();
    let (mut force, mut dforce) = (vec![0.0; m], vec![0.0; m * m]);
    aft.evaluate(&Slider, 0, delta, &mut force, &mut dforce);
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
