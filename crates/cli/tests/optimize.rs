//! `spurdyn optimize`: against a fine sweep, the optimum's scenario file
//! reproducing the out-of-sample objective bit for bit, and resume.

mod common;

use std::path::Path;

use common::{json, ok, spurdyn, stderr, temp_dir};

/// The static-TE problem the tests share (`common::OPTIMIZE_AMPLITUDE`)
/// over 2 s runs, then `more`.
fn amplitude<'a>(more: &[&'a str]) -> Vec<&'a str> {
    let base = with(common::OPTIMIZE_AMPLITUDE, &["--t-end", "2"]);
    with(&base, more)
}

fn with<'a>(base: &[&'a str], more: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(more).copied().collect()
}

#[test]
fn a_one_dimensional_optimum_agrees_with_a_fine_sweep() {
    let out = temp_dir("optimize", "sweep-check");
    let o = out.join("optimize");
    ok(&amplitude(&[
        "--budget",
        "30",
        "--pareto",
        "max_abs_f2_n",
        "--out",
        o.to_str().unwrap(),
    ]));
    let report = json(&o.join("optimize.json"));
    let x: f64 = report["optimum"][0][1].as_str().unwrap().parse().unwrap();
    let best = report["in_sample"]["objective"].as_f64().unwrap();
    assert!(report["evaluations"].as_u64().unwrap() <= 30);
    // The same objective on a grid of step 0.02: the mean over seeds 1-3.
    let s = out.join("sweep");
    ok(&[
        "sweep",
        "--static",
        "--scenario",
        "paper-optimized",
        "--param",
        "load.torque.amplitude_nm",
        "--range",
        "0:0.4:21",
        "--param2",
        "error_seed",
        "--values2",
        "1,2,3",
        "--t-end",
        "2",
        "--write",
        "summary",
        "--quiet",
        "--out",
        s.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(s.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (a, pp) = (col("load.torque.amplitude_nm"), col("lte_pp_rad"));
    let mut grid: Vec<(f64, f64)> = Vec::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let (amp, v): (f64, f64) = (f[a].parse().unwrap(), f[pp].parse().unwrap());
        match grid.iter_mut().find(|g| (g.0 - amp).abs() < 1e-9) {
            Some(g) => g.1 += v / 3.0,
            None => grid.push((amp, v / 3.0)),
        }
    }
    let (x_grid, best_grid) = grid
        .iter()
        .copied()
        .min_by(|p, q| p.1.total_cmp(&q.1))
        .unwrap();
    // The trade-off against the peak mesh force of pair 2: no candidate of
    // the history beats a front point in both.
    let front = std::fs::read_to_string(o.join("pareto.csv")).unwrap();
    let history = std::fs::read_to_string(o.join("history.csv")).unwrap();
    let h: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    let force: Vec<usize> = (0..h.len())
        .filter(|i| h[*i].starts_with("max_abs_f2_n@"))
        .collect();
    let candidates: Vec<(f64, f64)> = history
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let mean = force
                .iter()
                .map(|i| f[*i].parse::<f64>().unwrap())
                .sum::<f64>()
                / 3.0;
            (f[2].parse().unwrap(), mean)
        })
        .collect();
    let rows: Vec<(f64, f64)> = front
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1].parse().unwrap(), f[2].parse().unwrap())
        })
        .collect();
    assert!(!rows.is_empty());
    for (obj, second) in &rows {
        assert!(
            !candidates
                .iter()
                .any(|(o2, s2)| o2 < obj && s2 < &(second * (1.0 - 1e-12))),
            "({obj}, {second}) is dominated"
        );
    }
    // At least as good as the best grid point, and within one grid step of it.
    assert!(
        best <= best_grid * (1.0 + 1e-9),
        "{best} > {best_grid} at {x_grid}"
    );
    assert!(
        (x - x_grid).abs() <= 0.02 + 1e-9,
        "optimum {x}, grid {x_grid}"
    );
}

#[test]
fn the_optimum_file_reproduces_the_out_of_sample_objective_bit_for_bit() {
    let out = temp_dir("optimize", "reproduce");
    let o = out.to_str().unwrap();
    ok(&[
        "optimize",
        "--scenario",
        "paper-optimized",
        "--vary",
        "load.torque.amplitude_nm=0:0.4",
        "--vary",
        "pair2.grade=5,6",
        "--seeds",
        "1:2",
        "--verify-seeds",
        "21:22",
        "--t-end",
        "1.2",
        "--integrator",
        "fast",
        "--budget",
        "6",
        "--skip-reference",
        "--quiet",
        "--out",
        o,
    ]);
    let report = json(&out.join("optimize.json"));
    let expected = report["out_of_sample"]["objective"].as_f64().unwrap();
    let toml = out.join("optimum.toml");
    let mut sum = 0.0;
    for seed in [21, 22] {
        let run = out.join(format!("check-{seed}"));
        ok(&[
            "simulate",
            "--scenario",
            toml.to_str().unwrap(),
            "--set",
            &format!("error_seed={seed}"),
            "--integrator",
            "fast",
            "--write",
            "summary",
            "--out",
            run.to_str().unwrap(),
        ]);
        sum += json(&run.join("summary.json"))["lte_pp_rad"]
            .as_f64()
            .unwrap();
    }
    assert_eq!(sum / 2.0, expected, "optimum.toml over the verify seeds");
    for file in ["history.csv", "convergence.png", "lte.png", "spectrum.png"] {
        assert!(out.join(file).is_file(), "{file}");
    }
}

#[test]
fn an_interrupted_optimization_resumes_to_the_same_history() {
    let whole = temp_dir("optimize", "whole");
    ok(&amplitude(&[
        "--budget",
        "12",
        "--out",
        whole.to_str().unwrap(),
    ]));
    let parts = temp_dir("optimize", "parts");
    let p = parts.to_str().unwrap();
    let o = spurdyn(&amplitude(&[
        "--budget",
        "12",
        "--out",
        p,
        "--stop-after",
        "5",
    ]));
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
    let history = |d: &Path| std::fs::read_to_string(d.join("history.csv")).unwrap();
    assert_eq!(history(&parts).lines().count(), 1 + 5);
    ok(&amplitude(&["--budget", "12", "--out", p, "--resume"]));
    assert_eq!(history(&parts), history(&whole));
    assert_eq!(
        json(&parts.join("optimize.json"))["optimum"],
        json(&whole.join("optimize.json"))["optimum"]
    );
    // Another problem in the same directory is refused.
    let e = spurdyn(&amplitude(&["--budget", "13", "--out", p, "--resume"]));
    assert!(
        stderr(&e).contains("another optimization"),
        "{}",
        stderr(&e)
    );
    // Bad arguments name themselves.
    let e = spurdyn(&amplitude(&["--vary", "pair2.grade=4,17", "--out", p]));
    assert!(
        stderr(&e).contains("--vary pair2.grade=17"),
        "{}",
        stderr(&e)
    );
    let e = spurdyn(&amplitude(&["--verify-seeds", "2:3", "--out", p]));
    assert!(stderr(&e).contains("--verify-seeds"), "{}", stderr(&e));
}
