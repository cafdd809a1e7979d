//! The back flanks: where each pinion tooth's trailing flank meets the back line
//! of action, which wheel tooth it meets, and the free play the thinning leaves.
//! The outlines' own check is tests/fe/test_back_mesh.py; here the map is held
//! against the involute's closed forms and against the drive map tooth by tooth.

mod common;

use common::{pair1, pair2, standard};
use spurdyn_geometry::involute::inv;
use spurdyn_geometry::{MeshMap, PairDesign, PairGeometry, Thinning};
use std::f64::consts::{PI, TAU};

/// A profile-shifted 18/90 pair at a centre distance 20 um wider than the
/// one its shifts imply.
fn shifted_wide() -> PairGeometry {
    let design = PairDesign {
        profile_shift_pinion: 0.3,
        profile_shift_wheel: -0.1,
        ..standard(0.25, 18, 90, 3.0)
    };
    let tight = PairGeometry::new(&design).unwrap();
    PairGeometry::new(&PairDesign {
        centre_distance: Some(tight.centre_distance + 20e-6),
        ..design
    })
    .unwrap()
}

#[test]
fn the_roll_constant_is_the_tooth_thickness_along_the_line_plus_twice_the_pitch_point() {
    for pair in [pair1(), pair2(), shifted_wide()] {
        let (alpha, aw) = (pair.design.pressure_angle, pair.working_pressure_angle);
        let (m, rb) = (pair.design.module, pair.pinion.base_radius);
        let x = pair.pinion.profile_shift;
        // Reference-circle thickness t, carried to the working pitch circle.
        let t = PI * m / 2.0 + 2.0 * x * m * alpha.tan();
        let r = pair.pinion.pitch_radius;
        let rw = rb / aw.cos();
        let tw = 2.0 * rw * (t / (2.0 * r) + inv(alpha) - inv(aw));
        let by_pitch_point = 2.0 * rb * aw.tan() + tw * aw.cos();
        let by_reference = t * alpha.cos() + 2.0 * rb * (inv(alpha) + aw);
        // The involutes of a tooth's two flanks start on the base circle
        // 2 beta_b apart, and the two lines of action touch it 2 alpha' apart
        // further round: C = 2 rb (beta_b + alpha').
        let by_base_angle = 2.0 * rb * (pair.pinion.half_tooth_angle_base + aw);
        let c = pair.back_roll_constant(0.0);
        for other in [by_pitch_point, by_reference, by_base_angle] {
            assert!((c - other).abs() < 1e-15, "{c} vs {other}");
        }
        // Thinning the pinion by d moves its back flank d earlier.
        assert!((pair.back_roll_constant(4e-6) - (c - 4e-6)).abs() < 1e-18);
    }
}

#[test]
fn full_teeth_have_no_free_play_at_the_distance_their_shifts_imply() {
    for pair in [pair1(), pair2()] {
        assert!(pair.full_thickness_free_play().abs() < 1e-15);
    }
    let design = PairDesign {
        profile_shift_pinion: 0.3,
        profile_shift_wheel: -0.1,
        ..standard(0.25, 18, 90, 3.0)
    };
    let tight = PairGeometry::new(&design).unwrap();
    assert!(tight.full_thickness_free_play().abs() < 1e-15);
    // Moving the wheel away by da opens both sides: 2 da sin(alpha') more
    // free play, to first order in da (the second-order part measured 2.6e-4
    // of it at 1 um, 2.6e-3 at 10 um).
    for da in [1e-7, 1e-6] {
        let wide = PairGeometry::new(&PairDesign {
            centre_distance: Some(tight.centre_distance + da),
            ..design
        })
        .unwrap();
        let expected = 2.0 * da * tight.working_pressure_angle.sin();
        let play = wide.full_thickness_free_play();
        assert!(
            (play - expected).abs() < 5e-4 * expected,
            "da {da}: {play} vs {expected}"
        );
    }
}

#[test]
fn thinning_makes_up_the_backlash_the_centre_distance_does_not() {
    let pair = shifted_wide();
    let wide = pair.full_thickness_free_play();
    let even = Thinning::for_backlash(&pair, 30e-6, 0.5).unwrap();
    assert!((even.total() + wide - 30e-6).abs() < 1e-18);
    assert_eq!(even.pinion, even.wheel);
    let pinion_only = Thinning::for_backlash(&pair1(), 10e-6, 1.0).unwrap();
    assert_eq!((pinion_only.pinion, pinion_only.wheel), (10e-6, 0.0));
    let err = Thinning::for_backlash(&pair1(), 10e-6, 1.5).unwrap_err();
    assert!(err.to_string().contains("thinning_pinion_share"), "{err}");
    let err = Thinning::for_backlash(&pair1(), -1e-6, 0.5).unwrap_err();
    assert!(err.to_string().contains("normal_backlash"), "{err}");
}

/// Every back slot, tooth by tooth, against the drive map: the pinion tooth
/// whose drive roll position is `s` sits at `C - s` on the back line, the
/// back slots are exactly the teeth with `C - s` on the path of contact, and
/// each meets the drive partner of the pinion tooth after it.
#[test]
fn back_slots_are_the_teeth_whose_back_flank_is_on_the_path_of_contact() {
    for (pair, u0, n0, share) in [
        (pair1(), 0.0, 0, 0.5),
        (pair2(), -1.1e-3, 301, 0.3),
        (shifted_wide(), 2.3e-4, 7, 0.5),
    ] {
        let thinning = Thinning::for_backlash(&pair, 10e-6, share).unwrap();
        let map = MeshMap::new(&pair, u0, n0, &thinning);
        let c = map.back_roll_constant();
        assert_eq!(c, pair.back_roll_constant(thinning.pinion));
        let (z_p, z_w) = (i64::from(pair.pinion.teeth), i64::from(pair.wheel.teeth));
        let (pb, sa, se) = (pair.base_pitch, pair.contact_start, pair.contact_end);
        let mut seen = 0;
        for i in 0..3000 {
            let theta = -7.0 + 0.00491 * f64::from(i);
            // Tooth n (unwrapped) has its drive flank at s_A + (u/pb - n) pb.
            let cycles = (pair.pinion.base_radius * theta + u0) / pb;
            let mut expected: Vec<(u32, u32, f64)> = (cycles.floor() as i64 - 8
                ..=cycles.floor() as i64 + 8)
                .filter_map(|n| {
                    let back = c - (sa + (cycles - n as f64) * pb);
                    (sa..=se).contains(&back).then(|| {
                        let pinion = n.rem_euclid(z_p) as u32;
                        let wheel = (n + 1 + i64::from(n0)).rem_euclid(z_w) as u32;
                        (pinion, wheel, back)
                    })
                })
                .collect();
            expected.sort_by(|a, b| a.2.total_cmp(&b.2));
            let slots = map.back_slots(map.back_position_offset(theta, 0.0));
            // Within 1e-12 m of a contact limit the two may count a slot
            // differently; nowhere else.
            if expected
                .iter()
                .any(|e| (e.2 - sa).abs() < 1e-12 || (e.2 - se).abs() < 1e-12)
            {
                continue;
            }
            assert_eq!(slots.len(), expected.len(), "theta {theta}");
            for (slot, (pinion, wheel, back)) in slots.iter().zip(&expected) {
                assert_eq!((slot.pinion_tooth, slot.wheel_tooth), (*pinion, *wheel));
                assert!(
                    (slot.position - back).abs() < 1e-12 * pb,
                    "theta {theta}: {} vs {back}",
                    slot.position
                );
                seen += 1;
            }
        }
        assert!(seen > 3000, "{seen}");
    }
}

#[test]
fn the_back_side_runs_backwards_a_cycle_per_base_pitch() {
    let pair = pair1();
    let map = MeshMap::new(&pair, 0.0, 0, &Thinning::NONE);
    let step = TAU / 18.0;
    let start = map.back_position_offset(0.3, 0.0);
    for j in 1..=100i64 {
        let pos = map.back_position_offset(0.3 + j as f64 * step, 0.0);
        assert_eq!(pos.cycle, start.cycle - j);
        assert!((pos.fraction - start.fraction).abs() < 1e-12);
    }
    // A small forward rotation lowers the back fraction by the same amount
    // the drive fraction rises, and the offset keeps its digits on a large
    // reference.
    let (a, b) = (
        map.back_position_offset(1e6, 0.0),
        map.back_position_offset(1e6, 1e-9),
    );
    let (da, db) = (
        map.position_offset(1e6, 1e-9).fraction - map.position_offset(1e6, 0.0).fraction,
        b.fraction - a.fraction,
    );
    assert!((da + db).abs() < 1e-6 * da, "{da} {db}");
}
