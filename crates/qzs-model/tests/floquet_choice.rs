//! The Floquet method of a trace: by default Hill's while n(2H + 1) ≤ 30 and the
//! monodromy matrix above, recorded in the document's provenance, and the one that labels the
//! branch.
//!
//! The strut model x'' + 0.02x' + x³ = 0.05 cos Ωt, Ω 0.2 → 3: its symmetry-breaking branch point
//! at H = 7 is Ω = 0.280438 by the converged monodromy and 0.280304 by Hill's method (docs/
//! stability.md; tests/stability.rs `strut_model_branch_point_is_where_the_converged_monodromy_puts_it`),
//! 1.3e-4 apart, so the located point tells which method ran.

use continuation::Settings;
use periodic::provider::FloquetMethod;
use qzs_model::params::Params;
use qzs_model::response::document::{Document, Overrides, SpecialType};
use qzs_model::response::request::{Harmonics, Model, StrutKinematics, TraceRequest};
use qzs_model::response::trace::{trace, Hooks};
use qzs_model::strut_model::StrutModel;

fn request(h: usize, stability: bool, floquet: Option<FloquetMethod>) -> TraceRequest {
    TraceRequest {
        model: Model::Strut {
            model: StrutModel::default(),
            source: "default".into(),
        },
        overrides: Overrides {
            zeta: None,
            eta: None,
            linear: false,
            k1: None,
            k3: None,
            force: None,
            set: Vec::new(),
        },
        from: 0.2,
        to: 3.0,
        harmonics: Harmonics::Fixed(h),
        even: false,
        kinematics: StrutKinematics::Small,
        stability,
        floquet,
        landings: qzs_model::stability::Landings::Integrate,
        linear_counterpart: false,
        time_domain_points: None,
        samples: None,
        settings: Settings::default(),
        vary: None,
    }
}

fn traced(request: TraceRequest) -> Document {
    let traced = trace(&request, Hooks::default()).expect("trace");
    assert_eq!(
        traced.floquet.as_ref().map(|p| p.method()),
        traced.document.provenance.floquet,
        "the provider is the recorded method"
    );
    traced.document
}

/// The branch points of the main branch.
fn branch_points(doc: &Document) -> Vec<f64> {
    doc.branches[0]
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialType::BranchPoint)
        .map(|s| s.omega)
        .collect()
}

/// Strut model (n = 1): Hill up to H = 14, the monodromy at H = 15; no method without stability.
#[test]
fn the_default_is_hill_for_a_small_eigenproblem_and_the_monodromy_above() {
    for (h, method) in [(1, FloquetMethod::Hill), (7, FloquetMethod::Hill)] {
        assert_eq!(
            traced(request(h, true, None)).provenance.floquet,
            Some(method),
            "H = {h}"
        );
    }
    assert_eq!(
        traced(request(15, true, None)).provenance.floquet,
        Some(FloquetMethod::Monodromy)
    );
    assert_eq!(traced(request(7, false, None)).provenance.floquet, None);
}

/// The hexapod (n = 6): Hill at H = 1 (N = 18), the monodromy at H = 3 (N = 42), over Ω 2 → 2.1.
#[test]
fn the_hexapod_default_turns_to_the_monodromy_at_three_harmonics() {
    for (h, method) in [(1, FloquetMethod::Hill), (3, FloquetMethod::Monodromy)] {
        let mut params = Params::paper();
        params.zeta = [0.05; 6];
        let hexapod = TraceRequest {
            model: Model::Hexapod {
                params,
                source: "paper".into(),
            },
            from: 2.0,
            to: 2.1,
            ..request(h, true, None)
        };
        assert_eq!(traced(hexapod).provenance.floquet, Some(method), "H = {h}");
    }
}

/// At H = 7 the default (Hill, checked) puts the branch point where `Monodromy` does, at
/// 0.280438 (the converged monodromy's): next to it Hill's eigenvector fails its truncation check
/// and the monodromy labels the points, where unchecked Hill has the balance's 0.280304; an
/// explicit method holds at any H.
#[test]
fn the_chosen_method_labels_the_branch() {
    let default = traced(request(7, true, None));
    let monodromy = traced(request(7, true, Some(FloquetMethod::Monodromy)));
    assert_eq!(monodromy.provenance.floquet, Some(FloquetMethod::Monodromy));
    for (doc, expected) in [(&default, 0.280438), (&monodromy, 0.280438)] {
        let at = branch_points(doc);
        assert_eq!(at.len(), 1, "{at:?}");
        assert!((at[0] - expected).abs() < 2e-5, "{} vs {expected}", at[0]);
    }
    let forced = traced(request(15, true, Some(FloquetMethod::Hill)));
    assert_eq!(forced.provenance.floquet, Some(FloquetMethod::Hill));
}
