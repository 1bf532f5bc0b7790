//! The terminal summary, rendered from a [`Document`] alone (so `trace` and `summary FILE.json`
//! print the same text): per DOF the peak transmissibility, the isolation onset, the folds, the
//! jump frequencies of slow sweeps (the numbers: qzs_model::response::summary), and the stop
//! reason of each branch.

use crate::output::format::{continued_name, model_phrase, short, sig};
use periodic::layout::HarmonicLayout;
use periodic::provider::FloquetMethod;
use qzs_model::response::document::{
    BranchDoc, BranchKind, CarriedDoc, CurveCheckDoc, Document, IsolaSearchDoc, JumpDoc, MotionDoc,
    SpecialType, Stability, StopKind, SweepEndDoc, TimeDomain, SEGMENT_MATCH_DB,
};
use qzs_model::response::summary::{
    branch_peak, folds, jumps, labelled, onset, Onset, Quantity, Turn,
};
use qzs_model::stability::motion::MotionKind;
use qzs_model::stability::Landings;
use qzs_model::time_domain::{
    match_jumps, Confirmation, Direction, Jump, JumpKind, Settle, Status,
};
use std::fmt::Write;

/// The rule stated in the summary when the points carry no stability labels (the rule itself:
/// qzs_model::stability::leaving).
pub const JUMP_RULE: &str = "a slow sweep follows the main branch from the end where it starts and jumps \
at the first fold where Ω turns back: where Ω has a local maximum along the branch for an up-sweep, \
a local minimum for a down-sweep";

/// The rule stated in the summary when the points carry Floquet stability labels.
pub const STABLE_JUMP_RULE: &str =
    "a slow sweep follows the main branch from the end where it starts, \
as long as the branch is stable (or marginal), and leaves it at the first located bifurcation \
(fold, branch point, period doubling, Neimark–Sacker) after which the branch is unstable";

/// Located stability changes other than folds, as one summary line.
fn stability_line(doc: &Document) -> Option<String> {
    let b = doc.branches.first()?;
    if !labelled(b) {
        return None;
    }
    let unstable = b
        .points
        .iter()
        .filter(|p| p.stability == Stability::Unstable)
        .count();
    let marginal = b
        .points
        .iter()
        .filter(|p| p.stability == Stability::Marginal)
        .count();
    let list = |kind: SpecialType| -> Vec<String> {
        b.special_points
            .iter()
            .filter(|s| s.kind == kind)
            .map(|s| match s.multiplicity {
                1 => sig(s.lambda()),
                m => format!("{} (×{m})", sig(s.lambda())),
            })
            .collect()
    };
    // A file from before the provenance field carries Hill's labels.
    let method = match doc.provenance.floquet {
        Some(FloquetMethod::Monodromy) => "the monodromy matrix",
        Some(FloquetMethod::Hill) | None => "Hill's method",
    };
    let mut text = format!(
        "stability (Floquet multipliers by {method}): {unstable} of {} points unstable, {marginal} marginal",
        b.points.len()
    );
    let requested = doc.provenance.floquet.map(FloquetMethod::name);
    let other = b
        .points
        .iter()
        .filter_map(|p| p.floquet.as_ref()?.method.as_deref())
        .filter(|&m| Some(m) != requested)
        .count();
    let undecided = b
        .points
        .iter()
        .filter(|p| p.floquet.as_ref().is_some_and(|f| f.unresolved.is_some()))
        .count();
    if other > 0 {
        let by = match requested {
            Some("monodromy") => "Hill's method",
            _ => "the monodromy matrix",
        };
        text += &format!(
            "\n  {other} points labelled by {by}, where the first method failed its checks (Liouville's formula, Hill's truncation)"
        );
    }
    if undecided > 0 {
        text += &format!(
            "\n  {undecided} points unknown: the checks failed and the two methods disagree"
        );
    }
    for (kind, name) in [
        (SpecialType::BranchPoint, "branch points"),
        (SpecialType::PeriodDoubling, "period doublings"),
        (SpecialType::NeimarkSacker, "Neimark–Sacker"),
    ] {
        let at = list(kind);
        if !at.is_empty() {
            text += &format!(
                "\n  {name} at {} = {}",
                continued_name(&doc.provenance),
                at.join(", ")
            );
        }
    }
    Some(text)
}

/// Why a branch stopped; for a main branch that stopped before the end of the range (`to`), where
/// and what to try; `name` is the continued parameter's.
fn stop_text(b: &BranchDoc, to: f64, name: &str) -> String {
    let at = sig(b.stop.lambda());
    let early = if b.kind == BranchKind::Main {
        format!(", before the end of the range ({name} = {})", short(to))
    } else {
        String::new()
    };
    let (_, advice) = stop_advice(b.stop.reason);
    match b.stop.reason {
        StopKind::ParameterBound => format!("reached the end of the range, {name} = {}", short(b.stop.bound.unwrap_or(b.stop.lambda()))),
        StopKind::MaxSteps => format!("step limit (--max-steps) reached at {name} = {at}{early}; {advice}"),
        StopKind::MinStep => format!(
            "step fell below --ds-min at {name} = {at}{early}: the branch could not be followed ({advice})"
        ),
        StopKind::ClosedLoop => format!("closed loop: back at its start, {name} = {at}"),
        StopKind::Retraced => format!(
            "retraced at {name} = {at}{early}: the path turned back over states it had already passed ({advice})"
        ),
        StopKind::Observer => format!("stopped by an observer at {name} = {at}{early}"),
    }
}

fn kind_text(b: &BranchDoc) -> &'static str {
    match (b.kind, b.closed) {
        (BranchKind::Main, false) => "main, open",
        (BranchKind::Main, true) => "main, closed",
        (BranchKind::Isola, false) => "isola, open",
        (BranchKind::Isola, true) => "isola, closed",
        (BranchKind::Connected, false) => "connected to the main branch, open",
        (BranchKind::Connected, true) => "connected to the main branch, closed",
    }
}

/// The first line: tool, range, law and parameters (and H when branches were traced).
fn header(doc: &Document) -> String {
    let mut o = String::new();
    let p = &doc.provenance;
    let dir = match (
        doc.branches.is_empty(),
        p.continuation.to > p.continuation.from,
    ) {
        (true, _) => "",
        (false, true) => " (up)",
        (false, false) => " (down)",
    };
    let at = p
        .continuation
        .omega
        .map_or_else(String::new, |w| format!(" at Ω = {}", sig(w)));
    let _ = writeln!(
        o,
        "qzs-cont {} · {} from {} to {}{dir}{at} · {}, {}",
        p.tool_version,
        continued_name(&doc.provenance),
        short(p.continuation.from),
        short(p.continuation.to),
        model_phrase(p),
        if doc.branches.is_empty() {
            "time domain only".to_string()
        } else {
            harmonics_text(p.harmonics)
        }
    );
    o
}

/// The harmonics a balance holds: "harmonics H = 5 (k = 1, 3, 5)", "harmonics H = 3 (k = 0, 1,
/// 2, 3)", and for an even H with odd harmonics only, that it adds nothing to H − 1.
pub fn harmonics_text(layout: HarmonicLayout) -> String {
    let h = layout.max_harmonic;
    let ks: Vec<usize> = if layout.odd_only {
        (1..=h).step_by(2).collect()
    } else {
        (0..=h).collect()
    };
    let list = if ks.len() <= 6 {
        ks.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    } else {
        format!("{}, {}, …, {}", ks[0], ks[1], ks[ks.len() - 1])
    };
    let same = if layout.odd_only && h % 2 == 0 {
        format!("; odd harmonics only, so the same balance as H = {}", h - 1)
    } else {
        String::new()
    };
    format!("harmonics H = {h} (k = {list}{same})")
}

/// Branches, peaks and onsets per DOF, folds and the predicted slow-sweep jumps.
/// Whether the summary reports amplitudes rather than T: a model file's document whose points
/// carry them (T of a model file is a force ratio the file does not define; older files have no
/// amplitudes and keep T).
fn has_amplitudes(doc: &Document) -> bool {
    doc.provenance.model_file.is_some()
        && doc
            .branches
            .iter()
            .flat_map(|b| &b.points)
            .all(|p| p.amplitude.is_some() && p.peak.is_some())
}

/// Whether the points carry the absolute motion of a base-excited model file.
fn has_base(doc: &Document) -> bool {
    doc.branches
        .iter()
        .flat_map(|b| &b.points)
        .all(|p| p.base.is_some())
}

fn render_branches(o: &mut String, doc: &Document, dofs: &[usize]) {
    let p = &doc.provenance;
    if p.kinematics != "small" {
        let _ = writeln!(
            o,
            "kinematics: {} (strut lengths from the moved joints)",
            p.kinematics
        );
    }
    if let Some(sel) = &p.harmonic_selection {
        let steps: Vec<String> = sel
            .history
            .iter()
            .map(|h| {
                let folds = match (h.richer_folds, h.fold_change) {
                    (Some(_), Some(moved)) => format!(", folds moved ≤ {moved:.1e}"),
                    (Some(richer), None) => format!(", {} → {richer} folds", h.folds),
                    (None, _) => String::new(),
                };
                format!(
                    "H = {}: {} dB at Ω = {}{folds}",
                    h.max_harmonic,
                    sig(h.change_db),
                    sig(h.worst_omega)
                )
            })
            .collect();
        let _ =
            writeln!(
            o,
            "harmonics auto (tolerance {} dB on the change of T{} to H + 2): chose H = {}{}; {}",
            short(sel.tolerance_db),
            sel.fold_tolerance
                .map_or_else(String::new, |f| format!(", {} in Ω on the fold list,", short(f))),
            p.harmonics.max_harmonic,
            if sel.converged {
                ""
            } else {
                " (the cap: not converged)"
            },
            steps.join(", ")
        );
    }
    for b in &doc.branches {
        let nf = b
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialType::Fold)
            .count();
        let _ = writeln!(
            o,
            "branch {} ({}): {} points, {nf} fold(s); stop: {}",
            b.id,
            kind_text(b),
            b.points.len(),
            stop_text(b, p.continuation.to, continued_name(&doc.provenance))
        );
    }
    let _ = writeln!(o);
    if p.continuation.omega.is_some() {
        render_folds(o, doc, dofs, has_amplitudes(doc));
        if let Some(line) = stability_line(doc) {
            let _ = writeln!(o, "{line}");
        }
        return;
    }
    let amplitudes = has_amplitudes(doc);
    let base = amplitudes && has_base(doc);
    let _ = writeln!(
        o,
        "{}{}",
        match amplitudes {
            true => "DOF   peak amplitude   at Ω        peak max|u|   at Ω",
            false => "DOF   peak T [dB]   at Ω        isolation onset: T < 0 dB for Ω above",
        },
        if base { "  peak |u_abs|/Y   at Ω" } else { "" }
    );
    let mut at_end = false;
    let outputs = (0..doc.outputs.len()).map(|i| doc.dofs.len() + i);
    let channels: Vec<usize> = match amplitudes {
        true => dofs.iter().copied().chain(outputs).collect(),
        false => dofs.to_vec(),
    };
    for &d in &channels {
        let peak = |q: Quantity| {
            let (lo, hi) = (
                p.continuation.from.min(p.continuation.to),
                p.continuation.from.max(p.continuation.to),
            );
            let peak = doc
                .branches
                .iter()
                .filter_map(|b| branch_peak(b, d, q))
                .max_by(|a, b| a.value.total_cmp(&b.value));
            peak.map_or(("-".to_string(), "-".to_string()), |pk| {
                let end = if pk.omega <= lo || pk.omega >= hi {
                    "*"
                } else {
                    ""
                };
                let value = match q {
                    Quantity::Transmissibility => format!("{:.3}", pk.value),
                    _ => sig(pk.value),
                };
                (value, format!("{}{end}", sig(pk.omega)))
            })
        };
        if amplitudes {
            let (a, aw) = peak(Quantity::Amplitude);
            let (u, uw) = peak(Quantity::Displacement);
            let name = doc
                .dofs
                .get(d)
                .unwrap_or_else(|| &doc.outputs[d - doc.dofs.len()]);
            let line = format!("{name:<5} {a:>14}   {aw:<10}  {u:>11}   {uw}");
            at_end |= aw.ends_with('*') || uw.ends_with('*');
            if base {
                let (t, tw) = peak(Quantity::BaseTransmissibility);
                let _ = writeln!(o, "{line:<53} {t:>14}   {tw}");
                at_end |= tw.ends_with('*');
            } else {
                let _ = writeln!(o, "{line}");
            }
            continue;
        }
        let (pt, pw) = peak(Quantity::Transmissibility);
        let on = match onset(doc, d) {
            Some(Onset::At(w)) => sig(w),
            Some(Onset::WholeRange) => "below 0 dB over the whole range".to_string(),
            Some(Onset::NotReached) => "not reached in the range".to_string(),
            None => "-".to_string(),
        };
        let _ = writeln!(o, "{:<5} {:>11}   {:<10}  {on}", doc.dofs[d], pt, pw);
        at_end |= pw.ends_with('*');
    }
    if amplitudes {
        let _ = writeln!(
            o,
            "(amplitude: of the first harmonic, √(cos1² + sin1²); max|u|: the largest |u| over the period{})",
            if base {
                "; |u_abs|/Y: the first harmonic of the absolute motion u + r y over the base's Y"
            } else {
                ""
            }
        );
    }
    if at_end {
        let _ = writeln!(
            o,
            "* at the end of the traced range: the peak may lie outside it"
        );
    }
    let _ = writeln!(o);
    render_folds(o, doc, dofs, amplitudes);
    if let Some(line) = stability_line(doc) {
        let _ = writeln!(o, "{line}");
    }
    let rule = match doc.branches.first().is_some_and(labelled) {
        true => STABLE_JUMP_RULE,
        false => JUMP_RULE,
    };
    let _ = writeln!(o, "slow-sweep jumps (rule: {rule}):");
    render_predicted(o, doc, dofs);
}

/// The folds: where (the continued parameter), its turn there, T or (`amplitudes`) the
/// amplitude per DOF.
fn render_folds(o: &mut String, doc: &Document, dofs: &[usize], amplitudes: bool) {
    let name = continued_name(&doc.provenance);
    let folds = folds(doc);
    if folds.is_empty() {
        let why = match name {
            "Ω" => " (single-valued response: slow sweeps do not jump)",
            _ => "",
        };
        let _ = writeln!(o, "folds: none{why}");
    } else {
        let _ = writeln!(
            o,
            "folds ({name}, turn of {name} along the branch, {} per DOF):",
            if amplitudes { "amplitude" } else { "T [dB]" }
        );
        let width = name.chars().count() + " maximum".len();
        for (k, f) in folds.iter().enumerate() {
            let turn = match f.turn {
                Turn::Maximum => format!("{name} maximum"),
                Turn::Minimum => format!("{name} minimum"),
                Turn::Unclear => format!("{:<width$}", "unclear"),
            };
            let ts: Vec<String> = dofs
                .iter()
                .map(|&d| match f.amplitude.as_ref().filter(|_| amplitudes) {
                    Some(a) => format!("{} {}", doc.dofs[d], sig(a[d])),
                    None => format!("{} {:.3}", doc.dofs[d], f.t_db[d]),
                })
                .collect();
            let _ = writeln!(
                o,
                "  #{} branch {}  {name} = {:<10} {turn}   {}",
                k + 1,
                f.branch,
                sig(f.lambda),
                ts.join("  ")
            );
        }
    }
}

/// Why a trace stopped early, and what to try.
pub(crate) fn stop_advice(reason: StopKind) -> (&'static str, &'static str) {
    match reason {
        StopKind::MaxSteps => ("step limit, --max-steps", "raise --max-steps"),
        StopKind::MinStep => (
            "step below --ds-min",
            "try a smaller --ds-max or --ds-min, or a looser --newton-tol",
        ),
        StopKind::ParameterBound => ("end of the range", ""),
        StopKind::ClosedLoop => ("closed loop", ""),
        StopKind::Retraced => (
            "retraced",
            "try a smaller --ds-max, or trace the range in the other direction",
        ),
        StopKind::Observer => ("stopped by an observer", ""),
    }
}

/// Why a branch end is not a range end (`None`: the branch begins there), and what to try ("; …",
/// or empty).
fn stopped(stop: Option<StopKind>) -> (&'static str, String) {
    match stop.map(stop_advice) {
        Some((why, "")) => (why, String::new()),
        Some((why, advice)) => (why, format!("; {advice}")),
        None => ("the branch begins there", String::new()),
    }
}

/// Why a sweep's prediction ends, or `None` when nothing needs saying (it reached the end of the
/// range, or the last jump line says why it was not followed).
fn end_text(end: &SweepEndDoc, jumped: bool) -> Option<String> {
    Some(match end {
        SweepEndDoc::RangeEnd { .. } if jumped => return None,
        SweepEndDoc::RangeEnd { .. } => "none in the traced range".into(),
        SweepEndDoc::NotEntered { start, omega, stop } => {
            let (why, advice) = stopped(*stop);
            format!(
                "none predicted: the branch stopped at Ω = {} ({why}) and does not reach Ω = {}, where this sweep starts{advice}",
                sig(*omega),
                short(*start)
            )
        }
        SweepEndDoc::UnstableEntry { omega } => format!(
            "none predicted: the branch is unstable where the sweep enters it (Ω = {})",
            sig(*omega)
        ),
        SweepEndDoc::BranchStopped { omega, stop } => {
            let (why, advice) = stopped(*stop);
            format!(
                "{}: the branch stopped at Ω = {} ({why}), before the end of the range{advice}",
                if jumped {
                    "nothing predicted beyond"
                } else {
                    "none predicted up to where the branch ends"
                },
                sig(*omega)
            )
        }
        SweepEndDoc::UnlocatedChange { between: [a, b] } => format!(
            "no prediction: the branch becomes unstable between Ω = {} and {} with no located bifurcation (a smaller --ds-max may locate it)",
            sig(*a),
            sig(*b)
        ),
        SweepEndDoc::UnlocatedTurn { between: [a, b] } => format!(
            "no prediction: Ω turns back between Ω = {} and {} with no located fold (a smaller --ds-max may locate it)",
            sig(*a),
            sig(*b)
        ),
        SweepEndDoc::NotFollowed | SweepEndDoc::LandingNotIntegrated => return None,
        SweepEndDoc::MaxJumps => "not followed further (the most jumps followed per sweep)".into(),
    })
}

/// The DOF of `dofs` with the largest |delta(d)|, and that delta (NaN when none is known).
fn largest(dofs: &[usize], delta: impl Fn(usize) -> Option<f64>) -> (usize, f64) {
    dofs.iter()
        .filter_map(|&d| Some((d, delta(d)?)))
        .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
        .unwrap_or((dofs.first().copied().unwrap_or(0), f64::NAN))
}

/// Where a predicted jump lands, or how the motion past the exit settles instead.
fn landing_text(doc: &Document, j: &JumpDoc, dofs: &[usize]) -> String {
    if let Some(w) = j.lands_at {
        let (d, dt) = largest(dofs, |d| j.delta_t_db.get(d).copied());
        let after = j.settled.as_ref().map_or(String::new(), |s| {
            format!(", period-1 after {} periods", s.periods)
        });
        return format!(
            "lands at Ω = {} ({}{after}), largest ΔT {dt:+.2} dB in {}",
            sig(w),
            j.landing_stability.unwrap_or(Stability::Unknown).name(),
            doc.dofs[d]
        );
    }
    if doc.provenance.landings == Some(Landings::None) {
        return "landing not integrated (--landings integrate: where the sweep lands, and on)"
            .into();
    }
    if let Some(e) = &j.settle_error {
        return format!("no landing: the integration past the exit failed ({e})");
    }
    let Some(s) = &j.settled else {
        return "no periodic landing found (the settled motion is not a solution of the balance)"
            .into();
    };
    let (d, dt) = largest(dofs, |d| Some(s.t_db.get(d)? - j.t_db.get(d)?));
    let measured = format!("time-domain ΔT {dt:+.2} dB in {}", doc.dofs[d]);
    let at = sig(s.omega);
    let layout = &doc.provenance.harmonics;
    match s.status {
        Status::Periodic => {
            let try_more = if layout.odd_only {
                "try more --harmonics or --even"
            } else {
                "try more --harmonics"
            };
            let why = match j.balance_stability {
                Some(label) => format!(
                    "the balance's solution from it is {}: the balance (H = {}{}) does not represent this motion",
                    label.name(),
                    layout.max_harmonic,
                    if layout.odd_only { ", odd harmonics" } else { "" }
                ),
                None => "Newton on the balance finds no solution from it".into(),
            };
            format!(
                "no landing: the motion settles period-1 at Ω = {at} after {} periods ({measured}), but {why}; {try_more}",
                s.periods
            )
        }
        Status::Subharmonic { period } => format!(
            "no landing: the motion settles on period-{period} motion at Ω = {at} after {} periods ({measured}), not a solution of the balance",
            s.periods
        ),
        Status::NotPeriodic => format!(
            "no landing: the motion is not periodic after {} periods at Ω = {at}: {} ({measured} over the last 200 periods)",
            s.periods,
            s.motion.as_ref().map_or_else(
                || "quasi-periodic or chaotic, or a transient slower than the cap".into(),
                motion_text
            )
        ),
    }
}

/// What the motion past an exit is, from the further periods integrated (stability::motion).
fn motion_text(m: &MotionDoc) -> String {
    let further = m.periods;
    let k =
        m.k.map_or_else(|| "undefined".into(), |k| format!("{k:.2}"));
    match m.verdict {
        MotionKind::Periodic { period } => {
            format!("period-{period} motion, reached within {further} further periods")
        }
        MotionKind::Transient => format!(
            "a transient slower than the cap (its stroboscopic spread still shrinks over {further} further periods, ratio {})",
            m.spread_ratio.map_or_else(|| "undefined".into(), |r| format!("{r:.2}"))
        ),
        MotionKind::QuasiPeriodic => format!(
            "quasi-periodic, on a torus (0-1 test K = {k} over {further} further periods; second frequency {} cycles per forcing period)",
            m.frequency.map_or_else(|| "undefined".into(), |f| format!("{f:.4}"))
        ),
        MotionKind::Chaotic => format!("chaotic (0-1 test K = {k} over {further} further periods)"),
        MotionKind::Undetermined => format!(
            "quasi-periodic or chaotic, undetermined (0-1 test K = {k} over {further} further periods)"
        ),
    }
}

/// The predicted jumps of the slow sweeps, each with its landing, and where each sweep's
/// prediction ends. Files without `prediction_ends` (older ones, or no stability) get the entry
/// rule from the branch's own labels.
fn render_predicted(o: &mut String, doc: &Document, dofs: &[usize]) {
    let (up, down) = jumps(doc);
    // Where each sweep enters the main branch: its lowest-Ω end (up) or highest-Ω end (down).
    let entry = |up: bool| {
        let points = &doc.branches.first()?.points;
        let (first, last) = (points.first()?, points.last()?);
        Some(if (first.omega <= last.omega) == up {
            first
        } else {
            last
        })
    };
    let end_of = |dir: &str| {
        doc.prediction_ends
            .iter()
            .flatten()
            .find(|e| e.direction == dir)
            .map(|e| &e.end)
    };
    let show =
        |v: Option<f64>, up: bool| match (v, end_of(if up { "up" } else { "down" }), entry(up)) {
            (Some(w), _, _) => format!("Ω = {}", sig(w)),
            (None, Some(end), _) => end_text(end, false).unwrap_or_else(|| "none".into()),
            (None, None, Some(p)) if p.stability == Stability::Unstable => format!(
                "none predicted: the branch is unstable where the sweep enters it (Ω = {})",
                sig(p.omega)
            ),
            (None, None, _) => "none in the traced range".to_string(),
        };
    let _ = writeln!(
        o,
        "  up-sweep (increasing Ω) jumps at:   {}",
        show(up, true)
    );
    let _ = writeln!(
        o,
        "  down-sweep (decreasing Ω) jumps at: {}",
        show(down, false)
    );
    for dir in ["up", "down"] {
        let mut jumped = false;
        for j in doc
            .predicted_jumps
            .iter()
            .flatten()
            .filter(|j| j.direction == dir)
        {
            jumped = true;
            let _ = writeln!(
                o,
                "  {dir} sweep leaves at Ω = {} ({}): {}",
                sig(j.omega),
                j.cause
                    .replace('_', " ")
                    .replace("neimark sacker", "Neimark–Sacker"),
                landing_text(doc, j, dofs)
            );
        }
        if let Some(text) = end_of(dir)
            .filter(|_| jumped)
            .and_then(|e| end_text(e, true))
        {
            let _ = writeln!(o, "  {dir} sweep: {text}");
        }
    }
}

/// One detected change of solution: its kind, the sweep's step, the refined interval, and the ΔT
/// that made it a candidate (the DOF of largest |ΔT₁|, over all DOFs: the one above the threshold).
fn jump_line(doc: &Document, jump: &Jump) -> String {
    let what = match jump.kind {
        JumpKind::Jump => "jump",
        JumpKind::IntoNonPeriodic => "enters non-periodic motion",
        JumpKind::OutOfNonPeriodic => "leaves non-periodic motion",
    };
    let dof = |d: usize| doc.dofs.get(d).map_or("?", String::as_str);
    let (d, dt) = jump.largest();
    let refined = jump.refined.as_ref().map_or(String::new(), |r| {
        let (rd, rdt) = r.largest();
        match r.confirmation {
            Confirmation::Resolved => format!(
                "; refined to Ω = {} … {}: ΔT = {rdt:+.2} dB in {}",
                sig(r.omega_before),
                sig(r.omega_after),
                dof(rd)
            ),
            Confirmation::Coexisting => format!(
                "; a slower sweep from Ω = {} reaches {} on another periodic state, {:+.2} dB away in {}: two states coexist there",
                sig(r.omega_before),
                sig(r.omega_after),
                -rdt,
                dof(rd)
            ),
        }
    });
    format!(
        "{what} between Ω = {} and {}: ΔT = {dt:+.2} dB in {}{refined}",
        sig(jump.omega_before),
        sig(jump.omega_after),
        dof(d)
    )
}

/// The time-domain part: per sweep its steady states, jumps, and the jumps harmonic balance predicts.
fn render_time_domain(o: &mut String, doc: &Document, td: &TimeDomain) {
    let _ = writeln!(o);
    let _ = writeln!(o, "time-domain sweeps (RK4, steady state per frequency from the previous one; T_NS of Eq. 17):");
    let (up, down) = jumps(doc);
    for sweep in &td.sweeps {
        let count =
            |f: &dyn Fn(&Status) -> bool| sweep.points.iter().filter(|p| f(&p.status)).count();
        let periodic = count(&|s| matches!(s, Status::Periodic));
        let subharmonic = count(&|s| matches!(s, Status::Subharmonic { .. }));
        let irregular = count(&|s| matches!(s, Status::NotPeriodic));
        let capped = sweep
            .points
            .iter()
            .filter(|p| p.settle == Settle::PeriodCap)
            .count();
        let (name, predicted) = match sweep.direction {
            Direction::Up => ("up", up),
            Direction::Down => ("down", down),
        };
        let _ = writeln!(
            o,
            "  {name} sweep: {} frequencies: {periodic} periodic, {subharmonic} subharmonic, {irregular} not periodic ({capped} at the period cap); {} periods integrated ({} of them refining jump candidates)",
            sweep.points.len(),
            sweep.periods_integrated,
            sweep.refinement_periods
        );
        for jump in &sweep.jumps {
            let _ = writeln!(o, "    {}", jump_line(doc, jump));
        }
        if let Some(w) = predicted {
            let matched = match_jumps(&sweep.jumps, &[w]);
            let text = match matched.first().and_then(|m| m.nearest.map(|j| (j, m.steps_away))) {
                Some((j, steps)) => format!(
                    "nearest time-domain jump between Ω = {} and {} ({steps:.1} frequency steps away)",
                    sig(sweep.jumps[j].omega_before),
                    sig(sweep.jumps[j].omega_after)
                ),
                None => "no time-domain jump".to_string(),
            };
            let _ = writeln!(
                o,
                "    harmonic balance predicts the {name}-sweep jump at Ω = {}: {text}",
                sig(w)
            );
        }
        for exit in doc
            .segment_exits
            .iter()
            .flatten()
            .filter(|e| e.direction == name)
        {
            let text = match (exit.exit, &exit.cause, exit.match_db, exit.steps_away) {
                (Some(w), Some(cause), Some(m), Some(steps)) => format!(
                    "on a branch segment (T within {m:.2} dB) that ends at Ω = {} ({cause}), {steps:.1} frequency steps from the jump",
                    sig(w)
                ),
                _ => format!("on no stable branch segment within {SEGMENT_MATCH_DB} dB (more --harmonics may resolve it)"),
            };
            let _ = writeln!(
                o,
                "    the jump after Ω = {} starts from a periodic state {text}",
                sig(exit.jump_before)
            );
        }
    }
}

/// The summary text for the DOFs `dofs` (indices into `doc.dofs`).
pub fn render(doc: &Document, dofs: &[usize]) -> String {
    let mut o = header(doc);
    for w in &doc.warnings {
        let _ = writeln!(o, "warning: {}", w.message);
    }
    if !doc.branches.is_empty() {
        render_branches(&mut o, doc, dofs);
    }
    if let Some(td) = &doc.time_domain {
        render_time_domain(&mut o, doc, td);
    }
    if let Some(search) = &doc.isola_search {
        render_isola_search(&mut o, doc, search, dofs);
    }
    o
}

/// Each branch the isola search traced (Ω span, peak T per DOF, stability), then what was
/// searched, so that "none found" is evidence.
fn render_isola_search(o: &mut String, doc: &Document, s: &IsolaSearchDoc, dofs: &[usize]) {
    let found: Vec<&BranchDoc> = doc
        .branches
        .iter()
        .filter(|b| b.kind != BranchKind::Main)
        .collect();
    let isolas = found.iter().filter(|b| b.kind == BranchKind::Isola).count();
    let _ = writeln!(
        o,
        "\ndetached branches (isolas) at {} = {}: {isolas} found{}",
        s.parameter,
        short(s.value),
        match found.len() - isolas {
            0 => String::new(),
            c => format!(", and {c} branch(es) connected to the main one"),
        }
    );
    for b in &found {
        let (lo, hi) = b.points.iter().fold((f64::INFINITY, 0.0f64), |(a, c), p| {
            (a.min(p.omega), c.max(p.omega))
        });
        let count = |st: Stability| b.points.iter().filter(|p| p.stability == st).count();
        let quantity = match has_amplitudes(doc) {
            true => Quantity::Amplitude,
            false => Quantity::Transmissibility,
        };
        let peaks: Vec<String> = dofs
            .iter()
            .filter_map(|&d| {
                branch_peak(b, d, quantity).map(|p| format!("{} {}", doc.dofs[d], sig(p.value)))
            })
            .collect();
        let _ = writeln!(
            o,
            "  branch {} ({}): Ω {} to {}, {} points ({} stable, {} unstable, {} marginal); peak {}: {}",
            b.id,
            kind_text(b),
            sig(lo),
            sig(hi),
            b.points.len(),
            count(Stability::Stable),
            count(Stability::Unstable),
            count(Stability::Marginal),
            match quantity {
                Quantity::Amplitude => "amplitude",
                _ => "T [dB]",
            },
            peaks.join("  ")
        );
        let turns: Vec<String> = s
            .fold_curves
            .iter()
            .filter(|f| f.branch == b.id)
            .map(|f| match f.turns.first() {
                Some([z, w]) => format!("{} = {} (Ω = {})", s.parameter, sig(*z), sig(*w)),
                None => format!("not found ({})", f.stop),
            })
            .collect();
        if !turns.is_empty() {
            let _ = writeln!(
                o,
                "    its folds, continued in {} (fold curves), meet in pairs at: {}",
                s.parameter,
                turns.join(", ")
            );
        }
        if let Some(check) = s.checks.iter().find(|c| c.branch == b.id) {
            render_check(o, check);
        }
    }
    if let Some(c) = &s.carried {
        render_carried(o, c);
    }
    let c = &s.counts.outcomes;
    let _ = writeln!(
        o,
        "searched: {} probe frequencies ({} log-spaced, refined at {} folds; ΔΩ/Ω from {:.1e} to {:.1e}); {} deflated Newton solves ({} random per probe, seed {}): {} new roots, {} back on known roots, {} stalled, {} out of iterations, {} singular, {} diverged; {} homotopy paths in {}{}; seeds from {} responses at neighbouring {}; {} main-branch roots deflated; {} branch points switched at; {} rounds; {} duplicates",
        s.grid_points,
        s.base_grid_points,
        s.refined_at.len(),
        s.spacing[0],
        s.spacing[1],
        s.counts.seeds,
        s.random_seeds_per_probe,
        s.seed,
        c.new_roots,
        c.known_root,
        c.stalled,
        c.max_iterations,
        c.singular,
        c.diverged,
        s.counts.homotopy_paths,
        s.parameter,
        s.homotopy_from
            .map_or_else(String::new, |f| format!(" from {}", short(f))),
        s.neighbour_branches,
        s.parameter,
        s.counts.known_roots,
        s.counts.branch_points,
        s.counts.rounds,
        s.counts.duplicates
    );
    if s.counts.on_known_branch > 0 {
        let _ = writeln!(
            o,
            "  {} traced branch(es) met the main branch at one of its roots: pieces of it, dropped",
            s.counts.on_known_branch
        );
    }
}

/// A detached branch's check as a true periodic orbit and at a higher H.
fn render_check(o: &mut String, c: &CurveCheckDoc) {
    if c.points_shot > 0 {
        let agrees = c.stability_agrees.map_or_else(String::new, |a| {
            format!("; stability agrees with the balance at {a} of them")
        });
        let _ = writeln!(
            o,
            "    shot as a true periodic orbit at {} points: {} converged to the balance's orbit (largest period-map residual {:.1e}, largest distance from the balance state {:.1e}){agrees}: {}",
            c.points_shot,
            c.points_confirmed,
            c.largest_residual.unwrap_or(f64::NAN),
            c.largest_distance.unwrap_or(f64::NAN),
            if c.confirmed { "confirmed" } else { "NOT CONFIRMED" }
        );
    }
    if let Some(h) = &c.higher {
        let _ = match (h.span, h.difference) {
            (Some([a, b]), Some(d)) => writeln!(
                o,
                "    at H = {}: Ω {} to {}, ends within {:.1e} ({} to {:.0e})",
                h.harmonics,
                sig(a),
                sig(b),
                d,
                if h.agrees { "agrees" } else { "DIFFERS" },
                h.tolerance
            ),
            _ => writeln!(
                o,
                "    at H = {}: not traced closed (carrying or tracing failed)",
                h.harmonics
            ),
        };
    }
}

/// The search at a low H whose isolas were carried up, and the windows probed at the traced H.
fn render_carried(o: &mut String, c: &CarriedDoc) {
    let isolas: Vec<String> = c
        .low_isolas
        .iter()
        .map(|l| {
            format!(
                "Ω {} to {} ({} of {} points carried)",
                sig(l.span[0]),
                sig(l.span[1]),
                l.points_carried,
                l.points_tried
            )
        })
        .collect();
    let k = &c.low_counts;
    let _ = writeln!(
        o,
        "carried up from H = {}: its search ({} probes, {} deflated Newton solves, {} homotopy paths in zeta{}, seeds from {} responses at neighbouring zeta, {} rounds) found {} isola(s): {}",
        c.low_harmonics,
        c.low_grid_points,
        k.seeds,
        k.homotopy_paths,
        c.low_homotopy_from
            .map_or_else(String::new, |f| format!(" from {}", short(f))),
        c.low_neighbour_branches,
        k.rounds,
        c.low_isolas.len(),
        isolas.join(", ")
    );
    let windows: Vec<String> = c
        .windows
        .iter()
        .map(|[a, b]| format!("{}-{}", sig(*a), sig(*b)))
        .collect();
    let _ = writeln!(
        o,
        "probed at this H only in Ω {} ({})",
        if windows.is_empty() {
            "nowhere".to_string()
        } else {
            windows.join(", ")
        },
        c.window_rule
    );
}
