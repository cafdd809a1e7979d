//! `spurdyn stiffness`: one pair's mesh stiffness over a mesh cycle, its slots,
//! and how it compares with ISO 6336.

use std::fmt::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;
use spurdyn_geometry::mesh_map::MAX_SLOTS;
use spurdyn_scenario::{Edit, PairStiffness};
use spurdyn_stiffness::damping::{equivalent_mass, mesh_damping};

use crate::ScenarioArgs;
use crate::plot::{LineChart, Series, write_line_chart};

/// The band around ISO 6336's c_gamma_alpha b inside which a potential-energy
/// mean is usual for ordinary solid blanks: a mean outside it is flagged, as
/// an input error or a body ISO's regression was not made for (the paper's
/// 360-tooth wheel on its 20 mm shaft: 0.42 of ISO in the finite elements of
/// docs/model.md, "Checked against finite elements").
const SANITY_FACTOR: f64 = 1.5;

/// Stiffness model selectable on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Model {
    /// Potential energy method.
    Pem,
    /// ISO 6336-1 method B rectangular wave.
    Iso6336,
}

/// Arguments of `spurdyn stiffness`.
#[derive(Debug, Args)]
pub struct StiffnessArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Which pair: 1 (gears 1-2) or 2 (gears 3-4).
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=2))]
    pair: u8,
    /// Stiffness model (default: the scenario's mesh.stiffness_model).
    #[arg(long, value_enum)]
    model: Option<Model>,
    /// Points over one mesh cycle.
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
    samples: u32,
    /// Print the summary and the samples as JSON.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Write the samples as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Plot stiffness against mesh position to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// One point of the mesh cycle.
#[derive(Serialize)]
struct Sample {
    mesh_position_m: f64,
    pinion_angle_rad: f64,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
    slots_n_per_m: Vec<f64>,
}

/// The summary; keys are stable, units in the names.
#[derive(Serialize)]
struct Summary {
    scenario: String,
    pair: u8,
    model: spurdyn_stiffness::StiffnessModel,
    /// The PEM's contact term (`mesh.hertz`), with its design force for the strip.
    hertz: spurdyn_stiffness::Hertz,
    /// Every choice the numbers were computed with: model, contact and
    /// foundation terms, modulus convention, the bodies' inner radii, smoothing.
    terms: spurdyn_scenario::StiffnessTerms,
    contact_ratio: f64,
    base_pitch_m: f64,
    entry_smoothing_ramp_m: f64,
    min_stiffness_n_per_m: f64,
    max_stiffness_n_per_m: f64,
    mean_stiffness_n_per_m: f64,
    single_pair_max_n_per_m: f64,
    iso_single_pair_n_per_m: f64,
    iso_mesh_n_per_m: f64,
    mean_over_iso_mesh: f64,
    iso_material_factor: f64,
    equivalent_mass_kg: f64,
    damping_ratio: f64,
    mean_damping_n_s_per_m: f64,
    table_intervals: Option<usize>,
    table_max_relative_error: Option<f64>,
    foundation_notes: Vec<String>,
}

/// The potential-energy compliances of one tooth pair at one point of the path
/// of contact: what the finite-element reference (tests/fe) checks term by term.
#[derive(Serialize)]
struct PathPoint {
    loa_position_m: f64,
    #[serde(flatten)]
    compliance_m_per_n: spurdyn_stiffness::PairCompliance,
}

/// Points of the path of contact in the JSON report.
const PATH_POINTS: usize = 41;

#[derive(Serialize)]
struct Report {
    summary: Summary,
    samples: Vec<Sample>,
    path: Vec<PathPoint>,
}

/// Runs the command.
pub fn run(args: &StiffnessArgs) -> Result<String, String> {
    let mut edits = args.scenario.edits()?;
    if let Some(model) = args.model {
        let name = match model {
            Model::Pem => "pem",
            Model::Iso6336 => "iso6336",
        };
        edits.push(Edit::new("mesh.stiffness_model", name).by(format!("--model {name}")));
    }
    let scenario = spurdyn_scenario::Scenario::load(&args.scenario.scenario, &edits)
        .map_err(|e| e.to_string())?;
    let drive = scenario.geometry().map_err(|e| e.to_string())?;
    let index = usize::from(args.pair - 1);
    let stiffness = scenario
        .pair_stiffness(&drive, index)
        .map_err(|e| e.to_string())?;
    let pair = &drive.pairs[index];
    let (pinion, wheel) = (&drive.gears[2 * index], &drive.gears[2 * index + 1]);
    let m_e = equivalent_mass(
        pinion.body.inertia,
        wheel.body.inertia,
        pair.pinion.base_radius,
        pair.wheel.base_radius,
    );
    let zeta = scenario.mesh.damping_ratio;

    let n = args.samples as usize;
    let max_slots = (pair.contact_ratio.ceil() as usize).min(MAX_SLOTS);
    let samples: Vec<Sample> = (0..n)
        .map(|i| {
            let fraction = i as f64 / n as f64;
            let value = stiffness.mesh.at(fraction);
            Sample {
                mesh_position_m: fraction * pair.base_pitch,
                pinion_angle_rad: fraction * std::f64::consts::TAU / f64::from(pair.pinion.teeth),
                stiffness_n_per_m: value.total,
                damping_n_s_per_m: mesh_damping(value.total, zeta, m_e),
                slots_n_per_m: value.slots[..max_slots].to_vec(),
            }
        })
        .collect();
    let summary = summarize(args, &stiffness, &samples, pair, m_e, zeta);

    if let Some(path) = &args.csv {
        write_csv(path, &samples, max_slots)?;
    }
    if let Some(path) = &args.plot {
        plot(path, &samples, max_slots, args.pair)?;
    }
    if args.json {
        let path = (0..PATH_POINTS)
            .map(|i| {
                let s = pair.contact_start
                    + (pair.contact_end - pair.contact_start) * i as f64 / (PATH_POINTS - 1) as f64;
                PathPoint {
                    loa_position_m: s,
                    compliance_m_per_n: stiffness.pem.compliance(s),
                }
            })
            .collect();
        return crate::to_json(&Report {
            summary,
            samples,
            path,
        });
    }
    Ok(text(&summary))
}

fn summarize(
    args: &StiffnessArgs,
    stiffness: &PairStiffness,
    samples: &[Sample],
    pair: &spurdyn_geometry::PairGeometry,
    m_e: f64,
    zeta: f64,
) -> Summary {
    let totals = samples.iter().map(|s| s.stiffness_n_per_m);
    let min = totals.clone().fold(f64::INFINITY, f64::min);
    let max = totals.fold(f64::NEG_INFINITY, f64::max);
    let path = 2000;
    let single_pair_max = (0..=path)
        .map(|i| {
            pair.contact_start + (pair.contact_end - pair.contact_start) * i as f64 / path as f64
        })
        .map(|s| stiffness.mesh.single_pair(s))
        .fold(f64::NEG_INFINITY, f64::max);
    let mean = stiffness.mesh.mean();
    let resolution = stiffness.mesh.table_resolution();
    let foundation_notes = [
        ("pinion", &stiffness.pem.pinion),
        ("wheel", &stiffness.pem.wheel),
    ]
    .iter()
    .flat_map(|(gear, tooth)| {
        tooth
            .foundation
            .clamped
            .iter()
            .map(move |note| format!("{gear}: {note}"))
    })
    .collect();
    Summary {
        scenario: args.scenario.scenario.clone(),
        pair: args.pair,
        model: stiffness.mesh.model,
        hertz: stiffness.pem.contact.model(),
        terms: stiffness.terms,
        contact_ratio: pair.contact_ratio,
        base_pitch_m: pair.base_pitch,
        entry_smoothing_ramp_m: stiffness.mesh.ramp(),
        min_stiffness_n_per_m: min,
        max_stiffness_n_per_m: max,
        mean_stiffness_n_per_m: mean,
        single_pair_max_n_per_m: single_pair_max,
        iso_single_pair_n_per_m: stiffness.iso.single_n_per_m,
        iso_mesh_n_per_m: stiffness.iso.mesh_n_per_m,
        mean_over_iso_mesh: mean / stiffness.iso.mesh_n_per_m,
        iso_material_factor: stiffness.iso.material_factor,
        equivalent_mass_kg: m_e,
        damping_ratio: zeta,
        mean_damping_n_s_per_m: mesh_damping(mean, zeta, m_e),
        table_intervals: resolution.map(|r| r.0),
        table_max_relative_error: resolution.map(|r| r.1),
        foundation_notes,
    }
}

fn write_csv(path: &std::path::Path, samples: &[Sample], slots: usize) -> Result<(), String> {
    let mut out =
        String::from("mesh_position_m,pinion_angle_rad,stiffness_n_per_m,damping_n_s_per_m");
    for k in 0..slots {
        let _ = write!(out, ",slot{k}_n_per_m");
    }
    out.push('\n');
    for s in samples {
        let _ = write!(
            out,
            "{:e},{:e},{:e},{:e}",
            s.mesh_position_m, s.pinion_angle_rad, s.stiffness_n_per_m, s.damping_n_s_per_m
        );
        for k in &s.slots_n_per_m {
            let _ = write!(out, ",{k:e}");
        }
        out.push('\n');
    }
    crate::atomic::write(path, out).map_err(|e| format!("--csv: {e}"))
}

fn plot(path: &std::path::Path, samples: &[Sample], slots: usize, pair: u8) -> Result<(), String> {
    let x = |s: &Sample| s.mesh_position_m * 1e3;
    let mut series = vec![Series {
        label: "mesh k(u)".into(),
        points: samples
            .iter()
            .map(|s| (x(s), s.stiffness_n_per_m / 1e6))
            .collect(),
    }];
    for k in 0..slots {
        series.push(Series {
            label: format!("slot {k}"),
            points: samples
                .iter()
                .map(|s| (x(s), s.slots_n_per_m[k] / 1e6))
                .collect(),
        });
    }
    let title = format!("Mesh stiffness of pair {pair} over one mesh cycle");
    let chart = LineChart {
        title: &title,
        x_label: "mesh position u (mm of line of action)",
        y_label: "stiffness (N/um)",
        series: &series,
    };
    write_line_chart(path, &chart, "--plot")
}

fn text(s: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "pair {} of {}, model {:?}, contact ratio {:.4}",
        s.pair, s.scenario, s.model, s.contact_ratio
    );
    let _ = match s.hertz {
        spurdyn_stiffness::Hertz::Linear => writeln!(out, "  PEM contact: linear, pi b E* / 2"),
        spurdyn_stiffness::Hertz::Strip { force_n } => writeln!(
            out,
            "  PEM contact: the loaded strip, evaluated at a mesh force of {force_n:.4} N"
        ),
    };
    for (name, value) in [
        ("mesh stiffness min", s.min_stiffness_n_per_m),
        ("mesh stiffness max", s.max_stiffness_n_per_m),
        ("mesh stiffness mean", s.mean_stiffness_n_per_m),
        ("single-pair stiffness max", s.single_pair_max_n_per_m),
        ("ISO 6336 c' b", s.iso_single_pair_n_per_m),
        ("ISO 6336 c_gamma_alpha b", s.iso_mesh_n_per_m),
    ] {
        let _ = writeln!(out, "  {name:<28} {:>10.4} N/um", value / 1e6);
    }
    let _ = writeln!(
        out,
        "  {:<28} {:>10.4}",
        "mean / ISO c_gamma_alpha b", s.mean_over_iso_mesh
    );
    if !(1.0 / SANITY_FACTOR..=SANITY_FACTOR).contains(&s.mean_over_iso_mesh) {
        let _ = writeln!(
            out,
            "  warning: the mean is outside a factor {SANITY_FACTOR} of ISO 6336's, usual for ordinary solid blanks; check the gear bodies and the foundation notes (a large wheel on a small shaft is softer)"
        );
    }
    let _ = writeln!(
        out,
        "  {:<28} {:>10.4e} kg",
        "equivalent mass m_e", s.equivalent_mass_kg
    );
    let _ = writeln!(
        out,
        "  {:<28} {:>10.4} N s/m (zeta {})",
        "mean mesh damping", s.mean_damping_n_s_per_m, s.damping_ratio
    );
    if let (Some(n), Some(e)) = (s.table_intervals, s.table_max_relative_error) {
        let _ = writeln!(out, "  table: {n} intervals, worst check error {e:.1e}");
    }
    for note in &s.foundation_notes {
        let _ = writeln!(out, "  note: foundation {note}");
    }
    out.trim_end().to_string()
}
