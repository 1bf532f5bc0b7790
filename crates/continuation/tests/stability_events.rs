//! Stability changes: detection by the unstable count, location to 1e-8 and classification, on
//! problems whose Floquet multipliers are given functions of the branch.

use continuation::{
    ChangeKind, Continuation, Floquet, FloquetProvider, MatMut, Problem, Settings, Stability,
};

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
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        out[0] = x[0] - p[0];
    }
    fn jacobian(&self, _x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
        jx[(0, 0)] = 1.0;
    }
    fn parameter_derivative(&self, _x: &[f64], _p: &[f64], _k: usize, jl: &mut [f64]) {
        jl[0] = -1.0;
    }
}

impl FloquetProvider for Scripted {
    fn floquet(&self, x: &[f64], _p: &[f64]) -> Option<Floquet> {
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
        Floquet::new(m, vec![1e-13; 6]).ok()
    }
}

#[test]
fn every_change_is_located_and_classified() {
    let b = Continuation::new(&Scripted, Settings::default())
        .unwrap()
        .with_floquet(&Scripted)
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
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        out[0] = x[0] * x[0] - p[0];
    }
    fn jacobian(&self, x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
        jx[(0, 0)] = 2.0 * x[0];
    }
    fn parameter_derivative(&self, _x: &[f64], _p: &[f64], _k: usize, jl: &mut [f64]) {
        jl[0] = -1.0;
    }
}

impl FloquetProvider for FoldProblem {
    fn floquet(&self, x: &[f64], _p: &[f64]) -> Option<Floquet> {
        Floquet::new(vec![(x[0].exp(), 0.0), (0.5, 0.0)], vec![1e-13; 2]).ok()
    }
}

#[test]
fn a_multiplier_through_one_at_a_tangent_fold_is_a_fold() {
    let b = Continuation::new(&FoldProblem, Settings::default())
        .unwrap()
        .with_floquet(&FoldProblem)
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
    let f = Floquet::new(vec![(1.0 + 1e-12, 0.0), (0.5, 0.0)], vec![1e-10, 1e-10]).unwrap();
    assert_eq!(
        (f.unstable, f.marginal, f.label()),
        (0, true, Stability::Marginal)
    );
    assert_eq!(f.stable(), None);
}

/// Two decoupled DOFs x_i − λ = 0, each with its own multiplier exp(x_i − λ_i) (real, through +1
/// at λ = λ_i), plus a complex pair per DOF, |μ| = exp(x_i − ν_i), through the circle at ν_i.
/// Equal λ_i (ν_i) are a symmetric pair of DOFs: a double crossing.
struct TwoDofs {
    real_at: [f64; 2],
    pair_at: [f64; 2],
}

impl Problem for TwoDofs {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        out[0] = x[0] - p[0];
        out[1] = x[1] - p[0];
    }
    fn jacobian(&self, _x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
        jx.fill(0.0);
        jx[(0, 0)] = 1.0;
        jx[(1, 1)] = 1.0;
    }
    fn parameter_derivative(&self, _x: &[f64], _p: &[f64], _k: usize, jl: &mut [f64]) {
        jl.copy_from_slice(&[-1.0, -1.0]);
    }
}

impl FloquetProvider for TwoDofs {
    fn floquet(&self, x: &[f64], _p: &[f64]) -> Option<Floquet> {
        let mut m = Vec::new();
        for ((xi, real_at), pair_at) in x.iter().zip(self.real_at).zip(self.pair_at) {
            m.push(((xi - real_at).exp(), 0.0));
            let r = (xi - pair_at).exp();
            m.extend([polar(r, 1.0), polar(r, -1.0)]);
        }
        Floquet::new(m, vec![1e-13; 6]).ok()
    }
}

fn changes(p: &TwoDofs) -> Vec<(ChangeKind, f64, usize, usize, usize)> {
    let b = Continuation::new(p, Settings::default())
        .unwrap()
        .with_floquet(p)
        .run(&[0.0, 0.0], 0.0, 1.0)
        .unwrap();
    b.stability_changes
        .iter()
        .map(|c| {
            let counts = (c.unstable_before, c.unstable_after, c.multiplicity);
            (c.at.kind, c.at.lambda, counts.0, counts.1, counts.2)
        })
        .collect()
}

fn assert_changes(
    got: &[(ChangeKind, f64, usize, usize, usize)],
    want: &[(ChangeKind, f64, usize, usize, usize)],
) {
    println!("{got:?}");
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert_eq!((g.0, g.2, g.3, g.4), (w.0, w.2, w.3, w.4), "{g:?} vs {w:?}");
        assert!((g.1 - w.1).abs() < 1e-8, "{g:?} vs {w:?}");
    }
}

#[test]
fn a_double_crossing_is_one_point_of_multiplicity_two() {
    // Symmetric DOFs: two real multipliers through +1 at λ = 0.3 are one branch point (×2), two
    // complex pairs through the circle at 0.6 one Neimark–Sacker point (×2, four multipliers).
    let p = TwoDofs {
        real_at: [0.3, 0.3],
        pair_at: [0.6, 0.6],
    };
    assert_changes(
        &changes(&p),
        &[
            (ChangeKind::BranchPoint, 0.3, 0, 2, 2),
            (ChangeKind::NeimarkSacker, 0.6, 2, 6, 2),
        ],
    );
}

#[test]
fn close_but_distinct_crossings_stay_two_points() {
    // 1e-8 apart: 100 times the location tolerance (10 times the coincidence limit
    // COINCIDENT·stability_tol = 1e-9), so each is its own point of multiplicity 1.
    let p = TwoDofs {
        real_at: [0.3, 0.3 + 1e-8],
        pair_at: [0.6, 0.6 + 1e-8],
    };
    assert_eq!(
        continuation::floquet::COINCIDENT * Settings::default().stability_tol,
        1e-9
    );
    assert_changes(
        &changes(&p),
        &[
            (ChangeKind::BranchPoint, 0.3, 0, 1, 1),
            (ChangeKind::BranchPoint, 0.3 + 1e-8, 1, 2, 1),
            (ChangeKind::NeimarkSacker, 0.6, 2, 4, 1),
            (ChangeKind::NeimarkSacker, 0.6 + 1e-8, 4, 6, 1),
        ],
    );
}
