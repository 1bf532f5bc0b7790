//! Parameter files: the paper's set loads; every bad file gets a one-line error naming the field.

use qzs_model::params::{Params, PAPER_JSON};

fn edit(from: &str, to: &str) -> String {
    assert!(
        PAPER_JSON.contains(from),
        "fixture text {from:?} not in paper.json"
    );
    PAPER_JSON.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    let message = Params::from_json(text)
        .expect_err("must be rejected")
        .to_string();
    assert!(
        !message.contains('\n'),
        "error must be one line: {message:?}"
    );
    message
}

#[test]
fn paper_parameters_load_and_round_trip() {
    let params = Params::paper();
    assert_eq!(params.hexapod.edge_length, 35.0);
    assert_eq!(params.payload.inertia, [57.33, 57.33, 98.0]);
    assert_eq!(params.zeta, [0.1; 6]);
    let text = serde_json::to_string(&params).unwrap();
    assert_eq!(Params::from_json(&text).unwrap(), params);
}

#[test]
fn missing_field_is_named() {
    let message = error_of(&edit("\"mass_kg\": 30.0, ", ""));
    assert!(
        message.contains("payload") && message.contains("mass_kg"),
        "{message}"
    );
}

#[test]
fn nan_is_rejected_with_the_field_named() {
    let message = error_of(&edit("\"eta\": 0.01", "\"eta\": NaN"));
    assert!(message.starts_with("excitation.eta"), "{message}");
}

#[test]
fn overflowing_number_is_rejected_with_the_field_named() {
    let message = error_of(&edit("\"weight\": 0.060773", "\"weight\": 1e999"));
    assert!(message.starts_with("excitation.weight"), "{message}");
}

#[test]
fn negative_mass_is_rejected_with_its_range() {
    let message = error_of(&edit("\"mass_kg\": 30.0", "\"mass_kg\": -30.0"));
    assert_eq!(
        message,
        "payload.mass_kg: -30 is not allowed; must be finite and > 0"
    );
}

#[test]
fn negative_damping_is_rejected_with_its_range() {
    let message = error_of(&edit(
        "\"zeta\": [0.1, 0.1, 0.1",
        "\"zeta\": [0.1, 0.1, -0.1",
    ));
    assert_eq!(
        message,
        "zeta[2]: -0.1 is not allowed; must be finite and >= 0"
    );
}

#[test]
fn unknown_key_is_rejected_and_named() {
    let message = error_of(&edit(
        "\"plate_offset\": 5.0",
        "\"plate_offset\": 5.0, \"tilt\": 3",
    ));
    assert!(
        message.starts_with("hexapod") && message.contains("unknown field `tilt`"),
        "{message}"
    );
}

#[test]
fn wrong_length_damping_is_rejected() {
    let message = error_of(&edit(
        "\"zeta\": [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]",
        "\"zeta\": [0.1, 0.1]",
    ));
    assert!(message.starts_with("zeta"), "{message}");
}

#[test]
fn malformed_json_is_rejected() {
    let message = error_of("{ \"strut\": ");
    assert!(
        message.contains("parameter file") || message.contains("strut"),
        "{message}"
    );
}

#[test]
fn inverted_fit_range_is_rejected() {
    let message = error_of(&edit(
        "\"gamma_fit_range\": [-1.0, 1.0]",
        "\"gamma_fit_range\": [1.0, -1.0]",
    ));
    assert!(message.starts_with("strut.gamma_fit_range[1]"), "{message}");
}

#[test]
fn unknown_law_is_rejected() {
    let message = error_of(&edit("\"law\": \"cubic\"", "\"law\": \"quintic\""));
    assert!(
        message.starts_with("strut.law") && message.contains("unknown variant"),
        "{message}"
    );
}
