//! The pictures as a user gets them: the figures of `simulate` and `static`,
//! and `spurdyn plot` with its errors.

mod common;

use common::{spurdyn, stderr};

use std::path::{Path, PathBuf};

/// A fresh directory per test (the tests run in parallel).
fn temp_dir(name: &str) -> PathBuf {
    let dir = common::temp_dir("figures", name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Width and height of a PNG file, after checking its signature and that the
/// first chunk is the header.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.len() > 1000,
        "{}: {} bytes",
        path.display(),
        bytes.len()
    );
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&bytes[12..16], b"IHDR", "{}", path.display());
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn simulate_and_static_write_the_three_figures() {
    let dir = temp_dir("runs");
    for (command, extra) in [
        ("simulate", &["--integrator", "fast", "--quiet"][..]),
        ("static", &[][..]),
    ] {
        let out_dir = dir.join(command);
        let mut args = vec![
            command,
            "--scenario",
            "paper-baseline",
            "--t-end",
            "2",
            "--out",
            text(&out_dir),
        ];
        args.extend(extra);
        let out = spurdyn(&args);
        assert!(out.status.success(), "{command}: {}", stderr(&out));
        assert_eq!(png_size(&out_dir.join("lte.png")), (1000, 600), "{command}");
        assert_eq!(
            png_size(&out_dir.join("spectrum.png")),
            (1000, 600),
            "{command}"
        );
        assert_eq!(
            png_size(&out_dir.join("mesh.png")),
            (1000, 900),
            "{command}"
        );
    }
}

/// Two small runs' worth of CSV: a sine and its double, 1 kHz for 1 s.
fn two_csv_files(dir: &Path) -> [PathBuf; 2] {
    [1.0, 2.0].map(|scale| {
        let mut csv = String::from("t_s,lte_rad,f1_n,contact1\n");
        for k in 0..=1000 {
            let t = k as f64 / 1000.0;
            let lte = scale * 1e-4 * (std::f64::consts::TAU * 5.0 * t).sin();
            csv.push_str(&format!("{t},{lte},{},1\n", 10.0 * scale));
        }
        let path = dir.join(format!("run{scale}.csv"));
        std::fs::write(&path, csv).unwrap();
        path
    })
}

#[test]
fn plot_overlays_runs_as_png_and_svg() {
    let dir = temp_dir("plot");
    let [a, b] = two_csv_files(&dir);
    let png = dir.join("overlay.png");
    let out = spurdyn(&[
        "plot",
        "--csv",
        text(&a),
        "--csv",
        text(&b),
        "--y",
        "lte_rad",
        "--labels",
        "before,after",
        "--out",
        text(&png),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(png_size(&png), (1000, 600));

    let svg = dir.join("overlay.svg");
    let out = spurdyn(&[
        "plot",
        "--csv",
        text(&a),
        "--csv",
        text(&b),
        "--y",
        "f1_n",
        "--x",
        "lte_rad",
        "--out",
        text(&svg),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc = std::fs::read_to_string(&svg).unwrap();
    let start = doc.trim_start();
    assert!(
        start.starts_with("<svg") || start.starts_with("<?xml"),
        "{}",
        &doc[..80.min(doc.len())]
    );
    assert!(doc.trim_end().ends_with("</svg>"));
    // The axis label carries the unit from the column's suffix.
    assert!(
        doc.contains("mesh force of pair 1 (N)"),
        "the y label is in the SVG"
    );
}

/// Runs `spurdyn plot` with `args`, expects a failure and returns its message.
fn plot_error(args: &[&str]) -> String {
    let mut all = vec!["plot"];
    all.extend(args);
    let out = spurdyn(&all);
    assert!(!out.status.success(), "spurdyn {all:?} succeeded");
    stderr(&out)
}

#[test]
fn plot_names_an_unknown_column_and_lists_the_available_ones() {
    let dir = temp_dir("column");
    let [a, _] = two_csv_files(&dir);
    let out = dir.join("x.png");
    let e = plot_error(&["--csv", text(&a), "--y", "lte_arcsec", "--out", text(&out)]);
    assert!(
        e.contains("--y lte_arcsec") && e.contains("available"),
        "{e}"
    );
    assert!(e.contains("t_s, lte_rad, f1_n, contact1"), "{e}");
    let e = plot_error(&[
        "--csv",
        text(&a),
        "--y",
        "lte_rad",
        "--x",
        "time",
        "--out",
        text(&out),
    ]);
    assert!(e.contains("--x time"), "{e}");
}

#[test]
fn plot_labels_must_match_the_files() {
    let dir = temp_dir("labels");
    let [a, b] = two_csv_files(&dir);
    let out = dir.join("x.png");
    let e = plot_error(&[
        "--csv",
        text(&a),
        "--csv",
        text(&b),
        "--y",
        "lte_rad",
        "--labels",
        "DTE,STE,third",
        "--out",
        text(&out),
    ]);
    assert!(
        e.contains("--labels") && e.contains('3') && e.contains('2'),
        "{e}"
    );
}

#[test]
fn plot_rejects_a_bad_output_name_and_an_unreadable_file() {
    let dir = temp_dir("names");
    let [a, _] = two_csv_files(&dir);
    let e = plot_error(&["--csv", text(&a), "--y", "lte_rad", "--out", "chart.jpg"]);
    assert!(
        e.contains("--out") && e.contains(".png") && e.contains(".svg"),
        "{e}"
    );
    let missing = dir.join("missing.csv");
    let out = dir.join("x.png");
    let e = plot_error(&[
        "--csv",
        text(&missing),
        "--y",
        "lte_rad",
        "--out",
        text(&out),
    ]);
    assert!(e.contains("--csv") && e.contains("missing.csv"), "{e}");
    let e = plot_error(&[
        "--csv",
        text(&a),
        "--y",
        "f1_n",
        "--unit",
        "arcsec",
        "--out",
        text(&out),
    ]);
    assert!(e.contains("--unit") && e.contains("f1_n"), "{e}");
}

#[test]
fn plot_names_a_bad_value_with_file_and_line() {
    let dir = temp_dir("values");
    let path = dir.join("bad.csv");
    std::fs::write(&path, "t_s,lte_rad\n0,1e-5\n0.001,oops\n").unwrap();
    let out = dir.join("x.png");
    let e = plot_error(&["--csv", text(&path), "--y", "lte_rad", "--out", text(&out)]);
    assert!(e.contains("bad.csv line 3") && e.contains("oops"), "{e}");
}

#[test]
fn plot_takes_the_lte_by_default() {
    let dir = temp_dir("default-y");
    let [a, b] = two_csv_files(&dir);
    let png = dir.join("lte.png");
    let out = spurdyn(&[
        "plot",
        "--csv",
        text(&a),
        "--csv",
        text(&b),
        "--out",
        text(&png),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        common::stdout(&out)
            .contains("lte_rad from 2 file(s), y axis LTE theta5 - theta0/i (arcsec)"),
        "{}",
        common::stdout(&out)
    );
    assert_eq!(png_size(&png), (1000, 600));
}

#[test]
fn plot_spectrum_overlays_runs_and_marks_the_first_runs_frequencies() {
    let dir = temp_dir("spectrum");
    let [a, b] = two_csv_files(&dir);
    let png = dir.join("spec.png");
    let args = ["plot", "--spectrum", "--csv", text(&a), "--csv", text(&b)];
    let out = spurdyn(&[&args[..], &["--out", text(&png)]].concat());
    assert!(out.status.success(), "{}", stderr(&out));
    // No summary.json beside the files: whole records, nothing to mark, up to
    // the Nyquist frequency.
    let report = common::stdout(&out);
    assert!(
        report.contains("spectra of lte_rad from 2 file(s) up to 500.0 Hz")
            && report.contains("marked: none"),
        "{report}"
    );
    assert_eq!(png_size(&png), (1000, 600));

    // A run's summary.json gives the window and the frequencies to mark.
    std::fs::write(
        dir.join("summary.json"),
        r#"{"window_s": [0.5, 1.0], "characteristic_frequencies_hz": {"f_in": 5.0, "f_mesh1": 90.0}}"#,
    )
    .unwrap();
    let out = spurdyn(
        &[
            &args[..],
            &["--spectrum-scale", "linear", "--out", text(&png)],
        ]
        .concat(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let report = common::stdout(&out);
    assert!(
        report.contains("up to 99.0 Hz") && report.contains("marked: f_in, f_mesh1"),
        "{report}"
    );
    assert_eq!(png_size(&png), (1000, 600));
}

#[test]
fn plot_sweep_overlays_the_cases_that_ran() {
    let dir = temp_dir("sweep");
    let sweep = dir.join("sweep");
    // The middle case fails at run time: its directory is blocked by a file
    // (the sweep then fails, keeping the other two).
    let run = |more: &[&str]| {
        let mut args = vec![
            "sweep",
            "--static",
            "--t-end",
            "1.5",
            "--param",
            "pair1.normal_backlash_um",
            "--values",
            "10,15,20",
            "--quiet",
            "--out",
            text(&sweep),
        ];
        args.extend_from_slice(more);
        spurdyn(&args)
    };
    assert_eq!(run(&["--stop-after", "0"]).status.code(), Some(1));
    std::fs::create_dir_all(sweep.join("cases")).unwrap();
    std::fs::write(sweep.join("cases").join("case-0001"), "blocked").unwrap();
    let out = run(&["--resume"]);
    assert!(
        stderr(&out).contains("1 of 3 runs failed"),
        "{}",
        stderr(&out)
    );
    for (option, name) in [(None, "lte.png"), (Some("--spectrum"), "spec.png")] {
        let png = dir.join(name);
        let mut args = vec!["plot", "--sweep", text(&sweep), "--out", text(&png)];
        args.extend(option);
        let out = spurdyn(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        let report = common::stdout(&out);
        assert!(report.contains("from 2 file(s)"), "{report}");
        assert!(
            report.contains(
                "curve: pair1.normal_backlash_um = 10\n  curve: pair1.normal_backlash_um = 20\n"
            ),
            "{report}"
        );
        assert!(
            report.contains("skipped case-0001 (pair1.normal_backlash_um = 15): it failed:"),
            "{report}"
        );
        assert_eq!(png_size(&png), (1000, 600), "{name}");
    }
}

#[test]
fn plot_names_the_bad_argument_of_a_sweep_or_a_spectrum() {
    let dir = temp_dir("bad-sweep");
    let out = dir.join("x.png");
    let e = plot_error(&["--sweep", text(&dir), "--out", text(&out)]);
    assert!(
        e.contains(&format!("--sweep {}: no batch.json", dir.display())),
        "{e}"
    );
    let missing = dir.join("missing");
    let e = plot_error(&["--sweep", text(&missing), "--out", text(&out)]);
    assert!(
        e.contains("--sweep") && e.contains("no such directory"),
        "{e}"
    );
    std::fs::write(dir.join("batch.json"), "{ not json").unwrap();
    let e = plot_error(&["--sweep", text(&dir), "--out", text(&out)]);
    assert!(e.contains("--sweep") && e.contains("batch.json"), "{e}");

    let [a, _] = two_csv_files(&dir);
    let e = plot_error(&[
        "--sweep",
        text(&dir),
        "--csv",
        text(&a),
        "--out",
        text(&out),
    ]);
    assert!(e.contains("--sweep") && e.contains("--csv"), "{e}");
    let e = plot_error(&[
        "--csv",
        text(&a),
        "--spectrum-scale",
        "linear",
        "--out",
        text(&out),
    ]);
    assert!(e.contains("--spectrum"), "{e}");
    let e = plot_error(&["--out", text(&out)]);
    assert!(e.contains("--csv"), "{e}");
    // Against a column that is not a uniform time, or with too few rows.
    let e = plot_error(&[
        "--spectrum",
        "--csv",
        text(&a),
        "--x",
        "lte_rad",
        "--y",
        "f1_n",
        "--out",
        text(&out),
    ]);
    assert!(
        e.contains("--spectrum needs --x lte_rad") && e.contains("run1.csv"),
        "{e}"
    );
    let short = dir.join("short.csv");
    std::fs::write(&short, "t_s,lte_rad\n0,1e-5\n0.001,2e-5\n").unwrap();
    let e = plot_error(&["--spectrum", "--csv", text(&short), "--out", text(&out)]);
    assert!(
        e.contains("--spectrum needs a column with at least 4 samples"),
        "{e}"
    );
    assert!(e.contains("short.csv has 2"), "{e}");
    let e = plot_error(&[
        "--spectrum",
        "--csv",
        text(&a),
        "--y",
        "speed",
        "--out",
        text(&out),
    ]);
    assert!(e.contains("--y speed: no such column"), "{e}");
}
