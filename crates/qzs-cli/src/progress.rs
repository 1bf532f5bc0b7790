//! Progress of a long computation on stderr: a bar on a terminal; otherwise (a log file, a pipe,
//! CI) one heartbeat line at most every [`HEARTBEAT`], the first only after [`HEARTBEAT`], so
//! shorter runs stay silent. [`HEARTBEAT_ENV`] overrides the interval (seconds ≥ 0; 0 writes a
//! line at every update, which is what the tests use). Stdout is never touched.

use crate::error::CliError;
use continuation::{Control, Observer, Point};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

/// Interval of the heartbeat lines when stderr is not a terminal.
pub const HEARTBEAT: Duration = Duration::from_secs(5);

/// Environment variable that overrides [`HEARTBEAT`], in seconds.
pub const HEARTBEAT_ENV: &str = "QZS_CONT_HEARTBEAT_SECS";

/// A progress display: `label: pos/len unit, message`, or `label: pos unit, message` when the
/// total is not known ([`Progress::counter`]).
pub struct Progress {
    label: &'static str,
    unit: &'static str,
    shown: Shown,
}

/// How progress is shown.
enum Shown {
    /// On a terminal.
    Bar(ProgressBar),
    /// Otherwise.
    Heartbeat(Heartbeat),
}

/// When the last line was written, and how often one may be.
struct Heartbeat {
    started: Instant,
    every: Duration,
    next: Mutex<Instant>,
}

impl Progress {
    /// A bar when stderr is a terminal, else heartbeat lines; errors when [`HEARTBEAT_ENV`] is
    /// set to anything but a number of seconds ≥ 0.
    pub fn new(label: &'static str, unit: &'static str) -> Result<Self, CliError> {
        Self::with_template(
            label,
            unit,
            format!("{label}: {{bar:40}} {{pos}}/{{len}} {unit}, {{msg}} ({{elapsed}})"),
        )
    }

    /// Like [`Progress::new`] for a count without a known total (a spinner on a terminal).
    pub fn counter(label: &'static str, unit: &'static str) -> Result<Self, CliError> {
        let progress = Self::with_template(
            label,
            unit,
            format!("{{spinner}} {label}: {{pos}} {unit}, {{msg}} ({{elapsed}})"),
        )?;
        if let Shown::Bar(bar) = &progress.shown {
            bar.enable_steady_tick(Duration::from_millis(120));
        }
        Ok(progress)
    }

    fn with_template(
        label: &'static str,
        unit: &'static str,
        template: String,
    ) -> Result<Self, CliError> {
        let every = heartbeat_interval()?;
        let shown = if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(0);
            if let Ok(style) = ProgressStyle::with_template(&template) {
                bar.set_style(style);
            }
            Shown::Bar(bar)
        } else {
            let started = Instant::now();
            Shown::Heartbeat(Heartbeat {
                started,
                every,
                next: Mutex::new(started + every),
            })
        };
        Ok(Self { label, unit, shown })
    }

    /// Shows `pos` of `len` (None: not known) and `message()` (called only when something is
    /// shown).
    pub fn update(&self, pos: usize, len: Option<usize>, message: impl FnOnce() -> String) {
        match &self.shown {
            Shown::Bar(bar) => {
                if let Some(len) = len {
                    bar.set_length(len as u64);
                }
                bar.set_position(pos as u64);
                bar.set_message(message());
            }
            Shown::Heartbeat(h) => {
                let now = Instant::now();
                let mut next = h.next.lock().unwrap_or_else(PoisonError::into_inner);
                if now >= *next {
                    *next = now + h.every;
                    let secs = (now - h.started).as_secs();
                    let (label, unit) = (self.label, self.unit);
                    let count = len.map_or(pos.to_string(), |len| format!("{pos}/{len}"));
                    eprintln!("{label}: {count} {unit}, {} ({secs} s)", message());
                }
            }
        }
    }

    /// Clears the bar (heartbeat lines stay).
    pub fn finish(&self) {
        if let Shown::Bar(bar) = &self.shown {
            bar.finish_and_clear();
        }
    }
}

/// [`HEARTBEAT`], or the seconds in [`HEARTBEAT_ENV`] when set.
fn heartbeat_interval() -> Result<Duration, CliError> {
    let Some(value) = std::env::var_os(HEARTBEAT_ENV) else {
        return Ok(HEARTBEAT);
    };
    let text = value.to_string_lossy();
    text.trim()
        .parse::<f64>()
        .ok()
        .and_then(|s| Duration::try_from_secs_f64(s).ok())
        .ok_or_else(|| {
            CliError::arg(
                HEARTBEAT_ENV,
                format!("must be a number of seconds ≥ 0, got `{text}`"),
            )
        })
}

/// The spinner ticks at every accepted point; it never stops the run.
impl Observer for Progress {
    fn accepted(&self, index: usize, point: &Point) -> Control {
        let lambda = point.lambda;
        self.update(index + 1, None, || format!("Ω = {lambda:.5}"));
        Control::Continue
    }
}
