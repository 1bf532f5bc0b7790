//! NLvib's example 03 (data/models/nlvib/03_unilateral_spring.toml: two masses, an exact
//! unilateral spring, H = 21, N = 1024) against NLvib's own numbers (data/nlvib/03_reference.json,
//! made by data/nlvib/ex03_reference.m under Octave): NLvib's solutions, peak and turning points
//! solve our balance (and miss it at N = 1000), and Newton on our balance from near NLvib's
//! solutions at fixed Ω returns them; traced through both grazing points, either way, the branch
//! has NLvib's two turning points.

mod common;

use continuation::Problem;
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use qzs_model::model_file::ModelFile;
use qzs_model::response::document::{Document, Overrides, SpecialType, StopKind};
use qzs_model::response::request::{Harmonics, Model, TraceRequest};
use qzs_model::response::trace::{trace, Hooks};
use serde_json::Value;
use std::path::Path;

const H: usize = 21;

fn data(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn reference() -> Value {
    serde_json::from_str(&std::fs::read_to_string(data("data/nlvib/03_reference.json")).unwrap())
        .unwrap()
}

/// The balance of the shipped file at H = 21 with the mean and even harmonics, default samples.
fn balance() -> HarmonicBalance<qzs_model::strut::StrutLaw> {
    let path = data("data/models/nlvib/03_unilateral_spring.toml");
    let model = Model::File {
        model: ModelFile::from_path(&path).unwrap(),
        source: path.display().to_string(),
    };
    let layout = HarmonicLayout {
        max_harmonic: H,
        odd_only: false,
    };
    HarmonicBalance::new(model.system(), layout).unwrap()
}

/// (Ω, state, x2 amplitude) of a reference entry.
fn entry(value: &Value) -> (f64, Vec<f64>, f64) {
    let state = value["state"].as_array().unwrap();
    (
        value["omega"].as_f64().unwrap(),
        state.iter().map(|v| v.as_f64().unwrap()).collect(),
        value["x2_amplitude"].as_f64().unwrap(),
    )
}

/// max|a − b| / max|b|.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn the_default_sampling_is_nlvibs() {
    let reference = reference();
    let hb = balance();
    assert_eq!(reference["harmonics"].as_u64(), Some(H as u64));
    assert_eq!(
        hb.samples().map(|n| n as u64),
        reference["samples"].as_u64()
    );
    assert_eq!(hb.samples(), Some(1024));
}

#[test]
fn nlvibs_solutions_peak_and_turning_points_solve_our_balance() {
    let reference = reference();
    let hb = balance();
    let mut entries = vec![&reference["peak"]];
    entries.extend(reference["turning_points"].as_array().unwrap());
    entries.extend(reference["solutions"].as_array().unwrap());
    assert_eq!(entries.len(), 7);
    // The sample points matter: at N = 1000 NLvib's contact solutions no longer solve.
    let elsewhere = balance().with_samples(1000).unwrap();
    let mut worst_elsewhere = 0.0f64;
    for value in entries {
        let (omega, state, amplitude) = entry(value);
        assert_eq!(state.len(), 2 * (2 * H + 1));
        // The state order is NLvib's [Q0, Qc1, Qs1, …] per DOF pair, the layout's too.
        assert!((state[3].hypot(state[5]) - amplitude).abs() < 1e-15);
        let p = hb.parameters_of(&hb.operating_at(omega));
        let mut r = vec![0.0; state.len()];
        hb.residual(&state, &p, &mut r);
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // NLvib solved its residual to 1e-13; the force amplitude is 0.1.
        assert!(
            norm < 1e-11,
            "Ω = {omega}: residual {norm:e} at NLvib's solution"
        );
        elsewhere.residual(&state, &p, &mut r);
        worst_elsewhere = r.iter().fold(worst_elsewhere, |m, v| m.max(v.abs()));
    }
    assert!(worst_elsewhere > 1e-6, "at N = 1000: {worst_elsewhere:e}");
}

#[test]
fn newton_on_our_balance_from_nlvibs_solutions_stays_on_them() {
    let reference = reference();
    let hb = balance();
    for value in reference["solutions"].as_array().unwrap() {
        let (omega, state, amplitude) = entry(value);
        // Start 1e-3 off NLvib's solution, so that Newton has to find it.
        let start: Vec<f64> = state.iter().map(|v| v * (1.0 + 1e-3)).collect();
        let (x, _) = hb.solve_at(start, &hb.operating_at(omega)).unwrap();
        let error = relative(&x, &state);
        assert!(error < 1e-6, "Ω = {omega}: state off NLvib's by {error:e}");
        let ours = x[3].hypot(x[5]);
        assert!(
            (ours - amplitude).abs() < 1e-6 * amplitude,
            "Ω = {omega}: x2 amplitude {ours} vs NLvib's {amplitude}"
        );
    }
}

/// The document of a trace of the shipped file from Ω = `from` to `to` at H = 21 with the mean
/// and even harmonics, default samples, no stability.
fn traced(from: f64, to: f64) -> Document {
    let path = data("data/models/nlvib/03_unilateral_spring.toml");
    // The paper's request with the file's model in it (its overrides, harmonics and parity).
    let request = TraceRequest {
        model: Model::File {
            model: ModelFile::from_path(&path).unwrap(),
            source: path.display().to_string(),
        },
        overrides: Overrides::default(),
        harmonics: Harmonics::Fixed(H),
        even: true,
        ..common::paper_request((0.01, 0.01), H, (from, to), false)
    };
    trace(&request, Hooks::default()).unwrap().document
}

/// Through both grazing points, each way: the sampled kink turns Ω back and forth by up to
/// 1e-4 relative at hundreds of corners, which are one turn per band
/// (`Settings::corner_fold_band`): the two folds left are NLvib's turning points, the peak
/// fold the highest Ω the branch reaches (NLvib's golden section stops on a corner 6.6e-7
/// below it), the grazing fold the corner where x1 reaches the gap. The largest x2 amplitude of
/// the points is NLvib's peak to the zigzag's scale: the amplitude zigzags too, and NLvib's
/// peak is one of its corners.
#[test]
#[ignore = "two traces through ~480 corners, about 4 min of CPU each"]
fn the_trace_goes_through_the_grazing_points_with_nlvibs_two_turning_points() {
    let reference = reference();
    let turns: Vec<f64> = reference["turning_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["omega"].as_f64().unwrap())
        .collect();
    let (peak_omega, _, peak_x2) = entry(&reference["peak"]);
    for (from, to) in [(0.5, 0.8), (0.8, 0.5)] {
        let doc = traced(from, to);
        let branch = &doc.branches[0];
        assert_eq!(
            branch.stop.reason,
            StopKind::ParameterBound,
            "{from} → {to}"
        );
        let mut folds: Vec<f64> = branch
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialType::Fold)
            .map(|s| s.omega)
            .collect();
        folds.sort_by(f64::total_cmp);
        assert_eq!(folds.len(), 2, "{from} → {to}: folds {folds:?}");
        for (ours, nlvib) in folds.iter().zip(&turns) {
            assert!(
                (ours - nlvib).abs() < 1e-6 * nlvib,
                "{from} → {to}: fold at Ω = {ours}, NLvib's at {nlvib}"
            );
        }
        let (omega, x2) = branch
            .points
            .iter()
            .map(|p| (p.omega, p.amplitude.as_ref().unwrap()[1]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            (x2 - peak_x2).abs() < 5e-5 * peak_x2 && (omega - peak_omega).abs() < 1e-3,
            "{from} → {to}: largest x2 amplitude {x2} at Ω = {omega}, NLvib's peak {peak_x2} at {peak_omega}"
        );
        assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
    }
}
