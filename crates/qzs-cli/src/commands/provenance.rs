//! The provenance block every document carries (how it was made), shared by `trace` and `sweep`.

use super::Model;
use crate::output::json::{ContinuationInfo, Derived, Overrides, Provenance};
use crate::ModelArgs;
use continuation::Settings;
use periodic::balance::HbParameter;
use periodic::layout::HarmonicLayout;
use qzs_model::params::LawKind;
use qzs_model::platform::platform;

/// The name of a strut law as documents and messages spell it.
pub(crate) fn law_name(law: LawKind) -> &'static str {
    match law {
        LawKind::Cubic => "cubic",
        LawKind::Exact => "exact",
        LawKind::Linear => "linear",
    }
}

/// How a document was made: tool, model and parameters with overrides, the Ω range, harmonics,
/// settings.
pub fn provenance(
    model: &Model,
    overrides: &ModelArgs,
    (from, to): (f64, f64),
    harmonics: HarmonicLayout,
    settings: Settings,
) -> Provenance {
    let (params_source, parameters, derived, strut_model) = match model {
        Model::Hexapod { params, source } => {
            let strut = params.magnet_strut();
            let derived = Derived {
                law: law_name(params.strut.law).into(),
                alpha: strut.alpha,
                gamma: params.gamma(),
                gamma_taylor: strut.gamma_taylor(),
                excitation: params.excitation_amplitudes().to_vec(),
                linear_natural_frequencies: platform(params).linear_natural_frequencies(),
            };
            (source.clone(), Some(params.clone()), Some(derived), None)
        }
        Model::Strut { model, source } => (source.clone(), None, None, Some(*model)),
    };
    Provenance {
        tool: "qzs-cont".into(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        params_source,
        overrides: Overrides {
            zeta: overrides.zeta,
            eta: overrides.eta,
            linear: overrides.linear,
            k1: overrides.k1,
            k3: overrides.k3,
            force: overrides.force,
        },
        parameters,
        derived,
        strut_model,
        continuation: ContinuationInfo {
            parameter: HbParameter::Omega.name().into(),
            from,
            to,
        },
        harmonics,
        kinematics: "small".into(),
        harmonic_selection: None,
        settings,
    }
}
