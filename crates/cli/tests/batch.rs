//! `spurdyn sweep`, `montecarlo` and `merge` as a user runs them: thread-count
//! independence, shards merged byte for byte, resume after an interruption,
//! errors that name the argument, and the Monte Carlo table against a direct
//! computation.

mod common;

use common::{listing, ok, spurdyn, stderr};

use std::path::{Path, PathBuf};

use spurdyn_model::DriveParams;
use spurdyn_model::Inputs;
use spurdyn_model::metrics::metrics;
use spurdyn_model::simulation::sample_of;
use spurdyn_scenario::{Edit, Scenario};

fn fails(args: &[&str]) -> String {
    let out = spurdyn(args);
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn dir(name: &str) -> PathBuf {
    common::temp_dir("batch", name)
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The IE-only unloaded static TE (the kinematic TE of the index errors):
/// cheap cases whose values a test can compute directly.
const KINEMATIC_IE: &[&str] = &[
    "--static",
    "--t-end",
    "2",
    "--set",
    "load.torque={kind=\"constant\",torque_nm=0.0}",
    "--set",
    "gear1.enable_profile_error=false",
    "--set",
    "gear2.enable_profile_error=false",
    "--set",
    "gear3.enable_profile_error=false",
    "--set",
    "gear4.enable_profile_error=false",
];

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// `more`'s subcommand, then the `base` options, then the rest of `more`.
fn with<'a>(base: &[&'a str], more: &[&'a str]) -> Vec<&'a str> {
    more[..1]
        .iter()
        .chain(base)
        .chain(&more[1..])
        .copied()
        .collect()
}

/// A one-thread kinematic sweep over `error_seed` in `range` into `out`, then `extra`.
fn seed_sweep(range: &str, out: &Path, extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = with(
        KINEMATIC_IE,
        &[
            "sweep",
            "--param",
            "error_seed",
            "--range",
            range,
            "--threads",
            "1",
            "--quiet",
        ],
    )
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(["--out".into(), out.display().to_string()]);
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

#[test]
fn a_sweep_is_the_same_on_one_thread_and_on_all() {
    let (one, all) = (dir("threads-1"), dir("threads-all"));
    for (d, threads) in [(&one, "1"), (&all, "2")] {
        ok(&with(
            KINEMATIC_IE,
            &[
                "sweep",
                "--param",
                "error_seed",
                "--values",
                "1,2,3,4,5,6",
                "--threads",
                threads,
                "--quiet",
                "--out",
                d.to_str().unwrap(),
            ],
        ));
    }
    for file in ["sweep.csv", "batch.json", "sweep.png"] {
        assert_eq!(read(&one.join(file)), read(&all.join(file)), "{file}");
    }
    let csv = String::from_utf8(read(&one.join("sweep.csv"))).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(one.join("cases/case-0005/timeseries.csv").is_file());
}

#[test]
fn shards_merged_equal_the_unsharded_run_byte_for_byte() {
    let args = |out: &Path, shard: Option<String>| {
        let mut v: Vec<String> = with(
            KINEMATIC_IE,
            &["montecarlo", "--samples", "7", "--seed0", "11", "--quiet"],
        )
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend(["--out".into(), out.display().to_string()]);
        if let Some(s) = shard {
            v.extend(["--shard".into(), s]);
        }
        v
    };
    let single = dir("single");
    let a = args(&single, None);
    ok(&strs(&a));
    for n in [1, 3, 7] {
        let mut shard_dirs = Vec::new();
        for i in 1..=n {
            let d = dir(&format!("shard-{n}-{i}"));
            let a = args(&d, Some(format!("{i}/{n}")));
            ok(&strs(&a));
            assert!(
                !d.join("statistics.json").exists(),
                "a shard writes only its rows"
            );
            shard_dirs.push(d.display().to_string());
        }
        let merged = dir(&format!("merged-{n}"));
        let mut m = vec!["merge".to_string()];
        m.extend(shard_dirs);
        m.extend(["--out".into(), merged.display().to_string()]);
        ok(&strs(&m));
        for file in [
            "montecarlo.csv",
            "batch.json",
            "statistics.json",
            "histogram.png",
        ] {
            assert_eq!(
                read(&single.join(file)),
                read(&merged.join(file)),
                "N = {n}: {file}"
            );
        }
        for k in 0..7 {
            let ts = format!("cases/case-000{k}/timeseries.csv");
            assert_eq!(
                read(&single.join(&ts)),
                read(&merged.join(&ts)),
                "N = {n}: {ts}"
            );
        }
        if n == 3 {
            // The merged directory is locked like a batch's, and never
            // another batch's: the same merge again is fine, into the
            // unsharded run's directory (a different batch.json) it is refused.
            let mut again = m.clone();
            ok(&strs(&again));
            let mut holder = std::fs::File::create(merged.join(".lock")).unwrap();
            std::io::Write::write_all(&mut holder, b"pid 4243: spurdyn merge\n").unwrap();
            holder.lock().unwrap();
            let err = fails(&strs(&again));
            assert!(err.contains("pid 4243"), "{err}");
            drop(holder);
            let last = again.len() - 1;
            let d = dir("merge-into-another");
            ok(&strs(&seed_sweep("1:2:2", &d, &[])));
            again[last] = d.display().to_string();
            let err = fails(&strs(&again));
            // Another batch of its kind, or of another kind.
            assert!(
                err.contains("holds another batch") || err.contains("holds the results of a sweep"),
                "{err}"
            );
            assert_eq!(
                listing(&d),
                [".lock", "batch.json", "cases", "sweep.csv", "sweep.png"]
            );
        }
    }
}

#[test]
fn an_interrupted_sweep_resumes_without_recomputing_finished_cases() {
    let (interrupted, whole) = (dir("interrupted"), dir("whole"));
    let args = |out: &Path, extra: &[&str]| seed_sweep("1:5:5", out, extra);
    let err = fails(&strs(&args(&interrupted, &["--stop-after", "2"])));
    assert!(err.contains("--resume"), "{err}");
    let csv = String::from_utf8(read(&interrupted.join("sweep.csv"))).unwrap();
    assert_eq!(
        csv.lines().count(),
        3,
        "the two finished rows are kept:\n{csv}"
    );
    let finished_case = interrupted.join("cases/case-0000/timeseries.csv");
    let before = std::fs::metadata(&finished_case)
        .unwrap()
        .modified()
        .unwrap();
    ok(&strs(&args(&interrupted, &["--resume"])));
    let after = std::fs::metadata(&finished_case)
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after, "a finished case is not recomputed");
    ok(&strs(&args(&whole, &[])));
    assert_eq!(
        read(&interrupted.join("sweep.csv")),
        read(&whole.join("sweep.csv"))
    );
    // --resume of another batch is refused.
    let other = fails(&strs(&args(
        &interrupted,
        &["--resume", "--set", "error_seed=3"],
    )));
    assert!(other.contains("--resume"), "{other}");
}

#[test]
fn bad_batch_arguments_name_the_argument() {
    let out = dir("bad");
    let o = out.to_str().unwrap();
    // `sweep` over the kinematic cases with `args`, into `out`.
    let sweep = |args: &[&str]| -> Vec<String> {
        let mut v = vec!["sweep"];
        v.extend_from_slice(args);
        v.extend(["--quiet", "--out", o]);
        with(KINEMATIC_IE, &v)
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    // (arguments, the option the message names, a detail it gives)
    for (args, option, detail) in [
        (
            &["--param", "pair1.face_widht_mm", "--values", "3,4"][..],
            "--param",
            "face_widht_mm",
        ),
        (
            &["--param", "error_seed", "--range", "1:2:0"][..],
            "--range",
            "a:b:n",
        ),
        (
            &["--param", "error_seed", "--values", "1,2", "--shard", "3/2"][..],
            "--shard",
            "I/N",
        ),
        (
            &[
                "--param",
                "error_seed",
                "--values",
                "1",
                "--metric",
                "speed",
            ][..],
            "--metric",
            "lte_rms_rad",
        ),
    ] {
        let e = fails(&strs(&sweep(args)));
        assert!(e.contains(option) && e.contains(detail), "{args:?}: {e}");
    }
    // A value the scenario rejects is refused before any case runs (issue
    // 28: a batch whose case could never run is no result), naming it.
    let e = fails(&strs(&sweep(&[
        "--param",
        "pair1.normal_backlash_um",
        "--values",
        "10,-5",
    ])));
    assert!(
        e.contains("--param pair1.normal_backlash_um") && e.contains("-5 is out of range"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written: {e}");
}

#[test]
fn monte_carlo_rows_are_the_directly_computed_kinematic_te() {
    // Each row's LTE p-p is the IE-only kinematic TE of the gear set drawn
    // from its seed; compute it here through the model crate and compare,
    // then the statistics from those values.
    let out = dir("mc");
    ok(&with(
        KINEMATIC_IE,
        &[
            "montecarlo",
            "--samples",
            "9",
            "--seed0",
            "40",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
    ));
    let csv = String::from_utf8(read(&out.join("montecarlo.csv"))).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut direct = Vec::new();
    let mut direct_mesh1 = Vec::new();
    for (k, line) in csv.lines().skip(1).enumerate() {
        let seed = 40 + k as u64;
        let mut edits: Vec<Edit> = KINEMATIC_IE
            .windows(2)
            .filter(|w| w[0] == "--set")
            .map(|w| Edit::parse(w[1]).unwrap())
            .collect();
        edits.extend([
            Edit::new("run.t_end_s", 2.0),
            Edit::new("error_seed", seed as i64),
        ]);
        let scenario = Scenario::load("paper-baseline", &edits).unwrap();
        let p = DriveParams::new(scenario.resolve().unwrap());
        let inputs = Inputs {
            motor_torque: 0.0,
            load_torque: 0.0,
            omega_ref: p.omega_ref,
        };
        let n = (p.t_end * p.output_rate).round() as usize;
        let samples: Vec<_> = (0..=n)
            .map(|i| {
                let t = i as f64 / p.output_rate;
                sample_of(
                    &p,
                    t,
                    &p.initial_state(t, p.omega_ref * t, p.omega_ref, 0.0),
                    &inputs,
                )
            })
            .collect();
        let m = metrics(&p, &samples, p.settle, p.t_end, p.output_rate).unwrap();
        let pp = m.lte_pp_rad;
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields[1], seed.to_string());
        assert_eq!(fields[3].parse::<f64>().unwrap(), pp, "seed {seed}");
        // The added columns hold the same run's metrics.
        let value = |name: &str| fields[column(name)].parse::<f64>().unwrap();
        assert_eq!(value("lte_mean_rad"), m.lte_mean_rad, "seed {seed}");
        assert_eq!(value("lte_fluctuations"), m.lte_fluctuations as f64);
        assert_eq!(value("pair1_separated"), m.pair1_separated);
        assert_eq!(
            value("pair2_contact_changes_per_s"),
            m.pair2_contact_changes_per_s
        );
        let mesh1 = m.peak("f_mesh1").unwrap();
        assert_eq!(value("peak_f_mesh1_rad"), mesh1);
        direct.push(pp);
        direct_mesh1.push(mesh1);
    }
    assert_eq!(direct.len(), 9);
    let stats: serde_json::Value =
        serde_json::from_slice(&read(&out.join("statistics.json"))).unwrap();
    let mean = direct.iter().sum::<f64>() / 9.0;
    let std = (direct.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 8.0).sqrt();
    let mut sorted = direct.clone();
    sorted.sort_by(f64::total_cmp);
    let s = &stats["lte_pp_rad"];
    assert!((s["mean"].as_f64().unwrap() - mean).abs() <= 1e-15 * mean);
    assert!((s["std"].as_f64().unwrap() - std).abs() <= 1e-12 * std);
    assert_eq!(s["percentiles"]["p50"].as_f64().unwrap(), sorted[4]);
    assert_eq!(s["count"], 9);
    // The statistics cover the added columns too.
    let mesh1_mean = direct_mesh1.iter().sum::<f64>() / 9.0;
    let s = &stats["peak_f_mesh1_rad"];
    assert!((s["mean"].as_f64().unwrap() - mesh1_mean).abs() <= 1e-15 * mesh1_mean);
    assert_eq!(s["count"], 9);
    // Different gear sets differ: the phases are really drawn per seed.
    assert!(sorted[8] > sorted[0] * 1.01, "{sorted:?}");
    // Same seed0, same table.
    let again = dir("mc-again");
    ok(&with(
        KINEMATIC_IE,
        &[
            "montecarlo",
            "--samples",
            "9",
            "--seed0",
            "40",
            "--quiet",
            "--out",
            again.to_str().unwrap(),
        ],
    ));
    assert_eq!(
        read(&out.join("montecarlo.csv")),
        read(&again.join("montecarlo.csv"))
    );
}

#[test]
fn ctrl_c_keeps_the_finished_rows_and_resume_completes_them() {
    // A real interruption: SIGINT once two cases have finished, then the
    // --resume command the message gives, run as printed.
    let (interrupted, whole) = (dir("sigint"), dir("sigint-whole"));
    let args = |out: &Path, extra: &[&str]| seed_sweep("1:24:24", out, extra);
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_spurdyn"))
        .args(args(&interrupted, &[]))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let rows = |d: &Path| {
        std::fs::read_to_string(d.join("sweep.csv"))
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0)
    };
    let started = std::time::Instant::now();
    while rows(&interrupted) < 2 && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let status = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let exit = child.wait_with_output().unwrap();
    let kept = rows(&interrupted);
    assert!(kept >= 2, "{kept} rows kept");
    assert!(kept < 24, "the signal came after all 24 cases finished");
    let message = stderr(&exit);
    assert_eq!(exit.status.code(), Some(130), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains(&format!("{kept} of 24 cases")),
        "{message}"
    );
    let (_, resume) = message.trim().split_once("continue with: ").unwrap();
    assert!(resume.ends_with(" --resume"), "{message}");
    let resumed = std::process::Command::new("sh")
        .args(["-c", resume])
        .output()
        .unwrap();
    assert!(resumed.status.success(), "{resume}: {}", stderr(&resumed));
    ok(&strs(&args(&whole, &[])));
    assert_eq!(
        read(&interrupted.join("sweep.csv")),
        read(&whole.join("sweep.csv"))
    );
}

/// `compare` of a scenario with itself is exactly zero and not significant;
/// of the drive with its errors against the drive without them, `lower`
/// with an interval that excludes zero.
#[test]
fn compare_pairs_two_scenarios_over_seeds() {
    let root = std::env::temp_dir().join(format!("spurdyn-compare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let perfect = root.join("perfect.toml");
    let mut text = String::from("base = \"paper-baseline\"\n");
    for g in 1..=4 {
        text.push_str(&format!(
            "[gear{g}]\nenable_profile_error = false\nenable_index_error = false\n"
        ));
    }
    std::fs::write(&perfect, text).unwrap();
    let compare = |b: &str, dir: &str, extra: &[&str]| {
        let out = root.join(dir);
        let mut args = extra.to_vec();
        args.extend([
            "--scenario",
            "paper-baseline",
            "--scenario",
            b,
            "--seeds",
            "1:4",
            "--integrator",
            "fast",
            "--t-end",
            "1.5",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        let run = spurdyn(&args);
        assert!(run.status.success(), "{}", stderr(&run));
        let json: serde_json::Value =
            serde_json::from_slice(&read(&out.join("compare.json"))).unwrap();
        assert!(out.join("compare.png").is_file() && out.join("compare.csv").is_file());
        assert!(out.join("lte-seed-1.png").is_file() && out.join("spectrum-seed-1.png").is_file());
        json["metrics"]["lte_pp_rad"].clone()
    };
    let same = compare("paper-baseline", "same", &["compare"]);
    assert_eq!(same["diff"], 0.0);
    assert_eq!(same["ci95"], serde_json::json!([0.0, 0.0]));
    assert_eq!(same["verdict"], "not significant");
    assert_eq!(same["n"], 4);
    let off = compare(perfect.to_str().unwrap(), "off", &["compare"]);
    assert_eq!(off["verdict"], "lower");
    assert!(off["ci95"][1].as_f64().unwrap() < 0.0);
    assert!(off["diff_pct"].as_f64().unwrap() < -50.0, "{off}");
    // STE against DTE of the same gear sets: the ratio of the p-p means and
    // the correlation over the seeds.
    let ste = compare("paper-baseline", "ste", &["compare", "--static-a"]);
    let ratio = ste["ratio_of_means"].as_f64().unwrap();
    let means = ste["mean_b"].as_f64().unwrap() / ste["mean_a"].as_f64().unwrap();
    assert_eq!(ratio, means);
    assert!(ratio > 1.0, "DTE/STE {ratio}");
    assert!(ste["correlation"].as_f64().unwrap().abs() <= 1.0);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_batch_directory_in_use_is_refused_naming_the_holder() {
    let out = dir("locked");
    std::fs::create_dir_all(&out).unwrap();
    // Another batch holds the directory: the lock, as a running batch takes it.
    let mut holder = std::fs::File::create(out.join(".lock")).unwrap();
    std::io::Write::write_all(&mut holder, b"pid 4242: spurdyn sweep --param a\n").unwrap();
    holder.lock().unwrap();
    let err = fails(&strs(&seed_sweep("1:2:2", &out, &[])));
    assert!(err.contains(&out.display().to_string()), "{err}");
    assert!(err.contains("pid 4242"), "{err}");
    assert!(!out.join("batch.json").exists(), "nothing written: {err}");
    // Its process ends (or is killed): the system releases the lock, and the
    // file left behind blocks nothing.
    drop(holder);
    ok(&strs(&seed_sweep("1:2:2", &out, &[])));
    let lock = std::fs::read_to_string(out.join(".lock")).unwrap();
    assert!(lock.starts_with("pid "), "{lock}");
}

#[test]
fn another_batch_in_out_is_refused_and_force_clears_it() {
    let out = dir("reused");
    ok(&strs(&seed_sweep("1:3:3", &out, &[])));
    // The same batch again is fine; another one is refused.
    ok(&strs(&seed_sweep("1:3:3", &out, &[])));
    let err = fails(&strs(&seed_sweep("1:2:2", &out, &[])));
    assert!(
        err.contains("--force") && err.contains("--resume") && err.contains("batch.json"),
        "{err}"
    );
    assert_eq!(listing(&out.join("cases")).len(), 3, "nothing deleted");
    // Any other files are refused too.
    let other = dir("reused-other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let err = fails(&strs(&seed_sweep("1:2:2", &other, &[])));
    assert!(
        err.contains("notes.txt") && err.contains("--force"),
        "{err}"
    );
    // --force deletes the old batch's files: no stale case is left.
    ok(&strs(&seed_sweep("1:2:2", &out, &["--force"])));
    assert_eq!(
        listing(&out),
        [".lock", "batch.json", "cases", "sweep.csv", "sweep.png"]
    );
    assert_eq!(listing(&out.join("cases")), ["case-0000", "case-0001"]);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
}
