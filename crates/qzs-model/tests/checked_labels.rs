//! Stability labels that can be trusted: every point labelled stable or unstable meets
//! Liouville's formula (Π μ_i = exp(−Σ_d 2ζ_d T) for constant damping) to 1e-4 relative, 1e-8
//! where Hill's method gave the label; every sampled label equals that of the exact periodic
//! orbit (the project's shooting from the balance orbit, `stability::confirm::shoot`) or lies in
//! a `stability_unresolved` warning's range. Cases: the strut model ẍ + 0.02ẋ + x³ = 0.5 cos Ωt,
//! Ω 0.2 → 3, at H = 7 and H = 15 with the default Floquet method (at H = 15 no range may be
//! warned of), and the hexapod at ζ = 0.01, η = 1 %, H = 5, Ω 0.045 → 0.3 with Hill's method.

mod common;
use common::paper_request;
use continuation::{Branch, SpecialKind, Stability};
use periodic::provider::FloquetMethod;
use qzs_model::response::document::WarningDoc;
use qzs_model::response::request::{Harmonics, Model, TraceRequest};
use qzs_model::response::trace::{trace, Hooks};
use qzs_model::stability::confirm::{shoot, ShootingSettings};
use qzs_model::strut_model::StrutModel;
use rayon::prelude::*;

/// Samples shot per branch, evenly in point index.
const SAMPLES: usize = 60;
/// A sample may disagree with shooting this close (relative in Ω) to a located stability change
/// or fold of the balance: there the truncation moves the change between the balance orbit and
/// the exact one (the same window within which `response::resolution` takes a spot check's
/// difference for a moved change).
const NEAR_CHANGE: f64 = 5e-3;

fn strut_request(h: usize) -> TraceRequest {
    let model = Model::Strut {
        model: StrutModel {
            force: 0.5,
            ..StrutModel::default()
        },
        source: "test".into(),
    };
    TraceRequest::new(model, (0.2, 3.0), Harmonics::Fixed(h))
}

/// What the check of one trace found.
struct Found {
    points: usize,
    unresolved_ranges: usize,
    disagreements: usize,
}

/// Traces `request` and checks its labels (module documentation); `zeta_sum` is Σ_d 2ζ_d.
fn check(request: &TraceRequest, zeta_sum: f64) -> Found {
    let traced = trace(request, Hooks::default()).expect("trace");
    let (hb, branch) = (&traced.balance, &traced.branch);
    let ranges: Vec<&WarningDoc> = traced
        .document
        .warnings
        .iter()
        .filter(|w| w.kind == "stability_unresolved")
        .collect();
    for w in &ranges {
        println!("warning {:?}: {}", w.range, w.message);
    }
    let warned = |omega: f64| {
        ranges
            .iter()
            .any(|w| w.range[0] <= omega && omega <= w.range[1])
    };
    for p in &branch.points {
        let f = p.floquet.as_ref().expect("Floquet data at every point");
        let label = f.label();
        if matches!(label, Stability::Unresolved) {
            assert!(
                warned(p.lambda),
                "unresolved at Ω = {} outside every warning",
                p.lambda
            );
            continue;
        }
        // Liouville's formula, computed here from the multipliers and ζ alone.
        let (mut log, mut phase) = (0.0, 0.0);
        for &(re, im) in &f.multipliers {
            log += re.hypot(im).ln();
            phase += im.atan2(re);
        }
        let excess = log + zeta_sum * std::f64::consts::TAU / p.lambda;
        let residual = (excess.exp() * phase.cos() - 1.0).hypot(excess.exp() * phase.sin());
        let allowed = match f.method.as_deref() {
            Some("hill") => 1e-8,
            Some("monodromy") => 1e-4,
            other => panic!("no method recorded: {other:?}"),
        };
        assert!(
            residual <= allowed,
            "Ω = {}: {label:?} by {:?} misses Liouville by {residual:e}",
            p.lambda,
            f.method
        );
    }
    let disagreements = against_shooting(hb, branch, &warned);
    Found {
        points: branch.points.len(),
        unresolved_ranges: ranges.len(),
        disagreements,
    }
}

/// Shoots the exact orbit at evenly spaced samples of `branch`; every converged sample's count
/// of unstable multipliers must equal the balance's, unless the sample is `warned` of or within
/// [`NEAR_CHANGE`] of a located change. Returns the number of disagreements that were excused.
fn against_shooting(
    hb: &periodic::balance::HarmonicBalance<qzs_model::strut::StrutLaw>,
    branch: &Branch,
    warned: &dyn Fn(f64) -> bool,
) -> usize {
    let n = branch.points.len();
    let samples: Vec<usize> = (0..SAMPLES).map(|k| k * (n - 1) / (SAMPLES - 1)).collect();
    let settings = ShootingSettings::default();
    let shots: Vec<_> = samples
        .par_iter()
        .map(|&i| {
            let p = &branch.points[i];
            (p, shoot(hb, &p.x, p.lambda, &settings))
        })
        .collect();
    let changes: Vec<f64> = branch
        .stability_changes
        .iter()
        .map(|c| c.at.lambda)
        .chain(
            branch
                .special_points
                .iter()
                .filter(|s| !matches!(s.kind, SpecialKind::Event { .. }))
                .map(|s| s.lambda),
        )
        .collect();
    let near_change = |omega: f64| changes.iter().any(|c| (c - omega).abs() <= NEAR_CHANGE * c);
    let (mut converged, mut outside, mut excused) = (0, 0, 0);
    for (p, shot) in &shots {
        outside += usize::from(!warned(p.lambda));
        let Some(exact) = shot.unstable else {
            continue;
        };
        converged += usize::from(!warned(p.lambda));
        let f = p.floquet.as_ref().unwrap();
        if f.label() == Stability::Unresolved || exact == f.unstable {
            continue;
        }
        assert!(
            warned(p.lambda) || near_change(p.lambda),
            "Ω = {}: balance {} unstable by {:?}, exact orbit {exact} (multipliers {:?})",
            p.lambda,
            f.unstable,
            f.method,
            f.multipliers
        );
        excused += 1;
    }
    // Outside the warned ranges shooting converges to the balance's orbit except next to folds
    // (and, on the hexapod at H = 5, where it lands farther than 1e-2 from the balance orbit:
    // 37 of 48 converged).
    println!("{converged} of {outside} unwarned shots converged");
    assert!(
        converged * 4 >= outside * 3,
        "{converged} of {outside} shots converged"
    );
    excused
}

#[test]
fn strut_model_at_h7_labels_are_checked() {
    let found = check(&strut_request(7), 0.02);
    println!(
        "H = 7: {} points, {} warned ranges, {} excused disagreements",
        found.points, found.unresolved_ranges, found.disagreements
    );
}

#[test]
fn strut_model_at_h15_labels_are_right_and_unwarned() {
    let found = check(&strut_request(15), 0.02);
    assert_eq!(found.unresolved_ranges, 0);
}

#[test]
fn hexapod_at_h5_with_hill_labels_are_checked() {
    let mut request = paper_request((0.01, 0.01), 5, (0.045, 0.3), true);
    request.floquet = Some(FloquetMethod::Hill);
    let found = check(&request, 6.0 * 0.02);
    println!(
        "hexapod H = 5: {} points, {} warned ranges, {} excused disagreements",
        found.points, found.unresolved_ranges, found.disagreements
    );
}
