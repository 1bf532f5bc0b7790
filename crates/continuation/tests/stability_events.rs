//! Stability changes: detection by the unstable count, location to 1e-8 and classification, on
//! problems whose Floquet multipliers are given functions of the branch.

use continuation::{ChangeKind, Continuation, Floquet, Problem, Settings, Stability};
use nalgebra::DMatrix;

/// x = λ (x = λ² − ... no fold) with multipliers: a real one crossing +1 at λ = 0.3, one crossing
/// −1 at λ = 0.5, and two complex pairs crossing the unit circle at λ = 0.7 and 0.7 + 1e-6.
struct Scripted;

fn polar(r: f64, angle: f64) -> (f64, f64) {
    (r * angle.cos(), r * angle.sin())
}

impl Problem for Scripted {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&self, x: &[f64], l: f64, out: &mut [f64]) {
        out[0] = x[0] - l;
    }
    fn jacobian(&self, _x: &[f64], _l: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        jx[(0, 0)] = 1.0;
        jl[0] = -1.0;
    }
    fn floquet(&self, x: &[f64], _l: f64) -> Option<Floquet> {
        let l = x[0];
        let ns1 = (l - 0.7).exp();
        let ns2 = (l - 0.7 - 1e-6).exp();
        let m = vec![
            ((l - 0.3).exp(), 0.0),
            (-(l - 0.5).exp(), 0.0),
            polar(ns1, 1.0),
            polar(ns1, -1.0),
            polar(ns2, 2.0),
            polar(ns2, -2.0),
        ];
        Some(Floquet::new(m, vec![1e-13; 6]))
    }
}

#[test]
fn every_change_is_located_and_classified() {
    let b = Continuation::new(&Scripted, Settings::default())
        .unwrap()
        .run(&[0.0], 0.0, 1.0)
        .unwrap();
    let got: Vec<_> = b
        .stability_changes
        .iter()
        .map(|c| (c.at.kind, c.at.lambda, c.unstable_before, c.unstable_after))
        .collect();
    println!("{got:?}");
    let want = [
        (ChangeKind::BranchPoint, 0.3, 0, 1),
        (ChangeKind::PeriodDoubling, 0.5, 1, 2),
        (ChangeKind::NeimarkSacker, 0.7, 2, 4),
        (ChangeKind::NeimarkSacker, 0.7 + 1e-6, 4, 6),
    ];
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!((g.0, g.2, g.3), (w.0, w.2, w.3));
        assert!((g.1 - w.1).abs() < 1e-8, "{g:?} vs {w:?}");
    }
    assert_eq!(
        b.points[0].floquet.as_ref().unwrap().label(),
        Stability::Stable
    );
    assert_eq!(b.points[0].stable, Some(true));
    assert_eq!(b.points.last().unwrap().stable, Some(false));
    // Serde round trip keeps the Floquet data and the changes.
    let json = serde_json::to_string(&b).unwrap();
    let back: continuation::Branch = serde_json::from_str(&json).unwrap();
    assert_eq!(back, b);
}

/// x² − λ = 0 (fold at λ = 0) with the multiplier exp(x): through +1 at the fold.
struct FoldProblem;

impl Problem for FoldProblem {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&self, x: &[f64], l: f64, out: &mut [f64]) {
        out[0] = x[0] * x[0] - l;
    }
    fn jacobian(&self, x: &[f64], _l: f64, jx: &mut DMatrix<f64>, jl: &mut [f64]) {
        jx[(0, 0)] = 2.0 * x[0];
        jl[0] = -1.0;
    }
    fn floquet(&self, x: &[f64], _l: f64) -> Option<Floquet> {
        Some(Floquet::new(
            vec![(x[0].exp(), 0.0), (0.5, 0.0)],
            vec![1e-13; 2],
        ))
    }
}

#[test]
fn a_multiplier_through_one_at_a_tangent_fold_is_a_fold() {
    let b = Continuation::new(&FoldProblem, Settings::default())
        .unwrap()
        .run(&[0.9], 1.0, -1.0)
        .unwrap();
    assert_eq!(b.stability_changes.len(), 1);
    let c = &b.stability_changes[0];
    assert_eq!(c.at.kind, ChangeKind::Fold);
    let fold = b.folds().next().unwrap();
    assert!((c.at.lambda - fold.lambda).abs() < 1e-8 && c.at.lambda.abs() < 1e-8);
    assert_eq!((c.unstable_before, c.unstable_after), (1, 0));
}

/// Marginal multipliers are neither stable nor unstable.
#[test]
fn marginal_within_tolerance() {
    let f = Floquet::new(vec![(1.0 + 1e-12, 0.0), (0.5, 0.0)], vec![1e-10, 1e-10]);
    assert_eq!(
        (f.unstable, f.marginal, f.label()),
        (0, true, Stability::Marginal)
    );
    assert_eq!(f.stable(), None);
}
