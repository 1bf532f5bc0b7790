//! Hill stability of the hexapod: time per point for H = 1 and H = 7, and the whole ζ = 0.01,
//! H = 1 trace from Ω = 0.01 to 10 with stability at every accepted point (goal < 0.3 s).
//! The monodromy provider in the same run as the traces without stability (goals ≤ 3× and
//! ≤ 2×): the hexapod at ζ = 0.01, H = 17, Ω 0.045 → 0.3, and the strut model at H = 7,
//! Ω 0.2 → 3. (Hill on the H = 17 run takes ~100 s, too long for a benchmark: docs/stability.md.)
//! The whole process of the H = 17 case with and without stability, traced both ways
//! (`whole trace`, goal ≤ 2×).

use continuation::{Continuation, Settings};
use criterion::{criterion_group, criterion_main, Criterion};
use periodic::balance::HarmonicBalance;
use periodic::hill::Hill;
use periodic::layout::HarmonicLayout;
use periodic::monodromy::Monodromy;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::response::document::Overrides;
use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use qzs_model::response::trace::{trace, Hooks};
use qzs_model::stability::Landings;
use qzs_model::strut::StrutLaw;
use qzs_model::strut_model::StrutModel;
use std::hint::black_box;
use std::time::Instant;

fn hexapod(zeta: f64, h: usize) -> HarmonicBalance<StrutLaw> {
    let mut params = Params::paper();
    params.zeta = [zeta; 6];
    let layout = HarmonicLayout {
        max_harmonic: h,
        odd_only: true,
    };
    HarmonicBalance::new(platform(&params), layout).expect("paper set-up")
}

fn stability(c: &mut Criterion) {
    for h in [1, 7] {
        let hb = hexapod(0.01, h);
        let hill = Hill::new(&hb).expect("hill");
        let op = hb.operating_at(2.0);
        let x = hb.low_frequency_guess(&op);
        let clock = Instant::now();
        let reps = if h == 1 { 200 } else { 5 };
        for _ in 0..reps {
            black_box(hill.floquet(&x, &op));
        }
        let per = clock.elapsed().as_secs_f64() / reps as f64;
        println!("Hill per point, hexapod H = {h}: {:.3} ms", per * 1e3);
        c.bench_function(&format!("hill per point, hexapod H = {h}"), |b| {
            b.iter(|| black_box(hill.floquet(&x, &op)))
        });
    }
    let hb = hexapod(0.01, 1);
    let hill = Hill::new(&hb).expect("hill");
    let start = hb.low_frequency_guess(&hb.operating_at(0.01));
    let run = || {
        Continuation::new(&hb, Settings::default())
            .map(|engine| engine.with_floquet(&hill))
            .and_then(|mut engine| engine.run(&start, 0.01, 10.0))
            .expect("trace")
    };
    let clock = Instant::now();
    let branch = run();
    let elapsed = clock.elapsed().as_secs_f64();
    println!(
        "zeta = 0.01, H = 1 trace with stability: {} points, {} folds, {} stability changes; {:.1} ms",
        branch.points.len(),
        branch.folds().count(),
        branch.stability_changes.len(),
        elapsed * 1e3
    );
    let mut group = c.benchmark_group("trace with stability");
    group.sample_size(10);
    group.bench_function("hexapod zeta = 0.01, H = 1, 0.01..10", |b| {
        b.iter(|| black_box(run()))
    });
    group.finish();
}

/// Traces `hb` from `from` to `to` (from `start`) without stability and with the monodromy
/// provider, in one criterion group.
fn with_and_without(
    c: &mut Criterion,
    name: &str,
    hb: &HarmonicBalance<StrutLaw>,
    start: &[f64],
    (from, to): (f64, f64),
    settings: &Settings,
) {
    let mono = Monodromy::new(hb);
    let run = |floquet: bool| {
        Continuation::new(hb, settings.clone())
            .map(|engine| match floquet {
                true => engine.with_floquet(&mono),
                false => engine,
            })
            .and_then(|mut engine| engine.run(start, from, to))
            .expect("trace")
    };
    let clock = Instant::now();
    let plain = run(false);
    let without = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let branch = run(true);
    let with = clock.elapsed().as_secs_f64();
    println!(
        "{name}: {} points; without stability {:.1} ms, with the monodromy {:.1} ms ({:.2}x), {} stability changes",
        plain.points.len(),
        without * 1e3,
        with * 1e3,
        with / without,
        branch.stability_changes.len()
    );
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    group.bench_function("without stability", |b| b.iter(|| black_box(run(false))));
    group.bench_function("monodromy", |b| b.iter(|| black_box(run(true))));
    group.finish();
}

fn monodromy(c: &mut Criterion) {
    let hb = hexapod(0.01, 17);
    let start = hb.enriched_start(&hb.operating_at(0.045)).expect("start");
    let settings = Settings {
        max_steps: 100_000,
        ..Settings::default()
    };
    with_and_without(
        c,
        "hexapod zeta = 0.01, H = 17, 0.045..0.3",
        &hb,
        &start,
        (0.045, 0.3),
        &settings,
    );
    let layout = HarmonicLayout {
        max_harmonic: 7,
        odd_only: true,
    };
    let hb = StrutModel::default().balance(layout).expect("strut model");
    let start = hb.low_frequency_guess(&hb.operating_at(0.2));
    with_and_without(
        c,
        "strut model H = 7, 0.2..3",
        &hb,
        &start,
        (0.2, 3.0),
        &Settings::default(),
    );
}

/// The whole process (`response::trace`: the traced branch, its checked labels, the
/// `stability_unresolved` spot checks and the predicted jumps with the default `--landings none`)
/// of the hexapod at ζ = 0.01, H = 17, traced up (0.045 → 0.3) and down (0.3 → 0.045), with and
/// without stability (goal: with ≤ 2× without, docs/stability.md).
fn whole_trace(c: &mut Criterion) {
    let request = |(from, to): (f64, f64), stability: bool| {
        let mut params = Params::paper();
        params.zeta = [0.01; 6];
        TraceRequest {
            model: Model::Hexapod {
                params,
                source: "paper".into(),
            },
            overrides: Overrides {
                zeta: Some(0.01),
                ..Default::default()
            },
            from,
            to,
            harmonics: Harmonics::Fixed(17),
            even: false,
            kinematics: StrutKinematics::Small,
            stability,
            floquet: None,
            landings: Landings::None,
            linear_counterpart: false,
            time_domain_points: None,
            samples: None,
            settings: Settings {
                max_steps: 100_000,
                ..Settings::default()
            },
            vary: None,
        }
    };
    let mut group = c.benchmark_group("whole trace, hexapod zeta = 0.01, H = 17");
    group.sample_size(10);
    for (name, range) in [("up", (0.045, 0.3)), ("down", (0.3, 0.045))] {
        for stability in [false, true] {
            let request = request(range, stability);
            let clock = Instant::now();
            let traced = trace(&request, Hooks::default()).expect("trace");
            println!(
                "{name}, stability {stability}: {} points, {} warnings, {:.2} s",
                traced.branch.points.len(),
                traced.document.warnings.len(),
                clock.elapsed().as_secs_f64()
            );
            let label = format!(
                "{name}, {}",
                if stability {
                    "with stability"
                } else {
                    "without"
                }
            );
            group.bench_function(&label, |b| {
                b.iter(|| black_box(trace(&request, Hooks::default()).expect("trace")))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, stability, monodromy, whole_trace);
criterion_main!(benches);
