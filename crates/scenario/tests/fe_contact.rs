//! The strip contact term (`mesh.hertz = "strip"`) against the finite-element
//! reference of `tests/fe`, whose results are `docs/fe/fe-stiffness.json`: the
//! compliance of each tooth of both pairs (alone, clamped on its root circle,
//! loaded by the Hertzian pressure of the contact) at seven points of the path
//! and three loads, plane strain, on three meshes.
//!
//! The FE holds the contact's local deformation inside the tooth's compliance;
//! the potential-energy model splits it into the beam terms and the contact
//! term. So the comparisons are: how the FE tooth softens as the load falls
//! (only the contact depends on the load), and the FE tooth against the beam
//! terms plus the strip's share of that body.

use serde_json::Value as Json;
use spurdyn_geometry::Material;
use spurdyn_scenario::{Edit, Scenario, Value};
use spurdyn_stiffness::contact::{strip_body_compliance, strip_half_width};
use spurdyn_stiffness::{ModulusConvention, PemOptions, PemPair};

fn reference() -> Json {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/fe/fe-stiffness.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("docs/fe/fe-stiffness.json"))
        .expect("the FE reference is JSON")
}

fn numbers(v: &Json) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// One gear of the FE reference: its material, face width and, per FE
/// position (own roll, the other flank's roll, FE tooth compliance per load
/// on the finest mesh).
struct FeTooth {
    material: Material,
    /// The pair's contact modulus E* (both flanks set the strip's width).
    e_star: f64,
    face_width: f64,
    points: Vec<(f64, f64, Vec<f64>)>,
    forces: Vec<f64>,
}

/// The FE teeth of both pairs, with the beam model (plane strain, as the FE)
/// of the same gear from the paper preset.
fn fe_teeth() -> Vec<(String, FeTooth, spurdyn_stiffness::ToothModel)> {
    let fe = reference();
    let scenario = Scenario::preset("paper-baseline").unwrap();
    let drive = scenario.geometry().unwrap();
    let mut out = Vec::new();
    for (index, pair) in fe["pairs"].as_array().unwrap().iter().enumerate() {
        let geometry = &drive.pairs[index];
        let (pinion, wheel) = (&drive.gears[2 * index], &drive.gears[2 * index + 1]);
        let pem = PemPair::new(
            geometry,
            &pinion.material,
            &wheel.material,
            &PemOptions {
                convention: ModulusConvention::PlaneStrain,
                ..Default::default()
            },
        );
        let finest = pair["levels"].as_array().unwrap().last().unwrap();
        let positions = numbers(&pair["positions_m"]);
        let forces = numbers(&pair["force_n"]);
        let length = geometry.loa_length;
        for (role, material, model) in [
            ("pinion", pinion.material, pem.pinion.clone()),
            ("wheel", wheel.material, pem.wheel.clone()),
        ] {
            let compliances = finest["compliance_m_per_n"][format!("{role}_tooth")]
                .as_array()
                .unwrap();
            let points = positions
                .iter()
                .zip(compliances)
                .map(|(&s, c)| {
                    let (own, other) = match role {
                        "pinion" => (s, length - s),
                        _ => (length - s, s),
                    };
                    (own, other, numbers(c))
                })
                .collect();
            let tooth = FeTooth {
                material,
                e_star: pinion.material.contact_modulus(&wheel.material),
                face_width: geometry.design.face_width,
                points,
                forces: forces.clone(),
            };
            out.push((format!("pair {} {role}", index + 1), tooth, model));
        }
    }
    out
}

#[test]
fn fe_tooth_softens_with_falling_load_as_the_strip_contact_does() {
    // Tenfold load widens the strip by sqrt 10, and each body's approach per
    // unit force falls by 2 (1 - nu^2) / (pi E b) ln(sqrt 10) whatever its
    // depth: the FE's two decades at the seven points of both pairs' four
    // teeth, finest mesh. Measured: within 0.75 % everywhere (0.26 % away from
    // the tips).
    let mut worst: f64 = 0.0;
    for (name, tooth, _) in fe_teeth() {
        let m = tooth.material;
        let decade = 2.0 * (1.0 - m.poisson_ratio.powi(2))
            / (std::f64::consts::PI * m.youngs_modulus * tooth.face_width)
            * 10f64.sqrt().ln();
        for (own, _, fe) in &tooth.points {
            for pair in fe.windows(2) {
                let error = ((pair[0] - pair[1]) / decade - 1.0).abs();
                assert!(error < 0.008, "{name} at roll {own:e}: {error}");
                worst = worst.max(error);
            }
        }
    }
    eprintln!("worst relative difference per decade: {worst:.4}");
}

#[test]
fn fe_tooth_lies_between_the_beam_with_the_linear_and_with_the_strip_contact() {
    // The FE tooth alone (contact included) against the PEM's bending, shear
    // and axial terms in plane strain plus either contact term's share of that
    // body, averaged over the seven points, at three loads, four teeth. The
    // strip's slope is the FE's (above) but its level is soft: the half-plane
    // under the strip reaches to the centreline, where the tooth is a beam
    // whose terms already hold part of that strain. Measured: strip +16.3 % to
    // +22.8 %, linear -11.3 % to -41.7 %; these bands are the test.
    for (name, tooth, model) in fe_teeth() {
        let linear = 1.0 / (std::f64::consts::PI * tooth.face_width * tooth.e_star);
        for (j, &force) in tooth.forces.iter().enumerate() {
            let (mut strip, mut half_linear) = (0.0, 0.0);
            for (own, other, fe) in &tooth.points {
                let beam = model.compliance(*own);
                let beam = beam.bending + beam.shear + beam.axial;
                let radius = own * other / (own + other);
                let a = strip_half_width(force, radius, tooth.face_width, tooth.e_star);
                let depth = model.centreline_distance(*own);
                let contact = strip_body_compliance(&tooth.material, depth, a, tooth.face_width);
                strip += (beam + contact) / fe[j] - 1.0;
                half_linear += (beam + linear) / fe[j] - 1.0;
            }
            let n = tooth.points.len() as f64;
            let (strip, half_linear) = (strip / n, half_linear / n);
            assert!(
                (0.158..0.233).contains(&strip) && (-0.422..-0.108).contains(&half_linear),
                "{name} at {force} N: path-average error strip {strip:+.4}, linear {half_linear:+.4}"
            );
        }
    }
}

/// A PEM variant: its name, its scenario edits and its measured PEM / FE
/// ratios of the two pairs.
type Variant = (
    &'static str,
    &'static [(&'static str, &'static str)],
    [f64; 2],
);

#[test]
fn fe_mesh_stiffness_supports_the_fe_foundation() {
    // The cycle mean of each PEM variant (no entry smoothing, as the FE study)
    // over the Richardson-extrapolated FE mean at the paper's load. Measured,
    // pair 1 / pair 2: linear on sainsot 1.118 / 1.458; strip on sainsot
    // 0.896 / 1.203; linear on fe (the default) 1.155 / 1.109; strip on fe
    // 0.920 / 0.955, the closest for both pairs. Each ratio is pinned to 0.005.
    // The default keeps MODEL.md's linear contact; of the variants with it,
    // the fe foundation is the closest, which is why it is the default.
    let fe = reference();
    let variants: [Variant; 4] = [
        (
            "linear on sainsot",
            &[("mesh.foundation", "sainsot")],
            [1.118, 1.458],
        ),
        (
            "strip on sainsot",
            &[("mesh.hertz", "strip"), ("mesh.foundation", "sainsot")],
            [0.896, 1.203],
        ),
        ("linear on fe, the default", &[], [1.155, 1.109]),
        ("strip on fe", &[("mesh.hertz", "strip")], [0.920, 0.955]),
    ];
    let mut worst = Vec::new();
    for (name, edits, measured) in variants {
        let mut edits: Vec<Edit> = edits.iter().map(|(k, v)| Edit::new(k, *v)).collect();
        edits.push(Edit::new("mesh.entry_smoothing", 0.0));
        let scenario = Scenario::load("paper-baseline", &edits).unwrap();
        let drive = scenario.geometry().unwrap();
        let mut off: f64 = 0.0;
        for (index, expected) in measured.iter().enumerate() {
            let pem = scenario.pair_stiffness(&drive, index).unwrap().mesh.mean();
            let fe_mean = fe["pairs"][index]["extrapolated"][0]["mean_n_per_m"]["value"]
                .as_f64()
                .unwrap();
            let ratio = pem / fe_mean;
            eprintln!("{name}, pair {}: PEM / FE {ratio:.4}", index + 1);
            assert!(
                (ratio - expected).abs() < 0.005,
                "{name}, pair {}: {ratio}",
                index + 1
            );
            off = off.max((ratio - 1.0).abs());
        }
        worst.push((name, off));
    }
    fn closest<'a>(of: &[(&'a str, f64)]) -> &'a str {
        of.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0
    }
    assert_eq!(closest(&worst), "strip on fe", "{worst:?}");
    let linear: Vec<_> = worst
        .iter()
        .copied()
        .filter(|(name, _)| name.starts_with("linear"))
        .collect();
    assert_eq!(closest(&linear), "linear on fe, the default", "{worst:?}");
}

#[test]
fn strip_is_softer_than_linear_and_needs_a_design_load() {
    let strip = Scenario::load("paper-baseline", &[Edit::new("mesh.hertz", "strip")]).unwrap();
    let linear = Scenario::preset("paper-baseline").unwrap();
    let drive = linear.geometry().unwrap();
    for index in 0..2 {
        let k_strip = strip.pair_stiffness(&drive, index).unwrap().mesh.mean();
        let k_linear = linear.pair_stiffness(&drive, index).unwrap().mesh.mean();
        assert!(k_strip < k_linear, "pair {index}: {k_strip} vs {k_linear}");
    }
    let external = Scenario::load(
        "paper-baseline",
        &[
            Edit::new("mesh.hertz", "strip"),
            Edit::new("load.torque", Value::kind("external", &[])),
        ],
    );
    let error = external.unwrap_err().to_string();
    assert!(error.contains("mesh.hertz_torque_nm"), "{error}");
}
