//! The curves, codimension-2 brackets and summary of a map from its samples, and the merging of
//! shard documents (the module documentation of [`super`]).

use super::{
    Codim2Doc, MapCurve, MapDocument, MapPoint, MapPointKind, SampleDoc, Side, SummaryRow,
    JOIN_LOG, MAP_SCHEMA, WINDOW_MARGIN,
};
use crate::response::error::ResponseError;

/// Where `curve` is expected at η: its last point, moved along the straight line in
/// (ln η, ln ζ, ln Ω) through its last two points when it has two.
fn predicted(curve: &MapCurve, eta: f64) -> (f64, f64) {
    let last = curve.points.last().expect("a curve has points");
    let at = (last.zeta.ln(), last.omega.ln());
    match curve.points.len() {
        0 | 1 => at,
        k => {
            let prev = &curve.points[k - 2];
            let t = (eta.ln() - last.eta.ln()) / (last.eta.ln() - prev.eta.ln());
            (
                at.0 + t * (last.zeta.ln() - prev.zeta.ln()),
                at.1 + t * (last.omega.ln() - prev.omega.ln()),
            )
        }
    }
}

/// Joins the turns of neighbouring grid samples into curves: one kind and DOF, within
/// [`JOIN_LOG`] of the curve's predicted (ln ζ, ln Ω) ([`predicted`]; the larger of the two
/// differences; for a curve of one point, [`JOIN_LOG`] plus the step in ln η), nearest first.
fn curves(doc: &MapDocument) -> Vec<MapCurve> {
    let grid = doc.provenance.eta_points;
    let mut open: Vec<MapCurve> = Vec::new();
    let mut closed: Vec<MapCurve> = Vec::new();
    for sample in doc.samples.iter().filter(|s| s.index < grid) {
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (c, curve) in open.iter().enumerate() {
            let last = curve.points.last().expect("a curve has points");
            let (zeta, omega) = predicted(curve, sample.eta);
            // A curve of one point has no prediction: it may have moved by up to the step in ln η.
            let reach = match curve.points.len() {
                1 => JOIN_LOG + (sample.eta / last.eta).ln().abs(),
                _ => JOIN_LOG,
            };
            for (q, point) in sample.points.iter().enumerate() {
                let gap = (point.omega.ln() - omega)
                    .abs()
                    .max((point.zeta.ln() - zeta).abs());
                if point.kind == last.kind && point.dof == last.dof && gap <= reach {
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
        let mut next = Vec::new();
        for (curve, taken) in open.into_iter().zip(taken_curve) {
            match taken {
                true => next.push(curve),
                false => closed.push(curve),
            }
        }
        for (point, taken) in sample.points.iter().zip(taken_point) {
            if !taken {
                next.push(MapCurve {
                    kind: point.kind,
                    dof: doc.dofs[point.dof].clone(),
                    points: vec![point.clone()],
                });
            }
        }
        open = next;
    }
    closed.extend(open);
    closed.sort_by(|a, b| {
        let key = |c: &MapCurve| (c.points[0].eta, c.points[0].omega);
        key(a)
            .0
            .total_cmp(&key(b).0)
            .then(key(a).1.total_cmp(&key(b).1))
    });
    closed
}

/// Where a curve ends at one grid sample and a curve of another kind and the same DOF begins at
/// the next, within [`JOIN_LOG`] in ln Ω, both of at least two points (a one-point curve is more
/// likely a missed join), away from the window's edges ([`super::Codim2Doc`]).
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
                && (start.omega.ln() - end.omega.ln()).abs() <= JOIN_LOG;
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
