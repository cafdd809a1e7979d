//! Typed changes of a scenario: a key path and the value it takes.
//!
//! Everything that changes a scenario after its file (`--set`, the FMU's
//! parameters, the companions, sweep cases, an optimizer's candidates) says so
//! with [`Edit`]s. Only `--set KEY=VALUE` is text, parsed once by
//! [`Edit::parse`] at the command line; code builds edits from numbers, so
//! nothing formats a value to text to have it parsed back. An edit is applied
//! like a one-key TOML layer over the scenario: a table merges key by key, and
//! a table whose `kind` differs replaces the one it meets whole.

use serde::{Deserialize, Serialize};
use toml::Table;

use crate::ScenarioError;

/// A value an edit gives a key: the TOML types a scenario uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// A real number.
    Float(f64),
    /// An integer.
    Integer(i64),
    /// true or false.
    Bool(bool),
    /// A string (names, choices).
    Text(String),
    /// An array.
    Array(Vec<Value>),
    /// A table, e.g. a whole `drive = { kind = "torque", torque_nm = 0.0 }`.
    Table(Vec<(String, Value)>),
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Self::Float(x)
    }
}

impl From<i64> for Value {
    fn from(x: i64) -> Self {
        Self::Integer(x)
    }
}

impl From<bool> for Value {
    fn from(x: bool) -> Self {
        Self::Bool(x)
    }
}

impl From<&str> for Value {
    fn from(x: &str) -> Self {
        Self::Text(x.to_string())
    }
}

impl Value {
    /// A `kind`-tagged table: `kind` and the keys of that kind.
    pub fn kind(kind: &str, keys: &[(&str, Value)]) -> Self {
        let mut entries = vec![("kind".to_string(), Value::from(kind))];
        entries.extend(keys.iter().map(|(k, v)| (k.to_string(), v.clone())));
        Self::Table(entries)
    }

    fn to_toml(&self) -> toml::Value {
        match self {
            Value::Float(x) => toml::Value::Float(*x),
            Value::Integer(x) => toml::Value::Integer(*x),
            Value::Bool(x) => toml::Value::Boolean(*x),
            Value::Text(x) => toml::Value::String(x.clone()),
            Value::Array(items) => toml::Value::Array(items.iter().map(Value::to_toml).collect()),
            Value::Table(entries) => toml::Value::Table(
                entries
                    .iter()
                    .map(|(k, v)| (k.clone(), v.to_toml()))
                    .collect(),
            ),
        }
    }

    fn from_toml(value: toml::Value) -> Option<Self> {
        Some(match value {
            toml::Value::Float(x) => Value::Float(x),
            toml::Value::Integer(x) => Value::Integer(x),
            toml::Value::Boolean(x) => Value::Bool(x),
            toml::Value::String(x) => Value::Text(x),
            toml::Value::Array(items) => Value::Array(
                items
                    .into_iter()
                    .map(Value::from_toml)
                    .collect::<Option<_>>()?,
            ),
            toml::Value::Table(t) => Value::Table(
                t.into_iter()
                    .map(|(k, v)| Some((k, Value::from_toml(v)?)))
                    .collect::<Option<_>>()?,
            ),
            toml::Value::Datetime(_) => return None,
        })
    }
}

/// One key of a scenario set to a value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Edit {
    /// Dotted path of the key (`pair1.normal_backlash_um`) or of a table
    /// (`load.torque`).
    pub key: String,
    /// The value.
    pub value: Value,
    /// Who asked for it, as errors name it: `--set pair1.face_width_mm=-1`,
    /// `FMU parameter backlash1`.
    pub origin: String,
}

impl Edit {
    /// `key` set to `value`; errors name the edit `edit KEY`.
    pub fn new(key: &str, value: impl Into<Value>) -> Self {
        Self {
            key: key.to_string(),
            value: value.into(),
            origin: format!("edit {key}"),
        }
    }

    /// The same edit, named `origin` in errors.
    pub fn by(self, origin: impl Into<String>) -> Self {
        Self {
            origin: origin.into(),
            ..self
        }
    }

    /// Parses a `--set KEY=VALUE`: the value in TOML syntax (`19`, `0.5`,
    /// `"pem"`, `[16.0]`, `{ kind = "sine", ... }`), or a bare word taken as
    /// a string. Errors name the assignment.
    pub fn parse(assignment: &str) -> Result<Self, ScenarioError> {
        let bad = |key: &str, message: &str| ScenarioError::Located {
            origin: format!("--set {assignment}"),
            line: None,
            error: Box::new(ScenarioError::Key {
                key: key.to_string(),
                message: message.to_string(),
            }),
        };
        let (key, raw) = assignment
            .split_once('=')
            .ok_or_else(|| bad(assignment, "expected KEY=VALUE, e.g. pair1.face_width_mm=4"))?;
        let key = key.trim();
        if key.split('.').any(str::is_empty) {
            return Err(bad(key, "empty key segment"));
        }
        let raw = raw.trim();
        let value = format!("v = {raw}")
            .parse::<Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .and_then(Value::from_toml)
            .unwrap_or_else(|| Value::Text(raw.to_string()));
        Ok(Self::new(key, value).by(format!("--set {assignment}")))
    }

    /// Parses `--set` assignments, in order.
    pub fn parse_all(assignments: &[String]) -> Result<Vec<Self>, ScenarioError> {
        assignments.iter().map(|a| Self::parse(a)).collect()
    }

    /// The table the edit merges in: `a.b = v` is `{ a = { b = v } }`.
    pub(crate) fn table(&self) -> Table {
        let path: Vec<&str> = self.key.split('.').collect();
        let (last, parents) = path.split_last().expect("split gives one segment");
        let mut table = Table::from_iter([(last.to_string(), self.value.to_toml())]);
        for segment in parents.iter().rev() {
            table = Table::from_iter([(segment.to_string(), toml::Value::Table(table))]);
        }
        table
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_parse_to_typed_values() {
        let e = Edit::parse("pair1.face_width_mm = 4").unwrap();
        assert_eq!(e.key, "pair1.face_width_mm");
        assert_eq!(e.value, Value::Integer(4));
        assert_eq!(e.origin, "--set pair1.face_width_mm = 4");
        assert_eq!(Edit::parse("a=0.5").unwrap().value, Value::Float(0.5));
        assert_eq!(Edit::parse("a=pem").unwrap().value, Value::from("pem"));
        let e = Edit::parse("drive={kind=\"torque\",torque_nm=1.0}").unwrap();
        assert_eq!(
            e.value,
            Value::kind("torque", &[("torque_nm", Value::Float(1.0))])
        );
        assert!(Edit::parse("a..b=1").is_err());
        assert!(Edit::parse("novalue").is_err());
    }

    #[test]
    fn an_edit_is_a_nested_one_key_table() {
        let t = Edit::new("load.torque.torque_nm", 0.25).table();
        assert_eq!(t.to_string(), "[load.torque]\ntorque_nm = 0.25\n");
        // Floats go in as they are: no text in between.
        let x = 0.1 + 0.2;
        let t = Edit::new("a", x).table();
        assert_eq!(t["a"].as_float().map(f64::to_bits), Some(x.to_bits()));
    }
}
