//! The commands that run many runs (study, optimize, compare, and the
//! batches under them) tried as a new user and a careless script would
//! (issue 28): every bad input refused before the first run, by name; a
//! failed run never reported as a result; one lock from the first file to
//! the report; every interruption resumable to the uninterrupted result.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{args, json, listing, ok, stderr, temp_dir};

/// Runs `spurdyn` with backtraces asked for (a panic would print one).
fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spurdyn"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap()
}

/// `args` fail with status 1 and a message holding every `expected`, no
/// panic, and leave `out` as it was (absent when it was).
fn refused(args: &[&str], expected: &[&str], out: &Path) -> String {
    let before = out.exists().then(|| listing(out));
    let o = run(args);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {message}");
    for e in expected {
        assert!(message.contains(e), "{args:?}: wanted {e:?} in: {message}");
    }
    assert!(
        !message.contains("panicked") && !message.contains("backtrace"),
        "{message}"
    );
    assert_eq!(
        out.exists().then(|| listing(out)),
        before,
        "{args:?} changed {}",
        out.display()
    );
    message
}

fn text(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A small static study (errors on against nearly off, by construction:
/// `common::ERRORS_ON_OFF`) with `head` and `extra` added.
fn study_file(dir: &Path, name: &str, head: &str, extra: &str) -> PathBuf {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(
        &file,
        format!(
            r#"
title = "hostile"
{head}
t_end_s = 1.5
[quick]
seeds = 2
t_end_s = 1.5
{}
{extra}
"#,
            common::ERRORS_ON_OFF
        ),
    )
    .unwrap();
    file
}

/// A study whose unit `bad` has `set`, or its `scenario`.
fn bad_unit(dir: &Path, name: &str, unit: &str) -> PathBuf {
    study_file(
        dir,
        name,
        "seeds = 2",
        &format!("[[case]]\nid = \"bad\"\nlabel = \"bad\"\nstatic = true\n{unit}\n"),
    )
}

#[test]
fn bad_inputs_are_refused_before_the_first_run_naming_the_culprit() {
    let dir = temp_dir("hostile", "upfront");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let o = text(&out);
    let itself = dir.join("itself.toml");
    std::fs::write(&itself, format!("base = {:?}\n", text(&itself))).unwrap();
    // Study units that no run of could succeed.
    let units: [(&str, &str, &[&str]); 6] = [
        (
            "nan",
            "set = [\"load.torque.torque_nm=nan\"]",
            &["unit bad", "load.torque.torque_nm"],
        ),
        (
            "inertia",
            "set = [\"load.inertia_kg_m2=-1\"]",
            &["unit bad", "load.inertia_kg_m2", "allowed > 0"],
        ),
        (
            "misspelt",
            "set = [\"pair1.face_widht_mm=3\"]",
            &["unit bad", "face_widht_mm"],
        ),
        (
            "missing",
            "scenario = \"/nonexistent/drive.toml\"",
            &["unit bad", "/nonexistent/drive.toml"],
        ),
        (
            "itself",
            &format!("scenario = {:?}", text(&itself)),
            &["unit bad", "itself.toml"],
        ),
        (
            "torque",
            "set = [\"load.torque.torque_nm=1e300\"]",
            &["unit bad", "load.torque", "is beyond"],
        ),
    ];
    for (name, unit, expected) in units {
        let file = bad_unit(&dir, name, unit);
        refused(
            &["study", text(&file), "--out", o, "--quiet"],
            expected,
            &out,
        );
    }
    let study = |name: &str, head: &str, extra: &str| study_file(&dir, name, head, extra);
    let cases: Vec<(PathBuf, Vec<&str>)> = vec![
        (
            study("seed0", &format!("seeds = 3\nseed0 = {}", i64::MAX), ""),
            vec!["seed0 = 9223372036854775807", "largest error_seed"],
        ),
        (
            study(
                "twice",
                "seeds = 2",
                "[[sweep]]\nid = \"w\"\nlabel = \"w\"\nkey = \"pair1.face_width_mm\"\nvalues = [3, 4, 3]\nstatic = true\n",
            ),
            vec!["[[sweep]] w", "the value 3 is given twice"],
        ),
        (
            study(
                "huge",
                "seeds = 2",
                &format!(
                    "[[sweep]]\nid = \"w\"\nlabel = \"w\"\nkey = \"error_seed\"\nvalues = [{}]\nstatic = true\n",
                    (1..=100_001)
                        .map(|v| v.to_string())
                        .collect::<Vec<_>>()
                        .join(",")
                ),
            ),
            vec!["[[sweep]] w", "100001 values"],
        ),
    ];
    for (file, expected) in &cases {
        refused(
            &["study", text(file), "--out", o, "--quiet"],
            expected,
            &out,
        );
    }
    // --seeds moves the gear sets onto an optimization's verify seeds: told
    // before the runs, naming both.
    let verify = study(
        "verify",
        "seeds = 2",
        "[[optimization]]\nid = \"o\"\nlabel = \"o\"\nclaim = \"true\"\nscenario = \"paper-optimized\"\nvary = [\"load.torque.amplitude_nm=0:0.4\"]\nbudget = 4\nquick_budget = 4\nverify_seeds = 2\nquick_verify_seeds = 2\nverify_seed0 = 101\n",
    );
    refused(
        &["study", text(&verify), "--seeds", "101", "--out", o],
        &["--seeds 101", "verify_seed0 = 101"],
        &out,
    );
    // optimize.
    let optimize = |more: &[&str]| args(&[common::OPTIMIZE_AMPLITUDE, more, &["--out", o]]);
    // Eight discrete keys of ten values: 10^8 combinations, counted, not built.
    let distinct: Vec<String> = [
        "pair1.profile_error_scale",
        "pair1.index_error_scale",
        "pair2.profile_error_scale",
        "pair2.index_error_scale",
        "pair1.grade",
        "pair2.grade",
        "pair1.face_width_mm",
        "pair2.face_width_mm",
    ]
    .iter()
    .map(|k| {
        format!(
            "--vary={k}={}",
            (0..10)
                .map(|v| (v + 2).to_string())
                .collect::<Vec<_>>()
                .join(",")
        )
    })
    .collect();
    let mut crash: Vec<&str> = vec!["optimize", "--static", "--budget", "3", "--out", o];
    crash.extend(distinct.iter().map(String::as_str));
    refused(&crash, &["100000000 combinations", "--budget 3"], &out);
    let refused_all = |args: Vec<String>, expected: &[&str]| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, expected, &out)
    };
    for t in ["--t-end=NaN", "--t-end=-1", "--t-end=1e9", "--t-end=0"] {
        refused_all(optimize(&[t]), &["--t-end", "run.t_end_s"]);
    }
    refused_all(
        optimize(&["--vary", "load.torque.amplitude_nm=0:0.2"]),
        &["varied twice"],
    );
    let mut beyond = vec!["optimize", "--static", "--scenario", "paper-optimized"];
    beyond.extend(["--vary", "load.torque.amplitude_nm=0:0.4"]);
    beyond.extend([
        "--seeds",
        "9223372036854775806:9223372036854775808",
        "--out",
        o,
    ]);
    refused(&beyond, &["--seeds", "largest error_seed"], &out);
    refused_all(optimize(&["--budget", "1000000"]), &["--budget 1000000"]);
    // compare: runs that all would fail are refused naming the side or option.
    let compare = |more: &[&str]| {
        args(&[
            common::COMPARE_PRESETS,
            &["--seeds", "1:2"],
            more,
            &["--out", o],
        ])
    };
    refused_all(
        compare(&["--set", "load.torque.torque_nm=1e300"]),
        &["side A", "load.torque", "is beyond"],
    );
    for t in ["--t-end=NaN", "--t-end=-1", "--t-end=0", "--t-end=1e9"] {
        let e = refused_all(compare(&[t]), &["--t-end", "run.t_end_s"]);
        assert!(!e.contains("--samples"), "{e}");
    }
    // sweep and montecarlo.
    refused(
        &[
            "sweep",
            "--static",
            "--param",
            "pair1.face_width_mm",
            "--values",
            "5,x",
            "--out",
            o,
        ],
        &["--param pair1.face_width_mm", "\"x\""],
        &out,
    );
    refused(
        &[
            "sweep",
            "--static",
            "--param",
            "error_seed",
            "--range",
            "1:1000000:1000000",
            "--out",
            o,
        ],
        &["--range", "1000000 runs"],
        &out,
    );
    refused(
        &[
            "montecarlo",
            "--static",
            "--samples",
            "3",
            "--seed0",
            "9223372036854775806",
            "--out",
            o,
        ],
        &["--seed0", "largest error_seed"],
        &out,
    );
    // plot: a row longer than the header.
    let csv = dir.join("extra.csv");
    std::fs::write(&csv, "t_s,lte_rad\n0,1\n1,2,3\n").unwrap();
    let png = dir.join("extra.png");
    refused(
        &[
            "plot",
            "--csv",
            text(&csv),
            "--y",
            "lte_rad",
            "--out",
            text(&png),
        ],
        &["line 3: 3 fields where the header has 2"],
        &png,
    );
}

#[test]
fn a_directory_of_another_kind_or_in_use_is_refused() {
    let dir = temp_dir("hostile", "kinds");
    std::fs::create_dir_all(&dir).unwrap();
    let finished = dir.join("study");
    let file = study_file(&dir, "plain", "seeds = 2", "");
    ok(&["study", text(&file), "--out", text(&finished), "--quiet"]);
    let o = text(&finished);
    let refuse = |v: Vec<String>, expected: &[&str], out: &Path| {
        refused(
            &v.iter().map(String::as_str).collect::<Vec<_>>(),
            expected,
            out,
        )
    };
    refuse(
        args(&[common::OPTIMIZE_AMPLITUDE, &["--out", o]]),
        &["the results of a study", "an optimization", "--force"],
        &finished,
    );
    let compare = |out: &str| args(&[common::COMPARE_PRESETS, &["--seeds", "1:2", "--out", out]]);
    refuse(
        compare(o),
        &["the results of a study", "a comparison"],
        &finished,
    );
    // A compare whose --out another holds is refused, not run beside it.
    let busy = dir.join("busy");
    std::fs::create_dir_all(&busy).unwrap();
    let mut holder = std::fs::File::create(busy.join(".lock")).unwrap();
    std::io::Write::write_all(&mut holder, b"pid 4242: spurdyn compare\n").unwrap();
    holder.lock().unwrap();
    refuse(compare(text(&busy)), &["in use", "pid 4242"], &busy);
    drop(holder);
    // --force clears the study's files for the comparison.
    let mut forced = compare(o);
    forced.push("--force".into());
    ok(&forced.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!finished.join("study.csv").exists());
    assert!(finished.join("compare.json").exists());
}

/// The lock of a study is held through its optimizations and report: a
/// second study on the same --out, started then, is refused and the first
/// ends whole.
#[test]
fn a_study_keeps_its_lock_until_its_report_is_written() {
    let dir = temp_dir("hostile", "lock");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let file = study_file(
        &dir,
        "optimizing",
        "seeds = 2",
        "[[optimization]]\nid = \"o\"\nlabel = \"o\"\nclaim = \"true\"\nscenario = \"paper-optimized\"\nvary = [\"load.torque.amplitude_nm=0:0.4\"]\nbudget = 6\nquick_budget = 6\nverify_seeds = 2\nquick_verify_seeds = 2\nverify_seed0 = 101\n",
    );
    let first = Command::new(env!("CARGO_BIN_EXE_spurdyn"))
        .args(["study", text(&file), "--out", text(&out), "--quiet"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let history = out.join("optimize").join("o").join("history.csv");
    let started = std::time::Instant::now();
    while !history.exists() && started.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    if !history.exists() {
        let done = first.wait_with_output().unwrap();
        panic!("the optimization never started: {}", stderr(&done));
    }
    let second = run(&["study", text(&file), "--out", text(&out), "--quiet"]);
    let done = first.wait_with_output().unwrap();
    assert!(done.status.success(), "{}", stderr(&done));
    let message = stderr(&second);
    assert_eq!(second.status.code(), Some(1), "{message}");
    assert!(message.contains("in use"), "{message}");
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 2, "{csv}");
    assert!(out.join("REPORT.md").exists());
}

/// A run that fails at run time (its case directory cannot be made) makes
/// the command fail naming it; `--resume` runs it again, to the bytes of a
/// run that never failed.
#[test]
fn failed_runs_fail_the_command_and_resume_retries_them() {
    let dir = temp_dir("hostile", "failed");
    std::fs::create_dir_all(&dir).unwrap();
    // A sweep.
    let sweep = |out: &Path, more: &[&str]| {
        let mut v = vec![
            "sweep".to_string(),
            "--static".into(),
            "--threads".into(),
            "1".into(),
            "--param".into(),
            "error_seed".into(),
            "--values".into(),
            "1,2,3".into(),
            "--quiet".into(),
            "--out".into(),
            text(out).into(),
        ];
        v.extend(more.iter().map(|s| s.to_string()));
        v
    };
    let call = |v: Vec<String>| run(&v.iter().map(String::as_str).collect::<Vec<_>>());
    let (broken, whole) = (dir.join("broken"), dir.join("whole"));
    assert!(call(sweep(&whole, &[])).status.success());
    let stopped = call(sweep(&broken, &["--stop-after", "0"]));
    assert_eq!(stopped.status.code(), Some(1));
    std::fs::create_dir_all(broken.join("cases")).unwrap();
    std::fs::write(broken.join("cases").join("case-0001"), "in the way").unwrap();
    let failed = call(sweep(&broken, &["--resume"]));
    let message = stderr(&failed);
    assert_eq!(failed.status.code(), Some(1), "{message}");
    assert!(
        message.contains("1 of 3 runs failed") && message.contains("case-0001"),
        "{message}"
    );
    assert!(message.contains("--resume"), "{message}");
    std::fs::remove_file(broken.join("cases").join("case-0001")).unwrap();
    let resumed = call(sweep(&broken, &["--resume"]));
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_eq!(
        read(&broken.join("sweep.csv")),
        read(&whole.join("sweep.csv"))
    );

    // A study: its claims rest on the failed unit, so they are not resolved,
    // and the command fails; resumed, it is the study that never failed.
    let file = study_file(&dir, "study", "seeds = 2", "");
    let (broken, whole) = (dir.join("study-broken"), dir.join("study-whole"));
    ok(&["study", text(&file), "--out", text(&whole), "--quiet"]);
    let study = |more: &[&str]| {
        let mut v = vec!["study", text(&file), "--out", text(&broken), "--quiet"];
        v.extend_from_slice(more);
        run(&v)
    };
    assert_eq!(study(&["--stop-after", "0"]).status.code(), Some(1));
    std::fs::create_dir_all(broken.join("cases")).unwrap();
    std::fs::write(broken.join("cases").join("errors-on.s2"), "in the way").unwrap();
    let failed = study(&["--resume"]);
    let message = stderr(&failed);
    assert_eq!(failed.status.code(), Some(1), "{message}");
    assert!(
        message.contains("1 of 4 runs failed") && message.contains("errors-on.s2"),
        "{message}"
    );
    let report = json(&broken.join("report.json"));
    assert_eq!(report["claims"][0]["verdict"], "not_resolved", "{report}");
    let md = std::fs::read_to_string(broken.join("REPORT.md")).unwrap();
    assert!(
        md.contains("**not resolved**") && !md.contains("NaN"),
        "{md}"
    );
    std::fs::remove_file(broken.join("cases").join("errors-on.s2")).unwrap();
    let resumed = study(&["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    for f in ["study.csv", "report.json", "REPORT.md"] {
        assert_eq!(read(&broken.join(f)), read(&whole.join(f)), "{f}");
    }

    // A comparison interrupted in side A resumes (side B not yet begun);
    // one whose run fails names the side and writes no comparison.
    let compare = |out: &Path, more: &[&str]| {
        let all = args(&[
            common::COMPARE_PRESETS,
            &["--seeds", "1:3", "--threads", "1", "--write", "summary"],
            more,
            &["--out", text(out)],
        ]);
        run(&all.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let (stopped, whole, broken) = (
        dir.join("cmp-stopped"),
        dir.join("cmp-whole"),
        dir.join("cmp-broken"),
    );
    assert!(compare(&whole, &[]).status.success());
    assert_eq!(
        compare(&stopped, &["--stop-after", "1"]).status.code(),
        Some(1)
    );
    assert!(!stopped.join("b").exists());
    let resumed = compare(&stopped, &["--resume"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    for f in [
        "compare.json",
        "compare.csv",
        "a/montecarlo.csv",
        "b/montecarlo.csv",
    ] {
        assert_eq!(read(&stopped.join(f)), read(&whole.join(f)), "{f}");
    }
    assert_eq!(
        compare(&broken, &["--stop-after", "0"]).status.code(),
        Some(1)
    );
    std::fs::create_dir_all(broken.join("a").join("cases")).unwrap();
    std::fs::write(broken.join("a").join("cases").join("case-0002"), "x").unwrap();
    let failed = compare(&broken, &["--resume"]);
    let message = stderr(&failed);
    assert_eq!(failed.status.code(), Some(1), "{message}");
    assert!(
        message.contains("side A") && message.contains("case-0002"),
        "{message}"
    );
    assert!(!broken.join("compare.json").exists());
}
