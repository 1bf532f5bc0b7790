//! What the tool writes: the JSON document ([`json`]), CSV ([`csv`]) and the terminal summary
//! ([`summary`]), with number formatting shared by them ([`format`]).

pub mod csv;
pub mod figure;
pub mod format;
pub mod json;
pub mod summary;
