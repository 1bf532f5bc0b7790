//! The terminal summary of a backbone (qzs_model::response::nonlinear_modes): the linearised
//! mode, the range of ω and of the modal damping ratio, a table of points, the turning points in
//! amplitude and why the continuation stopped.

use super::format::{model_phrase, short, sig};
use super::summary::{harmonics_text, stop_advice};
use qzs_model::response::document::StopKind;
use qzs_model::response::nonlinear_modes::{ModePointDoc, ModesDocument};
use std::fmt::Write;

/// Rows of the table at most: the first and the last point and evenly spaced ones between.
const TABLE_ROWS: usize = 11;

/// The smallest and the largest of `values`.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// A damping ratio below this in magnitude is shown as 0: a conservative mode's is round-off.
const ZERO_DAMPING: f64 = 1e-12;

/// A damping ratio as the summary shows it: [`sig`], or 0 below [`ZERO_DAMPING`].
fn damping(d: f64) -> String {
    match d.abs() < ZERO_DAMPING {
        true => "0".into(),
        false => sig(d),
    }
}

/// A row of the table: a, ω, ξ and the first-harmonic amplitude of each DOF of `dofs`.
fn row(p: &ModePointDoc, dofs: &[usize]) -> String {
    let mut line = format!(
        "  {:>11}  {:>11}  {:>11}",
        sig(p.amplitude),
        sig(p.omega),
        damping(p.damping_ratio)
    );
    for &d in dofs {
        let _ = write!(line, "  {:>11}", sig(p.first_harmonic[d]));
    }
    line
}

/// The summary of `doc`: the linear shape and the amplitudes of `dofs` (indices into its DOFs
/// and outputs; the shape has no outputs).
pub fn render(doc: &ModesDocument, dofs: &[usize]) -> String {
    let p = &doc.provenance;
    let mut o = String::new();
    let samples = p
        .samples
        .map_or(String::new(), |n| format!(", {n} samples per period"));
    let _ = writeln!(
        o,
        "nonlinear mode {}, {}: {}{samples}; phase on {}",
        doc.mode,
        model_phrase(p),
        harmonics_text(p.harmonics),
        doc.phase_dof
    );
    let shape: Vec<String> = dofs
        .iter()
        .filter_map(|&d| Some(format!("{} {}", doc.dofs.get(d)?, sig(doc.linear.shape[d]))))
        .collect();
    let fixed = match doc.linear.fixed.as_slice() {
        [] => String::new(),
        names => format!(" with {} fixed", names.join(", ")),
    };
    let _ = writeln!(
        o,
        "linearised mode{fixed}: ω₀ = {}, damping ratio {}, shape {}",
        sig(doc.linear.omega),
        damping(doc.linear.damping_ratio),
        shape.join(", ")
    );
    let (a_lo, a_hi) = span(doc.points.iter().map(|q| q.amplitude));
    let (w_lo, w_hi) = span(doc.points.iter().map(|q| q.omega));
    let (d_lo, d_hi) = span(doc.points.iter().map(|q| q.damping_ratio));
    let damping_span = match d_lo.abs().max(d_hi.abs()) < ZERO_DAMPING {
        true => format!("0 (|D| < {ZERO_DAMPING:e} at every point: conservative)"),
        false => format!("{} to {}", damping(d_lo), damping(d_hi)),
    };
    let _ = writeln!(
        o,
        "backbone: {} points, modal amplitude {} to {}; ω {} to {}; modal damping ratio {damping_span}",
        doc.points.len(),
        sig(a_lo),
        sig(a_hi),
        sig(w_lo),
        sig(w_hi),
    );
    let names: Vec<&String> = doc.dofs.iter().chain(&doc.outputs).collect();
    let mut header = format!("  {:>11}  {:>11}  {:>11}", "a", "ω", "D");
    for &d in dofs {
        let _ = write!(header, "  {:>11}", format!("|{}|₁", names[d]));
    }
    let _ = writeln!(o, "{header}");
    let last = doc.points.len().saturating_sub(1);
    let rows = TABLE_ROWS.min(doc.points.len());
    for i in 0..rows {
        let index = match rows {
            1 => 0,
            _ => i * last / (rows - 1),
        };
        let _ = writeln!(o, "{}", row(&doc.points[index], dofs));
    }
    match doc.turning_points.as_slice() {
        [] => {
            let _ = writeln!(o, "turning points in amplitude: none");
        }
        turns => {
            let list: Vec<String> = turns
                .iter()
                .map(|t| format!("a = {} (ω = {})", sig(t.amplitude), sig(t.omega)))
                .collect();
            let _ = writeln!(
                o,
                "turning points in amplitude (internal resonances): {}",
                list.join(", ")
            );
        }
    }
    let (why, advice) = stop_advice(doc.stop.reason);
    let advice = match advice {
        "" => String::new(),
        a => format!("; {a}"),
    };
    let at = match doc.stop.reason {
        StopKind::ParameterBound => String::new(),
        _ => format!(" at a = {}", short(doc.stop.amplitude)),
    };
    let _ = writeln!(o, "stopped: {why}{at}{advice}");
    o
}
