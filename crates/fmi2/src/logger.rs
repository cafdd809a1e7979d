//! Messages to the importer's `logger` callback.
//!
//! Interpretation of the standard: `loggingOn` and `fmi2SetDebugLogging`
//! control *debug* logging. The message explaining an `fmi2Error` return is
//! not debug output but the only diagnosis the importer gets, so messages of
//! status Error are always passed on (whenever a logger is given); all other
//! messages only while logging is on and their category is selected
//! (`nCategories = 0` or `logAll` select every category). Every message is
//! passed as the format `"%s"` plus the text, so text containing `%` cannot
//! be misread as a format string.

use std::ffi::{CString, c_int};
use std::sync::Arc;

use crate::types::{CallbackLogger, ComponentEnvironment, Status};

/// Log categories, listed in `<LogCategories>` and accepted by
/// `fmi2SetDebugLogging`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Category {
    /// Life-cycle events: instantiation, mode changes, state save/restore.
    Events,
    /// Messages accompanying an fmi2Warning return.
    StatusWarning,
    /// Messages accompanying an fmi2Discard return.
    StatusDiscard,
    /// Messages accompanying an fmi2Error return (always reported).
    StatusError,
    /// Selects every category.
    All,
}

impl Category {
    /// Every category, in `<LogCategories>` order.
    pub const ALL: [Self; 5] = [
        Self::Events,
        Self::StatusWarning,
        Self::StatusDiscard,
        Self::StatusError,
        Self::All,
    ];

    /// Name in modelDescription.xml and in `fmi2SetDebugLogging`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Events => "logEvents",
            Self::StatusWarning => "logStatusWarning",
            Self::StatusDiscard => "logStatusDiscard",
            Self::StatusError => "logStatusError",
            Self::All => "logAll",
        }
    }

    /// Description in modelDescription.xml.
    pub const fn description(self) -> &'static str {
        match self {
            Self::Events => {
                "Life-cycle events (instantiation, mode changes, FMU state save/restore)"
            }
            Self::StatusWarning => "Messages of calls returning fmi2Warning",
            Self::StatusDiscard => "Messages of calls returning fmi2Discard",
            Self::StatusError => "Messages of calls returning fmi2Error (always reported)",
            Self::All => "All of the above",
        }
    }

    /// Category called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The category a message of `status` belongs to.
    pub(crate) const fn of_status(status: Status) -> Self {
        match status {
            Status::Ok | Status::Pending => Self::Events,
            Status::Warning => Self::StatusWarning,
            Status::Discard => Self::StatusDiscard,
            Status::Error | Status::Fatal => Self::StatusError,
        }
    }

    const fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// `loggingOn` plus the selected categories.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LogSettings {
    on: bool,
    mask: u8,
}

impl LogSettings {
    const EVERYTHING: u8 = u8::MAX;

    /// Settings after `fmi2Instantiate(…, loggingOn)`: all categories.
    pub(crate) const fn new(on: bool) -> Self {
        Self {
            on,
            mask: Self::EVERYTHING,
        }
    }

    /// `fmi2SetDebugLogging`; returns the names that are not categories of
    /// this FMU (they are ignored, and the call returns fmi2Warning).
    pub(crate) fn configure<'a>(&mut self, on: bool, names: &[&'a str]) -> Vec<&'a str> {
        let mut unknown = Vec::new();
        let mut mask = if names.is_empty() {
            Self::EVERYTHING
        } else {
            0
        };
        for &name in names {
            match Category::from_name(name) {
                Some(Category::All) => mask = Self::EVERYTHING,
                Some(c) => mask |= c.bit(),
                None => unknown.push(name),
            }
        }
        *self = Self { on, mask };
        unknown
    }

    pub(crate) const fn enabled(&self, record: &Record) -> bool {
        matches!(record.status, Status::Error | Status::Fatal)
            || (self.on && self.mask & record.category.bit() != 0)
    }
}

/// One message waiting to be delivered.
#[derive(Clone, Debug)]
pub(crate) struct Record {
    pub(crate) status: Status,
    pub(crate) category: Category,
    pub(crate) text: String,
}

impl Record {
    pub(crate) fn new(status: Status, text: String) -> Self {
        Self {
            status,
            category: Category::of_status(status),
            text,
        }
    }
}

/// The importer's logger with the instance name: everything needed to
/// deliver a message outside the instance lock (so a logger that calls back
/// into the FMU cannot deadlock).
#[derive(Clone, Debug)]
pub(crate) struct Sink {
    logger: Option<CallbackLogger>,
    environment: ComponentEnvironment,
    instance_name: Arc<CString>,
}

// SAFETY: the environment pointer is never dereferenced by the FMU; it is
// only handed back to the importer's logger, which FMI allows to be called
// from whichever thread the importer uses the instance on.
unsafe impl Send for Sink {}

impl Sink {
    pub(crate) fn new(
        logger: Option<CallbackLogger>,
        environment: ComponentEnvironment,
        instance_name: &str,
    ) -> Self {
        Self {
            logger,
            environment,
            instance_name: Arc::new(c_string(instance_name)),
        }
    }

    /// Calls the logger with `"%s"` and the text.
    pub(crate) fn emit(&self, record: &Record) {
        let Some(logger) = self.logger else { return };
        let category = c_string(record.category.name());
        let text = c_string(&record.text);
        // SAFETY: the logger was supplied by the importer for this instance
        // with the `fmi2CallbackLogger` signature; every string argument is
        // NUL-terminated and outlives the call; the format consumes exactly
        // one `char*` argument.
        unsafe {
            logger(
                self.environment,
                self.instance_name.as_ptr(),
                record.status.code() as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// `text` as a C string, interior NULs removed (never fails).
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_always_pass_other_messages_need_logging_on() {
        let event = Record::new(Status::Ok, "x".into());
        let error = Record::new(Status::Error, "x".into());
        let warning = Record::new(Status::Warning, "x".into());
        let mut s = LogSettings::new(false);
        assert!(!s.enabled(&event) && s.enabled(&error));
        assert!(s.configure(true, &[]).is_empty());
        assert!(s.enabled(&event) && s.enabled(&warning));
        assert_eq!(
            s.configure(true, &["logStatusWarning", "bogus"]),
            vec!["bogus"]
        );
        assert!(!s.enabled(&event) && s.enabled(&warning) && s.enabled(&error));
        s.configure(true, &["logAll"]);
        assert!(s.enabled(&event));
    }
}
