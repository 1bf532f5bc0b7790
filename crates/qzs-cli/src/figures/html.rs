//! A trace or sweep document as one self-contained interactive HTML page: the data as JSON in a
//! `<script type="application/json">` element and a small viewer of our own ([`VIEWER`], plain
//! JavaScript on canvases, no library, no network). One panel per DOF, log Ω, with zoom (wheel;
//! Shift+wheel for T) and pan (drag), double click to reset, a hover readout of the nearest point
//! (branch, point index, Ω, stability, T of every DOF), a toggle per branch, sweep and DOF, and
//! the folds and jumps listed: clicking one zooms every panel on it.
//!
//! A "trace" of the page is one curve in one panel: (branches + linear counterpart + sweeps) ×
//! DOFs; the viewer publishes the count as `window.qzsViewer.traces` and on `<body data-traces>`.
//! Opened with `#selftest`, the page also clicks its first listed event and hovers the first
//! point of the first curve, and records on `<body data-selftest>` what that did (a browser test
//! reads it).

use super::document::{branch_colours, branch_name, db_range, omega_range};
use super::schema::round;
use super::styles;
use crate::output::format::short4;
use qzs_model::response::document::{Document, SpecialType, Stability};
use qzs_model::time_domain::{Direction, Status};
use serde_json::{json, Value};

/// The viewer's script.
const VIEWER: &str = include_str!("../../assets/viewer.js");
/// The page's style sheet.
const STYLE: &str = include_str!("../../assets/viewer.css");

/// The one-letter code of a stability label in the page's data.
fn code(s: Stability) -> &'static str {
    match s {
        Stability::Stable => "s",
        Stability::Unstable => "u",
        Stability::Marginal => "m",
        Stability::Unknown => "n",
    }
}

/// `values` rounded to the figure files' significant digits (NaN and infinities as null).
fn rounded(values: impl Iterator<Item = f64>) -> Vec<Value> {
    values
        .map(|v| {
            if v.is_finite() {
                json!(round(v))
            } else {
                Value::Null
            }
        })
        .collect()
}

/// The curves ("groups": each drawn in every DOF's panel) of the page.
fn groups(doc: &Document, dofs: &[usize], linear: bool) -> Vec<Value> {
    let mut out = Vec::new();
    let colours = branch_colours(doc);
    for (b, branch) in doc.branches.iter().enumerate() {
        out.push(json!({
            "name": branch_name(branch),
            "kind": "branch",
            "colour": colours[b].hex(),
            "omega": rounded(branch.points.iter().map(|p| p.omega)),
            "t": dofs.iter().map(|&d| rounded(branch.points.iter().map(|p| p.t_db[d]))).collect::<Vec<_>>(),
            "stability": branch.points.iter().map(|p| code(p.stability)).collect::<Vec<_>>(),
        }));
    }
    if let Some(l) = doc.linear_counterpart.as_ref().filter(|_| linear) {
        out.push(json!({
            "name": "linear counterpart",
            "kind": "linear",
            "colour": styles::LINEAR_COLOUR.hex(),
            "omega": rounded(l.omega.iter().copied()),
            "t": dofs.iter().map(|&d| rounded(l.t_db.iter().map(|t| t[d]))).collect::<Vec<_>>(),
        }));
    }
    for sweep in doc.time_domain.iter().flat_map(|t| &t.sweeps) {
        let k = usize::from(sweep.direction == Direction::Down);
        let (name, marker) = [("up", "circle"), ("down", "dot")][k];
        out.push(json!({
            "name": format!("time domain, {name} sweep"),
            "kind": "sweep",
            "marker": marker,
            "colour": styles::SWEEP_COLOURS[k].hex(),
            "omega": rounded(sweep.points.iter().map(|p| p.omega)),
            "t": dofs.iter().map(|&d| rounded(sweep.points.iter().map(|p| p.t_ns_db[d]))).collect::<Vec<_>>(),
            "periodic": sweep.points.iter().map(|p| p.status == Status::Periodic).collect::<Vec<_>>(),
        }));
    }
    out
}

/// The listed events: folds and other located bifurcations, predicted and detected jumps.
fn events(doc: &Document, dofs: &[usize]) -> Vec<Value> {
    let mut out = Vec::new();
    for branch in &doc.branches {
        for s in &branch.special_points {
            let what = match s.kind {
                SpecialType::Fold => "fold",
                SpecialType::NeimarkSacker => "Neimark–Sacker",
                SpecialType::PeriodDoubling => "period doubling",
                SpecialType::BranchPoint => "branch point",
                _ => continue,
            };
            out.push(json!({
                "kind": what,
                "text": format!("{what} on {} at Ω = {} (after point {})", branch_name(branch), short4(s.omega), s.after_point),
                "omega": round(s.omega),
                "t": rounded(dofs.iter().map(|&d| s.t_db[d])),
            }));
        }
    }
    for j in doc.predicted_jumps.iter().flatten() {
        let lands = j.lands_at.map_or("no periodic landing".to_string(), |w| {
            format!("lands at Ω = {}", short4(w))
        });
        out.push(json!({
            "kind": "jump",
            "text": format!("predicted {} jump ({}) at Ω = {}, {lands}", j.direction, j.cause, short4(j.omega)),
            "omega": round(j.omega),
            "t": rounded(dofs.iter().map(|&d| j.t_db.get(d).copied().unwrap_or(f64::NAN))),
        }));
    }
    for sweep in doc.time_domain.iter().flat_map(|t| &t.sweeps) {
        let name = ["up", "down"][usize::from(sweep.direction == Direction::Down)];
        for j in &sweep.jumps {
            out.push(json!({
                "kind": "jump",
                "text": format!("time-domain {name} sweep jumps between Ω = {} and {}", short4(j.omega_before), short4(j.omega_after)),
                "omega": round(j.omega_before),
                "t": Value::Array(Vec::new()),
            }));
        }
    }
    out
}

/// XML-escaped `s`.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `s` safe inside a `<script>` element (no `</` closes it early).
fn script_safe(s: &str) -> String {
    s.replace("</", "<\\/")
}

/// The page.
pub fn page(doc: &Document, dofs: &[usize], linear: bool) -> String {
    let omega = omega_range(doc, linear);
    let data = json!({
        "title": super::document::title(doc),
        "dofs": dofs.iter().map(|&d| doc.dofs[d].clone()).collect::<Vec<_>>(),
        "omega": [omega.0, omega.1],
        "y": dofs.iter().map(|&d| { let (lo, hi) = db_range(doc, d, linear); [lo, hi] }).collect::<Vec<_>>(),
        "groups": groups(doc, dofs, linear),
        "events": events(doc, dofs),
    });
    let title = escape(&super::document::title(doc));
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<h1>{title}</h1>\n<p class=\"help\">Wheel: zoom Ω · Shift+wheel: zoom T · drag: pan · double click: reset · hover: values of the nearest point</p>\n<div id=\"controls\"></div>\n<div id=\"layout\"><div id=\"plots\"></div><div id=\"side\"><h2>Folds and jumps</h2><ol id=\"events\"></ol></div></div>\n<div id=\"tip\"></div>\n<script type=\"application/json\" id=\"qzs-data\">{}</script>\n<script>\n{}</script>\n</body>\n</html>\n",
        script_safe(&data.to_string()),
        script_safe(VIEWER)
    )
}
