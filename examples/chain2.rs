//! A 2-DOF chain: two unit masses on ground springs k, joined by a spring with a cubic term,
//! mass 1 forced: u₁'' + c u₁' + k u₁ + f(u₁ − u₂) = F cos Ωt, u₂'' + c u₂' + k u₂ − f(u₁ − u₂) = 0,
//! f(δ) = k_c δ + k₃ δ³. Traced in Ω with H = 5 harmonics and Hill stability, using only the
//! generic periodic-orbit layer and the continuation engine. `cargo run --release --example chain2`
use continuation::{Continuation, Settings};
use nalgebra::DMatrix;
use periodic::balance::HarmonicBalance;
use periodic::hill::Hill;
use periodic::law::ForceLaw;
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;

/// Elements 0 and 1: the ground springs k δ; element 2: the coupling k_c δ + k₃ δ³.
#[derive(Debug, Clone)]
pub struct Chain {
    pub k: f64,
    pub kc: f64,
    pub k3: f64,
}

impl ForceLaw for Chain {
    fn force(&self, element: usize, d: f64) -> f64 {
        [self.k * d, self.k * d, d * (self.kc + self.k3 * d * d)][element]
    }
    fn stiffness(&self, element: usize, d: f64) -> f64 {
        [self.k, self.k, self.kc + 3.0 * self.k3 * d * d][element]
    }
    fn degree(&self) -> Option<usize> {
        Some(3)
    }
    fn name(&self) -> &'static str {
        "chain"
    }
}

/// The folds (Ω, fundamental amplitude of the stretch u₁ − u₂) of the branch traced over
/// Ω ∈ [0.5, 2.5] with `harmonics` (odd) harmonics, Hill's method handed to the engine as its
/// stability provider, and the number of unstable points.
pub fn folds(law: Chain, damping: f64, forcing: f64, harmonics: usize) -> (Vec<(f64, f64)>, usize) {
    let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, -1.0]);
    let system =
        SecondOrderSystem::from_physical(&[1.0; 2], &[damping; 2], j, &[forcing, 0.0], law)
            .expect("valid chain");
    let layout = HarmonicLayout {
        max_harmonic: harmonics,
        odd_only: true,
    };
    let hb = HarmonicBalance::new(system, layout).expect("balance");
    let hill = Hill::new(&hb).expect("Hill");
    let (start, _) = hb
        .solve_at(vec![0.0; 2 * layout.len()], &hb.operating_at(0.5))
        .expect("start");
    let settings = Settings {
        max_steps: 20_000,
        ..Settings::default()
    };
    let branch = Continuation::new(&hb, settings)
        .map(|engine| engine.with_floquet(&hill))
        .and_then(|mut engine| engine.run(&start, 0.5, 2.5))
        .expect("trace");
    let stretch = |x: &[f64]| (x[0] - x[1]).hypot(x[2] - x[3]); // blocks a₁, b₁ of (u₁, u₂)
    let unstable = branch.points.iter().filter(|p| p.stable == Some(false));
    let folds = branch.folds().map(|f| (f.lambda, stretch(&f.x)));
    (folds.collect(), unstable.count())
}

fn main() {
    let law = Chain {
        k: 1.0,
        kc: 0.5,
        k3: 0.2,
    };
    let (folds, unstable) = folds(law, 0.02, 0.05, 5);
    let count = folds.len();
    println!("2-DOF chain, H = 5: {count} folds, {unstable} Hill-unstable points");
    for (omega, amplitude) in folds {
        println!("fold at omega = {omega:.6}, stretch amplitude = {amplitude:.6}");
    }
}
