//! Model files (qzs_model::model_file): the balance of laws that depend on the rate (every element
//! kind among them), of elastic dry friction (NLvib's example 07) and of a coupled C with a full M against finite differences (∂R/∂U with the
//! ∂f/∂ṡ and C̄ blocks, ∂R/∂Ω with the rate and C̄ terms), the element laws and their slopes
//! against their definitions and finite differences, the default samples by the elements, modal damping against its modal form, a linear file with
//! a full M against the complex solve, JSON input with string keys, and the one-line errors.

mod common;

use common::{central_difference, relative_error, Lcg};
use continuation::Problem;
use nalgebra::DMatrix;
use periodic::balance::{faer_view, HarmonicBalance, HbParameter, Operating};
use periodic::layout::{Coefficient, HarmonicLayout};
use qzs_model::model_file::elements::{ElementLaw, MonotoneSpline};
use qzs_model::model_file::ModelFile;
use qzs_model::strut::{MagnetGeometry, MagnetStrut};

const HABIB: &str = include_str!("../../../data/models/habib_isola.toml");
const TWO_DOF: &str = include_str!("../../../data/models/two_dof.toml");
const NLVIB_07: &str = include_str!("../../../data/models/nlvib/07_multi_nonlinear_chain.toml");

/// Two DOFs with every element kind: a cubic spring, a rate term s ṡ² and tanh friction between the
/// masses, a magnet strut and a unilateral spring at x1, a table and a gap at x2, coupled
/// non-diagonal damping.
const EVERY_KIND: &str = r#"
name = "every kind"
dofs = ["x1", "x2"]
mass = [[1.0, 0.0], [0.0, 2.0]]
damping = [[0.05, -0.02], [-0.02, 0.04]]
stiffness = [[2.0, -1.0], [-1.0, 1.5]]
[forcing]
cos = [0.1, 0.05]
[[nonlinear]]
kind = "polynomial"
direction = [1.0, -1.0]
coefficients = { "3" = 0.5 }
terms = [{ s = 1, rate = 2, coefficient = 0.3 }]
[[nonlinear]]
kind = "magnet"
direction = [1.0, 0.0]
g = 1.0
h = 5.0
l = 2.0
[[nonlinear]]
kind = "table"
direction = [0.0, 1.0]
deflection = [-1.0, -0.5, 0.0, 0.5, 1.0]
force = [-2.0, -0.6, 0.0, 0.5, 2.5]
[[nonlinear]]
kind = "gap"
direction = [0.0, 1.0]
stiffness = 3.0
clearance = 0.2
smoothing = 0.05
[[nonlinear]]
kind = "unilateral_spring"
direction = [1.0, 0.0]
stiffness = 4.0
gap = 0.3
[[nonlinear]]
kind = "tanh_friction"
direction = [1.0, -1.0]
friction_limit_force = 0.2
eps = 0.5
"#;

fn check_balance_derivatives(
    hb: &HarmonicBalance<qzs_model::strut::StrutLaw>,
    u: &[f64],
    operating: &Operating,
) {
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
    for parameter in [HbParameter::Omega, HbParameter::Zeta, HbParameter::Eta] {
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

fn balance(text: &str, layout: HarmonicLayout) -> HarmonicBalance<qzs_model::strut::StrutLaw> {
    use qzs_model::response::request::Model;
    let model = Model::File {
        model: ModelFile::from_toml_str(text, "test").unwrap(),
        source: "test".into(),
    };
    HarmonicBalance::new(model.system(), layout).unwrap()
}

#[test]
fn model_file_balances_have_the_jacobians_of_finite_differences() {
    let full_mass = TWO_DOF.replace(
        "mass = [[1.0, 0.0], [0.0, 1.0]]",
        "mass = [[1.0, 0.3], [0.3, 2.0]]",
    );
    let mut rng = Lcg(11);
    let cases = [
        (
            HABIB,
            HarmonicLayout {
                max_harmonic: 3,
                odd_only: true,
            },
            0.6,
        ),
        (
            HABIB,
            HarmonicLayout {
                max_harmonic: 2,
                odd_only: false,
            },
            0.6,
        ),
        (
            TWO_DOF,
            HarmonicLayout {
                max_harmonic: 3,
                odd_only: true,
            },
            0.5,
        ),
        (
            EVERY_KIND,
            HarmonicLayout {
                max_harmonic: 3,
                odd_only: false,
            },
            0.4,
        ),
        (
            &full_mass,
            HarmonicLayout {
                max_harmonic: 2,
                odd_only: false,
            },
            0.5,
        ),
    ];
    for (text, layout, size) in cases {
        let hb = balance(text, layout);
        // The coupled C of the two-mass chain is its linear part, no rate-dependent law.
        assert_eq!(hb.depends_on_rate(), !text.contains("two-mass chain"));
        if text.contains("two-mass chain") {
            let linear = hb.system().linear.as_ref().unwrap();
            assert!(linear.damping[(0, 1)] != 0.0);
        }
        for omega in [0.7, 1.3] {
            let operating = hb.operating_at(omega);
            for _ in 0..3 {
                let u = rng.vector(hb.dim(), size);
                check_balance_derivatives(&hb, &u, &operating);
            }
        }
    }
}

/// NLvib's example 07 (two elastic dry friction elements, hysteretic, among cubic and unilateral
/// springs), and the same with tanh friction added (the rate-dependent balance, through which the
/// friction elements pass too): ∂R/∂U and ∂R/∂p are central differences at states where both
/// friction elements stick and slip.
#[test]
fn the_elastic_dry_friction_balance_has_the_jacobian_of_finite_differences() {
    let tanh = "[[nonlinear]]\nkind = \"tanh_friction\"\ndirection = [0.0, 1.0, -1.0]\nfriction_limit_force = 0.2\neps = 0.5\n";
    let with_rate = format!("{NLVIB_07}\n{tanh}");
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let mut rng = Lcg(7);
    for (text, rate) in [(NLVIB_07, false), (with_rate.as_str(), true)] {
        let hb = balance(text, layout);
        assert!(hb.is_hysteretic());
        assert_eq!(hb.depends_on_rate(), rate);
        for omega in [0.8, 1.6] {
            let operating = hb.operating_at(omega);
            for _ in 0..3 {
                let u = rng.vector(hb.dim(), 0.3);
                check_balance_derivatives(&hb, &u, &operating);
            }
        }
    }
}

/// The Habib model's residual at H = 1 and x = A cos θ is the closed form: R_cos = (1 − Ω²)A +
/// ¾k₃A³ − F, R_sin = −AΩ c(A²) with c(u) = c₁ + c₃u/4 + c₅u²/8 (the first harmonics of ẋ, x²ẋ and
/// x⁴ẋ; data/models/habib_isola.toml).
#[test]
fn the_rate_terms_balance_to_their_first_harmonic() {
    let layout = HarmonicLayout {
        max_harmonic: 1,
        odd_only: true,
    };
    let hb = balance(HABIB, layout);
    for (a, omega) in [(0.8, 1.1), (2.3, 0.7)] {
        let mut r = vec![0.0; 2];
        hb.evaluate(&[a, 0.0], &hb.operating_at(omega), Some(&mut r), None);
        let u = a * a;
        let c = 0.1 - 0.12 * u / 4.0 + 0.02 * u * u / 8.0;
        let cos = (1.0 - omega * omega) * a + 0.75 * 0.05 * a * u - 0.05;
        assert!((r[0] - cos).abs() < 1e-14, "{} vs {cos}", r[0]);
        assert!(
            (r[1] + a * omega * c).abs() < 1e-14,
            "{} vs {}",
            r[1],
            -a * omega * c
        );
    }
}

#[test]
fn element_laws_match_their_definitions() {
    // Polynomial in s and ṡ: value and both slopes.
    let law = ElementLaw::Polynomial(vec![(3, 0, 0.5), (1, 2, 0.3), (0, 1, 0.1)]);
    let (s, v) = (0.7, -1.3);
    let (f, fs, fv) = law.evaluate(s, v);
    assert!((f - (0.5 * s.powi(3) + 0.3 * s * v * v + 0.1 * v)).abs() < 1e-15);
    assert!((fs - (1.5 * s * s + 0.3 * v * v)).abs() < 1e-15);
    assert!((fv - (0.6 * s * v + 0.1)).abs() < 1e-15);
    assert!(law.depends_on_rate() && law.is_odd());
    assert_eq!(law.degree(), Some(3));
    let even = ElementLaw::Polynomial(vec![(2, 0, 1.0), (1, 0, 1.0)]);
    assert!(!even.depends_on_rate() && !even.is_odd());
    // The magnet is the strut's exact law.
    let strut = MagnetStrut::qzs(MagnetGeometry::PAPER);
    let magnet = ElementLaw::Magnet(strut);
    for x in [-2.0, 0.3, 1.7] {
        assert_eq!(
            magnet.evaluate(x, 5.0),
            (strut.force(x), strut.stiffness(x), 0.0)
        );
    }
    // The gap: zero at s = 0, slope k past the clearance, 0 well before it, slope = FD.
    let gap = ElementLaw::Gap {
        stiffness: 3.0,
        clearance: 0.2,
        smoothing: 0.01,
    };
    assert_eq!(gap.evaluate(0.0, 0.0).0, 0.0);
    assert!((gap.evaluate(1.0, 0.0).1 - 3.0).abs() < 1e-12);
    assert!(gap.evaluate(-1.0, 0.0).1 < 1e-12);
    assert!((gap.evaluate(1.0, 0.0).0 - 3.0 * (1.0 - 0.2)).abs() < 1e-3);
    for x in [0.1, 0.19, 0.2, 0.21, 0.5] {
        let h = 1e-7;
        let fd = (gap.evaluate(x + h, 0.0).0 - gap.evaluate(x - h, 0.0).0) / (2.0 * h);
        assert!((fd - gap.evaluate(x, 0.0).1).abs() < 1e-6, "gap at {x}");
    }
}

/// ∂f/∂s and ∂f/∂ṡ of `law` at (s, ṡ) against central differences of f.
fn assert_slopes_are_differences(law: &ElementLaw, s: f64, rate: f64) {
    let h = 1e-7;
    let (_, fs, fr) = law.evaluate(s, rate);
    let ds = (law.evaluate(s + h, rate).0 - law.evaluate(s - h, rate).0) / (2.0 * h);
    let dr = (law.evaluate(s, rate + h).0 - law.evaluate(s, rate - h).0) / (2.0 * h);
    assert!(
        (ds - fs).abs() < 1e-6,
        "{law:?} ∂f/∂s at ({s}, {rate}): {fs} vs {ds}"
    );
    assert!(
        (dr - fr).abs() < 1e-6,
        "{law:?} ∂f/∂ṡ at ({s}, {rate}): {fr} vs {dr}"
    );
}

#[test]
fn the_contact_and_friction_elements_are_nlvibs_laws_with_their_slopes() {
    // NLvib's unilateralSpring: k (s − g) [s − g ≥ 0], exact; its slope k past the gap, 0 before.
    let spring = ElementLaw::UnilateralSpring {
        stiffness: 100.0,
        gap: 1.0,
    };
    assert_eq!(spring.evaluate(1.25, 3.0), (25.0, 100.0, 0.0));
    assert_eq!(spring.evaluate(0.75, 3.0), (0.0, 0.0, 0.0));
    assert_eq!(spring.evaluate(-2.0, 0.0), (0.0, 0.0, 0.0));
    assert!(!spring.is_smooth() && !spring.is_odd() && !spring.depends_on_rate());
    for s in [-1.0, 0.5, 0.999, 1.001, 1.5, 3.0] {
        assert_slopes_are_differences(&spring, s, 0.2);
    }
    // NLvib's tanhDryFriction: μN tanh(ṡ/ε), odd, in the rate only.
    let friction = ElementLaw::TanhFriction {
        limit: 0.3,
        eps: 0.01,
    };
    let (f, fs, fr) = friction.evaluate(0.4, 0.005);
    assert!((f - 0.3 * 0.5f64.tanh()).abs() < 1e-15);
    assert_eq!(fs, 0.0);
    assert!((fr - 30.0 * (1.0 - 0.5f64.tanh().powi(2))).abs() < 1e-12);
    assert_eq!(
        friction.evaluate(0.0, -1.0).0,
        -friction.evaluate(0.0, 1.0).0
    );
    assert!(friction.is_smooth() && friction.is_odd() && friction.depends_on_rate());
    for rate in [-0.05, -0.003, 0.0, 0.002, 0.02, 1.0] {
        assert_slopes_are_differences(&friction, 0.7, rate);
    }
}

#[test]
fn the_default_samples_follow_the_elements() {
    use periodic::balance::ElementBalance;
    let with = |element: &str| {
        let text = TWO_DOF.replace("[[nonlinear]]", &format!("{element}\n[[nonlinear]]"));
        ModelFile::from_toml_str(&text, "f.toml")
            .unwrap()
            .system()
            .law
            .clone()
    };
    let spring = with("[[nonlinear]]\nkind = \"unilateral_spring\"\ndirection = [1.0, 0.0]\nstiffness = 100.0\ngap = 1.0");
    let friction = with("[[nonlinear]]\nkind = \"tanh_friction\"\ndirection = [1.0, -1.0]\nfriction_limit_force = 0.1\neps = 0.01");
    let layout = |h| HarmonicLayout {
        max_harmonic: h,
        odd_only: false,
    };
    // The kink: the power of two at or above 16(2H + 1), NLvib's N = 1024 at H = 21.
    assert_eq!(ElementBalance::default_samples(&spring, layout(21)), 1024);
    assert_eq!(ElementBalance::default_samples(&spring, layout(7)), 256);
    assert_eq!(ElementBalance::default_samples(&spring, layout(1)), 64);
    // Smooth but not a polynomial: 16H + 1.
    assert_eq!(ElementBalance::default_samples(&friction, layout(7)), 113);
}

#[test]
fn the_table_spline_interpolates_is_monotone_and_continuously_differentiable() {
    let x = vec![-1.0, -0.5, 0.0, 0.2, 1.0, 2.0];
    let y = vec![-2.0, -0.6, 0.0, 0.05, 2.5, 2.5];
    let spline = MonotoneSpline::new(x.clone(), y.clone());
    for (xi, yi) in x.iter().zip(&y) {
        assert!((spline.evaluate(*xi).0 - yi).abs() < 1e-15);
    }
    // Monotone data, monotone spline (no overshoot on the flat last interval either).
    let mut last = f64::NEG_INFINITY;
    for k in 0..=3000 {
        let s = -1.0 + 3.0 * k as f64 / 3000.0;
        let (value, slope) = spline.evaluate(s);
        assert!(
            value >= last - 1e-15 && slope >= -1e-15,
            "at {s}: {value} after {last}"
        );
        assert!(value <= 2.5 + 1e-15);
        last = value;
        let h = 1e-7;
        let fd = (spline.evaluate(s + h).0 - spline.evaluate(s - h).0) / (2.0 * h);
        if x.iter().all(|xi| (s - xi).abs() > 1e-6) {
            assert!((fd - slope).abs() < 1e-5, "slope at {s}: {slope} vs {fd}");
        }
    }
    // C¹ at the knots: the slopes from both sides agree.
    for xi in &x[1..x.len() - 1] {
        let (left, right) = (spline.evaluate(xi - 1e-12).1, spline.evaluate(xi + 1e-12).1);
        assert!((left - right).abs() < 1e-9, "at {xi}: {left} vs {right}");
    }
    // Linear beyond the table with the end slopes.
    let (v0, d0) = spline.evaluate(-1.0);
    assert!((spline.evaluate(-3.0).0 - (v0 - 2.0 * d0)).abs() < 1e-14);
}

#[test]
fn modal_damping_gives_the_modal_ratios() {
    let text = TWO_DOF.replace(
        "damping = [[0.03, -0.01], [-0.01, 0.01]]",
        "modal_damping = [0.02, 0.05]",
    );
    let file = ModelFile::from_toml_str(&text, "test").unwrap();
    // C rebuilt from the system (M = I): 2ζ_d on the diagonal plus C̄ = C of the linear part.
    let system = file.system();
    let mut c = DMatrix::<f64>::from_diagonal(&nalgebra::DVector::from_iterator(
        2,
        system.zeta.iter().map(|z| 2.0 * z),
    ));
    c += &system.linear.as_ref().unwrap().damping;
    // The modes of K = [[2, −1], [−1, 1]] (M = I), unit vectors: φᵀCφ = 2ζ_r ω_r, zero across.
    let k = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 1.0]);
    let eigen = nalgebra::SymmetricEigen::new(k);
    let mut modes: Vec<(f64, nalgebra::DVector<f64>)> = (0..2)
        .map(|j| {
            (
                eigen.eigenvalues[j],
                eigen.eigenvectors.column(j).into_owned(),
            )
        })
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (r, (lambda, phi)) in modes.iter().enumerate() {
        let modal = (phi.transpose() * &c * phi)[(0, 0)];
        let zeta = [0.02, 0.05][r];
        assert!(
            (modal - 2.0 * zeta * lambda.sqrt()).abs() < 1e-14,
            "mode {r}: {modal}"
        );
    }
    let cross = (modes[0].1.transpose() * &c * &modes[1].1)[(0, 0)];
    assert!(cross.abs() < 1e-14, "{cross}");
}

#[test]
fn json_with_string_keys_reads_like_the_toml() {
    let json = r#"{"name": "two-mass chain", "dofs": ["x1", "x2"],
        "mass": [[1.0, 0.0], [0.0, 1.0]], "damping": [[0.03, -0.01], [-0.01, 0.01]],
        "stiffness": [[2.0, -1.0], [-1.0, 1.0]], "forcing": {"cos": [0.1, 0.0]},
        "nonlinear": [{"kind": "polynomial", "direction": [1.0, -1.0], "coefficients": {"3": 0.5}}]}"#;
    let from_json = ModelFile::from_json_str(json, "python").unwrap();
    let from_toml = ModelFile::from_toml_str(TWO_DOF, "two_dof.toml").unwrap();
    assert_eq!(from_json.system(), from_toml.system());
    assert_eq!(from_json.dof_names(), ["x1", "x2"]);
    let bad = json.replace("\"3\": 0.5", "\"3\": \"half\"");
    let e = ModelFile::from_json_str(&bad, "python").unwrap_err();
    // An element is read whole (by its `kind`): the error names the element and the problem.
    assert_eq!(e.key, "nonlinear[0]", "{e}");
    assert!(e.message.contains("expected a number"), "{e}");
    let e = ModelFile::from_json_str("[1, 2]", "python").unwrap_err();
    assert!(e.to_string().starts_with("python: malformed JSON"), "{e}");
}

#[test]
fn errors_name_the_key_and_the_allowed_range() {
    let cases = [
        ("mass = [[1.0, 0.0], [0.0, 1.0]]", "mass = [[1.0, 0.2], [0.1, 1.0]]", "mass: not symmetric (entry [0][1] = 0.2, [1][0] = 0.1); must equal its transpose"),
        ("mass = [[1.0, 0.0], [0.0, 1.0]]", "mass = [[1.0, 0.0], [0.0, -1.0]]", "mass: not positive definite"),
        ("mass = [[1.0, 0.0], [0.0, 1.0]]", "mass = [[1.0, 2.0], [2.0, 1.0]]", "mass: not positive definite"),
        ("mass = [[1.0, 0.0], [0.0, 1.0]]", "mass = [[1.0, 0.0], [0.0, 1.0, 3.0]]", "mass[1]: 3 entries; must be 2 (square, one per DOF)"),
        ("direction = [1.0, -1.0]", "direction = [0.0, 0.0]", "nonlinear[0].direction: all zero; must be a nonzero vector"),
        ("cos = [0.1, 0.0]", "cos = [0.1]", "forcing.cos: 1 entries; must be 2, one per DOF"),
        ("coefficients = { 3 = 0.5 }", "coefficients = { 12 = 0.5 }", "nonlinear[0].coefficients: key \"12\" is not a power; must be a whole number 1..=9"),
        ("damping = [[0.03, -0.01], [-0.01, 0.01]]", "damping = [[0.01, -0.03], [-0.03, 0.01]]", "damping: not positive semidefinite (eigenvalue -2.000000e-2); negative damping is not allowed"),
        ("dofs = [\"x1\", \"x2\"]", "dofs = [\"x1\", \"x1\"]", "dofs[1]: \"x1\" appears twice; names must differ"),
    ];
    let spring = "[[nonlinear]]\nkind = \"unilateral_spring\"\ndirection = [1.0, 0.0]\nstiffness = 100.0\ngap = 1.0\n";
    let friction = "[[nonlinear]]\nkind = \"tanh_friction\"\ndirection = [1.0, -1.0]\nfriction_limit_force = 0.1\neps = 0.01\n";
    let jenkins = "[[nonlinear]]\nkind = \"elastic_dry_friction\"\ndirection = [1.0, 0.0]\nstiffness = 20.0\nfriction_limit_force = 1.0\n";
    let elements = [
        (
            jenkins,
            "stiffness = 20.0",
            "stiffness = -20.0",
            "nonlinear[0].stiffness: -20; must be > 0",
        ),
        (
            jenkins,
            "friction_limit_force = 1.0",
            "friction_limit_force = 0.0",
            "nonlinear[0].friction_limit_force: 0; must be > 0",
        ),
        (
            spring,
            "stiffness = 100.0",
            "stiffness = 0.0",
            "nonlinear[0].stiffness: 0; must be > 0",
        ),
        (
            spring,
            "gap = 1.0",
            "gap = nan",
            "nonlinear[0].gap: NaN is not allowed; must be finite",
        ),
        (
            spring,
            "direction = [1.0, 0.0]",
            "direction = [1.0]",
            "nonlinear[0].direction: 1 entries; must be 2, one per DOF",
        ),
        (
            friction,
            "friction_limit_force = 0.1",
            "friction_limit_force = -0.1",
            "nonlinear[0].friction_limit_force: -0.1; must be > 0",
        ),
        (
            friction,
            "eps = 0.01",
            "eps = 0.0",
            "nonlinear[0].eps: 0; must be > 0",
        ),
    ];
    let first = TWO_DOF.find("[[nonlinear]]").unwrap();
    let cases = cases
        .into_iter()
        .map(|(from, to, message)| (TWO_DOF.to_string(), from, to, message));
    let elements = elements.into_iter().map(|(element, from, to, message)| {
        let text = format!("{}{element}{}", &TWO_DOF[..first], &TWO_DOF[first..]);
        (text, from, to, message)
    });
    for (base, from, to, message) in cases.chain(elements) {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base, "{from}");
        let e = ModelFile::from_toml_str(&text, "two_dof.toml").unwrap_err();
        assert_eq!(e.to_string(), message);
    }
    let e = ModelFile::from_toml_str(
        &TWO_DOF.replace("[forcing]", "colour = 1\n[forcing]"),
        "f.toml",
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown field `colour`"), "{e}");
}

#[test]
fn a_table_or_gap_model_needs_the_even_harmonics() {
    use qzs_model::response::document::Overrides;
    use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
    let model = ModelFile::from_toml_str(EVERY_KIND, "every").unwrap();
    assert!(!model.is_odd());
    assert!(ModelFile::from_toml_str(HABIB, "habib").unwrap().is_odd());
    let request = |even| TraceRequest {
        model: Model::File {
            model: model.clone(),
            source: "every".into(),
        },
        overrides: Overrides {
            zeta: None,
            eta: None,
            linear: false,
            k1: None,
            k3: None,
            force: None,
            set: Vec::new(),
        },
        from: 0.5,
        to: 2.0,
        harmonics: Harmonics::Fixed(3),
        even,
        kinematics: StrutKinematics::Small,
        stability: false,
        floquet: None,
        landings: qzs_model::stability::Landings::Integrate,
        linear_counterpart: false,
        time_domain_points: None,
        samples: None,
        settings: continuation::Settings::default(),
        vary: None,
    };
    assert!(matches!(
        request(false).validate(),
        Err(qzs_model::response::error::ResponseError::NotOdd)
    ));
    assert!(request(true).validate().is_ok());
}

/// Three DOFs with a full M, a full C and K, and no element: a linear system, whose balance
/// (through the file, H = 3 with the even harmonics) is (K − Ω²M + iΩC)⁻¹F on the first harmonic
/// and zero elsewhere, to 1e-12.
#[test]
fn a_linear_file_with_a_full_mass_balances_to_the_complex_solve() {
    let text = r#"
name = "three coupled masses"
dofs = ["x1", "x2", "x3"]
mass = [[2.0, 0.5, 0.1], [0.5, 1.5, 0.3], [0.1, 0.3, 1.0]]
damping = [[0.06, -0.02, 0.01], [-0.02, 0.05, -0.015], [0.01, -0.015, 0.04]]
stiffness = [[3.0, -1.0, 0.2], [-1.0, 2.5, -0.8], [0.2, -0.8, 1.8]]
[forcing]
cos = [0.1, -0.05, 0.2]
"#;
    let matrix = |key: &str| {
        let spec: toml::Value = toml::from_str(text).unwrap();
        let rows = spec[key].as_array().unwrap();
        DMatrix::from_fn(3, 3, |r, c| rows[r][c].as_float().unwrap())
    };
    let (m, c, k) = (matrix("mass"), matrix("damping"), matrix("stiffness"));
    let force = [0.1, -0.05, 0.2];
    let layout = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let hb = balance(text, layout);
    assert_eq!(hb.system().elements(), 0);
    for omega in [0.3, 1.0, 1.4, 2.2] {
        let dynamic = DMatrix::from_fn(3, 3, |r, s| {
            nalgebra::Complex::new(k[(r, s)] - omega * omega * m[(r, s)], omega * c[(r, s)])
        });
        let load =
            nalgebra::DVector::from_iterator(3, force.map(|f| nalgebra::Complex::new(f, 0.0)));
        let exact = dynamic.lu().solve(&load).unwrap();
        let op = hb.operating_at(omega);
        let (x, _) = hb.solve_at(vec![0.0; hb.dim()], &op).unwrap();
        let scale = exact.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let cos = hb.block(&x, Coefficient::Cos(1)).unwrap();
        let sin = hb.block(&x, Coefficient::Sin(1)).unwrap();
        for d in 0..3 {
            assert!((cos[d] - exact[d].re).abs() < 1e-12 * scale, "Ω = {omega}");
            assert!((sin[d] + exact[d].im).abs() < 1e-12 * scale, "Ω = {omega}");
        }
        for coefficient in layout.coefficients() {
            if !matches!(coefficient, Coefficient::Cos(1) | Coefficient::Sin(1)) {
                let block = hb.block(&x, coefficient).unwrap();
                let largest = block.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
                assert!(
                    largest < 1e-12 * scale,
                    "Ω = {omega}, {coefficient:?}: {largest}"
                );
            }
        }
    }
}

const TWO_SPRINGS: &str = include_str!("../../../data/models/nlvib/06_two_springs_geometric.toml");

/// A full M for the two-DOF files.
fn with_full_mass(text: &str) -> String {
    let full = text.replace(
        "mass = [[1.0, 0.0], [0.0, 1.0]]",
        "mass = [[1.0, 0.3], [0.3, 2.0]]",
    );
    assert_ne!(full, text);
    full
}

/// Every harmonic 0..=H.
fn all_harmonics(max_harmonic: usize) -> HarmonicLayout {
    HarmonicLayout {
        max_harmonic,
        odd_only: false,
    }
}

#[test]
fn a_polynomial_stiffness_balances_with_the_jacobians_of_finite_differences() {
    // Example 06 as shipped, with a full M, and with a cubic spring along (1, −1) beside it.
    let spring = "[[nonlinear]]\nkind = \"polynomial\"\ndirection = [1.0, -1.0]\ncoefficients = { 3 = 0.7 }\n\n";
    let first = TWO_SPRINGS.find("[[nonlinear]]").unwrap();
    let beside = format!("{}{spring}{}", &TWO_SPRINGS[..first], &TWO_SPRINGS[first..]);
    let mut rng = Lcg(23);
    for text in [TWO_SPRINGS.to_string(), with_full_mass(TWO_SPRINGS), beside] {
        let hb = balance(&text, all_harmonics(3));
        assert!(hb.system().polynomial.is_some());
        // Degree 3 (of both): (3 + 1)H + 1.
        assert_eq!(hb.samples(), Some(13));
        for omega in [0.9, 1.2] {
            let operating = hb.operating_at(omega);
            for _ in 0..3 {
                let u = rng.vector(hb.dim(), 0.4);
                check_balance_derivatives(&hb, &u, &operating);
            }
        }
    }
}

/// c s³ along w = (1, −1) is the polynomial stiffness c w (u₁ − u₂)³: terms u₁³, u₁²u₂, u₁u₂², u₂³
/// with E rows c(1, −1)·(1, −3, 3, −1).
#[test]
fn a_polynomial_stiffness_of_a_cubic_spring_balances_as_the_polynomial_element() {
    let element =
        "[[nonlinear]]\nkind = \"polynomial\"\ndirection = [1.0, -1.0]\ncoefficients = { 3 = 0.5 }";
    let stiffness = "[[nonlinear]]\nkind = \"polynomial_stiffness\"\nexponents = [[3, 0], [2, 1], [1, 2], [0, 3]]\ncoefficients = [[0.5, -0.5], [-1.5, 1.5], [1.5, -1.5], [-0.5, 0.5]]";
    let mut rng = Lcg(5);
    for text in [TWO_DOF.to_string(), with_full_mass(TWO_DOF)] {
        assert!(text.contains(element));
        let ours = balance(&text.replace(element, stiffness), all_harmonics(5));
        let theirs = balance(&text, all_harmonics(5));
        assert!(ours.system().polynomial.is_some() && ours.system().elements() == 0);
        let n = ours.dim();
        for omega in [0.6, 1.4] {
            let operating = ours.operating_at(omega);
            for _ in 0..3 {
                let u = rng.vector(n, 0.8);
                let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
                let (mut ja, mut jb) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
                ours.evaluate(&u, &operating, Some(&mut a), Some(faer_view(&mut ja)));
                theirs.evaluate(&u, &operating, Some(&mut b), Some(faer_view(&mut jb)));
                let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let error = a
                    .iter()
                    .zip(&b)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                assert!(error < 1e-13 * scale, "residual {error:e} of {scale}");
                let jscale = jb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let jerror = (&ja - &jb).abs().max();
                assert!(jerror < 1e-13 * jscale, "Jacobian {jerror:e} of {jscale}");
            }
        }
    }
}

#[test]
fn polynomial_stiffness_keys_are_checked() {
    let model = ModelFile::from_toml_str(TWO_SPRINGS, "06.toml").unwrap();
    assert!(!model.is_odd());
    let cases = [
        (
            "[[2, 0], [1, 1]",
            "[[2, 0, 1], [1, 1]",
            "nonlinear[0].exponents[0]: 3 entries; must be 2, one per DOF",
        ),
        (
            "[[2, 0], [1, 1]",
            "[[2, -1], [1, 1]",
            "nonlinear[0].exponents[0][1]: -1 is not allowed; must be a whole number 0..=9",
        ),
        (
            "[[2, 0], [1, 1]",
            "[[2, 0.5], [1, 1]",
            "nonlinear[0].exponents[0][1]: 0.5 is not allowed; must be a whole number 0..=9",
        ),
        (
            "[[2, 0], [1, 1]",
            "[[0, 0], [1, 1]",
            "nonlinear[0].exponents[0]: total degree 0; must be 1..=9",
        ),
        (
            "[[2, 0], [1, 1]",
            "[[2, 0], [1, 1], [1, 0]",
            "nonlinear[0].coefficients: 7 rows; must be 8, one per row of exponents",
        ),
        (
            "[1.91535, 2.0]",
            "[1.91535, nan]",
            "nonlinear[0].coefficients[0][1]: NaN is not allowed; must be finite",
        ),
        (
            "[1.91535, 2.0]",
            "[1.91535]",
            "nonlinear[0].coefficients[0]: 1 entries; must be 2, one per DOF",
        ),
    ];
    for (from, to, message) in cases {
        let text = TWO_SPRINGS.replacen(from, to, 1);
        assert_ne!(text, TWO_SPRINGS, "{from}");
        let e = ModelFile::from_toml_str(&text, "06.toml").unwrap_err();
        assert_eq!(e.to_string(), message);
    }
}
