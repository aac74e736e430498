//! The instance's log: the host's callback behind `LogSink`, filtered by
//! the categories that fmi2SetDebugLogging enabled.

use crate::build_shared::LOG_CATEGORIES;
use crate::state_machine::Status;

/// Where log messages go: the host's logger callback (see `fmi2::entry`).
pub trait LogSink {
    fn log(&self, status: Status, category: &str, message: &str);
}

/// What the host asked to see; Warning and worse are always reported.
pub(super) struct Logging {
    sink: Box<dyn LogSink>,
    debug: bool,
    /// Parallel to LOG_CATEGORIES.
    enabled: Vec<bool>,
}

impl Logging {
    pub(super) fn new(sink: Box<dyn LogSink>, debug: bool) -> Self {
        let mut l = Logging {
            sink,
            debug,
            enabled: Vec::new(),
        };
        l.reset(debug);
        l
    }

    /// As at instantiation: every category, debug logging as asked then.
    pub(super) fn reset(&mut self, debug: bool) {
        self.debug = debug;
        self.enabled = vec![true; LOG_CATEGORIES.len()];
    }

    /// fmi2SetDebugLogging: no categories means all of them.
    pub(super) fn set(&mut self, debug: bool, categories: &[&str]) -> Result<(), String> {
        if let Some(bad) = categories
            .iter()
            .find(|c| !LOG_CATEGORIES.iter().any(|(n, _)| n == *c))
        {
            let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
            return Err(format!("unknown log category {bad:?}; known: {known:?}"));
        }
        self.debug = debug;
        self.enabled = LOG_CATEGORIES
            .iter()
            .map(|(n, _)| categories.is_empty() || categories.contains(n))
            .collect();
        Ok(())
    }

    fn category_on(&self, name: &str) -> bool {
        LOG_CATEGORIES
            .iter()
            .zip(&self.enabled)
            .any(|((n, _), &on)| on && (*n == name || *n == "logAll"))
    }

    pub(super) fn log(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok => "logEvents",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        if status >= Status::Warning || (self.debug && self.category_on(category)) {
            self.sink.log(status, category, message);
        }
    }
}
