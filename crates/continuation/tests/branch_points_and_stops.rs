//! Branch points and switching, closed loops, stop reasons, settings validation, serde.
use continuation::{
    switch_branch, Branch, Continuation, ContinuationError, Direction, Problem, Settings, Side,
    SpecialKind, StopReason,
};
use continuation::{MatMut, Monitors};

/// Writes the column-major entries `v` into the 2 × 2 `jx`.
fn fill(mut jx: MatMut<'_, f64>, v: [f64; 4]) {
    jx[(0, 0)] = v[0];
    jx[(1, 0)] = v[1];
    jx[(0, 1)] = v[2];
    jx[(1, 1)] = v[3];
}

/// Pitchfork x(λ − x²) = 0 with 2y − x² = 0: trivial branch x = y = 0, BP at λ* = 0, second
/// branch λ = x², y = x²/2.
struct Pitchfork;
impl Problem for Pitchfork {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let l = p[0];
        out[0] = x[0] * (l - x[0] * x[0]);
        out[1] = 2.0 * x[1] - x[0] * x[0];
    }
    fn jacobian(&self, x: &[f64], p: &[f64], jx: MatMut<'_, f64>) {
        let l = p[0];
        fill(jx, [l - 3.0 * x[0] * x[0], -2.0 * x[0], 0.0, 2.0]);
    }
    fn parameter_derivative(&self, x: &[f64], _p: &[f64], _k: usize, jl: &mut [f64]) {
        jl.copy_from_slice(&[x[0], 0.0]);
    }
}

/// x² + λ² = 1, 2y − x = 0 (a circle; with a monitor g = x − c).
struct Circle {
    c: f64,
}
impl Problem for Circle {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let l = p[0];
        out[0] = x[0] * x[0] + l * l - 1.0;
        out[1] = 2.0 * x[1] - x[0];
    }
    fn jacobian(&self, x: &[f64], _p: &[f64], jx: MatMut<'_, f64>) {
        fill(jx, [2.0 * x[0], -1.0, 0.0, 2.0]);
    }
    fn parameter_derivative(&self, _x: &[f64], p: &[f64], _k: usize, jl: &mut [f64]) {
        let l = p[0];
        jl.copy_from_slice(&[2.0 * l, 0.0]);
    }
}
impl Monitors for Circle {
    fn count(&self) -> usize {
        1
    }
    fn values(&self, x: &[f64], _p: &[f64], out: &mut [f64]) {
        out[0] = x[0] - self.c;
    }
    fn name(&self, k: usize) -> String {
        format!("monitor{k}")
    }
}

/// x² − λ³ = 0 (cusp at the origin, no solutions for λ < 0), 2y − x = 0.
struct Cusp;
impl Problem for Cusp {
    fn dim(&self) -> usize {
        2
    }
    fn residual(&self, x: &[f64], p: &[f64], out: &mut [f64]) {
        let l = p[0];
        out[0] = x[0] * x[0] - l * l * l;
        out[1] = 2.0 * x[1] - x[0];
    }
    fn jacobian(&self, x: &[f64], _p: &[f64], jx: MatMut<'_, f64>) {
        fill(jx, [2.0 * x[0], -1.0, 0.0, 2.0]);
    }
    fn parameter_derivative(&self, _x: &[f64], p: &[f64], _k: usize, jl: &mut [f64]) {
        let l = p[0];
        jl.copy_from_slice(&[-3.0 * l * l, 0.0]);
    }
}

fn trivial_branch() -> Branch {
    Continuation::new(&Pitchfork, Settings::default())
        .unwrap()
        .run(&[0.01, 0.01], -1.0, 1.0)
        .unwrap()
}

#[test]
fn pitchfork_branch_point_is_located() {
    let branch = trivial_branch();
    let bps: Vec<_> = branch.branch_points().collect();
    assert_eq!(bps.len(), 1);
    println!("BP λ = {:e}, accuracy {:e}", bps[0].lambda, bps[0].accuracy);
    assert!(bps[0].lambda.abs() < 1e-8);
    assert_eq!(bps[0].status, continuation::IterStatus::Converged);
    assert!(bps[0].x.iter().all(|v| v.abs() < 1e-12));
    assert_eq!(branch.folds().count(), 0);
    assert_eq!(branch.stop.reason, StopReason::ParameterBound(1.0));
}

#[test]
fn both_sides_of_the_second_branch_are_traced() {
    let branch = trivial_branch();
    let bp = branch.branch_points().next().unwrap();
    for (side, sign) in [(Side::Positive, 1.0), (Side::Negative, -1.0)] {
        let other = switch_branch(&Pitchfork, bp, Settings::default(), side, (-1.0, 1.0)).unwrap();
        assert_eq!(other.stop.reason, StopReason::ParameterBound(1.0));
        assert!(other.points.len() > 5);
        for p in &other.points[1..] {
            assert!(
                (p.x[0] * p.x[0] - p.lambda).abs() < 1e-10,
                "x² = λ violated at {p:?}"
            );
            assert!((2.0 * p.x[1] - p.x[0] * p.x[0]).abs() < 1e-10);
            assert!(p.x[0] * sign > 0.0);
        }
        assert!((other.stop.x[0] - sign).abs() < 1e-10);
    }
}

#[test]
fn switching_from_a_fold_is_refused() {
    let p = Circle { c: 2.0 };
    let branch = Continuation::new(&p, Settings::default())
        .unwrap()
        .run(&[1.0, 0.5], 0.0, 2.0);
    let branch = branch.unwrap();
    let fold = branch.folds().next().unwrap();
    let err = switch_branch(&p, fold, Settings::default(), Side::Positive, (-2.0, 2.0));
    assert!(matches!(err, Err(ContinuationError::BranchSwitch(_))));
}

#[test]
fn circle_closes_after_one_revolution() {
    let p = Circle { c: 0.3 };
    let mut cont = Continuation::new(&p, Settings::default())
        .unwrap()
        .with_monitors(&p);
    let branch = cont
        .run_bounded(&[1.0, 0.5], 0.0, Direction::Increasing, (-2.0, 2.0))
        .unwrap();
    assert_eq!(branch.stop.reason, StopReason::ClosedLoop);
    assert!(branch.stop.lambda.abs() < 0.1 && (branch.stop.x[0] - 1.0).abs() < 0.01);
    let mut folds: Vec<f64> = branch.folds().map(|f| f.lambda).collect();
    folds.sort_by(f64::total_cmp);
    assert_eq!(folds.len(), 2);
    assert!((folds[0] + 1.0).abs() < 1e-10 && (folds[1] - 1.0).abs() < 1e-10);
    // g = x − 0.3 vanishes at λ = ±√(1 − 0.09), once each.
    let events: Vec<_> = branch.events().collect();
    assert_eq!(events.len(), 2);
    let exact = (1.0f64 - 0.09).sqrt();
    for e in events {
        assert!(matches!(e.kind, SpecialKind::Event { index: 0, .. }));
        assert!(
            (e.lambda.abs() - exact).abs() < 1e-10,
            "event at {}",
            e.lambda
        );
    }
    // One revolution: arclength of the curve (x, x/2, λ) is that of an ellipse, between 2π and 2π·1.12.
    let length: f64 = branch.points.iter().map(|p| p.ds).sum();
    assert!(length > 2.0 * std::f64::consts::PI && length < 2.0 * std::f64::consts::PI * 1.12);
}

#[test]
fn min_step_stop_reports_last_residual() {
    let settings = Settings {
        ds_min: 1e-6,
        ..Settings::default()
    };
    let branch = Continuation::new(&Cusp, settings)
        .unwrap()
        .run(&[1.0, 0.5], 1.0, -1.0)
        .unwrap();
    assert_eq!(branch.stop.reason, StopReason::MinStep);
    assert!(
        branch.stop.lambda < 0.05 && branch.stop.lambda >= 0.0,
        "{:?}",
        branch.stop
    );
    assert!(branch.stop.residual_norm.is_finite() && branch.stop.residual_norm > 0.0);
}

#[test]
fn max_steps_stop_reports_last_residual() {
    let settings = Settings {
        max_steps: 5,
        ..Settings::default()
    };
    let branch = Continuation::new(&Cusp, settings)
        .unwrap()
        .run(&[1.0, 0.5], 1.0, 2.0)
        .unwrap();
    assert_eq!(branch.stop.reason, StopReason::MaxSteps);
    assert_eq!(branch.points.len(), 6);
    let last = branch.points.last().unwrap();
    assert_eq!(branch.stop.residual_norm, last.residual_norm);
    assert!(last.residual_norm < 1e-10);
    assert!((last.x[0] - last.lambda.powf(1.5)).abs() < 1e-10);
}

#[test]
fn bad_inputs_are_errors() {
    for bad in [
        Settings {
            ds_initial: -0.1,
            ..Settings::default()
        },
        Settings {
            ds_min: 1.0,
            ..Settings::default()
        },
        Settings {
            residual_tol: f64::NAN,
            ..Settings::default()
        },
        Settings {
            newton_max_iter: 0,
            ..Settings::default()
        },
        Settings {
            max_tangent_angle: 2.0,
            ..Settings::default()
        },
    ] {
        assert!(matches!(
            Continuation::new(&Cusp, bad),
            Err(ContinuationError::Settings(_))
        ));
    }
    let mut c = Continuation::new(&Cusp, Settings::default()).unwrap();
    assert!(matches!(
        c.run(&[1.0], 1.0, 2.0),
        Err(ContinuationError::Dimension { .. })
    ));
    assert!(matches!(
        c.run(&[1.0, 0.5], 1.0, 1.0),
        Err(ContinuationError::InvalidRange(_))
    ));
    // No solution at λ = −1.
    assert!(matches!(
        c.run(&[1.0, 0.5], -1.0, 1.0),
        Err(ContinuationError::StartFailed { .. })
    ));
}

#[test]
fn branch_round_trips_through_json() {
    let branch = trivial_branch();
    let json = serde_json::to_string(&branch).unwrap();
    let back: Branch = serde_json::from_str(&json).unwrap();
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
    assert_eq!(back.points.len(), branch.points.len());
    assert_eq!(back.special_points.len(), 1);
    assert_eq!(back.stop, branch.stop);
}
