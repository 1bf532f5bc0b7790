//! `--set KEY=VALUE`: a numeric value of a model file replaced at its TOML path before the file
//! is validated, e.g. `nonlinear.0.coefficients.3=0.8` or `forcing.cos.1=0.2`: the keys of tables
//! and the indices (from 0) of arrays, joined by `.`.

use super::ModelFileError;
use serde_json::{Number, Value};
use std::fmt;
use std::str::FromStr;

/// One `KEY=VALUE` setting: the path of a numeric value in the file and its new value.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The TOML path, its parts joined by `.`.
    pub key: String,
    /// The new value (finite).
    pub value: f64,
}

impl FromStr for Setting {
    type Err = String;

    /// `KEY=VALUE` with a non-empty key and a finite number.
    fn from_str(text: &str) -> Result<Self, String> {
        let Some((key, value)) = text.split_once('=') else {
            return Err(format!(
                "`{text}`: expected KEY=VALUE, e.g. nonlinear.0.stiffness=60"
            ));
        };
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(format!(
                "`{text}`: the key must be a TOML path like forcing.cos.0"
            ));
        }
        match value.trim().parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(Setting {
                key: key.into(),
                value,
            }),
            _ => Err(format!("`{text}`: the value must be a finite number")),
        }
    }
}

impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key, self.value)
    }
}

/// Applies `settings` in order to the file's value tree `file`.
///
/// # Errors
/// [`ModelFileError`] with key `--set KEY`: a part of the path the file does not have (with the
/// keys or the length there), or a value at the path that is not a number.
pub fn apply(file: &mut Value, settings: &[Setting]) -> Result<(), ModelFileError> {
    for setting in settings {
        let error = |message: String| ModelFileError {
            key: format!("--set {}", setting.key),
            message,
        };
        let mut at = &mut *file;
        let mut walked = String::new();
        for part in setting.key.split('.') {
            let here = if walked.is_empty() {
                "the file"
            } else {
                walked.as_str()
            };
            at = match at {
                Value::Object(table) => {
                    let keys = table.keys().cloned().collect::<Vec<_>>().join(", ");
                    match table.get_mut(part) {
                        Some(next) => next,
                        None => {
                            return Err(error(format!(
                                "{here} has no key `{part}` (its keys: {keys})"
                            )))
                        }
                    }
                }
                Value::Array(items) => {
                    let len = items.len();
                    match part.parse::<usize>().ok().and_then(|i| items.get_mut(i)) {
                        Some(next) => next,
                        None => {
                            return Err(error(format!(
                                "{here} is a list of {len}; `{part}` must be an index 0..{len}"
                            )))
                        }
                    }
                }
                _ => {
                    return Err(error(format!(
                        "{here} is a value, not a table or a list; `{part}` cannot follow it"
                    )))
                }
            };
            walked = match walked.is_empty() {
                true => part.to_string(),
                false => format!("{walked}.{part}"),
            };
        }
        *at = match at {
            Value::Number(_) => number(setting.value),
            other => {
                return Err(error(format!(
                    "is {}, not a number; --set changes numeric values only",
                    kind(other)
                )))
            }
        };
    }
    Ok(())
}

/// An integral value as an integer (for keys that take one), else a float.
fn number(value: f64) -> Value {
    match value.fract() == 0.0 && value.abs() < 2f64.powi(53) {
        true => Value::Number(Number::from(value as i64)),
        false => Number::from_f64(value).map_or(Value::Null, Value::Number),
    }
}

fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "empty",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "a table",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn set(text: &str) -> Setting {
        text.parse().unwrap()
    }

    /// Keys and indices lead to the value; an integral value is written as an integer.
    #[test]
    fn a_setting_replaces_the_number_at_its_path() {
        let mut file =
            json!({"forcing": {"cos": [0.1, 0.0]}, "nonlinear": [{"coefficients": {"3": 0.5}}]});
        apply(
            &mut file,
            &[
                set("forcing.cos.1=0.25"),
                set("nonlinear.0.coefficients.3 = 2"),
            ],
        )
        .unwrap();
        assert_eq!(file["forcing"]["cos"], json!([0.1, 0.25]));
        assert_eq!(file["nonlinear"][0]["coefficients"]["3"], json!(2));
    }

    /// A missing key, an index past the end, a path through a value and a non-numeric value are
    /// refused with the key.
    #[test]
    fn a_path_the_file_does_not_have_is_refused() {
        let file = json!({"forcing": {"cos": [0.1, 0.0]}, "name": "x"});
        let cases = [
            ("forcing.sin.0=1", "--set forcing.sin.0: forcing has no key `sin` (its keys: cos)"),
            ("forcing.cos.2=1", "--set forcing.cos.2: forcing.cos is a list of 2; `2` must be an index 0..2"),
            ("forcing.cos.0.x=1", "--set forcing.cos.0.x: forcing.cos.0 is a value, not a table or a list; `x` cannot follow it"),
            ("name=1", "--set name: is a string, not a number; --set changes numeric values only"),
        ];
        for (text, message) in cases {
            let err = apply(&mut file.clone(), &[set(text)]).unwrap_err();
            assert_eq!(err.to_string(), message);
        }
    }

    #[test]
    fn malformed_settings_are_refused() {
        for text in ["stiffness", "=1", "a..b=1", "a=x", "a=inf", "a=NaN"] {
            assert!(text.parse::<Setting>().is_err(), "{text}");
        }
        assert_eq!(set("a.0=1.5").to_string(), "a.0=1.5");
    }
}
