//! Fig. 4: T_Fz and T_Mz at light (ζ = 0.01) and heavy (ζ = 0.1) damping, η = 1 %, harmonic
//! balance H = 1 with Floquet stability (unstable parts dashed).
//!
//! Detached branches (isolas, the paper's "bubble" of T_Mz) are the subject of
//! `qzs-cont isolas` (issue #8): append them to `runs[k].doc.branches` as `BranchDoc`s of kind
//! `isola` (with their points' stability labels) before the panels are built, and
//! [`branch_curves`] draws each as one more curve of its run, in the run's colour, solid where
//! stable and dashed where unstable, with its own key numbers in the JSON.

use super::{branch_curves, figure, transmissibility_panel, Context, Run, BLUE, RED};
use crate::error::CliError;
use crate::output::figure::FigureDoc;

const CAPTION: &str = "Fig. 4 Effects of damping on transmissibility (a) T_Fz and (b) T_Mz, when η = 1%. Dashed lines denote unstable solutions in the case of ζ = 0.01.";

/// The runs of the figure, light damping first.
fn runs(ctx: &Context) -> Result<Vec<Run>, CliError> {
    let runs = vec![
        Run::trace(
            ctx,
            "zeta0.01",
            "ζ = 0.01",
            &["--zeta", "0.01", "--eta", "0.01"],
        )?,
        Run::trace(
            ctx,
            "zeta0.1",
            "ζ = 0.1",
            &["--zeta", "0.1", "--eta", "0.01"],
        )?,
    ];
    // Detached branches (issue #8) go here: push them onto runs[0].doc.branches.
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
    fig.panels = [("a", "Fz"), ("b", "Mz")]
        .iter()
        .map(|&(id, dof)| {
            let curves = runs
                .iter()
                .zip([BLUE, RED])
                .flat_map(|(run, colour)| branch_curves(run, run.dof(dof), colour))
                .collect();
            transmissibility_panel(id, dof, curves)
        })
        .collect();
    Ok(fig)
}
