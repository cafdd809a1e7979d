//! Pair geometry against hand-derived and textbook values.

mod common;

use common::{pair1, pair2, standard};
use spurdyn_geometry::involute::inv;
use spurdyn_geometry::{GeometryError, PairGeometry};
use std::f64::consts::PI;

#[test]
fn paper_contact_ratios() {
    // The contact ratios docs/model.md quotes ("One pair on its line of action"): 1.6851 and 1.7355.
    assert!(
        (pair1().contact_ratio - 1.6851).abs() < 1e-4,
        "{}",
        pair1().contact_ratio
    );
    assert!(
        (pair2().contact_ratio - 1.7355).abs() < 1e-4,
        "{}",
        pair2().contact_ratio
    );
}

#[test]
fn paper_pair1_radii_by_hand() {
    // m = 0.25 mm, z = 18: r = 2.25 mm, rb = 2.25 cos 20 = 2.114308 mm,
    // ra = 2.5 mm, rf = 1.9375 mm, pb = pi 0.25 cos 20 = 0.738033 mm, a = 13.5 mm.
    let g = pair1();
    assert!((g.pinion.pitch_radius - 2.25e-3).abs() < 1e-15);
    assert!((g.pinion.base_radius - 2.114_308e-3).abs() < 1e-9);
    assert!((g.pinion.tip_radius - 2.5e-3).abs() < 1e-15);
    assert!((g.pinion.root_radius - 1.9375e-3).abs() < 1e-15);
    assert!((g.base_pitch - 0.738_033e-3).abs() < 1e-9);
    assert!((g.centre_distance - 13.5e-3).abs() < 1e-15);
    assert!((g.working_pressure_angle - 20f64.to_radians()).abs() < 1e-12);
    // L = a sin 20 = 4.617272 mm; s_E = sqrt(2.5^2 - 2.114308^2) = 1.334054 mm.
    assert!((g.loa_length - 4.617_272e-3).abs() < 1e-9);
    assert!((g.contact_end - 1.334_054e-3).abs() < 1e-9);
}

#[test]
fn twenty_tooth_pair_contact_ratio() {
    // Two 20-tooth standard 20 deg gears: eps = 1.557 (a value common in machine
    // design texts; by hand: (2 sqrt(11^2 - 9.3969^2) - 20 sin 20) / (pi cos 20)).
    let g = PairGeometry::new(&standard(1.0, 20, 20, 10.0)).unwrap();
    assert!(
        (g.contact_ratio - 1.5568).abs() < 1e-4,
        "{}",
        g.contact_ratio
    );
}

#[test]
fn contact_ratio_follows_the_classical_approximation() {
    // eps ~ 1.88 - 3.2 (1/z1 + 1/z2) for standard 20 deg spur gears (an
    // independent empirical fit, good to 0.02 for 17 <= z <= 100; it drifts
    // for rack-like wheels, so 18/360 is not in the list).
    for (z1, z2) in [(18, 90), (20, 20), (20, 40), (25, 100), (30, 60), (40, 40)] {
        let g = PairGeometry::new(&standard(2.0, z1, z2, 10.0)).unwrap();
        let approx = 1.88 - 3.2 * (1.0 / f64::from(z1) + 1.0 / f64::from(z2));
        assert!(
            (g.contact_ratio - approx).abs() < 0.02,
            "{z1}/{z2}: {} vs {approx}",
            g.contact_ratio
        );
    }
}

#[test]
fn root_inside_base_for_18_teeth_but_not_for_many() {
    // rf / rb = (1 - 2.5/z) / cos 20 < 1 exactly when z < 2.5 / (1 - cos 20) = 41.45.
    let g = pair2();
    assert!(g.pinion.root_inside_base);
    assert!(!g.wheel.root_inside_base);
    let g41 = PairGeometry::new(&standard(1.0, 41, 42, 5.0)).unwrap();
    assert!(g41.pinion.root_inside_base && !g41.wheel.root_inside_base);
    assert!(pair1().pinion.root_inside_base && !pair1().wheel.root_inside_base);
}

#[test]
fn undercut_limit_is_17_teeth() {
    // The rack undercuts when z < 2 (1 - x) / sin^2 20 = 17.10.
    let g17 = PairGeometry::new(&standard(1.0, 18, 30, 5.0)).unwrap();
    assert!(!g17.pinion.undercut);
    let shifted = spurdyn_geometry::PairDesign {
        teeth_pinion: 17,
        profile_shift_pinion: 0.1,
        ..standard(1.0, 17, 60, 5.0)
    };
    assert!(!PairGeometry::new(&shifted).unwrap().pinion.undercut);
    // An unshifted 12-tooth pinion is undercut, and a 60-tooth wheel's tip then
    // reaches below its involute: rejected, naming the pinion.
    let err = PairGeometry::new(&standard(1.0, 12, 60, 5.0)).unwrap_err();
    assert!(
        matches!(err, GeometryError::Interference { gear: "pinion", .. }),
        "{err}"
    );
}

#[test]
fn active_profiles_and_roll_lengths_are_consistent() {
    for g in [pair1(), pair2()] {
        let l = g.loa_length;
        assert_eq!(g.pinion.active_start, g.contact_start);
        assert_eq!(g.pinion.active_end, g.contact_end);
        assert!((g.wheel.active_end - (l - g.contact_start)).abs() < 1e-18);
        assert!((g.wheel.active_start - (l - g.contact_end)).abs() < 1e-18);
        // The wheel's roll length at s_A reaches its tip circle.
        let r = g.wheel.radius_at_roll(g.wheel_roll(g.contact_start));
        assert!((r - g.wheel.tip_radius).abs() < 1e-15);
        let r = g.pinion.radius_at_roll(g.pinion_roll(g.contact_end));
        assert!((r - g.pinion.tip_radius).abs() < 1e-15);
        // The pitch point lies inside the contact path, on the pitch circles.
        assert!(g.contact_start < g.pitch_point && g.pitch_point < g.contact_end);
        assert!((g.pinion.radius_at_roll(g.pitch_point) - g.pinion.pitch_radius).abs() < 1e-15);
    }
}

/// Tooth thickness (arc) at radius `ry` of a gear with `z` teeth, shift `x`.
fn thickness(module: f64, z: f64, x: f64, alpha: f64, ry: f64) -> f64 {
    let rb = module * z / 2.0 * alpha.cos();
    let alpha_y = (rb / ry).acos();
    2.0 * ry * (PI / (2.0 * z) + 2.0 * x * alpha.tan() / z + inv(alpha) - inv(alpha_y))
}

#[test]
fn shifted_pair_meshes_without_backlash_at_the_working_distance() {
    // Independent check of the working pressure angle: on the operating pitch
    // circles the two tooth thicknesses add up to the operating circular pitch.
    let d = spurdyn_geometry::PairDesign {
        profile_shift_pinion: 0.4,
        profile_shift_wheel: 0.15,
        ..standard(2.0, 18, 45, 10.0)
    };
    let g = PairGeometry::new(&d).unwrap();
    let alpha = d.pressure_angle;
    let r1 = g.pinion.base_radius / g.working_pressure_angle.cos();
    let r2 = g.wheel.base_radius / g.working_pressure_angle.cos();
    assert!((r1 + r2 - g.centre_distance).abs() < 1e-15);
    let s1 = thickness(d.module, 18.0, 0.4, alpha, r1);
    let s2 = thickness(d.module, 45.0, 0.15, alpha, r2);
    let pitch = 2.0 * PI * r1 / 18.0;
    assert!(
        (s1 + s2 - pitch).abs() < 1e-12 * pitch,
        "{} vs {pitch}",
        s1 + s2
    );
    // Giving that distance explicitly reproduces the same pair.
    let again = PairGeometry::new(&spurdyn_geometry::PairDesign {
        centre_distance: Some(g.centre_distance),
        ..d
    })
    .unwrap();
    assert!((again.working_pressure_angle - g.working_pressure_angle).abs() < 1e-12);
    // Positive shifts raise the working angle above 20 deg.
    assert!(g.working_pressure_angle > alpha);
}

#[test]
fn tip_thickness_of_a_standard_tooth() {
    // z = 18, m = 1: sa = 2 ra (pi/36 + inv 20 - inv(acos(rb/ra))), about 0.68 m
    // (standard tables give 0.6 to 0.7 m for 17-20 teeth).
    let g = PairGeometry::new(&standard(1.0, 18, 90, 5.0)).unwrap();
    let ra: f64 = 10e-3;
    let rb = 9e-3 * 20f64.to_radians().cos();
    let by_hand = 2.0 * ra * (PI / 36.0 + inv(20f64.to_radians()) - inv((rb / ra).acos()));
    assert!((g.pinion.tip_thickness - by_hand).abs() < 1e-15);
    assert!(g.pinion.tip_thickness > 0.6e-3 && g.pinion.tip_thickness < 0.7e-3);
}

#[test]
fn bad_designs_name_what_is_wrong() {
    let name = |d| match PairGeometry::new(&d) {
        Err(GeometryError::OutOfRange { name, .. }) => name,
        other => panic!("expected a range error, got {other:?}"),
    };
    assert_eq!(name(standard(1.0, 4, 60, 5.0)), "teeth_pinion");
    assert_eq!(name(standard(-1.0, 18, 60, 5.0)), "module");
    assert_eq!(name(standard(1.0, 18, 60, f64::NAN)), "face_width");
    let d = spurdyn_geometry::PairDesign {
        profile_shift_pinion: 3.0,
        ..standard(1.0, 18, 60, 5.0)
    };
    assert_eq!(name(d), "profile_shift_pinion");
    // Large positive shift points the tips.
    let d = spurdyn_geometry::PairDesign {
        profile_shift_pinion: 1.2,
        ..standard(1.0, 12, 60, 5.0)
    };
    assert!(matches!(
        PairGeometry::new(&d),
        Err(GeometryError::PointedTip { gear: "pinion", .. })
    ));
    // A centre distance closer than the tips allow.
    let d = spurdyn_geometry::PairDesign {
        centre_distance: Some(38e-3),
        ..standard(1.0, 18, 60, 5.0)
    };
    assert!(matches!(
        PairGeometry::new(&d),
        Err(GeometryError::CentreDistance { .. })
    ));
    // Pulled far apart: the contact ratio falls below 1.
    let d = spurdyn_geometry::PairDesign {
        centre_distance: Some(39.9e-3),
        ..standard(1.0, 18, 60, 5.0)
    };
    assert!(matches!(
        PairGeometry::new(&d),
        Err(GeometryError::ContactRatio { .. })
    ));
}
