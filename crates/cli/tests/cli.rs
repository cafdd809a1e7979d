//! The `spurdyn` binary as a user runs it: outputs, exit codes, messages.

mod common;

use common::{listing, ok, spurdyn, stderr, stdout};

use std::io::Write;
use std::path::Path;

fn scenario_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("spurdyn-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    path
}

#[test]
fn geometry_json_has_the_paper_pairs() {
    let out = spurdyn(&["geometry", "--scenario", "paper-baseline", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let eps: Vec<f64> = v["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["contact_ratio"].as_f64().unwrap())
        .collect();
    assert!(
        (eps[0] - 1.6851).abs() < 1e-4 && (eps[1] - 1.7355).abs() < 1e-4,
        "{eps:?}"
    );
    assert_eq!(v["pairs"][1]["wheel"]["teeth"], 360);
    assert!(v["pairs"][0]["pinion"]["base_radius_m"].as_f64().unwrap() > 2.1e-3);
    let gears = v["gears"].as_array().unwrap();
    assert_eq!(gears.len(), 4);
    assert!(gears[0]["body"]["mass_kg"].as_f64().unwrap() > 3.7e-4);
    assert!(gears[3]["body"]["inertia_kg_m2"].as_f64().unwrap() > 2e-3);
}

/// The stiffness summary names every foundation argument that lies outside the
/// chosen fit's range (sainsot: h_fi in [1.4, 7], theta_f >= 0.012 rad; fe, the
/// default: h_fi in [1.25, 12], theta_f in [0.0083, 0.168] rad), and no other:
/// h_fi from the geometry report's root and holding radii, theta_f the
/// rack-generated root half-angle (pi/2 + 2 (1.25 - 0.38) tan a + 2 0.38 / cos a) / z.
#[test]
fn stiffness_summary_reports_each_foundation_argument_outside_its_fit() {
    let alpha = 20f64.to_radians();
    let theta_z = std::f64::consts::FRAC_PI_2 + 2.0 * 0.87 * alpha.tan() + 0.76 / alpha.cos();
    // As built (pinion 1 at h_fi 1.29, wheel 4 at 8.94 and theta_f 0.0084), and
    // with every body bored to half its root radius (h_fi 2) and to 0.9 of it
    // (h_fi 1.11, below both fits).
    let bored = |fraction: f64| -> Vec<String> {
        [1.9375, 10.9375, 3.875, 89.375]
            .iter()
            .enumerate()
            .map(|(g, root_radius_mm)| {
                let bore_mm = 2.0 * fraction * root_radius_mm;
                format!("gear{}.body.bore_diameter_mm={bore_mm}", g + 1)
            })
            .collect()
    };
    type Range = std::ops::RangeInclusive<f64>;
    let fits: [(&str, Range, Range, usize); 2] = [
        ("sainsot", 1.4..=7.0, 0.012..=f64::INFINITY, 3 + 1 + 5),
        ("fe", 1.25..=12.0, 0.0083..=0.168, 4),
    ];
    for (fit, h_range, theta_range, expected) in fits {
        let mut flagged = 0;
        for bodies in [vec![], bored(0.5), bored(0.9)] {
            let mut sets = bodies;
            sets.push(format!("mesh.foundation={fit}"));
            let set_args: Vec<&str> = sets.iter().flat_map(|s| ["--set", s.as_str()]).collect();
            let geometry: serde_json::Value =
                serde_json::from_str(&ok(&[&["geometry", "--json"], &set_args[..]].concat()))
                    .unwrap();
            for pair in [1usize, 2] {
                let number = pair.to_string();
                let args = [&["stiffness", "--json", "--pair", &number], &set_args[..]].concat();
                let report: serde_json::Value = serde_json::from_str(&ok(&args)).unwrap();
                let notes = report["summary"]["foundation_notes"].as_array().unwrap();
                let p = &geometry["pairs"][pair - 1];
                let before = flagged;
                for (role, number) in [("pinion", "pinion_gear"), ("wheel", "wheel_gear")] {
                    let gear = &p[role];
                    let index = p[number].as_u64().unwrap() as usize - 1;
                    let h = gear["root_radius_m"].as_f64().unwrap()
                        / geometry["gears"][index]["foundation_inner_radius_m"]
                            .as_f64()
                            .unwrap();
                    let theta = theta_z / gear["teeth"].as_f64().unwrap();
                    let said = |what: &str| {
                        notes.iter().any(|n| {
                            let n = n.as_str().unwrap();
                            n.starts_with(&format!("{role}: {what}"))
                        })
                    };
                    let h_out = !h_range.contains(&h);
                    let theta_out = !theta_range.contains(&theta);
                    let at = format!("{fit}, pair {pair} {role}");
                    assert_eq!(said("h_fi"), h_out, "{at}: h_fi {h} {notes:?}");
                    assert_eq!(
                        said("theta_f"),
                        theta_out,
                        "{at}: theta_f {theta} {notes:?}"
                    );
                    flagged += usize::from(h_out) + usize::from(theta_out);
                }
                // Nothing else is reported.
                assert_eq!(
                    notes.len(),
                    flagged - before,
                    "{fit}, pair {pair}: {notes:?}"
                );
            }
        }
        // sainsot: as built pinion 1 and wheel 4 in h_fi and wheel 4 in
        // theta_f, half-bored wheel 4 in theta_f, 0.9-bored all four in h_fi
        // and wheel 4 in theta_f; fe: only the 0.9-bored bodies, in h_fi.
        assert_eq!(flagged, expected, "{fit}");
    }
}

#[test]
fn geometry_text_is_readable() {
    let out = spurdyn(&["geometry"]);
    assert!(out.status.success());
    let text = stdout(&out);
    assert!(
        text.contains("contact ratio") && text.contains("1.685083"),
        "{text}"
    );
}

#[test]
fn a_bad_key_in_a_file_is_named_and_fails() {
    let path = scenario_file("bad-key.toml", "[pair1]\nface_widht_mm = 4.0\n");
    let out = spurdyn(&["geometry", "--scenario", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("face_widht_mm") && err.contains("bad-key.toml"),
        "{err}"
    );
}

#[test]
fn a_bad_value_names_key_and_range() {
    let path = scenario_file("bad-value.toml", "[gear2]\nteeth = 3\n");
    let out = spurdyn(&["geometry", "--scenario", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("gear2.teeth") && err.contains("5 to 10000"),
        "{err}"
    );
    let out = spurdyn(&["geometry", "--set", "pair1.face_width_mm=-1"]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("pair1.face_width_mm"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_scenario_file_overrides_its_base() {
    let path = scenario_file(
        "wide.toml",
        "description = \"wider pair 1\"\n[pair1]\nface_width_mm = 6.0\n",
    );
    let out = spurdyn(&["geometry", "--scenario", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["pairs"][0]["design"]["face_width_m"], 0.006);
    assert_eq!(v["description"], "wider pair 1");
}

#[test]
fn tolerance_in_scope_and_out() {
    // ISO 1328-1:2013, m 2, d 50, class 6: fpT = (0.05 + 0.8 + 5) sqrt 2 = 8.27 -> 8.5.
    let out = spurdyn(&[
        "tolerance",
        "--module",
        "2",
        "--diameter",
        "50",
        "--grade",
        "6",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["single_pitch_um"], 8.5);
    assert_eq!(v["extrapolated"].as_array().unwrap().len(), 0);
    // Gear 1 of the paper is below the standard's module range.
    let out = spurdyn(&[
        "tolerance",
        "--module",
        "0.25",
        "--diameter",
        "4.5",
        "--grade",
        "6",
    ]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("module"), "{}", stderr(&out));
    let out = spurdyn(&[
        "tolerance",
        "--module",
        "0.25",
        "--diameter",
        "4.5",
        "--grade",
        "6",
        "--extrapolate",
    ]);
    assert!(out.status.success());
    assert!(stdout(&out).contains("EXTRAPOLATED"));
    let out = spurdyn(&[
        "tolerance",
        "--module",
        "1",
        "--diameter",
        "50",
        "--grade",
        "6",
        "--edition",
        "1990",
    ]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("2013") && stderr(&out).contains("1995"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn unknown_preset_lists_the_presets() {
    let out = spurdyn(&["geometry", "--scenario", "paper"]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("paper-baseline"), "{}", stderr(&out));
}

#[test]
fn stiffness_summary_json_and_files() {
    let dir = std::env::temp_dir().join(format!("spurdyn-cli-stiffness-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png, svg) = (dir.join("k.csv"), dir.join("k.png"), dir.join("k.svg"));
    let out = spurdyn(&[
        "stiffness",
        "--scenario",
        "paper-baseline",
        "--pair",
        "2",
        "--samples",
        "50",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("mean / ISO"));
    let table = std::fs::read_to_string(&csv).unwrap();
    assert!(table.starts_with("mesh_position_m,pinion_angle_rad,stiffness_n_per_m,damping_n_s_per_m,slot0_n_per_m,slot1_n_per_m\n"));
    assert_eq!(table.lines().count(), 51);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");

    let out = spurdyn(&[
        "stiffness",
        "--pair",
        "1",
        "--model",
        "iso6336",
        "--json",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let s = &v["summary"];
    assert_eq!(s["model"], "iso6336");
    for key in [
        "min_stiffness_n_per_m",
        "max_stiffness_n_per_m",
        "mean_stiffness_n_per_m",
        "iso_mesh_n_per_m",
        "mean_over_iso_mesh",
    ] {
        assert!(s[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // The rectangular wave: double contact is twice single contact.
    let (max, min) = (
        s["max_stiffness_n_per_m"].as_f64().unwrap(),
        s["min_stiffness_n_per_m"].as_f64().unwrap(),
    );
    assert!((max / min - 2.0).abs() < 1e-9);
    assert_eq!(v["samples"].as_array().unwrap().len(), 400);
}

#[test]
fn stiffness_rejects_bad_arguments_with_their_names() {
    let out = spurdyn(&["stiffness", "--pair", "3"]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("--pair"), "{}", stderr(&out));
    let out = spurdyn(&["stiffness", "--pair", "1", "--plot", "/tmp/k.gif"]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("--plot") && stderr(&out).contains(".png"),
        "{}",
        stderr(&out)
    );
    let out = spurdyn(&[
        "stiffness",
        "--pair",
        "1",
        "--set",
        "mesh.entry_smoothing=0.3",
    ]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("mesh.entry_smoothing"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn simulate_and_static_write_the_same_layout() {
    let dir = std::env::temp_dir().join(format!("spurdyn-cli-sim-{}", std::process::id()));
    for (command, extra) in [
        ("simulate", vec!["--integrator", "reference"]),
        ("static", vec![]),
    ] {
        let out_dir = dir.join(command);
        let mut args = vec![
            command,
            "--scenario",
            "paper-baseline",
            "--t-end",
            "0.3",
            "--set",
            "run.settle_s=0.1",
            "--out",
            out_dir.to_str().unwrap(),
        ];
        args.extend(extra.iter().copied());
        let out = spurdyn(&args);
        assert!(out.status.success(), "{command}: {}", stderr(&out));
        let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        assert_eq!(
            header,
            "t_s,theta0_rad,theta5_rad,omega0_rad_s,omega5_rad_s,lte_rad,te1_m,te2_m,f1_n,f2_n,k1_n_per_m,k2_n_per_m,e1_m,e2_m,contact1,contact2,m0_nm,m5_nm,binding1_n,binding2_n,interference1_m,interference2_m"
        );
        assert_eq!(
            csv.lines().count(),
            1 + 301,
            "{command}: 0.3 s at 1 kHz plus t = 0"
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
                .unwrap();
        for key in ["lte_pp_rad", "lte_pp_arcsec", "lte_rms_rad"] {
            assert!(v[key].as_f64().unwrap() > 0.0, "{command} {key}");
        }
        assert_eq!(v["window_s"][0], 0.1);
        assert!(
            v["characteristic_frequencies_hz"]["f_mesh1"]
                .as_f64()
                .unwrap()
                > 17.0
        );
        assert!(
            v["peaks"]
                .as_array()
                .unwrap()
                .iter()
                .any(|p| p["name"] == "f_mesh1")
        );
        assert_eq!(v["max_abs_mesh_force_n"].as_array().unwrap().len(), 2);
        if command == "simulate" {
            for key in ["steps", "rhs_evals", "wall_time_s"] {
                assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
            }
            assert_eq!(v["integrator"], extra[1]);
            assert_eq!(v["contact_changes"].as_array().unwrap().len(), 2);
        }
    }
}

#[test]
fn summary_has_every_window_metric_for_both_presets() {
    let dir = std::env::temp_dir().join(format!("spurdyn-cli-metrics-{}", std::process::id()));
    let named = [
        "f_in", "f_mid", "2f_mid", "f_out", "f_mesh1", "2f_mesh1", "3f_mesh1", "f_mesh2",
        "2f_mesh2", "3f_mesh2",
    ];
    for preset in ["paper-baseline", "paper-optimized"] {
        let out_dir = dir.join(preset);
        let out = spurdyn(&[
            "simulate",
            "--scenario",
            preset,
            "--integrator",
            "fast",
            "--t-end",
            "1.5",
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{preset}: {}", stderr(&out));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
                .unwrap();
        let number = |key: &str| {
            let x = v[key]
                .as_f64()
                .unwrap_or_else(|| panic!("{preset}: {key} missing or not a number"));
            assert!(x.is_finite(), "{preset}: {key} = {x}");
            x
        };
        for key in [
            "lte_mean_rad",
            "lte_fluctuations",
            "fluctuation_prominence_arcsec",
            "window_output_revolutions",
            "pair1_drive_flank",
            "pair1_separated",
            "pair1_back_flank",
            "pair1_both_flanks",
            "pair1_contact_changes_per_s",
            "pair2_drive_flank",
            "pair2_separated",
            "pair2_back_flank",
            "pair2_both_flanks",
            "pair2_contact_changes_per_s",
        ] {
            number(key);
        }
        assert_eq!(number("fluctuation_prominence_arcsec"), 2.0);
        // The LTE rattles by more than the 2 arcsec threshold.
        assert!(number("lte_fluctuations") >= 1.0, "{preset}");
        // Window [1, 1.5] s at 1 rev/s through i = 100.
        assert!((number("window_output_revolutions") - 0.5 / 100.0).abs() < 1e-4);
        for pair in ["pair1", "pair2"] {
            let shares: f64 = ["drive_flank", "separated", "back_flank", "both_flanks"]
                .iter()
                .map(|s| number(&format!("{pair}_{s}")))
                .sum();
            assert!((shares - 1.0).abs() < 1e-12, "{preset} {pair}: {shares}");
        }
        // The sampled changes in the 0.5 s window cannot exceed the
        // integrator's exact count over the whole run.
        for (i, pair) in ["pair1", "pair2"].iter().enumerate() {
            let sampled = number(&format!("{pair}_contact_changes_per_s")) * 0.5;
            let exact = v["contact_changes"][i].as_f64().unwrap();
            assert!(sampled <= exact, "{preset} {pair}: {sampled} > {exact}");
        }
        let peaks = v["peaks"].as_array().unwrap();
        let names: Vec<&str> = peaks.iter().map(|p| p["name"].as_str().unwrap()).collect();
        assert_eq!(names, named, "{preset}");
        for p in peaks {
            assert!(
                p["amplitude_rad"].as_f64().unwrap().is_finite(),
                "{preset} {p}"
            );
        }
        // A 0.5 s window's two bins are 4 Hz: the shaft rates and f_mesh2
        // (3.6 Hz) are unresolved, 2f_mesh2 (7.2 Hz) is 3.6 Hz from f_mesh2,
        // 3f_mesh2 (10.8 Hz) 3.6 Hz from 2f_mesh2, the pair 1 orders resolved.
        let unresolved: Vec<&str> = v["unresolved_frequencies"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        assert_eq!(
            unresolved,
            [
                "f_in", "f_mid", "2f_mid", "f_out", "f_mesh2", "2f_mesh2", "3f_mesh2"
            ],
            "{preset}"
        );
    }
}

#[test]
fn modes_and_params_report_the_resolved_drive() {
    let out = spurdyn(&["modes", "--scenario", "paper-baseline", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let modes: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let modes = modes.as_array().unwrap();
    assert_eq!(modes.len(), 14);
    // The servo holds the motor: the slowest mode is the load on its shaft, a few Hz.
    let first = modes[0]["frequency_hz"].as_f64().unwrap();
    assert!(
        first > 0.5 && first < 5.0 && modes[0]["dominant"] == "theta5",
        "{}",
        modes[0]
    );
    let out = spurdyn(&["params", "--scenario", "paper-optimized", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let p: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(p["ratios"][2], 100.0);
    assert_eq!(p["load"]["kind"], "sine");
    assert!(
        p["geometry"]["gears"][3]["phases"]["profile_rad"]
            .as_f64()
            .is_some()
    );
    assert!(p["meshes"][0]["mean_stiffness_n_per_m"].as_f64().unwrap() > 1e7);
}

/// `--write data` leaves the figures out, `--write summary` the time series
/// too; a sweep's cases write what the sweep's `--write` says, and the
/// summary is the same whatever else is written.
#[test]
fn write_selects_the_files_of_a_run() {
    let root = std::env::temp_dir().join(format!("spurdyn-write-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut summaries = Vec::new();
    for (what, expected) in [
        ("summary", vec!["summary.json"]),
        ("data", vec!["summary.json", "timeseries.csv"]),
        (
            "all",
            vec![
                "lte.png",
                "mesh.png",
                "spectrum.png",
                "summary.json",
                "timeseries.csv",
            ],
        ),
    ] {
        let dir = root.join(what);
        let out = spurdyn(&[
            "static",
            "--t-end",
            "1.2",
            "--write",
            what,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(listing(&dir), expected, "--write {what}");
        summaries.push(std::fs::read_to_string(dir.join("summary.json")).unwrap());
    }
    assert!(summaries.windows(2).all(|w| w[0] == w[1]));
    let sweep = root.join("sweep");
    let out = spurdyn(&[
        "sweep",
        "--static",
        "--t-end",
        "1.2",
        "--param",
        "pair2.normal_backlash_um",
        "--values",
        "10,20",
        "--write",
        "summary",
        "--quiet",
        "--out",
        sweep.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    for case in ["case-0000", "case-0001"] {
        assert_eq!(listing(&sweep.join("cases").join(case)), ["summary.json"]);
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// The messages issue 17 found misleading: each names what the user gave
/// and the range or the fix, and nothing panics.
#[test]
fn hostile_inputs_get_clear_errors() {
    let dir = common::temp_dir("hostile", "cases");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let shadow = dir.join("paper-baseline");
    std::fs::write(&shadow, "not a scenario").unwrap();
    let cases: [(&[&str], &str); 9] = [
        (
            &[
                "static",
                "--t-end",
                "1.2",
                "--set",
                "load.torque.torque_nm=1e300",
            ],
            "load.torque: the load's peak torque, 1e300 N m at the load, is beyond",
        ),
        (
            &[
                "static",
                "--t-end",
                "1.2",
                "--set",
                "load.torque.torque_nm=1e50",
            ],
            "load.torque: the load's peak torque, 1e50 N m at the load, is beyond",
        ),
        (
            // Ran past 60 s for 1.2 s simulated before the bound.
            &[
                "simulate",
                "--t-end",
                "1.2",
                "--set",
                "load.torque.torque_nm=1e6",
            ],
            "load.torque: the load's peak torque, 1e6 N m at the load, is beyond",
        ),
        (
            &[
                "simulate",
                "--set",
                "load.torque={kind=\"sine\",mean_nm=0.05,amplitude_nm=1e9,frequency_cycles_per_rad=0.1}",
            ],
            "load.torque: the load's peak torque",
        ),
        (
            &[
                "simulate",
                "--integrator",
                "fast",
                "--set",
                "drive={kind=\"torque\",torque_nm=1e12}",
            ],
            "drive: the motor's peak torque times the ratio",
        ),
        (
            &["simulate", "--t-end", "-1"],
            "--t-end -1: run.t_end_s = -1 is out of range: allowed > 0",
        ),
        (
            &["simulate", "--t-end", "nan"],
            "--t-end NaN: run.t_end_s = NaN is out of range",
        ),
        (
            &["simulate", "--t-end", "0.5"],
            "run.settle_s: the settling time 1 s must be less than run.t_end_s = 0.5 s",
        ),
        (
            &["simulate", "--scenario", dir.to_str().unwrap()],
            "is a directory: give a scenario TOML file or a preset name",
        ),
    ];
    for (args, expected) in cases {
        let mut args = args.to_vec();
        args.extend(["--out", out]);
        // With backtraces asked for: a panic would print one.
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_spurdyn"))
            .args(&args)
            .env("RUST_BACKTRACE", "1")
            .output()
            .unwrap();
        let message = stderr(&run);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {message}");
        assert!(message.contains(expected), "{args:?}: {message}");
        assert!(
            !message.contains("panicked") && !message.contains("backtrace"),
            "{message}"
        );
        assert!(!Path::new(out).exists(), "{args:?} left {out}");
    }
    // A file named like a preset does not replace it: the preset is used
    // (the file would be ./paper-baseline).
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_spurdyn"))
        .current_dir(&dir)
        .args(["params", "--scenario", "paper-baseline"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", stderr(&run));
}
