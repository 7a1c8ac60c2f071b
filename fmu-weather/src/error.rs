//! What goes wrong reading a weather file, and what is worth a warning.

use std::fmt;

/// A weather file that cannot be used. Names the file and, where they apply, the line
/// (1-based) and the field, so that the message alone locates the problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WeatherError {
    /// The file as resolved (or as given, if it could not be resolved).
    pub file: String,
    /// 1-based line number, if the problem is on one line.
    pub line: Option<usize>,
    /// The field (column name, or the header item), if the problem is in one field.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl WeatherError {
    /// A problem with the whole file (missing, unreadable, wrong format).
    pub fn file(file: &str, message: impl Into<String>) -> Self {
        Self {
            file: file.to_owned(),
            line: None,
            field: None,
            message: message.into(),
        }
    }

    /// A problem with one line as a whole (field count, row count, order).
    pub fn line(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            ..Self::file(file, message)
        }
    }

    /// A problem with one field of one line.
    pub fn field(file: &str, line: usize, field: &str, message: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            field: Some(field.to_owned()),
            ..Self::file(file, message)
        }
    }
}

impl fmt::Display for WeatherError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "weather file '{}'", self.file)?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ", field '{field}'")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for WeatherError {}

/// Missing values of one column that were filled by interpolation: one per column
/// that had any, for the FMU to log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// The file.
    pub file: String,
    /// The column as the file names it (TMY3 header, or EPW field number and name).
    pub column: String,
    /// How many values were missing.
    pub count: usize,
    /// The marker that flagged them, e.g. `"9999"`.
    pub marker: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = if self.count == 1 { "" } else { "s" };
        write!(
            f,
            "weather file '{}', column '{}': {} missing value{s} (marker {}) filled by linear \
             interpolation between the nearest valid neighbours",
            self.file, self.column, self.count, self.marker
        )
    }
}
