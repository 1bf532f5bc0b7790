//! NLvib's example 04 (data/models/nlvib/04_two_dof_cubic_nm.toml): the first nonlinear mode by
//! the EPMC ([`periodic::modes::ModalBalance`]) at NLvib's H = 9 and N = 37 against NLvib's own
//! backbone points (data/nlvib/04_reference.json, made by data/nlvib/ex04_reference.m under
//! Octave): ω and the modal damping ratio at each amplitude, and NLvib's mode shapes solve our
//! balance. The amplitudes lie on the backbone's first rise of a (up to log10 a = 1.835, where
//! the internal-resonance loops begin), where one mode has each amplitude.

use continuation::{Continuation, Problem, Settings};
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use periodic::modes::ModalBalance;
use qzs_model::model_file::ModelFile;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

#[test]
fn example_04_first_mode_equals_nlvibs_backbone() {
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(data("data/nlvib/04_reference.json")).unwrap(),
    )
    .unwrap();
    let model = ModelFile::from_path(&data(reference["model_file"].as_str().unwrap())).unwrap();
    let layout = HarmonicLayout {
        max_harmonic: reference["harmonics"].as_u64().unwrap() as usize,
        odd_only: false,
    };
    let samples = reference["samples"].as_u64().unwrap() as usize;
    let balance = HarmonicBalance::new(model.system().clone(), layout)
        .and_then(|b| b.with_samples(samples))
        .unwrap();
    let phase_dof = reference["phase_dof"].as_u64().unwrap() as usize;
    let modal = ModalBalance::new(balance, phase_dof).unwrap();
    let (start, omega_linear) = modal.linear_mode(1).unwrap();
    assert!(
        (omega_linear - 1.0).abs() < 1e-14,
        "ω₁ = √(k) = 1, got {omega_linear}"
    );
    let settings = Settings {
        ds_max: 0.05,
        ..Settings::default()
    };
    let branch = Continuation::new(&modal, settings)
        .and_then(|mut engine| engine.run(&start, -1.0, 1.5))
        .unwrap();
    let len = modal.shape_len();
    for entry in reference["modes"].as_array().unwrap() {
        let lambda = entry["log10_amplitude"].as_f64().unwrap();
        let nearest = branch
            .points
            .iter()
            .min_by(|a, b| {
                (a.lambda - lambda)
                    .abs()
                    .total_cmp(&(b.lambda - lambda).abs())
            })
            .unwrap();
        // Our point at exactly this amplitude: the engine corrects its start at fixed λ.
        let point = Continuation::new(&modal, Settings::default())
            .and_then(|mut engine| engine.run(&nearest.x, lambda, lambda + 1e-3))
            .unwrap()
            .points
            .remove(0);
        let omega = entry["omega"].as_f64().unwrap();
        let relative = (point.x[len] - omega).abs() / omega;
        assert!(
            relative < 1e-10,
            "log10 a = {lambda}: ω {} against NLvib's {omega}",
            point.x[len]
        );
        let xi = point.x[len + 1];
        assert!(xi.abs() < 1e-12, "a conservative mode: ξ = {xi:e}");
        // NLvib's shape (its sign may be the other one: −Ψ is the same mode half a period on).
        let shape: Vec<f64> = entry["shape"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let sign = if shape[2] * point.x[2] < 0.0 {
            -1.0
        } else {
            1.0
        };
        let distance = shape
            .iter()
            .zip(&point.x)
            .fold(0.0f64, |m, (s, x)| m.max((sign * s - x).abs()));
        assert!(
            distance < 1e-10,
            "log10 a = {lambda}: shapes differ by {distance:e}"
        );
        let mut y = shape;
        y.extend([omega, entry["damping_ratio"].as_f64().unwrap()]);
        let mut r = vec![0.0; modal.dim()];
        modal.residual(&y, &[lambda], &mut r);
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            norm < 1e-12,
            "log10 a = {lambda}: our residual at NLvib's mode {norm:e}"
        );
    }
}
