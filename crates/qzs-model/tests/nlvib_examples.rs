//! NLvib's shipped examples (data/models/nlvib/) against NLvib's own numbers at the same H and N
//! (data/nlvib/NN_reference.json, made by data/nlvib/exNN_reference.m under Octave): the traced
//! branch has NLvib's turning points and peak to 1e-6 relative, and NLvib's solutions solve our
//! balance. Example 07 (elastic dry friction) has NLvib's solutions at fixed Ω only
//! (data/nlvib/07_solutions.json): they solve our balance, and its stability is refused.

use continuation::Problem;
use periodic::hill::Hill;
use periodic::monodromy::Monodromy;
use periodic::provider::{too_stiff_for_the_monodromy, FloquetMethod, Provider};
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
    // Known before any orbit, from the beam at rest: Hill's method is the default.
    assert!(too_stiff_for_the_monodromy(hb, 370.0));
    assert_eq!(FloquetMethod::default_for(hb, 370.0), FloquetMethod::Hill);
    let point = &traced.branch.points[10];
    let refused = Monodromy::new(hb).analyse(&point.x, &hb.operating_at(point.lambda));
    assert!(
        refused.stiff && refused.steps > 1_000_000,
        "{} steps",
        refused.steps
    );
    let provider = Provider::new(FloquetMethod::Monodromy, hb).unwrap();
    let floquet = provider.floquet(&point.x, &hb.operating_at(point.lambda));
    let why = floquet.unresolved.expect("unresolved");
    assert!(why.contains("too stiff for the monodromy"), "{why}");
    // Hill's method, the second opinion, holds the rate terms but not at H = 7 and 128 samples:
    // ∂f/∂ṡ is a pulse of height 2.5e6 and width ~ε/|s̈| at each reversal of ṡ, far narrower
    // than a sample, so its eigenvectors spread onto the highest harmonics and its check fails.
    assert!(why.contains("Hill's"), "{why}");
    let hill = Hill::new(hb)
        .unwrap()
        .analyse(&point.x, &hb.operating_at(point.lambda));
    assert!(hill.edge() > 1e-2, "edge share {:e}", hill.edge());
}

/// The state of a reference entry.
fn state(entry: &Value) -> Vec<f64> {
    entry["state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// NLvib's example 07 at its H = 7 (all harmonics) and N = 1024: two elastic dry friction
/// elements among cubic and unilateral springs.
fn example_07() -> periodic::balance::HarmonicBalance<qzs_model::strut::StrutLaw> {
    let file = "data/models/nlvib/07_multi_nonlinear_chain.toml";
    let model = Model::File {
        model: ModelFile::from_path(&data(file)).unwrap(),
        source: file.into(),
    };
    let layout = periodic::layout::HarmonicLayout {
        max_harmonic: 7,
        odd_only: false,
    };
    periodic::balance::HarmonicBalance::new(model.system(), layout)
        .unwrap()
        .with_samples(1024)
        .unwrap()
}

/// NLvib's own solutions of example 07 (Newton on its HB_residual at fixed Ω,
/// data/nlvib/07_solutions.json) solve our balance: the friction elements' march is NLvib's.
#[test]
fn example_07_nlvibs_solutions_solve_our_balance() {
    let reference = json("data/nlvib/07_solutions.json");
    assert_eq!(reference["harmonics"].as_u64(), Some(7));
    assert_eq!(reference["samples"].as_u64(), Some(1024));
    let hb = example_07();
    assert!(hb.is_hysteretic());
    let solutions = reference["solutions"].as_array().unwrap();
    assert_eq!(solutions.len(), 4);
    for entry in solutions {
        let omega = entry["omega"].as_f64().unwrap();
        let state = state(entry);
        let p = hb.parameters_of(&hb.operating_at(omega));
        let mut r = vec![0.0; state.len()];
        hb.residual(&state, &p, &mut r);
        let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // NLvib solved its residual to 5e-16; the force is 1.
        assert!(
            norm < 1e-12,
            "Ω = {omega}: residual {norm:e} at NLvib's solution"
        );
    }
    // At Ω = 0.8 the friction element on x1 slips (k times half its elongation's range exceeds
    // μN = 1: 1.09), so the march's slip branch is in the check, not only the stuck spring.
    let last = solutions.last().unwrap();
    let state = state(last);
    let omega = last["omega"].as_f64().unwrap();
    let x1: Vec<f64> = (0..1024)
        .map(|s| {
            hb.state_at(&state, omega, std::f64::consts::TAU * s as f64 / 1024.0)
                .0[0]
        })
        .collect();
    let range = x1.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
        - x1.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    assert!(
        20.0 * range / 2.0 > 1.05,
        "half range of x1 {}",
        range / 2.0
    );
}

/// The slider state of elastic dry friction is held by no Floquet method: every label of an
/// example-07 orbit is `unknown` with the reason, whichever method is asked for.
#[test]
fn example_07_stability_is_refused_with_its_reason() {
    let reference = json("data/nlvib/07_solutions.json");
    let hb = example_07();
    let entry = &reference["solutions"][0];
    let omega = entry["omega"].as_f64().unwrap();
    let state = state(entry);
    for method in [FloquetMethod::Hill, FloquetMethod::Monodromy] {
        let provider = Provider::new(method, &hb).unwrap();
        let floquet = provider.floquet(&state, &hb.operating_at(omega));
        assert_eq!(
            floquet.unresolved.as_deref(),
            Some(periodic::hysteresis::REFUSAL)
        );
        assert_eq!(floquet.label(), continuation::Stability::Unresolved);
    }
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
