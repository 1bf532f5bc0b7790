//! Windowed runs (continuation::window): a path that leaves the window and comes back is kept
//! whole, one that does not is cut back onto the bound it left; up and down give the same branch.
use continuation::{
    Branch, Continuation, Direction, Floquet, FloquetProvider, MatMut, Problem, Settings,
    StopReason,
};
use std::cell::RefCell;

/// λ = x³ − 3x, with a slaved second unknown 2y − x = 0: along x the curve rises to the fold
/// λ = 2 at x = −1, falls to the fold λ = −2 at x = 1 and rises again.
struct Cubic;
impl Problem for Cubic {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        out[0] = x[0].powi(3) - 3.0 * x[0] - p[0];
        out[1] = 2.0 * x[1] - x[0];
    }
    fn jacobian(&self, x: &[f64], _p: &[f64], mut jx: MatMut<'_, f64>) {
        jx[(0, 0)] = 3.0 * x[0] * x[0] - 3.0;
        jx[(1, 0)] = -1.0;
        jx[(0, 1)] = 0.0;
        jx[(1, 1)] = 2.0;
    }
    fn parameter_derivative(&self, _x: &[f64], _p: &[f64], _k: usize, jl: &mut [f64]) {
        jl.copy_from_slice(&[-1.0, 0.0]);
    }
}

/// The root of x³ − 3x = λ by Newton from `x`.
fn root(lambda: f64, mut x: f64) -> f64 {
    for _ in 0..60 {
        x -= (x.powi(3) - 3.0 * x - lambda) / (3.0 * x * x - 3.0);
    }
    x
}

fn folds(branch: &Branch) -> Vec<f64> {
    branch.folds().map(|f| f.lambda).collect()
}

/// Every special point lies on the segment of the branch it names: within the segment's length of
/// both its ends (in (x, λ)).
fn indices_consistent(branch: &Branch) -> bool {
    let y = |x: &[f64], l: f64| -> Vec<f64> { x.iter().copied().chain([l]).collect() };
    let dist = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p - q).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    branch.special_points.iter().all(|s| {
        let (Some(a), Some(b)) = (
            branch.points.get(s.after_point),
            branch.points.get(s.after_point + 1),
        ) else {
            return false;
        };
        let (a, b, s) = (y(&a.x, a.lambda), y(&b.x, b.lambda), y(&s.x, s.lambda));
        let length = dist(&a, &b);
        dist(&s, &a) <= length && dist(&s, &b) <= length
    })
}

const WINDOW: (f64, f64) = (-1.5, 2.5);

/// Window [−1.5, 2.5], margin 2 (λ from −3 to 5): from λ = −1 on the first rising leg the path
/// passes the fold at 2, leaves the window below −1.5, turns at the fold −2 (within the margin)
/// and comes back, and leaves above 2.5 for good: the excursion is kept, points outside the
/// window included, and the branch ends on λ = 2.5 exactly, on the last leg.
#[test]
fn an_excursion_that_comes_back_is_kept_and_the_last_exit_ends_the_branch() {
    let x0 = root(-1.0, -1.9);
    let branch = Continuation::new(&Cubic, Settings::default())
        .unwrap()
        .trace_window(&[x0, x0 / 2.0], -1.0, Direction::Increasing, WINDOW)
        .unwrap()
        .branch();
    let f = folds(&branch);
    assert_eq!(f.len(), 2, "{f:?}");
    assert!(
        (f[0] - 2.0).abs() < 1e-9 && (f[1] + 2.0).abs() < 1e-9,
        "{f:?}"
    );
    assert!(branch.points.iter().any(|p| p.lambda < WINDOW.0));
    assert!(branch
        .points
        .iter()
        .all(|p| p.lambda >= -3.0 && p.lambda <= WINDOW.1));
    assert_eq!(branch.stop.reason, StopReason::ParameterBound(WINDOW.1));
    assert_eq!(branch.stop.lambda, WINDOW.1);
    assert_eq!(branch.points.last().unwrap().lambda, WINDOW.1);
    assert!((branch.stop.x[0] - root(2.5, 2.0)).abs() < 1e-9);
    assert!(indices_consistent(&branch));
    // Without a window the same start stops where the path first leaves, below.
    let plain = Continuation::new(&Cubic, Settings::default())
        .unwrap()
        .run(&[x0, x0 / 2.0], -1.0, WINDOW.1)
        .unwrap();
    assert_eq!(plain.stop.reason, StopReason::ParameterBound(-1.0));
}

/// With margin 1.2 (λ down to −1.8) the excursion below −1.5 does not reach the fold at −2
/// before the margin: it is cut back to where it left, on λ = −1.5 (the side the run started
/// from: the path left the window for good there), on the middle leg; nothing of it is kept.
/// With margin 1 the run is the run without a window.
#[test]
fn an_excursion_that_reaches_the_margin_is_cut_back_onto_the_bound() {
    let x0 = root(-1.0, -1.9);
    let run = |margin: f64| {
        let settings = Settings {
            window_margin: margin,
            ..Settings::default()
        };
        Continuation::new(&Cubic, settings)
            .unwrap()
            .trace_window(&[x0, x0 / 2.0], -1.0, Direction::Increasing, WINDOW)
            .unwrap()
            .branch()
    };
    let cut = run(1.2);
    assert_eq!(folds(&cut).len(), 1);
    assert!((folds(&cut)[0] - 2.0).abs() < 1e-9);
    assert_eq!(cut.stop.reason, StopReason::ParameterBound(WINDOW.0));
    assert_eq!(cut.stop.lambda, WINDOW.0);
    assert!((cut.stop.x[0] - root(-1.5, 0.5)).abs() < 1e-9);
    assert!(cut
        .points
        .iter()
        .all(|p| (WINDOW.0..=WINDOW.1).contains(&p.lambda)));
    assert!(indices_consistent(&cut));
    // Margin 1: the run of Continuation::run over [−1.5, 2.5], point for point.
    let none = run(1.0);
    let plain = Continuation::new(&Cubic, Settings::default())
        .unwrap()
        .run_bounded(&[x0, x0 / 2.0], -1.0, Direction::Increasing, WINDOW)
        .unwrap();
    assert_eq!(none, plain);
    assert_eq!(cut, none);
}

/// Up from the entry on −1.5 (first leg) and down from the entry on 2.5 (last leg) trace the
/// same curve the other way: the same folds, 2 and −2, the ends swapped.
#[test]
fn up_and_down_over_a_window_give_the_same_branch() {
    let engine = || Continuation::new(&Cubic, Settings::default()).unwrap();
    let (lo, hi) = WINDOW;
    let (xa, xb) = (root(lo, -1.9), root(hi, 2.0));
    let up = engine().run_window(&[xa, xa / 2.0], lo, hi).unwrap();
    let down = engine().run_window(&[xb, xb / 2.0], hi, lo).unwrap();
    let (fu, mut fd) = (folds(&up), folds(&down));
    fd.reverse();
    assert_eq!(fu.len(), 2);
    assert_eq!(fd.len(), 2);
    for (a, b) in fu.iter().zip(&fd) {
        assert!((a - b).abs() < 1e-9, "{fu:?} {fd:?}");
    }
    assert_eq!(up.stop.reason, StopReason::ParameterBound(hi));
    assert_eq!(down.stop.reason, StopReason::ParameterBound(lo));
    assert!((up.stop.x[0] - xb).abs() < 1e-9);
    assert!((down.stop.x[0] - xa).abs() < 1e-9);
}

#[test]
fn the_window_margin_is_validated() {
    for margin in [0.5, f64::NAN, f64::INFINITY] {
        let settings = Settings {
            window_margin: margin,
            ..Settings::default()
        };
        assert_eq!(settings.validate().unwrap_err().field, "window_margin");
    }
}

/// One real multiplier μ = e^{x − 0.8}: the path turns unstable at x = 0.8, λ = 0.8³ − 2.4 =
/// −1.888, inside the excursion below −1.5. Records the λ of every evaluation.
#[derive(Default)]
struct Threshold(RefCell<Vec<f64>>);
impl FloquetProvider for Threshold {
    fn floquet(&self, x: &[f64], p: &[f64]) -> Option<Floquet> {
        self.0.borrow_mut().push(p[0]);
        Floquet::new(vec![((x[0] - 0.8).exp(), 0.0)], vec![1e-13]).ok()
    }
}

/// The Floquet data of an excursion is computed only once it is kept: the kept one (margin 2)
/// has it at every point and its change located at x = 0.8 (λ = −1.888) as a run without a
/// window has it; the cut one (margin 1.2, λ down to −1.8) evaluates no point beyond the bound
/// but the first step's.
#[test]
fn an_excursion_s_stability_is_computed_only_when_it_is_kept() {
    let x0 = root(-1.0, -1.9);
    let run = |margin: f64, provider: &Threshold| {
        let settings = Settings {
            window_margin: margin,
            ..Settings::default()
        };
        Continuation::new(&Cubic, settings)
            .unwrap()
            .with_floquet(provider)
            .trace_window(&[x0, x0 / 2.0], -1.0, Direction::Increasing, WINDOW)
            .unwrap()
            .branch()
    };
    let kept_provider = Threshold::default();
    let kept = run(2.0, &kept_provider);
    assert!(kept.points.iter().all(|p| p.floquet.is_some()));
    for p in &kept.points {
        assert_eq!(p.stable, Some(p.x[0] < 0.8), "x = {}", p.x[0]);
    }
    assert_eq!(kept.stability_changes.len(), 1);
    let change = &kept.stability_changes[0].at;
    assert!((change.x[0] - 0.8).abs() < 1e-6, "{}", change.x[0]);
    assert!((change.lambda - (0.8f64.powi(3) - 2.4)).abs() < 1e-6);
    assert!(change.lambda < WINDOW.0);
    let plain = Continuation::new(&Cubic, Settings::default())
        .unwrap()
        .with_floquet(&Threshold::default())
        .run_bounded(
            &[x0, x0 / 2.0],
            -1.0,
            Direction::Increasing,
            (-3.0, WINDOW.1),
        )
        .unwrap();
    assert_eq!(plain.stability_changes.len(), 1);
    assert!((plain.stability_changes[0].at.lambda - change.lambda).abs() < 1e-9);
    let cut_provider = Threshold::default();
    let cut = run(1.2, &cut_provider);
    assert!(cut.stability_changes.is_empty());
    assert!(cut.points.iter().all(|p| p.floquet.is_some()));
    let beyond = cut_provider
        .0
        .borrow()
        .iter()
        .filter(|l| **l < WINDOW.0)
        .count();
    assert_eq!(beyond, 1, "evaluations below the bound");
    assert!(
        kept_provider
            .0
            .borrow()
            .iter()
            .filter(|l| **l < WINDOW.0)
            .count()
            > 10
    );
}
