//! Log categories, the master's logger and the messages an instance delivers.

use std::ffi::CStr;

use super::{Call, Instance, Status};
use crate::model::FmuModel;

/// Where log messages go (the master's callback, or a test's recorder).
pub trait Logger {
    /// Deliver one message. `instance_name` is the name given to fmi2Instantiate,
    /// byte for byte; `category` is one of the declared log categories.
    fn log(&self, instance_name: &CStr, status: Status, category: &str, message: &str);
}

/// Bit of each declared log category in [`Instance`]'s category mask, by its position
/// in `model_description::LOG_CATEGORIES` (checked at compile time below).
const LOG_EVENTS: usize = 0;
const LOG_WARNING: usize = 1;
const LOG_DISCARD: usize = 2;
const LOG_ERROR: usize = 3;
const LOG_FATAL: usize = 4;
const LOG_ALL: usize = 5;

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

// The indices above name these categories; a reordered list fails the build.
const _: () = {
    let cats = model_description::LOG_CATEGORIES;
    assert!(cats.len() == 6);
    assert!(same(cats[LOG_EVENTS].0, "logEvents"));
    assert!(same(cats[LOG_WARNING].0, "logStatusWarning"));
    assert!(same(cats[LOG_DISCARD].0, "logStatusDiscard"));
    assert!(same(cats[LOG_ERROR].0, "logStatusError"));
    assert!(same(cats[LOG_FATAL].0, "logStatusFatal"));
    assert!(same(cats[LOG_ALL].0, "logAll"));
};

/// What `loggingOn = true` without categories enables: events and every status, but
/// not the per-call traces of `logAll`, which a master must ask for by name.
pub(super) const DEFAULT_CATEGORIES: u8 = (1 << LOG_EVENTS)
    | (1 << LOG_WARNING)
    | (1 << LOG_DISCARD)
    | (1 << LOG_ERROR)
    | (1 << LOG_FATAL);

/// The category a message of this status is filed under.
fn category_of(status: Status) -> usize {
    match status {
        Status::Ok | Status::Pending => LOG_EVENTS,
        Status::Warning => LOG_WARNING,
        Status::Discard => LOG_DISCARD,
        Status::Error => LOG_ERROR,
        Status::Fatal => LOG_FATAL,
    }
}

/// The longest message handed to the master's logger, bytes; a longer one is cut at a
/// character boundary and says how much was cut.
pub const MAX_MESSAGE: usize = 4096;

/// `message` cut to [`MAX_MESSAGE`] bytes.
pub fn capped(message: &str) -> std::borrow::Cow<'_, str> {
    if message.len() <= MAX_MESSAGE {
        return message.into();
    }
    let mut end = MAX_MESSAGE;
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    format!(
        "{}... ({} more bytes not shown)",
        &message[..end],
        message.len() - end
    )
    .into()
}

impl<M: FmuModel> Instance<M> {
    /// Is a message of this status delivered? Errors and fatal messages always are
    /// ("always reports errors"); everything else only with logging on and its
    /// category (or `logAll`) enabled.
    pub(super) fn enabled(&self, status: Status) -> bool {
        let bits = (1 << category_of(status)) | (1 << LOG_ALL);
        matches!(status, Status::Error | Status::Fatal)
            || (self.logging_on && self.categories & bits != 0)
    }

    /// Log a message if its category is enabled; errors and fatal messages always.
    pub fn log(&self, status: Status, message: &str) {
        if self.enabled(status) {
            self.log_always(status, message);
        }
    }

    /// Log a message whatever the settings, cut to [`MAX_MESSAGE`] bytes: a message may
    /// quote a model's data, and no data may flood the master's log.
    pub(super) fn log_always(&self, status: Status, message: &str) {
        let name = model_description::LOG_CATEGORIES[category_of(status)].0;
        self.logger.log(&self.name, status, name, &capped(message));
    }

    /// [`Instance::log`] with a message that is only built when it is delivered.
    pub(super) fn log_with(&self, status: Status, message: impl FnOnce() -> String) {
        if self.enabled(status) {
            self.log(status, &message());
        }
    }

    /// Trace a call in the `logAll` category; the message is only built when enabled.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logging_on && self.categories & (1 << LOG_ALL) != 0 {
            let name = model_description::LOG_CATEGORIES[LOG_ALL].0;
            self.logger.log(&self.name, Status::Ok, name, &message());
        }
    }

    /// fmi2SetDebugLogging. The known categories are applied; an unknown one gives
    /// fmi2Warning naming it (masters ask for names of the standard this FMU does not
    /// declare) and changes nothing else.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, Status> {
        self.check(Call::SetDebugLogging, "")?;
        let cats = &model_description::LOG_CATEGORIES;
        let mut bits = 0u8;
        let mut unknown = Vec::new();
        for c in categories {
            match cats.iter().position(|(n, _)| n == c) {
                Some(i) => bits |= 1 << i,
                None => unknown.push(*c),
            }
        }
        self.logging_on = logging_on;
        if categories.is_empty() {
            self.categories = if logging_on { DEFAULT_CATEGORIES } else { 0 };
        } else if logging_on {
            // "If loggingOn = fmi2True and nCategories > 0, then only debug messages
            // according to the categories argument shall be output" (FMI 2.0, 2.1.5).
            self.categories = bits;
        } else {
            self.categories &= !bits;
        }
        if unknown.is_empty() {
            return Ok(Status::Ok);
        }
        // Delivered whenever logging is on, whatever the categories: it is about the
        // categories themselves.
        if logging_on {
            let known: Vec<&str> = cats.iter().map(|(n, _)| *n).collect();
            let msg = format!(
                "fmi2SetDebugLogging: unknown log category {} ignored (this FMU declares {}); \
                 the others are applied",
                unknown
                    .iter()
                    .map(|c| format!("{c:?}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                known.join(", ")
            );
            let name = cats[LOG_WARNING].0;
            self.logger.log(&self.name, Status::Warning, name, &msg);
        }
        Ok(Status::Warning)
    }
}

#[cfg(test)]
mod message_tests {
    use super::*;

    #[test]
    fn long_messages_are_cut_at_a_character_boundary_saying_so() {
        assert_eq!(capped("short"), "short");
        let long = "é".repeat(MAX_MESSAGE); // 2 bytes each
        let c = capped(&long);
        assert!(c.len() < MAX_MESSAGE + 64, "{}", c.len());
        assert!(
            c.ends_with(&format!("({} more bytes not shown)", MAX_MESSAGE)),
            "{c}"
        );
    }
}
