//! `stability::predict`: a jump only at a located point, no prediction from a branch end that is
//! not the end of the range, and a landing only where the time integration settles period-1 on a
//! stable solution of the balance (docs/stability.md, "Jumps").

mod common;

use continuation::{Branch, ChangeKind, Continuation, Settings, Stability, StopReason};
use periodic::balance::HarmonicBalance;
use periodic::hill::Hill;
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use qzs_model::stability::*;
use qzs_model::strut::StrutLaw;
use qzs_model::strut_model::StrutModel;
use qzs_model::time_domain::{sweep, Direction, Status, SweepSettings};

/// x'' + 0.1x' + x³ = cos Ωt at H = 1 with Hill, traced from `from` towards `to`.
fn cubic(from: f64, to: f64, settings: Settings) -> (HarmonicBalance<StrutLaw>, Branch) {
    let system = SecondOrderSystem::single_dof(0.05, 1.0, StrutLaw::Cubic { gamma: 1.0 });
    let hb = HarmonicBalance::new(system, HarmonicLayout::FIRST).unwrap();
    let branch = {
        let hill = Hill::new(&hb).unwrap();
        let x0 = hb.low_frequency_guess(&hb.operating_at(from));
        Continuation::new(&hb, settings)
            .unwrap()
            .with_floquet(&hill)
            .run(&x0, from, to)
            .unwrap()
    };
    (hb, branch)
}

fn of(sweeps: &[SweepPrediction], direction: Direction) -> &SweepPrediction {
    sweeps.iter().find(|s| s.direction == direction).unwrap()
}

/// Every predicted jump leaves at a located stability change or a located fold of the branch.
fn assert_located(branch: &Branch, sweeps: &[SweepPrediction]) {
    for j in sweeps.iter().flat_map(|s| &s.jumps) {
        let change = branch
            .stability_changes
            .iter()
            .any(|c| c.at.lambda == j.omega && c.at.kind == j.cause);
        let fold = branch
            .folds()
            .any(|f| f.lambda == j.omega && j.cause == ChangeKind::Fold);
        assert!(
            change || fold,
            "{:?} at {} is not located",
            j.cause,
            j.omega
        );
    }
}

/// Without the located points (folds and stability changes removed from the traced branch) the
/// sweeps still meet the unstable middle branch of the cubic oscillator, but no jump is predicted:
/// each says where the unlocated change lies: between its last stable and first unstable point,
/// which bracket the fold to 0.1 % of Ω (upper fold 2.943043 for the up-sweep, lower fold 1.307506
/// for the down-sweep) and are less than 5 % apart.
#[test]
fn no_jump_at_an_unlocated_change() {
    let (hb, mut branch) = cubic(1.0, 3.2, Settings::default());
    let folds: Vec<f64> = branch.folds().map(|f| f.lambda).collect();
    assert_eq!(folds.len(), 2, "{folds:?}");
    branch.special_points.clear();
    branch.stability_changes.clear();
    let sweeps = predict(&hb, &branch, (1.0, 3.2), &JumpSettings::default());
    for (direction, fold) in [
        (Direction::Up, folds[0].max(folds[1])),
        (Direction::Down, folds[0].min(folds[1])),
    ] {
        let s = of(&sweeps, direction);
        assert!(s.jumps.is_empty(), "{direction:?}: {:?}", s.jumps);
        match s.end {
            SweepEnd::Unlocated {
                between: (a, b), ..
            } => {
                let margin = 1e-3 * fold;
                assert!(
                    a.min(b) - margin <= fold && fold <= a.max(b) + margin,
                    "{a} {b} {fold}"
                );
                assert!(a != b && (a - b).abs() < 0.05 * fold, "{a} {b}");
            }
            ref end => panic!("{direction:?}: {end:?}"),
        }
    }
}

/// Traced down from 3.2 and cut by `max_steps` on the resonant branch (after both folds, at Ω
/// between 1 and the upper fold): the branch does not reach Ω = 1, where an up-sweep starts, so no
/// up-sweep jump is predicted (before, the sweep entered at the cut and jumped at the upper fold);
/// the down-sweep enters at 3.2, leaves at the located lower fold and lands on the resonant branch.
#[test]
fn a_branch_cut_by_max_steps_gives_no_invented_jump() {
    let settings = Settings {
        max_steps: 120,
        ..Settings::default()
    };
    let (hb, branch) = cubic(3.2, 1.0, settings);
    assert_eq!(branch.stop.reason, StopReason::MaxSteps);
    let cut = branch.stop.lambda;
    let upper = branch.folds().map(|f| f.lambda).fold(0.0, f64::max);
    assert!(cut > 1.0 && cut < upper, "cut at {cut}, upper fold {upper}");
    assert_eq!(branch.folds().count(), 2);
    let sweeps = predict(&hb, &branch, (1.0, 3.2), &JumpSettings::default());
    assert_located(&branch, &sweeps);
    let up = of(&sweeps, Direction::Up);
    assert!(up.jumps.is_empty(), "{:?}", up.jumps);
    assert_eq!(
        up.end,
        SweepEnd::NotEntered {
            start: 1.0,
            omega: cut,
            reason: Some(StopReason::MaxSteps)
        }
    );
    let down = of(&sweeps, Direction::Down);
    assert_eq!(down.jumps.len(), 1, "{:?}", down.jumps);
    assert!((down.jumps[0].omega - 1.307506).abs() < 1e-5);
    assert!(down.jumps[0].landing().is_some());
}

/// The hexapod at ζ = 1e-6 (H = 1, 0.01 → 10) never reaches Ω = 10: it turns at the fold at
/// Ω = 4.5817 and stops at the step limit at Ω = 0.085928 (before the retrace fix of the engine it
/// jumped legs early and stopped at 3.9826, where the down-sweep entered and "left" at once at an
/// invented fold). The down-sweep, which starts at Ω = 10, is not entered, and every jump is at a
/// located point.
#[test]
fn the_hexapod_cut_at_the_step_limit_gives_no_down_sweep_jump() {
    let mut params = Params::paper();
    params.zeta = [1e-6; 6];
    let hb = HarmonicBalance::new(platform(&params), HarmonicLayout::FIRST).unwrap();
    let branch = common::trace_with_stability(&hb);
    assert_eq!(branch.stop.reason, StopReason::MaxSteps);
    assert!(
        (branch.stop.lambda - 0.085928).abs() < 1e-5,
        "{}",
        branch.stop.lambda
    );
    let sweeps = predict(&hb, &branch, (0.01, 10.0), &JumpSettings::default());
    assert_located(&branch, &sweeps);
    let down = of(&sweeps, Direction::Down);
    assert!(down.jumps.is_empty(), "{:?}", down.jumps);
    assert_eq!(
        down.end,
        SweepEnd::NotEntered {
            start: 10.0,
            omega: branch.stop.lambda,
            reason: Some(StopReason::MaxSteps)
        }
    );
}

/// The strut model (x'' + 0.02x' + x³ = 0.05 cos Ωt) at H = 7, traced 3 → 0.2. A down-sweep leaves
/// the lower branch at the fold 0.48351 and lands on the resonant branch (stable); it leaves that
/// at the branch point 0.28030, where the symmetric orbit loses stability to an asymmetric one
/// (even harmonics). With odd harmonics only the balance cannot hold that orbit: the integration
/// settles period-1, Newton from its odd coefficients returns to the symmetric solution, which Hill
/// calls unstable, so there is no landing (before: "lands at 0.28002 (Unstable)"). With the even
/// harmonics the balance's solution is stable and is the landing.
///
/// Independent check: a time-domain down-sweep from rest at Ω = 0.3 (0.3, 0.29, 0.285, 0.281,
/// then the landing Ω) settles period-1 there on the same orbit: its fundamental T agrees with
/// the settled motion of `predict` to 1e-4 dB (both settle slowly: a multiplier is near 1 just
/// past the branch point), and with the landing of the even balance to 0.01 dB.
#[test]
fn the_strut_landing_past_its_branch_point_is_the_settled_motion() {
    let model = StrutModel::default();
    let landing_at = |layout: HarmonicLayout| {
        let hb = model.balance(layout).unwrap();
        let hill = Hill::new(&hb).unwrap();
        let x0 = hb.enriched_start(&hb.operating_at(3.0)).unwrap();
        let branch = Continuation::new(&hb, Settings::default())
            .unwrap()
            .with_floquet(&hill)
            .run(&x0, 3.0, 0.2)
            .unwrap();
        let sweeps = predict(&hb, &branch, (0.2, 3.0), &JumpSettings::default());
        assert_located(&branch, &sweeps);
        let down = of(&sweeps, Direction::Down).clone();
        for j in &down.jumps {
            println!(
                "{:?} {} {:?} settled {:?} balance {:?}",
                j.direction,
                j.omega,
                j.cause,
                j.settled,
                j.balance.as_ref().map(|b| (b.omega, b.stability, &b.t_db))
            );
        }
        println!("end {:?}", down.end);
        down
    };
    let odd = landing_at(HarmonicLayout {
        max_harmonic: 7,
        odd_only: true,
    });
    assert_eq!(odd.jumps.len(), 2, "{:?}", odd.jumps);
    let (fold, bp) = (&odd.jumps[0], &odd.jumps[1]);
    assert_eq!(fold.cause, ChangeKind::Fold);
    assert!((fold.omega - 0.48351).abs() < 1e-5);
    let on_resonant = fold.landing().expect("the fold's landing");
    assert_eq!(on_resonant.stability, Stability::Stable);
    assert!(fold.delta_t_db[0] > 17.0 && fold.delta_t_db[0] < 19.0);
    assert_eq!(bp.cause, ChangeKind::BranchPoint);
    assert!((bp.omega - 0.28030).abs() < 1e-5);
    let settled = bp.settled.as_ref().unwrap();
    assert_eq!(settled.status, Status::Periodic);
    let balance = bp.balance.as_ref().expect("Newton converges");
    assert_eq!(balance.stability, Stability::Unstable);
    assert!(bp.landing().is_none() && bp.delta_t_db.is_empty());

    // The time domain from rest, down to the landing frequency.
    let system = model.system();
    let omegas = [0.3, 0.29, 0.285, 0.281, settled.omega];
    let td = sweep(
        &system,
        &omegas,
        Direction::Down,
        &SweepSettings::default(),
        None,
    )
    .unwrap();
    let last = td.points.last().unwrap();
    assert_eq!(last.status, Status::Periodic);
    println!(
        "time domain at {}: {:?}, predict settled {:?}",
        last.omega, last.fundamental_db, settled.t_db
    );
    assert!((last.fundamental_db[0] - settled.t_db[0]).abs() < 1e-4);

    let even = landing_at(HarmonicLayout {
        max_harmonic: 7,
        odd_only: false,
    });
    let bp = even
        .jumps
        .iter()
        .find(|j| j.cause == ChangeKind::BranchPoint)
        .expect("the branch point");
    let landing = bp.landing().expect("a stable landing with even harmonics");
    assert!((landing.t_db[0] - last.fundamental_db[0]).abs() < 0.01);
}
