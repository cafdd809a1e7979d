//! Where each key of a merged scenario was written, to point errors at it.
//!
//! A scenario is deserialized and checked after its layers are merged, so an
//! error knows only the dotted key. The layers are kept (their texts are small)
//! and searched afterwards, in the order that decides a merged value: the
//! `--set` overrides, last first, then the user's file, then its bases. The
//! first layer that writes the key supplied it; a key no layer writes (a
//! missing field) is looked for as its table, then that table's table.

use std::fmt;
use std::sync::Arc;

use toml::Table;
use toml::de::DeTable;

use crate::ScenarioError;
use crate::keypath::{Segment, line_of, segments, value_at, written};

/// One source of keys of a scenario.
#[derive(Debug, Clone)]
pub(crate) enum Layer {
    /// A user's file (or other text given with its origin).
    Text {
        /// The path, or what the caller calls the text.
        origin: String,
        /// The TOML.
        text: Arc<str>,
    },
    /// A built-in preset.
    Preset {
        /// Its name.
        name: &'static str,
        /// Its TOML.
        text: &'static str,
    },
    /// One [`Edit`](crate::edit::Edit) (`--set KEY=VALUE`, an FMU parameter...).
    Set {
        /// Who made it, as errors name it (`--set KEY=VALUE`).
        origin: String,
        /// The table it merges in (`{ pair1 = { face_width_mm = 4 } }`).
        table: Table,
    },
}

impl Layer {
    /// How errors name the layer.
    pub fn label(&self) -> String {
        match self {
            Layer::Text { origin, .. } => origin.clone(),
            Layer::Preset { name, .. } => format!("preset {name}"),
            Layer::Set { origin, .. } => origin.clone(),
        }
    }

    /// The layer's TOML text (`--set` layers have none).
    pub fn text(&self) -> Option<&str> {
        match self {
            Layer::Text { text, .. } => Some(text),
            Layer::Preset { text, .. } => Some(text),
            Layer::Set { .. } => None,
        }
    }

    /// Whether the layer writes `path`: `None` if not, else the 1-based line for
    /// a user's text. Presets give no line: their text is not a file the user
    /// has (`spurdyn init` prints it laid out differently).
    fn writes(&self, path: &[Segment]) -> Option<Option<usize>> {
        match self {
            Layer::Set { table, .. } => value_at(table, path).map(|_| None),
            Layer::Preset { text, .. } => {
                written(DeTable::parse(text).ok()?.get_ref(), path).map(|_| None)
            }
            Layer::Text { text, .. } => written(DeTable::parse(text).ok()?.get_ref(), path)
                .map(|w| Some(line_of(text, w.key.start))),
        }
    }

    /// `error`, located at `key` in this layer (at the layer alone when the
    /// layer does not write the key).
    pub fn locate_at(&self, key: &str, error: ScenarioError) -> ScenarioError {
        let line = self.writes(&segments(key)).flatten();
        self.wrap(line, error)
    }

    fn wrap(&self, line: Option<usize>, error: ScenarioError) -> ScenarioError {
        ScenarioError::Located {
            origin: self.label(),
            line,
            error: Box::new(error),
        }
    }
}

/// The layers of a scenario, in the order that decides a value (first wins).
///
/// It travels with the [`Scenario`](crate::Scenario) so that errors found later,
/// resolving the geometry, can still name the file and line. Where values were
/// written is not part of a scenario's value: all provenances compare equal, so
/// a scenario read back from `spurdyn init`'s output equals its preset.
#[derive(Clone, Default)]
pub(crate) struct Provenance {
    layers: Arc<[Layer]>,
}

impl Provenance {
    /// From layers in priority order (the last `--set` first, the root preset last).
    pub fn new(layers: Vec<Layer>) -> Self {
        Self {
            layers: layers.into(),
        }
    }

    /// `error`, with the origin (and line) of the key it names. Errors without a
    /// key, already located ones, and all errors of a scenario built without
    /// layers (deserialized directly) are returned as they are.
    pub fn locate(&self, error: ScenarioError) -> ScenarioError {
        if matches!(error, ScenarioError::Located { .. }) {
            return error;
        }
        let Some(key) = error.key() else {
            return error;
        };
        let path = segments(key);
        for len in (1..=path.len()).rev() {
            for layer in self.layers.iter() {
                if let Some(line) = layer.writes(&path[..len]) {
                    return layer.wrap(line, error);
                }
            }
        }
        // A key of the root table that no layer writes: the scenario's own text.
        match self.layers.iter().find(|l| !matches!(l, Layer::Set { .. })) {
            Some(own) => own.wrap(None, error),
            None => error,
        }
    }

    /// `error`, located at the first layer that writes its key or any of
    /// `related`: for an error about a section that other keys shape too (a
    /// pair's interference is as much its gears' tooth counts' doing), the
    /// user's change that caused it, rather than the preset that wrote the
    /// section. In one layer the error's own key is preferred.
    pub fn locate_among(&self, error: ScenarioError, related: &[String]) -> ScenarioError {
        let Some(key) = error.key().filter(|_| error.location().is_none()) else {
            return error;
        };
        let keys: Vec<Vec<Segment>> = std::iter::once(key)
            .chain(related.iter().map(String::as_str))
            .map(segments)
            .collect();
        let found = self
            .layers
            .iter()
            .find_map(|layer| keys.iter().find_map(|k| Some((layer, layer.writes(k)?))));
        match found {
            Some((layer, line)) => layer.wrap(line, error),
            None => self.locate(error),
        }
    }
}

impl PartialEq for Provenance {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl fmt::Debug for Provenance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list()
            .entries(self.layers.iter().map(Layer::label))
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(origin: &str, text: &str) -> Layer {
        Layer::Text {
            origin: origin.into(),
            text: text.into(),
        }
    }

    fn range(key: &str) -> ScenarioError {
        ScenarioError::Range {
            key: key.into(),
            value: "0".into(),
            allowed: "> 0".into(),
        }
    }

    fn located(p: &Provenance, key: &str) -> Option<(String, Option<usize>)> {
        p.locate(range(key))
            .location()
            .map(|(o, l)| (o.to_string(), l))
    }

    #[test]
    fn the_first_layer_writing_the_key_supplied_it() {
        let mut set = Table::new();
        set.insert("run".into(), toml::toml! { t_end_s = 2.0 }.into());
        let p = Provenance::new(vec![
            Layer::Set {
                origin: "--set run.t_end_s=2".into(),
                table: set,
            },
            text(
                "my.toml",
                "[pair1]\nmodule_mm = 1.0\n\n[run]\nsettle_s = 3.0\n",
            ),
            text(
                "base.toml",
                "[pair1]\nface_width_mm = 1.0\n[run]\nt_end_s = 1.0\n",
            ),
        ]);
        let at = |o: &str, l: Option<usize>| Some((o.to_string(), l));
        assert_eq!(located(&p, "pair1.module_mm"), at("my.toml", Some(2)));
        assert_eq!(located(&p, "pair1.face_width_mm"), at("base.toml", Some(2)));
        assert_eq!(located(&p, "run.t_end_s"), at("--set run.t_end_s=2", None));
        assert_eq!(located(&p, "run.settle_s"), at("my.toml", Some(5)));
        // Not written anywhere: its table, in the first layer that has it.
        assert_eq!(located(&p, "pair1.backlash"), at("my.toml", Some(1)));
        assert_eq!(located(&p, "colour"), at("my.toml", None));
    }

    #[test]
    fn located_errors_and_errors_without_keys_stay_as_they_are() {
        let p = Provenance::new(vec![text("my.toml", "a = 1\n")]);
        let once = p.locate(range("a"));
        assert_eq!(p.locate(once.clone()), once);
        let io = ScenarioError::Io {
            origin: "x".into(),
            message: "gone".into(),
        };
        assert_eq!(p.locate(io.clone()), io);
        assert_eq!(Provenance::default().locate(range("a")), range("a"));
    }
}
