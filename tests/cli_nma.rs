//! End-to-end: `qzs-cont nma`, the backbone of a nonlinear mode, against closed forms.
//!
//! - The conservative Duffing oscillator x'' + k₁x + k₃x³ = 0 (`--model strut --zeta 0`): at
//!   H = 1 its backbone is ω² = k₁ + ¾k₃a² with a the first-harmonic amplitude (the modal
//!   amplitude of a unit mass); at H = 15 it is the exact frequency π√(k₁ + k₃A²)/(2K(m)),
//!   m = k₃A²/(2(k₁ + k₃A²)), of the peak amplitude A = max|x| the document reports.
//! - A damped linear 2-mass chain of a model file: each mode's ω is its natural frequency and its
//!   modal damping ratio φᵀCφ/(2ω) (Rayleigh damping C = αM + βK: (α/ω + βω)/2), at every
//!   amplitude.
//! - Bad input: one-line errors naming the option, exit 2, no output file.

mod common;
use common::*;
use std::f64::consts::PI;

/// K(m) = π / (2 AGM(1, √(1 − m))), the complete elliptic integral of the first kind.
fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    // The AGM converges quadratically: 8 steps reach round-off for m ≤ ½.
    for _ in 0..8 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

fn points(doc: &serde_json::Value) -> &Vec<serde_json::Value> {
    doc["points"].as_array().expect("points")
}

const DUFFING: [&str; 8] = [
    "--model", "strut", "--zeta", "0", "--k1", "1", "--k3", "0.5",
];

#[test]
fn conservative_duffing_backbone_at_h1_is_the_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        &["nma", "--from", "0.01", "--to", "3"][..],
        &DUFFING,
        &["--out", "b.json"],
    ]
    .concat();
    let summary = ok_in(dir.path(), &args);
    assert!(summary.contains("stopped: end of the range"), "{summary}");
    let doc = json(&dir.path().join("b.json"));
    assert_eq!(doc["schema"], "qzs-cont/nonlinear-modes");
    assert_eq!(doc["phase_dof"], "x");
    assert!((f(&doc["linear"]["omega"]) - 1.0).abs() < 1e-14);
    let last = points(&doc).last().unwrap();
    assert!((f(&last["amplitude"]) - 3.0).abs() < 1e-12, "{last}");
    for p in points(&doc) {
        let a = f(&p["amplitude"]);
        let omega = f(&p["omega"]);
        let expected = (1.0 + 0.75 * 0.5 * a * a).sqrt();
        assert!(
            (omega - expected).abs() < 1e-12 * expected,
            "a = {a}: ω = {omega}, closed form {expected}"
        );
        assert!(f(&p["damping_ratio"]).abs() < 1e-14);
        assert!((f(&p["first_harmonic"][0]) - a).abs() < 1e-12 * a);
    }
}

#[test]
fn conservative_duffing_backbone_at_h15_is_the_exact_frequency_of_its_peak() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        &["nma", "--from", "0.01", "--to", "3", "--harmonics", "15"][..],
        &DUFFING,
        &["--out", "b.json"],
    ]
    .concat();
    ok_in(dir.path(), &args);
    let doc = json(&dir.path().join("b.json"));
    let mut worst = 0.0f64;
    for p in points(&doc) {
        let peak = f(&p["peak"][0]);
        let stiffness = 1.0 + 0.5 * peak * peak;
        let m = 0.5 * peak * peak / (2.0 * stiffness);
        let exact = PI * stiffness.sqrt() / (2.0 * elliptic_k(m));
        worst = worst.max((f(&p["omega"]) - exact).abs() / exact);
    }
    assert!(worst < 1e-8, "largest relative error in ω: {worst:e}");
}

#[test]
fn damped_linear_chain_has_its_modal_frequencies_and_rayleigh_damping_ratios() {
    let dir = tempfile::tempdir().unwrap();
    // M = diag(1, 2), K = [[3, −1], [−1, 1]]: 2ω⁴ − 7ω² + 2 = 0, ω² = (7 ± √33)/4;
    // C = 0.02 M + 0.01 K.
    std::fs::write(
        dir.path().join("chain.toml"),
        r#"name = "damped linear chain"
dofs = ["q1", "q2"]
mass = [[1.0, 0.0], [0.0, 2.0]]
stiffness = [[3.0, -1.0], [-1.0, 1.0]]
damping = { rayleigh = [0.02, 0.01] }
"#,
    )
    .unwrap();
    for (mode, sign) in [("1", -1.0), ("2", 1.0)] {
        let out = format!("m{mode}.json");
        ok_in(
            dir.path(),
            &[
                "nma",
                "--model-file",
                "chain.toml",
                "--mode",
                mode,
                "--from",
                "0.1",
                "--to",
                "10",
                "--out",
                &out,
            ],
        );
        let doc = json(&dir.path().join(&out));
        let omega = ((7.0 + sign * 33f64.sqrt()) / 4.0).sqrt();
        let ratio = 0.5 * (0.02 / omega + 0.01 * omega);
        assert!((f(&doc["linear"]["damping_ratio"]) - ratio).abs() < 1e-14);
        for p in points(&doc) {
            assert!(
                (f(&p["omega"]) - omega).abs() < 1e-12,
                "mode {mode}: ω = {} against {omega}",
                p["omega"]
            );
            assert!(
                (f(&p["damping_ratio"]) - ratio).abs() < 1e-12,
                "mode {mode}: D = {} against {ratio}",
                p["damping_ratio"]
            );
        }
    }
}

#[test]
fn a_friction_mode_starts_from_the_mode_with_the_sticking_dof_fixed() {
    // NLvib's example 05: masses [0.02, 1], springs [0, 40, 600], 5 tanh(q̇1/0.05) on q1. With q1
    // fixed the mode is q2 alone on k₁ + k₂ = 640: ω₀ = √640, φ = (0, 1). At small amplitude the
    // friction sticks and the backbone stays there.
    let dir = tempfile::tempdir().unwrap();
    let summary = ok_in(
        dir.path(),
        &[
            "nma",
            "--model-file",
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../data/models/nlvib/05_two_dof_tanh_friction_nm.toml"
            ),
            "--harmonics",
            "3",
            "--even",
            "--phase-dof",
            "q2",
            "--start-fixed",
            "q1",
            "--from",
            "0.01",
            "--to",
            "0.03",
            "--out",
            "b.json",
        ],
    );
    assert!(
        summary.contains(
            "linearised mode with q1 fixed: ω₀ = 25.298, damping ratio 0, shape q1 0, q2 1.0000"
        ),
        "{summary}"
    );
    let doc = json(&dir.path().join("b.json"));
    assert_eq!(doc["linear"]["fixed"], serde_json::json!(["q1"]));
    assert!((f(&doc["linear"]["omega"]) - 640f64.sqrt()).abs() < 1e-12);
    assert_eq!(doc["linear"]["shape"], serde_json::json!([0.0, 1.0]));
    for p in points(&doc) {
        let omega = f(&p["omega"]);
        assert!(
            (omega / 640f64.sqrt() - 1.0).abs() < 1e-4,
            "a = {}: ω = {omega}, the stuck mode's √640",
            p["amplitude"]
        );
    }
}

#[test]
fn the_plot_and_the_summary_come_back_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        &["nma", "--from", "0.1", "--to", "2"][..],
        &DUFFING,
        &["--plot", "b.svg", "--out", "b.json"],
    ]
    .concat();
    let printed = ok_in(dir.path(), &args);
    let svg = std::fs::read_to_string(dir.path().join("b.svg")).unwrap();
    for text in ["modal frequency ω", "modal damping ratio D", "linearised ω"] {
        assert!(svg.contains(text), "the plot has no {text:?}");
    }
    assert_eq!(ok_in(dir.path(), &["summary", "b.json"]), printed);
    ok_in(dir.path(), &["plot", "b.json", "--out", "again.svg"]);
    let again = std::fs::read_to_string(dir.path().join("again.svg")).unwrap();
    assert_eq!(
        again, svg,
        "`plot` redraws the backbone as `nma --plot` drew it"
    );
}

/// Runs `args`, asserts exit 2 with the one-line `message` on stderr, and no `out.json`.
fn refused(args: &[&str], message: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(dir.path(), &[args, &["--out", "out.json"]].concat());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(stderr.trim_end(), message, "{args:?}");
    assert!(!dir.path().join("out.json").exists());
}

#[test]
fn bad_input_is_refused_naming_the_option() {
    let duffing = |extra: &[&'static str]| -> Vec<&'static str> {
        [&["nma", "--from", "0.1", "--to", "2"][..], &DUFFING, extra].concat()
    };
    refused(
        &duffing(&["--mode", "2"]),
        "error: --mode: mode 2 does not exist; the system has modes 1 to 1",
    );
    refused(
        &duffing(&["--mode", "0"]),
        "error: --mode: 0 is not allowed; must be an integer >= 1",
    );
    refused(
        &duffing(&["--phase-dof", "y"]),
        "error: --phase-dof: unknown DOF 'y'; allowed: x",
    );
    refused(
        &duffing(&["--start-fixed", "y"]),
        "error: --start-fixed: unknown DOF 'y'; allowed: x",
    );
    refused(
        &duffing(&["--start-fixed", "x"]),
        "error: --start-fixed: every DOF is fixed; leave at least one free",
    );
    refused(
        &duffing(&["--harmonics", "26"]),
        "error: --harmonics: 26 is not allowed; must be an integer from 1 to 25",
    );
    refused(
        &[&["nma", "--from", "0", "--to", "2"][..], &DUFFING].concat(),
        "error: --from: 0 is not allowed; the modal amplitude must be finite and > 0",
    );
    refused(
        &[&["nma", "--from", "2", "--to", "2"][..], &DUFFING].concat(),
        "error: --from/--to: empty range: --from equals --to (2); give two different modal amplitudes",
    );
    refused(
        &["nma", "--model", "strut", "--k1", "0", "--from", "0.1", "--to", "2"],
        "error: --mode: mode 1 has no stiffness at rest (ω = 0); the modes start from a linearised frequency > 0",
    );
}

#[test]
fn a_forced_response_of_an_unforced_model_file_is_refused() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/models/nlvib/04_two_dof_cubic_nm.toml"
    );
    refused(
        &["trace", "--model-file", file, "--from", "0.5", "--to", "2"],
        "error: --model-file: the model file has no [forcing] and no [base]; `trace` computes a forced response and needs one (its nonlinear modes: `qzs-cont nma`)",
    );
}

#[test]
fn a_backbone_is_drawn_over_the_responses_of_its_model() {
    let dir = tempfile::tempdir().unwrap();
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/models/duffing.toml"
    );
    // x'' + 0.02x' + x + x³ = 0.05 cos Ωt and its backbone.
    let linear = ["--set", "stiffness.0.0=1"];
    let trace = [
        "trace",
        "--model-file",
        file,
        "--from",
        "0.5",
        "--to",
        "2",
        "--harmonics",
        "3",
    ];
    ok_in(
        dir.path(),
        &[&trace[..], &linear, &["--out", "frc.json"]].concat(),
    );
    let nma = [
        "nma",
        "--model-file",
        file,
        "--from",
        "0.01",
        "--to",
        "1",
        "--harmonics",
        "3",
    ];
    ok_in(
        dir.path(),
        &[&nma[..], &linear, &["--out", "b.json"]].concat(),
    );
    ok_in(
        dir.path(),
        &["plot", "frc.json", "b.json", "--out", "both.svg"],
    );
    let svg = std::fs::read_to_string(dir.path().join("both.svg")).unwrap();
    assert!(
        svg.contains("backbone of mode 1 (nma)"),
        "no backbone in the legend"
    );
    let two_dof = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/models/nlvib/04_two_dof_cubic_nm.toml"
    );
    let other = ["nma", "--model-file", two_dof, "--from", "0.1", "--to", "1"];
    ok_in(dir.path(), &[&other[..], &["--out", "q.json"]].concat());
    let out = run_in(
        dir.path(),
        &["plot", "frc.json", "q.json", "--out", "x.svg"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("the backbone's DOFs (q1, q2) are not the branches' (x)"));
    let out = run_in(
        dir.path(),
        &["plot", "frc.json", "b.json", "b.json", "--out", "x.svg"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(!dir.path().join("x.svg").exists());
}
