//! The potential energy method against closed forms, a second integration
//! method, symmetry and the ISO reference.

use spurdyn_geometry::involute::inv;
use spurdyn_geometry::{GearGeometry, Material, PairDesign, PairGeometry};
use spurdyn_stiffness::contact::hertz_stiffness;
use spurdyn_stiffness::quadrature::integrate;
use spurdyn_stiffness::{
    ConstantSection, FoundationFit, IsoStiffness, MeshStiffness, ModulusConvention, PemOptions,
    PemPair,
};

fn design(module_mm: f64, z1: u32, z2: u32, face_mm: f64) -> PairDesign {
    PairDesign {
        module: module_mm / 1e3,
        pressure_angle: 20f64.to_radians(),
        teeth_pinion: z1,
        teeth_wheel: z2,
        profile_shift_pinion: 0.0,
        profile_shift_wheel: 0.0,
        face_width: face_mm / 1e3,
        centre_distance: None,
    }
}

fn pair(module_mm: f64, z1: u32, z2: u32, face_mm: f64) -> PairGeometry {
    PairGeometry::new(&design(module_mm, z1, z2, face_mm)).unwrap()
}

fn steel() -> Material {
    Material::isotropic(206e9, 0.3, 7850.0)
}

#[test]
fn uniform_cantilever_limits() {
    // A constant section loaded at its free end perpendicular to the axis
    // (a1 = 0, line of action through y = R_b = top): bending L^3 / (3 E I),
    // shear 1.2 L / (G A), no axial part.
    let (h, l, e, g, b) = (1e-3, 4e-3, 200e9, 80e9, 5e-3);
    let beam = ConstantSection {
        half_thickness: h,
        bottom: 10e-3,
        top: 10e-3 + l,
    };
    let c = beam.compliance(10e-3 + l, 0.0, e, g, b);
    let inertia = (2.0 * h).powi(3) * b / 12.0;
    assert!((c.bending / (l.powi(3) / (3.0 * e * inertia)) - 1.0).abs() < 1e-13);
    assert!((c.shear / (1.2 * l / (g * 2.0 * h * b)) - 1.0).abs() < 1e-13);
    assert_eq!(c.axial, 0.0);
    // A purely axial load (a1 = 90 deg) compresses the bar: L / (E A).
    let c = beam.compliance(10e-3 + l, std::f64::consts::FRAC_PI_2, e, g, b);
    assert!((c.axial / (l / (e * 2.0 * h * b)) - 1.0).abs() < 1e-13);
}

#[test]
fn hertz_term_for_equal_materials() {
    let m = steel();
    let b = 5e-3;
    let expected = std::f64::consts::PI * 206e9 * b / (4.0 * (1.0 - 0.09));
    assert!((hertz_stiffness(&m, &m, b) / expected - 1.0).abs() < 1e-14);
}

/// Half chordal thickness, centreline coordinate and dy/dr of the involute at
/// radius `r`, from the tooth thickness formula (independent of the model's
/// alpha parametrisation). The half angle b(r) = pi/(2z) + 2x tan(a0)/z + inv(a0)
/// - inv(phi) has db/dr = -sin(phi)/rb.
fn involute_point(g: &GearGeometry, alpha0: f64, r: f64) -> (f64, f64, f64) {
    let z = f64::from(g.teeth);
    let phi = (g.base_radius / r).min(1.0).acos();
    let half_angle =
        std::f64::consts::PI / (2.0 * z) + 2.0 * g.profile_shift * alpha0.tan() / z + inv(alpha0)
            - inv(phi);
    let dy_dr = half_angle.cos() + r * half_angle.sin() * phi.sin() / g.base_radius;
    (r * half_angle.sin(), r * half_angle.cos(), dy_dr)
}

/// Bending, shear, axial compliance of `g`'s tooth for a contact at own roll
/// length `roll`, by integrating over the radius instead of the involute
/// parameter (dy = (dy/dr) dr), plus the straight segment in y.
fn second_method(
    g: &GearGeometry,
    m: &Material,
    b: f64,
    alpha0: f64,
    roll: f64,
) -> (f64, f64, f64) {
    let rb = g.base_radius;
    let a1 = roll / rb - g.half_tooth_angle_base;
    let (s1, c1) = a1.sin_cos();
    let (e, gm) = (m.youngs_modulus, m.shear_modulus);
    let r_contact = rb.hypot(roll);
    let r_low = g.root_radius.max(rb);
    let integrand = |r: f64, which: usize| {
        let (h, y, dy) = involute_point(g, alpha0, r);
        let (area, inertia) = (2.0 * h * b, (2.0 * h).powi(3) * b / 12.0);
        let value = match which {
            0 => (rb - y * c1).powi(2) / (e * inertia),
            1 => 1.2 * c1 * c1 / (gm * area),
            _ => s1 * s1 / (e * area),
        };
        value * dy
    };
    let part = |which| integrate(|r| integrand(r, which), r_low, r_contact);
    let (mut bend, mut shear, mut axial) = (part(0), part(1), part(2));
    if g.root_radius < rb {
        let h = rb * g.half_tooth_angle_base.sin();
        let (top, bottom) = (
            rb * g.half_tooth_angle_base.cos(),
            (g.root_radius.powi(2) - h * h).sqrt(),
        );
        let (area, inertia) = (2.0 * h * b, (2.0 * h).powi(3) * b / 12.0);
        bend += integrate(|y| (rb - y * c1).powi(2) / (e * inertia), bottom, top);
        shear += 1.2 * c1 * c1 * (top - bottom) / (gm * area);
        axial += s1 * s1 * (top - bottom) / (e * area);
    }
    (bend, shear, axial)
}

#[test]
fn involute_integrals_agree_with_integration_over_the_radius() {
    let p = pair(0.25, 18, 90, 3.0);
    let (mp, mw) = (Material::stainless_steel(), Material::ti6al4v());
    let pem = PemPair::new(&p, &mp, &mw, &PemOptions::default());
    let alpha0 = p.design.pressure_angle;
    for s in [
        p.contact_start,
        p.pitch_point,
        0.5 * (p.contact_start + p.contact_end),
        p.contact_end,
    ] {
        let c = pem.compliance(s);
        for (label, model, geometry, material, roll) in [
            ("pinion", c.pinion, &p.pinion, &mp, s),
            ("wheel", c.wheel, &p.wheel, &mw, p.loa_length - s),
        ] {
            let (bend, shear, axial) =
                second_method(geometry, material, p.design.face_width, alpha0, roll);
            for (name, a, b) in [
                ("bending", model.bending, bend),
                ("shear", model.shear, shear),
                ("axial", model.axial, axial),
            ] {
                assert!(
                    (a / b - 1.0).abs() < 1e-6,
                    "{label} {name} at s = {s}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn a_one_to_one_pair_is_mirror_symmetric_about_the_pitch_point() {
    let p = pair(2.0, 30, 30, 10.0);
    let pem = PemPair::new(&p, &steel(), &steel(), &PemOptions::default());
    let centre = p.loa_length / 2.0;
    assert!((p.pitch_point - centre).abs() < 1e-15);
    for d in [
        0.0,
        0.1e-3,
        0.7e-3,
        1.5e-3,
        0.5 * (p.contact_end - p.contact_start),
    ] {
        let (a, b) = (pem.stiffness(centre - d), pem.stiffness(centre + d));
        assert!((a / b - 1.0).abs() < 1e-12, "offset {d}: {a} vs {b}");
    }
}

fn mesh_zones(mesh: &MeshStiffness, eps: f64) -> (f64, f64) {
    // Fractions below eps - 1 have two slots, above it one; sample the middle of each.
    let double = mesh.at(0.5 * (eps - 1.0)).total;
    let single = mesh.at(0.5 * (eps - 1.0) + 0.5).total;
    (double, single)
}

#[test]
fn double_contact_is_1_4_to_2_times_single_contact() {
    for (p, mp, mw) in [
        (
            pair(0.25, 18, 90, 3.0),
            Material::stainless_steel(),
            Material::ti6al4v(),
        ),
        (
            pair(0.5, 18, 360, 5.0),
            Material::stainless_steel(),
            Material::ti6al4v(),
        ),
        (pair(2.0, 20, 40, 10.0), steel(), steel()),
    ] {
        let pem = PemPair::new(&p, &mp, &mw, &PemOptions::default());
        let mesh = MeshStiffness::pem(&p, &pem, 0.01).unwrap();
        let (double, single) = mesh_zones(&mesh, p.contact_ratio);
        let ratio = double / single;
        assert!(
            (1.4..=2.0).contains(&ratio),
            "{}/{}: {ratio}",
            p.pinion.teeth,
            p.wheel.teeth
        );
    }
}

#[test]
fn mean_is_within_a_factor_1_5_of_iso_for_steel_and_the_paper_pairs() {
    for (p, mp, mw) in [
        (pair(2.0, 20, 40, 10.0), steel(), steel()),
        (
            pair(0.25, 18, 90, 3.0),
            Material::stainless_steel(),
            Material::ti6al4v(),
        ),
        (
            pair(0.5, 18, 360, 5.0),
            Material::stainless_steel(),
            Material::ti6al4v(),
        ),
    ] {
        // Gears bored to half their root radius (h_fi = 2).
        let options = PemOptions {
            pinion_inner_radius: Some(p.pinion.root_radius / 2.0),
            wheel_inner_radius: Some(p.wheel.root_radius / 2.0),
            ..Default::default()
        };
        let pem = PemPair::new(&p, &mp, &mw, &options);
        let mesh = MeshStiffness::pem(&p, &pem, 0.01).unwrap();
        let iso = IsoStiffness::new(&p, mp.youngs_modulus, mw.youngs_modulus);
        let ratio = mesh.mean() / iso.mesh_n_per_m;
        assert!(
            (1.0 / 1.5..=1.5).contains(&ratio),
            "{}/{}: ratio {ratio}",
            p.pinion.teeth,
            p.wheel.teeth
        );
    }
}

#[test]
fn agrees_with_an_independent_implementation() {
    // Reference values from a separate pure-Python implementation of the same
    // model (written from the published formulas for this project's research
    // notes, not a published table): pair 18/90, m 0.25 mm, b 3 mm, stainless on
    // Ti-6Al-4V, h_fi = 2 on both gears, plane stress, rho_fP = 0.38.
    let p = pair(0.25, 18, 90, 3.0);
    let options = PemOptions {
        convention: ModulusConvention::PlaneStress,
        pinion_inner_radius: Some(p.pinion.root_radius / 2.0),
        wheel_inner_radius: Some(p.wheel.root_radius / 2.0),
        // The implementation was of Sainsot's published coefficients.
        foundation: FoundationFit::Sainsot2004,
        ..Default::default()
    };
    let pem = PemPair::new(
        &p,
        &Material::stainless_steel(),
        &Material::ti6al4v(),
        &options,
    );
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 5e-5;
    assert!(
        close(pem.stiffness(p.pitch_point), 2.96547e7),
        "{}",
        pem.stiffness(p.pitch_point)
    );
    assert!(
        close(pem.stiffness(p.contact_start), 1.76055e7),
        "{}",
        pem.stiffness(p.contact_start)
    );
    assert!(
        close(pem.stiffness(p.contact_end), 2.34466e7),
        "{}",
        pem.stiffness(p.contact_end)
    );
    let c = pem.compliance(p.pitch_point);
    assert!((c.hertz * 3.7684e8 - 1.0).abs() < 1e-4);
    assert!(
        (c.pinion.foundation / 6.659e-9 - 1.0).abs() < 1e-3,
        "{}",
        c.pinion.foundation
    );
    assert!(
        (c.wheel.shear / 5.477e-9 - 1.0).abs() < 1e-3,
        "{}",
        c.wheel.shear
    );
}

#[test]
fn plane_strain_is_stiffer_by_less_than_one_over_one_minus_nu_squared() {
    let p = pair(0.5, 18, 360, 5.0);
    let (mp, mw) = (Material::stainless_steel(), Material::ti6al4v());
    let stress = PemPair::new(&p, &mp, &mw, &PemOptions::default());
    let strain = PemPair::new(
        &p,
        &mp,
        &mw,
        &PemOptions {
            convention: ModulusConvention::PlaneStrain,
            ..Default::default()
        },
    );
    let ratio = strain.stiffness(p.pitch_point) / stress.stiffness(p.pitch_point);
    // Hertz and shear do not change, the rest stiffens by at most 1/(1 - 0.342^2).
    assert!(
        ratio > 1.0 && ratio < 1.0 / (1.0 - 0.342f64.powi(2)),
        "{ratio}"
    );
}
