//! Built-in scenarios, stored as the same TOML a user writes.

use crate::ScenarioError;

/// Names and texts of the built-in presets.
pub const PRESETS: [(&str, &str); 2] = [
    (
        "paper-baseline",
        include_str!("presets/paper-baseline.toml"),
    ),
    (
        "paper-optimized",
        include_str!("presets/paper-optimized.toml"),
    ),
];

/// The TOML text of preset `name`.
pub fn preset_text(name: &str) -> Result<&'static str, ScenarioError> {
    find_preset(name).map(|(_, text)| text)
}

/// The preset `name`, as its static name and text (the name then outlives the
/// caller's string, so errors and layers can keep it).
pub(crate) fn find_preset(name: &str) -> Result<(&'static str, &'static str), ScenarioError> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .copied()
        .ok_or_else(|| ScenarioError::UnknownPreset {
            name: name.to_string(),
            available: PRESETS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
}
