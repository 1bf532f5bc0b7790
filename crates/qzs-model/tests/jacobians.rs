//! Analytic Jacobians against central finite differences (relative error < 1e-6) at random states.

mod common;

use common::{central_difference, relative_error, Lcg};
use continuation::Problem;
use nalgebra::{DMatrix, DVector};
use periodic::balance::faer_view;
use periodic::balance::{HarmonicBalance, HbParameter, Operating};
use periodic::forcing::{Forcing, ForcingTerm};
use periodic::law::ForceLaw;
use periodic::layout::{Coefficient, HarmonicLayout};
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::strut::{MagnetGeometry, MagnetStrut, StrutLaw};

fn laws() -> [StrutLaw; 3] {
    [
        StrutLaw::Cubic {
            gamma: Params::paper().gamma(),
        },
        StrutLaw::Linear,
        StrutLaw::Exact(MagnetStrut::qzs(MagnetGeometry::PAPER)),
    ]
}

#[test]
fn strut_stiffness_equals_finite_difference_of_force() {
    for law in laws() {
        for x in [-3.0, -1.2, -0.4, 0.05, 0.7, 2.0, 4.5, 6.0] {
            let h = 1e-5;
            let fd = (law.force(x + h) - law.force(x - h)) / (2.0 * h);
            let scale = law.stiffness(x).abs().max(1e-3);
            assert!(
                (fd - law.stiffness(x)).abs() / scale < 1e-6,
                "{} at {x}: {fd} vs {}",
                law.name(),
                law.stiffness(x)
            );
        }
    }
}

#[test]
fn restoring_force_jacobian_equals_finite_differences() {
    let mut rng = Lcg(7);
    for law in laws() {
        let system = platform(&Params::paper()).with_law(law.clone());
        for _ in 0..5 {
            let u = rng.vector(6, 0.05);
            let analytic = system.restoring_jacobian(&DVector::from_column_slice(&u));
            for k in 0..6 {
                let fd = central_difference(
                    |x| {
                        system
                            .restoring_force(&DVector::from_column_slice(x))
                            .as_slice()
                            .to_vec()
                    },
                    &u,
                    k,
                    1e-6,
                );
                let column: Vec<f64> = analytic.column(k).iter().copied().collect();
                let error = relative_error(&column, &fd, 1e-8);
                assert!(error < 1e-6, "{}: column {k} error {error}", law.name());
            }
        }
    }
}

fn check_hb_jacobians(hb: &HarmonicBalance<StrutLaw>, u: &[f64], operating: &Operating) {
    let n = hb.dim();
    let residual = |x: &[f64], op: &Operating| {
        let mut r = vec![0.0; n];
        hb.evaluate(x, op, Some(&mut r), None);
        r
    };
    let mut jx = DMatrix::zeros(n, n);
    hb.evaluate(u, operating, None, Some(faer_view(&mut jx)));
    let scale = u.iter().map(|v| v.abs()).fold(1e-3, f64::max);
    for k in 0..n {
        let fd = central_difference(|x| residual(x, operating), u, k, 1e-6 * scale);
        let column: Vec<f64> = jx.column(k).iter().copied().collect();
        let error = relative_error(&column, &fd, 1e-6);
        assert!(error < 1e-6, "dR/dU column {k}: relative error {error}");
    }
    let parameters = [
        HbParameter::Omega,
        HbParameter::Zeta,
        HbParameter::Eta,
        HbParameter::Gamma,
    ];
    for parameter in parameters
        .into_iter()
        .filter(|p| *p != HbParameter::Gamma || operating.gamma > 0.0)
    {
        let value = operating.get(parameter, hb.system());
        let h = 1e-6 * value.abs().max(1e-3);
        let plus = residual(u, &operating.with(parameter, value + h));
        let minus = residual(u, &operating.with(parameter, value - h));
        let fd: Vec<f64> = plus
            .iter()
            .zip(&minus)
            .map(|(p, m)| (p - m) / (2.0 * h))
            .collect();
        let mut analytic = vec![0.0; n];
        hb.parameter_derivative(u, operating, parameter, &mut analytic);
        let error = relative_error(&analytic, &fd, 1e-9);
        assert!(
            error < 1e-6,
            "dR/d{}: relative error {error}",
            parameter.name()
        );
    }
}

#[test]
fn hexapod_hb_jacobians_equal_finite_differences_for_cubic_and_linear_laws() {
    let mut rng = Lcg(42);
    let params = Params::paper();
    for law in [
        StrutLaw::Cubic {
            gamma: params.gamma(),
        },
        StrutLaw::Linear,
    ] {
        let hb = HarmonicBalance::new(
            platform(&params).with_law(law.clone()),
            HarmonicLayout::FIRST,
        )
        .unwrap();
        for _ in 0..5 {
            let u = rng.vector(hb.dim(), 0.1);
            let omega = 0.05 + 2.0 * rng.next().abs();
            let gamma = if law == StrutLaw::Linear {
                0.0
            } else {
                params.gamma()
            };
            let operating = Operating {
                omega,
                zeta: Some(0.03 + 0.1 * rng.next().abs()),
                eta: 0.01,
                gamma,
            };
            check_hb_jacobians(&hb, &u, &operating);
        }
    }
}

#[test]
fn linear_law_hb_jacobians_hold_for_multi_harmonic_layouts() {
    let mut rng = Lcg(3);
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(
        platform(&Params::paper()).with_law(StrutLaw::Linear),
        layout,
    )
    .unwrap();
    assert_eq!(hb.dim(), 6 * 7);
    let u = rng.vector(hb.dim(), 0.1);
    check_hb_jacobians(
        &hb,
        &u,
        &Operating {
            omega: 0.8,
            zeta: None,
            eta: 0.02,
            gamma: 0.0,
        },
    );
}

#[test]
fn problem_trait_jacobian_matches_the_active_parameter() {
    let params = Params::paper();
    let hb = HarmonicBalance::new(platform(&params), HarmonicLayout::FIRST).unwrap();
    let operating = Operating {
        omega: 0.4,
        ..hb.operating()
    };
    let lens = HbParameter::Eta.index();
    let at = |eta: f64| {
        let mut p = hb.parameters_of(&operating);
        p[lens] = eta;
        p
    };
    let u = Lcg(9).vector(hb.dim(), 0.2);
    let n = hb.dim();
    let mut jl = vec![0.0; n];
    Problem::parameter_derivative(&hb, &u, &at(0.02), lens, &mut jl);
    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
    hb.residual(&u, &at(0.02 + 1e-7), &mut rp);
    hb.residual(&u, &at(0.02 - 1e-7), &mut rm);
    for i in 0..n {
        assert!((jl[i] - (rp[i] - rm[i]) / 2e-7).abs() < 1e-8);
    }
}

/// A static load, cos Ωt, sin 2Ωt and cos 3Ωt, all scaled by η Ω²: ∂R/∂Ω holds 2ηΩ F and ∂R/∂η
/// Ω² F in every driven coefficient's rows, against central differences.
#[test]
fn hb_parameter_derivatives_hold_for_a_multi_harmonic_omega_power_forcing() {
    let mut rng = Lcg(11);
    let params = Params::paper();
    let mut system = platform(&params);
    let term = |coefficient, scale: f64| ForcingTerm {
        coefficient,
        per_eta: (0..6).map(|d| scale * (1.0 + d as f64)).collect(),
    };
    system.forcing = Forcing {
        terms: vec![
            term(Coefficient::Constant, 0.02),
            term(Coefficient::Cos(1), 0.1),
            term(Coefficient::Sin(2), -0.05),
            term(Coefficient::Cos(3), 0.03),
        ],
        omega_power: 2,
    };
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let hb = HarmonicBalance::new(system, layout).unwrap();
    let u = rng.vector(hb.dim(), 0.1);
    check_hb_jacobians(
        &hb,
        &u,
        &Operating {
            omega: 1.3,
            zeta: None,
            eta: 0.7,
            gamma: params.gamma(),
        },
    );
}
