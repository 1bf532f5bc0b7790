//! The monodromy provider (`periodic::monodromy::Monodromy`) on the models: its multipliers
//! against Hill's where Hill is converged, the stability labels and located changes along traced
//! branches against Hill's, and the location of the changes to 1e-8.

use continuation::{Branch, ChangeKind, Continuation, FloquetProvider, Settings, Stability};
use itertools::Itertools;
use periodic::balance::HarmonicBalance;
use periodic::hill::Hill;
use periodic::layout::HarmonicLayout;
use periodic::monodromy::Monodromy;
use periodic::system::SecondOrderSystem;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::strut::StrutLaw;
use qzs_model::strut_model::StrutModel;

fn odd(h: usize) -> HarmonicLayout {
    HarmonicLayout {
        max_harmonic: h,
        odd_only: true,
    }
}

fn trace(
    hb: &HarmonicBalance<StrutLaw>,
    floquet: &dyn FloquetProvider,
    from: f64,
    to: f64,
) -> Branch {
    let x0 = hb.low_frequency_guess(&hb.operating_at(from));
    Continuation::new(hb, Settings::default())
        .unwrap()
        .with_floquet(floquet)
        .run(&x0, from, to)
        .unwrap()
}

fn logs(m: &[(f64, f64)]) -> Vec<f64> {
    let mut l: Vec<f64> = m.iter().map(|z| z.0.hypot(z.1).ln()).collect();
    l.sort_by(f64::total_cmp);
    l
}

fn labels(b: &Branch) -> Vec<(f64, Stability)> {
    b.points
        .iter()
        .map(|p| (p.lambda, p.floquet.as_ref().unwrap().label()))
        .collect()
}

/// Points whose labels differ between two traces of the same branch (same points: the Floquet
/// provider does not steer the stepping), except within `window` in Ω of a change either located.
fn disagreements(a: &Branch, b: &Branch, window: f64) -> Vec<f64> {
    assert_eq!(a.points.len(), b.points.len());
    let changes: Vec<f64> = a
        .stability_changes
        .iter()
        .chain(&b.stability_changes)
        .map(|c| c.at.lambda)
        .collect();
    labels(a)
        .iter()
        .zip_eq(labels(b))
        .filter(|(x, y)| x.1 != y.1)
        .map(|(x, _)| x.0)
        .filter(|l| changes.iter().all(|c| (c - l).abs() > window))
        .collect()
}

/// Hexapod, ζ = 0.1, H = 7: where Hill's perturbation harmonics reach the natural frequencies
/// (Ω ≥ 0.5) its multipliers and the monodromy's agree to 1e-5 in ln|μ|.
#[test]
fn hexapod_multipliers_agree_with_converged_hill() {
    let mut params = Params::paper();
    params.zeta = [0.1; 6];
    let hb = HarmonicBalance::new(platform(&params), odd(7)).unwrap();
    let (hill, mono) = (Hill::new(&hb).unwrap(), Monodromy::new(&hb));
    let branch = trace(&hb, &mono, 0.5, 3.0);
    for target in [0.5, 1.0, 2.0, 3.0] {
        let p = branch
            .points
            .iter()
            .min_by(|a, b| {
                (a.lambda - target)
                    .abs()
                    .total_cmp(&(b.lambda - target).abs())
            })
            .unwrap();
        let op = hb.operating_at(p.lambda);
        let (h, m) = (hill.floquet(&p.x, &op), mono.floquet(&p.x, &op));
        let gap = logs(&h.multipliers)
            .iter()
            .zip_eq(logs(&m.multipliers))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("Ω = {:.4}: max |Δ ln|μ|| = {gap:.2e}", p.lambda);
        assert!(gap < 1e-5, "Ω = {}: gap {gap:e}", p.lambda);
        assert_eq!(h.unstable, m.unstable);
    }
}

/// Cubic oscillator x'' + 0.1x' + x³ = cos Ωt, H = 5, 0.5 → 3.2: the monodromy's labels are
/// Hill's away from the located changes, and its folds are the tangent folds to 1e-6. (Hill's
/// multiplier is +1 exactly where the HB Jacobian is singular; the monodromy of the HB orbit,
/// which solves the equations of motion only to the truncation error, crosses +1 that close to
/// it: 1.6e-7 in Ω at the upper fold.)
#[test]
fn cubic_labels_and_folds_agree_with_hill() {
    let system = SecondOrderSystem::single_dof(0.05, 1.0, StrutLaw::Cubic { gamma: 1.0 });
    let hb = HarmonicBalance::new(system, odd(5)).unwrap();
    let (hill, mono) = (Hill::new(&hb).unwrap(), Monodromy::new(&hb));
    let (bh, bm) = (trace(&hb, &hill, 0.5, 3.2), trace(&hb, &mono, 0.5, 3.2));
    for c in &bm.stability_changes {
        println!(
            "{:?} at {:.10}, μ = {:?}",
            c.at.kind, c.at.lambda, c.multiplier
        );
    }
    let odd_ones = disagreements(&bh, &bm, 1e-4);
    assert!(odd_ones.is_empty(), "labels differ at Ω = {odd_ones:?}");
    let tangent: Vec<f64> = bm.folds().map(|f| f.lambda).collect();
    let stability: Vec<f64> = bm
        .stability_changes
        .iter()
        .filter(|c| c.at.kind == ChangeKind::Fold)
        .map(|c| c.at.lambda)
        .collect();
    assert_eq!(tangent.len(), 2);
    assert_eq!(stability.len(), 2);
    for (f, c) in tangent.iter().zip(&stability) {
        println!("tangent fold {f:.10}, stability fold {c:.10}");
        assert!((f - c).abs() < 1e-6, "fold {f} vs stability fold {c}");
    }
    for c in &bm.stability_changes {
        assert!(c.at.accuracy < 1e-8, "{c:?}");
    }
}

/// The strut model x'' + 0.02x' + x³ = 0.05 cos Ωt, H = 7, 0.2 → 3 (the strut benchmark): the
/// same changes as Hill's, the folds at the same Ω to 1e-8, the labels Hill's except between the
/// two providers' symmetry-breaking branch points. There Hill (perturbation harmonics 0..7, the
/// symmetry-breaking mode in the even ones) is off: 64 000 RK4 steps per period give
/// ln|μ| ≈ 0 at the monodromy's branch point and ln|μ| > 0.02 at Hill's.
#[test]
fn strut_model_branch_point_is_where_the_converged_monodromy_puts_it() {
    let hb = StrutModel::default().balance(odd(7)).unwrap();
    let (hill, mono) = (Hill::new(&hb).unwrap(), Monodromy::new(&hb));
    let (bh, bm) = (trace(&hb, &hill, 0.2, 3.0), trace(&hb, &mono, 0.2, 3.0));
    let kinds = |b: &Branch| {
        let mut k: Vec<(ChangeKind, f64)> = b
            .stability_changes
            .iter()
            .map(|c| (c.at.kind, c.at.lambda))
            .collect();
        k.sort_by(|a, b| a.1.total_cmp(&b.1));
        k
    };
    let (kh, km) = (kinds(&bh), kinds(&bm));
    println!("Hill {kh:?}\nmonodromy {km:?}");
    assert_eq!(kh.len(), 3);
    assert_eq!(km.len(), 3);
    for ((a, la), (b, lb)) in kh.iter().zip(&km) {
        assert_eq!(a, b);
        if *a == ChangeKind::Fold {
            assert!((la - lb).abs() < 1e-8, "fold {la} vs {lb}");
        }
    }
    let bp = |b: &Branch| {
        b.stability_changes
            .iter()
            .find(|c| c.at.kind == ChangeKind::BranchPoint)
            .unwrap()
            .at
            .clone()
    };
    let (ph, pm) = (bp(&bh), bp(&bm));
    let largest = |x: &[f64], lambda: f64| {
        let m = mono.multipliers(x, &hb.operating_at(lambda), 64_000);
        *logs(&m).last().unwrap()
    };
    let (at_hill, at_mono) = (largest(&ph.x, ph.lambda), largest(&pm.x, pm.lambda));
    println!(
        "branch point: Hill {:.8} (converged ln|μ| {at_hill:.3e}), monodromy {:.8} ({at_mono:.3e})",
        ph.lambda, pm.lambda
    );
    assert!(at_mono.abs() < 1e-7, "{at_mono:e}");
    assert!(at_hill > 0.02, "{at_hill:e}");
    let (lo, hi) = (ph.lambda.min(pm.lambda), ph.lambda.max(pm.lambda));
    let odd_ones: Vec<f64> = disagreements(&bh, &bm, 1e-4)
        .into_iter()
        .filter(|l| *l < lo || *l > hi)
        .collect();
    assert!(odd_ones.is_empty(), "labels differ at Ω = {odd_ones:?}");
}

/// Hexapod, ζ = 0.01, H = 1, Ω 0.05 → 0.2 (folds and branch points):
/// the changes located with the default floor (3e-7) and with a floor of 1e-10 are the same, at
/// the same Ω to 1e-8 (measured 2.7e-9: a change is located where the extrapolated ln|μ| crosses
/// 0; 1.1e-8 with the 3e-8 floor when it was located where ln|μ| = τ), each to 1e-8 in arclength
/// by the locator.
#[test]
fn hexapod_changes_are_located_to_1e_8() {
    let mut params = Params::paper();
    params.zeta = [0.01; 6];
    let hb = HarmonicBalance::new(platform(&params), odd(1)).unwrap();
    let start = hb.low_frequency_guess(&hb.operating_at(0.05));
    let run = |mono: &Monodromy<StrutLaw>| {
        Continuation::new(&hb, Settings::default())
            .unwrap()
            .with_floquet(mono)
            .run(&start, 0.05, 0.2)
            .unwrap()
    };
    let a = run(&Monodromy::new(&hb));
    let b = run(&Monodromy::new(&hb).with_floor(1e-10));
    println!(
        "{} points, {} changes",
        a.points.len(),
        a.stability_changes.len()
    );
    assert!(a.stability_changes.len() >= 4);
    assert_eq!(a.stability_changes.len(), b.stability_changes.len());
    for (x, y) in a.stability_changes.iter().zip(&b.stability_changes) {
        println!("{:?} {:.12} {:.12}", x.at.kind, x.at.lambda, y.at.lambda);
        assert_eq!(x.at.kind, y.at.kind);
        assert!((x.at.lambda - y.at.lambda).abs() < 1e-8);
        assert!(x.at.accuracy < 1e-8);
    }
}

/// Exact kinematics: K(t̄) is the model's ∂F̄_R/∂ū (no half-wave shortcut: δ(−u) ≠ −δ(u)). At
/// ζ = 0.1, Ω = 2 (amplitudes of a few 1e-3, so the kinematics' second-order terms are small) the
/// multipliers are those of small kinematics to 1e-4 in ln|μ|, and not identical.
#[test]
fn exact_kinematics_are_followed() {
    use periodic::elongation::Kinematics;
    use qzs_model::kinematics::ExactKinematics;
    let mut params = Params::paper();
    params.zeta = [0.1; 6];
    let full = HarmonicLayout {
        max_harmonic: 3,
        odd_only: false,
    };
    let exact = Kinematics::Exact(std::sync::Arc::new(ExactKinematics::platform(&params)));
    let hbs = [
        HarmonicBalance::new(platform(&params), full).unwrap(),
        HarmonicBalance::with_kinematics(platform(&params), full, exact).unwrap(),
    ];
    let results: Vec<_> = hbs
        .iter()
        .map(|hb| {
            let op = hb.operating_at(2.0);
            let (x, _) = hb.solve_at(hb.low_frequency_guess(&op), &op).unwrap();
            Monodromy::new(hb).analyse(&x, &op)
        })
        .collect();
    assert!(!results[1].half_wave);
    let gap = logs(&results[0].multipliers)
        .iter()
        .zip_eq(logs(&results[1].multipliers))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("small vs exact kinematics at Ω = 2: max |Δ ln|μ|| = {gap:.2e}");
    assert!(gap < 1e-4 && gap > 0.0, "{gap:e}");
}

/// Hexapod, ζ = 0.01, H = 17, Ω 0.045 → 0.08 (the low range, where T and ρT are largest): at the
/// default target most first pairs sit at the bound N = 4ρT, and there det Φ (known exactly from
/// Liouville's formula) shows the N/2 map outside the O(h⁴) regime, its error more than 16× the
/// N map's (measured 18× to 1729×, median 77×, on every 10th point). Such a pair is not
/// extrapolated, and the sampled points' multipliers meet Liouville's formula to 1e-4 without
/// integrating again.
#[test]
fn first_pairs_at_the_bound_report_the_finer_map_and_meet_liouville() {
    use qzs_model::response::request::{Harmonics, Model, TraceRequest};
    let mut params = Params::paper();
    params.zeta = [0.01; 6];
    let hb = HarmonicBalance::new(platform(&params), odd(17)).unwrap();
    // The workflow's entry (from below the range) and windowed run, without stability.
    let model = Model::Hexapod {
        params,
        source: "paper".into(),
    };
    let request = TraceRequest {
        stability: false,
        ..TraceRequest::new(model, (0.045, 0.08), Harmonics::Fixed(17))
    };
    let branch = qzs_model::response::trace::trace(&request, Default::default())
        .unwrap()
        .branch;
    let mono = Monodromy::new(&hb);
    let det_error = |x: &[f64], omega: f64, steps: usize, log: f64| {
        let m = mono.multipliers(x, &hb.operating_at(omega), steps);
        (m.iter().map(|z| z.0.hypot(z.1).ln()).sum::<f64>() - log).abs()
    };
    let (mut at_bound, mut falls) = (0, Vec::new());
    for p in branch.points.iter().step_by(10) {
        let op = hb.operating_at(p.lambda);
        let log = periodic::liouville::log_product(&hb, &p.x, &op);
        let result = mono.analyse(&p.x, &op);
        let residual = periodic::liouville::residual(&result.multipliers, log);
        assert!(residual < 1e-4, "Ω = {}: Liouville {residual:e}", p.lambda);
        if result.extrapolated {
            continue;
        }
        at_bound += 1;
        let n = result.steps;
        falls.push(det_error(&p.x, p.lambda, n / 2, log) / det_error(&p.x, p.lambda, n, log));
    }
    falls.sort_by(f64::total_cmp);
    let (least, median) = (falls[0], falls[falls.len() / 2]);
    println!(
        "{at_bound} first pairs not extrapolated; det error fell {least:.0}× to {:.0}×, median {median:.0}×",
        falls[falls.len() - 1]
    );
    assert!(at_bound >= 10, "{at_bound}");
    assert!(least > 16.0 && median > 32.0, "{falls:?}");
}
