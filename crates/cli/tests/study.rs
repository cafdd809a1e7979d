//! `spurdyn study`: the paper's quick study end to end, claims decided by
//! construction, and sharded + merged runs identical to one run.

mod common;

use std::path::Path;

use common::{json, ok, spurdyn, stderr, temp_dir};

/// Every file under `dir` (relative path and bytes), sorted.
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, out);
            } else if path.file_name().is_some_and(|n| n != ".lock") {
                let name = path.strip_prefix(root).unwrap().display().to_string();
                out.push((name, std::fs::read(&path).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

#[test]
fn the_quick_paper_study_writes_every_figure_and_a_claim_per_row() {
    let out = temp_dir("study", "quick");
    let o = out.to_str().unwrap();
    let text = ok(&["study", "paper", "--quick", "--out", o, "--quiet"]);
    assert!(text.contains("claims:"), "{text}");
    // The study file, as printed, lists what must be there.
    let printed = ok(&["study", "paper", "--print"]);
    let study: toml::Table = toml::from_str(&printed).unwrap();
    let figures = study["figure"].as_array().unwrap();
    for f in figures {
        let stem = format!(
            "{}-{}",
            f["id"].as_str().unwrap(),
            f["name"].as_str().unwrap()
        );
        for ext in ["png", "csv"] {
            let path = out.join("figures").join(format!("{stem}.{ext}"));
            let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            assert!(size > 100, "{} missing or empty", path.display());
        }
    }
    for id in [
        "fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13",
        "fig14", "fig15", "fig16", "fig17",
    ] {
        assert!(
            figures.iter().any(|f| f["id"].as_str() == Some(id)),
            "{id} is not in the study"
        );
    }
    // The claim table: a row per claim, with numbers and a verdict that
    // report.json holds too.
    let report = json(&out.join("report.json"));
    let claims = report["claims"].as_array().unwrap();
    assert_eq!(claims.len(), study["claim"].as_array().unwrap().len());
    let md = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    // A quick study says so, before any number.
    assert_eq!(report["quick"], true);
    let warning = md.find("A quick study (`--quick`): 4 gear sets, 3 s runs");
    assert!(
        warning.is_some_and(|w| md.find(" runs: ").is_some_and(|r| w < r)),
        "{md}"
    );
    assert!(md.contains("Its verdicts are indicative only"), "{md}");
    let table: Vec<&str> = md
        .lines()
        .skip_while(|l| !l.starts_with("| claim |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(table.len(), claims.len(), "{md}");
    let verdicts = ["reproduced", "not reproduced", "opposite", "not resolved"];
    for (row, claim) in table.iter().zip(claims) {
        let cells: Vec<&str> = row.split(" | ").collect();
        assert_eq!(
            cells[0].trim_start_matches("| "),
            claim["id"].as_str().unwrap()
        );
        let verdict = cells[3].trim_matches('*');
        assert!(verdicts.contains(&verdict), "{row}");
        let json_verdict = claim["verdict"].as_str().unwrap().replace('_', " ");
        assert_eq!(verdict, json_verdict, "{row}");
        // The numbers in the row are report.json's: each test's first
        // statistic, its mean of B as the report shows it (urad, 4 digits)
        // or its paired difference in per cent of A (one decimal).
        assert!(cells[2].chars().any(|c| c.is_ascii_digit()), "{row}");
        let numbers: Vec<f64> = cells[2]
            .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
            .filter_map(|w| w.parse::<f64>().ok())
            .collect();
        for test in claim["tests"].as_array().unwrap() {
            let stats = &test["outcome"]["Ok"]["statistics"][0];
            let f = |k: &str| stats[k].as_f64().unwrap();
            let metric = stats["what"].as_str().unwrap().split(' ').next().unwrap();
            let scale = if metric.ends_with("_rad") { 1e6 } else { 1.0 };
            let mean_b = f("mean_b") * scale;
            let diff_pct = 100.0 * f("diff") / f("mean_a").abs();
            let shown = numbers.iter().any(|v| {
                (v - mean_b).abs() <= 5e-4 * mean_b.abs() + 1e-9 || (v - diff_pct).abs() <= 0.051
            });
            assert!(
                shown,
                "neither {mean_b} nor {diff_pct} % ({metric}) in {row}"
            );
        }
    }
    // The optimizer's answers: a row per [[optimization]] showing what its
    // optimize.json holds, within the quick budget, verified on gear sets
    // the search never saw.
    for o in study["optimization"].as_array().unwrap() {
        let id = o["id"].as_str().unwrap();
        let result = json(&out.join("optimize").join(id).join("optimize.json"));
        assert!(result["evaluations"].as_i64() <= o["quick_budget"].as_integer());
        let verify = result["out_of_sample"]["seeds"].as_array().unwrap();
        assert_eq!(
            verify.len() as i64,
            o["quick_verify_seeds"].as_integer().unwrap()
        );
        assert!(verify.iter().all(|s| s.as_i64().unwrap() > 4));
        let row = md
            .lines()
            .find(|l| l.contains(&format!("[{id}](optimize/{id}/optimize.json)")))
            .unwrap_or_else(|| panic!("no row for {id} in {md}"));
        for sample in ["in_sample", "out_of_sample", "out_of_sample_reference"] {
            let change = result[sample]["change_pct"].as_f64().unwrap();
            assert!(
                row.contains(&format!("{change:+.1} %")),
                "{sample} {change} not in {row}"
            );
        }
    }
    // Every unit ran over the quick study's 4 seeds.
    assert_eq!(report["seeds"].as_array().unwrap().len(), 4);
    assert_eq!(report["failed"].as_array().unwrap().len(), 0);
}

/// A study of static units: the errors on against the errors off (a perfect
/// drive's static TE is zero, so "on" is higher by construction), and a
/// sweep over the mesh damping, which the static TE does not see (so which
/// value is lowest no number of seeds can tell).
fn constructed(out: &Path) -> String {
    let file = out.with_extension("toml");
    std::fs::write(
        &file,
        format!(
            r#"
title = "claims true and false by construction"
seeds = 3
t_end_s = 1.5
[quick]
seeds = 2
t_end_s = 1.5
{}
[[claim]]
id = "false"
statement = "errors raise the static TE by more than a million per cent"
figure = "f1"
reason = "by construction"
[[claim.test]]
kind = "paired"
a = "errors-off"
b = "errors-on"
metric = "lte_pp_rad"
expect = "higher"
margin_pct = 1e6
[[claim]]
id = "reversed"
statement = "errors lower the static TE"
figure = "f1"
reason = "by construction"
[[claim.test]]
kind = "paired"
a = "errors-off"
b = "errors-on"
metric = "lte_pp_rad"
expect = "lower"
[[sweep]]
id = "damping"
label = "mesh damping ratio (the static TE has none)"
key = "mesh.damping_ratio"
values = [0.05, 0.1]
static = true
[[claim]]
id = "undecidable"
statement = "the static TE is lowest at a mesh damping ratio of 0.05"
figure = "f1"
reason = "by construction: the static TE does not depend on damping"
[[claim.test]]
kind = "argmin"
sweep = "damping"
metric = "lte_pp_rad"
at = 0.05
words = "by construction"
[[claim]]
id = "undecidable-and-false"
statement = "errors raise the static TE a millionfold, and it is lowest at a damping of 0.05"
figure = "f1"
reason = "a conjunction with a failing member fails"
[[claim.test]]
kind = "paired"
a = "errors-off"
b = "errors-on"
metric = "lte_pp_rad"
expect = "higher"
margin_pct = 1e8
[[claim.test]]
kind = "argmin"
sweep = "damping"
metric = "lte_pp_rad"
at = 0.05
"#,
            common::ERRORS_ON_OFF
        ),
    )
    .unwrap();
    file.display().to_string()
}

#[test]
fn claims_true_and_false_by_construction_get_their_verdicts() {
    let out = temp_dir("study", "constructed");
    let file = constructed(&out);
    ok(&["study", &file, "--out", out.to_str().unwrap(), "--quiet"]);
    let report = json(&out.join("report.json"));
    let verdict = |id: &str| {
        report["claims"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["id"] == id)
            .unwrap()["verdict"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(verdict("true"), "reproduced");
    assert_eq!(verdict("false"), "not_reproduced");
    assert_eq!(verdict("reversed"), "opposite");
    assert_eq!(verdict("undecidable"), "not_resolved");
    assert_eq!(verdict("undecidable-and-false"), "not_reproduced");
    // The paper's words a rule reads end its finding.
    let md = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    assert!(md.contains("; the paper: by construction"), "{md}");
    // A full run is no quick study, and a file cannot claim to be one.
    assert_eq!(report["quick"], false);
    assert!(!md.contains("A quick study"), "{md}");
    let quick_file = out.with_extension("quick.toml");
    std::fs::write(
        &quick_file,
        format!(
            "quick_run = true\n{}",
            std::fs::read_to_string(&file).unwrap()
        ),
    )
    .unwrap();
    let o = spurdyn(&[
        "study",
        quick_file.to_str().unwrap(),
        "--out",
        out.join("q").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("quick_run is set by --quick"),
        "{}",
        stderr(&o)
    );
    // A bad study file is refused naming the table and key.
    std::fs::write(
        &file,
        std::fs::read_to_string(&file).unwrap().replace(
            "metric = \"lte_pp_rad\"\nexpect = \"lower\"",
            "metric = \"lte_pp\"\nexpect = \"lower\"",
        ),
    )
    .unwrap();
    let o = spurdyn(&["study", &file, "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("[[claim]] reversed") && e.contains("lte_pp"),
        "{e}"
    );
}

#[test]
fn a_sharded_and_merged_quick_study_is_the_same_as_one_run() {
    let whole = temp_dir("study", "whole");
    ok(&[
        "study",
        "paper",
        "--quick",
        "--out",
        whole.to_str().unwrap(),
        "--quiet",
    ]);
    let mut shards = Vec::new();
    for i in 1..=2 {
        let dir = temp_dir("study", &format!("shard{i}"));
        let shard = format!("{i}/2");
        let text = ok(&[
            "study",
            "paper",
            "--quick",
            "--shard",
            &shard,
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(
            !dir.join("REPORT.md").exists(),
            "a shard writes no report: {text}"
        );
        shards.push(dir);
    }
    let merged = temp_dir("study", "merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shards.iter().map(|d| d.to_str().unwrap()));
    ok(&args);
    let (a, b) = (tree(&whole), tree(&merged));
    let names = |t: &[(String, Vec<u8>)]| t.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    // Byte for byte, but for the run time a case's summary.json records.
    let timeless = |bytes: &[u8]| {
        String::from_utf8_lossy(bytes)
            .lines()
            .filter(|l| !l.contains("\"wall_time_s\"") && !l.contains("\"ns_per_rhs_eval\""))
            .collect::<Vec<_>>()
            .join("\n")
    };
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        if name.ends_with("summary.json") {
            assert_eq!(timeless(x), timeless(y), "{name}");
        } else {
            assert!(
                x == y,
                "{name} differs between the whole and the merged study"
            );
        }
    }
}

#[test]
fn verify_reference_reruns_the_closest_verdicts_with_the_reference_integrator() {
    let out = temp_dir("study", "verify");
    let file = out.with_extension("toml");
    std::fs::write(
        &file,
        r#"
title = "a dynamic claim checked with the reference integrator"
seeds = 2
t_end_s = 1.2
[quick]
seeds = 2
t_end_s = 1.2
[[case]]
id = "light"
label = "0.05 N m"
[[case]]
id = "heavy"
label = "1 N m"
set = ["load.torque.torque_nm=1.0"]
[[case]]
id = "floor"
label = "static"
static = true
[[figure]]
id = "f1"
name = "loads"
title = "two loads"
kind = "units"
units = ["light", "heavy", "floor"]
metric = "lte_mean_rad"
[[claim]]
id = "shift"
statement = "a heavier load shifts the LTE down"
figure = "f1"
reason = "the meshes deflect more"
[[claim.test]]
kind = "paired"
a = "light"
b = "heavy"
metric = "lte_mean_rad"
expect = "lower"
[[claim]]
id = "floor"
statement = "the static TE is below the dynamic"
figure = "f1"
reason = "the rattle"
[[claim.test]]
kind = "ratio"
a = "floor"
b = "light"
metric = "lte_pp_rad"
at_least = 1.0
"#,
    )
    .unwrap();
    let o = out.to_str().unwrap();
    let file = file.display().to_string();
    // Run first without the check, then add it to the finished study.
    ok(&["study", &file, "--out", o, "--quiet"]);
    assert!(!out.join("verify").exists());
    let text = ok(&[
        "study",
        &file,
        "--out",
        o,
        "--resume",
        "--verify-reference",
        "1",
        "--quiet",
    ]);
    assert!(text.contains("verified 1 tests"), "{text}");
    let verify = json(&out.join("verify").join("batch.json"));
    let cases = verify["cases"].as_array().unwrap();
    // One test's dynamic units at both seeds, all with the reference integrator.
    assert!(cases.len() == 2 || cases.len() == 4, "{cases:?}");
    for c in cases {
        assert_eq!(c["own"]["integrator"], "reference", "{c}");
    }
    let rows = std::fs::read_to_string(out.join("verify").join("study.csv")).unwrap();
    assert_eq!(rows.lines().count(), 1 + cases.len());
    let md = std::fs::read_to_string(out.join("verify-reference.md")).unwrap();
    assert_eq!(
        md.lines()
            .filter(|l| l.starts_with("| shift") || l.starts_with("| floor"))
            .count(),
        1,
        "{md}"
    );
    // A shard cannot verify: the closest verdicts need the whole study.
    let e = spurdyn(&[
        "study",
        &file,
        "--out",
        o,
        "--verify-reference",
        "1",
        "--shard",
        "1/2",
    ]);
    assert!(!e.status.success());
    assert!(stderr(&e).contains("--verify-reference"), "{}", stderr(&e));
}
