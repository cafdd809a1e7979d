//! A preset written out in full, every key with its unit and meaning: the text
//! `spurdyn init` prints for a user to start from.
//!
//! The text is generated from the preset's resolved values and [the key schema](crate::schema)
//! rather than by editing the preset's own text: a derived preset
//! (`paper-optimized`) is a few keys over its base, and the output holds all of
//! them in one layout, sections one key per line so each key has its comment.
//! The presets' own comments are remarks on the values they chose ("assumed");
//! each is carried over next to its key as long as the value it remarks on is
//! the one printed, and the values a derived preset changes are marked.

use toml::de::DeTable;
use toml::{Table, Value};

use crate::ScenarioError;
use crate::keypath::{Written, keys, value_at, written};
use crate::merge::resolve_chain;
use crate::presets::find_preset;
use crate::provenance::Layer;
use crate::schema::{KEYS, Key, doc_for};

/// Column the comments after `key = value` start at.
const COMMENT_COLUMN: usize = 32;
/// Longest line written with its comment after the value; a longer comment
/// goes on lines of its own above the key.
const MAX_LINE: usize = 100;
/// Width comment blocks are wrapped to.
const WRAP: usize = 88;

/// Preset `preset` as a scenario file with every key, its unit and meaning, and
/// its optional keys commented out with what leaving them out means. Reading
/// the text back gives the preset exactly.
pub fn commented_scenario(preset: &str) -> Result<String, ScenarioError> {
    let (name, text) = find_preset(preset)?;
    let (resolved, layers) = resolve_chain(Layer::Preset { name, text })?;
    let mut chain = Vec::with_capacity(layers.len());
    // Root first: remarks are written in the order the presets build on each other.
    for layer in layers.into_iter().rev() {
        if let Layer::Preset { name, text } = layer {
            chain.push(ChainPreset::new(name, text)?);
        }
    }
    let mut writer = Writer {
        chain: &chain,
        resolved: &resolved,
        out: String::new(),
    };
    writer.preamble(name, text);
    writer.contents(&[], &resolved);
    Ok(writer.out)
}

/// One preset of the chain that builds the one printed.
struct ChainPreset {
    name: &'static str,
    text: &'static str,
    /// Its text parsed with positions, for its comments.
    spans: DeTable<'static>,
    /// Its values (over its own bases), to tell whether a remark still applies.
    resolved: Table,
}

impl ChainPreset {
    fn new(name: &'static str, text: &'static str) -> Result<Self, ScenarioError> {
        let spans = DeTable::parse(text)
            .map_err(|e| ScenarioError::Syntax {
                origin: format!("preset {name}"),
                message: e.to_string(),
            })?
            .into_inner();
        let (resolved, _) = resolve_chain(Layer::Preset { name, text })?;
        Ok(Self {
            name,
            text,
            spans,
            resolved,
        })
    }
}

/// Something to print in a table: a key it has (with its value, or its
/// sub-table), or an optional one it leaves out.
enum Item<'t, T> {
    Present(&'t str, T),
    Absent(&'static Key),
}

struct Writer<'a> {
    /// Root preset first, the one printed last.
    chain: &'a [ChainPreset],
    resolved: &'a Table,
    out: String,
}

impl Writer<'_> {
    /// The preset's own opening comment, what the file holds, and `base`.
    fn preamble(&mut self, name: &str, text: &str) {
        for line in text.lines().take_while(|l| l.trim_start().starts_with('#')) {
            self.line(line.trim());
        }
        let root = self.chain.first().map_or(name, |p| p.name);
        let mut about = format!(
            "Written by `spurdyn init --preset {name}`: every key, with its unit in brackets \
             and what it means. Optional keys left out are commented out, with what leaving \
             them out means. A key deleted from this file comes from `base`."
        );
        if name != root {
            about.push_str(&format!(
                " A value {name} changes from {root} is marked `# {name}: was ...`."
            ));
        }
        self.line("#");
        self.comment_block(&about);
        self.out.push('\n');
        if let Some((_, doc)) = doc_for(&["base"], None) {
            self.assignment(
                "base",
                &Value::String(name.to_string()),
                &describe(doc),
                &[],
            );
        }
    }

    /// The keys of the table at `path`, then its sub-tables as sections.
    fn contents(&mut self, path: &[&str], table: &Table) {
        let (leaves, tables) = items(path, table);
        let kind = table.get("kind").and_then(Value::as_str);
        for item in leaves {
            match item {
                Item::Present(key, value) => self.leaf(&child(path, key), value, kind),
                Item::Absent(doc) => self.absent_leaf(doc),
            }
        }
        for item in tables {
            match item {
                Item::Present(key, sub) => self.section(&child(path, key), sub, kind),
                Item::Absent(doc) => self.absent_section(doc),
            }
        }
    }

    /// A sub-table: its description, the presets' remarks on it, its header
    /// (left out when it holds only tables) and its contents.
    fn section(&mut self, path: &[&str], table: &Table, enclosing_kind: Option<&str>) {
        self.out.push('\n');
        if let Some((_, doc)) = doc_for(path, enclosing_kind) {
            self.comment_block(doc.meaning);
        }
        let (leading, trailing) = self.remarks(path);
        for line in leading {
            self.line(&line);
        }
        let (leaves, _) = items(path, table);
        if !leaves.is_empty() {
            let header = format!("[{}]", path.join("."));
            if trailing.is_empty() {
                self.line(&header);
            } else {
                self.with_comment(&header, &trailing.join("; "), &[]);
            }
        }
        self.contents(path, table);
    }

    /// `key = value` with its unit, meaning, remarks and change.
    fn leaf(&mut self, path: &[&str], value: &Value, kind: Option<&str>) {
        let key = path.last().copied().unwrap_or_default();
        let mut notes = Vec::new();
        if let Some((_, doc)) = doc_for(path, kind) {
            notes.push(describe(doc));
        }
        let (leading, trailing) = self.remarks(path);
        notes.extend(trailing);
        for line in leading {
            self.line(&line);
        }
        // On a line of its own next to the key, where a reader comparing
        // presets sees it.
        let change = self.change(path, value).map(|change| format!("# {change}"));
        self.assignment(key, value, &notes.join("; "), change.as_slice());
    }

    /// `key = value` with `comment`; `above` goes on the lines right above it.
    fn assignment(&mut self, key: &str, value: &Value, comment: &str, above: &[String]) {
        self.with_comment(&format!("{key} = {}", toml_value(value)), comment, above);
    }

    /// An optional key the table leaves out, commented out.
    fn absent_leaf(&mut self, doc: &Key) {
        self.with_comment(&format!("# {} = ...", doc.name()), &describe(doc), &[]);
    }

    /// An optional table left out: its description and its keys, commented out.
    fn absent_section(&mut self, doc: &Key) {
        self.out.push('\n');
        let absent = doc.absent.unwrap_or_default();
        self.comment_block(&format!("{} Absent: {absent}.", doc.meaning));
        self.absent_contents(doc.path);
    }

    fn absent_contents(&mut self, pattern: &str) {
        let children = || KEYS.iter().filter(move |d| d.parent() == pattern);
        if children().any(|d| !d.table) {
            // `materials.*` reads as `materials.NAME`: the name is the user's.
            let header: Vec<&str> = pattern
                .split('.')
                .map(|s| if s.ends_with('*') { "NAME" } else { s })
                .collect();
            self.line(&format!("# [{}]", header.join(".")));
            for doc in children().filter(|d| !d.table) {
                self.absent_leaf(doc);
            }
        }
        for doc in children().filter(|d| d.table) {
            self.comment_block(doc.meaning);
            self.absent_contents(doc.path);
        }
    }

    /// The presets' comments on `path` that still apply: the lines above it,
    /// and the comment after it (named by its preset).
    fn remarks(&self, path: &[&str]) -> (Vec<String>, Vec<String>) {
        let path = keys(path);
        let value = value_at(self.resolved, &path);
        let mut leading = Vec::new();
        let mut trailing = Vec::new();
        for preset in self.chain {
            // A remark on a value a later preset changed is about another value.
            if value.is_none() || value_at(&preset.resolved, &path) != value {
                continue;
            }
            let Some(w) = written(&preset.spans, &path).filter(|w| !w.implicit) else {
                continue;
            };
            leading.extend(leading_comments(preset.text, &w).map(str::to_string));
            if let Some(remark) = trailing_comment(preset.text, &w) {
                trailing.push(format!("{}: {remark}", preset.name));
            }
        }
        (leading, trailing)
    }

    /// For a value a derived preset changes: which one, and the root's value.
    fn change(&self, path: &[&str], value: &Value) -> Option<String> {
        let path = keys(path);
        let (root, derived) = self.chain.split_first()?;
        let before = value_at(&root.resolved, &path);
        if derived.is_empty() || before == Some(value) {
            return None;
        }
        let by = derived
            .iter()
            .find(|p| value_at(&p.resolved, &path) == Some(value))
            .map_or("", |p| p.name);
        Some(match before {
            Some(v) => format!("{by}: was {} in {}", toml_value(v), root.name),
            None => format!("{by}: not in {}", root.name),
        })
    }

    fn line(&mut self, text: &str) {
        self.out.push_str(text);
        self.out.push('\n');
    }

    /// `text` with `# comment` after it at the comment column, or, when that
    /// makes too long a line, the comment wrapped above it; `above` goes
    /// between the comment and the text.
    fn with_comment(&mut self, text: &str, comment: &str, above: &[String]) {
        let width = text.len().max(COMMENT_COLUMN - 1) + 1;
        let fits = comment.is_empty() || width + 2 + comment.len() <= MAX_LINE;
        if !fits {
            self.comment_block(comment);
        }
        for line in above {
            self.line(line);
        }
        if comment.is_empty() {
            self.line(text);
        } else if fits {
            self.line(&format!("{text:<width$}# {comment}"));
        } else {
            self.line(text);
        }
    }

    /// `text` as `# ` lines wrapped at word boundaries.
    fn comment_block(&mut self, text: &str) {
        let mut line = String::from("#");
        for word in text.split_whitespace() {
            if line.len() + 1 + word.len() > WRAP && line.len() > 1 {
                self.line(&line);
                line = String::from("#");
            }
            line.push(' ');
            line.push_str(word);
        }
        if line.len() > 1 {
            self.line(&line);
        }
    }
}

/// `[unit] meaning; allowed RANGE`, and what leaving the key out means for an
/// optional one.
fn describe(doc: &Key) -> String {
    let mut text = match doc.unit() {
        Some(unit) => format!("[{unit}] {}", doc.meaning),
        None => doc.meaning.to_string(),
    };
    if let Some(allowed) = doc.allowed() {
        text.push_str(&format!("; allowed {allowed}"));
    }
    if let Some(absent) = doc.absent {
        text.push_str(&format!("; absent: {absent}"));
    }
    text
}

fn child<'p>(path: &[&'p str], key: &'p str) -> Vec<&'p str> {
    let mut path = path.to_vec();
    path.push(key);
    path
}

/// The values and the sub-tables to print in the table at `path`, each in the
/// order of [`KEYS`], with the optional keys the table leaves out.
/// Undocumented keys (a test keeps there from being any) come last, by name.
fn items<'t>(
    path: &[&str],
    table: &'t Table,
) -> (Vec<Item<'t, &'t Value>>, Vec<Item<'t, &'t Table>>) {
    let kind = table.get("kind").and_then(Value::as_str);
    let order = |key: &str| doc_for(&child(path, key), kind).map_or(usize::MAX, |(i, _)| i);
    let mut leaves = Vec::new();
    let mut tables = Vec::new();
    for (key, value) in table {
        match value {
            Value::Table(sub) => tables.push((order(key), key.as_str(), Item::Present(key, sub))),
            _ => leaves.push((order(key), key.as_str(), Item::Present(key, value))),
        }
    }
    for (order, doc) in KEYS.iter().enumerate() {
        let left_out = doc.absent.is_some()
            && doc.is_child_of(path, kind)
            && !table.contains_key(doc.name())
            // `base` is written by the preamble: it is where the file starts from.
            && !(path.is_empty() && doc.name() == "base");
        if left_out && doc.table {
            tables.push((order, doc.name(), Item::Absent(doc)));
        } else if left_out {
            leaves.push((order, doc.name(), Item::Absent(doc)));
        }
    }
    (in_order(leaves), in_order(tables))
}

fn in_order<'t, T>(mut items: Vec<(usize, &str, Item<'t, T>)>) -> Vec<Item<'t, T>> {
    items.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
    items.into_iter().map(|(_, _, item)| item).collect()
}

/// The comment lines directly above the line `w` starts on (none when
/// something else comes first on that line: a key inside an inline table).
fn leading_comments<'t>(text: &'t str, w: &Written) -> impl Iterator<Item = &'t str> {
    // A section's header starts before its key (`[gear1]`), a value after it.
    let anchor = w.value.start.min(w.key.start);
    let line_start = text[..anchor].rfind('\n').map_or(0, |i| i + 1);
    let first_on_line = text[line_start..anchor].trim().is_empty();
    let above: Vec<&str> = if first_on_line {
        text[..line_start]
            .lines()
            .rev()
            .take_while(|l| l.trim_start().starts_with('#'))
            .map(str::trim)
            .collect()
    } else {
        Vec::new()
    };
    above.into_iter().rev()
}

/// The comment after `w`'s value on the line it ends on.
fn trailing_comment<'t>(text: &'t str, w: &Written) -> Option<&'t str> {
    let rest = text[w.value.end..].lines().next()?;
    rest.trim().strip_prefix('#').map(str::trim)
}

/// A value as TOML. Floats far from 1 keep the exponent form the presets use
/// (`2e-6`, `5e7`); every form reads back as the same number.
fn toml_value(value: &Value) -> String {
    match value {
        Value::Float(f) if f.is_finite() && *f != 0.0 && !(1e-3..1e6).contains(&f.abs()) => {
            format!("{f:e}")
        }
        Value::Array(items) => {
            let items: Vec<String> = items.iter().map(toml_value).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_read_back_exactly() {
        for f in [2e-6, 5e7, 0.15915494309189535, 1.0, 0.05, -3.5e-9, 1e300] {
            let text = format!("v = {}", toml_value(&Value::Float(f)));
            let table: Table = text.parse().unwrap();
            assert_eq!(table["v"].as_float(), Some(f), "{text}");
        }
        assert_eq!(toml_value(&Value::Float(2e-6)), "2e-6");
        assert_eq!(toml_value(&Value::Float(8.0)), "8.0");
    }

    #[test]
    fn comments_are_found_next_to_their_keys() {
        let text = "# header\n\n# above\n[a]  # head\nx = 1  # after\n\
                    # inline\ny = { z = 2 }  # whole\n";
        let spans = DeTable::parse(text).unwrap().into_inner();
        let at = |path: &[&str]| written(&spans, &keys(path)).unwrap();
        let lead = |path: &[&str]| leading_comments(text, &at(path)).collect::<Vec<_>>();
        let trail = |path: &[&str]| trailing_comment(text, &at(path));
        assert_eq!(lead(&["a"]), ["# above"]);
        assert_eq!(trail(&["a"]), Some("head"));
        assert_eq!(trail(&["a", "x"]), Some("after"));
        assert_eq!(lead(&["a", "y"]), ["# inline"]);
        assert_eq!(trail(&["a", "y"]), Some("whole"));
        // A key inside an inline table shares its line: the comments are the table's.
        assert!(lead(&["a", "y", "z"]).is_empty());
        assert_eq!(trail(&["a", "y", "z"]), None);
    }
}
