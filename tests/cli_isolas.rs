//! End-to-end: `qzs-cont isolas` on the paper's case (ζ = 0.01, η = 1 %) finds closed detached
//! branches, each checked independently of the search: its states solve the balance, it is
//! apart from the main branch at every frequency it spans, and it carries stable and unstable
//! points. The fold curve of the low isola turns at the ζ between a search that finds it and one
//! that does not. At ζ = 0.1 it reports none, with the extent of the search. Output is
//! deterministic.

mod common;
use common::*;
use continuation::Problem;
use periodic::balance::HarmonicBalance;
use periodic::layout::HarmonicLayout;
use qzs_model::params::Params;
use qzs_model::platform::platform;
use serde_json::Value;

fn state(p: &Value) -> Vec<f64> {
    p["state"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()))
        .collect()
}

/// States where the polyline of `branch` crosses Ω = `omega` (linear interpolation).
fn crossings(branch: &Value, omega: f64) -> Vec<Vec<f64>> {
    let pts = branch["points"].as_array().unwrap();
    pts.windows(2)
        .filter_map(|w| {
            let (a, b) = (
                w[0]["omega"].as_f64().unwrap(),
                w[1]["omega"].as_f64().unwrap(),
            );
            let t = (omega - a) / (b - a);
            (b != a && (0.0..=1.0).contains(&t)).then(|| {
                let (xa, xb) = (state(&w[0]), state(&w[1]));
                xa.iter().zip(&xb).map(|(p, q)| p + t * (q - p)).collect()
            })
        })
        .collect()
}

#[test]
fn paper_case_isolas_are_real_detached_closed_and_partly_stable() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "isolas", "--from", "0.01", "--to", "1", "--zeta", "0.01", "--out", "i.json",
    ];
    let summary = ok_in(dir.path(), &args);
    let doc = json(&dir.path().join("i.json"));
    let branches = doc["branches"].as_array().unwrap();
    let main = &branches[0];
    assert_eq!(main["kind"], "main");
    let isolas: Vec<&Value> = branches.iter().filter(|b| b["kind"] == "isola").collect();
    assert_eq!(isolas.len(), 4, "{summary}");
    assert!(
        summary.contains("detached branches (isolas) at zeta = 0.01: 4 found"),
        "{summary}"
    );
    assert!(
        summary.contains("(450 log-spaced, refined at 18 folds"),
        "{summary}"
    );

    let mut params = Params::paper();
    params.zeta = [0.01; 6];
    let layout = HarmonicLayout {
        max_harmonic: 1,
        odd_only: true,
    };
    let hb = HarmonicBalance::new(platform(&params), layout).unwrap();
    let mut r = vec![0.0; hb.dim()];
    for isola in &isolas {
        assert_eq!(isola["closed"], true);
        assert_eq!(isola["stop"]["reason"], "closed_loop");
        let pts = isola["points"].as_array().unwrap();
        // Closed: the last point is back next to the first.
        let (first, last) = (state(&pts[0]), state(pts.last().unwrap()));
        let gap = first
            .iter()
            .zip(&last)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let size = first.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!(gap < 0.05 * size, "gap {gap} vs size {size}");
        // Real solutions of the balance, independently of the engine.
        for p in pts.iter().step_by(7) {
            let omega = p["omega"].as_f64().unwrap();
            let parameters = hb.parameters_of(&hb.operating_at(omega));
            hb.residual(&state(p), &parameters, &mut r);
            let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(worst < 1e-8, "residual {worst} at Ω = {omega}");
        }
        // Stability labelled, both kinds present (the upper part of an isola is stable).
        let count = |s: &str| pts.iter().filter(|p| p["stability"] == s).count();
        assert!(count("stable") > 10 && count("unstable") > 10);
        // Detached: at every tenth point's Ω, each of its states is far from every main-branch
        // state there.
        for p in pts.iter().step_by(10) {
            let omega = p["omega"].as_f64().unwrap();
            let x = state(p);
            let scale = x.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            for y in crossings(main, omega) {
                let d = x
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    d > 1e-3 * scale,
                    "isola meets the main branch at Ω = {omega}"
                );
            }
        }
    }
    // The first isola sits at the vertical resonance: T_Fz above 11 dB all round.
    let spans: Vec<(f64, f64)> = isolas
        .iter()
        .map(|b| {
            b["points"]
                .as_array()
                .unwrap()
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, c), p| {
                    let w = p["omega"].as_f64().unwrap();
                    (a.min(w), c.max(w))
                })
        })
        .collect();
    assert!(
        spans.iter().any(|&(lo, hi)| lo > 0.06 && hi < 0.08),
        "{spans:?}"
    );

    // Isola 1's folds, continued in ζ, meet at ζ* ≈ 0.0107; checked by the search itself, over
    // Ω ≤ 0.09 on a finer grid, just below and just above: present (and small) at ζ = 0.0107,
    // gone at 0.0109.
    let curves = doc["isola_search"]["fold_curves"].as_array().unwrap();
    let low = isolas
        .iter()
        .find(|b| b["points"][0]["omega"].as_f64().unwrap() < 0.08)
        .unwrap();
    let turn = curves
        .iter()
        .find(|c| c["branch"] == low["id"])
        .map(|c| c["turns"][0][0].as_f64().unwrap())
        .unwrap();
    assert!(turn > 0.0107 && turn < 0.0109, "ζ* = {turn}");
    let low_isolas = |zeta: &str| {
        let out = ok_in(
            dir.path(),
            &[
                "isolas", "--from", "0.01", "--to", "0.09", "--grid", "200", "--zeta", zeta,
                "--out", "z.json",
            ],
        );
        let doc = json(&dir.path().join("z.json"));
        let n = doc["branches"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|b| b["kind"] == "isola")
            .filter(|b| b["points"][0]["omega"].as_f64().unwrap() < 0.08)
            .count();
        (n, out)
    };
    let (just_below, out) = low_isolas("0.0107");
    assert_eq!(just_below, 1, "{out}");
    let (just_above, out) = low_isolas("0.0109");
    assert_eq!(just_above, 0, "{out}");

    // Drawn with the same stable/unstable styles, each isola in a colour of its own, named in
    // the legend.
    ok_in(
        dir.path(),
        &["plot", "i.json", "--out", "p.svg", "--dof", "Fz,Mz"],
    );
    let svg = std::fs::read_to_string(dir.path().join("p.svg")).unwrap();
    assert!(svg.contains("isola 1") && svg.contains("isola 4"), "legend");
    // Dashes are short strokes; the stable part's polylines are longer than any dash.
    let (_, dashed) = strokes(&svg, "#2CA02C");
    let lines = polylines(&svg, "#2CA02C");
    let long = lines.iter().filter(|p| p.len() > 2).count();
    assert!(
        long > 0 && dashed > 0,
        "isola 1: {long} polylines, {dashed} dashes"
    );

    ok_in(dir.path(), &[&args[..7], &["--out", "again.json"]].concat());
    assert_eq!(
        std::fs::read(dir.path().join("i.json")).unwrap(),
        std::fs::read(dir.path().join("again.json")).unwrap(),
        "the search is deterministic"
    );
}

#[test]
fn heavy_damping_has_none_and_says_what_was_searched() {
    let dir = tempfile::tempdir().unwrap();
    let summary = ok_in(
        dir.path(),
        &[
            "isolas", "--from", "0.01", "--to", "1", "--zeta", "0.1", "--grid", "60", "--out",
            "n.json",
        ],
    );
    assert!(
        summary.contains("detached branches (isolas) at zeta = 0.1: 0 found"),
        "{summary}"
    );
    assert!(
        summary.contains("60 probe frequencies (60 log-spaced, refined at 0 folds"),
        "{summary}"
    );
    let doc = json(&dir.path().join("n.json"));
    assert_eq!(doc["branches"].as_array().unwrap().len(), 1);
    let s = &doc["isola_search"];
    assert_eq!(s["grid_points"], 60);
    assert!(s["seeds"].as_u64().unwrap() >= 60 * 64);
    assert_eq!(s["outcomes"]["new_roots"], 0);
    assert_eq!(
        s["known_roots"], 60,
        "one main-branch root per probe: single-valued"
    );
}

#[test]
fn the_search_reports_progress_on_stderr_and_leaves_stdout_alone() {
    // Stderr is not a terminal here: heartbeat lines, one at every update with an interval of 0.
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "isolas", "--from", "0.01", "--to", "1", "--zeta", "0.1", "--grid", "60", "--out", "h.json",
    ];
    let beating = run_with_heartbeat(dir.path(), &args, "0");
    assert!(beating.status.success());
    let err = String::from_utf8(beating.stderr).unwrap();
    // The main branch's trace comes first, with its own lines.
    assert!(
        err.lines()
            .all(|l| l.starts_with("isolas: ") || l.starts_with("tracing: ")),
        "{err}"
    );
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("isolas: ")).collect();
    // Round 1 counts its 60 probes from 0, in order; nothing is found at ζ = 0.1.
    let done: Vec<usize> = lines
        .iter()
        .filter(|l| l.contains(" probes, round 1, "))
        .map(|l| {
            let count = l.strip_prefix("isolas: ").unwrap().split('/').next();
            count.unwrap().parse().unwrap()
        })
        .collect();
    assert_eq!(done, (0..=60).collect::<Vec<_>>(), "{err}");
    let last = lines.last().unwrap();
    assert!(
        last.starts_with("isolas: 60/60 probes, round 1, 0 roots (0 traced), 0 isolas ("),
        "{last}"
    );
    let doc = json(&dir.path().join("h.json"));
    assert_eq!(doc["isola_search"]["outcomes"]["new_roots"], 0);
    // The summary on stdout is the silent run's (but for its wall times).
    let silent = ok_in(dir.path(), &args);
    let untimed = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.starts_with("time: "))
            .map(str::to_string)
            .collect()
    };
    let loud = String::from_utf8(beating.stdout).unwrap();
    assert_eq!(untimed(&loud), untimed(&silent));
    assert!(!untimed(&silent).is_empty());
    // A malformed interval is bad input, named, before any work.
    let bad_args = ["isolas", "--from", "0.01", "--to", "1", "--out", "x.json"];
    let bad = run_with_heartbeat(dir.path(), &bad_args, "soon");
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("QZS_CONT_HEARTBEAT_SECS"), "{err}");
    assert!(!dir.path().join("x.json").exists());
}

#[test]
fn bad_search_options_name_the_field_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (extra, field) in [
        (&["--grid", "1"][..], "--grid"),
        (&["--seeds", "-3"][..], "--seeds"),
        (&["--homotopy-from", "nan"][..], "--homotopy-from"),
        (&["--search-harmonics", "0"][..], "--search-harmonics"),
        (&["--shoot", "-1"][..], "--shoot"),
        (&["--check-harmonics", "1001"][..], "--check-harmonics"),
    ] {
        let args = [
            &["isolas", "--from", "0.01", "--to", "1", "--out", "x.json"][..],
            extra,
        ]
        .concat();
        let out = run_in(dir.path(), &args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(field), "{err}");
        assert!(!dir.path().join("x.json").exists());
    }
}

/// Each probe draws from its own random stream, so the document does not depend on how many
/// threads ran the search.
#[test]
fn the_document_does_not_depend_on_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let run = |threads: &str, out: &str| {
        let args = [
            "isolas",
            "--from",
            "0.05",
            "--to",
            "0.13",
            "--zeta",
            "0.01",
            "--grid",
            "40",
            "--seeds",
            "4",
            "--no-stability",
            "--out",
            out,
        ];
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_qzs-cont"))
            .args(args)
            .current_dir(dir.path())
            .env("RAYON_NUM_THREADS", threads)
            .env("QZS_CONT_HEARTBEAT_SECS", "1e9")
            .output()
            .unwrap();
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        std::fs::read(dir.path().join(out)).unwrap()
    };
    let one = run("1", "one.json");
    let two = run("2", "two.json");
    assert!(String::from_utf8_lossy(&one).contains("\"isola_search\""));
    assert!(one == two, "the JSON differs between 1 and 2 threads");
}
