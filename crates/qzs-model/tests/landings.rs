//! Issue 16, landings: where a slow sweep leaves the converged branch (H = 17, ζ = 0.01, η = 1 %,
//! Ω 0.045 ↔ 0.3, monodromy labels), the motion just past the exit is either a stable periodic
//! landing or classified (`stability::motion`). Here both exits lead to motion on a torus, and the
//! classification is checked against what the branch itself says: the up-sweep leaves at a
//! Neimark–Sacker point, so the torus's stroboscopic frequency must be the angle θ/2π of the
//! critical multiplier pair e^{±iθ} there. The classifier is also checked on Ueda's chaotic
//! Duffing oscillator x'' + 0.05x' + x³ = 7.5 cos t (Ueda 1979) and on a periodic motion.

mod common;
use common::converged_h17_branch;
use continuation::ChangeKind;
use periodic::provider::FloquetMethod;
use qzs_model::stability::jumps::{predict, JumpSettings};
use qzs_model::stability::motion::{classify, MotionKind, MotionSettings};
use qzs_model::strut_model::StrutModel;
use qzs_model::time_domain::{Direction, Status};

#[test]
fn converged_branch_exits_lead_to_quasi_periodic_motion_at_the_torus_frequency() {
    let (hb, branch) = converged_h17_branch();
    let settings = JumpSettings {
        floquet: FloquetMethod::Monodromy,
        ..JumpSettings::default()
    };
    let sweeps = predict(&hb, &branch, (0.045, 0.3), &settings);
    for sweep in &sweeps {
        assert!(
            !sweep.jumps.is_empty(),
            "{:?}: {:?}",
            sweep.direction,
            sweep.end
        );
        let jump = &sweep.jumps[0];
        let settled = jump.settled.as_ref().unwrap();
        let motion = settled.motion.expect("classified");
        println!(
            "{:?}: leaves at Ω = {:.6} ({:?}); at Ω = {:.6}: {:?} after {} periods, {motion:?}",
            sweep.direction, jump.omega, jump.cause, settled.omega, settled.status, settled.periods
        );
        assert_eq!(settled.status, Status::NotPeriodic);
        assert!(jump.landing().is_none());
        assert_eq!(motion.kind, MotionKind::QuasiPeriodic);
        assert!(motion.k.unwrap().abs() < 0.1, "{motion:?}");
        assert!((0.9..1.1).contains(&motion.spread_ratio), "{motion:?}");
    }
    let up = &sweeps[0];
    assert_eq!(up.direction, Direction::Up);
    let jump = &up.jumps[0];
    assert_eq!(jump.cause, ChangeKind::NeimarkSacker);
    let ns = branch
        .stability_changes
        .iter()
        .find(|c| c.at.kind == ChangeKind::NeimarkSacker && c.at.lambda == jump.omega)
        .expect("the exit is a located change");
    let theta = ns.multiplier.1.atan2(ns.multiplier.0).abs() / std::f64::consts::TAU;
    let frequency = jump
        .settled
        .as_ref()
        .unwrap()
        .motion
        .unwrap()
        .frequency
        .unwrap();
    println!("torus frequency {frequency:.5} cycles per period, θ/2π of the multiplier {theta:.5}");
    // Two bins of the 1000-period periodogram.
    assert!(
        (frequency - theta).abs() < 2e-3,
        "{frequency} against {theta}"
    );
}

/// Ueda's oscillator: the strut model with k₁ = 0, k₃ = 1, ζ = 0.025, F = 7.5 at Ω = 1, from rest.
#[test]
fn ueda_oscillator_is_chaotic() {
    let model = StrutModel {
        zeta: 0.025,
        k1: 0.0,
        k3: 1.0,
        force: 7.5,
    };
    let motion = classify(
        &model.system(),
        1.0,
        &[2.5, 0.0],
        512,
        &MotionSettings::default(),
    );
    println!("{motion:?}");
    assert_eq!(motion.kind, MotionKind::Chaotic);
    assert!(motion.k.unwrap() > 0.9, "{motion:?}");
}

/// The same oscillator at F = 0.05 (the strut model's default test case, small forcing): the
/// motion settles period-1 within the 1000 periods.
#[test]
fn weakly_forced_oscillator_is_periodic() {
    let model = StrutModel {
        force: 0.05,
        ..StrutModel::default()
    };
    let motion = classify(
        &model.system(),
        1.0,
        &[0.0, 0.0],
        256,
        &MotionSettings::default(),
    );
    assert_eq!(
        motion.kind,
        MotionKind::Periodic { period: 1 },
        "{motion:?}"
    );
}
