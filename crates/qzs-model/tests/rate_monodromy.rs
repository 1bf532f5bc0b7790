//! Floquet multipliers of model files with coupled and nonlinear damping, checked two ways:
//! - a linear 2-DOF chain whose damping matrix is not diagonal (the system's linear part, no rate
//!   law: Hill's by the size rule, and the monodromy at a tight target): the multipliers are
//!   exp(λT), λ the eigenvalues of [0 I; −M⁻¹K −M⁻¹C], closed form;
//! - a Duffing oscillator with nonlinear damping c₃x²ẋ: the multipliers of sampled balance orbits
//!   (H = 9, monodromy target 1e-10) equal those of the exact orbit to 1e-6, the eigenvalues of the
//!   shooting period map's Jacobian by central differences (no variational equations), and the
//!   trace's unstable counts agree with shooting's.

use continuation::{DenseLu, NewtonOptions, ResidualNorm};
use itertools::Itertools;
use nalgebra::{DMatrix, Matrix4};
use periodic::monodromy::Monodromy;
use periodic::provider::FloquetMethod;
use periodic::shooting::Shooting;
use qzs_model::model_file::ModelFile;
use qzs_model::response::document::Overrides;
use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use qzs_model::response::trace::{trace, Hooks, Traced};
use std::f64::consts::TAU;

/// A 2-DOF chain, M = I, K = [[2, −1], [−1, 1]], C = [[0.03, −0.01], [−0.01, 0.01]]
/// (data/models/two_dof.toml without its cubic spring), linear.
const CHAIN: &str = r#"
name = "linear chain, non-diagonal damping"
dofs = ["x1", "x2"]
mass = [[1.0, 0.0], [0.0, 1.0]]
damping = [[0.03, -0.01], [-0.01, 0.01]]
stiffness = [[2.0, -1.0], [-1.0, 1.0]]
[forcing]
cos = [0.1, 0.0]
"#;

/// x'' + 0.02x' + x + 0.5x³ + 0.05x²ẋ = 0.1 cos Ωt: hardening, with a fold pair near Ω ≈ 1.3.
const NONLINEAR_DAMPING: &str = r#"
name = "Duffing with nonlinear damping"
dofs = ["x"]
mass = [[1.0]]
damping = [[0.02]]
stiffness = [[1.0]]
[forcing]
cos = [0.1]
[[nonlinear]]
kind = "polynomial"
direction = [1.0]
coefficients = { 3 = 0.5 }
terms = [{ s = 2, rate = 1, coefficient = 0.05 }]
"#;

fn traced(text: &str, (from, to): (f64, f64), harmonics: usize) -> Traced {
    let model = ModelFile::from_toml_str(text, "test").unwrap();
    let request = TraceRequest {
        model: Model::File {
            model,
            source: "test".into(),
        },
        overrides: Overrides::default(),
        from,
        to,
        harmonics: Harmonics::Fixed(harmonics),
        even: false,
        kinematics: StrutKinematics::Small,
        stability: true,
        floquet: None,
        landings: qzs_model::stability::Landings::Integrate,
        linear_counterpart: false,
        time_domain_points: None,
        samples: None,
        settings: continuation::Settings::default(),
        vary: None,
    };
    trace(&request, Hooks::default()).unwrap()
}

/// |μ| sorted, then arguments, of a list of multipliers.
fn moduli(values: impl IntoIterator<Item = (f64, f64)>) -> Vec<f64> {
    let mut m: Vec<f64> = values.into_iter().map(|(re, im)| re.hypot(im)).collect();
    m.sort_by(f64::total_cmp);
    m
}

#[test]
fn non_diagonal_damping_multipliers_are_the_closed_form() {
    let traced = traced(CHAIN, (0.2, 2.0), 1);
    assert!(!traced.balance.depends_on_rate());
    assert_eq!(
        traced.document.provenance.floquet,
        Some(FloquetMethod::Hill),
        "a linear C is no rate law: the size rule picks Hill"
    );
    let a = Matrix4::new(
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0, //
        -2.0, 1.0, -0.03, 0.01, //
        1.0, -1.0, 0.01, -0.01,
    );
    let exponents = a.complex_eigenvalues();
    let tight = Monodromy::new(&traced.balance)
        .with_target(1e-10)
        .with_floor(1e-10);
    let branch = &traced.branch;
    let step = branch.points.len() / 9;
    for point in branch.points.iter().step_by(step.max(1)) {
        let t = TAU / point.lambda;
        let exact = moduli(exponents.iter().map(|l| {
            let m = (l.re * t).exp();
            (m * (l.im * t).cos(), m * (l.im * t).sin())
        }));
        // The trace's multipliers lie within their stated uncertainties τ (default target on
        // ln|μ|), and a tight target converges to the closed form.
        let floquet = point.floquet.as_ref().unwrap();
        let tau = floquet.tolerances.iter().fold(0.0, |m: f64, t| m.max(*t));
        let found = moduli(floquet.multipliers.iter().copied());
        let op = traced.balance.operating_at(point.lambda);
        let tight = moduli(tight.floquet(&point.x, &op).multipliers);
        for ((f, g), e) in found.iter().zip_eq(&tight).zip_eq(&exact) {
            let (error, tight_error) = ((f.ln() - e.ln()).abs(), (g.ln() - e.ln()).abs());
            assert!(
                error <= tau,
                "Ω = {}: ln|μ| error {error:e} > τ {tau:e}",
                point.lambda
            );
            assert!(
                tight_error < 1e-9,
                "Ω = {}: ln|μ| error {tight_error:e} at target 1e-10",
                point.lambda
            );
        }
        assert_eq!(floquet.unstable, 0);
    }
}

#[test]
fn nonlinear_damping_multipliers_equal_the_shooting_period_map() {
    let traced = traced(NONLINEAR_DAMPING, (0.5, 2.0), 9);
    let hb = &traced.balance;
    assert!(hb.depends_on_rate());
    let branch = &traced.branch;
    let folds = branch
        .special_points
        .iter()
        .filter(|s| s.kind == continuation::SpecialKind::Fold)
        .count();
    assert_eq!(folds, 2, "the hardening fold pair");
    let unstable = branch
        .points
        .iter()
        .filter(|p| p.stable == Some(false))
        .count();
    assert!(unstable > 0, "the middle branch is unstable");
    let monodromy = Monodromy::new(hb).with_target(1e-10).with_floor(1e-10);
    let options = NewtonOptions {
        max_iter: 12,
        residual_tol: 1e-11,
        step_tol: f64::INFINITY,
        divergence_factor: 10.0,
        divergence_floor: 0.0,
        stall: None,
        accept: None,
        evaluate_last: true,
        norm: ResidualNorm::Relative { floor: 1e-12 },
    };
    let shooting = Shooting::new(hb.system(), 4000);
    let step = branch.points.len() / 15;
    let mut compared = 0;
    for point in branch.points.iter().step_by(step.max(1)) {
        let omega = point.lambda;
        let (u, v) = hb.state_at(&point.x, omega, 0.0);
        let mut x0: Vec<f64> = u.into_iter().chain(v).collect();
        let mut lu = DenseLu::new(2);
        let report = shooting.converge(&mut x0, omega, &options, &mut lu);
        if report.status != continuation::IterStatus::Converged {
            continue;
        }
        let jacobian = lu.matrix_mut();
        let map = DMatrix::from_fn(2, 2, |r, c| jacobian[(r, c)] + f64::from(u8::from(r == c)));
        let exact = moduli(map.complex_eigenvalues().iter().map(|z| (z.re, z.im)));
        let found = moduli(
            monodromy
                .floquet(&point.x, &hb.operating_at(omega))
                .multipliers,
        );
        for (f, e) in found.iter().zip_eq(&exact) {
            assert!(
                (f - e).abs() < 1e-6 * e.max(1.0),
                "Ω = {omega}: |μ| {f} vs shooting {e}"
            );
        }
        let shooting_unstable = exact.iter().filter(|m| **m > 1.0 + 1e-6).count();
        assert_eq!(
            point.floquet.as_ref().unwrap().unstable,
            shooting_unstable,
            "Ω = {omega}"
        );
        compared += 1;
    }
    assert!(compared >= 12, "{compared} orbits compared");
}
