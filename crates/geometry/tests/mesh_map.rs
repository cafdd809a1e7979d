//! The mesh-position map: slot counts, tooth numbering, reversal, precision.

mod common;

use common::{pair1, pair2};
use spurdyn_geometry::{MeshMap, MeshPosition, PairGeometry, Thinning};
use std::f64::consts::TAU;

fn sweep(pair: &PairGeometry, samples: usize) -> impl Iterator<Item = (f64, usize)> + '_ {
    let map = MeshMap::new(pair, 0.0, 0, &Thinning::NONE);
    (0..samples).map(move |i| {
        let fraction = (i as f64 + 0.5) / samples as f64;
        (
            fraction,
            map.slots(MeshPosition { cycle: 7, fraction }).len(),
        )
    })
}

#[test]
fn one_or_two_slots_and_double_contact_fraction_is_eps_minus_one() {
    for pair in [pair1(), pair2()] {
        let n = 100_000;
        let mut double = 0;
        for (fraction, count) in sweep(&pair, n) {
            assert!(count == 1 || count == 2, "{count} slots at xi = {fraction}");
            // Two slots exactly while xi <= eps - 1.
            assert_eq!(count == 2, fraction <= pair.contact_ratio - 1.0);
            double += usize::from(count == 2);
        }
        let share = double as f64 / n as f64;
        assert!((share - (pair.contact_ratio - 1.0)).abs() <= 1.0 / n as f64);
    }
}

#[test]
fn slots_sit_a_base_pitch_apart_starting_at_contact_start() {
    let pair = pair1();
    let map = MeshMap::new(&pair, 0.0, 0, &Thinning::NONE);
    let slots = map.slots(MeshPosition {
        cycle: 3,
        fraction: 0.0,
    });
    assert_eq!(slots[0].position, pair.contact_start);
    assert!((slots[1].position - slots[0].position - pair.base_pitch).abs() < 1e-18);
    assert_eq!((slots[0].pinion_tooth, slots[1].pinion_tooth), (3, 2));
}

#[test]
fn tooth_numbers_advance_by_one_per_base_pitch() {
    let pair = pair1();
    let map = MeshMap::new(&pair, 0.0, 5, &Thinning::NONE);
    let step = TAU / 18.0; // one base pitch of pinion rotation
    let start = 0.3 * step;
    let first = map.position(start);
    for j in 1..=200i64 {
        let pos = map.position(start + j as f64 * step);
        assert_eq!(pos.cycle, first.cycle + j);
        assert!((pos.fraction - first.fraction).abs() < 1e-12);
        let slot = map.slots(pos)[0];
        assert_eq!(
            i64::from(slot.pinion_tooth),
            (first.cycle + j).rem_euclid(18)
        );
        assert_eq!(
            i64::from(slot.wheel_tooth),
            (first.cycle + j + 5).rem_euclid(90)
        );
    }
}

#[test]
fn one_pinion_revolution_brings_every_tooth_once() {
    let pair = pair2();
    let map = MeshMap::new(&pair, 0.0, 0, &Thinning::NONE);
    let mut seen = [false; 18];
    let samples = 18 * 50;
    for i in 0..samples {
        let theta = TAU * (i as f64 + 0.5) / samples as f64;
        seen[map.slots(map.position(theta))[0].pinion_tooth as usize] = true;
    }
    assert!(seen.iter().all(|&s| s));
}

#[test]
fn reversal_mirrors_the_mesh_cycle() {
    // u -> -u maps floor(u/pb) to -floor(u/pb) - 1 and the fraction to 1 - xi.
    let map = MeshMap::new(&pair2(), 0.0, 0, &Thinning::NONE);
    for theta in [0.013, 0.5, 2.0, 77.7, 1234.5] {
        let forward = map.position(theta);
        let backward = map.position(-theta);
        assert_eq!(backward.cycle, -forward.cycle - 1);
        assert!((backward.fraction - (1.0 - forward.fraction)).abs() < 1e-11);
    }
    // Just behind zero, slot 0 holds the pinion's last tooth and the wheel's last.
    let slots = map.slots(map.position(-1e-9));
    assert_eq!((slots[0].pinion_tooth, slots[0].wheel_tooth), (17, 359));
}

#[test]
fn forward_and_backward_sweeps_see_the_same_slots() {
    let pair = pair1();
    let map = MeshMap::new(&pair, 1.3e-4, 11, &Thinning::NONE);
    let angles: Vec<f64> = (0..2000).map(|i| -3.0 + 6.0 * i as f64 / 1999.0).collect();
    let forward: Vec<_> = angles.iter().map(|&t| map.slots(map.position(t))).collect();
    let backward: Vec<_> = angles
        .iter()
        .rev()
        .map(|&t| map.slots(map.position(t)))
        .collect();
    assert!(forward.iter().eq(backward.iter().rev()));
}

/// `theta * z / (2 pi)` in double-double arithmetic: the cycle count of an exact
/// f64 angle to about 30 digits, an independent reference for the map's reduction.
fn cycles_double_double(theta: f64, z: f64) -> (f64, f64) {
    const INV_TAU_HI: f64 = 0.159_154_943_091_895_35;
    const INV_TAU_LO: f64 = -9.839_338_337_591_243e-18;
    // theta * z is exact here (z small integer, theta with spare low bits is not
    // guaranteed), so form it as a two-product too.
    let p = theta * z;
    let p_err = theta.mul_add(z, -p);
    let hi = p * INV_TAU_HI;
    let hi_err = p.mul_add(INV_TAU_HI, -hi);
    let lo = hi_err + p * INV_TAU_LO + p_err * INV_TAU_HI;
    let sum = hi + lo;
    (sum, lo - (sum - hi))
}

#[test]
fn fraction_keeps_its_digits_at_a_million_radians() {
    let pair = pair1();
    let map = MeshMap::new(&pair, 0.0, 0, &Thinning::NONE);
    for theta in [1e6, 1e6 + 0.123_456_789, -1e6 - 0.5, 3.7e6] {
        let pos = map.position(theta);
        let (hi, lo) = cycles_double_double(theta, 18.0);
        let whole = hi.floor();
        let reference = (hi - whole) + lo;
        assert_eq!(pos.cycle, whole as i64, "theta {theta}");
        // A naive f64 `theta z / 2 pi` is only good to ~1e-10 here.
        assert!(
            (pos.fraction - reference).abs() < 1e-13,
            "theta {theta}: {} vs {reference}",
            pos.fraction
        );
    }
}

#[test]
fn small_offsets_on_a_large_reference_are_resolved() {
    // A deflection of 1e-12 rad on top of 1e6 rad of rotation moves the fraction by
    // 1e-12 z / 2 pi; summing first would round it away (ulp(1e6) = 1.2e-10).
    let map = MeshMap::new(&pair1(), 0.0, 0, &Thinning::NONE);
    let base = map.position_offset(1e6, 0.0);
    let moved = map.position_offset(1e6, 1e-12);
    let expected = 1e-12 * 18.0 / TAU;
    assert!(((moved.fraction - base.fraction) - expected).abs() < 1e-3 * expected);
    assert_eq!(map.position(1e6), base);
}

#[test]
fn initial_phase_shifts_the_cycle() {
    let pair = pair1();
    let shifted = MeshMap::new(&pair, 0.25 * pair.base_pitch, 0, &Thinning::NONE);
    let pos = shifted.position(0.0);
    assert_eq!(pos.cycle, 0);
    assert!((pos.fraction - 0.25).abs() < 1e-15);
}

/// The slot-0 tooth sits within one pitch of where the offsets put it, for
/// any initial phase and wheel offset: `2 pi n / z - offset` is the gear's
/// angle less at most the pitch the floor and the slot take.
#[test]
fn tooth_angle_offsets_place_the_teeth_in_mesh() {
    for (pair, u0, n0) in [
        (pair1(), 0.0, 0),
        (pair1(), 2.3e-4, 7),
        (pair2(), -1.1e-3, 301),
    ] {
        let map = MeshMap::new(&pair, u0, n0, &Thinning::NONE);
        let [c_p, c_w] = map.tooth_angle_offsets();
        let (z_p, z_w) = (f64::from(pair.pinion.teeth), f64::from(pair.wheel.teeth));
        for k in 0..500 {
            let theta = 0.0137 * f64::from(k) - 2.0;
            let slot = map.slots(map.position(theta))[0];
            let behind = |tooth: u32, z: f64, angle: f64, offset: f64| {
                (angle + offset - TAU * f64::from(tooth) / z).rem_euclid(TAU)
            };
            let pinion = behind(slot.pinion_tooth, z_p, theta, c_p);
            let wheel = behind(slot.wheel_tooth, z_w, theta * z_p / z_w, c_w);
            assert!(pinion < TAU / z_p + 1e-12, "pinion {pinion} at {theta}");
            assert!(wheel < TAU / z_w + 1e-12, "wheel {wheel} at {theta}");
        }
    }
}

#[test]
fn teeth_of_every_slot_are_the_cycle_minus_the_slot_modulo_the_tooth_counts() {
    let pair = pair2();
    let map = MeshMap::new(&pair, 0.0, 7, &Thinning::NONE);
    for cycle in (-1000..1000).chain([i64::MIN / 4, i64::MAX / 4]) {
        let teeth = map.teeth(MeshPosition {
            cycle,
            fraction: 0.5,
        });
        for (k, (pinion, wheel)) in teeth.into_iter().enumerate() {
            let n = i128::from(cycle) - k as i128;
            assert_eq!(i128::from(pinion), n.rem_euclid(18));
            assert_eq!(i128::from(wheel), (n + 7).rem_euclid(360));
        }
    }
}
