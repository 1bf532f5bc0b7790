//! The frequency-response workflow as a library: a typed request in, a versioned document out.
//!
//! - [`request`]: the typed request ([`request::TraceRequest`]: model, range, harmonics,
//!   stability, linear counterpart, time-domain validation, settings) and its validation.
//! - [`trace`]: the main branch (start guesses, harmonic enrichment, the onset monitors, Hill)
//!   and its document: special points, predicted jumps, segment exits, warnings.
//! - [`vary`]: the keys a trace may continue in at fixed Ω (`--vary`), and the operating point
//!   of a value of the continued parameter.
//! - [`isolas`]: the search for detached branches over a traced range, and their fold curves.
//! - [`nonlinear_modes`]: the backbone of a nonlinear mode (EPMC) and its document.
//! - [`map`]: design maps over (ζ, η): cusp, isola-birth and merger curves from fold curves.
//! - [`sweep`]: time-domain sweeps (Eq. 17) as a document; the runner `trace` validates with.
//! - [`monitors`]: the 0 dB transmissibility monitors (the isolation onsets).
//! - [`document`]: the versioned serde document (docs/schema.md), its schema constants, and the
//!   reading of version 1 and 2 files.
//! - [`amplitude`]: a model file's amplitudes per point: first harmonic and peak of |u|.
//! - [`fold_clusters`]: the `fold_cluster` warnings (folds crowded where a sharp element is
//!   under-sampled).
//! - [`summary`]: the summary numbers of a document: peaks, onsets, folds, jumps.
//! - [`error`]: [`error::ResponseError`], naming the request field or the failing stage.
//!
//! The caller shows progress: [`trace::Hooks`] carries an engine observer and a sweep tick.

pub mod amplitude;
pub mod carry;
pub mod document;
pub mod error;
pub mod fold_clusters;
pub mod isolas;
pub mod map;
pub mod monitors;
pub mod nonlinear_modes;
pub mod peaks;
pub mod request;
pub mod resolution;
pub mod summary;
pub mod sweep;
pub mod trace;
pub mod vary;
