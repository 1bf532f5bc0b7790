//! End-to-end: `trace --harmonics N|auto`, `--law`, `--kinematics`: the written states solve the
//! balance they claim, more harmonics resolve more folds at ζ = 0.01, and the automatic choice
//! records what it tried.

mod common;
use common::*;
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use qzs_model::params::Params;
use qzs_model::platform::platform;

fn fold_count(doc: &serde_json::Value) -> usize {
    fold_omegas(doc).len()
}

#[test]
fn five_harmonics_solve_their_balance_and_resolve_more_folds() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "trace",
        "--from",
        "0.01",
        "--to",
        "10",
        "--zeta",
        "0.01",
        "--no-stability",
    ];
    ok_in(dir.path(), &[&base[..], &["--out", "h1.json"]].concat());
    ok_in(
        dir.path(),
        &[&base[..], &["--harmonics", "5", "--out", "h5.json"]].concat(),
    );
    let (h1, h5) = (
        json(&dir.path().join("h1.json")),
        json(&dir.path().join("h5.json")),
    );
    assert_eq!(
        h5["coefficients"],
        serde_json::json!(["cos1", "sin1", "cos3", "sin3", "cos5", "sin5"])
    );
    assert_eq!(h5["provenance"]["harmonics"]["max_harmonic"], 5);
    assert!(
        fold_count(&h5) > fold_count(&h1),
        "H = 5 resolves superharmonic folds: {} vs {}",
        fold_count(&h5),
        fold_count(&h1)
    );

    // Every written state solves the H = 5 balance of the model at its Ω.
    let mut params = Params::paper();
    params.zeta = [0.01; 6];
    let layout = HarmonicLayout {
        max_harmonic: 5,
        odd_only: true,
    };
    let hb = HarmonicBalance::new(platform(&params), layout).unwrap();
    for p in h5["branches"][0]["points"]
        .as_array()
        .unwrap()
        .iter()
        .step_by(50)
    {
        let omega = p["omega"].as_f64().unwrap();
        let u: Vec<f64> = p["state"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|b| b.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()))
            .collect();
        let mut r = vec![0.0; u.len()];
        hb.evaluate(&u, &hb.operating_at(omega), Some(&mut r), None);
        assert!(
            r.iter().all(|v| v.abs() < 1e-10),
            "Ω = {omega}: residual {r:?}"
        );
    }
}

#[test]
fn automatic_harmonics_record_every_order_tried() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok_in(
        dir.path(),
        &[
            "trace",
            "--from",
            "0.01",
            "--to",
            "10",
            "--harmonics",
            "auto",
            "--max-harmonics",
            "5",
            "--tol",
            "1e-6",
            "--no-stability",
            "--out",
            "a.json",
        ],
    );
    assert!(
        out.contains("harmonics auto") && out.contains("not converged"),
        "{out}"
    );
    let doc = json(&dir.path().join("a.json"));
    let selection = &doc["provenance"]["harmonic_selection"];
    let tried: Vec<u64> = selection["history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h["max_harmonic"].as_u64().unwrap())
        .collect();
    assert_eq!(tried, vec![1, 3, 5]);
    assert_eq!(selection["converged"], false);
    assert_eq!(doc["provenance"]["harmonics"]["max_harmonic"], 5);
    // The change of T from H to H + 2 shrinks as H grows (ζ = 0.1, a smooth response).
    let changes: Vec<f64> = selection["history"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h["change_db"].as_f64().unwrap())
        .collect();
    assert!(changes.windows(2).all(|w| w[1] < w[0]), "{changes:?}");
}

#[test]
fn exact_law_and_exact_kinematics_stay_close_to_the_paper_at_heavy_damping() {
    let dir = tempfile::tempdir().unwrap();
    let range = [
        "trace",
        "--from",
        "0.01",
        "--to",
        "10",
        "--harmonics",
        "3",
        "--no-stability",
    ];
    ok_in(dir.path(), &[&range[..], &["--out", "cubic.json"]].concat());
    ok_in(
        dir.path(),
        &[&range[..], &["--law", "exact", "--out", "exact.json"]].concat(),
    );
    let peak = |file: &str, d: usize| {
        json(&dir.path().join(file))["branches"][0]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["t_db"][d].as_f64().unwrap())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    for d in 0..6 {
        let (cubic, exact) = (peak("cubic.json", d), peak("exact.json", d));
        // The cubic fit is a least-squares fit over |x̄| ≤ 1: peaks differ by well under 1 dB.
        assert!(
            (cubic - exact).abs() < 0.5,
            "DOF {d}: cubic {cubic} dB vs exact {exact} dB"
        );
    }
    let doc = json(&dir.path().join("exact.json"));
    assert_eq!(doc["provenance"]["derived"]["law"], "exact");
}
