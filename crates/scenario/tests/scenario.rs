//! The scenario format: presets, merging, overrides and the errors users see.

use spurdyn_geometry::iso1328::{Edition, ToleranceQuery, tolerances};
use spurdyn_scenario::format::{ErrorSpec, LoadTorqueSpec};
use spurdyn_scenario::{Edit, Scenario, ScenarioError, Value};

fn file(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(text, "test.toml", &[])
}

#[test]
fn paper_baseline_carries_table_1() {
    let s = Scenario::preset("paper-baseline").unwrap();
    let g = s.geometry().unwrap();
    let teeth: Vec<u32> = g
        .pairs
        .iter()
        .flat_map(|p| [p.pinion.teeth, p.wheel.teeth])
        .collect();
    assert_eq!(teeth, [18, 90, 18, 360]);
    assert!((g.pairs[0].design.module - 0.25e-3).abs() < 1e-18);
    assert!((g.pairs[1].design.module - 0.5e-3).abs() < 1e-18);
    // Index amplitudes 16, 20, 16, 32 um; PE 8, 8, 8, 6 um.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b;
    for (gear, (ie, pe)) in
        g.gears
            .iter()
            .zip([(16e-6, 8e-6), (20e-6, 8e-6), (16e-6, 8e-6), (32e-6, 6e-6)])
    {
        assert!(close(gear.errors.index.harmonics[0].amplitude, ie));
        assert!(close(gear.errors.profile.slope, pe) && close(gear.errors.profile.form, pe));
    }
    assert!(close(g.normal_backlash[0], 10e-6) && close(g.normal_backlash[1], 20e-6));
    assert_eq!(g.gears[0].material.youngs_modulus, 193e9);
    assert_eq!(g.gears[1].material.youngs_modulus, 113.8e9);
    assert!(matches!(s.load.torque, LoadTorqueSpec::Constant { torque_nm } if torque_nm == 0.05));
}

#[test]
fn paper_optimized_changes_only_pair_2_errors_and_the_load() {
    let base = Scenario::preset("paper-baseline").unwrap();
    let opt = Scenario::preset("paper-optimized").unwrap();
    let g = opt.geometry().unwrap();
    assert_eq!(g.gears[2].errors.index.harmonics[0].amplitude, 11e-6);
    assert_eq!(g.gears[3].errors.index.harmonics[0].amplitude, 22e-6);
    assert_eq!(g.gears[2].errors.profile.slope, 6e-6);
    assert_eq!(g.gears[3].errors.profile.form, 4e-6);
    assert_eq!(
        (&opt.gear1, &opt.gear2, &opt.pair1, &opt.pair2),
        (&base.gear1, &base.gear2, &base.pair1, &base.pair2)
    );
    match opt.load.torque {
        LoadTorqueSpec::Sine {
            mean_nm,
            amplitude_nm,
            frequency_cycles_per_rad,
            ..
        } => {
            assert_eq!((mean_nm, amplitude_nm), (0.05, 0.2));
            assert!((frequency_cycles_per_rad - 1.0 / std::f64::consts::TAU).abs() < 1e-17);
        }
        ref other => panic!("expected a sine load, got {other:?}"),
    }
    // Same seed, same gears: the phases of gears 1, 2 are those of the baseline.
    let b = base.geometry().unwrap();
    assert_eq!(g.gears[0].phases, b.gears[0].phases);
}

#[test]
fn a_file_overrides_its_base_key_by_key() {
    let s = file("[pair1]\nface_width_mm = 4.0\n[gear2]\nteeth = 91\n").unwrap();
    assert_eq!(s.pair1.face_width_mm, 4.0);
    assert_eq!(s.pair1.module_mm, 0.25);
    assert_eq!(s.gear2.teeth, 91);
    assert_eq!(s.gear2.material, "ti6al4v");
}

#[test]
fn a_different_kind_replaces_the_table() {
    let s = file("[load.torque]\nkind = \"linear\"\nmean_nm = 0.1\n").unwrap();
    assert_eq!(s.load.torque, LoadTorqueSpec::Linear { mean_nm: 0.1 });
    // The same kind merges: only the amplitude changes.
    let s = Scenario::from_toml(
        "base = \"paper-optimized\"\n[load.torque]\namplitude_nm = 0.3\n",
        "t",
        &[],
    )
    .unwrap();
    assert!(
        matches!(s.load.torque, LoadTorqueSpec::Sine { amplitude_nm, mean_nm, .. } if amplitude_nm == 0.3 && mean_nm == 0.05)
    );
}

fn key_of(result: Result<Scenario, ScenarioError>) -> String {
    match result.as_ref().map_err(ScenarioError::unlocated) {
        Err(
            ScenarioError::Key { key, .. }
            | ScenarioError::Range { key, .. }
            | ScenarioError::Design { key, .. },
        ) => key.clone(),
        other => panic!("expected an error naming a key, got {other:?}"),
    }
}

#[test]
fn unknown_keys_are_named() {
    let err = file("[pair1]\nface_widht_mm = 4.0\n").unwrap_err();
    assert!(err.to_string().contains("face_widht_mm"), "{err}");
    assert!(err.to_string().contains("pair1"), "{err}");
    let err = file("colour = \"red\"\n").unwrap_err();
    assert!(err.to_string().contains("colour"), "{err}");
    // Switching kind starts the table afresh: the new kind's keys must be given.
    let err = file("[gear1.errors]\nkind = \"iso1328\"\n").unwrap_err();
    assert!(
        err.to_string().contains("gear1.errors") && err.to_string().contains("grade"),
        "{err}"
    );
}

#[test]
fn values_out_of_range_name_key_and_range() {
    assert_eq!(key_of(file("[gear3]\nteeth = 4\n")), "gear3.teeth");
    assert_eq!(
        key_of(file("[pair2]\nface_width_mm = -5.0\n")),
        "pair2.face_width_mm"
    );
    assert_eq!(
        key_of(file("[pair1]\nmodule_mm = nan\n")),
        "pair1.module_mm"
    );
    assert_eq!(
        key_of(file("[mesh]\ndamping_ratio = 1.5\n")),
        "mesh.damping_ratio"
    );
    assert_eq!(key_of(file("[run]\nsettle_s = 20.0\n")), "run.settle_s");
    let err = file("[pair1]\npressure_angle_deg = 50.0\n").unwrap_err();
    assert!(err.to_string().contains("10 to 35 deg"), "{err}");
    // Wrong types are named too.
    assert_eq!(key_of(file("[gear1]\nteeth = \"many\"\n")), "gear1.teeth");
}

#[test]
fn designs_that_cannot_run_name_the_pair() {
    // Values each in range, but together an interfering pair.
    let s = file("[gear1]\nteeth = 9\n").unwrap();
    let err = s.geometry().unwrap_err();
    assert!(
        matches!(err.unlocated(), ScenarioError::Design { key, .. } if key == "pair1"),
        "{err}"
    );
    let s = file("[gear2]\nmaterial = \"unobtainium\"\n").unwrap();
    assert!(
        s.geometry()
            .unwrap_err()
            .to_string()
            .contains("gear2.material")
    );
}

#[test]
fn set_overrides_apply_last_with_the_same_validation() {
    let sets = |v: &[&str]| {
        v.iter()
            .map(|s| Edit::parse(s).unwrap())
            .collect::<Vec<_>>()
    };
    let s = Scenario::load(
        "paper-baseline",
        &sets(&["pair1.face_width_mm=4.5", "mesh.stiffness_model=iso6336"]),
    )
    .unwrap();
    assert_eq!(s.pair1.face_width_mm, 4.5);
    assert_eq!(
        s.mesh.stiffness_model,
        spurdyn_scenario::format::StiffnessModel::Iso6336
    );
    assert_eq!(
        key_of(Scenario::load("paper-baseline", &sets(&["gear1.teeth=2"]))),
        "gear1.teeth"
    );
    assert!(Edit::parse("nokey").is_err());
    assert!(
        Scenario::load("paper-baseline", &sets(&["pair1.bogus=1"]))
            .unwrap_err()
            .to_string()
            .contains("bogus")
    );
}

#[test]
fn unknown_presets_and_files_are_reported() {
    let err = Scenario::load("paper-basline", &[]).unwrap_err();
    assert!(
        err.to_string().contains("paper-baseline, paper-optimized"),
        "{err}"
    );
    assert!(matches!(
        Scenario::load("/no/such/file.toml", &[]),
        Err(ScenarioError::Io { .. })
    ));
    assert!(matches!(
        file("[pair1\n"),
        Err(ScenarioError::Syntax { .. })
    ));
    assert!(file("base = \"nothing\"\n").is_err());
}

#[test]
fn iso1328_errors_take_the_standard_amplitudes() {
    let text = "[gear4]\nerrors = { kind = \"iso1328\", grade = 6, edition = \"1995\" }\n";
    let g = file(text).unwrap().geometry().unwrap();
    let direct = tolerances(&ToleranceQuery {
        module_mm: 0.5,
        diameter_mm: 180.0,
        grade: 6,
        edition: Edition::Iso1995,
        extrapolate: false,
    })
    .unwrap();
    let gear4 = &g.gears[3];
    assert_eq!(
        gear4.errors.index.harmonics[0].amplitude,
        direct.cumulative_pitch_um * 1e-6
    );
    assert_eq!(gear4.errors.profile.slope, direct.profile_slope_um / 1e6);
    assert_eq!(gear4.errors.profile.form, direct.profile_form_um / 1e6);
    assert_eq!(gear4.tolerances.as_ref(), Some(&direct));
    // Module 0.25 mm is outside the standard: an error unless extrapolation is asked.
    let text = "[gear1]\nerrors = { kind = \"iso1328\", grade = 6 }\n";
    let err = file(text).unwrap().geometry().unwrap_err();
    assert!(
        matches!(err.unlocated(), ScenarioError::Design { key, .. } if key == "gear1.errors"),
        "{err}"
    );
    let text = "[gear1]\nerrors = { kind = \"iso1328\", grade = 6, extrapolate = true }\n";
    let g = file(text).unwrap().geometry().unwrap();
    assert!(
        !g.gears[0]
            .tolerances
            .as_ref()
            .unwrap()
            .extrapolated
            .is_empty()
    );
}

#[test]
fn measured_phases_override_the_seed_for_that_gear_only() {
    let text = "[gear2.errors]\nprofile_phase_deg = 90.0\nindex_phases_deg = [180.0]\n";
    let measured = file(text).unwrap().geometry().unwrap();
    let seeded = Scenario::preset("paper-baseline")
        .unwrap()
        .geometry()
        .unwrap();
    assert_eq!(measured.gears[1].phases.profile, 90f64.to_radians());
    assert_eq!(measured.gears[1].phases.index, vec![180f64.to_radians()]);
    for i in [0, 2, 3] {
        assert_eq!(measured.gears[i].phases, seeded.gears[i].phases);
    }
    assert!(matches!(
        file("[gear2.errors]\nindex_phases_deg = [1.0, 2.0]\n").map_err(|e| e.unlocated().clone()),
        Err(ScenarioError::Design { .. })
    ));
}

#[test]
fn the_seed_decides_the_phases() {
    let a = file("error_seed = 5\n").unwrap().geometry().unwrap();
    let b = file("error_seed = 5\n").unwrap().geometry().unwrap();
    let c = file("error_seed = 6\n").unwrap().geometry().unwrap();
    assert_eq!(a, b);
    assert_ne!(a.gears[0].phases, c.gears[0].phases);
    // Each gear draws its own phases.
    assert_ne!(a.gears[0].phases.profile, a.gears[2].phases.profile);
}

#[test]
fn user_materials_are_used_by_name() {
    let text = "[materials.bronze]\nyoungs_modulus_gpa = 110.0\npoisson_ratio = 0.34\ndensity_kg_m3 = 8800.0\n[gear2]\nmaterial = \"bronze\"\n";
    let g = file(text).unwrap().geometry().unwrap();
    assert_eq!(g.gears[1].material.youngs_modulus, 110e9);
    assert_eq!(
        key_of(file(
            "[materials.x]\nyoungs_modulus_gpa = 1.0\npoisson_ratio = 0.7\ndensity_kg_m3 = 1.0\n"
        )),
        "materials.x.poisson_ratio"
    );
}

#[test]
fn every_error_spec_round_trips_through_toml() {
    let s = Scenario::preset("paper-optimized").unwrap();
    let text = toml::to_string(&s).unwrap();
    let again = Scenario::from_toml(&text, "round-trip", &[]).unwrap();
    assert_eq!(s, again);
    assert!(matches!(s.gear1.errors, ErrorSpec::Explicit { .. }));
}

#[test]
fn pair_stiffness_follows_the_scenario_model() {
    use spurdyn_scenario::format::StiffnessModel;
    let s = Scenario::preset("paper-baseline").unwrap();
    let drive = s.geometry().unwrap();
    let pem = s.pair_stiffness(&drive, 1).unwrap();
    assert_eq!(pem.mesh.model, StiffnessModel::Pem);
    // A solid gear is held at its shaft's radius: gear 3 on the 4 mm mid shaft,
    // h_fi = 3.875 / 2 = 1.94, inside both fits; gear 1 (root 1.94 mm on a
    // 1.5 mm radius shaft, h_fi 1.29) inside the default fe fit, below
    // Sainsot's and clamped there, with a report.
    assert!((pem.pem.pinion.foundation.h_fi - 3.875 / 2.0).abs() < 1e-12);
    let pair1 = s.pair_stiffness(&drive, 0).unwrap();
    assert!((pair1.pem.pinion.foundation.h_fi - 1.9375 / 1.5).abs() < 1e-12);
    assert!(pair1.pem.pinion.foundation.clamped.is_empty());
    let sainsot = Scenario::load("paper-baseline", &[Edit::new("mesh.foundation", "sainsot")])
        .unwrap()
        .pair_stiffness(&drive, 0)
        .unwrap();
    assert_eq!(sainsot.pem.pinion.foundation.h_fi, 1.4);
    assert!(!sainsot.pem.pinion.foundation.clamped.is_empty());

    let sets = |v: &str| vec![Edit::new("mesh.stiffness_model", v)];
    let constant = Scenario::load("paper-baseline", &sets("constant")).unwrap();
    let c = constant.pair_stiffness(&drive, 1).unwrap();
    assert_eq!(c.mesh.mean(), pem.mesh.mean());
    assert_eq!(c.mesh.at(0.1).total, pem.mesh.mean());
    let iso = Scenario::load("paper-baseline", &sets("iso6336")).unwrap();
    let i = iso.pair_stiffness(&drive, 1).unwrap();
    assert!(
        (i.mesh.mean() / (i.iso.mesh_n_per_m * (1.0 - 0.01 / drive.pairs[1].contact_ratio)) - 1.0)
            .abs()
            < 1e-12
    );
}

#[test]
fn runs_too_long_to_hold_are_refused_by_key() {
    let err = file("[run]\nt_end_s = 1e5\noutput_rate_hz = 1e4\n").unwrap_err();
    assert!(
        err.to_string().contains("run.output_rate_hz") && err.to_string().contains("1e8"),
        "{err}"
    );
    assert_eq!(key_of(file("[run]\nt_end_s = 1e7\n")), "run.t_end_s");
}

/// `pair2.grade` is the same as giving both its gears that grade one by one.
#[test]
fn a_pair_grade_is_both_gears_at_that_grade() {
    let pair = Scenario::load("paper-baseline", &[Edit::new("pair2.grade", 5)]).unwrap();
    let iso = Value::kind("iso1328", &[("grade", Value::Integer(5))]);
    let gears = Scenario::load(
        "paper-baseline",
        &[
            Edit::new("gear3.errors", iso.clone()),
            Edit::new("gear4.errors", iso),
        ],
    )
    .unwrap();
    let (a, b) = (pair.geometry().unwrap(), gears.geometry().unwrap());
    for g in 0..4 {
        assert_eq!(a.gears[g].errors, b.gears[g].errors, "gear {}", g + 1);
        assert_eq!(a.gears[g].tolerances, b.gears[g].tolerances);
    }
    let base = Scenario::preset("paper-baseline")
        .unwrap()
        .geometry()
        .unwrap();
    assert_ne!(a.gears[2].errors, base.gears[2].errors);
    assert_eq!(a.gears[0].errors, base.gears[0].errors);
}

/// The scales multiply both gears' amplitudes of their kind, nothing else.
#[test]
fn pair_error_scales_multiply_both_gears_amplitudes() {
    let scaled = Scenario::load(
        "paper-baseline",
        &[
            Edit::new("pair2.index_error_scale", 0.5),
            Edit::new("pair1.profile_error_scale", 1.5),
        ],
    )
    .unwrap()
    .geometry()
    .unwrap();
    let base = Scenario::preset("paper-baseline")
        .unwrap()
        .geometry()
        .unwrap();
    for g in 0..4 {
        let (s, b) = (&scaled.gears[g].errors, &base.gears[g].errors);
        let (pe, ie) = if g < 2 { (1.5, 1.0) } else { (1.0, 0.5) };
        assert_eq!(s.profile.slope, b.profile.slope * pe, "gear {}", g + 1);
        assert_eq!(s.profile.form, b.profile.form * pe);
        for (hs, hb) in s.index.harmonics.iter().zip(&b.index.harmonics) {
            assert!((hs.amplitude - hb.amplitude * ie).abs() <= 1e-21);
            assert_eq!(hs.phase, hb.phase);
        }
    }
}

/// A torque drive given no torque holds its speed against the load's mean:
/// the mean load over the total ratio.
#[test]
fn a_torque_drive_without_torque_balances_the_mean_load() {
    let drive = Value::kind("torque", &[("speed_rev_s", 1.0.into())]);
    let sine = Value::kind(
        "sine",
        &[
            ("mean_nm", 0.08.into()),
            ("amplitude_nm", 0.2.into()),
            ("frequency_cycles_per_rad", 0.1.into()),
        ],
    );
    let s = Scenario::load(
        "paper-baseline",
        &[Edit::new("drive", drive), Edit::new("load.torque", sine)],
    )
    .unwrap();
    let r = s.resolve().unwrap();
    let ratio = r.geometry.pairs[0].ratio * r.geometry.pairs[1].ratio;
    assert_eq!(ratio, 100.0);
    match r.drive {
        spurdyn_scenario::resolved::DriveLaw::Torque { torque, speed_hz } => {
            assert_eq!((torque, speed_hz), (0.08 / 100.0, 1.0));
        }
        other => panic!("{other:?}"),
    }
}

/// A phase locked to a gear without index harmonics is refused by name.
#[test]
fn a_phase_locked_to_no_harmonic_is_an_error() {
    let e = Scenario::load(
        "paper-optimized",
        &[
            Edit::new("gear2.errors.index_amplitudes_um", Value::Array(vec![])),
            Edit::new("load.torque.phase_reference", "gear2.index"),
        ],
    )
    .unwrap()
    .resolve()
    .unwrap_err();
    assert_eq!(e.key(), Some("load.torque.phase_reference"), "{e}");
    assert!(
        e.to_string().contains("gear2 has no index-error harmonic"),
        "{e}"
    );
}

/// A torque beyond the one that would push the teeth a module into each
/// other is refused, naming the law and the limit; the paper's loads are far
/// inside it.
#[test]
fn torques_beyond_the_mesh_model_are_refused() {
    let paper = Scenario::preset("paper-baseline").unwrap();
    let r = paper.resolve().unwrap();
    let stiffness = [0, 1].map(|i| paper.pair_stiffness(&r.geometry, i).unwrap().mesh);
    let limit = spurdyn_scenario::resolved::torque_limit(&r.geometry, &stiffness);
    assert!(limit.torque > 1000.0 * 0.25, "{limit:?}");
    for (key, value) in [
        ("load.torque.torque_nm", 1e300),
        ("load.torque.torque_nm", -1e50),
        ("load.torque.torque_nm", 1e6),
    ] {
        let e = Scenario::load("paper-baseline", &[Edit::new(key, value)])
            .unwrap()
            .resolve()
            .unwrap_err();
        assert_eq!(e.key(), Some("load.torque"), "{e}");
        assert!(e.to_string().contains("one module"), "{e}");
    }
    let drive = Value::kind("torque", &[("torque_nm", 1e12.into())]);
    let e = Scenario::load("paper-baseline", &[Edit::new("drive", drive)])
        .unwrap()
        .resolve()
        .unwrap_err();
    assert_eq!(e.key(), Some("drive"), "{e}");
    // Just inside is accepted.
    let inside = Edit::new("load.torque.torque_nm", 0.99 * limit.torque);
    assert!(
        Scenario::load("paper-baseline", &[inside])
            .unwrap()
            .resolve()
            .is_ok()
    );
}

#[test]
fn a_measured_back_flank_is_its_own_and_an_unmeasured_one_draws_its_own_phase() {
    // Gear 2 of the preset has explicit errors: give its back flank a slope,
    // a form and a phase of its own. Gear 1's back flank keeps its drive
    // flank's tolerances and draws its phase from the back-flank stream.
    let edits = [
        Edit::parse("gear2.errors.back_profile_slope_um=-3").unwrap(),
        Edit::parse("gear2.errors.back_profile_form_um=1.5").unwrap(),
        Edit::parse("gear2.errors.back_profile_phase_deg=90").unwrap(),
    ];
    let scenario = Scenario::load("paper-baseline", &edits).unwrap();
    let geometry = scenario.geometry().unwrap();
    let gear2 = &geometry.gears[1].errors;
    assert_eq!(gear2.back_profile.slope, -3e-6);
    assert_eq!(gear2.back_profile.form, 1.5e-6);
    assert_eq!(gear2.back_profile.phase, 90f64.to_radians());
    assert_ne!(gear2.back_profile.slope, gear2.profile.slope);
    let gear1 = &geometry.gears[0];
    assert_eq!(gear1.errors.back_profile.slope, gear1.errors.profile.slope);
    assert_eq!(gear1.errors.back_profile.form, gear1.errors.profile.form);
    let drawn = spurdyn_geometry::seeded_phases(scenario.error_seed, 1, 1);
    assert_eq!(gear1.phases.back_profile, drawn.back_profile);
    assert_eq!(gear1.phases.profile, drawn.profile);
    // The thinning splits the backlash evenly unless told otherwise, and a
    // share out of range is refused by name.
    assert_eq!(geometry.thinning[0].pinion, geometry.thinning[0].wheel);
    let bad = Scenario::load(
        "paper-baseline",
        &[Edit::parse("pair1.thinning_pinion_share=1.5").unwrap()],
    )
    .unwrap_err();
    assert!(
        bad.to_string().contains("pair1.thinning_pinion_share"),
        "{bad}"
    );
}
