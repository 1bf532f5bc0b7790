//! NLvib's example 05 (data/models/nlvib/05_two_dof_tanh_friction_nm.toml): the first nonlinear
//! mode of a two-DOF chain with tanh dry friction on q1 by the EPMC
//! ([`periodic::modes::ModalBalance`]) at NLvib's H = 21 and N = 1024, started as NLvib starts it
//! from the linear mode with q1 fixed (ω₀ = √((k₁ + k₂)/m₂) = √640), against NLvib's own backbone
//! points (data/nlvib/05_reference.json, made by data/nlvib/ex05_reference.m under Octave): ω and
//! the modal damping ratio D at each amplitude to 1e-10 relative (both agree to round-off, 1e-15),
//! and NLvib's mode shapes solve our balance (max |R| 3e-13, the forces being of order 600). The
//! backbone rises in a over the whole range, so one mode has each amplitude.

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

fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

#[test]
fn example_05_friction_mode_equals_nlvibs_backbone() {
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(data("data/nlvib/05_reference.json")).unwrap(),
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
    let (start, omega_fixed) = modal.linear_mode_fixed(1, &[0]).unwrap();
    assert!(
        (omega_fixed - 640f64.sqrt()).abs() < 1e-12,
        "q1 fixed: ω₀ = √640, got {omega_fixed}"
    );
    let len = modal.shape_len();
    let cos1 = &start[2..4];
    assert_eq!(cos1, [0.0, 1.0], "q1 fixed, unit modal mass on q2");
    let settings = Settings {
        ds_max: 0.05,
        ..Settings::default()
    };
    let (mut worst_omega, mut worst_damping, mut worst_residual) = (0.0f64, 0.0f64, 0.0f64);
    for entry in reference["modes"].as_array().unwrap() {
        let lambda = entry["log10_amplitude"].as_f64().unwrap();
        // Our backbone from the start up to this amplitude: its last point lands on it.
        let point = Continuation::new(&modal, settings.clone())
            .and_then(|mut engine| engine.run(&start, -1.5, lambda))
            .unwrap()
            .points
            .pop()
            .unwrap();
        assert!((point.lambda - lambda).abs() < 1e-14, "{}", point.lambda);
        let omega = entry["omega"].as_f64().unwrap();
        let relative = (point.x[len] - omega).abs() / omega;
        assert!(
            relative < 1e-10,
            "log10 a = {lambda}: ω {} against NLvib's {omega}",
            point.x[len]
        );
        worst_omega = worst_omega.max(relative);
        let damping = entry["damping_ratio"].as_f64().unwrap();
        let difference = (point.x[len + 1] - damping).abs();
        assert!(
            difference < 1e-10 * damping.abs() || difference < 1e-14,
            "log10 a = {lambda}: D {} against NLvib's {damping}",
            point.x[len + 1]
        );
        worst_damping = worst_damping.max(difference / damping.abs());
        let mut y = numbers(&entry["shape"]);
        y.extend([omega, damping]);
        let mut r = vec![0.0; modal.dim()];
        modal.residual(&y, &[lambda], &mut r);
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            norm < 1e-11,
            "log10 a = {lambda}: our residual at NLvib's mode {norm:e}"
        );
        worst_residual = worst_residual.max(norm);
    }
    println!(
        "against NLvib: ω {worst_omega:e} relative, D {worst_damping:e} relative, our residual at its modes {worst_residual:e}"
    );
}
