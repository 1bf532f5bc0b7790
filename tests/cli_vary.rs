//! End-to-end: `trace --vary KEY --omega W`, the response at a fixed Ω continued in another
//! parameter: the strut model's Ω-fold is a fold in F at the same point, a linear oscillator's
//! amplitude follows its closed form in the forcing scale and in ζ, the H = 1 Duffing F-folds are
//! the turning points of the closed-form amplitude equation, and bad inputs are refused.

mod common;
use common::*;
use std::path::Path;

/// The first-harmonic amplitude √(cos1² + sin1²) of DOF 0 of a point (state blocks cos1, sin1 first
/// with odd harmonics only).
fn amplitude(p: &serde_json::Value) -> f64 {
    f(&p["state"][0][0]).hypot(f(&p["state"][1][0]))
}

/// The strut model (k₁ = 0, ζ = 0.01, F = 0.05) at H = 9: its upper Ω-fold lies at Ω = 1.4757509…;
/// at that Ω, continued in F from 0.01 to 2, the low branch turns at F ≈ 1.42 and comes back
/// along the middle branch to a fold at F = 0.05, the F the Ω-trace ran at.
#[test]
fn the_omega_fold_of_the_strut_model_is_a_fold_in_f_at_f_0_05() {
    let dir = tempfile::tempdir().unwrap();
    let model = ["trace", "--model", "strut", "--k1", "0", "--harmonics", "9"];
    let omega_trace = ["--from", "0.5", "--to", "2", "--out", "omega.json"];
    ok_in(dir.path(), &[&model[..], &omega_trace].concat());
    let omega_fold = fold_values(&json(&dir.path().join("omega.json")), "omega")
        .into_iter()
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((omega_fold - 1.4757509).abs() < 1e-7, "{omega_fold}");

    let w = format!("{omega_fold:?}");
    let vary = [
        "--vary",
        "forcing.scale",
        "--omega",
        &w,
        "--from",
        "0.01",
        "--to",
        "2",
        "--out",
        "f.json",
        "--csv",
        "f.csv",
    ];
    let out = ok_in(dir.path(), &[&model[..], &vary].concat());
    assert!(
        out.contains("forcing.scale from 0.01 to 2 (up) at Ω = 1.4758"),
        "{out}"
    );
    assert!(out.contains("forcing.scale = 0.050000"), "{out}");
    let doc = json(&dir.path().join("f.json"));
    let c = &doc["provenance"]["continuation"];
    assert_eq!(c["parameter"], "forcing.scale");
    assert_eq!(f(&c["omega"]), omega_fold);
    let folds = fold_values(&doc, "parameter");
    assert_eq!(folds.len(), 2, "{folds:?}");
    assert!(
        (folds[0] - 1.42).abs() < 0.01,
        "the low branch's turn: {folds:?}"
    );
    let error = (folds[1] - 0.05).abs() / 0.05;
    assert!(
        error < 1e-6,
        "fold at F = {}: relative error {error:e}",
        folds[1]
    );
    // Every point at the fixed Ω, its F readable, stability labelled by the provider at F.
    let points = doc["branches"][0]["points"].as_array().unwrap();
    assert!(points.iter().all(|p| f(&p["omega"]) == omega_fold));
    assert_eq!(f(&points[0]["parameter"]), 0.01);
    assert_eq!(f(&points[points.len() - 1]["parameter"]), 2.0);
    // Between the two folds the middle branch is unstable, outside them stable.
    for p in points {
        let (at, stability) = (f(&p["parameter"]), p["stability"].as_str().unwrap());
        if at < 0.04 {
            assert_eq!(stability, "stable", "{p}");
        }
    }
    let unstable = points
        .iter()
        .filter(|p| p["stability"] == "unstable")
        .count();
    assert!(unstable > 10, "{unstable} unstable points");
    let csv = std::fs::read_to_string(dir.path().join("f.csv")).unwrap();
    assert!(csv.starts_with("branch,point,omega,forcing.scale,stability,T_x_dB"));
    assert!(
        csv.lines().nth(1).unwrap().contains(",0.01,stable,"),
        "{csv}"
    );
}

/// A linear oscillator x'' + c x' + x = F₀ cos Ωt (a model file without elements).
fn linear_model(dir: &Path, damping: f64) {
    let text = format!(
        "name = \"linear oscillator\"\ndofs = [\"x\"]\nmass = [[1.0]]\ndamping = [[{damping:?}]]\nstiffness = [[1.0]]\n\n[forcing]\ncos = [0.2]\n"
    );
    std::fs::write(dir.join("linear.toml"), text).unwrap();
}

/// The points of `linear.toml` in `dir` traced in `key` from `from` to `to` at Ω = 0.8 (more than
/// three).
fn linear_trace(dir: &Path, [key, from, to]: [&str; 3]) -> Vec<serde_json::Value> {
    let args = [
        "trace",
        "--model-file",
        "linear.toml",
        "--vary",
        key,
        "--omega",
        "0.8",
        "--from",
        from,
        "--to",
        to,
        "--out",
        "linear.json",
    ];
    ok_in(dir, &args);
    let doc = json(&dir.join("linear.json"));
    let points = doc["branches"][0]["points"].as_array().unwrap().clone();
    assert!(points.len() > 3, "{} points", points.len());
    points
}

/// Continued in the forcing scale η, the amplitude is η F₀ / √((1 − Ω²)² + (cΩ)²), exactly
/// proportional to η; continued in ζ (with c = 0), F₀ / √((1 − Ω²)² + (2ζΩ)²).
#[test]
fn a_linear_oscillator_follows_its_closed_form_in_the_scale_and_in_zeta() {
    let dir = tempfile::tempdir().unwrap();
    let omega: f64 = 0.8;
    linear_model(dir.path(), 0.05);
    let points = linear_trace(dir.path(), ["forcing.scale", "0.5", "3"]);
    let per_scale = 0.2 / ((1.0 - omega * omega).powi(2) + (0.05 * omega).powi(2)).sqrt();
    for p in &points {
        let a = amplitude(p) / f(&p["parameter"]);
        assert!((a / per_scale - 1.0).abs() < 1e-12, "{a} vs {per_scale}");
    }

    linear_model(dir.path(), 0.0);
    let points = linear_trace(dir.path(), ["zeta", "0.01", "0.5"]);
    for p in &points {
        let z = f(&p["parameter"]);
        let exact = 0.2 / ((1.0 - omega * omega).powi(2) + (2.0 * z * omega).powi(2)).sqrt();
        let a = amplitude(p);
        assert!((a / exact - 1.0).abs() < 1e-10, "ζ = {z}: {a} vs {exact}");
    }
    assert_eq!(f(&points[points.len() - 1]["parameter"]), 0.5);
}

/// The turning points in F of the H = 1 amplitude equation F² = G(y) = y[(d + qy)² + c²] (y = a²,
/// d = k₁ − Ω², q = ¾k₃, c = 2ζΩ): G′(y) = 3q²y² + 4dq y + d² + c² = 0 at
/// y = (−2d ± √(d² − 3c²)) / 3q, F = √G(y).
fn closed_form_f_folds(k1: f64, k3: f64, zeta: f64, omega: f64) -> [f64; 2] {
    let (d, q, c) = (k1 - omega * omega, 0.75 * k3, 2.0 * zeta * omega);
    let root = (d * d - 3.0 * c * c).sqrt();
    let g = |y: f64| (y * ((d + q * y).powi(2) + c * c)).sqrt();
    [
        g((-2.0 * d - root) / (3.0 * q)),
        g((-2.0 * d + root) / (3.0 * q)),
    ]
}

/// The H = 1 Duffing oscillator (k₁ = 1, k₃ = 1, ζ = 0.01) at Ω = 1.5, continued in F from 0.01 to
/// 1: the low branch turns at the local maximum of F, the middle branch at its local minimum.
#[test]
fn the_h1_duffing_f_folds_are_the_closed_form_turning_points() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "trace",
        "--model",
        "strut",
        "--k1",
        "1",
        "--vary",
        "forcing.scale",
        "--omega",
        "1.5",
        "--from",
        "0.01",
        "--to",
        "1",
        "--out",
        "d.json",
    ];
    ok_in(dir.path(), &args);
    let folds = fold_values(&json(&dir.path().join("d.json")), "parameter");
    let [high, low] = closed_form_f_folds(1.0, 1.0, 0.01, 1.5);
    assert_eq!(folds.len(), 2, "{folds:?}");
    for (found, exact) in folds.iter().zip([high, low]) {
        assert!(
            (found - exact).abs() < 1e-8,
            "F-fold {found} vs closed form {exact}"
        );
    }
}

/// Runs `args` in an empty directory with every output asked for, and checks the one-line error
/// naming `names`, the non-zero exit and that nothing was written.
fn rejects(args: &[&str], names: &str) {
    let dir = tempfile::tempdir().unwrap();
    let outs = ["--out", "o.json", "--csv", "o.csv", "--plot", "o.svg"];
    let out = run_in(dir.path(), &[args, &outs].concat());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert_ne!(out.status.code(), Some(101), "{args:?} panicked: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    assert!(stderr.starts_with("error:"), "{args:?}: {stderr}");
    assert!(
        stderr.contains(names),
        "{args:?}: `{names}` not in {stderr}"
    );
    assert!(out.stdout.is_empty(), "{args:?}: printed a summary");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "{args:?}"
    );
}

#[test]
fn bad_vary_inputs_are_refused_with_one_line() {
    let strut = ["trace", "--model", "strut", "--omega", "1.2"];
    let scale = [&strut[..], &["--vary", "forcing.scale"]].concat();
    let range = ["--from", "0.01", "--to", "1"];
    rejects(
        &[&strut[..], &["--vary", "eta"], &range].concat(),
        "--vary: unknown key \"eta\"; must be one of forcing.scale, zeta, gamma",
    );
    rejects(
        &[
            "trace", "--model", "strut", "--omega", "1.2", "--from", "0.1", "--to", "1",
        ],
        "--omega: acts only with --vary",
    );
    rejects(
        &[
            "trace", "--model", "strut", "--vary", "zeta", "--from", "0.1", "--to", "1",
        ],
        "--vary: needs --omega",
    );
    rejects(
        &[&scale[..], &["--from", "0", "--to", "1"]].concat(),
        "--from: forcing.scale = 0 is not allowed; with --vary forcing.scale it must be finite and > 0",
    );
    rejects(
        &[
            &strut[..],
            &["--vary", "zeta", "--from", "0.1", "--to", "-0.1"],
        ]
        .concat(),
        "--to: zeta = -0.1 is not allowed; with --vary zeta it must be finite and >= 0",
    );
    rejects(
        &[&strut[..], &["--vary", "gamma"], &range].concat(),
        "--vary: gamma only for a law with a γ",
    );
    rejects(
        &[
            "trace", "--model", "strut", "--vary", "zeta", "--omega", "0", "--from", "0.1", "--to",
            "1",
        ],
        "--omega: 0 is not allowed",
    );
    for (option, name) in [
        (&["--validate", "10"][..], "--validate"),
        (&["--landings", "integrate"], "--landings integrate"),
        (&["--harmonics", "auto"], "--harmonics auto"),
    ] {
        rejects(
            &[&scale[..], &range, option].concat(),
            &format!("{name}: only for a trace in Ω"),
        );
    }
    rejects(
        &[
            "trace",
            "--vary",
            "zeta",
            "--omega",
            "0.1",
            "--from",
            "0.01",
            "--to",
            "0.1",
            "--compare-linear",
        ],
        "--compare-linear: only for a trace in Ω",
    );
    rejects(
        &[
            "isolas", "--model", "strut", "--vary", "zeta", "--omega", "1", "--from", "0.01",
            "--to", "0.1",
        ],
        "--vary: only for trace",
    );
}

#[test]
fn an_html_page_is_refused_with_vary() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "trace", "--model", "strut", "--vary", "zeta", "--omega", "1", "--from", "0.01", "--to",
        "0.1", "--plot", "o.html",
    ];
    let out = run_in(dir.path(), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("--plot: an .html page plots over Ω only"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
