//! The schema against the format: every key declared, every range enforced
//! and named, the page of keys current.

use toml::{Table, Value};

use super::*;
use crate::merge::resolve_chain;
use crate::presets::find_preset;
use crate::provenance::Layer;
use crate::{Edit, PRESETS, Scenario, ScenarioError};

/// The keys under `path` in `table` without an entry, or without a unit.
fn undocumented(path: &mut Vec<String>, table: &Table, missing: &mut Vec<String>) {
    let kind = table.get("kind").and_then(Value::as_str);
    for (key, value) in table {
        path.push(key.clone());
        let segments: Vec<&str> = path.iter().map(String::as_str).collect();
        match (doc_for(&segments, kind), value) {
            (None, _) => missing.push(format!("{} (kind {kind:?})", path.join("."))),
            (Some(_), Value::Table(sub)) => undocumented(path, sub, missing),
            (Some((_, doc)), _) if doc.unit().is_none() => {
                missing.push(format!("{}: no unit", path.join(".")))
            }
            _ => {}
        }
        path.pop();
    }
}

fn assert_documented(table: &Table, what: &str) {
    let mut missing = Vec::new();
    undocumented(&mut Vec::new(), table, &mut missing);
    assert!(missing.is_empty(), "{what}: keys without docs: {missing:?}");
}

#[test]
fn every_key_of_the_presets_is_documented() {
    for (name, _) in PRESETS {
        let (name, text) = find_preset(name).unwrap();
        let (table, _) = resolve_chain(Layer::Preset { name, text }).unwrap();
        assert_documented(&table, name);
    }
}

/// Scenarios with every kind of every tagged table and every optional key,
/// written out whole by serde: a key added to the format shows up here.
fn every_kind() -> Vec<(&'static str, Table)> {
    let all_optional = r#"
        [gear1]
        body = { kind = "rim_web", rim_inner_diameter_mm = 3.0, hub_diameter_mm = 1.5, web_width_mm = 1.0, bore_diameter_mm = 1.0 }
        errors = { kind = "iso1328", grade = 6, edition = "1995", extrapolate = true, profile_cycles = 2.0, profile_phase_deg = 1.0, index_phases_deg = [1.0], back_profile_phase_deg = 2.0 }
        [gear2]
        body = { kind = "explicit", mass_kg = 0.01, inertia_kg_m2 = 1e-6 }
        errors = { profile_phase_deg = 1.0, index_phases_deg = [1.0], back_profile_slope_um = -3.0, back_profile_form_um = 4.0, back_profile_phase_deg = 2.0 }
        [pair1]
        centre_distance_mm = 13.5
        thinning_pinion_share = 0.4
        grade = 6
        grade_edition = "1995"
        grade_extrapolate = true
        profile_error_scale = 0.5
        index_error_scale = 2.0
        [mesh]
        hertz = "strip"
        hertz_torque_nm = 0.2
        [materials.bronze]
        youngs_modulus_gpa = 110.0
        poisson_ratio = 0.34
        density_kg_m3 = 8800.0
        shear_modulus_gpa = 41.0
        [drive]
        gain_kp = 1.0
        gain_ki = 1.0
        shaping = { kind = "harmonics", amplitudes_nm = [1e-4, 2e-4], frequencies_cycles_per_rad = [0.1, 0.2], phases_deg = [0.0, 10.0], phase_reference = "gear2.index" }
        [load.torque]
        kind = "sine"
        mean_nm = 0.1
        amplitude_nm = 0.1
        frequency_cycles_per_rad = 0.1
        phase_deg = 1.0
        phase_reference = "gear1.index"
    "#;
    let mut scenarios = vec![(
        "every optional key",
        Scenario::from_toml(all_optional, "all", &[]).unwrap(),
    )];
    for set in [
        r#"drive={ kind = "torque", torque_nm = 1.0, speed_rev_s = 1.0, shaping = { kind = "sine", amplitude_nm = 1e-3, frequency_cycles_per_rad = 0.2, phase_deg = 5.0, phase_reference = "motor" } }"#,
        r#"drive={ kind = "prescribed_motion", speed_rev_s = 1.0 }"#,
        r#"load.torque={ kind = "linear", mean_nm = 1.0 }"#,
        r#"load.torque={ kind = "external" }"#,
        r#"load.torque={ kind = "sine_in_time", mean_nm = 0.05, amplitude_nm = 0.1, frequency_hz = 2.0, phase_deg = 10.0 }"#,
    ] {
        let scenario = Scenario::load("paper-baseline", &[Edit::parse(set).unwrap()]).unwrap();
        scenarios.push((set, scenario));
    }
    scenarios
        .into_iter()
        .map(|(what, s)| (what, toml::to_string(&s).unwrap().parse().unwrap()))
        .collect()
}

#[test]
fn every_key_of_every_kind_is_documented() {
    for (what, table) in every_kind() {
        assert_documented(&table, what);
    }
}

/// The concrete keys (arrays as a whole) of `table`, with their table's kind.
fn leaves(path: &mut Vec<String>, table: &Table, out: &mut Vec<(Vec<String>, Option<String>)>) {
    let kind = table.get("kind").and_then(Value::as_str);
    for (key, value) in table {
        path.push(key.clone());
        match value {
            Value::Table(sub) => leaves(path, sub, out),
            _ => out.push((path.clone(), kind.map(str::to_string))),
        }
        path.pop();
    }
}

/// Values just outside `range`, integers for an integer key.
fn outside(range: Range, integer: bool) -> Vec<f64> {
    let below = |x: f64| {
        if integer {
            x - 1.0
        } else {
            x - x.abs().max(1.0) * 1e-9
        }
    };
    let above = |x: f64| {
        if integer {
            x + 1.0
        } else {
            x + x.abs().max(1.0) * 1e-9
        }
    };
    match range {
        Range::Any => vec![],
        Range::Finite => vec![f64::INFINITY, f64::NEG_INFINITY, f64::NAN],
        Range::Above(lo) => vec![lo, below(lo)],
        Range::AtLeast(lo) => vec![below(lo)],
        Range::Closed(lo, hi) => vec![below(lo), above(hi)],
        Range::AboveTo(lo, hi) => vec![lo, above(hi)],
        Range::HalfOpen(lo, hi) => vec![below(lo), hi],
    }
}

/// Every numeric key set just outside its declared range is refused with an
/// error that names the key (the element, for an array) and the declared
/// range; each key is tried where its kind puts it.
#[test]
fn every_range_is_enforced_and_named() {
    let scenarios = every_kind();
    let mut tried = std::collections::BTreeSet::new();
    for (_, table) in &scenarios {
        let mut found = Vec::new();
        leaves(&mut Vec::new(), table, &mut found);
        for (path, kind) in found {
            let segments: Vec<&str> = path.iter().map(String::as_str).collect();
            let key = find(&segments, kind.as_deref()).unwrap();
            let Some(allowed) = key.allowed() else {
                continue;
            };
            let dotted = path.join(".");
            let value = toml_at(table, &segments);
            let (len, integer) = match value {
                Value::Array(items) => (Some(items.len()), false),
                Value::Integer(_) => (None, true),
                _ => (None, false),
            };
            let mut refused_by_range = 0;
            for x in outside(key.range, integer) {
                let scalar = if integer {
                    crate::Value::Integer(x as i64)
                } else {
                    crate::Value::Float(x)
                };
                let new = match len {
                    Some(n) => crate::Value::Array(vec![scalar; n]),
                    None => scalar,
                };
                let base = toml::to_string(table).unwrap();
                let edit = Edit::new(&dotted, new);
                let error = Scenario::from_toml(&base, "case", &[edit])
                    .expect_err(&format!("{dotted} = {x} is accepted"));
                let named = if len.is_some() {
                    format!("{dotted}[0]")
                } else {
                    dotted.clone()
                };
                if let ScenarioError::Range { allowed: a, .. } = error.unlocated() {
                    assert_eq!(error.key(), Some(named.as_str()), "{error}");
                    assert_eq!(a, &allowed, "{error}");
                    assert!(error.to_string().contains(&allowed));
                    refused_by_range += 1;
                } else {
                    // Refused by its type (serde names a tagged table, not
                    // the key inside it).
                    let at = error.key().unwrap_or_default();
                    assert!(named.starts_with(at) && !at.is_empty(), "{error}");
                }
            }
            // An integer's type may refuse one side first (a grade of -1
            // is no u8): the other side must reach the range check.
            assert!(refused_by_range > 0, "{dotted}: no range error");
            tried.insert(key.path);
        }
    }
    let declared: Vec<&str> = KEYS
        .iter()
        .filter(|k| k.allowed().is_some())
        .map(|k| k.path)
        .filter(|p| !tried.contains(p))
        .collect();
    assert!(declared.is_empty(), "ranges never tried: {declared:?}");
}

fn toml_at<'t>(table: &'t Table, path: &[&str]) -> &'t Value {
    let (last, parents) = path.split_last().unwrap();
    let mut t = table;
    for p in parents {
        t = t[*p].as_table().unwrap();
    }
    &t[*last]
}

/// `docs/scenario-keys.md` is the page [`markdown`] writes; with
/// `SPURDYN_WRITE_DOCS=1` (`cargo xtask docs`) the test writes it instead.
#[test]
fn the_page_of_keys_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-keys.md");
    let page = markdown();
    if std::env::var_os("SPURDYN_WRITE_DOCS").is_some() {
        std::fs::write(&path, &page).unwrap();
    }
    let written = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        written == page,
        "{} is not current: run `cargo xtask docs`",
        path.display()
    );
}

#[test]
fn every_value_states_a_unit_once() {
    for doc in KEYS {
        if doc.table {
            assert!(doc.unit.is_none(), "{}: a table has no unit", doc.path);
            continue;
        }
        let from_name = suffix_unit(doc.name());
        assert!(
            from_name.is_some() != doc.unit.is_some(),
            "{}: give a unit exactly when the name does not carry one",
            doc.path
        );
    }
}

#[test]
fn patterns_match_segments() {
    let path = ["gear3", "errors", "grade"];
    let (_, doc) = doc_for(&path, Some("iso1328")).unwrap();
    assert_eq!(doc.unit(), Some("integer"));
    assert!(doc_for(&path, Some("explicit")).is_none());
    let (_, doc) = doc_for(&["pair2", "module_mm"], None).unwrap();
    assert_eq!(doc.unit(), Some("mm"));
    let (_, doc) = doc_for(&["drive", "speed_rev_s"], Some("speed_servo")).unwrap();
    assert_eq!(doc.unit(), Some("rev/s"));
    assert!(doc_for(&["gear1", "teeth", "x"], None).is_none());
}
