//! `commented_scenario`: a preset written out in full reads back as the preset.

use spurdyn_scenario::{PRESETS, Scenario, ScenarioError, commented_scenario};

#[test]
fn every_preset_reads_back_exactly() {
    for (name, _) in PRESETS {
        let text = commented_scenario(name).unwrap();
        let again = Scenario::from_toml(&text, "init.toml", &[])
            .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(again, Scenario::preset(name).unwrap(), "{name}");
        // Complete by itself: the same values over the root preset too.
        let over_root = text.replace(&format!("base = \"{name}\""), "");
        assert_eq!(
            Scenario::from_toml(&over_root, "init.toml", &[]).unwrap(),
            again,
            "{name}"
        );
    }
}

#[test]
fn every_key_states_its_unit_and_meaning() {
    let text = commented_scenario("paper-baseline").unwrap();
    for unit in [
        "[mm]",
        "[um]",
        "[deg]",
        "[kg m^2]",
        "[N m]",
        "[N/m]",
        "[rev/s]",
        "[s]",
        "[Hz]",
        "[GPa]",
        "[dimensionless]",
        "[choice]",
    ] {
        assert!(text.contains(unit), "no {unit} in\n{text}");
    }
    assert!(
        text.contains("module_mm = 0.25                # [mm] module"),
        "{text}"
    );
    // The preset's own remarks come along with their keys.
    // With the range from the key schema.
    assert!(
        text.contains("[mm] face width b; allowed > 0 and <= 2000 mm; paper-baseline: assumed"),
        "{text}"
    );
    assert!(text.contains("# Paper Table 1: PE tolerance 8 um"));
    // Floats keep the presets' exponent form.
    assert!(text.contains("inertia_kg_m2 = 2e-6 "), "{text}");
}

#[test]
fn optional_keys_are_commented_out_with_their_default() {
    let text = commented_scenario("paper-baseline").unwrap();
    assert!(text.contains("# gain_kp = ..."), "{text}");
    assert!(text.contains("absent: J_red w_c"), "{text}");
    assert!(text.contains("# centre_distance_mm = ..."));
    assert!(text.contains(
        "# bore_diameter_mm = ...        # [mm] bore diameter; allowed >= 0 mm; absent: 0, no bore"
    ));
    // A table left out is shown with its keys.
    assert!(
        text.contains("# [materials.NAME]\n# youngs_modulus_gpa = ..."),
        "{text}"
    );
    // Keys of other kinds are not: a solid disc has no rim.
    assert!(!text.contains("rim_inner_diameter_mm"));
}

#[test]
fn a_derived_preset_marks_what_it_changes() {
    let text = commented_scenario("paper-optimized").unwrap();
    assert!(text.starts_with("# paper-optimized:"), "{text}");
    assert!(text.contains("base = \"paper-optimized\""));
    assert!(
        text.contains("# paper-optimized: was 8.0 in paper-baseline\nprofile_slope_um = 6.0"),
        "{text}"
    );
    assert!(text.contains("# paper-optimized: was \"constant\" in paper-baseline\n"));
    assert!(text.contains("# paper-optimized: not in paper-baseline\namplitude_nm = 0.2"));
    // The root's remarks stay where its values do.
    assert!(text.contains("paper-baseline: assumed"));
    assert!(text.contains("# Paper Table 1: PE tolerance 8 um"));
    // Unchanged values are not marked.
    assert!(!text.contains("was 18"));
    let baseline = commented_scenario("paper-baseline").unwrap();
    assert!(!baseline.contains("was "), "{baseline}");
}

#[test]
fn an_unknown_preset_lists_the_presets() {
    let err = commented_scenario("paper").unwrap_err();
    assert!(matches!(err, ScenarioError::UnknownPreset { .. }));
    assert!(
        err.to_string().contains("paper-baseline, paper-optimized"),
        "{err}"
    );
}
