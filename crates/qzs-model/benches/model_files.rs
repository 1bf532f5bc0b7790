//! NLvib's example 02 (data/models/nlvib/02_two_dof_cubic.toml: two masses, cubic springs, H = 7,
//! Ω 0.8 → 1.4) as `qzs-cont trace --model-file` runs it: without stability, with stability and
//! the default landings (`none`; goal ≤ 0.3 s), and once, timed, with `--landings integrate`.

use continuation::Settings;
use criterion::{criterion_group, criterion_main, Criterion};
use qzs_model::model_file::ModelFile;
use qzs_model::response::document::Overrides;
use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use qzs_model::response::trace::{trace, Hooks};
use qzs_model::stability::Landings;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// The trace request of example 02 with `stability` and `landings`.
fn example_02(stability: bool, landings: Landings) -> TraceRequest {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/models/nlvib/02_two_dof_cubic.toml");
    TraceRequest {
        model: Model::File {
            model: ModelFile::from_path(&path).expect("the shipped model file reads"),
            source: "data/models/nlvib/02_two_dof_cubic.toml".into(),
        },
        overrides: Overrides::default(),
        from: 0.8,
        to: 1.4,
        harmonics: Harmonics::Fixed(7),
        even: false,
        kinematics: StrutKinematics::Small,
        stability,
        floquet: None,
        landings,
        linear_counterpart: false,
        time_domain_points: None,
        samples: None,
        settings: Settings::default(),
    }
}

fn nlvib_example_02(c: &mut Criterion) {
    let cases = [
        ("no stability", example_02(false, Landings::None)),
        ("stability, landings none", example_02(true, Landings::None)),
        (
            "stability, landings integrate",
            example_02(true, Landings::Integrate),
        ),
    ];
    for (name, request) in &cases {
        let clock = Instant::now();
        let traced = trace(request, Hooks::default()).expect("example 02 traces");
        let jumps = traced.document.predicted_jumps.map_or(0, |j| j.len());
        println!(
            "NLvib example 02, {name}: {} points, {jumps} predicted jumps; one run {:.3} s",
            traced.document.branches[0].points.len(),
            clock.elapsed().as_secs_f64()
        );
    }
    for (name, request) in &cases[..2] {
        c.bench_function(&format!("NLvib example 02 H = 7, {name}"), |b| {
            b.iter(|| black_box(trace(request, Hooks::default()).expect("traces")))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = nlvib_example_02
}
criterion_main!(benches);
