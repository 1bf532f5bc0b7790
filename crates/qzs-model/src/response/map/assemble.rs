//! The curves, codimension-2 brackets and summary of a map from its samples, and the merging of
//! shard documents (the module documentation of [`super`]).

use super::{
    Codim2Doc, MapCurve, MapDocument, MapPoint, MapPointKind, SampleDoc, Side, SummaryRow,
    CODIM2_LOG, JOIN_TOL, MAP_SCHEMA, WINDOW_MARGIN,
};
use crate::response::error::ResponseError;

/// How well the turn `q` fits the curve through `a` by the trapezoid rule: the larger over ln ζ
/// and ln Ω of the rule's miss |ln q − ln a − (s_a + s_q)/2 · Δ| (Δ = ln η_q − ln η_a) over its
/// allowance [`JOIN_TOL`] + |s_q − s_a| |Δ| / 2 (the second-order term the rule accounts for,
/// which bounds its third-order error where the curve bends smoothly over the step); q fits when
/// this is ≤ 1 (module documentation of [`super`]).
fn misfit(a: &MapPoint, q: &MapPoint) -> f64 {
    let step = q.eta.ln() - a.eta.ln();
    let off = |i: usize, from: f64, to: f64| {
        let miss = (to.ln() - from.ln() - 0.5 * (a.slope[i] + q.slope[i]) * step).abs();
        miss / (JOIN_TOL + 0.5 * (q.slope[i] - a.slope[i]).abs() * step.abs())
    };
    off(0, a.zeta, q.zeta).max(off(1, a.omega, q.omega))
}

/// Joins the turns of the grid samples into curves, in increasing η: a turn continues the open
/// curve of its kind and DOF whose last point it fits ([`misfit`] ≤ 1), best fit first; a curve not continued at a sample stays open; a turn not taken begins a curve.
fn curves(doc: &MapDocument) -> Vec<MapCurve> {
    let grid = doc.provenance.eta_points;
    let mut open: Vec<MapCurve> = Vec::new();
    for sample in doc.samples.iter().filter(|s| s.index < grid) {
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (c, curve) in open.iter().enumerate() {
            let last = curve.points.last().expect("a curve has points");
            for (q, point) in sample.points.iter().enumerate() {
                let gap = misfit(last, point);
                if point.kind == last.kind && point.dof == last.dof && gap <= 1.0 {
                    pairs.push((gap, c, q));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut taken_curve = vec![false; open.len()];
        let mut taken_point = vec![false; sample.points.len()];
        for (_, c, q) in pairs {
            if !taken_curve[c] && !taken_point[q] {
                taken_curve[c] = true;
                taken_point[q] = true;
                open[c].points.push(sample.points[q].clone());
            }
        }
        for (point, taken) in sample.points.iter().zip(taken_point) {
            if !taken {
                open.push(MapCurve {
                    kind: point.kind,
                    dof: doc.dofs[point.dof].clone(),
                    points: vec![point.clone()],
                });
            }
        }
    }
    let mut closed = open;
    closed.sort_by(|a, b| {
        let key = |c: &MapCurve| (c.points[0].eta, c.points[0].omega);
        key(a)
            .0
            .total_cmp(&key(b).0)
            .then(key(a).1.total_cmp(&key(b).1))
    });
    closed
}

/// Whether the curves through `end` and `start` meet between their η, as their tangents tell
/// (the slopes): the tangent lines in (ln η, ln ζ) cross at an η between the two, and there the
/// tangent lines in ln Ω are within [`CODIM2_LOG`]. Parallel curves (as all are under the cubic
/// law's scaling) never meet.
fn tangents_meet(end: &MapPoint, start: &MapPoint) -> bool {
    let (ta, tb) = (end.eta.ln(), start.eta.ln());
    let line =
        |p: &MapPoint, i: usize, value: f64, t: f64| value.ln() + p.slope[i] * (t - p.eta.ln());
    let turn = end.slope[0] - start.slope[0];
    // ln ζ_end + s_end (t − t_a) = ln ζ_start + s_start (t − t_b), solved for t.
    let t = (start.zeta.ln() - end.zeta.ln() + end.slope[0] * ta - start.slope[0] * tb) / turn;
    (ta..=tb).contains(&t)
        && (line(end, 1, end.omega, t) - line(start, 1, start.omega, t)).abs() <= CODIM2_LOG
}

/// Where a curve ends at one grid sample and a curve of another kind and the same DOF begins at
/// the next and their tangents meet in between ([`tangents_meet`]), both of at least two points
/// (a one-point curve is more likely a missed join), away from the window's edges
/// ([`super::Codim2Doc`]).
fn codim2(curves: &[MapCurve], doc: &MapDocument) -> Vec<Codim2Doc> {
    let (lo, hi) = (doc.provenance.zeta[0], doc.provenance.zeta[1]);
    let inside =
        |p: &MapPoint| p.zeta >= lo * (1.0 + WINDOW_MARGIN) && p.zeta <= hi * (1.0 - WINDOW_MARGIN);
    let sample_of = |p: &MapPoint| doc.samples.iter().find(|s| s.eta == p.eta);
    let left = |s: Option<&SampleDoc>, dof: usize| {
        s.is_none_or(|s| s.fold_curves.iter().any(|c| c.dof == dof && c.left_above))
    };
    let clear = |p: &MapPoint| inside(p) && !left(sample_of(p), p.dof);
    let mut found = Vec::new();
    for a in curves {
        let end = a.points.last().expect("a curve has points");
        for b in curves {
            let start = &b.points[0];
            let next = start.eta > end.eta
                && a.points.len() >= 2
                && b.points.len() >= 2
                && clear(end)
                && clear(start)
                && curves_sample_gap(end, start, curves)
                && a.kind != b.kind
                && a.dof == b.dof
                && tangents_meet(end, start);
            if next {
                found.push(Codim2Doc {
                    kinds: [a.kind, b.kind],
                    dof: a.dof.clone(),
                    eta: [end.eta, start.eta],
                    zeta: [end.zeta, start.zeta],
                    omega: [end.omega, start.omega],
                });
            }
        }
    }
    found
}

/// `start` is at the grid sample right after `end`'s (no curve point lies strictly between
/// their η).
fn curves_sample_gap(end: &MapPoint, start: &MapPoint, curves: &[MapCurve]) -> bool {
    !curves
        .iter()
        .flat_map(|c| &c.points)
        .any(|p| p.eta > end.eta && p.eta < start.eta)
}

/// The designer's rows of every sample (grid and `at_eta`), per DOF with a fold curve.
fn summary(doc: &MapDocument) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    let mut samples: Vec<_> = doc.samples.iter().collect();
    samples.sort_by(|a, b| a.eta.total_cmp(&b.eta).then(a.index.cmp(&b.index)));
    for sample in samples {
        for (d, name) in doc.dofs.iter().enumerate() {
            let curves: Vec<_> = sample.fold_curves.iter().filter(|c| c.dof == d).collect();
            let of = |kinds: &[MapPointKind]| {
                sample
                    .points
                    .iter()
                    .filter(|p| p.dof == d && kinds.contains(&p.kind))
                    .map(|p| p.zeta)
                    .reduce(f64::max)
            };
            let jumps = of(&[MapPointKind::Cusp, MapPointKind::Merger]);
            let isolas = sample
                .points
                .iter()
                .filter(|p| p.dof == d && p.isola_side == Some(Side::Below))
                .map(|p| p.zeta)
                .reduce(f64::max);
            if curves.is_empty() && jumps.is_none() && isolas.is_none() {
                continue;
            }
            rows.push(SummaryRow {
                eta: sample.eta,
                dof: name.clone(),
                zeta_no_jumps: jumps,
                zeta_no_isolas: isolas,
                above_window: curves.iter().any(|c| c.left_above),
            });
        }
    }
    rows
}

/// `doc` with its samples sorted by index and its curves, codimension-2 brackets and summary.
pub(super) fn assembled(mut doc: MapDocument) -> MapDocument {
    doc.samples.sort_by_key(|s| s.index);
    doc.shard = None;
    doc.curves = curves(&doc);
    doc.codim2 = codim2(&doc.curves, &doc);
    doc.summary = summary(&doc);
    doc
}

/// Joins shard documents of one map into the document the unsplit run gives.
///
/// # Errors
/// [`ResponseError::Merge`] when a document is not a map shard, the shards' provenance or
/// count differ, or the samples do not cover the map exactly once.
pub fn merge(shards: Vec<MapDocument>) -> Result<MapDocument, ResponseError> {
    let mut shards = shards.into_iter();
    let mut whole = shards
        .next()
        .ok_or_else(|| ResponseError::Merge("no documents".into()))?;
    let check = |d: &MapDocument| match (d.schema.as_str(), d.shard) {
        (MAP_SCHEMA, Some(_)) => Ok(()),
        _ => Err(ResponseError::Merge(
            "not a shard of a map (`map --shard K/N --out`)".into(),
        )),
    };
    check(&whole)?;
    let count = whole.shard.map(|s| s[1]);
    let mut seen = vec![whole.shard.map(|s| s[0])];
    for d in shards {
        check(&d)?;
        if d.provenance != whole.provenance || d.dofs != whole.dofs {
            return Err(ResponseError::Merge(
                "the shards are of different maps (their provenance differs)".into(),
            ));
        }
        if d.shard.map(|s| s[1]) != count {
            return Err(ResponseError::Merge("the shards' counts N differ".into()));
        }
        seen.push(d.shard.map(|s| s[0]));
        whole.samples.extend(d.samples);
    }
    seen.sort();
    let expected: Vec<_> = (1..=count.unwrap_or(0)).map(Some).collect();
    if seen != expected {
        return Err(ResponseError::Merge(format!(
            "need each of the shards 1 to {} once, got {:?}",
            count.unwrap_or(0),
            seen.iter().flatten().collect::<Vec<_>>()
        )));
    }
    Ok(assembled(whole))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(eta: f64, zeta: f64, omega: f64, slope: [f64; 2]) -> MapPoint {
        MapPoint {
            kind: MapPointKind::Cusp,
            zeta,
            eta,
            omega,
            dof: 0,
            accuracy: 0.0,
            isola_side: None,
            slope,
        }
    }

    /// Two lines in (ln η, ln ζ, ln Ω) through a common point at ln η = 0 (ζ = Ω = 1), sampled at
    /// ln η = ∓0.1: their tangents meet in the bracket. Shifted apart in ln Ω by 0.2 they do not
    /// (0.2 > CODIM2_LOG); parallel in ζ they never do.
    #[test]
    fn tangents_meet_only_where_the_lines_cross() {
        let on = |t: f64, s: [f64; 2], shift: f64| {
            point(t.exp(), (s[0] * t).exp(), (s[1] * t + shift).exp(), s)
        };
        let (a, b) = ([0.3, 0.2], [-0.5, 0.6]);
        assert!(tangents_meet(&on(-0.1, a, 0.0), &on(0.1, b, 0.0)));
        assert!(!tangents_meet(&on(-0.1, a, 0.0), &on(0.1, b, 0.2)));
        assert!(!tangents_meet(&on(-0.1, a, 0.0), &on(0.1, a, 0.0)));
        // The crossing at ln η = 0 lies outside [0.1, 0.3].
        assert!(!tangents_meet(&on(0.1, a, 0.0), &on(0.3, b, 0.0)));
    }

    /// The trapezoid rule is exact on lines and on ln ζ = t²-curves with slopes 2t; a point off by
    /// 2 JOIN_TOL in ln Ω on the line of slope 1/3 misfits by 2, and by 2/3 where the slopes differ
    /// by 4 JOIN_TOL over a step of 1 (allowance JOIN_TOL + 2 JOIN_TOL).
    #[test]
    fn the_misfit_is_the_trapezoid_rules_miss_over_its_allowance() {
        let a = point(1.0, 1.0, 1.0, [0.0, 1.0 / 3.0]);
        let q = point(
            0.5_f64.exp(),
            0.25_f64.exp(),
            (0.5_f64 / 3.0).exp(),
            [1.0, 1.0 / 3.0],
        );
        assert!(misfit(&a, &q) < 1e-9, "{}", misfit(&a, &q));
        let off = point(q.eta, q.zeta, q.omega * (2.0 * JOIN_TOL).exp(), q.slope);
        assert!(
            (misfit(&a, &off) - 2.0).abs() < 1e-9,
            "{}",
            misfit(&a, &off)
        );
        let s = [0.0, 1.0 / 3.0 + 4.0 * JOIN_TOL];
        let bent = point(
            1.0_f64.exp(),
            1.0,
            (1.0 / 3.0 + 2.0 * JOIN_TOL + 2.0 * JOIN_TOL).exp(),
            s,
        );
        assert!(
            (misfit(&a, &bent) - 2.0 / 3.0).abs() < 1e-9,
            "{}",
            misfit(&a, &bent)
        );
    }
}
