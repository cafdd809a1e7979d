//! What every scenario key means and its unit: the one place the format is
//! described to users.
//!
//! `spurdyn init` prints each key of a scenario with its entry here, so a key's
//! description is written once (the presets keep only remarks about the values
//! they chose, such as "assumed"). A test walks every key of scenarios of every
//! `kind` and fails on a key without an entry, so a key cannot be added to
//! [`format`](crate::format) without being described.
//!
//! The order of the entries is the order `spurdyn init` prints the keys in.

/// The description of one key or table of the format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct KeyDoc {
    /// Dotted path. A segment ending in `*` matches every segment it begins:
    /// `gear*` is `gear1` to `gear4`, `*` any name.
    pub path: &'static str,
    /// The `kind`s of the enclosing table the key belongs to; empty: all.
    pub kinds: &'static [&'static str],
    /// The unit where the key's name does not carry it (see [`SUFFIX_UNITS`]):
    /// `dimensionless`, `count`, `name`... `None` for names with a unit suffix
    /// and for tables.
    unit: Option<&'static str>,
    /// What it is, with its allowed range or choices.
    pub meaning: &'static str,
    /// For an optional key or table: what leaving it out means.
    pub absent: Option<&'static str>,
    /// A table (a section), not a value.
    pub table: bool,
}

/// Units the key names carry, by suffix; the more specific suffix first
/// (`speed_rev_s` is rev/s, not s).
pub(crate) const SUFFIX_UNITS: [(&str, &str); 13] = [
    ("_rev_s", "rev/s"),
    ("_kg_m2", "kg m^2"),
    ("_kg_m3", "kg/m^3"),
    ("_n_per_m", "N/m"),
    ("_cycles_per_rad", "cycles/rad"),
    ("_mm", "mm"),
    ("_um", "um"),
    ("_deg", "deg"),
    ("_gpa", "GPa"),
    ("_nm", "N m"),
    ("_kg", "kg"),
    ("_hz", "Hz"),
    ("_s", "s"),
];

/// The unit `key`'s name carries, if it has a unit suffix.
pub(crate) fn suffix_unit(key: &str) -> Option<&'static str> {
    SUFFIX_UNITS
        .iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

impl KeyDoc {
    /// A value whose unit its name carries.
    const fn key(path: &'static str, meaning: &'static str) -> Self {
        Self {
            path,
            kinds: &[],
            unit: None,
            meaning,
            absent: None,
            table: false,
        }
    }

    /// A value whose name carries no unit: `unit` says what it is.
    const fn plain(path: &'static str, unit: &'static str, meaning: &'static str) -> Self {
        Self {
            unit: Some(unit),
            ..Self::key(path, meaning)
        }
    }

    /// A table.
    const fn table(path: &'static str, meaning: &'static str) -> Self {
        Self {
            table: true,
            ..Self::key(path, meaning)
        }
    }

    /// Only in tables of these kinds.
    const fn of(self, kinds: &'static [&'static str]) -> Self {
        Self { kinds, ..self }
    }

    /// Optional; leaving it out means `absent`.
    const fn optional(self, absent: &'static str) -> Self {
        Self {
            absent: Some(absent),
            ..self
        }
    }

    /// The value's unit: from the name's suffix, else as given (`None` for tables).
    pub fn unit(&self) -> Option<&'static str> {
        self.unit
            .or_else(|| suffix_unit(self.name()))
            .filter(|_| !self.table)
    }

    /// The last segment: the key as written in its table.
    pub fn name(&self) -> &'static str {
        self.path
            .rsplit_once('.')
            .map_or(self.path, |(_, name)| name)
    }

    /// Whether the entry describes `path` in a table of kind `kind`.
    pub fn describes(&self, path: &[&str], kind: Option<&str>) -> bool {
        pattern_matches(self.path, path) && self.of_kind(kind)
    }

    /// The pattern of the table the entry is in (`""` for the root).
    pub fn parent(&self) -> &'static str {
        self.path.rsplit_once('.').map_or("", |(parent, _)| parent)
    }

    /// Whether the entry is a key directly in the table at `table` (of kind `kind`).
    pub fn is_child_of(&self, table: &[&str], kind: Option<&str>) -> bool {
        pattern_matches(self.parent(), table) && self.of_kind(kind)
    }

    fn of_kind(&self, kind: Option<&str>) -> bool {
        self.kinds.is_empty() || kind.is_some_and(|k| self.kinds.contains(&k))
    }
}

fn pattern_matches(pattern: &str, path: &[&str]) -> bool {
    let patterns: Vec<&str> = pattern.split('.').filter(|s| !s.is_empty()).collect();
    patterns.len() == path.len()
        && patterns
            .iter()
            .zip(path)
            .all(|(p, s)| match p.strip_suffix('*') {
                Some(prefix) => s.starts_with(prefix),
                None => p == s,
            })
}

/// The entry describing `path` in a table of kind `kind`, with its position.
pub(crate) fn doc_for(path: &[&str], kind: Option<&str>) -> Option<(usize, &'static KeyDoc)> {
    KEY_DOCS
        .iter()
        .enumerate()
        .find(|(_, d)| d.describes(path, kind))
}

const SOLID_OR_RIM: &[&str] = &["solid_disc", "rim_web"];
const EXPLICIT: &[&str] = &["explicit"];
const ISO1328: &[&str] = &["iso1328"];
const SPEED: &[&str] = &["speed_servo", "prescribed_motion"];
const SINE: &[&str] = &["sine"];

/// Every key and table of the format, in the order `spurdyn init` prints them.
pub(crate) static KEY_DOCS: &[KeyDoc] = &[
    KeyDoc::plain(
        "base",
        "name",
        "the preset the keys this file leaves out come from",
    )
    .optional("\"paper-baseline\""),
    KeyDoc::plain(
        "description",
        "text",
        "one line saying what this scenario is",
    ),
    KeyDoc::plain(
        "error_seed",
        "integer",
        "seed of the random error phases: the same seed gives the same gear set everywhere",
    ),
    KeyDoc::table(
        "gear1",
        "Gear 1: pinion of pair 1, on the input shaft; it drives gear 2.",
    ),
    KeyDoc::table("gear2", "Gear 2: wheel of pair 1, on the mid shaft."),
    KeyDoc::table(
        "gear3",
        "Gear 3: pinion of pair 2, on the mid shaft with gear 2; it drives gear 4.",
    ),
    KeyDoc::table("gear4", "Gear 4: wheel of pair 2, on the output shaft."),
    KeyDoc::plain("gear*.teeth", "count", "tooth count, 5 to 10000"),
    KeyDoc::plain(
        "gear*.material",
        "name",
        "built-in stainless-steel, ti6al4v or shaft-steel, or the NAME of a [materials.NAME] table",
    ),
    KeyDoc::plain(
        "gear*.profile_shift",
        "dimensionless",
        "profile shift coefficient x, -1 to 1.5",
    ),
    KeyDoc::plain(
        "gear*.enable_profile_error",
        "true/false",
        "let the mesh see this gear's profile error (false: a perfect profile)",
    ),
    KeyDoc::plain(
        "gear*.enable_index_error",
        "true/false",
        "let the mesh see this gear's index error (false: perfect spacing)",
    ),
    KeyDoc::table(
        "gear*.body",
        "Shape of the gear blank, for its mass and inertia: its outer diameter is the pitch diameter, its width the face width.",
    ),
    KeyDoc::plain(
        "gear*.body.kind",
        "choice",
        "solid_disc (optionally bored) | rim_web (rim, thinner web, hub) | explicit (measured or CAD mass properties)",
    ),
    KeyDoc::key(
        "gear*.body.rim_inner_diameter_mm",
        "inner diameter of the rim",
    )
    .of(&["rim_web"]),
    KeyDoc::key("gear*.body.hub_diameter_mm", "outer diameter of the hub").of(&["rim_web"]),
    KeyDoc::key("gear*.body.web_width_mm", "axial width of the web").of(&["rim_web"]),
    KeyDoc::key("gear*.body.bore_diameter_mm", "bore diameter")
        .of(SOLID_OR_RIM)
        .optional("0, no bore"),
    KeyDoc::key("gear*.body.mass_kg", "mass").of(&["explicit"]),
    KeyDoc::key("gear*.body.inertia_kg_m2", "polar moment of inertia").of(&["explicit"]),
    KeyDoc::table(
        "gear*.errors",
        "Manufacturing errors. Phases not given are drawn from error_seed; given phases describe a measured gear and override the seed for it.",
    ),
    KeyDoc::plain(
        "gear*.errors.kind",
        "choice",
        "explicit (amplitudes written out: the paper's tables, or measurements) | iso1328 (the ISO 1328-1 tolerances of a grade: fHa = fHaT, ffa = ffaT, A_1 = FpT)",
    ),
    KeyDoc::plain(
        "gear*.errors.grade",
        "integer",
        "ISO 1328-1 accuracy grade (2013: 1 to 11; 1995: 0 to 12)",
    )
    .of(ISO1328),
    KeyDoc::plain(
        "gear*.errors.edition",
        "choice",
        "edition of ISO 1328-1: \"2013\" | \"1995\"",
    )
    .of(ISO1328)
    .optional("\"2013\""),
    KeyDoc::plain(
        "gear*.errors.extrapolate",
        "true/false",
        "compute outside the standard's scope (flagged in the output)",
    )
    .of(ISO1328)
    .optional("false: out of scope is an error"),
    KeyDoc::key(
        "gear*.errors.profile_slope_um",
        "profile slope deviation fHa, -1000 to 1000",
    )
    .of(EXPLICIT),
    KeyDoc::key(
        "gear*.errors.profile_form_um",
        "profile form deviation ffa, peak to peak, 0 to 1000",
    )
    .of(EXPLICIT),
    KeyDoc::plain(
        "gear*.errors.profile_cycles",
        "cycles",
        "form undulations over the active profile, fr, 0 to 100",
    )
    .optional("1 (iso1328 tables only; explicit ones give it)"),
    KeyDoc::key(
        "gear*.errors.index_amplitudes_um",
        "index error harmonics A_1, A_2, ..., each 0 to 1000, at most 64",
    )
    .of(EXPLICIT),
    KeyDoc::key(
        "gear*.errors.profile_phase_deg",
        "phase of the profile form sine",
    )
    .optional("drawn from error_seed"),
    KeyDoc::key(
        "gear*.errors.index_phases_deg",
        "phases of the index harmonics, one per harmonic (iso1328: one)",
    )
    .optional("drawn from error_seed"),
    KeyDoc::table("pair1", "Pair 1: gears 1 and 2."),
    KeyDoc::table("pair2", "Pair 2: gears 3 and 4."),
    KeyDoc::key("pair*.module_mm", "module, 0 < m <= 100"),
    KeyDoc::key(
        "pair*.pressure_angle_deg",
        "standard pressure angle, 10 to 35",
    ),
    KeyDoc::key("pair*.face_width_mm", "face width, 0 < b <= 2000"),
    KeyDoc::key(
        "pair*.normal_backlash_um",
        "normal backlash, the full free play along the line of action, 0 to 1000",
    ),
    KeyDoc::key("pair*.centre_distance_mm", "operating centre distance")
        .optional("the one the profile shifts imply"),
    KeyDoc::key(
        "pair*.initial_mesh_phase_um",
        "initial mesh phase u0, as travel along the line of action",
    ),
    KeyDoc::plain(
        "pair*.wheel_tooth_offset",
        "count",
        "initial wheel tooth offset n0",
    ),
    KeyDoc::table(
        "materials",
        "User materials, by name: they add to or replace the built-in ones.",
    )
    .optional("only the built-in stainless-steel, ti6al4v and shaft-steel"),
    KeyDoc::table(
        "materials.*",
        "One material; gears and shafts name it in their `material` key.",
    ),
    KeyDoc::key("materials.*.youngs_modulus_gpa", "Young's modulus E"),
    KeyDoc::plain(
        "materials.*.poisson_ratio",
        "dimensionless",
        "Poisson's ratio nu, 0 <= nu < 0.5",
    ),
    KeyDoc::key("materials.*.density_kg_m3", "density"),
    KeyDoc::key("materials.*.shear_modulus_gpa", "shear modulus")
        .optional("the isotropic E / (2 (1 + nu))"),
    KeyDoc::table("mesh", "Mesh model choices, shared by both pairs."),
    KeyDoc::plain(
        "mesh.stiffness_model",
        "choice",
        "pem (potential energy method) | iso6336 (ISO 6336-1 method B) | constant (at the PEM cycle mean)",
    ),
    KeyDoc::plain(
        "mesh.modulus_convention",
        "choice",
        "Young's modulus of the PEM beam and foundation terms: plane_stress (E) | plane_strain (E / (1 - nu^2))",
    ),
    KeyDoc::plain(
        "mesh.contact",
        "choice",
        "per_pair (every active slot is its own contact with its own error) | weighted (one mesh spring with the stiffness-weighted error)",
    ),
    KeyDoc::plain(
        "mesh.damping_ratio",
        "dimensionless",
        "mesh damping ratio zeta_m, 0 to 1",
    ),
    KeyDoc::plain(
        "mesh.entry_smoothing",
        "base pitches",
        "length of the entry/exit smoothing ramp, 0 to 0.25",
    ),
    KeyDoc::table("motor", "The motor rotor."),
    KeyDoc::key("motor.inertia_kg_m2", "rotor inertia J0"),
    KeyDoc::table("shafts", "The three shafts: solid, round, in torsion."),
    KeyDoc::table("shafts.input", "Input shaft: motor to gear 1."),
    KeyDoc::table("shafts.mid", "Mid shaft: gear 2 to gear 3."),
    KeyDoc::table("shafts.output", "Output shaft: gear 4 to the load."),
    KeyDoc::key("shafts.*.diameter_mm", "diameter"),
    KeyDoc::key("shafts.*.length_mm", "free length in torsion"),
    KeyDoc::plain(
        "shafts.*.material",
        "name",
        "material (its shear modulus is used), as for the gears",
    ),
    KeyDoc::plain(
        "shafts.*.damping_ratio",
        "dimensionless",
        "damping ratio, 0 to 1",
    ),
    KeyDoc::table(
        "bearings",
        "Bearing supports of the four gears, both directions.",
    ),
    KeyDoc::key("bearings.stiffness_n_per_m", "radial stiffness"),
    KeyDoc::plain(
        "bearings.damping_ratio",
        "dimensionless",
        "damping ratio, 0 to 1",
    ),
    KeyDoc::table("drive", "How the motor is driven."),
    KeyDoc::plain(
        "drive.kind",
        "choice",
        "speed_servo (PI control of the motor speed) | torque (a given motor torque) | prescribed_motion (the motor angle follows the speed exactly)",
    ),
    KeyDoc::key(
        "drive.speed_rev_s",
        "speed (the servo's reference), input revolutions per second, -1000 to 1000",
    )
    .of(SPEED),
    KeyDoc::plain("drive.gain_kp", "N m s/rad", "proportional gain Kp, > 0")
        .of(&["speed_servo"])
        .optional("J_red w_c: the inertia reflected to the motor times the 5 Hz servo bandwidth"),
    KeyDoc::plain("drive.gain_ki", "N m/rad", "integral gain Ki, >= 0")
        .of(&["speed_servo"])
        .optional("Kp w_c / 4"),
    KeyDoc::key("drive.torque_nm", "motor torque").of(&["torque"]),
    KeyDoc::table("load", "The load (the solar wing)."),
    KeyDoc::key("load.inertia_kg_m2", "load inertia J5, > 0"),
    KeyDoc::table("load.torque", "The load's resisting torque M5."),
    KeyDoc::plain(
        "load.torque.kind",
        "choice",
        "constant (M5 = F_d) | linear (M5 = 2 F_d theta0 / theta0_end: rises linearly, mean F_d over the run) | sine (M5 = F_d + A sin(2 pi f theta0 + phi)) | external (supplied by a co-simulation host)",
    ),
    KeyDoc::key("load.torque.torque_nm", "the torque F_d").of(&["constant"]),
    KeyDoc::key("load.torque.mean_nm", "the mean torque F_d").of(&["linear", "sine"]),
    KeyDoc::key("load.torque.amplitude_nm", "the amplitude A").of(SINE),
    KeyDoc::key(
        "load.torque.frequency_cycles_per_rad",
        "f, cycles per radian of input angle (1/(2 pi): once per input revolution), >= 0",
    )
    .of(SINE),
    KeyDoc::key("load.torque.phase_deg", "the phase phi")
        .of(SINE)
        .optional("0"),
    KeyDoc::table("run", "Run length and output."),
    KeyDoc::key("run.t_end_s", "simulated time, 0 < t_end_s <= 1e6"),
    KeyDoc::key(
        "run.settle_s",
        "start-up time excluded from the metrics, 0 <= settle_s < t_end_s",
    ),
    KeyDoc::key(
        "run.output_rate_hz",
        "output samples per second of simulated time, at most 1e6 and 1e8 samples in all",
    ),
];

#[cfg(test)]
mod tests {
    use toml::{Table, Value};

    use super::*;
    use crate::merge::resolve_chain;
    use crate::presets::find_preset;
    use crate::provenance::Layer;
    use crate::{PRESETS, Scenario};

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
    #[test]
    fn every_key_of_every_kind_is_documented() {
        let all_optional = r#"
            [gear1]
            body = { kind = "rim_web", rim_inner_diameter_mm = 3.0, hub_diameter_mm = 1.5, web_width_mm = 1.0, bore_diameter_mm = 1.0 }
            errors = { kind = "iso1328", grade = 6, edition = "1995", extrapolate = true, profile_cycles = 2.0, profile_phase_deg = 1.0, index_phases_deg = [1.0] }
            [gear2]
            body = { kind = "explicit", mass_kg = 0.01, inertia_kg_m2 = 1e-6 }
            errors = { profile_phase_deg = 1.0, index_phases_deg = [1.0] }
            [pair1]
            centre_distance_mm = 13.5
            [materials.bronze]
            youngs_modulus_gpa = 110.0
            poisson_ratio = 0.34
            density_kg_m3 = 8800.0
            shear_modulus_gpa = 41.0
            [drive]
            gain_kp = 1.0
            gain_ki = 1.0
            [load.torque]
            kind = "sine"
            mean_nm = 0.1
            amplitude_nm = 0.1
            frequency_cycles_per_rad = 0.1
            phase_deg = 1.0
        "#;
        let mut scenarios = vec![(
            "every optional key",
            Scenario::from_toml(all_optional, "all", &[]).unwrap(),
        )];
        for set in [
            r#"drive={ kind = "torque", torque_nm = 1.0 }"#,
            r#"drive={ kind = "prescribed_motion", speed_rev_s = 1.0 }"#,
            r#"load.torque={ kind = "linear", mean_nm = 1.0 }"#,
            r#"load.torque={ kind = "external" }"#,
        ] {
            let scenario = Scenario::load("paper-baseline", &[set.to_string()]).unwrap();
            scenarios.push((set, scenario));
        }
        for (what, scenario) in scenarios {
            let table: Table = toml::to_string(&scenario).unwrap().parse().unwrap();
            assert_documented(&table, what);
        }
    }

    #[test]
    fn every_value_states_a_unit_once() {
        for doc in KEY_DOCS {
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
}
