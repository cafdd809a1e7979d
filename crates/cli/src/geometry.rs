//! `spurdyn geometry`: both pairs' geometry and the gears' mass properties.

use std::fmt::Write;

use clap::Args;
use serde::Serialize;
use spurdyn_geometry::{GearGeometry, PairGeometry, pair};
use spurdyn_scenario::{DriveGeometry, ResolvedGear};

use crate::ScenarioArgs;

/// Arguments of `spurdyn geometry`.
#[derive(Debug, Args)]
pub struct GeometryArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// The JSON report: stable keys, SI units named in the keys.
#[derive(Serialize)]
struct Report<'a> {
    scenario: &'a str,
    description: &'a str,
    basic_rack: BasicRack,
    pairs: Vec<PairReport<'a>>,
    gears: Vec<GearReport<'a>>,
}

/// The basic rack that generated every tooth (in modules): with the pair's
/// geometry it fixes the trochoid root fillet, which the finite-element
/// reference of the stiffness (tests/fe) meshes.
#[derive(Serialize)]
struct BasicRack {
    addendum_coefficient: f64,
    dedendum_coefficient: f64,
    root_fillet_radius_coefficient: f64,
}

#[derive(Serialize)]
struct PairReport<'a> {
    pair: usize,
    pinion_gear: usize,
    wheel_gear: usize,
    #[serde(flatten)]
    geometry: &'a PairGeometry,
    normal_backlash_m: f64,
    /// Normal tooth thinning of pinion and wheel that makes the backlash (m).
    thinning_m: [f64; 2],
    /// The back flanks' roll constant C: back roll position = C - drive roll
    /// position, tooth by tooth (m).
    back_roll_constant_m: f64,
}

#[derive(Serialize)]
struct GearReport<'a> {
    gear: usize,
    #[serde(flatten)]
    resolved: &'a ResolvedGear,
    /// Where the body is held, as the fillet-foundation term takes it.
    foundation_inner_radius_m: f64,
}

/// Runs the command.
pub fn run(args: &GeometryArgs) -> Result<String, String> {
    let scenario = args.scenario.load()?;
    let drive = scenario.geometry().map_err(|e| e.to_string())?;
    if args.json {
        let report = Report {
            scenario: &args.scenario.scenario,
            description: &scenario.description,
            basic_rack: BasicRack {
                addendum_coefficient: pair::ADDENDUM_COEFFICIENT,
                dedendum_coefficient: pair::DEDENDUM_COEFFICIENT,
                root_fillet_radius_coefficient: pair::RACK_ROOT_FILLET_RADIUS,
            },
            pairs: drive
                .pairs
                .iter()
                .enumerate()
                .map(|(i, geometry)| PairReport {
                    pair: i + 1,
                    pinion_gear: 2 * i + 1,
                    wheel_gear: 2 * i + 2,
                    geometry,
                    normal_backlash_m: drive.normal_backlash[i],
                    thinning_m: [drive.thinning[i].pinion, drive.thinning[i].wheel],
                    back_roll_constant_m: drive.maps[i].back_roll_constant(),
                })
                .collect(),
            gears: drive
                .gears
                .iter()
                .enumerate()
                .map(|(i, resolved)| GearReport {
                    gear: i + 1,
                    resolved,
                    foundation_inner_radius_m: scenario.foundation_inner_radius(i + 1),
                })
                .collect(),
        };
        return crate::to_json(&report);
    }
    Ok(text(&args.scenario.scenario, &scenario.description, &drive))
}

const MM: f64 = 1e3;
const UM: f64 = 1e6;

fn gear_lines(out: &mut String, label: &str, g: &GearGeometry) {
    let _ = writeln!(out, "  {label} (z = {}, x = {})", g.teeth, g.profile_shift);
    for (name, value) in [
        ("pitch radius", g.pitch_radius),
        ("base radius", g.base_radius),
        ("tip radius", g.tip_radius),
        ("root radius", g.root_radius),
        ("tip thickness", g.tip_thickness),
        ("active profile start s0 (own roll)", g.active_start),
        ("active profile end sf (own roll)", g.active_end),
        ("form circle (own roll)", g.form_roll_length),
    ] {
        let _ = writeln!(out, "    {name:<36} {:>12.6} mm", value * MM);
    }
    let _ = writeln!(
        out,
        "    root inside base circle: {}, undercut: {}",
        if g.root_inside_base { "yes" } else { "no" },
        if g.undercut { "yes" } else { "no" }
    );
}

fn text(name: &str, description: &str, drive: &DriveGeometry) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "scenario {name}: {description}");
    for (i, p) in drive.pairs.iter().enumerate() {
        let _ = writeln!(
            out,
            "\npair {} (gear {} drives gear {}), m = {} mm, b = {} mm, ratio {}",
            i + 1,
            2 * i + 1,
            2 * i + 2,
            p.design.module * MM,
            p.design.face_width * MM,
            p.ratio
        );
        for (label, value) in [
            ("base pitch pb", p.base_pitch),
            ("centre distance a", p.centre_distance),
            ("line of action T1T2 = L", p.loa_length),
            ("contact start s_A", p.contact_start),
            ("pitch point", p.pitch_point),
            ("contact end s_E", p.contact_end),
        ] {
            let _ = writeln!(out, "  {label:<38} {:>12.6} mm", value * MM);
        }
        let _ = writeln!(
            out,
            "  {:<38} {:>12.6} deg",
            "working pressure angle",
            p.working_pressure_angle.to_degrees()
        );
        let _ = writeln!(out, "  {:<38} {:>12.6}", "contact ratio", p.contact_ratio);
        let _ = writeln!(
            out,
            "  {:<38} {:>12.3} um",
            "normal backlash",
            drive.normal_backlash[i] * UM
        );
        let thinning = &drive.thinning[i];
        let _ = writeln!(
            out,
            "  {:<38} {:>12.3} um pinion, {:.3} um wheel",
            "tooth thinning (normal)",
            thinning.pinion * UM,
            thinning.wheel * UM
        );
        let _ = writeln!(
            out,
            "  {:<38} {:>12.6} mm",
            "back roll constant C",
            drive.maps[i].back_roll_constant() * MM
        );
        gear_lines(&mut out, "pinion", &p.pinion);
        gear_lines(&mut out, "wheel", &p.wheel);
    }
    let _ = writeln!(out, "\ngears");
    for (i, g) in drive.gears.iter().enumerate() {
        let harmonics: Vec<String> = g
            .errors
            .index
            .harmonics
            .iter()
            .map(|h| {
                format!(
                    "{:.1} um @ {:.1} deg",
                    h.amplitude * UM,
                    h.phase.to_degrees()
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "  gear {}: {:<16} mass {:.4e} kg, inertia {:.4e} kg m2; PE fHa {:.1} um, ffa {:.1} um @ {:.1} deg; IE {}",
            i + 1,
            g.material_name,
            g.body.mass,
            g.body.inertia,
            g.errors.profile.slope * UM,
            g.errors.profile.form * UM,
            g.errors.profile.phase.to_degrees(),
            harmonics.join(", ")
        );
    }
    out.trim_end().to_string()
}
