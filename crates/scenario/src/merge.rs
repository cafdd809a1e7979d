//! Reading a scenario: base chain, merge, edits, typed deserialization.

use std::path::Path;

use toml::{Table, Value};

use crate::edit::Edit;
use crate::presets::find_preset;
use crate::provenance::{Layer, Provenance};
use crate::{Scenario, ScenarioError};

/// The preset every scenario ultimately starts from; it is complete by itself.
pub const ROOT_PRESET: &str = "paper-baseline";
/// Longest chain of `base` references followed (guards against cycles).
const MAX_BASE_DEPTH: usize = 8;

fn parse(text: &str, origin: &str) -> Result<Table, ScenarioError> {
    text.parse::<Table>().map_err(|e| ScenarioError::Syntax {
        origin: origin.to_string(),
        message: e.to_string(),
    })
}

/// Merges `over` into `base`: tables key by key, anything else replaced; a table
/// whose `kind` differs from the base table's replaces it whole.
fn merge(base: &mut Table, over: Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(b)), Value::Table(o))
                if b.get("kind") == o.get("kind") || o.get("kind").is_none() =>
            {
                merge(b, o)
            }
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// The complete table of `layer`, its base chain resolved and merged, and the
/// chain's layers, `layer` first and the root preset last.
pub(crate) fn resolve_chain(layer: Layer) -> Result<(Table, Vec<Layer>), ScenarioError> {
    resolve_at_depth(layer, 0)
}

fn resolve_at_depth(layer: Layer, depth: usize) -> Result<(Table, Vec<Layer>), ScenarioError> {
    // Only text layers have bases; a `--set` layer is merged, never resolved.
    let text = layer.text().unwrap_or_default();
    let mut own = parse(text, &layer.label())?;
    if matches!(
        layer,
        Layer::Preset {
            name: ROOT_PRESET,
            ..
        }
    ) {
        return Ok((own, vec![layer]));
    }
    let in_base = |message: String| {
        layer.locate_at(
            "base",
            ScenarioError::Key {
                key: "base".into(),
                message,
            },
        )
    };
    let base_name = match own.remove("base") {
        None => ROOT_PRESET.to_string(),
        Some(Value::String(name)) => name,
        Some(other) => {
            return Err(in_base(format!(
                "expected a preset name (a string), found {other}"
            )));
        }
    };
    if depth >= MAX_BASE_DEPTH {
        return Err(in_base(format!(
            "more than {MAX_BASE_DEPTH} nested bases (a cycle?)"
        )));
    }
    let (name, text) = find_preset(&base_name).map_err(|e| layer.locate_at("base", e))?;
    let (mut table, mut layers) = resolve_at_depth(Layer::Preset { name, text }, depth + 1)?;
    merge(&mut table, own);
    layers.insert(0, layer);
    Ok((table, layers))
}

/// The field serde names in an unknown-field message (``unknown field `x`, ...``).
fn unknown_field(message: &str) -> Option<&str> {
    message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once('`'))
        .map(|(field, _)| field)
}

fn deserialize(table: Table) -> Result<Scenario, ScenarioError> {
    serde_path_to_error::deserialize(Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        let message = e.into_inner().message().to_string();
        // Inside a `kind`-tagged table serde reports the table, not the key:
        // name the unknown key itself, so it can be found in the text.
        let key = match (path.as_str(), unknown_field(&message)) {
            (".", Some(field)) => field.to_string(),
            (table, Some(field)) if table.rsplit('.').next() != Some(field) => {
                format!("{table}.{field}")
            }
            _ => path,
        };
        ScenarioError::Key { key, message }
    })
}

impl Scenario {
    /// A built-in preset by name.
    pub fn preset(name: &str) -> Result<Self, ScenarioError> {
        let (name, text) = find_preset(name)?;
        Self::from_layer(Layer::Preset { name, text }, &[])
    }

    /// A scenario from TOML text; `origin` names it in errors. `edits` are
    /// applied last, in order.
    pub fn from_toml(text: &str, origin: &str, edits: &[Edit]) -> Result<Self, ScenarioError> {
        let layer = Layer::Text {
            origin: origin.to_string(),
            text: text.into(),
        };
        Self::from_layer(layer, edits)
    }

    /// `source` is a preset name or the path of a TOML file; `edits` are
    /// applied last, in order. A preset's name always means the preset: a
    /// file of that name is read as `./NAME`.
    pub fn load(source: &str, edits: &[Edit]) -> Result<Self, ScenarioError> {
        let unknown = match find_preset(source) {
            Ok((name, text)) => return Self::from_layer(Layer::Preset { name, text }, edits),
            Err(unknown) => unknown,
        };
        if Path::new(source).is_dir() {
            return Err(ScenarioError::Io {
                origin: source.into(),
                message: "is a directory: give a scenario TOML file or a preset name".into(),
            });
        }
        if Path::new(source).is_file() {
            let text = std::fs::read_to_string(source).map_err(|e| ScenarioError::Io {
                origin: source.into(),
                message: e.to_string(),
            })?;
            Self::from_toml(&text, source, edits)
        } else if source.ends_with(".toml") || source.contains('/') {
            Err(ScenarioError::Io {
                origin: source.into(),
                message: "no such file".into(),
            })
        } else {
            Err(unknown)
        }
    }

    fn from_layer(layer: Layer, edits: &[Edit]) -> Result<Self, ScenarioError> {
        let (mut table, mut layers) = resolve_chain(layer)?;
        for edit in edits {
            let over = edit.table();
            merge(&mut table, over.clone());
            // The last edit wins, so it is searched first.
            layers.insert(
                0,
                Layer::Set {
                    origin: edit.origin.clone(),
                    table: over,
                },
            );
        }
        let provenance = Provenance::new(layers);
        let mut scenario = deserialize(table).map_err(|e| provenance.locate(e))?;
        scenario.provenance = provenance;
        scenario.validate()?;
        Ok(scenario)
    }

    /// `error` with the file and line (or preset, or `--set`) that wrote the key
    /// it names. The scenario's own errors are located already; this is for
    /// checks made elsewhere on its values.
    pub fn locate(&self, error: ScenarioError) -> ScenarioError {
        self.provenance.locate(error)
    }
}
