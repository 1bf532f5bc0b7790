//! Matrices of a model file given as files (qzs_model::model_file::matrix_file): `.npy` in C and
//! Fortran order and Matrix Market `.mtx` (coordinate symmetric, array general) give the system
//! of the same matrices written inline; a missing, unknown, malformed, wrongly sized or
//! asymmetric matrix file is a one-line error naming the key.

use qzs_model::model_file::ModelFile;
use std::path::{Path, PathBuf};

/// A fresh folder under the system's temporary folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("qzs-matrix-files-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// NumPy's .npy format 1.0 of `rows` (little-endian float64) in C or Fortran order.
fn npy(rows: &[Vec<f64>], fortran: bool) -> Vec<u8> {
    let (r, c) = (rows.len(), rows.first().map_or(0, Vec::len));
    let mut header = format!(
        "{{'descr': '<f8', 'fortran_order': {}, 'shape': ({r}, {c}), }}",
        if fortran { "True" } else { "False" }
    );
    let pad = 64 - (10 + header.len() + 1) % 64;
    header.push_str(&" ".repeat(pad));
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend((header.len() as u16).to_le_bytes());
    bytes.extend(header.as_bytes());
    let values: Vec<f64> = match fortran {
        true => (0..c)
            .flat_map(|j| rows.iter().map(move |row| row[j]))
            .collect(),
        false => rows.iter().flatten().copied().collect(),
    };
    for v in values {
        bytes.extend(v.to_le_bytes());
    }
    bytes
}

const MASS: [[f64; 3]; 3] = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.5]];
const STIFFNESS: [[f64; 3]; 3] = [[3.0, -1.0, 0.0], [-1.0, 2.5, -1.5], [0.0, -1.5, 1.5]];
const DAMPING: [[f64; 3]; 3] = [[0.03, -0.01, 0.0], [-0.01, 0.02, 0.0], [0.0, 0.0, 0.01]];

fn rows(m: &[[f64; 3]; 3]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

fn inline(m: &[[f64; 3]; 3]) -> String {
    format!("{:?}", rows(m))
}

/// A three-DOF model with a cubic spring, its matrices as `mass`, `stiffness`, `damping` values.
fn model(mass: &str, stiffness: &str, damping: &str) -> String {
    format!(
        r#"name = "three masses"
dofs = ["a", "b", "c"]
mass = {mass}
stiffness = {stiffness}
damping = {damping}
[forcing]
cos = [0.1, 0.0, 0.0]
[[nonlinear]]
kind = "polynomial"
direction = [0.0, 1.0, -1.0]
coefficients = {{ 3 = 0.4 }}
"#
    )
}

fn read(dir: &Path, text: &str) -> Result<ModelFile, String> {
    let path = dir.join("model.toml");
    std::fs::write(&path, text).unwrap();
    ModelFile::from_path(&path).map_err(|e| e.to_string())
}

#[test]
fn npy_and_matrix_market_files_give_the_inline_system() {
    let dir = folder("same");
    std::fs::write(dir.join("M.npy"), npy(&rows(&MASS), false)).unwrap();
    std::fs::write(dir.join("K.npy"), npy(&rows(&STIFFNESS), true)).unwrap();
    // The lower triangle of K, as a symmetric coordinate file; C as a dense column-major array.
    std::fs::write(
        dir.join("K.mtx"),
        "%%MatrixMarket matrix coordinate real symmetric\n% K\n3 3 5\n1 1 3\n2 1 -1\n2 2 2.5\n3 2 -1.5\n3 3 1.5\n",
    )
    .unwrap();
    let column_major: Vec<String> = (0..3)
        .flat_map(|j| DAMPING.iter().map(move |r| format!("{:e}", r[j])))
        .collect();
    std::fs::write(
        dir.join("C.mtx"),
        format!(
            "%%MatrixMarket matrix array real general\n3 3\n{}\n",
            column_major.join("\n")
        ),
    )
    .unwrap();
    let written = read(
        &dir,
        &model(&inline(&MASS), &inline(&STIFFNESS), &inline(&DAMPING)),
    )
    .unwrap();
    for (m, k, c) in [("M.npy", "K.npy", "C.mtx"), ("M.npy", "K.mtx", "C.mtx")] {
        let file = |f: &str| format!("{{ file = \"{f}\" }}");
        let from_files = read(&dir, &model(&file(m), &file(k), &file(c))).unwrap();
        assert_eq!(
            from_files.system(),
            written.system(),
            "{m}, {k}, {c} against the inline matrices"
        );
    }
}

#[test]
fn matrix_files_are_relative_to_the_model_file() {
    let dir = folder("relative");
    std::fs::create_dir_all(dir.join("matrices")).unwrap();
    std::fs::write(dir.join("matrices/M.npy"), npy(&rows(&MASS), false)).unwrap();
    let text = model(
        "{ file = \"matrices/M.npy\" }",
        &inline(&STIFFNESS),
        &inline(&DAMPING),
    );
    assert!(read(&dir, &text).is_ok());
    // From text, with no model file, the working directory is the base.
    assert!(ModelFile::from_toml_str(&text, "text").is_err());
}

#[test]
fn bad_matrix_files_are_one_line_errors_naming_the_key() {
    let dir = folder("errors");
    let two_by_two = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
    std::fs::write(dir.join("small.npy"), npy(&two_by_two, false)).unwrap();
    let mut asymmetric = rows(&STIFFNESS);
    asymmetric[0][1] = -0.5;
    std::fs::write(dir.join("asymmetric.npy"), npy(&asymmetric, false)).unwrap();
    std::fs::write(dir.join("garbage.npy"), b"not a numpy file").unwrap();
    std::fs::write(dir.join("garbage.mtx"), "%%MatrixMarket matrix nonsense\n").unwrap();
    let file = |f: &str| format!("{{ file = \"{f}\" }}");
    let cases = [
        (
            model(&file("missing.npy"), &inline(&STIFFNESS), &inline(&DAMPING)),
            "mass.file: missing.npy: cannot read",
        ),
        (
            model(&file("M.csv"), &inline(&STIFFNESS), &inline(&DAMPING)),
            "mass.file: M.csv: unknown kind; must end in .npy or .mtx",
        ),
        (
            model(&file("garbage.npy"), &inline(&STIFFNESS), &inline(&DAMPING)),
            "mass.file: garbage.npy: not a .npy file",
        ),
        (
            model(&inline(&MASS), &file("garbage.mtx"), &inline(&DAMPING)),
            "stiffness.file: garbage.mtx: not a readable Matrix Market file",
        ),
        (
            model(&file("small.npy"), &inline(&STIFFNESS), &inline(&DAMPING)),
            "mass: 2 rows; must be 3",
        ),
        (
            model(&inline(&MASS), &file("asymmetric.npy"), &inline(&DAMPING)),
            "stiffness: not symmetric",
        ),
        (
            model(
                "{ path = \"M.npy\" }",
                &inline(&STIFFNESS),
                &inline(&DAMPING),
            ),
            "mass: must be a matrix (one row of n numbers per DOF) or { file = \"M.npy\" }",
        ),
    ];
    for (text, want) in cases {
        let message = read(&dir, &text).expect_err(want);
        assert!(message.contains(want), "{message:?} should say {want:?}");
        assert!(!message.contains('\n'), "one line: {message:?}");
    }
}
