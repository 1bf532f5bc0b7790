//! Fig. 3: the six transmissibilities at ζ = 0.1, η = 1 %: the QZS harmonic balance (H = 1,
//! solid), the linear counterpart (dashed, closed form) and time-domain up and down sweeps
//! (hollow circles, Eq. 17).

use super::{
    branch_curves, figure, linear_curve, sweep_curves, transmissibility_panel, Context, Run,
    RunOptions, BLUE, ORANGE,
};
use crate::error::CliError;
use crate::figures::schema::FigureDoc;

/// Time-domain frequencies per sweep direction (log-spaced over the range).
pub const SWEEP_POINTS: usize = 60;

const CAPTION: &str = "Fig. 3 Transmissibility of the QZS platform compared with its linear counterpart: (a) T_Fx, (b) T_Fy, (c) T_Fz, (d) T_Mx, (e) T_My, and (f) T_Mz. Solid lines and dashed lines denote theoretical results of the QZS system (QZS-T) and its linear counterpart, respectively, and hollow cycles represent numerical results of the QZS system (QZS-N).";

/// Builds the figure.
pub fn build(ctx: &Context) -> Result<FigureDoc, CliError> {
    let run = Run::new(
        ctx,
        "qzs",
        "QZS, harmonic balance H = 1",
        RunOptions {
            compare_linear: true,
            validate: Some(SWEEP_POINTS),
            ..RunOptions::new(0.1, 0.01)
        },
    )?;
    let mut fig = figure(
        ctx,
        3,
        "Fig. 3 · Six transmissibilities, QZS vs linear counterpart · ζ = 0.1 · η = 1 %".into(),
        CAPTION,
        std::slice::from_ref(&run),
    );
    let ids = ["a", "b", "c", "d", "e", "f"];
    fig.panels = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
        .iter()
        .zip(ids)
        .map(|(&dof, id)| {
            let d = run.dof(dof);
            let mut curves = branch_curves(&run, d, BLUE);
            curves.extend(linear_curve(&run, d, ORANGE));
            curves.extend(sweep_curves(&run, d));
            transmissibility_panel(id, dof, curves)
        })
        .collect();
    Ok(fig)
}
