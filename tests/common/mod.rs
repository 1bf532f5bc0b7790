//! Helpers shared by the end-to-end tests of `qzs-cont`.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary with `args` in `dir`, its progress heartbeat (stderr is not a terminal)
/// silenced: however long a run takes on a busy machine, stderr holds only what it reports.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    run_with_heartbeat(dir, args, "1e9")
}

/// Runs the binary with `args` in `dir` and `QZS_CONT_HEARTBEAT_SECS` = `secs`.
pub fn run_with_heartbeat(dir: &Path, args: &[&str], secs: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qzs-cont"))
        .args(args)
        .current_dir(dir)
        .env("QZS_CONT_HEARTBEAT_SECS", secs)
        .output()
        .expect("the binary runs")
}

/// Runs and asserts success; returns stdout.
pub fn ok_in(dir: &Path, args: &[&str]) -> String {
    let out = run_in(dir, args);
    assert!(
        out.status.success(),
        "qzs-cont {args:?} failed: {}\n{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(
        out.stderr.is_empty(),
        "stderr not a terminal, so nothing expected: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 stdout")
}

/// A JSON number as f64 (panics naming the value otherwise).
pub fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// Reads a JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file exists")).expect("valid JSON")
}

/// The colour of branch 0 in plots.
pub const BRANCH0: &str = "#1F77B4";

/// Polylines of stroke `colour` in an SVG: each as its list of points.
pub fn polylines(svg: &str, colour: &str) -> Vec<Vec<(f64, f64)>> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("stroke")
                .is_some_and(|s| s.eq_ignore_ascii_case(colour))
        })
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| {
                    let (x, y) = p.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect()
        })
        .collect()
}

fn length(p: &[(f64, f64)]) -> f64 {
    p.windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// (solid strokes, dash strokes) of a colour: a solid stroke is a polyline longer than 30 px,
/// a dash one of at most 10 px (the dash length is 9 px).
pub fn strokes(svg: &str, colour: &str) -> (usize, usize) {
    let lines = polylines(svg, colour);
    let solid = lines.iter().filter(|p| length(p) > 30.0).count();
    let dashes = lines
        .iter()
        .filter(|p| p.len() >= 2 && length(p) <= 10.0)
        .count();
    (solid, dashes)
}
