//! Fig. 5: T_Fx and T_Mx at η = 1 % and η = 10 %, ζ = 0.01, harmonic balance H = 1 with Floquet
//! stability (unstable parts dashed).

use super::{comparison_panels, figure, Context, Run, RunOptions};
use crate::error::CliError;
use crate::figures::schema::FigureDoc;

const CAPTION: &str = "Fig. 5 Effects of excitation amplitude on transmissibility (a) T_Fx and (b) T_Mx, when ζ = 0.01. Dashed lines denote unstable solutions.";

/// Builds the figure.
pub fn build(ctx: &Context) -> Result<FigureDoc, CliError> {
    let runs = vec![
        Run::new(ctx, "eta0.01", "η = 1 %", RunOptions::new(0.01, 0.01))?,
        Run::new(ctx, "eta0.1", "η = 10 %", RunOptions::new(0.01, 0.1))?,
    ];
    let mut fig = figure(
        ctx,
        5,
        "Fig. 5 · Effect of excitation amplitude · ζ = 0.01 · harmonic balance H = 1 with Floquet stability".into(),
        CAPTION,
        &runs,
    );
    fig.panels = comparison_panels(&runs, &[("a", "Fx"), ("b", "Mx")]);
    Ok(fig)
}
