//! Fig. 2: force and stiffness of one strut against its displacement, the exact magnet law
//! (Eq. 4, α = α_QZS) and the cubic fit f̄ = γ x̄³ (Eq. 5), over the fit range of γ.

use super::{curve, figure, with_points, Context, BLUE, ORANGE};
use crate::figures::schema::{CurveKind, CurveStyle, FigureDoc, LegendPosition, PanelDoc, Scale};

/// Samples of x̄ (odd, so x̄ = 0 is one of them).
const SAMPLES: usize = 401;

const CAPTION: &str =
    "Fig. 2 (a) Force and (b) stiffness versus displacement relationships of the QZS strut";

/// Builds the figure (closed forms: no runs).
pub fn build(ctx: &Context) -> FigureDoc {
    let strut = ctx.params.magnet_strut();
    let gamma = ctx.params.gamma();
    let [lo, hi] = ctx.params.strut.gamma_fit_range;
    let x: Vec<f64> = (0..SAMPLES)
        .map(|i| lo + (hi - lo) * i as f64 / (SAMPLES - 1) as f64)
        .collect();
    let exact_f: Vec<f64> = x.iter().map(|&x| strut.force(x)).collect();
    let cubic_f: Vec<f64> = x.iter().map(|&x| gamma * x.powi(3)).collect();
    let exact_k: Vec<f64> = x.iter().map(|&x| strut.stiffness(x)).collect();
    let cubic_k: Vec<f64> = x.iter().map(|&x| 3.0 * gamma * x * x).collect();
    let max_error = exact_f
        .iter()
        .zip(&cubic_f)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);

    let exact = |y: Vec<f64>| {
        with_points(
            curve(
                "exact law (Eq. 4)".into(),
                CurveKind::StrutLaw,
                CurveStyle::Solid,
                BLUE,
            ),
            x.clone(),
            y,
        )
    };
    let cubic = |label: &str, y: Vec<f64>| {
        with_points(
            curve(
                label.into(),
                CurveKind::StrutLaw,
                CurveStyle::Dashed,
                ORANGE,
            ),
            x.clone(),
            y,
        )
    };
    let panel = |id: &str, title: &str, y_label: &str, legend, curves| PanelDoc {
        id: id.into(),
        title: title.into(),
        x_label: "displacement x/R".into(),
        y_label: y_label.into(),
        x_scale: Scale::Linear,
        legend,
        curves,
    };
    let mut fig = figure(
        ctx,
        2,
        format!(
            "Fig. 2 · QZS strut: exact magnet law (α = α_QZS = {:.6}) and cubic fit (γ = {:.6})",
            strut.alpha, gamma
        ),
        CAPTION,
        &[],
    );
    fig.panels = vec![
        panel(
            "a",
            "(a) force",
            "force f/(k_v R)",
            LegendPosition::UpperLeft,
            vec![exact(exact_f), cubic("cubic fit γx³ (Eq. 5)", cubic_f)],
        ),
        panel(
            "b",
            "(b) stiffness",
            "stiffness (df/dx)/k_v",
            LegendPosition::UpperMiddle,
            vec![exact(exact_k), cubic("cubic fit 3γx²", cubic_k)],
        ),
    ];
    fig.facts.extend([
        ("alpha_qzs".to_string(), strut.alpha),
        ("gamma".to_string(), gamma),
        ("gamma_taylor".to_string(), strut.gamma_taylor()),
        ("fit_range_lo".to_string(), lo),
        ("fit_range_hi".to_string(), hi),
        ("stiffness_at_0".to_string(), strut.stiffness(0.0)),
        ("max_force_error".to_string(), max_error),
    ]);
    fig
}
