//! NLvib's shipped examples (data/models/nlvib/) as `qzs-cont trace --model-file FILE --from A
//! --to B --harmonics H --even [--samples N]` runs them, at NLvib's H and N and over its range
//! (data/nlvib/NN_reference.json): with stability (default landings `none`) and without. Each
//! example is run once first and its time printed beside NLvib's own continuation under Octave
//! (`continuation_seconds`, which computes no stability). Example 02 is also run once with
//! `--landings integrate`. Example 05's nonlinear mode is run as `qzs-cont nma --model-file FILE
//! --harmonics 21 --even --samples 1024 --phase-dof q2 --start-fixed q1` does, over NLvib's
//! log10 a from -1.5 to 1.

use continuation::Settings;
use criterion::{criterion_group, criterion_main, Criterion};
use qzs_model::model_file::ModelFile;
use qzs_model::response::document::Overrides;
use qzs_model::response::nonlinear_modes::{nonlinear_modes, ModesRequest};
use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use qzs_model::response::trace::{trace, Hooks};
use qzs_model::stability::Landings;
use serde_json::Value;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// The examples: reference file, NLvib's range (from, to), and the first and largest arclength
/// steps where Ω's scale asks for other ones than the defaults (`--ds`, `--ds-max`).
type Steps = Option<(f64, f64)>;
const EXAMPLES: [(&str, (f64, f64), Steps); 4] = [
    ("01", (0.5, 1.6), None),
    ("02", (0.8, 1.4), None),
    ("06", (1.6, 0.8), None),
    ("08", (370.0, 110.0), Some((1.0, 5.0))),
];

fn reference(nn: &str) -> Value {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../data/nlvib/{nn}_reference.json"));
    serde_json::from_str(&std::fs::read_to_string(path).expect("the reference reads"))
        .expect("the reference is JSON")
}

/// The model file of the reference of example `nn`.
fn model(reference: &Value) -> Model {
    let file = reference["model_file"].as_str().expect("model_file");
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(file);
    Model::File {
        model: ModelFile::from_path(&path).expect("the shipped model file reads"),
        source: file.into(),
    }
}

/// The trace request of example `nn` with `stability` and `landings`.
fn request(
    nn: &str,
    (range, steps): ((f64, f64), Option<(f64, f64)>),
    stability: bool,
    landings: Landings,
) -> TraceRequest {
    let reference = reference(nn);
    let model = model(&reference);
    let mut settings = Settings::default();
    if let Some((ds, ds_max)) = steps {
        (settings.ds_initial, settings.ds_max) = (ds, ds_max);
    }
    TraceRequest {
        model,
        overrides: Overrides::default(),
        from: range.0,
        to: range.1,
        harmonics: Harmonics::Fixed(reference["harmonics"].as_u64().expect("H") as usize),
        even: true,
        kinematics: StrutKinematics::Small,
        stability,
        floquet: None,
        landings,
        linear_counterpart: false,
        time_domain_points: None,
        samples: reference["samples"].as_u64().map(|n| n as usize),
        settings,
        vary: None,
    }
}

fn nlvib_examples(c: &mut Criterion) {
    for (nn, range, steps) in EXAMPLES {
        let octave = reference(nn)["continuation_seconds"]
            .as_f64()
            .expect("continuation_seconds");
        let with = request(nn, (range, steps), true, Landings::None);
        let clock = Instant::now();
        let traced = trace(&with, Hooks::default()).expect("the example traces");
        let seconds = clock.elapsed().as_secs_f64();
        println!(
            "NLvib example {nn}, with stability: {} points, one run {seconds:.3} s; NLvib under Octave {octave} s ({:.0}x)",
            traced.document.branches[0].points.len(),
            octave / seconds
        );
        let without = request(nn, (range, steps), false, Landings::None);
        for (name, request) in [("stability", &with), ("no stability", &without)] {
            c.bench_function(&format!("NLvib example {nn}, {name}"), |b| {
                b.iter(|| black_box(trace(request, Hooks::default()).expect("traces")))
            });
        }
    }
    let integrate = request("02", ((0.8, 1.4), None), true, Landings::Integrate);
    let clock = Instant::now();
    let traced = trace(&integrate, Hooks::default()).expect("example 02 traces");
    println!(
        "NLvib example 02, stability, landings integrate: {} predicted jumps; one run {:.3} s",
        traced.document.predicted_jumps.map_or(0, |j| j.len()),
        clock.elapsed().as_secs_f64()
    );
}

/// Example 05's first nonlinear mode over NLvib's range, started with q1 fixed.
fn nlvib_friction_mode(c: &mut Criterion) {
    let reference = reference("05");
    let octave = reference["continuation_seconds"]
        .as_f64()
        .expect("continuation_seconds");
    let request = ModesRequest {
        phase_dof: Some(1),
        start_fixed: vec![0],
        even: true,
        samples: Some(1024),
        ..ModesRequest::new(model(&reference), 1, (10f64.powf(-1.5), 10.0), 21)
    };
    let clock = Instant::now();
    let modes = nonlinear_modes(&request, None).expect("the mode continues");
    let seconds = clock.elapsed().as_secs_f64();
    println!(
        "NLvib example 05, nonlinear mode: {} points, one run {seconds:.3} s; NLvib under Octave {octave} s ({:.0}x)",
        modes.document.points.len(),
        octave / seconds
    );
    c.bench_function("NLvib example 05, nonlinear mode", |b| {
        b.iter(|| black_box(nonlinear_modes(&request, None).expect("continues")))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = nlvib_examples, nlvib_friction_mode
}
criterion_main!(benches);
