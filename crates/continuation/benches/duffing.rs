//! Traces the single Duffing oscillator (first harmonic, ζ = 0.01, γ = 1, F = 0.05) over
//! Ω ∈ [0.01, 10] and reports points and µs per accepted step.
#[path = "../tests/common/mod.rs"]
mod common;

use common::Duffing;
use continuation::{Continuation, Settings};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Instant;

fn trace() -> continuation::Branch {
    let p = Duffing::standard();
    Continuation::new(&p, Settings::default())
        .unwrap()
        .run(&[0.4, 0.0], 0.01, 10.0)
        .unwrap()
}

fn bench(c: &mut Criterion) {
    let branch = trace();
    let steps = branch.points.len() - 1;
    let reps = 200;
    let start = Instant::now();
    for _ in 0..reps {
        black_box(trace());
    }
    let per_run = start.elapsed().as_secs_f64() / reps as f64;
    println!(
        "duffing H=1: {} points, {} folds, stop {:?}; {:.1} µs per run, {:.3} µs per accepted step",
        branch.points.len(),
        branch.folds().count(),
        branch.stop.reason,
        per_run * 1e6,
        per_run * 1e6 / steps as f64
    );
    c.bench_function("duffing_h1_branch", |b| b.iter(|| black_box(trace())));
}

criterion_group!(benches, bench);
criterion_main!(benches);
