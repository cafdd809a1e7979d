//! Errors name the file and line (or preset, or `--set`) that wrote the key.

use spurdyn_scenario::{Edit, Scenario, ScenarioError};

fn error(text: &str, sets: &[&str]) -> ScenarioError {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Edit::parse_all(&sets)
        .and_then(|edits| Scenario::from_toml(text, "my.toml", &edits))
        .unwrap_err()
}

fn message(text: &str) -> String {
    error(text, &[]).to_string()
}

#[test]
fn an_unknown_key_names_file_line_and_key() {
    let text = "description = \"typo\"\n\n[pair1]\nface_widht_mm = 4.0\n";
    let m = message(text);
    assert!(
        m.starts_with("my.toml:4: pair1.face_widht_mm: unknown field `face_widht_mm`"),
        "{m}"
    );
    // Only the parser's message follows, not its own restatement of the key.
    assert!(!m.contains("\nin `"), "{m}");
    // A root key.
    let m = message("error_seed = 2\ncolour = \"red\"\n");
    assert!(m.starts_with("my.toml:2: colour: unknown field"), "{m}");
    // Inside a `kind`-tagged table serde names the table: the key is named anyway.
    let m = message("[gear1.errors]\nprofile_cycles = 1.0\nprofile_slpe_um = 1.0\n");
    assert!(
        m.starts_with("my.toml:3: gear1.errors.profile_slpe_um: unknown field"),
        "{m}"
    );
}

#[test]
fn a_value_out_of_range_names_file_line_and_key() {
    let m = message("[gear1]\nteeth = 18\n\n[gear2]\nteeth = 3\n");
    assert_eq!(
        m,
        "my.toml:5: gear2.teeth = 3 is out of range: allowed 5 to 10000"
    );
    let e = error("[gear2]\nteeth = 3\n", &[]);
    assert_eq!(e.location(), Some(("my.toml", Some(2))));
    assert_eq!(e.key(), Some("gear2.teeth"));
    assert!(matches!(e.unlocated(), ScenarioError::Range { .. }));
}

#[test]
fn keys_in_inline_tables_sections_and_dotted_keys_are_found() {
    let inline =
        "[gear3]\nteeth = 18\nerrors = { kind = \"explicit\", profile_slope_um = 5000.0 }\n";
    assert!(
        message(inline).starts_with("my.toml:3: gear3.errors.profile_slope_um = 5000"),
        "{}",
        message(inline)
    );
    let section = "[gear3.errors]\nprofile_form_um = 1.0\nprofile_slope_um = 5000.0\n";
    assert!(message(section).starts_with("my.toml:3: gear3.errors.profile_slope_um"));
    let dotted = "error_seed = 1\ngear3.errors.profile_slope_um = 5000.0\n";
    assert!(message(dotted).starts_with("my.toml:2: gear3.errors.profile_slope_um"));
    // An array element on a line of its own.
    let array = "[gear1.errors]\nindex_amplitudes_um = [\n  16.0,\n  5000.0,\n]\n";
    assert!(
        message(array).starts_with("my.toml:4: gear1.errors.index_amplitudes_um[1] = 5000"),
        "{}",
        message(array)
    );
}

#[test]
fn wrong_types_and_missing_keys_name_where_they_are() {
    let m = message("[gear1]\nteeth = \"many\"\n");
    assert!(
        m.starts_with("my.toml:2: gear1.teeth: invalid type: string \"many\""),
        "{m}"
    );
    // Switching kind starts the table afresh; the missing key's table is named.
    let m = message("[run]\nt_end_s = 5.0\n[gear1.errors]\nkind = \"iso1328\"\n");
    assert!(
        m.starts_with("my.toml:3: gear1.errors: missing field `grade`"),
        "{m}"
    );
}

#[test]
fn a_set_override_says_set() {
    // The file sets the key too; the override wins, and is named.
    let text = "[pair1]\nface_width_mm = 4.0\n";
    let m = error(text, &["pair1.face_width_mm=-1"]).to_string();
    assert!(
        m.starts_with("--set pair1.face_width_mm=-1: pair1.face_width_mm = -1 is out of range"),
        "{m}"
    );
    let m = error(text, &["pair1.bogus=1"]).to_string();
    assert!(
        m.starts_with("--set pair1.bogus=1: pair1.bogus: unknown field"),
        "{m}"
    );
    let m = error(text, &["nokey"]).to_string();
    assert!(
        m.starts_with("--set nokey: nokey: expected KEY=VALUE"),
        "{m}"
    );
    // A table given whole with --set.
    let m = error("", &["load.torque={ kind = \"sine\", mean_nm = 0.1 }"]).to_string();
    assert!(
        m.starts_with(
            "--set load.torque={ kind = \"sine\", mean_nm = 0.1 }: load.torque: missing field"
        ),
        "{m}"
    );
}

#[test]
fn over_a_preset_chain_the_users_key_names_the_users_file() {
    let text = "base = \"paper-optimized\"\n\n[gear4.errors]\nprofile_form_um = 2000.0\n";
    let m = message(text);
    assert!(
        m.starts_with("my.toml:4: gear4.errors.profile_form_um = 2000 is out of range"),
        "{m}"
    );
    // A key the user did not write names the preset it came from (no line: the
    // preset is not a file the user has).
    let m = message("base = \"paper-optimized\"\n[run]\nt_end_s = 0.5\n");
    assert_eq!(
        m,
        "preset paper-baseline: run.settle_s: the settling time 1 s must be less than \
         run.t_end_s = 0.5 s (the metrics start after it): raise run.t_end_s (--t-end) or \
         lower run.settle_s"
    );
    // A bad base is an error of the file's `base` line.
    let m = message("# x\nbase = \"paper-basline\"\n");
    assert!(
        m.starts_with("my.toml:2: unknown preset `paper-basline`"),
        "{m}"
    );
    let m = message("base = 3\n");
    assert!(
        m.starts_with("my.toml:1: base: expected a preset name"),
        "{m}"
    );
}

#[test]
fn design_errors_found_later_still_name_the_line() {
    let s = Scenario::from_toml(
        "[gear2]\nteeth = 90\nmaterial = \"unobtainium\"\n",
        "my.toml",
        &[],
    )
    .unwrap();
    let m = s.geometry().unwrap_err().to_string();
    assert!(
        m.starts_with("my.toml:3: gear2.material: unknown material `unobtainium`"),
        "{m}"
    );
    let m = message("[gear2.errors]\nindex_phases_deg = [1.0, 2.0]\n");
    assert!(
        m.starts_with("my.toml:2: gear2.errors.index_phases_deg: 2 phases given"),
        "{m}"
    );
    // A pair that does not mesh names the user's change that caused it, not
    // the preset that wrote the pair's other keys.
    let geometry_error = |text: &str, sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let s = Scenario::from_toml(text, "my.toml", &Edit::parse_all(&sets).unwrap()).unwrap();
        s.geometry().unwrap_err().to_string()
    };
    let m = geometry_error(
        "error_seed = 1
[gear1]
teeth = 9
",
        &[],
    );
    assert!(
        m.starts_with("my.toml:2: pair1: pinion interference"),
        "{m}"
    );
    let m = geometry_error("", &["gear1.teeth=9"]);
    assert!(
        m.starts_with("--set gear1.teeth=9: pair1: pinion interference"),
        "{m}"
    );
    // Checks made by other crates on the values can be located the same way.
    let e = s.locate(ScenarioError::Design {
        key: "gear2.teeth".into(),
        message: "too many".into(),
    });
    assert_eq!(e.to_string(), "my.toml:2: gear2.teeth: too many");
}

#[test]
fn a_file_on_disk_is_named_by_its_path() {
    let dir = std::env::temp_dir().join(format!("spurdyn-locations-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad-value.toml");
    std::fs::write(&path, "[run]\nt_end_s = 5.0\n\n[gear2]\nteeth = 3\n").unwrap();
    let source = path.to_str().unwrap();
    let m = Scenario::load(source, &[]).unwrap_err().to_string();
    assert_eq!(
        m,
        format!("{source}:5: gear2.teeth = 3 is out of range: allowed 5 to 10000")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn presets_themselves_have_no_lines() {
    let sets = Edit::parse_all(&["gear1.teeth=2".to_string()]).unwrap();
    let m = Scenario::load("paper-baseline", &sets)
        .unwrap_err()
        .to_string();
    assert!(m.starts_with("--set gear1.teeth=2: gear1.teeth = 2"), "{m}");
}
