//! End-to-end: `qzs-cont sweep` and `trace --validate`: the time-domain transmissibility of the
//! linear counterpart equals its closed form, sweeps are drawn as circles over a branch, output is
//! deterministic, and bad input writes nothing.

mod common;
use common::*;
use qzs_model::params::{LawKind, Params};
use qzs_model::platform::platform;
use qzs_model::transmissibility::linear_db;

#[test]
fn linear_sweep_equals_the_closed_form_and_is_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "sweep", "--from", "0.3", "--to", "3", "--points", "9", "--linear", "--out", "s.json",
    ];
    let summary = ok_in(dir.path(), &args);
    assert!(
        summary.contains("up sweep: 9 frequencies: 9 periodic"),
        "{summary}"
    );
    assert!(
        summary.contains("down sweep: 9 frequencies: 9 periodic"),
        "{summary}"
    );
    let first = std::fs::read(dir.path().join("s.json")).unwrap();
    ok_in(dir.path(), &args);
    assert_eq!(
        first,
        std::fs::read(dir.path().join("s.json")).unwrap(),
        "sweep JSON differs between runs"
    );

    let mut params = Params::paper();
    params.strut.law = LawKind::Linear;
    let system = platform(&params);
    let doc = json(&dir.path().join("s.json"));
    let sweeps = doc["time_domain"]["sweeps"].as_array().unwrap();
    assert_eq!(sweeps.len(), 2);
    for sweep in sweeps {
        let points = sweep["points"].as_array().unwrap();
        assert_eq!(points.len(), 9);
        for p in points {
            let omega = p["omega"].as_f64().unwrap();
            let closed = linear_db(&system, omega, 0.01, None);
            for (d, exact) in closed.iter().enumerate() {
                let swept = p["t_ns_db"][d].as_f64().unwrap();
                assert!(
                    (swept - exact).abs() < 0.01,
                    "Ω = {omega}, DOF {d}: {swept} vs closed form {exact}"
                );
            }
        }
    }
}

#[test]
fn validated_trace_and_merged_plot_draw_sweep_circles() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok_in(
        dir.path(),
        &[
            "trace",
            "--from",
            "0.05",
            "--to",
            "5",
            "--validate",
            "8",
            "--out",
            "t.json",
            "--plot",
            "t.svg",
        ],
    );
    assert!(
        out.contains("up sweep: 8 frequencies") && out.contains("down sweep: 8 frequencies"),
        "{out}"
    );
    let circles = |svg: &str| {
        roxmltree::Document::parse(svg)
            .unwrap()
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .count()
    };
    // 6 panels × 2 sweeps × 8 points, plus one legend marker per sweep.
    assert_eq!(
        circles(&std::fs::read_to_string(dir.path().join("t.svg")).unwrap()),
        6 * 2 * 8 + 2
    );

    ok_in(
        dir.path(),
        &["trace", "--from", "0.05", "--to", "5", "--out", "b.json"],
    );
    ok_in(
        dir.path(),
        &[
            "sweep",
            "--from",
            "0.05",
            "--to",
            "5",
            "--points",
            "5",
            "--direction",
            "up",
            "--out",
            "s.json",
        ],
    );
    ok_in(dir.path(), &["plot", "s.json", "b.json", "--out", "m.svg"]);
    let merged = std::fs::read_to_string(dir.path().join("m.svg")).unwrap();
    assert_eq!(circles(&merged), 6 * 5 + 1);
    assert!(
        strokes(&merged, BRANCH0).0 >= 6,
        "the branch of b.json is drawn in every panel"
    );
}

#[test]
fn bad_sweep_input_is_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (
            vec![
                "sweep", "--from", "0.1", "--to", "1", "--points", "1", "--out", "x.json",
            ],
            "--points",
        ),
        (
            vec!["sweep", "--from", "0.1", "--to", "0.1", "--out", "x.json"],
            "--from",
        ),
        (
            vec!["sweep", "--from", "-1", "--to", "1", "--out", "x.json"],
            "--from",
        ),
        (
            vec![
                "sweep",
                "--from",
                "0.1",
                "--to",
                "1",
                "--direction",
                "sideways",
                "--out",
                "x.json",
            ],
            "--direction",
        ),
        (
            vec![
                "sweep", "--from", "0.1", "--to", "1", "--zeta", "-0.1", "--out", "x.json",
            ],
            "--zeta",
        ),
        (
            vec![
                "trace",
                "--from",
                "0.1",
                "--to",
                "1",
                "--validate",
                "0",
                "--out",
                "x.json",
            ],
            "--validate",
        ),
    ] {
        let out = run_in(dir.path(), &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{args:?} wrote a file"
        );
    }
}

/// The segment exit of the up-sweep fall out of the Fz resonance (jump after Ω = 0.07233).
fn up_fall(doc: &serde_json::Value) -> serde_json::Value {
    doc["segment_exits"]
        .as_array()
        .expect("segment exits stored")
        .iter()
        .find(|e| e["direction"] == "up" && (f(&e["jump_before"]) - 0.07233).abs() < 1e-4)
        .expect("the up-sweep fall out of the Fz resonance")
        .clone()
}

/// `trace --validate` at ζ = 0.01: every time-domain jump out of periodic motion is set against the
/// end of the branch segment its periodic point lies on. With H = 9 all 7 such jumps are matched
/// (T within 0.5 dB) and lie within one frequency step of their segment's end, the up-sweep fall
/// at 0.0723 → 0.0749 at a Neimark–Sacker point; with H = 1 that point matches no segment (the
/// first approximation is more than 0.5 dB off there), and the summary says so.
#[test]
fn validated_jumps_are_where_their_branch_segment_ends() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "trace",
        "--from",
        "0.01",
        "--to",
        "10",
        "--zeta",
        "0.01",
        "--validate",
        "200",
    ];
    let summary = ok_in(
        dir.path(),
        &[
            &base[..],
            &["--harmonics", "9", "--no-stability", "--out", "h9.json"],
        ]
        .concat(),
    );
    assert!(
        summary.contains("starts from a periodic state on a branch segment"),
        "{summary}"
    );
    let doc = json(&dir.path().join("h9.json"));
    let exits = doc["segment_exits"]
        .as_array()
        .expect("segment exits stored");
    assert_eq!(exits.len(), 7, "{exits:?}");
    for e in exits {
        assert!(f(&e["match_db"]) <= 0.5, "{e}");
        assert!(f(&e["steps_away"]) <= 1.0, "{e}");
    }
    let fall = up_fall(&doc);
    assert_eq!(fall["cause"], "neimark_sacker", "{fall}");
    assert!(
        f(&fall["exit"]) > f(&fall["jump_before"]) && f(&fall["exit"]) < f(&fall["jump_after"])
    );

    let summary = ok_in(dir.path(), &[&base[..], &["--out", "h1.json"]].concat());
    assert!(
        summary.contains("the jump after Ω = 0.072326 starts from a periodic state on no stable branch segment within 0.5 dB"),
        "{summary}"
    );
    let doc = json(&dir.path().join("h1.json"));
    let h1_fall = up_fall(&doc);
    assert!(h1_fall["exit"].is_null(), "{h1_fall}");
}
