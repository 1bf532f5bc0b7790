//! The paper's platform (Zhou et al. 2017) traced with the library: the hexapod's harmonic balance
//! (H = 1) from Ω = 0.01 to 10, its folds and the peak fundamental transmissibility of each DOF.
//! `cargo run --release --example hexapod [zeta]` (default ζ = 0.01; the paper's is 0.1).
use continuation::{Continuation, Settings};
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use qzs_model::params::Params;
use qzs_model::platform::{platform, DOF_NAMES};
use qzs_model::transmissibility::Transmissibility;

/// The trace's folds (Ω) and, per DOF, the peak transmissibility (dB) and its Ω.
pub struct Summary {
    pub folds: Vec<f64>,
    pub peaks: Vec<(f64, f64)>,
}

/// Traces the platform of the paper's parameters with ζ = `zeta` on every DOF.
pub fn trace(zeta: f64) -> Summary {
    let mut params = Params::paper();
    params.zeta = [zeta; 6];
    let hb = HarmonicBalance::new(platform(&params), HarmonicLayout::FIRST).expect("paper set-up");
    let start = hb.low_frequency_guess(&hb.operating_at(0.01));
    let branch = Continuation::new(&hb, Settings::default())
        .and_then(|mut engine| engine.run(&start, 0.01, 10.0))
        .expect("trace");
    let mut peaks = vec![(f64::NEG_INFINITY, 0.0); 6];
    for point in &branch.points {
        let t = hb.transmissibility(&point.x, &hb.operating_at(point.lambda));
        for (peak, t) in peaks.iter_mut().zip(t) {
            if t > peak.0 {
                *peak = (t, point.lambda);
            }
        }
    }
    Summary {
        folds: branch.folds().map(|f| f.lambda).collect(),
        peaks,
    }
}

fn main() {
    let zeta = std::env::args()
        .nth(1)
        .map_or(0.01, |z| z.parse().expect("zeta"));
    let summary = trace(zeta);
    println!(
        "hexapod, H = 1, zeta = {zeta}: {} folds",
        summary.folds.len()
    );
    for omega in &summary.folds {
        println!("fold at omega = {omega:.6}");
    }
    for (name, (db, omega)) in DOF_NAMES.iter().zip(&summary.peaks) {
        println!("{name}: peak transmissibility {db:.4} dB at omega = {omega:.6}");
    }
}
