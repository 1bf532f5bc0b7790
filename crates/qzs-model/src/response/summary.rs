//! The summary numbers of a frequency-response document: per DOF the peak transmissibility (or,
//! for a model file, the peak amplitudes) and the isolation onset, the folds with the turn of Ω, and the jump frequencies of slow sweeps by
//! the model's one rule ([`crate::stability::leaving()`]). The CLI prints them.

use super::document::{
    BaseResponseDoc, BranchDoc, BranchKind, Document, PointDoc, SpecialDoc, SpecialType, Stability,
};
use crate::stability::{leaving, sweep_end, Leaving};
use crate::time_domain::Direction;

/// A per-DOF quantity of the points and special points of a document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// T in dB (Eq. 16), `t_db`.
    Transmissibility,
    /// A model file's first-harmonic amplitude, `amplitude`.
    Amplitude,
    /// A model file's max over the period of |u|, `peak`.
    Displacement,
    /// A base-excited model file's displacement transmissibility, `base.transmissibility`.
    BaseTransmissibility,
}

impl Quantity {
    /// The values per DOF among a point's or special point's fields (empty when absent).
    fn of<'a>(
        self,
        t_db: &'a [f64],
        amplitude: &'a Option<Vec<f64>>,
        peak: &'a Option<Vec<f64>>,
        base: &'a Option<BaseResponseDoc>,
    ) -> &'a [f64] {
        match self {
            Quantity::Transmissibility => t_db,
            Quantity::Amplitude => amplitude.as_deref().unwrap_or_default(),
            Quantity::Displacement => peak.as_deref().unwrap_or_default(),
            Quantity::BaseTransmissibility => base.as_ref().map_or(&[], |b| &b.transmissibility),
        }
    }

    fn point(self, p: &PointDoc) -> &[f64] {
        self.of(&p.t_db, &p.amplitude, &p.peak, &p.base)
    }

    fn special(self, s: &SpecialDoc) -> &[f64] {
        self.of(&s.t_db, &s.amplitude, &s.peak, &s.base)
    }
}

/// Peak of a [`Quantity`] for one DOF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Ω at the peak.
    pub omega: f64,
    /// The quantity at the peak (T in dB, or an amplitude).
    pub value: f64,
}

/// Where T stays below 0 dB.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Onset {
    /// T < 0 dB for every Ω above this one (the highest 0 dB crossing).
    At(f64),
    /// T < 0 dB over the whole traced range.
    WholeRange,
    /// T ≥ 0 dB at the top of the traced range: no isolation up to there.
    NotReached,
}

/// Which way the continued parameter λ (Ω, or with `trace --vary` its parameter) turns at a
/// fold, along the branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    /// λ has a local maximum: an up-sweep jumps here.
    Maximum,
    /// λ has a local minimum: a down-sweep jumps here.
    Minimum,
    /// Neighbouring points do not tell.
    Unclear,
}

/// A fold with its turn.
#[derive(Debug, Clone, PartialEq)]
pub struct Fold {
    /// Branch id.
    pub branch: usize,
    /// The continued parameter λ at the fold ([`SpecialDoc::lambda`]).
    pub lambda: f64,
    /// T per DOF at the fold.
    pub t_db: Vec<f64>,
    /// With a model file: the first-harmonic amplitude per DOF at the fold.
    pub amplitude: Option<Vec<f64>>,
    /// Turn of λ.
    pub turn: Turn,
}

/// Quadratic refinement of a discrete maximum at index `i` of values `v` over arclengths `s`:
/// returns the vertex offset from `s[i]`, clamped to the neighbouring interval, and the value there.
fn refine_max(s: [f64; 3], v: [f64; 3]) -> Option<(f64, f64, f64)> {
    let (h1, h2) = (s[1] - s[0], s[2] - s[1]);
    if !(h1 > 0.0 && h2 > 0.0) {
        return None;
    }
    let c = ((v[2] - v[1]) / h2 + (v[0] - v[1]) / h1) / (h1 + h2);
    let b = (v[2] - v[1]) / h2 - c * h2;
    if c.is_nan() || c >= 0.0 {
        return None;
    }
    let d = (-b / (2.0 * c)).clamp(-h1, h2);
    Some((d, v[1] + b * d + c * d * d, c))
}

/// Value at offset `d` from `s[1]` of the quadratic through (s, v).
fn quadratic_at(s: [f64; 3], v: [f64; 3], d: f64) -> f64 {
    let (h1, h2) = (s[1] - s[0], s[2] - s[1]);
    let c = ((v[2] - v[1]) / h2 + (v[0] - v[1]) / h1) / (h1 + h2);
    let b = (v[2] - v[1]) / h2 - c * h2;
    v[1] + b * d + c * d * d
}

/// T_d of a per-DOF array; NaN (which no comparison accepts) when `d` is not in it.
fn at(t_db: &[f64], d: usize) -> f64 {
    t_db.get(d).copied().unwrap_or(f64::NAN)
}

/// Peak of the quantity `q` of DOF d on one branch: the branch's located peak of the amplitude
/// ([`BranchDoc::peaks`]) where it has one; else the largest point value, refined by a parabola
/// through it and its neighbours on the arclength (the quantity and ln Ω both interpolated), or a
/// located special point if higher. None when no point has a finite value.
pub fn branch_peak(b: &BranchDoc, d: usize, q: Quantity) -> Option<Peak> {
    if let (Quantity::Amplitude, Some(located)) = (q, b.peaks.as_ref().and_then(|p| p.get(d))) {
        return Some(Peak {
            omega: located.omega,
            value: located.amplitude,
        });
    }
    let pts = &b.points;
    let value = |p: &PointDoc| at(q.point(p), d);
    let (i, best) = pts
        .iter()
        .enumerate()
        .filter(|(_, p)| value(p).is_finite())
        .max_by(|a, b| value(a.1).total_cmp(&value(b.1)))?;
    let mut peak = Peak {
        omega: best.omega,
        value: value(best),
    };
    if i > 0 && i + 1 < pts.len() {
        let s = [0.0, pts[i].ds, pts[i].ds + pts[i + 1].ds];
        let v = [value(&pts[i - 1]), value(&pts[i]), value(&pts[i + 1])];
        if let Some((off, t, _)) = refine_max(s, v) {
            let w = [
                pts[i - 1].omega.ln(),
                pts[i].omega.ln(),
                pts[i + 1].omega.ln(),
            ];
            let omega = quadratic_at(s, w, off).exp();
            if t.is_finite() && omega.is_finite() && t >= peak.value {
                peak = Peak { omega, value: t };
            }
        }
    }
    for sp in &b.special_points {
        if at(q.special(sp), d) > peak.value {
            peak = Peak {
                omega: sp.omega,
                value: at(q.special(sp), d),
            };
        }
    }
    Some(peak)
}

/// Every Ω where T_d crosses 0 dB on a branch: located events where the engine found them, else
/// linear interpolation in ln Ω between the two points whose T differ in sign.
fn crossings(b: &BranchDoc, d: usize, dof: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let located: Vec<_> = b
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialType::ZeroDbCrossing && s.dof.as_deref() == Some(dof))
        .collect();
    out.extend(located.iter().map(|s| s.omega));
    for (i, w) in b.points.windows(2).enumerate() {
        let (t0, t1) = (at(&w[0].t_db, d), at(&w[1].t_db, d));
        if t0 == 0.0 {
            out.push(w[0].omega);
        }
        if t0 * t1 < 0.0 && !located.iter().any(|s| s.after_point == i) {
            let f = t0 / (t0 - t1);
            out.push((w[0].omega.ln() + f * (w[1].omega.ln() - w[0].omega.ln())).exp());
        }
    }
    out
}

/// Isolation onset of DOF `d` over all branches: the highest Ω at which any part of any branch
/// has T ≥ 0 dB. On a continuous branch that supremum is a 0 dB crossing or a fold inside the
/// T ≥ 0 region (where a multi-valued response turns back), so both are candidates, with the
/// points themselves as a discrete fallback. Stability labels are not consulted. None when `d` is
/// not a DOF of `doc`.
pub fn onset(doc: &Document, d: usize) -> Option<Onset> {
    let dof = doc.dofs.get(d)?;
    let top = doc
        .branches
        .iter()
        .flat_map(|b| b.points.iter())
        .max_by(|a, b| a.omega.total_cmp(&b.omega));
    if !top.is_some_and(|p| at(&p.t_db, d) < 0.0) {
        return Some(Onset::NotReached);
    }
    let crossing = doc.branches.iter().flat_map(|b| crossings(b, d, dof));
    let folds = doc
        .branches
        .iter()
        .flat_map(|b| &b.special_points)
        .filter(|s| s.kind == SpecialType::Fold && at(&s.t_db, d) >= 0.0)
        .map(|s| s.omega);
    let points = doc
        .branches
        .iter()
        .flat_map(|b| &b.points)
        .filter(|p| at(&p.t_db, d) >= 0.0)
        .map(|p| p.omega);
    let highest = crossing.chain(folds).chain(points).max_by(f64::total_cmp);
    Some(highest.map_or(Onset::WholeRange, Onset::At))
}

/// The turn of λ at a fold from the nearest points before and after it that differ in λ.
fn turn(b: &BranchDoc, after: usize, lambda: f64) -> Turn {
    let tol = 1e-12 * lambda.abs().max(1e-300);
    let before = b
        .points
        .get(..=after)
        .unwrap_or_default()
        .iter()
        .rev()
        .map(|p| p.lambda() - lambda)
        .find(|v| v.abs() > tol);
    let after = b
        .points
        .get(after + 1..)
        .unwrap_or_default()
        .iter()
        .map(|p| p.lambda() - lambda)
        .find(|v| v.abs() > tol);
    match (before, after) {
        (Some(a), Some(c)) if a < 0.0 && c < 0.0 => Turn::Maximum,
        (Some(a), Some(c)) if a > 0.0 && c > 0.0 => Turn::Minimum,
        _ => Turn::Unclear,
    }
}

/// All folds, in branch then arclength order.
pub fn folds(doc: &Document) -> Vec<Fold> {
    let mut out = Vec::new();
    for b in &doc.branches {
        for s in b
            .special_points
            .iter()
            .filter(|s| s.kind == SpecialType::Fold)
        {
            out.push(Fold {
                branch: b.id,
                lambda: s.lambda(),
                t_db: s.t_db.clone(),
                amplitude: s.amplitude.clone(),
                turn: turn(b, s.after_point, s.lambda()),
            });
        }
    }
    out
}

/// Whether the stability of every point of `b` was computed (its label may still be `unknown`
/// where the checks of its multipliers failed: `floquet.unresolved`).
pub fn labelled(b: &BranchDoc) -> bool {
    b.points
        .iter()
        .all(|p| p.stability != Stability::Unknown || p.floquet.is_some())
}

/// Predicted jump frequencies (up-sweep, down-sweep): the document's predicted jumps, else on the
/// first open main branch by the model's rule ([`crate::stability::leaving()`], with the labels
/// when the points carry them): a sweep enters at
/// the branch's first point when Ω rises along it (the up-sweep; the down-sweep at the last),
/// none when that point is unstable.
pub fn jumps(doc: &Document) -> (Option<f64>, Option<f64>) {
    if let Some(predicted) = &doc.predicted_jumps {
        let first = |dir: &str| {
            predicted
                .iter()
                .find(|j| j.direction == dir)
                .map(|j| j.omega)
        };
        return (first("up"), first("down"));
    }
    let Some(b) = doc
        .branches
        .iter()
        .find(|b| b.kind == BranchKind::Main && !b.closed)
    else {
        return (None, None);
    };
    let rising = b.points.first().map(|p| p.omega) <= b.points.last().map(|p| p.omega);
    (
        leaves(b, rising, Direction::Up),
        leaves(b, !rising, Direction::Down),
    )
}

/// Ω where a sweep in `direction` entering `b` at its first point (`forward`) or its last leaves
/// it: the located fold or bifurcation of [`leaving`]; None at the branch end, where nothing was
/// located, or when the entry point is unstable.
fn leaves(b: &BranchDoc, forward: bool, direction: Direction) -> Option<f64> {
    let n = b.points.len();
    let last = n.checked_sub(1)?;
    let start = if forward { 0 } else { last };
    let unstable = |i: usize| b.points[i].stability == Stability::Unstable;
    if unstable(start) {
        return None;
    }
    let walk = leaving(
        n,
        start,
        forward,
        (direction, sweep_end(&b.points, |p| p.omega, direction)),
        |i| b.points[i].omega,
        unstable,
    );
    let located = b.special_points.iter().filter(|s| match walk {
        Leaving::Turns { .. } => s.kind == SpecialType::Fold,
        _ => s.kind.is_bifurcation(),
    });
    walk.pick(forward, located.map(|s| (s.after_point, s.omega)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_vertex_is_found() {
        // v = 1 − (s − 0.3)², sampled at 0, 0.5, 1.
        let f = |s: f64| 1.0 - (s - 0.3) * (s - 0.3);
        let (d, v, _) = refine_max([0.0, 0.5, 1.0], [f(0.0), f(0.5), f(1.0)]).unwrap();
        assert!((d + 0.2).abs() < 1e-12 && (v - 1.0).abs() < 1e-12);
    }
}
