//! What the tool writes: the JSON document ([`json`]), CSV ([`csv`]) and the terminal summary ([`summary`]).

pub mod csv;
pub mod figure;
pub mod json;
pub mod summary;
