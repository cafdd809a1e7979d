//! Dotted key paths (`gear1.errors.index_amplitudes_um[0]`) and where they are
//! in a TOML value or in the text that wrote it.
//!
//! Errors name keys by the path into the merged table, whatever TOML syntax put
//! them there: a `[gear3.errors]` section, an inline `errors = { ... }` table or a
//! dotted `errors.profile_slope_um = 1` key all give `gear3.errors.profile_slope_um`.
//! The spanned parse of the text resolves all three the same way, so the path is
//! looked up there rather than by searching the text.

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::{Spanned, Table, Value};

/// One segment of a key path: a table key, optionally indexing an array.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Segment<'a> {
    /// The table key.
    pub name: &'a str,
    /// `[i]` after the key: an element of the array it holds.
    pub index: Option<usize>,
}

/// Splits a dotted path as errors write it. A malformed `[i]` is kept as part
/// of the name (it then matches nothing, which only costs the line number).
pub(crate) fn segments(path: &str) -> Vec<Segment<'_>> {
    path.split('.')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let indexed = s
                .strip_suffix(']')
                .and_then(|s| s.split_once('['))
                .and_then(|(name, i)| Some((name, i.parse().ok()?)));
            match indexed {
                Some((name, index)) => Segment {
                    name,
                    index: Some(index),
                },
                None => Segment {
                    name: s,
                    index: None,
                },
            }
        })
        .collect()
}

/// A path of plain table keys, no array elements.
pub(crate) fn keys<'a>(path: &[&'a str]) -> Vec<Segment<'a>> {
    path.iter()
        .map(|name| Segment { name, index: None })
        .collect()
}

/// The value at `path` in `table`.
pub(crate) fn value_at<'t>(table: &'t Table, path: &[Segment]) -> Option<&'t Value> {
    let (last, parents) = path.split_last()?;
    let mut cursor = table;
    for segment in parents {
        cursor = element(cursor.get(segment.name)?, segment.index)?.as_table()?;
    }
    element(cursor.get(last.name)?, last.index)
}

fn element(value: &Value, index: Option<usize>) -> Option<&Value> {
    match index {
        None => Some(value),
        Some(i) => value.as_array()?.get(i),
    }
}

/// Where a key and its value are written in a text (byte ranges).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Written {
    /// The key itself (for an array element: the element).
    pub key: Range<usize>,
    /// Its value; for a `[section]`, the header.
    pub value: Range<usize>,
    /// A table that no header or `key = ...` of its own writes (the `gear3` of
    /// `[gear3.errors]` or of `gear3.teeth = 18`): its key is only part of a
    /// longer one, so comments next to it belong to that longer key.
    pub implicit: bool,
}

/// Where `path` is written in a parsed text (`None`: the text does not set it).
pub(crate) fn written(root: &DeTable, path: &[Segment]) -> Option<Written> {
    let (last, parents) = path.split_last()?;
    let mut cursor = root;
    for segment in parents {
        cursor = child_table(cursor, segment)?;
    }
    table_element(cursor, last)
}

fn child_table<'t, 'i>(table: &'t DeTable<'i>, segment: &Segment) -> Option<&'t DeTable<'i>> {
    let value: &Spanned<DeValue> = table.get(segment.name)?;
    match segment.index {
        None => value.get_ref().as_table(),
        Some(i) => value.get_ref().as_array()?.get(i)?.get_ref().as_table(),
    }
}

/// Where `segment` of `table` is written; an array element has no key of its
/// own, so both its spans are the element's.
fn table_element(table: &DeTable, segment: &Segment) -> Option<Written> {
    let (key, value) = table.get_key_value(segment.name)?;
    match segment.index {
        None => Some(Written {
            key: key.span(),
            value: value.span(),
            implicit: value.get_ref().is_table() && key.span() == value.span(),
        }),
        Some(i) => {
            let element = value.get_ref().as_array()?.get(i)?;
            Some(Written {
                key: element.span(),
                value: element.span(),
                implicit: false,
            })
        }
    }
}

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(text: &str, path: &str) -> Option<usize> {
        let root = DeTable::parse(text).unwrap();
        let w = written(root.get_ref(), &segments(path))?;
        Some(line_of(text, w.key.start))
    }

    #[test]
    fn sections_inline_tables_and_dotted_keys_resolve_alike() {
        let text = "a = 1\n[gear1]\nteeth = 3\nerrors = { kind = \"x\", p_um = 8.0 }\n\
                    [gear3.errors]\nq = [1.0,\n 2.0]\n[pair1]\nx.y.z = 2\n";
        assert_eq!(line(text, "a"), Some(1));
        assert_eq!(line(text, "gear1"), Some(2));
        assert_eq!(line(text, "gear1.teeth"), Some(3));
        assert_eq!(line(text, "gear1.errors.p_um"), Some(4));
        assert_eq!(line(text, "gear3.errors"), Some(5));
        assert_eq!(line(text, "gear3.errors.q"), Some(6));
        assert_eq!(line(text, "pair1.x.y.z"), Some(9));
        assert_eq!(line(text, "gear1.body"), None);
        assert_eq!(line(text, ""), None);
    }

    #[test]
    fn array_elements_are_found_on_their_own_line() {
        let text = "q = [1.0,\n 2.0]\n";
        let root = DeTable::parse(text).unwrap();
        let w = written(root.get_ref(), &segments("q[1]")).unwrap();
        assert_eq!(line_of(text, w.value.start), 2);
        assert!(written(root.get_ref(), &segments("q[2]")).is_none());
        let table: Table = text.parse().unwrap();
        assert_eq!(
            value_at(&table, &segments("q[1]")),
            Some(&Value::Float(2.0))
        );
    }

    #[test]
    fn implicit_tables_are_told_apart() {
        let text = "[gear3.errors]\nq = 1\n";
        let root = DeTable::parse(text).unwrap();
        let implicit = |path| written(root.get_ref(), &segments(path)).unwrap().implicit;
        assert!(implicit("gear3"));
        assert!(!implicit("gear3.errors") && !implicit("gear3.errors.q"));
    }
}
