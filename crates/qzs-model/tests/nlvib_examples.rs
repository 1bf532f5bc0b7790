//! NLvib's shipped examples (data/models/nlvib/) against NLvib's own numbers at the same H and N
//! (data/nlvib/NN_reference.json, made by data/nlvib/exNN_reference.m under Octave): the traced
//! branch has NLvib's turning points and peak to 1e-6 relative, and NLvib's solutions solve our
//! balance.

use continuation::Problem;
use periodic::provider::{FloquetMethod, Provider};
use qzs_model::model_file::ModelFile;
use qzs_model::response::document::{Document, SpecialType};
use qzs_model::response::request::{Harmonics, Model, TraceRequest};
use qzs_model::response::trace::{trace, Hooks, Traced};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// One example: its reference file, the Ω range traced, the DOF whose amplitude NLvib reports
/// (with that amplitude's key in the reference), and the first and largest arclength steps when
/// the defaults do not suit the example's scale of Ω.
struct Example {
    reference: &'static str,
    range: (f64, f64),
    dof: usize,
    amplitude_key: &'static str,
    steps: Option<(f64, f64)>,
}

fn json(path: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(data(path)).unwrap()).unwrap()
}

/// The example's trace at the reference's H (all harmonics, as NLvib) and N, without stability.
fn traced(example: &Example, reference: &Value) -> Traced {
    let file = reference["model_file"].as_str().unwrap();
    let model = Model::File {
        model: ModelFile::from_path(&data(file)).unwrap(),
        source: file.into(),
    };
    let harmonics = reference["harmonics"].as_u64().unwrap() as usize;
    let mut request = TraceRequest::new(model, example.range, Harmonics::Fixed(harmonics));
    request.even = true;
    request.stability = false;
    request.samples = reference["samples"].as_u64().map(|n| n as usize);
    if let Some((ds, ds_max)) = example.steps {
        (request.settings.ds_initial, request.settings.ds_max) = (ds, ds_max);
    }
    let traced = trace(&request, Hooks::default()).unwrap();
    assert_eq!(
        traced.balance.samples().map(|n| n as u64),
        reference["samples"].as_u64()
    );
    traced
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn assert_close(what: &str, ours: f64, nlvib: f64) {
    assert!(
        relative(ours, nlvib) < 1e-6,
        "{what}: {ours} vs NLvib's {nlvib} (relative {:e})",
        relative(ours, nlvib)
    );
}

fn check_against_nlvib(example: &Example) {
    let reference = json(example.reference);
    let traced = traced(example, &reference);
    let doc: &Document = &traced.document;
    let branch = &doc.branches[0];
    let key = example.amplitude_key;

    let folds: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialType::Fold)
        .collect();
    let turns = reference["turning_points"].as_array().unwrap();
    assert_eq!(folds.len(), turns.len(), "turning points");
    for turn in turns {
        let omega = turn["omega"].as_f64().unwrap();
        let fold = folds
            .iter()
            .min_by(|a, b| relative(a.omega, omega).total_cmp(&relative(b.omega, omega)))
            .unwrap();
        assert_close("fold Ω", fold.omega, omega);
        let amplitude = fold.amplitude.as_ref().unwrap()[example.dof];
        assert_close("fold amplitude", amplitude, turn[key].as_f64().unwrap());
    }

    let peak = &branch.peaks.as_ref().unwrap()[example.dof];
    assert_close(
        "peak Ω",
        peak.omega,
        reference["peak"]["omega"].as_f64().unwrap(),
    );
    assert_close(
        "peak amplitude",
        peak.amplitude,
        reference["peak"][key].as_f64().unwrap(),
    );

    let hb = &traced.balance;
    let force = hb
        .excitation(&hb.operating())
        .iter()
        .fold(0.0f64, |m, f| m.max(f.abs()));
    let mut entries = vec![&reference["peak"]];
    entries.extend(turns);
    entries.extend(reference["solutions"].as_array().unwrap());
    for entry in entries {
        let omega = entry["omega"].as_f64().unwrap();
        let state: Vec<f64> = entry["state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let p = hb.parameters_of(&hb.operating_at(omega));
        let mut r = vec![0.0; state.len()];
        hb.residual(&state, &p, &mut r);
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // NLvib solved its residual to about 1e-13 of the state's scale.
        assert!(
            norm < 1e-9 * force,
            "Ω = {omega}: residual {norm:e} at NLvib's solution (force {force})"
        );
    }
}

#[test]
fn example_01_duffing_turns_and_peaks_where_nlvib_does() {
    check_against_nlvib(&Example {
        reference: "data/nlvib/01_reference.json",
        range: (0.5, 1.6),
        dof: 0,
        amplitude_key: "amplitude",
        steps: None,
    });
}

#[test]
fn example_02_two_dof_cubic_turns_and_peaks_where_nlvib_does() {
    check_against_nlvib(&Example {
        reference: "data/nlvib/02_reference.json",
        range: (0.8, 1.4),
        dof: 0,
        amplitude_key: "x1_amplitude",
        steps: None,
    });
}

/// The beam: Ω in the hundreds, so steps on that scale (NLvib's own are 5).
const BEAM: Example = Example {
    reference: "data/nlvib/08_reference.json",
    range: (370.0, 110.0),
    dof: 14,
    amplitude_key: "tip_amplitude",
    steps: Some((1.0, 5.0)),
};

#[test]
fn example_08_beam_peaks_where_nlvib_does() {
    check_against_nlvib(&BEAM);
}

#[test]
fn the_beams_stiff_friction_is_refused_by_the_monodromy_not_integrated() {
    // ε = 6e-7 makes ∂f/∂ṡ = μN/ε = 2.5e6: RK4 would need millions of steps per period.
    let traced = traced(&BEAM, &json(BEAM.reference));
    let hb = &traced.balance;
    let point = &traced.branch.points[10];
    let provider = Provider::new(FloquetMethod::Monodromy, hb).unwrap();
    let floquet = provider.floquet(&point.x, &hb.operating_at(point.lambda));
    let why = floquet.unresolved.expect("unresolved");
    assert!(why.contains("too stiff for the monodromy"), "{why}");
}

const TWO_SPRINGS: Example = Example {
    reference: "data/nlvib/06_reference.json",
    range: (1.6, 0.8),
    dof: 0,
    amplitude_key: "q1_amplitude",
    steps: None,
};

#[test]
fn example_06_two_springs_turn_and_peak_where_nlvib_does() {
    check_against_nlvib(&TWO_SPRINGS);
    let reference = json(TWO_SPRINGS.reference);
    let traced = traced(&TWO_SPRINGS, &reference);
    let peak = &traced.document.branches[0].peaks.as_ref().unwrap()[1];
    let q2 = &reference["q2_peak"];
    assert_close("q2 peak Ω", peak.omega, q2["omega"].as_f64().unwrap());
    assert_close(
        "q2 peak amplitude",
        peak.amplitude,
        q2["q2_amplitude"].as_f64().unwrap(),
    );
}

#[test]
fn example_06_stability_by_hill_is_the_monodromys_at_every_point() {
    let traced = traced(&TWO_SPRINGS, &json(TWO_SPRINGS.reference));
    let hb = &traced.balance;
    let hill = Provider::new(FloquetMethod::Hill, hb).unwrap();
    let monodromy = Provider::new(FloquetMethod::Monodromy, hb).unwrap();
    let (mut unstable, mut differ) = (0, Vec::new());
    for point in &traced.branch.points {
        let operating = hb.operating_at(point.lambda);
        let by_hill = hill.floquet(&point.x, &operating);
        let by_monodromy = monodromy.floquet(&point.x, &operating);
        unstable += usize::from(by_monodromy.stable() == Some(false));
        if by_hill.label() != by_monodromy.label() {
            differ.push((point.lambda, by_hill.label(), by_monodromy.label()));
        }
    }
    // The branch between its two folds is unstable.
    assert!(unstable > 0);
    assert!(differ.is_empty(), "{differ:?}");
}
