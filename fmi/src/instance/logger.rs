//! Logging through the importer's callback, with the log categories every unit
//! declares.

use super::Status;

/// The log categories every unit declares (their descriptions are the model's,
/// [`crate::ModelInfo::log_descriptions`]). Messages of the status categories are
/// always sent to the importer's callback when it has one; `logEvents` and `logCalls`
/// only when logging is on and the category is enabled.
pub const LOG_CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
];

/// The importer's log callback, wrapped: `(status, category, message)`.
pub type LogSink = Box<dyn Fn(Status, &str, &str)>;

/// Logging through the importer's callback with its declared categories.
pub struct Logger {
    sink: Option<LogSink>,
    logging_on: bool,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// A logger that forwards to `sink`; with `logging_on`, every category but the
    /// verbose `logCalls` is enabled (that one only on request through
    /// `fmiXSetDebugLogging`).
    pub fn new(sink: Option<LogSink>, logging_on: bool) -> Self {
        Logger {
            sink,
            logging_on,
            enabled: std::array::from_fn(|i| LOG_CATEGORIES[i] != "logCalls"),
        }
    }

    fn category_enabled(&self, category: &str) -> bool {
        LOG_CATEGORIES
            .iter()
            .position(|name| *name == category)
            .is_some_and(|i| self.enabled[i])
    }

    /// Sends a message. Errors and fatal messages always go to the callback (an
    /// importer needs them to tell the user why a call failed); every other message,
    /// Warning and Discard included, only when logging is on and its category
    /// enabled (FMI 2.0 section 2.1.5, FMI 3.0 section 2.3.5).
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let Some(sink) = &self.sink else { return };
        let always = status >= Status::Error;
        if always || (self.logging_on && self.category_enabled(category)) {
            sink(status, category, message);
        }
    }

    /// `fmiXSetDebugLogging`: switches debug logging and, when `categories` is not
    /// empty, enables exactly those categories. Unknown names are an error.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        self.logging_on = on;
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let mut enabled = [false; LOG_CATEGORIES.len()];
        for name in categories {
            let i = LOG_CATEGORIES
                .iter()
                .position(|known| known == name)
                .ok_or_else(|| format!("unknown log category \"{name}\""))?;
            enabled[i] = on;
        }
        self.enabled = enabled;
        Ok(())
    }

    /// Whether `logCalls` messages would be sent (to avoid formatting them otherwise).
    pub fn calls_enabled(&self) -> bool {
        self.sink.is_some() && self.logging_on && self.category_enabled("logCalls")
    }
}
