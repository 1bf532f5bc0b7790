//! `qzscont._native`: the qzs-cont library for Python.
//!
//! Each function takes a model and the options of the CLI command of the same name, builds the
//! same typed request the CLI builds (`qzs_model::response`), runs it with the GIL released, and
//! returns the response document as the JSON text `qzs-cont … --out` writes, so that Python and
//! the CLI give the same numbers to the last digit. Errors raise `ValueError` with the library's
//! one-line message. The Python layer (`qzscont/__init__.py`) turns the JSON into numpy arrays.

use continuation::Settings;
use periodic::provider::FloquetMethod;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use qzs_model::model_file::{ModelFile, Setting};
use qzs_model::params::Params;
use qzs_model::response::document::{Document, Overrides};
use qzs_model::response::isolas::{
    search, IsolaRequest, GRID, GRID_RANGE, HOMOTOPY_FROM, MAX_COUNT, MAX_RANDOM_SEEDS,
    RANDOM_SEEDS, SEED, SHOOT_POINTS,
};
use qzs_model::response::nonlinear_modes::{nonlinear_modes, ModesRequest};
use qzs_model::response::request::{
    check_samples, Harmonics, Model, StrutKinematics, TraceRequest,
};
use qzs_model::response::sweep::{Directions, SweepRequest, MAX_POINTS, POINTS};
use qzs_model::response::trace::{trace as trace_response, Hooks};
use qzs_model::response::vary::{vary_key, Vary, VARY_KEYS};
use qzs_model::stability::Landings;
use qzs_model::strut_model::StrutModel;
use std::fmt::Display;
use std::path::Path;

/// A `ValueError` carrying `message`.
fn value_error(message: impl Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// The numbers a built-in model takes in `set` (the CLI's options of the same names).
const HEXAPOD_SETTINGS: [&str; 2] = ["zeta", "eta"];
const STRUT_SETTINGS: [&str; 4] = ["zeta", "k1", "k3", "force"];

/// The model the Python layer names, with `set` applied, and the overrides the document records:
/// `kind` is `path` (a model file, `text` its path), `json` (a dict, `text` its JSON) or `builtin`
/// (`text` = `hexapod` or `strut`). For a model file `set` holds TOML paths (`--set KEY=VALUE`);
/// for a built-in model the names of [`HEXAPOD_SETTINGS`] or [`STRUT_SETTINGS`].
fn model(kind: &str, text: &str, set: &[(String, f64)]) -> PyResult<(Model, Overrides)> {
    match (kind, text) {
        ("path" | "json", _) => {
            let settings = set
                .iter()
                .map(|(key, value)| {
                    format!("{key}={value}")
                        .parse::<Setting>()
                        .map_err(|e| value_error(format!("set[{key:?}]: {e}")))
                })
                .collect::<PyResult<Vec<_>>>()?;
            let read = match kind {
                "path" => ModelFile::from_path_with(Path::new(text), &settings),
                _ => ModelFile::from_json_str_with(text, "dict", &settings),
            };
            let source = if kind == "path" { text } else { "dict" };
            let model = read.map_err(|e| match e.key.strip_prefix("--set ") {
                Some(key) => value_error(format!("set[{key:?}]: {}", e.message)),
                // Errors about the whole file (unreadable, a syntax error) already name it.
                None if kind == "path" && e.key == text => value_error(e),
                None if kind == "path" => value_error(format!("{text}: {e}")),
                None => value_error(format!("model: {e}")),
            })?;
            let overrides = Overrides {
                set: settings.iter().map(ToString::to_string).collect(),
                ..Overrides::default()
            };
            Ok((
                Model::File {
                    model,
                    source: source.into(),
                },
                overrides,
            ))
        }
        ("builtin", "hexapod") => hexapod(set),
        ("builtin", "strut") => strut(set),
        _ => Err(value_error(format!(
            "model: {text:?} is not a model; give a model-file path, a dict, or \"hexapod\" or \"strut\""
        ))),
    }
}

/// The value of each of `set`'s keys, all of which must be among `names` (the built-in model
/// `model`'s settings).
fn builtin_settings<const K: usize>(
    set: &[(String, f64)],
    names: [&str; K],
    model: &str,
) -> PyResult<[Option<f64>; K]> {
    let mut values = [None; K];
    for (key, value) in set {
        let Some(i) = names.iter().position(|n| n == key) else {
            return Err(value_error(format!(
                "set[{key:?}]: not a setting of the {model}; its settings are {}",
                names.join(", ")
            )));
        };
        if !value.is_finite() {
            return Err(value_error(format!(
                "set[{key:?}]: {value} is not allowed; must be finite"
            )));
        }
        values[i] = Some(*value);
    }
    Ok(values)
}

/// The paper's hexapod with `set`'s `zeta` (every DOF, ≥ 0) and `eta` (> 0) applied.
fn hexapod(set: &[(String, f64)]) -> PyResult<(Model, Overrides)> {
    let [zeta, eta] = builtin_settings(set, HEXAPOD_SETTINGS, "hexapod")?;
    let mut params = Params::paper();
    if let Some(z) = zeta {
        if z < 0.0 {
            return Err(value_error(format!(
                "set[\"zeta\"]: {z} is not allowed; damping ratio must be >= 0"
            )));
        }
        params.zeta = [z; 6];
    }
    if let Some(eta) = eta {
        if eta <= 0.0 {
            return Err(value_error(format!(
                "set[\"eta\"]: {eta} is not allowed; forcing level must be > 0"
            )));
        }
        params.excitation.eta = eta;
    }
    params.validate().map_err(value_error)?;
    let overrides = Overrides {
        zeta,
        eta,
        ..Overrides::default()
    };
    let source = "paper".into();
    Ok((Model::Hexapod { params, source }, overrides))
}

/// The default strut model with `set`'s `zeta`, `k1`, `k3` and `force` applied, validated.
fn strut(set: &[(String, f64)]) -> PyResult<(Model, Overrides)> {
    let [zeta, k1, k3, force] = builtin_settings(set, STRUT_SETTINGS, "strut model")?;
    let mut model = StrutModel::default();
    for (value, field) in [
        (zeta, &mut model.zeta),
        (k1, &mut model.k1),
        (k3, &mut model.k3),
        (force, &mut model.force),
    ] {
        if let Some(v) = value {
            *field = v;
        }
    }
    model
        .validate()
        .map_err(|e| value_error(format!("set[{:?}]: {}", e.field, e.message)))?;
    let overrides = Overrides {
        zeta,
        k1,
        k3,
        force,
        ..Overrides::default()
    };
    let source = "default".into();
    Ok((Model::Strut { model, source }, overrides))
}

/// An integer keyword: `default` when not given, else within `min..=max`.
fn count(
    keyword: &str,
    value: Option<i64>,
    default: usize,
    min: usize,
    max: usize,
) -> PyResult<usize> {
    let Some(value) = value else {
        return Ok(default);
    };
    usize::try_from(value)
        .ok()
        .filter(|v| (min..=max).contains(v))
        .ok_or_else(|| {
            value_error(format!(
                "{keyword}: {value} is not allowed; must be an integer from {min} to {max}"
            ))
        })
}

/// The engine settings: the defaults (the CLI's), with those given replaced, validated; an error
/// names the keyword.
fn settings(
    newton_tol: Option<f64>,
    ds: Option<f64>,
    ds_min: Option<f64>,
    ds_max: Option<f64>,
    max_steps: Option<i64>,
) -> PyResult<Settings> {
    let defaults = Settings::default();
    let tol = newton_tol.unwrap_or(defaults.residual_tol);
    let s = Settings {
        residual_tol: tol,
        step_tol: tol,
        ds_initial: ds.unwrap_or(defaults.ds_initial),
        ds_min: ds_min.unwrap_or(defaults.ds_min),
        ds_max: ds_max.unwrap_or(defaults.ds_max),
        max_steps: count("max_steps", max_steps, defaults.max_steps, 1, usize::MAX)?,
        ..defaults
    };
    s.validate().map_err(|e| {
        let keyword = match e.field {
            "residual_tol" | "step_tol" => "newton_tol",
            "ds_initial" => "ds",
            other => other,
        };
        value_error(format!("{keyword}: {}", e.reason))
    })?;
    Ok(s)
}

/// `harmonics`: H from 1 to 25, or `None` for the automatic choice up to `max_harmonics` with
/// tolerance `tol` (dB).
fn harmonics(
    harmonics: Option<i64>,
    max_harmonics: Option<i64>,
    tol: Option<f64>,
) -> PyResult<Harmonics> {
    let in_range = |keyword: &str, h: i64| count(keyword, Some(h), 1, 1, 25);
    match harmonics {
        Some(h) => {
            if max_harmonics.is_some() || tol.is_some() {
                return Err(value_error(
                    "max_harmonics, tol: only with harmonics=\"auto\"",
                ));
            }
            Ok(Harmonics::Fixed(in_range("harmonics", h)?))
        }
        None => {
            let tolerance_db = tol.unwrap_or(qzs_model::response::request::AUTO_TOL_DB);
            if !(tolerance_db.is_finite() && tolerance_db > 0.0) {
                return Err(value_error(format!(
                    "tol: {tolerance_db} is not allowed; must be finite and > 0"
                )));
            }
            let max = match max_harmonics {
                Some(m) => in_range("max_harmonics", m)?,
                None => qzs_model::response::request::AUTO_MAX_HARMONICS,
            };
            Ok(Harmonics::Auto { max, tolerance_db })
        }
    }
}

/// `floquet`: `None` (auto), `hill` or `monodromy`.
fn floquet(method: Option<&str>) -> PyResult<Option<FloquetMethod>> {
    match method {
        None | Some("auto") => Ok(None),
        Some("hill") => Ok(Some(FloquetMethod::Hill)),
        Some("monodromy") => Ok(Some(FloquetMethod::Monodromy)),
        Some(other) => Err(value_error(format!(
            "floquet: {other:?} is not a method; must be \"auto\", \"hill\" or \"monodromy\""
        ))),
    }
}

/// `landings`: `None` or `none` (the exits only), or `integrate`; given, it needs the stability.
fn landings(choice: Option<&str>, stability: bool) -> PyResult<Landings> {
    if choice.is_some() && !stability {
        return Err(value_error(
            "landings: needs stability=True (the predicted jumps); drop stability=False or landings",
        ));
    }
    match choice {
        None | Some("none") => Ok(Landings::None),
        Some("integrate") => Ok(Landings::Integrate),
        Some(other) => Err(value_error(format!(
            "landings: {other:?} is not allowed; must be \"integrate\" or \"none\""
        ))),
    }
}

/// The document as `--out` writes it.
fn json(doc: &Document) -> PyResult<String> {
    doc.to_json().map_err(value_error)
}

/// The keywords of `trace` that `isolas` shares (the Python layer passes them as a dict; absent
/// or `None`: the CLI's default).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct TraceOptions {
    harmonics: Option<i64>,
    max_harmonics: Option<i64>,
    tol: Option<f64>,
    even: bool,
    stability: bool,
    floquet: Option<String>,
    landings: Option<String>,
    newton_tol: Option<f64>,
    ds: Option<f64>,
    ds_min: Option<f64>,
    ds_max: Option<f64>,
    max_steps: Option<i64>,
    samples: Option<i64>,
}

/// The keywords of the isola search (a dict; `None`: the CLI's default).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct SearchOptions {
    grid: Option<i64>,
    seeds: Option<i64>,
    seed: Option<u64>,
    homotopy: bool,
    homotopy_from: Option<f64>,
    search_harmonics: Option<i64>,
    shoot: Option<i64>,
    check_harmonics: Option<i64>,
}

/// The trace in another parameter of `vary` = (key, fixed Ω), the key from [`VARY_KEYS`].
fn vary(vary: Option<(String, f64)>) -> PyResult<Option<Vary>> {
    vary.map(|(name, omega)| {
        let key = vary_key(&name).ok_or_else(|| {
            value_error(format!(
                "vary: unknown key {name:?}; must be one of {}",
                VARY_KEYS.map(|k| k.name).join(", ")
            ))
        })?;
        Ok(Vary { key, omega })
    })
    .transpose()
}

/// The trace request of the keywords, validated (`validate`: time-domain sweeps at this many
/// frequencies; `varied`: the key and fixed Ω of a trace in another parameter over `omega`).
fn trace_request(
    model_kind: &str,
    model_text: &str,
    set: &[(String, f64)],
    (omega, varied): ((f64, f64), Option<(String, f64)>),
    options: &TraceOptions,
    validate: Option<i64>,
) -> PyResult<TraceRequest> {
    let harmonics = harmonics(options.harmonics, options.max_harmonics, options.tol)?;
    let samples = check_samples(options.samples, &harmonics, "harmonics")
        .map_err(|e| value_error(format!("samples: {e}")))?;
    let (model, overrides) = model(model_kind, model_text, set)?;
    let request = TraceRequest {
        model,
        overrides,
        from: omega.0,
        to: omega.1,
        harmonics,
        even: options.even,
        kinematics: StrutKinematics::Small,
        stability: options.stability,
        floquet: floquet(options.floquet.as_deref())?,
        landings: landings(options.landings.as_deref(), options.stability)?,
        linear_counterpart: false,
        time_domain_points: validate
            .map(|n| count("validate", Some(n), 0, 2, MAX_POINTS))
            .transpose()?,
        samples,
        settings: settings(
            options.newton_tol,
            options.ds,
            options.ds_min,
            options.ds_max,
            options.max_steps,
        )?,
        vary: vary(varied)?,
    };
    request.validate().map_err(value_error)?;
    Ok(request)
}

/// The search request of the keywords, validated.
fn search_request(options: &SearchOptions) -> PyResult<IsolaRequest> {
    if !options.homotopy && options.homotopy_from.is_some() {
        return Err(value_error(
            "homotopy_from: has no effect with homotopy=False; give one of the two",
        ));
    }
    let higher = count("check_harmonics", options.check_harmonics, 0, 0, MAX_COUNT)?;
    let request = IsolaRequest {
        grid: count(
            "grid",
            options.grid,
            GRID,
            *GRID_RANGE.start(),
            *GRID_RANGE.end(),
        )?,
        random_seeds: count("seeds", options.seeds, RANDOM_SEEDS, 0, MAX_RANDOM_SEEDS)?,
        seed: options.seed.unwrap_or(SEED),
        homotopy_from: options
            .homotopy
            .then(|| options.homotopy_from.unwrap_or(HOMOTOPY_FROM)),
        low_harmonics: Some(count(
            "search_harmonics",
            options.search_harmonics,
            1,
            1,
            MAX_COUNT,
        )?),
        shoot_points: count("shoot", options.shoot, SHOOT_POINTS, 0, MAX_COUNT)?,
        higher_check: (higher > 0).then_some(higher),
    };
    request.validate().map_err(value_error)?;
    Ok(request)
}

/// `qzs-cont trace`: the main branch over Ω from `range.0.0` to `range.0.1`; with `range.1` =
/// (key, Ω), in that parameter over the same range at the fixed Ω (`qzs-cont trace --vary`); its
/// document as JSON.
#[pyfunction]
fn trace(
    py: Python<'_>,
    model_kind: &str,
    model_text: &str,
    set: Vec<(String, f64)>,
    range: ((f64, f64), Option<(String, f64)>),
    options: TraceOptions,
    validate: Option<i64>,
) -> PyResult<String> {
    let request = trace_request(model_kind, model_text, &set, range, &options, validate)?;
    let traced = py
        .detach(|| trace_response(&request, Hooks::default()))
        .map_err(value_error)?;
    json(&traced.document)
}

/// `qzs-cont isolas`: the main branch as [`trace`] traces it, then the search for detached
/// branches over the same range; the document as JSON.
#[pyfunction]
fn isolas(
    py: Python<'_>,
    model_kind: &str,
    model_text: &str,
    set: Vec<(String, f64)>,
    omega: (f64, f64),
    options: TraceOptions,
    search_options: SearchOptions,
) -> PyResult<String> {
    let request = trace_request(model_kind, model_text, &set, (omega, None), &options, None)?;
    let search_request = search_request(&search_options)?;
    let traced = py
        .detach(|| {
            let mut traced = trace_response(&request, Hooks::default())?;
            search(&mut traced, &search_request, None)?;
            Ok::<_, qzs_model::response::error::ResponseError>(traced)
        })
        .map_err(value_error)?;
    json(&traced.document)
}

/// `qzs-cont sweep`: time-domain sweeps (Runge–Kutta) at `points` log-spaced frequencies from
/// `omega.0` to `omega.1` (`directions`: `both`, `up` or `down`); the document as JSON.
#[pyfunction]
#[pyo3(signature = (model_kind, model_text, set, omega, points, directions))]
fn sweep(
    py: Python<'_>,
    model_kind: &str,
    model_text: &str,
    set: Vec<(String, f64)>,
    omega: (f64, f64),
    points: Option<i64>,
    directions: &str,
) -> PyResult<String> {
    let directions = match directions {
        "both" => Directions::Both,
        "up" => Directions::Up,
        "down" => Directions::Down,
        other => {
            return Err(value_error(format!(
                "directions: {other:?} is not allowed; must be \"both\", \"up\" or \"down\""
            )))
        }
    };
    let points = count("points", points, POINTS, 2, MAX_POINTS)?;
    let (model, overrides) = model(model_kind, model_text, &set)?;
    let request = SweepRequest {
        model,
        overrides,
        from: omega.0,
        to: omega.1,
        points,
        directions,
    };
    let doc = py.detach(|| request.run(None)).map_err(value_error)?;
    json(&doc)
}

/// The keywords of `nma` (a dict; absent or `None`: the CLI's default).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ModeOptions {
    harmonics: Option<i64>,
    even: bool,
    samples: Option<i64>,
    phase_dof: Option<String>,
    newton_tol: Option<f64>,
    ds: Option<f64>,
    ds_min: Option<f64>,
    ds_max: Option<f64>,
    max_steps: Option<i64>,
}

/// `qzs-cont nma`: the backbone of mode `mode` from modal amplitude `amplitude.0` to
/// `amplitude.1`; its document as JSON.
#[pyfunction]
fn nma(
    py: Python<'_>,
    model_kind: &str,
    model_text: &str,
    set: Vec<(String, f64)>,
    mode: i64,
    amplitude: (f64, f64),
    options: ModeOptions,
) -> PyResult<String> {
    let (model, overrides) = model(model_kind, model_text, &set)?;
    let harmonics = count("harmonics", options.harmonics, 1, 1, 25)?;
    let samples = check_samples(options.samples, &Harmonics::Fixed(harmonics), "harmonics")
        .map_err(|e| value_error(format!("samples: {e}")))?;
    let mode = usize::try_from(mode)
        .ok()
        .filter(|&m| m >= 1)
        .ok_or_else(|| {
            value_error(format!(
                "mode: {mode} is not allowed; must be an integer >= 1"
            ))
        })?;
    let names = model.dof_names();
    let phase_dof = options
        .phase_dof
        .map(|name| {
            names
                .iter()
                .position(|n| n.eq_ignore_ascii_case(&name))
                .ok_or_else(|| {
                    value_error(format!(
                        "phase_dof: unknown DOF {name:?}; allowed: {}",
                        names.join(", ")
                    ))
                })
        })
        .transpose()?;
    let request = ModesRequest {
        overrides,
        phase_dof,
        even: options.even,
        samples,
        settings: settings(
            options.newton_tol,
            options.ds,
            options.ds_min,
            options.ds_max,
            options.max_steps,
        )?,
        ..ModesRequest::new(model, mode, amplitude, harmonics)
    };
    let modes = py
        .detach(|| nonlinear_modes(&request, None))
        .map_err(value_error)?;
    modes.document.to_json().map_err(value_error)
}

/// The model of `model_kind`/`model_text` with `set` applied, read and checked; nothing runs
/// (`qzscont.study` checks every grid point before it runs one).
#[pyfunction]
fn check_model(model_kind: &str, model_text: &str, set: Vec<(String, f64)>) -> PyResult<()> {
    model(model_kind, model_text, &set).map(|_| ())
}

/// The module `qzscont._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(trace, m)?)?;
    m.add_function(wrap_pyfunction!(isolas, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(nma, m)?)?;
    m.add_function(wrap_pyfunction!(check_model, m)?)?;
    m.add("TOOL_VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
