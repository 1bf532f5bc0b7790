//! Helpers shared by the model's tests: a plain Newton solver (independent of the continuation
//! engine), a deterministic pseudo-random sequence and central finite differences.

use continuation::Problem;
use itertools::Itertools;
use nalgebra::{DMatrix, DVector};
use periodic::balance::faer_view;
use qzs_model::strut::StrutLaw;

/// Deterministic uniform numbers in [-1, 1) (64-bit LCG, Knuth's constants).
#[allow(dead_code)]
pub struct Lcg(pub u64);

#[allow(dead_code)]
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    pub fn vector(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }
}

/// The balance's parameter vector at its own values and frequency Ω = `omega`.
#[allow(dead_code)]
pub fn at_omega(hb: &periodic::balance::HarmonicBalance<StrutLaw>, omega: f64) -> Vec<f64> {
    hb.parameters_of(&hb.operating_at(omega))
}

/// Plain Newton on F(x, p) = 0 at fixed p; panics if it does not converge to |F| < 1e-13·scale.
#[allow(dead_code)]
pub fn newton<P: Problem>(problem: &P, mut x: Vec<f64>, p: &[f64]) -> Vec<f64> {
    let n = problem.dim();
    let mut r = vec![0.0; n];
    let mut jx = DMatrix::zeros(n, n);
    for _ in 0..100 {
        problem.residual(&x, p, &mut r);
        let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        let scale = x.iter().map(|v| v.abs()).fold(1e-6, f64::max);
        if norm < 1e-15 * scale.max(1e-3) {
            return x;
        }
        problem.jacobian(&x, p, faer_view(&mut jx));
        let step = jx
            .clone()
            .lu()
            .solve(&DVector::from_column_slice(&r))
            .expect("nonsingular Jacobian");
        for (xi, si) in x.iter_mut().zip(step.iter()) {
            *xi -= si;
        }
        if step.norm() < 1e-14 * scale {
            return x;
        }
    }
    panic!("Newton did not converge at p = {p:?}");
}

/// Central difference of a vector function along coordinate `k` with step `h`.
#[allow(dead_code)]
pub fn central_difference(f: impl Fn(&[f64]) -> Vec<f64>, x: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut plus = x.to_vec();
    let mut minus = x.to_vec();
    plus[k] += h;
    minus[k] -= h;
    f(&plus)
        .iter()
        .zip(f(&minus))
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect()
}

/// max |a - b| / max(max |b|, floor).
#[allow(dead_code)]
pub fn relative_error(a: &[f64], b: &[f64], floor: f64) -> f64 {
    let scale = b.iter().map(|v| v.abs()).fold(floor, f64::max);
    a.iter()
        .zip_eq(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// The request of the paper's platform at (ζ, η) (both recorded as overrides) over Ω `from` →
/// `to` at H = `h`, odd harmonics, small kinematics, default settings; with the default
/// stability when `stability`.
#[allow(dead_code)]
pub fn paper_request(
    (zeta, eta): (f64, f64),
    h: usize,
    (from, to): (f64, f64),
    stability: bool,
) -> qzs_model::response::request::TraceRequest {
    use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
    let mut params = qzs_model::params::Params::paper();
    params.zeta = [zeta; 6];
    params.excitation.eta = eta;
    TraceRequest {
        model: Model::Hexapod {
            params,
            source: "paper".into(),
        },
        overrides: qzs_model::response::document::Overrides {
            zeta: Some(zeta),
            eta: Some(eta),
            ..Default::default()
        },
        from,
        to,
        harmonics: Harmonics::Fixed(h),
        even: false,
        kinematics: StrutKinematics::Small,
        stability,
        floquet: None,
        landings: qzs_model::stability::Landings::Integrate,
        linear_counterpart: false,
        time_domain_points: None,
        samples: None,
        settings: continuation::Settings::default(),
        vary: None,
    }
}

/// Traces `hb` in Ω from 0.01 to 10 with `settings`, from the harmonic-enrichment start (the
/// low-frequency guess if that fails).
#[allow(dead_code)]
pub fn trace_hexapod_range(
    hb: &periodic::balance::HarmonicBalance<StrutLaw>,
    settings: continuation::Settings,
) -> continuation::Branch {
    let op = hb.operating_at(0.01);
    let start = hb
        .enriched_start(&op)
        .unwrap_or_else(|| hb.low_frequency_guess(&op));
    continuation::Continuation::new(hb, settings)
        .unwrap()
        .run(&start, 0.01, 10.0)
        .unwrap()
}

/// Traces `hb` in Ω from 0.01 to 10 from its low-frequency guess with Hill's stability at every
/// point (default settings).
#[allow(dead_code)]
pub fn trace_with_stability(
    hb: &periodic::balance::HarmonicBalance<StrutLaw>,
) -> continuation::Branch {
    let hill = periodic::hill::Hill::new(hb).unwrap();
    let x0 = hb.low_frequency_guess(&hb.operating_at(0.01));
    continuation::Continuation::new(hb, continuation::Settings::default())
        .unwrap()
        .with_floquet(&hill)
        .run(&x0, 0.01, 10.0)
        .unwrap()
}

/// The converged orbit of the light-damping case: the hexapod at ζ = 0.01, η = 1 %, H = 17 (odd), traced from
/// Ω = 0.045 to 0.3 from the harmonic-enrichment start with the monodromy's stability at every
/// point. Returns the balance and the branch.
#[allow(dead_code)]
pub fn converged_h17_branch() -> (
    periodic::balance::HarmonicBalance<StrutLaw>,
    continuation::Branch,
) {
    let mut params = qzs_model::params::Params::paper();
    params.zeta = [0.01; 6];
    params.excitation.eta = 0.01;
    let layout = periodic::layout::HarmonicLayout {
        max_harmonic: 17,
        odd_only: true,
    };
    let hb =
        periodic::balance::HarmonicBalance::new(qzs_model::platform::platform(&params), layout)
            .unwrap();
    let start = hb.enriched_start(&hb.operating_at(0.045)).unwrap();
    let settings = continuation::Settings {
        max_steps: 100_000,
        ..continuation::Settings::default()
    };
    let branch = continuation::Continuation::new(&hb, settings)
        .unwrap()
        .with_floquet(&periodic::monodromy::Monodromy::new(&hb))
        .run(&start, 0.045, 0.3)
        .unwrap();
    (hb, branch)
}

/// The Ω of every located fold of `branch`, in arclength order.
#[allow(dead_code)]
pub fn fold_frequencies(branch: &continuation::Branch) -> Vec<f64> {
    branch.folds().map(|f| f.lambda).collect()
}

/// Fold frequencies of `hb` traced from Ω = 0.01 to 10 with the default maximum step and with one
/// four times smaller; both traces must reach Ω = 10.
#[allow(dead_code)]
pub fn folds_with_refined_step(
    hb: &periodic::balance::HarmonicBalance<StrutLaw>,
) -> (Vec<f64>, Vec<f64>) {
    use continuation::{Settings, StopReason};
    let fine = Settings {
        ds_max: Settings::default().ds_max / 4.0,
        ..Settings::default()
    };
    let folds = |settings: Settings| {
        let branch = trace_hexapod_range(hb, settings);
        assert_eq!(branch.stop.reason, StopReason::ParameterBound(10.0));
        fold_frequencies(&branch)
    };
    (folds(Settings::default()), folds(fine))
}
