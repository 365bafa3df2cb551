//! Trace events exactly as simulation.md's JSON Lines: `t` first, then `kind`, then the kind's fields in the spec's order.
//!
//! Times are kept in whole milliseconds, so every `t` prints as a short decimal and the
//! same run prints the same bytes on every platform.

use serde::Serialize;

#[derive(Debug, Serialize)]
struct Line<'a> {
    t: f64,
    #[serde(flatten)]
    event: &'a Event<'a>,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Camera {
    pub x: f64,
    pub y: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct SeenAt<'a> {
    pub position: &'a str,
    /// An object type id, `empty` or `unknown`.
    pub saw: &'a str,
    /// Always present (false unless a stamped object was seen) so every line has one shape.
    pub stamped: bool,
}

#[derive(Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Event<'a> {
    Start {
        task: &'a str,
        strategy: &'a str,
        seed: u64,
    },
    Join {
        agent: &'a str,
    },
    Leave {
        agent: &'a str,
    },
    BreakStart {
        agent: &'a str,
    },
    BreakEnd {
        agent: &'a str,
    },
    Sense {
        agent: &'a str,
        camera: Camera,
        seen: Vec<SeenAt<'a>>,
    },
    Dispatch {
        agent: &'a str,
        op: &'a str,
    },
    Pick {
        agent: &'a str,
        op: &'a str,
        object: &'a str,
        position: &'a str,
    },
    Place {
        agent: &'a str,
        op: &'a str,
        object: &'a str,
        position: &'a str,
    },
    Stamp {
        agent: &'a str,
        op: &'a str,
        position: &'a str,
    },
    Complete {
        agent: &'a str,
        op: &'a str,
        how: &'a str,
    },
    Fail {
        agent: &'a str,
        op: &'a str,
        reason: &'a str,
    },
    End {
        completed: bool,
        stalled: bool,
    },
}

/// Collects lines when enabled; a disabled trace costs nothing (benchmarks, `--runs`).
#[derive(Debug, Default)]
pub struct Trace {
    enabled: bool,
    lines: Vec<String>,
}

impl Trace {
    pub fn new(enabled: bool) -> Trace {
        Trace {
            enabled,
            lines: Vec::new(),
        }
    }

    pub fn enabled(&self) -> bool {
        self.enabled
    }

    pub fn push(&mut self, t_ms: u64, event: Event<'_>) {
        if !self.enabled {
            return;
        }
        let line = Line {
            t: seconds(t_ms),
            event: &event,
        };
        // Serialising plain strings, numbers and bools cannot fail; an empty line would
        // show the impossible in the trace rather than abort the run.
        self.lines
            .push(serde_json::to_string(&line).unwrap_or_default());
    }

    /// Lines written so far (0 when disabled).
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// The lines written so far, in order (none when disabled).
    pub fn lines(&self) -> &[String] {
        &self.lines
    }

    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    pub fn into_lines(self) -> Vec<String> {
        self.lines
    }
}

pub fn seconds(ms: u64) -> f64 {
    ms as f64 / 1000.0
}
