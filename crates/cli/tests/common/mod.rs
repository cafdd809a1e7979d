//! Running the `spurdyn` binary from the CLI tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `spurdyn` with `args`.
pub fn spurdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spurdyn"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs `spurdyn` with `args`, which must succeed; its standard output.
pub fn ok(args: &[&str]) -> String {
    let o = spurdyn(args);
    assert!(o.status.success(), "{args:?} failed: {}", stderr(&o));
    stdout(&o)
}

/// A JSON file, parsed.
pub fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Its standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Its standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh, empty directory for one test (`group` and `name` keep parallel
/// tests and test files apart).
pub fn temp_dir(group: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spurdyn-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The names of the files and directories directly in `dir`, sorted.
pub fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `optimize` of the optimized design's sine load amplitude by its static
/// TE over three gear sets, verified on two: the problem the optimize tests
/// share (each adds its `--t-end` and `--out`).
pub const OPTIMIZE_AMPLITUDE: &[&str] = &[
    "optimize",
    "--static",
    "--scenario",
    "paper-optimized",
    "--vary",
    "load.torque.amplitude_nm=0:0.4",
    "--seeds",
    "1:3",
    "--verify-seeds",
    "11:12",
    "--quiet",
];

/// `compare` of the two presets' static TE (each test adds its seeds and
/// `--out`).
pub const COMPARE_PRESETS: &[&str] = &[
    "compare",
    "--scenario",
    "paper-baseline",
    "--scenario",
    "paper-optimized",
    "--static-a",
    "--static-b",
    "--quiet",
];

/// The parts, in order, as one owned argument list.
pub fn args(parts: &[&[&str]]) -> Vec<String> {
    parts
        .iter()
        .flat_map(|p| p.iter().map(|s| s.to_string()))
        .collect()
}

/// A study's two static units, the drive with all its errors and with
/// almost none (a perfect drive's static TE is zero, so "on" is higher by
/// construction), the figure of both and the claim `true` that errors
/// raise it: what the study tests build their own claims beside.
pub const ERRORS_ON_OFF: &str = r#"
[[case]]
id = "errors-on"
label = "all errors"
static = true
[[case]]
id = "errors-off"
label = "no errors"
static = true
set = ["pair1.profile_error_scale=0.01", "pair1.index_error_scale=0.01", "pair2.profile_error_scale=0.01", "pair2.index_error_scale=0.01"]
[[figure]]
id = "f1"
name = "on-off"
title = "errors on and off"
kind = "time"
units = ["errors-off", "errors-on"]
[[claim]]
id = "true"
statement = "errors raise the static TE"
figure = "f1"
reason = "by construction"
[[claim.test]]
kind = "paired"
a = "errors-off"
b = "errors-on"
metric = "lte_pp_rad"
expect = "higher"
"#;
