//! NLvib's nonlinear-mode examples by the EPMC ([`periodic::modes::ModalBalance`]) at NLvib's H
//! and N against NLvib's own backbone points (data/nlvib/NN_reference.json, made by
//! data/nlvib/exNN_reference.m under Octave): ω and the modal damping ratio at each amplitude, and
//! NLvib's mode shapes solve our balance.
//!
//! - 04 (data/models/nlvib/04_two_dof_cubic_nm.toml): two masses and a cubic spring, H = 9,
//!   N = 37; the amplitudes lie on the backbone's first rise of a (up to log10 a = 1.835, where
//!   the internal-resonance loops begin), where one mode has each amplitude.
//! - 06 (data/models/nlvib/06_two_springs_geometric.toml, its forcing ignored): two damped modal
//!   coordinates with NLvib's global polynomial stiffness, H = 7, N = 29, log10 a from −6 to −0.5.
//! - 09 (data/models/nlvib/09_beam_cubic_nm.toml): a 38-DOF beam (full consistent mass) with a
//!   cubic spring at the tip, H = 5, N = 21, log10 a from −5 to −3.

use continuation::{Continuation, Problem, Settings};
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use periodic::modes::ModalBalance;
use qzs_model::model_file::ModelFile;
use qzs_model::strut::StrutLaw;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// How close our backbone must come to NLvib's points.
struct Tolerances {
    /// On the linearised ω₀, relative.
    linear_omega: f64,
    /// On ω, relative.
    omega: f64,
    /// On the modal damping ratio, relative (and 1e-12 absolute: a conservative mode's is 0).
    damping: f64,
    /// On the shape Ψ, relative to its largest entry.
    shape: f64,
    /// On our residual at NLvib's point, relative to the restoring forces of its shape.
    residual: f64,
}

/// Continues mode 1 of the reference's model file from log10 a = `from` past its last point
/// (steps of at most `ds_max`) and checks each reference point against ours at its amplitude.
fn check_backbone(reference: &str, from: f64, ds_max: f64, tolerances: Tolerances) {
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(data(reference)).unwrap()).unwrap();
    let model = ModelFile::from_path(&data(reference["model_file"].as_str().unwrap())).unwrap();
    let layout = HarmonicLayout {
        max_harmonic: reference["harmonics"].as_u64().unwrap() as usize,
        odd_only: false,
    };
    let samples = reference["samples"].as_u64().unwrap() as usize;
    let system = model.system().clone();
    let system = system.clone().into_law(StrutLaw::File(system.law));
    let balance = HarmonicBalance::new(system, layout)
        .and_then(|b| b.with_samples(samples))
        .unwrap();
    let phase_dof = reference["phase_dof"].as_u64().unwrap() as usize;
    let modal = ModalBalance::new(balance, phase_dof).unwrap();
    let (start, omega_linear) = modal.linear_mode(1).unwrap();
    if let Some(expected) = reference["linear_omega"].as_f64() {
        assert!(
            (omega_linear - expected).abs() < tolerances.linear_omega * expected,
            "ω₁ = {omega_linear} against NLvib's {expected}"
        );
    }
    let modes = reference["modes"].as_array().unwrap();
    let last = modes
        .iter()
        .map(|m| m["log10_amplitude"].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    let settings = Settings {
        ds_max,
        ..Settings::default()
    };
    let branch = Continuation::new(&modal, settings)
        .and_then(|mut engine| engine.run(&start, from, last + 0.1))
        .unwrap();
    let len = modal.shape_len();
    for entry in modes {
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
            relative < tolerances.omega,
            "log10 a = {lambda}: ω {} against NLvib's {omega} ({relative:e})",
            point.x[len]
        );
        let (xi, nlvib_xi) = (point.x[len + 1], entry["damping_ratio"].as_f64().unwrap());
        assert!(
            (xi - nlvib_xi).abs() <= tolerances.damping * nlvib_xi.abs() + 1e-12,
            "log10 a = {lambda}: modal damping ratio {xi:e} against NLvib's {nlvib_xi:e}"
        );
        // NLvib's shape (its sign may be the other one: −Ψ is the same mode half a period on).
        let shape: Vec<f64> = entry["shape"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let n = modal.balance().dofs();
        let cos1 = n + phase_dof;
        let sign = if shape[cos1] * point.x[cos1] < 0.0 {
            -1.0
        } else {
            1.0
        };
        let largest = shape.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let distance = shape
            .iter()
            .zip(&point.x)
            .fold(0.0f64, |m, (s, x)| m.max((sign * s - x).abs()));
        assert!(
            distance < tolerances.shape * largest,
            "log10 a = {lambda}: shapes differ by {distance:e} (largest entry {largest:e})"
        );
        let mut y = shape;
        let norm_at = |y: &[f64]| {
            let mut r = vec![0.0; modal.dim()];
            modal.residual(y, &[lambda], &mut r);
            r[..len].iter().fold(0.0f64, |m, v| m.max(v.abs()))
        };
        // The restoring forces of the shape (its residual at ω = 0) set the residual's scale.
        y.extend([0.0, 0.0]);
        let scale = norm_at(&y);
        y[len] = omega;
        y[len + 1] = entry["damping_ratio"].as_f64().unwrap();
        let norm = norm_at(&y);
        assert!(
            norm < tolerances.residual * scale,
            "log10 a = {lambda}: our residual at NLvib's mode {norm:e} (scale {scale:e})"
        );
    }
}

#[test]
fn example_04_first_mode_equals_nlvibs_backbone() {
    let tolerances = Tolerances {
        linear_omega: 1e-12,
        omega: 1e-10,
        damping: 0.0,
        shape: 1e-10,
        residual: 1e-12,
    };
    check_backbone("data/nlvib/04_reference.json", -1.0, 0.05, tolerances);
}

/// Example 06's mode 1 is damped (D = diag(2ζ₁ω₁, 2ζ₂ω₂)): its modal damping ratio starts at
/// ζ₁ = 1e-3 and grows with the amplitude.
#[test]
fn example_06_damped_first_mode_equals_nlvibs_backbone() {
    let tolerances = Tolerances {
        linear_omega: 1e-12,
        omega: 1e-10,
        damping: 1e-8,
        shape: 1e-8,
        residual: 1e-12,
    };
    check_backbone("data/nlvib/06_nma_reference.json", -6.0, 0.1, tolerances);
}

/// Example 09's beam: 38 DOFs with a full consistent mass matrix, its shape normalised by the
/// modal mass (entries up to the tip's rotation). Its generalised eigenproblem is ill-conditioned
/// (‖M⁻¹K‖ ≈ 4e13 against ω₁² ≈ 2.2e4), so double precision fixes ω₁ to about 1e-9: inverse
/// iteration in 50 digits on the same matrices gives ω₁ = 148.66945273008708, ours is
/// 148.669452713186 (1.1e-10 off) and NLvib's 148.669452958224 (1.5e-9 off). Hence 2e-9 on ω₁.
#[test]
fn example_09_beam_first_mode_equals_nlvibs_backbone() {
    let tolerances = Tolerances {
        linear_omega: 2e-9,
        omega: 1e-8,
        damping: 0.0,
        shape: 1e-8,
        residual: 1e-9,
    };
    check_backbone("data/nlvib/09_reference.json", -5.0, 0.1, tolerances);
}
