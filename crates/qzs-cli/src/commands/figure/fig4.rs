//! Fig. 4: T_Fz and T_Mz at light (ζ = 0.01) and heavy (ζ = 0.1) damping, η = 1 %, harmonic
//! balance H = 1 with Floquet stability (unstable parts dashed).
//!
//! The light-damping run is `qzs-cont isolas` (`isolas_grid`): the main branch and the detached branches (the
//! paper's "bubble" of T_Mz) the search finds; [`super::branch_curves`] draws each as one more curve of
//! its run, in the run's colour, solid where stable and dashed where unstable, with its own key
//! numbers in the JSON.

use super::{comparison_panels, figure, Context, Run, RunOptions};
use crate::error::CliError;
use crate::figures::schema::FigureDoc;

const CAPTION: &str = "Fig. 4 Effects of damping on transmissibility (a) T_Fz and (b) T_Mz, when η = 1%. Dashed lines denote unstable solutions in the case of ζ = 0.01.";

/// The runs of the figure, light damping first.
fn runs(ctx: &Context) -> Result<Vec<Run>, CliError> {
    let runs = vec![
        Run::new(
            ctx,
            "zeta0.01",
            "ζ = 0.01",
            RunOptions {
                isolas_grid: Some(675),
                ..RunOptions::new(0.01, 0.01)
            },
        )?,
        Run::new(ctx, "zeta0.1", "ζ = 0.1", RunOptions::new(0.1, 0.01))?,
    ];
    Ok(runs)
}

/// Builds the figure.
pub fn build(ctx: &Context) -> Result<FigureDoc, CliError> {
    let runs = runs(ctx)?;
    let mut fig = figure(
        ctx,
        4,
        "Fig. 4 · Effect of damping · η = 1 % · harmonic balance H = 1 with Floquet stability"
            .into(),
        CAPTION,
        &runs,
    );
    fig.panels = comparison_panels(&runs, &[("a", "Fz"), ("b", "Mz")]);
    Ok(fig)
}
