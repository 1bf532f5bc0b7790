//! What the tool writes beside the JSON document (qzs_model::response::document): CSV ([`csv`])
//! and the terminal summary ([`summary`]; of a backbone: [`modes`]), with number formatting
//! shared by them ([`mod@format`]). Figures and their files are in `crate::figures`.

pub mod csv;
pub mod format;
pub mod modes;
pub mod summary;
