//! `spurdyn init` and `spurdyn scenarios` as a user runs them.

mod common;

use common::{spurdyn, stderr, stdout};

use std::path::PathBuf;

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spurdyn-init-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn params_json(scenario: &str) -> serde_json::Value {
    let out = spurdyn(&["params", "--scenario", scenario, "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_str(&stdout(&out)).unwrap()
}

#[test]
fn init_output_runs_as_its_preset() {
    for preset in ["paper-baseline", "paper-optimized"] {
        let out = spurdyn(&["init", "--preset", preset]);
        assert!(out.status.success(), "{}", stderr(&out));
        let path = temp_file(&format!("{preset}.toml"), &stdout(&out));
        assert_eq!(
            params_json(path.to_str().unwrap()),
            params_json(preset),
            "{preset}"
        );
    }
}

#[test]
fn init_defaults_to_the_baseline_and_states_units() {
    let out = spurdyn(&["init"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(
        text,
        stdout(&spurdyn(&["init", "--preset", "paper-baseline"]))
    );
    assert!(text.starts_with("# paper-baseline:"), "{text}");
    for expected in ["[mm]", "[um]", "[deg]", "[rev/s]", "# gain_kp = ..."] {
        assert!(text.contains(expected), "no {expected} in\n{text}");
    }
}

#[test]
fn an_unknown_preset_names_the_option_and_the_presets() {
    let out = spurdyn(&["init", "--preset", "paper-basline"]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("--preset paper-basline") && err.contains("paper-baseline, paper-optimized"),
        "{err}"
    );
    assert!(stdout(&out).is_empty());
}

#[test]
fn scenarios_lists_the_presets_with_their_descriptions() {
    let out = spurdyn(&["scenarios"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let line = |name: &str| {
        text.lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("no {name} in\n{text}"))
            .to_string()
    };
    assert!(line("paper-baseline ").contains("Table 1"), "{text}");
    assert!(line("paper-optimized ").contains("Table 2"), "{text}");
}
