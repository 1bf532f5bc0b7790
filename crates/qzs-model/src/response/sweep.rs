//! Time-domain frequency sweeps of a model (paper Eq. 17) as a document, and the runner the
//! validation of a trace shares.

use super::document::{Document, Overrides, TimeDomain, SCHEMA, SCHEMA_VERSION};
use super::error::ResponseError;
use super::request::{check_range, Model};
use crate::strut::StrutLaw;
use crate::time_domain::{log_spaced, sweep, sweep_both, Direction, SweepSettings};
use continuation::Settings;
use periodic::layout::HarmonicLayout;
use periodic::system::SecondOrderSystem;

/// Default frequencies of one sweep (`qzs-cont sweep --points`).
pub const POINTS: usize = 200;
/// Most frequencies of one sweep: each costs at least one settled steady state.
pub const MAX_POINTS: usize = 100_000;

/// Which sweeps run over a range from `start` to `end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Directions {
    /// One sweep of increasing Ω (`start` < `end`).
    Up,
    /// One sweep of decreasing Ω (`start` > `end`).
    Down,
    /// From `start` to `end` and back, in parallel.
    Both,
}

/// Sees the sweeps' progress: called with (frequencies settled, frequencies in all) as each
/// frequency of any sweep settles, counted in order under one lock.
pub type SweepTick<'a> = dyn Fn(usize, usize) + Sync + 'a;

/// The direction of the first sweep from `start` to `end`, checked against an explicit
/// direction: [`Directions::Up`] needs `start < end`, [`Directions::Down`] `start > end`.
///
/// # Errors
/// [`ResponseError::DirectionAgainstRange`].
pub fn first_direction(
    (start, end): (f64, f64),
    directions: Directions,
) -> Result<Direction, ResponseError> {
    let first = if start < end {
        Direction::Up
    } else {
        Direction::Down
    };
    let (asked, name) = match directions {
        Directions::Both => return Ok(first),
        Directions::Up => (Direction::Up, "up"),
        Directions::Down => (Direction::Down, "down"),
    };
    if asked == first {
        Ok(first)
    } else {
        Err(ResponseError::DirectionAgainstRange {
            asked: name,
            start,
            end,
        })
    }
}

/// Sweeps `system` over `points` log-spaced frequencies between `start` and `end` (either
/// order): the first sweep runs from `start` to `end`, and [`Directions::Both`] adds the
/// return sweep from `end` to `start`, run in parallel, each from rest at its first frequency.
/// An explicit up or down must agree with the order ([`first_direction`]).
///
/// # Errors
/// [`ResponseError::DirectionAgainstRange`], and [`ResponseError::Sweep`] for fewer than 2
/// points, a bad range, or a sweep that fails.
pub fn run_sweeps(
    system: &SecondOrderSystem<StrutLaw>,
    (start, end): (f64, f64),
    points: usize,
    directions: Directions,
    tick: Option<&SweepTick>,
) -> Result<TimeDomain, ResponseError> {
    let first = first_direction((start, end), directions)?;
    let frequencies = log_spaced(start.min(end), start.max(end), points)?;
    let settings = SweepSettings::default();
    let sweeps_run = if directions == Directions::Both { 2 } else { 1 };
    let total = sweeps_run * points;
    // Counted and shown under one lock, so the two parallel sweeps' ticks count up in order.
    let done = std::sync::Mutex::new(0_usize);
    let count = |_: Direction, _: usize| {
        let mut n = done
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *n += 1;
        if let Some(tick) = tick {
            tick(*n, total);
        }
    };
    let sweeps = match (directions, first) {
        (Directions::Both, first) => {
            let both = sweep_both(system, &frequencies, &settings, Some(&count))?;
            match first {
                Direction::Up => vec![both.up, both.down],
                Direction::Down => vec![both.down, both.up],
            }
        }
        (_, Direction::Up) => {
            vec![sweep(
                system,
                &frequencies,
                Direction::Up,
                &settings,
                Some(&count),
            )?]
        }
        (_, Direction::Down) => {
            let descending: Vec<f64> = frequencies.into_iter().rev().collect();
            vec![sweep(
                system,
                &descending,
                Direction::Down,
                &settings,
                Some(&count),
            )?]
        }
    };
    Ok(TimeDomain { sweeps })
}

/// Time-domain sweeps of a model over a range, as a document.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRequest {
    /// The model.
    pub model: Model,
    /// The overrides applied to the model's parameter source, as the document records them.
    pub overrides: Overrides,
    /// Where the first sweep starts (Ω, finite, > 0).
    pub from: f64,
    /// Where it ends (Ω, finite, > 0, ≠ `from`).
    pub to: f64,
    /// Log-spaced frequencies per sweep (≥ 2).
    pub points: usize,
    /// Which sweeps.
    pub directions: Directions,
}

impl SweepRequest {
    /// Checks the range ([`check_range`]) and the directions against it ([`first_direction`]),
    /// and that a model file has forcing and holds no hysteretic element (the integrator does not).
    ///
    /// # Errors
    /// Those of [`check_range`] and [`first_direction`]; [`ResponseError::Unforced`],
    /// [`ResponseError::Hysteretic`].
    pub fn validate(&self) -> Result<(), ResponseError> {
        check_range(self.from, self.to)?;
        if let Model::File { model, .. } = &self.model {
            if !model.is_forced() {
                return Err(ResponseError::Unforced { stage: "sweep" });
            }
            if model.is_hysteretic() {
                return Err(ResponseError::Hysteretic { field: "sweep" });
            }
        }
        first_direction((self.from, self.to), self.directions).map(|_| ())
    }

    /// Runs the sweeps ([`run_sweeps`]) and makes their document: no branches, the sweeps in
    /// `time_domain`.
    ///
    /// # Errors
    /// [`SweepRequest::validate`]'s and [`run_sweeps`]'s.
    pub fn run(&self, tick: Option<&SweepTick>) -> Result<Document, ResponseError> {
        self.validate()?;
        let range = (self.from, self.to);
        let time_domain = run_sweeps(
            &self.model.system(),
            range,
            self.points,
            self.directions,
            tick,
        )?;
        Ok(Document {
            schema: SCHEMA.into(),
            schema_version: SCHEMA_VERSION,
            provenance: self.model.provenance(
                &self.overrides,
                range,
                HarmonicLayout::FIRST,
                Settings::default(),
            ),
            dofs: self.model.dof_names(),
            outputs: Vec::new(),
            coefficients: Vec::new(),
            branches: Vec::new(),
            linear_counterpart: None,
            time_domain: Some(time_domain),
            predicted_jumps: None,
            prediction_ends: None,
            isola_search: None,
            segment_exits: None,
            warnings: Vec::new(),
        })
    }
}
