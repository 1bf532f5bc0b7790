//! Hill stability of the hexapod: time per point for H = 1 and H = 7, and the whole ζ = 0.01,
//! H = 1 trace from Ω = 0.01 to 10 with stability at every accepted point (goal < 0.3 s).

use continuation::{Continuation, Settings};
use criterion::{criterion_group, criterion_main, Criterion};
use periodic::balance::HarmonicBalance;
use periodic::hill::Hill;
use periodic::layout::HarmonicLayout;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::strut::StrutLaw;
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

criterion_group!(benches, stability);
criterion_main!(benches);
