//! The continuation engine on the hexapod's harmonic balance (H = 1): the paper's ζ = 0.1 branch is
//! single-valued; the ζ = 0.01 branch folds many times between Ω ≈ 0.06 and 0.17 and must be traced
//! without jumping between its close segments (checked by step refinement and by the fold
//! conditions themselves).

mod common;

use continuation::{Continuation, Problem, Settings, StopReason};
use nalgebra::DMatrix;
use periodic::balance::faer_view;
use periodic::balance::{HarmonicBalance, HbParameter};
use periodic::layout::HarmonicLayout;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::strut::StrutLaw;

fn hexapod(zeta: f64) -> HarmonicBalance<StrutLaw> {
    let mut params = Params::paper();
    params.zeta = [zeta; 6];
    HarmonicBalance::new(platform(&params), HarmonicLayout::FIRST).unwrap()
}

#[test]
fn heavy_damping_branch_is_monotone_in_omega_and_solves_the_balance() {
    let hb = hexapod(0.1);
    let branch = common::trace_hexapod_range(&hb, Settings::default());
    assert_eq!(branch.stop.reason, StopReason::ParameterBound(10.0));
    assert_eq!(branch.folds().count(), 0);
    for pair in branch.points.windows(2) {
        assert!(
            pair[1].lambda > pair[0].lambda,
            "Ω not increasing at {}",
            pair[0].lambda
        );
    }
    // Each point against an independent Newton solve at its Ω (the branch is single-valued).
    for point in branch.points.iter().step_by(7) {
        let solution = common::newton(&hb, point.x.clone(), &common::at_omega(&hb, point.lambda));
        let scale = solution.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let error = point
            .x
            .iter()
            .zip(&solution)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            error < 1e-8 * scale,
            "Ω = {}: |x − Newton| = {error:e}",
            point.lambda
        );
    }
}

#[test]
fn light_damping_folds_are_the_same_with_a_four_times_smaller_maximum_step() {
    let hb = hexapod(0.01);
    let (a, b) = common::folds_with_refined_step(&hb);
    assert!(
        a.len() >= 4,
        "expected many folds at ζ = 0.01, found {}: {a:?}",
        a.len()
    );
    assert_eq!(a.len(), b.len(), "fold counts differ: {a:?} vs {b:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-6, "fold Ω {x} vs {y}");
    }
    assert!(
        a.iter().all(|w| (0.05..0.2).contains(w)),
        "folds outside Ω ∈ [0.05, 0.2]: {a:?}"
    );
}

/// At a fold of the Ω-branch, J_x is singular while [J_x J_Ω] is not: the smallest singular value of
/// J_x, relative to the largest, vanishes (an independent check of the located points).
#[test]
fn located_folds_satisfy_the_fold_conditions() {
    let hb = hexapod(0.01);
    let branch = common::trace_hexapod_range(&hb, Settings::default());
    let n = hb.dim();
    for fold in branch.folds() {
        let mut r = vec![0.0; n];
        hb.residual(&fold.x, &common::at_omega(&hb, fold.lambda), &mut r);
        assert!(
            r.iter().all(|v| v.abs() < 1e-12),
            "residual at fold Ω = {}: {r:?}",
            fold.lambda
        );
        let mut jx = DMatrix::zeros(n, n);
        hb.jacobian(
            &fold.x,
            &common::at_omega(&hb, fold.lambda),
            faer_view(&mut jx),
        );
        let singular = jx.clone().singular_values();
        let ratio = singular.min() / singular.max();
        assert!(
            ratio < 1e-8,
            "fold at Ω = {}: σ_min/σ_max = {ratio:e}",
            fold.lambda
        );
    }
}

/// Continuation in η, ζ and γ at fixed Ω: every point solves the balance at its parameter value,
/// checked by an independent evaluation with that value set explicitly.
#[test]
fn continuation_in_eta_zeta_and_gamma_at_fixed_omega() {
    let base = hexapod(0.1);
    let fixed = base.operating().with(HbParameter::Omega, 0.3);
    for (parameter, from, to) in [
        (HbParameter::Eta, 0.01, 0.1),
        (HbParameter::Zeta, 0.1, 0.02),
        (HbParameter::Gamma, 0.0671, 0.2),
    ] {
        let hb = &base;
        let at_from = fixed.with(parameter, from);
        let p = hb.parameters_of(&at_from);
        let start = common::newton(hb, hb.low_frequency_guess(&at_from), &p);
        let branch = Continuation::new(hb, Settings::default())
            .unwrap()
            .with_parameters(&p)
            .with_lens(parameter.index())
            .run(&start, from, to)
            .unwrap();
        assert_eq!(
            branch.stop.reason,
            StopReason::ParameterBound(to),
            "{}",
            parameter.name()
        );
        assert!(branch.points.len() > 3);
        for point in &branch.points {
            let operating = fixed.with(parameter, point.lambda);
            let mut r = vec![0.0; hb.dim()];
            hb.evaluate(&point.x, &operating, Some(&mut r), None);
            assert!(
                r.iter().all(|v| v.abs() < 1e-12),
                "{} = {}: residual {r:?}",
                parameter.name(),
                point.lambda
            );
        }
    }
}
