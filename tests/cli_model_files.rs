//! End-to-end: `--model-file` with the shipped models of data/models. duffing.toml
//! gives the folds of `--model strut`; hexapod.toml the built-in platform's special points and
//! folds to 1e-9; two_dof.toml's H = 1 folds solve a separately written H = 1 balance with a
//! singular Jacobian; Habib's nonlinear-damping isola is found by `isolas`, its folds solving the
//! first-order amplitude equation with ∂/∂A = 0. Bad model files get one-line errors, a non-zero
//! exit and no output.

mod common;
use common::*;
use std::path::{Path, PathBuf};

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/models")
        .join(name)
}

fn arg(p: &Path) -> String {
    p.display().to_string()
}

/// Every special point (type, Ω) of every branch of a document.
fn special_points(doc: &serde_json::Value) -> Vec<(String, f64)> {
    doc["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["special_points"].as_array().unwrap().iter())
        .map(|s| (s["type"].as_str().unwrap().to_string(), f(&s["omega"])))
        .collect()
}

fn assert_same_points(a: &[(String, f64)], b: &[(String, f64)], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for ((ta, wa), (tb, wb)) in a.iter().zip(b) {
        assert_eq!(ta, tb);
        assert!((wa - wb).abs() < tol, "{ta} at {wa} vs {wb}");
    }
}

#[test]
fn duffing_file_gives_the_strut_models_folds() {
    let dir = tempfile::tempdir().unwrap();
    let file = arg(&model("duffing.toml"));
    for h in ["1", "7"] {
        let range = ["--from", "0.2", "--to", "3", "--harmonics", h];
        ok_in(
            dir.path(),
            &[
                &["trace", "--model-file", &file][..],
                &range,
                &["--out", "f.json"],
            ]
            .concat(),
        );
        ok_in(
            dir.path(),
            &[
                &["trace", "--model", "strut"][..],
                &range,
                &["--out", "s.json"],
            ]
            .concat(),
        );
        let (file_doc, strut_doc) = (
            json(&dir.path().join("f.json")),
            json(&dir.path().join("s.json")),
        );
        let folds = fold_omegas(&file_doc);
        assert_eq!(folds.len(), 2, "H = {h}: {folds:?}");
        assert_same_points(
            &special_points(&file_doc),
            &special_points(&strut_doc),
            1e-12,
        );
        assert_eq!(file_doc["dofs"], serde_json::json!(["x"]));
        assert_eq!(
            file_doc["provenance"]["model_file"]["name"],
            "Duffing oscillator (the strut model)"
        );
        assert_eq!(file_doc["provenance"]["params_source"], file.as_str());
    }
}

#[test]
fn hexapod_file_gives_the_built_in_platforms_folds() {
    let dir = tempfile::tempdir().unwrap();
    let file = model("hexapod.toml");
    let range = ["--from", "0.05", "--to", "3"];
    ok_in(
        dir.path(),
        &[
            &["trace", "--model-file", &arg(&file)][..],
            &range,
            &["--out", "f.json"],
        ]
        .concat(),
    );
    ok_in(
        dir.path(),
        &[&["trace"][..], &range, &["--out", "b.json"]].concat(),
    );
    assert_same_points(
        &special_points(&json(&dir.path().join("f.json"))),
        &special_points(&json(&dir.path().join("b.json"))),
        1e-9,
    );
    // At ζ = 0.02 the platform has folds: the same file with C = 2ζM, written as JSON.
    let mut spec = qzs_model::model_file::ModelFile::from_path(&file)
        .unwrap()
        .spec()
        .clone();
    use qzs_model::model_file::spec::{DampingSpec, MatrixSpec};
    let (Some(DampingSpec::Matrix(MatrixSpec::Rows(damping))), MatrixSpec::Rows(mass)) =
        (spec.damping.as_mut(), &spec.mass)
    else {
        panic!("hexapod.toml gives its damping and mass matrices inline");
    };
    for (d, row) in damping.iter_mut().enumerate() {
        row[d] = 2.0 * 0.02 * mass[d][d];
    }
    let light = dir.path().join("light.json");
    std::fs::write(&light, serde_json::to_string(&spec).unwrap()).unwrap();
    ok_in(
        dir.path(),
        &[
            &["trace", "--model-file", &arg(&light)][..],
            &range,
            &["--out", "f2.json"],
        ]
        .concat(),
    );
    ok_in(
        dir.path(),
        &[
            &["trace", "--zeta", "0.02"][..],
            &range,
            &["--out", "b2.json"],
        ]
        .concat(),
    );
    let (file_doc, built_in) = (
        json(&dir.path().join("f2.json")),
        json(&dir.path().join("b2.json")),
    );
    assert_eq!(
        fold_omegas(&file_doc).len(),
        4,
        "{:?}",
        fold_omegas(&file_doc)
    );
    assert_same_points(&special_points(&file_doc), &special_points(&built_in), 1e-9);
    assert_eq!(file_doc["dofs"], built_in["dofs"]);
}

/// The H = 1 balance of two_dof.toml written out: x = a cos Ωt + b sin Ωt (a, b ∈ R²), the
/// element s = w·x with f = γs³, w = (1, −1), whose first harmonic is ¾γ(A² + B²)(A, B):
/// R = [(K − Ω²M)a + ΩCb + w f_c − F; (K − Ω²M)b − ΩCa + w f_s], and its Jacobian ∂R/∂(a, b).
struct TwoDof;

impl TwoDof {
    const K: [[f64; 2]; 2] = [[2.0, -1.0], [-1.0, 1.0]];
    const C: [[f64; 2]; 2] = [[0.03, -0.01], [-0.01, 0.01]];
    const W: [f64; 2] = [1.0, -1.0];
    const GAMMA: f64 = 0.5;
    const F: [f64; 2] = [0.1, 0.0];

    /// (R, ∂R/∂x) at x = (a₁, a₂, b₁, b₂), Ω.
    fn residual(x: &[f64; 4], omega: f64) -> ([f64; 4], [[f64; 4]; 4]) {
        let (a, b) = ([x[0], x[1]], [x[2], x[3]]);
        let w = Self::W;
        let (sa, sb) = (w[0] * a[0] + w[1] * a[1], w[0] * b[0] + w[1] * b[1]);
        let q = 0.75 * Self::GAMMA;
        let r2 = sa * sa + sb * sb;
        let (fc, fs) = (q * sa * r2, q * sb * r2);
        let (pcc, pcs, pss) = (
            q * (3.0 * sa * sa + sb * sb),
            q * 2.0 * sa * sb,
            q * (sa * sa + 3.0 * sb * sb),
        );
        let mut r = [0.0; 4];
        let mut j = [[0.0; 4]; 4];
        for d in 0..2 {
            r[d] = -Self::F[d] + w[d] * fc;
            r[2 + d] = w[d] * fs;
            for e in 0..2 {
                let kd = Self::K[d][e] - if d == e { omega * omega } else { 0.0 };
                let c = omega * Self::C[d][e];
                r[d] += kd * a[e] + c * b[e];
                r[2 + d] += kd * b[e] - c * a[e];
                let ww = w[d] * w[e];
                j[d][e] = kd + ww * pcc;
                j[d][2 + e] = c + ww * pcs;
                j[2 + d][e] = -c + ww * pcs;
                j[2 + d][2 + e] = kd + ww * pss;
            }
        }
        (r, j)
    }
}

/// det of a square matrix by Gaussian elimination with partial pivoting.
fn det<const N: usize>(mut m: [[f64; N]; N]) -> f64 {
    let mut det = 1.0;
    for c in 0..N {
        let p = (c..N)
            .max_by(|x, y| m[*x][c].abs().total_cmp(&m[*y][c].abs()))
            .unwrap();
        if m[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            m.swap(p, c);
            det = -det;
        }
        det *= m[c][c];
        for r in c + 1..N {
            let factor = m[r][c] / m[c][c];
            let pivot = m[c];
            for (x, p) in m[r].iter_mut().zip(pivot).skip(c) {
                *x -= factor * p;
            }
        }
    }
    det
}

/// Solves m y = v (Gaussian elimination, partial pivoting).
fn solve<const N: usize>(mut m: [[f64; N]; N], mut v: [f64; N]) -> [f64; N] {
    for c in 0..N {
        let p = (c..N)
            .max_by(|x, y| m[*x][c].abs().total_cmp(&m[*y][c].abs()))
            .unwrap();
        m.swap(p, c);
        v.swap(p, c);
        for r in c + 1..N {
            let factor = m[r][c] / m[c][c];
            let pivot = m[c];
            for (x, p) in m[r].iter_mut().zip(pivot).skip(c) {
                *x -= factor * p;
            }
            v[r] -= factor * v[c];
        }
    }
    let mut y = [0.0; N];
    for r in (0..N).rev() {
        let s: f64 = (r + 1..N).map(|k| m[r][k] * y[k]).sum();
        y[r] = (v[r] - s) / m[r][r];
    }
    y
}

/// Newton on G(z) = 0 for z ∈ R^N with a central-difference Jacobian (step 1e-7 relative), from
/// `z`, until the update is below 1e-13 relative (at most 50 steps); the Jacobian's accuracy only
/// sets the rate, the root is G's.
fn newton<const N: usize>(g: impl Fn(&[f64; N]) -> [f64; N], mut z: [f64; N]) -> [f64; N] {
    for _ in 0..50 {
        let value = g(&z);
        let mut jac = [[0.0; N]; N];
        for k in 0..N {
            let h = 1e-7 * z[k].abs().max(1e-3);
            let (mut up, mut down) = (z, z);
            up[k] += h;
            down[k] -= h;
            let (gu, gd) = (g(&up), g(&down));
            for r in 0..N {
                jac[r][k] = (gu[r] - gd[r]) / (2.0 * h);
            }
        }
        let step = solve(jac, value);
        let mut largest: f64 = 0.0;
        for k in 0..N {
            z[k] -= step[k];
            largest = largest.max(step[k].abs() / z[k].abs().max(1e-3));
        }
        if largest < 1e-13 {
            return z;
        }
    }
    panic!("Newton did not converge from {z:?}");
}

#[test]
fn two_dof_first_harmonic_folds_solve_the_balance_with_a_singular_jacobian() {
    let dir = tempfile::tempdir().unwrap();
    ok_in(
        dir.path(),
        &[
            "trace",
            "--model-file",
            &arg(&model("two_dof.toml")),
            "--from",
            "0.2",
            "--to",
            "3",
            "--harmonics",
            "1",
            "--no-stability",
            "--out",
            "t.json",
        ],
    );
    let doc = json(&dir.path().join("t.json"));
    assert_eq!(doc["dofs"], serde_json::json!(["x1", "x2"]));
    let folds: Vec<&serde_json::Value> = doc["branches"][0]["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["type"] == "fold")
        .collect();
    assert_eq!(folds.len(), 4, "two folds at each of the two resonances");
    for fold in folds {
        let state = &fold["state"];
        let omega = f(&fold["omega"]);
        let start = [
            f(&state[0][0]),
            f(&state[0][1]),
            f(&state[1][0]),
            f(&state[1][1]),
            omega,
        ];
        // G = (R, det ∂R/∂x / det(K)²): a fold of the H = 1 balance.
        let extended = |z: &[f64; 5]| {
            let (r, j) = TwoDof::residual(&[z[0], z[1], z[2], z[3]], z[4]);
            [r[0], r[1], r[2], r[3], det(j)]
        };
        let root = newton(extended, start);
        assert!(
            (root[4] - omega).abs() < 1e-9,
            "fold at Ω = {omega} vs the independent H = 1 fold {}",
            root[4]
        );
        for k in 0..4 {
            assert!(
                (root[k] - start[k]).abs() < 1e-7,
                "state {k}: {root:?} vs {start:?}"
            );
        }
    }
}

/// ẍ + (c₁ + c₃x² + c₅x⁴)ẋ + k₁x + k₃x³ = F cos Ωt at first order (data/models/habib_isola.toml):
/// G(A, Ω) = u[(k₁ − Ω² + ¾k₃u)² + Ω²c(u)²] − F², u = A², c(u) = c₁ + c₃u/4 + c₅u²/8.
fn habib(a: f64, omega: f64) -> f64 {
    let (k1, k3, c1, c3, c5, force) = (1.0, 0.05, 0.1, -0.12, 0.02, 0.05);
    let u = a * a;
    let kappa = k1 - omega * omega + 0.75 * k3 * u;
    let c = c1 + c3 * u / 4.0 + c5 * u * u / 8.0;
    u * (kappa * kappa + (omega * c).powi(2)) - force * force
}

#[test]
fn habibs_isola_is_found_from_its_model_file() {
    // Independently of the tool: three first-order amplitudes at Ω = 1.1 (sign changes of G).
    let roots = (1..10000)
        .filter(|k| {
            let (a0, a1) = (*k as f64 * 1e-3, (*k + 1) as f64 * 1e-3);
            habib(a0, 1.1).signum() != habib(a1, 1.1).signum()
        })
        .count();
    assert_eq!(roots, 3);

    let dir = tempfile::tempdir().unwrap();
    let out = ok_in(
        dir.path(),
        &[
            "isolas",
            "--model-file",
            &arg(&model("habib_isola.toml")),
            "--from",
            "0.5",
            "--to",
            "2",
            "--harmonics",
            "1",
            "--no-stability",
            "--out",
            "i.json",
        ],
    );
    assert!(out.contains("1 found"), "{out}");
    let doc = json(&dir.path().join("i.json"));
    let isolas: Vec<&serde_json::Value> = doc["branches"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["kind"] == "isola")
        .collect();
    assert_eq!(isolas.len(), 1);
    assert!(fold_omegas(&doc).is_empty(), "the main branch has no fold");
    let folds: Vec<&serde_json::Value> = isolas[0]["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["type"] == "fold")
        .collect();
    assert_eq!(folds.len(), 2, "the isola's two ends");
    let mut span = Vec::new();
    for fold in folds {
        let omega = f(&fold["omega"]);
        let (a, b) = (f(&fold["state"][0][0]), f(&fold["state"][1][0]));
        // The fold of the amplitude equation: G = 0 and ∂G/∂A = 0.
        let fold_equations = |z: &[f64; 2]| {
            let h = 1e-6 * z[0];
            [
                habib(z[0], z[1]),
                (habib(z[0] + h, z[1]) - habib(z[0] - h, z[1])) / (2.0 * h),
            ]
        };
        let root = newton(fold_equations, [a.hypot(b), omega]);
        assert!(
            (root[1] - omega).abs() < 1e-7,
            "isola end at Ω = {omega} vs the amplitude equation's fold {}",
            root[1]
        );
        span.push(omega);
    }
    span.sort_by(f64::total_cmp);
    assert!(span[0] < 1.1 && span[1] > 1.1, "{span:?}");
    // Every point of the isola solves the amplitude equation (H = 1 is exact for it).
    for p in isolas[0]["points"].as_array().unwrap() {
        let (a, b) = (f(&p["state"][0][0]), f(&p["state"][1][0]));
        let g = habib(a.hypot(b), f(&p["omega"]));
        assert!(g.abs() < 1e-9 * 0.05 * 0.05, "G = {g} at {p}");
    }
}

/// Writes `text` as a model file in a fresh directory and checks `trace` rejects it with one
/// line naming `names`, a non-zero exit and no output file.
fn rejects(text: &str, names: &str) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out = run_in(
        dir.path(),
        &[
            "trace",
            "--model-file",
            "bad.toml",
            "--from",
            "0.5",
            "--to",
            "2",
            "--out",
            "o.json",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{text} should fail");
    assert_ne!(out.status.code(), Some(101), "panicked: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(stderr.starts_with("error: --model-file"), "{stderr}");
    assert!(stderr.contains(names), "does not name `{names}`: {stderr}");
    assert!(!dir.path().join("o.json").exists());
}

const GOOD: &str = r#"name = "chain"
dofs = ["x1", "x2"]
mass = [[1.0, 0.0], [0.0, 1.0]]
damping = [[0.03, -0.01], [-0.01, 0.01]]
stiffness = [[2.0, -1.0], [-1.0, 1.0]]
[forcing]
cos = [0.1, 0.0]
[[nonlinear]]
kind = "polynomial"
direction = [1.0, -1.0]
coefficients = { 3 = 0.5 }
"#;

#[test]
fn bad_model_files_get_one_line_errors_naming_the_key() {
    let cases = [
        (
            GOOD.replace("mass = [[1.0, 0.0], [0.0, 1.0]]", "mass = [[1.0, 0.0]]"),
            "mass: 1 rows; must be 2",
        ),
        (
            GOOD.replace(
                "mass = [[1.0, 0.0], [0.0, 1.0]]",
                "mass = [[1.0, 0.2], [0.1, 1.0]]",
            ),
            "mass: not symmetric (entry [0][1] = 0.2, [1][0] = 0.1)",
        ),
        (
            GOOD.replace(
                "mass = [[1.0, 0.0], [0.0, 1.0]]",
                "mass = [[1.0, 0.0], [0.0, 0.0]]",
            ),
            "mass: not positive definite",
        ),
        (
            GOOD.replace("direction = [1.0, -1.0]", "direction = [1.0]"),
            "nonlinear[0].direction: 1 entries; must be 2",
        ),
        (
            GOOD.replace("kind = \"polynomial\"", "kind = \"spring\""),
            "unknown variant `spring`",
        ),
        (
            GOOD.replace(
                "damping = [[0.03, -0.01], [-0.01, 0.01]]",
                "damping = [[-0.03, 0.0], [0.0, 0.01]]",
            ),
            "damping: not positive semidefinite",
        ),
        (
            GOOD.replace("coefficients = { 3 = 0.5 }", "coefficients = { x = 0.5 }"),
            "nonlinear[0].coefficients: key \"x\" is not a power",
        ),
        (
            GOOD.replace("[forcing]", "masses = 1\n[forcing]"),
            "unknown field `masses`",
        ),
        (
            GOOD.replace("cos = [0.1, 0.0]", "cos = [0.1, 0.0"),
            "bad.toml: line",
        ),
        (
            GOOD.replace(
                "damping = [[0.03, -0.01], [-0.01, 0.01]]",
                "damping = [[0.03, -0.01], [-0.01, 0.01]]\nmodal_damping = [0.01, 0.01]",
            ),
            "damping, modal_damping: both given",
        ),
        (
            GOOD.replace(
                "damping = [[0.03, -0.01], [-0.01, 0.01]]",
                "damping = { rayleigh = [0.01] }",
            ),
            "damping: must be a matrix (one row of n numbers per DOF), { file = \"C.npy\" } (.npy or .mtx) or { rayleigh = [α, β] }",
        ),
        (
            GOOD.replace(
                "damping = [[0.03, -0.01], [-0.01, 0.01]]",
                "damping = { rayleigh = [0.01, 0.002], alpha = 1 }",
            ),
            "damping: must be a matrix",
        ),
        (
            GOOD.replace(
                "damping = [[0.03, -0.01], [-0.01, 0.01]]",
                "damping = { rayleigh = [-0.01, 0.002] }",
            ),
            "damping.rayleigh[0]: -0.01; must be >= 0",
        ),
    ];
    for (text, names) in &cases {
        rejects(text, names);
    }
}

#[test]
fn built_in_model_options_are_refused_with_a_model_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = arg(&model("duffing.toml"));
    for (option, value) in [
        ("--zeta", "0.1"),
        ("--k3", "2"),
        ("--eta", "0.1"),
        ("--params", "x.json"),
    ] {
        let out = run_in(
            dir.path(),
            &[
                "trace",
                "--model-file",
                &file,
                "--from",
                "0.5",
                "--to",
                "2",
                option,
                value,
                "--out",
                "o.json",
            ],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        assert!(stderr.starts_with(&format!("error: {option}")), "{stderr}");
        assert!(stderr.contains("not with --model-file"), "{stderr}");
        assert!(!dir.path().join("o.json").exists());
    }
}

/// two_dof.toml forces x1 only: its time-domain sweeps refer x2 to the largest forcing (as the
/// balance's T), so both run and every T is finite; and the trace's predicted jumps land.
#[test]
fn a_model_with_an_unforced_dof_sweeps_and_lands() {
    let dir = tempfile::tempdir().unwrap();
    let file = arg(&model("two_dof.toml"));
    ok_in(
        dir.path(),
        &[
            "sweep",
            "--model-file",
            &file,
            "--from",
            "1.5",
            "--to",
            "2.5",
            "--points",
            "6",
            "--out",
            "s.json",
        ],
    );
    let doc = json(&dir.path().join("s.json"));
    let sweeps = doc["time_domain"]["sweeps"].as_array().unwrap();
    assert_eq!(sweeps.len(), 2);
    for point in sweeps.iter().flat_map(|s| s["points"].as_array().unwrap()) {
        for key in ["fundamental_db", "t_ns_db"] {
            let values = point[key].as_array().unwrap();
            assert_eq!(values.len(), 2);
            assert!(
                values
                    .iter()
                    .all(|v| v.as_f64().is_some_and(f64::is_finite)),
                "{point}"
            );
        }
    }
    ok_in(
        dir.path(),
        &[
            "trace",
            "--model-file",
            &file,
            "--from",
            "1.5",
            "--to",
            "2.5",
            "--harmonics",
            "1",
            "--landings",
            "integrate",
            "--out",
            "t.json",
        ],
    );
    let doc = json(&dir.path().join("t.json"));
    let jumps = doc["predicted_jumps"].as_array().unwrap();
    assert!(!jumps.is_empty());
    for jump in jumps {
        // The integration past the exit ran (it failed on the unforced DOF before).
        assert!(jump["settled"].is_object(), "{jump}");
    }
}

/// two_dof.toml with its forcing line replaced by `cos = [..]`, written to `dir/name`.
fn two_dof_forced(dir: &Path, name: &str, cos: &str) -> String {
    let text = std::fs::read_to_string(model("two_dof.toml")).unwrap();
    assert!(
        text.contains("cos = [0.1, 0.0]"),
        "the forcing line of {text}"
    );
    let forced = text.replace("cos = [0.1, 0.0]", &format!("cos = {cos}"));
    std::fs::write(dir.join(name), forced).unwrap();
    name.to_string()
}

/// Every per-DOF array `key` of every point and special point of every branch.
fn per_dof<'a>(doc: &'a serde_json::Value, key: &'a str) -> Vec<&'a serde_json::Value> {
    doc["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| {
            let points = b["points"].as_array().unwrap().iter();
            points.chain(b["special_points"].as_array().unwrap().iter())
        })
        .map(|p| &p[key])
        .collect()
}

/// Asserts that `t_db`, `amplitude` and `peak` hold a finite number for each of `n` DOFs at every
/// point and special point, and that the summary's amplitude rows hold numbers for every DOF.
fn assert_finite_outputs(doc: &serde_json::Value, out: &str, n: usize) {
    for key in ["t_db", "amplitude", "peak"] {
        for values in per_dof(doc, key) {
            let values = values
                .as_array()
                .unwrap_or_else(|| panic!("{key}: {values}"));
            assert_eq!(values.len(), n, "{key}");
            assert!(
                values
                    .iter()
                    .all(|v| v.as_f64().is_some_and(f64::is_finite)),
                "{key}: {values:?}"
            );
        }
    }
    let header = out
        .lines()
        .position(|l| l.starts_with("DOF   peak amplitude"))
        .unwrap_or_else(|| panic!("amplitude table in {out}"));
    for row in out.lines().skip(header + 1).take(n) {
        let numbers: Vec<f64> = row
            .split_whitespace()
            .skip(1)
            .map(|w| w.trim_end_matches('*').parse().unwrap_or(f64::NAN))
            .collect();
        assert!(
            numbers.len() == 4 && numbers.iter().all(|v| v.is_finite() && *v > 0.0),
            "{row}"
        );
    }
}

/// The two-mass chain forced with cos = [−0.1, 0] is the chain forced with [0.1, 0] with the
/// state negated (the elements are odd: every residual and Newton step negates), so the points,
/// the amplitudes (first harmonic and peak of |u|, to 1e-12) and T agree, and every output is
/// finite for both DOFs. At H = 3 the peak of |u| is checked against the series evaluated at
/// 20001 phases.
#[test]
fn negative_forcing_gives_the_same_amplitudes_and_the_negated_state() {
    let dir = tempfile::tempdir().unwrap();
    let run = |cos: &str, name: &str| {
        let file = two_dof_forced(dir.path(), &format!("{name}.toml"), cos);
        let out = ok_in(
            dir.path(),
            &[
                "trace",
                "--model-file",
                &file,
                "--from",
                "0.2",
                "--to",
                "3",
                "--harmonics",
                "3",
                "--out",
                &format!("{name}.json"),
            ],
        );
        (json(&dir.path().join(format!("{name}.json"))), out)
    };
    let (plus, plus_out) = run("[0.1, 0.0]", "plus");
    let (minus, minus_out) = run("[-0.1, 0.0]", "minus");
    assert_finite_outputs(&plus, &plus_out, 2);
    assert_finite_outputs(&minus, &minus_out, 2);
    let close = |a: &serde_json::Value, b: &serde_json::Value, sign: f64, what: &str| {
        let (a, b) = (f(a), f(b));
        assert!(
            (a - sign * b).abs() <= 1e-12 * a.abs().max(1.0),
            "{what}: {a} vs {b}"
        );
    };
    let (p, m) = (&plus["branches"][0], &minus["branches"][0]);
    let (pp, mp) = (
        p["points"].as_array().unwrap(),
        m["points"].as_array().unwrap(),
    );
    assert_eq!(pp.len(), mp.len());
    for (a, b) in pp.iter().zip(mp) {
        close(&a["omega"], &b["omega"], 1.0, "omega");
        for d in 0..2 {
            close(&a["amplitude"][d], &b["amplitude"][d], 1.0, "amplitude");
            close(&a["peak"][d], &b["peak"][d], 1.0, "peak");
            close(&a["t_db"][d], &b["t_db"][d], 1.0, "t_db");
            for (ca, cb) in a["state"]
                .as_array()
                .unwrap()
                .iter()
                .zip(b["state"].as_array().unwrap())
            {
                close(&ca[d], &cb[d], -1.0, "state");
            }
        }
    }
    // max|u| over the period, from the cos1 sin1 cos3 sin3 blocks, by dense evaluation.
    for point in pp.iter().step_by(25) {
        let s = |j: usize, d: usize| f(&point["state"][j][d]);
        for d in 0..2 {
            let dense = (0..=20_000)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / 20_000.0;
                    (s(0, d) * t.cos()
                        + s(1, d) * t.sin()
                        + s(2, d) * (3.0 * t).cos()
                        + s(3, d) * (3.0 * t).sin())
                    .abs()
                })
                .fold(0.0, f64::max);
            let peak = f(&point["peak"][d]);
            assert!(
                dense <= peak * (1.0 + 1e-14) && peak <= dense * (1.0 + 1e-6),
                "{peak} vs {dense}"
            );
        }
    }
    assert_eq!(
        plus_out.lines().nth(3),
        minus_out.lines().nth(3),
        "the same amplitude row for x1"
    );
}

/// Zero forcing on a DOF (cos = [0, −0.1]: x1 unforced, x2 forced negatively) and a model with an
/// unforced DOF (three masses, only x1 forced) give finite T, amplitudes and peaks for every DOF,
/// in the JSON and in the summary, with the stability and the default landings. At H = 1 the peak
/// of |u| is the first-harmonic amplitude (u = a cos θ + b sin θ).
#[test]
fn zero_and_absent_forcing_give_finite_outputs_for_every_dof() {
    let dir = tempfile::tempdir().unwrap();
    let second = two_dof_forced(dir.path(), "second.toml", "[0.0, -0.1]");
    let chain = "name = \"three masses\"\ndofs = [\"x1\", \"x2\", \"x3\"]\n\
        mass = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n\
        damping = [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]\n\
        stiffness = [[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]]\n\
        [forcing]\ncos = [0.05, 0.0, 0.0]\n\
        [[nonlinear]]\nkind = \"polynomial\"\ndirection = [1.0, 0.0, 0.0]\ncoefficients = { 3 = 0.3 }\n";
    std::fs::write(dir.path().join("chain.toml"), chain).unwrap();
    for (file, n) in [(second.as_str(), 2), ("chain.toml", 3)] {
        let out = ok_in(
            dir.path(),
            &[
                "trace",
                "--model-file",
                file,
                "--from",
                "0.2",
                "--to",
                "3",
                "--out",
                "t.json",
            ],
        );
        let doc = json(&dir.path().join("t.json"));
        assert_finite_outputs(&doc, &out, n);
        assert_eq!(doc["provenance"]["landings"], "none");
        for (a, p) in per_dof(&doc, "amplitude")
            .into_iter()
            .zip(per_dof(&doc, "peak"))
        {
            for d in 0..n {
                let (a, p) = (f(&a[d]), f(&p[d]));
                assert!((a - p).abs() <= 1e-12 * a, "{file}: {a} vs {p}");
            }
        }
    }
}

/// `--set` changes numeric values of the file by their TOML paths: duffing.toml with the forcing
/// 0.5 and k₃ = 2 set gives the special points of `--model strut --force 0.5 --k3 2` to 1e-12,
/// and the document records the settings and the file as set. A path the file does not have, a
/// non-numeric value, or `--set` without a model file: one line naming it, nothing written.
#[test]
fn set_overrides_numbers_of_the_file_by_their_path() {
    let dir = tempfile::tempdir().unwrap();
    let file = arg(&model("duffing.toml"));
    let range = ["--from", "0.2", "--to", "3", "--harmonics", "3"];
    let set = [
        "--set",
        "forcing.cos.0=0.5",
        "--set",
        "nonlinear.0.coefficients.3=2",
    ];
    let file_args = [&["trace", "--model-file", &file][..], &set, &range];
    ok_in(
        dir.path(),
        &[&file_args.concat()[..], &["--out", "f.json"]].concat(),
    );
    let strut = ["trace", "--model", "strut", "--force", "0.5", "--k3", "2"];
    ok_in(
        dir.path(),
        &[&strut[..], &range, &["--out", "s.json"]].concat(),
    );
    let (set_doc, strut_doc) = (
        json(&dir.path().join("f.json")),
        json(&dir.path().join("s.json")),
    );
    assert_eq!(fold_omegas(&set_doc).len(), 4);
    assert_same_points(
        &special_points(&set_doc),
        &special_points(&strut_doc),
        1e-12,
    );
    let provenance = &set_doc["provenance"];
    assert_eq!(
        provenance["overrides"]["set"],
        serde_json::json!(["forcing.cos.0=0.5", "nonlinear.0.coefficients.3=2"])
    );
    assert_eq!(
        provenance["model_file"]["forcing"]["cos"],
        serde_json::json!([0.5])
    );
    let cases: [(&[&str], &str); 3] = [
        (
            &["--model-file", &file, "--set", "forcing.sin.0=1"],
            "error: --set forcing.sin.0: forcing has no key `sin` (its keys: cos)",
        ),
        (
            &["--model-file", &file, "--set", "name=1"],
            "error: --set name: is a string, not a number",
        ),
        (
            &["--set", "zeta=0.1"],
            "error: --set: only with --model-file",
        ),
    ];
    for (args, message) in cases {
        let out = run_in(
            dir.path(),
            &[&["trace"][..], args, &range, &["--out", "bad.json"]].concat(),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.starts_with(message), "{stderr}");
        assert!(!dir.path().join("bad.json").exists());
    }
}

/// `damping = { rayleigh = [α, β] }` is C = αM + βK: with M = diag(1, 2), K = [[2, −1], [−1, 1]],
/// α = 0.01, β = 0.002 the trace equals the one with C = [[0.014, −0.002], [−0.002, 0.022]]
/// written out, point for point to 1e-12 in Ω and in the state.
#[test]
fn rayleigh_damping_is_alpha_m_plus_beta_k() {
    let dir = tempfile::tempdir().unwrap();
    let model = |damping: &str| {
        GOOD.replace(
            "mass = [[1.0, 0.0], [0.0, 1.0]]",
            "mass = [[1.0, 0.0], [0.0, 2.0]]",
        )
        .replace("damping = [[0.03, -0.01], [-0.01, 0.01]]", damping)
    };
    let files = [
        ("rayleigh.toml", "damping = { rayleigh = [0.01, 0.002] }"),
        (
            "matrix.toml",
            "damping = [[0.014, -0.002], [-0.002, 0.022]]",
        ),
    ];
    let mut docs = Vec::new();
    for (name, damping) in files {
        std::fs::write(dir.path().join(name), model(damping)).unwrap();
        let out = format!("{name}.json");
        ok_in(
            dir.path(),
            &[
                "trace",
                "--model-file",
                name,
                "--from",
                "0.5",
                "--to",
                "2",
                "--out",
                &out,
            ],
        );
        docs.push(json(&dir.path().join(out)));
    }
    let points = |doc: &serde_json::Value| doc["branches"][0]["points"].as_array().unwrap().clone();
    let (a, b) = (points(&docs[0]), points(&docs[1]));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 20);
    for (p, q) in a.iter().zip(&b) {
        assert!((f(&p["omega"]) - f(&q["omega"])).abs() < 1e-12);
        let flat = |v: &serde_json::Value| -> Vec<f64> {
            v.as_array()
                .unwrap()
                .iter()
                .flat_map(|r| r.as_array().unwrap().iter().map(f))
                .collect()
        };
        for (x, y) in flat(&p["state"]).iter().zip(flat(&q["state"])) {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
    }
    assert_same_points(&special_points(&docs[0]), &special_points(&docs[1]), 1e-12);
    assert_eq!(
        docs[0]["provenance"]["model_file"]["damping"],
        serde_json::json!({ "rayleigh": [0.01, 0.002] })
    );
}

/// `trace` of NLvib's example 03 from Ω = 0.8 down to `to` at H = 21 without stability, then
/// `extra`.
fn nlvib_03_trace(to: &str, extra: &[&str]) -> Vec<String> {
    let file = arg(&model("nlvib/03_unilateral_spring.toml"));
    let head = ["trace", "--model-file", &file, "--from", "0.8", "--to", to];
    let tail = ["--harmonics", "21", "--even", "--no-stability"];
    head.iter()
        .chain(&tail)
        .chain(extra)
        .map(|s| s.to_string())
        .collect()
}

fn strs(args: &[String]) -> Vec<&str> {
    args.iter().map(String::as_str).collect()
}

#[test]
fn samples_default_by_the_elements_are_recorded_and_bad_ones_refused() {
    let dir = tempfile::tempdir().unwrap();
    let trace = |extra: &[&str]| nlvib_03_trace("0.75", extra);
    let samples = |extra: &[&str]| {
        let args = trace(&[extra, &["--out", "t.json"]].concat());
        ok_in(
            dir.path(),
            &args.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        json(&dir.path().join("t.json"))["provenance"]["samples"].as_u64()
    };
    // The unilateral spring's kink: the power of two at or above 16(2H + 1), NLvib's 1024.
    assert_eq!(samples(&[]), Some(1024));
    assert_eq!(samples(&["--samples", "2000"]), Some(2000));
    let refused = [
        (trace(&["--samples", "0"]), "error: --samples: 0 is not allowed; must be an integer from 43 (2H + 1 at H = 21) to 65536"),
        (trace(&["--samples", "42"]), "error: --samples: 42 is not allowed; must be an integer from 43 (2H + 1 at H = 21) to 65536"),
        (trace(&["--samples", "70000"]), "error: --samples: 70000 is not allowed; must be an integer from 43 (2H + 1 at H = 21) to 65536"),
    ];
    let two_dof = arg(&model("two_dof.toml"));
    let other = [
        (
            ["trace", "--model-file", &two_dof, "--from", "0.8", "--to", "0.7", "--harmonics", "3", "--samples", "10"],
            "error: --samples: 10 per period alias the degree-3 law; must be >= 13 ((degree + 1)H + 1)",
        ),
        (
            ["trace", "--model-file", &two_dof, "--from", "0.8", "--to", "0.7", "--harmonics", "auto", "--samples", "10"],
            "error: --samples: acts only with a fixed --harmonics H (given: --harmonics auto)",
        ),
    ];
    let other = other.map(|(args, message)| (args.map(String::from).to_vec(), message));
    for (mut args, message) in refused.into_iter().chain(other) {
        args.extend(["--out".into(), "bad.json".into()]);
        let out = run_in(
            dir.path(),
            &args.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8_lossy(&out.stderr).trim(), message);
        assert!(!dir.path().join("bad.json").exists());
    }
}

#[test]
#[ignore = "a trace through ~480 corners, about 4 min of CPU"]
fn nlvib_example_03_is_traced_through_its_grazing_points_with_nlvibs_turning_points() {
    // NLvib's turning points (data/nlvib/03_reference.json): the peak fold, and the grazing
    // point, where x1 reaches the gap; the sampled kink's corners in between are one turn per
    // band (crates/qzs-model/tests/nlvib_unilateral.rs).
    let reference =
        json(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/nlvib/03_reference.json"));
    let dir = tempfile::tempdir().unwrap();
    ok_in(
        dir.path(),
        &strs(&nlvib_03_trace("0.5", &["--out", "t.json"])),
    );
    let doc = json(&dir.path().join("t.json"));
    let branch = &doc["branches"][0];
    assert_eq!(branch["stop"]["reason"], "parameter_bound");
    let mut folds: Vec<f64> = branch["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["type"] == "fold")
        .map(|s| f(&s["omega"]))
        .collect();
    folds.sort_by(f64::total_cmp);
    let turns = reference["turning_points"].as_array().unwrap();
    assert_eq!(folds.len(), turns.len(), "folds {folds:?}");
    for (ours, turn) in folds.iter().zip(turns) {
        let nlvib = f(&turn["omega"]);
        assert!(
            (ours - nlvib).abs() < 1e-6 * nlvib,
            "fold at Ω = {ours}, NLvib's at {nlvib}"
        );
    }
    let (omega, x2) = branch["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (f(&p["omega"]), f(&p["amplitude"][1])))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let peak = &reference["peak"];
    let (peak_omega, peak_x2) = (f(&peak["omega"]), f(&peak["x2_amplitude"]));
    assert!(
        (x2 - peak_x2).abs() < 5e-5 * peak_x2 && (omega - peak_omega).abs() < 1e-3,
        "largest x2 amplitude {x2} at Ω = {omega}, NLvib's peak {peak_x2} at {peak_omega}"
    );
    assert!(doc.get("warnings").is_none(), "{}", doc["warnings"]);
}

#[test]
fn folds_crowded_where_a_sharp_gap_is_under_sampled_are_warned_about() {
    // NLvib's example 03 with its kink smoothed into a `gap` over ε = 1e-3, at H = 7 and 16
    // samples per period: x1 moves by 2π·1.8/16 ≈ 0.7 per sample, far more than 3ε, so the
    // gap is sharp at that sampling, and the branch turns 8 times within 0.5 % of Ω ≈ 0.78.
    let dir = tempfile::tempdir().unwrap();
    let exact = std::fs::read_to_string(model("nlvib/03_unilateral_spring.toml")).unwrap();
    let smoothed = exact
        .replace("kind = \"unilateral_spring\"", "kind = \"gap\"")
        .replace("gap = 1.0", "clearance = 1.0\nsmoothing = 0.001");
    std::fs::write(dir.path().join("gap.toml"), smoothed).unwrap();
    let args = [
        "trace",
        "--model-file",
        "gap.toml",
        "--from",
        "0.5",
        "--to",
        "0.8",
        "--harmonics",
        "7",
        "--even",
        "--no-stability",
        "--samples",
        "16",
        "--out",
        "t.json",
    ];
    ok_in(dir.path(), &args);
    let doc = json(&dir.path().join("t.json"));
    let warnings = doc["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    assert_eq!(w["kind"], "fold_cluster");
    assert_eq!(f(&w["value"]), 8.0);
    let [lo, hi] = [f(&w["range"][0]), f(&w["range"][1])];
    assert!(
        hi - lo <= 0.01 * lo && (0.77..0.79).contains(&lo),
        "[{lo}, {hi}]"
    );
    let folds_inside = doc["branches"][0]["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["type"] == "fold" && (lo..=hi).contains(&f(&s["omega"])))
        .count();
    assert_eq!(folds_inside, 8);
    let message = w["message"].as_str().unwrap();
    assert!(message.ends_with("raise --samples (now 16)"), "{message}");
}

/// x'' + 2ζx' + x = −ÿ for the motion x relative to a base y: the absolute motion's first
/// harmonic over Y is |T| = √((1 + (2ζr)²) / ((1 − r²)² + (2ζr)²)) at r = Ω (exact at H = 1 for a
/// linear system), whether the base is given by its displacement Y or its acceleration A (Y =
/// A/Ω²); `t_db` is then 20 log10 |T| (the transmitted force is the absolute acceleration's).
#[test]
fn a_base_excited_linear_oscillator_has_the_closed_form_transmissibility() {
    let dir = tempfile::tempdir().unwrap();
    let zeta: f64 = 0.05;
    for (name, motion) in [
        ("y.toml", "displacement = 0.01"),
        ("a.toml", "acceleration = 0.3"),
    ] {
        let text = format!(
            "name = \"base SDOF\"\ndofs = [\"x\"]\nmass = [[2.0]]\ndamping = [[{}]]\nstiffness = [[2.0]]\n[base]\n{motion}\ninfluence = [1.0]\n",
            2.0 * 2.0 * zeta
        );
        std::fs::write(dir.path().join(name), text).unwrap();
        ok_in(
            dir.path(),
            &[
                "trace",
                "--model-file",
                name,
                "--from",
                "0.2",
                "--to",
                "3",
                "--out",
                "o.json",
            ],
        );
        let doc = json(&dir.path().join("o.json"));
        let points = doc["branches"][0]["points"].as_array().unwrap();
        assert!(points.len() > 30, "{}", points.len());
        for p in points {
            let r = f(&p["omega"]);
            let q = (2.0 * zeta * r).powi(2);
            let t = ((1.0 + q) / ((1.0 - r * r).powi(2) + q)).sqrt();
            let got = f(&p["base"]["transmissibility"][0]);
            assert!((got - t).abs() < 1e-12 * t, "{name} r = {r}: {got} vs {t}");
            let db = f(&p["t_db"][0]);
            assert!(
                (db - 20.0 * t.log10()).abs() < 1e-10,
                "{name} r = {r}: {db} dB"
            );
        }
    }
}

/// An `[[output]]` x1 − x2 of the chain: its amplitude is √((a₁ − a₂)² + (b₁ − b₂)²) of the first
/// harmonic of the DOFs, after the DOFs' in `amplitude`, and its peak is at least that.
#[test]
fn an_output_reports_the_amplitude_of_its_combination() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{GOOD}[[output]]\nname = \"stretch\"\nweights = [1.0, -1.0]\n");
    std::fs::write(dir.path().join("o.toml"), text).unwrap();
    let summary = ok_in(
        dir.path(),
        &[
            "trace",
            "--model-file",
            "o.toml",
            "--from",
            "0.5",
            "--to",
            "2",
            "--out",
            "o.json",
        ],
    );
    assert!(
        summary.lines().any(|l| l.starts_with("stretch ")),
        "{summary}"
    );
    let doc = json(&dir.path().join("o.json"));
    assert_eq!(doc["outputs"], serde_json::json!(["stretch"]));
    for p in doc["branches"][0]["points"].as_array().unwrap() {
        let (a, b) = (&p["state"][0], &p["state"][1]);
        let expected = (f(&a[0]) - f(&a[1])).hypot(f(&b[0]) - f(&b[1]));
        let amplitude = f(&p["amplitude"][2]);
        assert!(
            (amplitude - expected).abs() <= 1e-15 * expected.max(1.0),
            "{amplitude} vs {expected}"
        );
        assert!(f(&p["peak"][2]) >= amplitude * (1.0 - 1e-12));
    }
}

#[test]
fn bad_forcing_base_and_output_keys_get_one_line_errors_naming_the_key() {
    let base = |body: &str| GOOD.replace("[forcing]\ncos = [0.1, 0.0]", &format!("[base]\n{body}"));
    let forcing = |body: &str| GOOD.replace("cos = [0.1, 0.0]", body);
    let cases = [
        (
            base("displacement = 0.1\ninfluence = [1.0]"),
            "base.influence: 1 entries; must be 2",
        ),
        (
            base("displacement = 0.1\nacceleration = 1.0\ninfluence = [1.0, 1.0]"),
            "base.displacement, base.acceleration: both given",
        ),
        (
            base("velocity = 0.1\ninfluence = [1.0, 1.0]"),
            "unknown field `velocity`",
        ),
        (
            base("acceleration = inf\ninfluence = [1.0, 1.0]"),
            "base.acceleration: inf is not allowed; must be finite and nonzero",
        ),
        (
            forcing("sin = [nan, 0.0]"),
            "forcing.sin[0]: NaN is not allowed; must be finite",
        ),
        (
            forcing("static = [0.1]"),
            "forcing.static: 1 entries; must be 2",
        ),
        (
            forcing("cos = [0.1, 0.0]\nomega_power = 9"),
            "forcing.omega_power: 9 is not allowed; must be 0 to 4",
        ),
        (
            forcing("cos = [0.1, 0.0]\n[[forcing.harmonic]]\nk = 2\nsin = [0.1, 0.0]"),
            "forcing.harmonic[0].k: harmonic 2 is even and the harmonics are odd only; use --even",
        ),
        (
            forcing("cos = [0.1, 0.0]\n[[forcing.harmonic]]\nk = 3\ncos = [0.1, 0.0]"),
            "forcing.harmonic[0].k: harmonic 3 is above H = 1; use --harmonics 3 or more",
        ),
        (
            forcing("cos = [0.1, 0.0]\n[[forcing.harmonic]]\nk = 3\ntan = [0.1, 0.0]"),
            "unknown field `tan`",
        ),
        (
            GOOD.replace(
                "[forcing]\ncos = [0.1, 0.0]",
                "[forcing]\ncos = [0.1, 0.0]\n[base]\ndisplacement = 0.1\ninfluence = [1.0, 1.0]",
            ),
            "forcing, base: both given",
        ),
        (
            format!("{GOOD}[[output]]\nname = \"x1\"\nweights = [1.0, 0.0]\n"),
            "output[0].name: `x1` is a DOF's name",
        ),
        (
            format!("{GOOD}[[output]]\nname = \"tip\"\nweights = [1.0]\n"),
            "output[0].weights: 1 entries; must be 2",
        ),
    ];
    for (text, names) in &cases {
        rejects(text, names);
    }
}

/// The plot of a base-excited model shows the displacement transmissibility, a panel per DOF and
/// per output; without a base it shows the first-harmonic amplitude.
#[test]
fn plots_show_the_base_transmissibility_or_the_amplitude() {
    let dir = tempfile::tempdir().unwrap();
    let output = "[[output]]\nname = \"twice\"\nweights = [2.0]\n";
    let sdof =
        "name = \"sdof\"\ndofs = [\"x\"]\nmass = [[1.0]]\ndamping = [[0.1]]\nstiffness = [[1.0]]\n";
    for (name, excitation, title) in [
        (
            "b.toml",
            "[base]\ndisplacement = 0.01\ninfluence = [1.0]\n",
            "Displacement transmissibility",
        ),
        (
            "f.toml",
            "[forcing]\ncos = [0.01]\n",
            "First-harmonic amplitude",
        ),
    ] {
        std::fs::write(dir.path().join(name), format!("{sdof}{excitation}{output}")).unwrap();
        ok_in(
            dir.path(),
            &[
                "trace",
                "--model-file",
                name,
                "--from",
                "0.2",
                "--to",
                "3",
                "--plot",
                "p.svg",
            ],
        );
        let svg = std::fs::read_to_string(dir.path().join("p.svg")).unwrap();
        let plot = readable(&svg);
        assert_eq!(plot.panels, (2, 0), "{name}");
        assert!(
            plot.texts.iter().any(|(t, _)| t.starts_with(title)),
            "{name}: {:?}",
            plot.texts.iter().map(|(t, _)| t).collect::<Vec<_>>()
        );
    }
}
