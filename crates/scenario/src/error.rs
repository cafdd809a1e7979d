//! Scenario errors: each names where the problem is, in the user's terms.
//!
//! An error about a key is found on the merged scenario (its base chain, the
//! user's file and the `--set` overrides together), so the key alone does not
//! say who wrote it. [`ScenarioError::Located`] adds that afterwards: the file
//! and line, the preset, or the `--set` assignment that supplied the key, as in
//! `my.toml:12: pair1.face_widht_mm: unknown field ...`.

/// What went wrong reading, merging, validating or resolving a scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {origin}: {message}")]
    Io {
        /// The path.
        origin: String,
        /// The system's message.
        message: String,
    },
    /// Not valid TOML (the message carries the line and column).
    #[error("{origin}: {message}")]
    Syntax {
        /// File name or preset name.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// No preset of that name.
    #[error("unknown preset `{name}`: the presets are {available}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The list of presets.
        available: String,
    },
    /// A key that is not part of the format, or a value of the wrong type.
    #[error("{key}: {message}")]
    Key {
        /// Dotted key path.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// A value out of its allowed range.
    #[error("{key} = {value} is out of range: allowed {allowed}")]
    Range {
        /// Dotted key path.
        key: String,
        /// The value given, as written.
        value: String,
        /// The allowed range.
        allowed: String,
    },
    /// Values that are each valid but do not make a working drive together.
    #[error("{key}: {message}")]
    Design {
        /// The section at fault (`pair1`, `gear3.errors`...).
        key: String,
        /// Why.
        message: String,
    },
    /// Another error, with where its key was written.
    #[error("{}: {error}", location(origin, *line))]
    Located {
        /// File name, `preset NAME` or `--set KEY=VALUE`.
        origin: String,
        /// 1-based line in the file (none for presets and `--set`).
        line: Option<usize>,
        /// The error itself.
        error: Box<ScenarioError>,
    },
}

fn location(origin: &str, line: Option<usize>) -> String {
    match line {
        Some(line) => format!("{origin}:{line}"),
        None => origin.to_string(),
    }
}

impl ScenarioError {
    /// The error without its location: match on this to ask what went wrong
    /// whatever file or override it came from.
    pub fn unlocated(&self) -> &ScenarioError {
        match self {
            ScenarioError::Located { error, .. } => error.unlocated(),
            other => other,
        }
    }

    /// The dotted key the error is about, if it is about one.
    pub fn key(&self) -> Option<&str> {
        match self.unlocated() {
            ScenarioError::Key { key, .. }
            | ScenarioError::Range { key, .. }
            | ScenarioError::Design { key, .. } => Some(key),
            _ => None,
        }
    }

    /// The origin (file, `preset NAME`, `--set KEY=VALUE`) and line of the key,
    /// when the error has been located.
    pub fn location(&self) -> Option<(&str, Option<usize>)> {
        match self {
            ScenarioError::Located { origin, line, .. } => Some((origin, *line)),
            _ => None,
        }
    }
}
