//! Profile and index error models, composite slot error, seeded phases.

mod common;

use common::{pair1, pair2};
use spurdyn_geometry::{
    GearErrors, Harmonic, IndexError, MeshMap, PairErrors, ProfileError, Thinning, seeded_phases,
};
use std::f64::consts::TAU;

#[test]
fn profile_error_ends() {
    let pair = pair1();
    let pe = ProfileError {
        slope: 8e-6,
        form: 6e-6,
        cycles: 1.0,
        phase: 0.7,
    };
    let gear =
        GearErrors::new(&pair.pinion, pe, ProfileError::NONE, IndexError::default()).unwrap();
    let (s0, sf) = (pair.pinion.active_start, pair.pinion.active_end);
    // The slope is centred: -fHa/2 at s0, +fHa/2 at sf.
    assert!((gear.profile_at(s0) - (-4e-6 + 3e-6 * 0.7f64.sin())).abs() < 1e-18);
    assert!((gear.profile_at(sf) - (4e-6 + 3e-6 * (TAU + 0.7f64).sin())).abs() < 1e-18);
    // Midway the slope term vanishes and, with fr = 1, the sine is at phase pi + phi.
    let mid = 0.5 * (s0 + sf);
    assert!((gear.profile_at(mid) - 3e-6 * (std::f64::consts::PI + 0.7).sin()).abs() < 1e-18);
    // The back flank here is perfect: each flank has its own error.
    assert_eq!(gear.back_profile_at(s0), 0.0);
    assert_eq!(gear.back_profile_at(mid), 0.0);
}

#[test]
fn a_centred_slope_averages_to_zero_over_the_active_profile() {
    // The mean of fHa (t - 1/2) over t in [0, 1] is 0 (midpoint rule, exact for a line).
    let pair = pair1();
    let pe = ProfileError {
        slope: 8e-6,
        ..ProfileError::NONE
    };
    let gear =
        GearErrors::new(&pair.pinion, ProfileError::NONE, pe, IndexError::default()).unwrap();
    let (s0, sf) = (pair.pinion.active_start, pair.pinion.active_end);
    let n = 1000;
    let mean = (0..n)
        .map(|i| gear.back_profile_at(s0 + (i as f64 + 0.5) / n as f64 * (sf - s0)))
        .sum::<f64>()
        / n as f64;
    assert!(mean.abs() < 1e-20, "{mean}");
    assert_eq!(gear.profile_at(s0), 0.0);
}

#[test]
fn index_error_is_a_staircase_with_z_levels_and_zero_mean() {
    let pair = pair2();
    let ie = IndexError {
        harmonics: vec![Harmonic {
            amplitude: 16e-6,
            phase: 1.1,
        }],
    };
    let gear = GearErrors::new(&pair.pinion, ProfileError::NONE, ProfileError::NONE, ie).unwrap();
    let map = MeshMap::new(&pair, 0.0, 0, &Thinning::NONE);
    // Over one pinion revolution, the slot-0 tooth's index error is constant within
    // a base pitch and takes 18 distinct levels.
    let per_pitch = 40;
    let mut levels = Vec::new();
    for pitch in 0..18 {
        let values: Vec<f64> = (0..per_pitch)
            .map(|i| {
                let theta = TAU / 18.0 * (pitch as f64 + (i as f64 + 0.5) / per_pitch as f64);
                gear.index_at(map.slots(map.position(theta))[0].pinion_tooth)
            })
            .collect();
        assert!(values.iter().all(|&v| v == values[0]));
        levels.push(values[0]);
    }
    let mut sorted = levels.clone();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    assert_eq!(sorted.len(), 18);
    let mean: f64 = levels.iter().sum::<f64>() / 18.0;
    assert!(mean.abs() < 1e-20, "{mean}");
    assert!(levels.iter().all(|v| v.abs() <= 16e-6));
}

#[test]
fn index_harmonics_add() {
    let one = |a, p| Harmonic {
        amplitude: a,
        phase: p,
    };
    let ie = IndexError {
        harmonics: vec![one(3e-6, 0.2), one(1e-6, 2.0)],
    };
    for n in 0..25 {
        let angle = TAU * f64::from(n) / 25.0;
        let by_hand = 3e-6 * (angle + 0.2).sin() + 1e-6 * (2.0 * angle + 2.0).sin();
        assert!((ie.at(n, 25) - by_hand).abs() < 1e-20);
    }
}

#[test]
fn composite_slot_error_is_the_sum_of_four_parts() {
    let pair = pair1();
    let pe = |slope| ProfileError {
        slope,
        form: 2e-6,
        cycles: 1.0,
        phase: 0.3,
    };
    let ie = |a| IndexError {
        harmonics: vec![Harmonic {
            amplitude: a,
            phase: 0.9,
        }],
    };
    let back = |slope| ProfileError {
        phase: 2.1,
        ..pe(slope)
    };
    let errors = PairErrors {
        pinion: GearErrors::new(&pair.pinion, pe(8e-6), back(-3e-6), ie(16e-6)).unwrap(),
        wheel: GearErrors::new(&pair.wheel, pe(5e-6), back(6e-6), ie(20e-6)).unwrap(),
        loa_length: pair.loa_length,
    };
    let map = MeshMap::new(&pair, 0.0, 3, &Thinning::NONE);
    for theta in [0.0, 0.1, 1.7, -2.2] {
        for slot in map.slots(map.position(theta)).iter() {
            let by_parts = errors.pinion.profile_at(slot.position)
                + errors.wheel.profile_at(pair.loa_length - slot.position)
                + ie(16e-6).at(slot.pinion_tooth, 18)
                + ie(20e-6).at(slot.wheel_tooth, 90);
            assert!((errors.slot_error(slot) - by_parts).abs() < 1e-20);
        }
        // A back slot sees the back flanks' profile errors and the index
        // errors with the opposite sign.
        let back_pos = map.back_position_offset(theta, 0.0);
        for slot in map.back_slots(back_pos).iter() {
            let by_parts = errors.pinion.back_profile_at(slot.position)
                + errors
                    .wheel
                    .back_profile_at(pair.loa_length - slot.position)
                - ie(16e-6).at(slot.pinion_tooth, 18)
                - ie(20e-6).at(slot.wheel_tooth, 90);
            assert!((errors.back_slot_error(slot) - by_parts).abs() < 1e-20);
        }
    }
    // The wheel's profile is traversed tip to root while the pinion goes root to
    // tip: at contact start the wheel is at its active end.
    let first = map.slots(map.position(0.0))[0];
    let t = (pair.loa_length - first.position - pair.wheel.active_start)
        / (pair.wheel.active_end - pair.wheel.active_start);
    assert!((t - 1.0).abs() < 1e-12);
    let perfect = PairErrors {
        pinion: GearErrors::perfect(&pair.pinion),
        wheel: GearErrors::perfect(&pair.wheel),
        loa_length: pair.loa_length,
    };
    assert_eq!(perfect.slot_error(&first), 0.0);
}

#[test]
fn same_seed_same_bits_across_machines() {
    // Pinned bits: ChaCha8 is specified bytewise and the conversion is exact, so
    // these hold on every platform. A change here changes every gear set.
    let a = seeded_phases(42, 1, 2);
    let b = seeded_phases(42, 1, 2);
    assert_eq!(a, b);
    let bits = |v: f64| v.to_bits();
    let pinned = [bits(a.profile), bits(a.index[0]), bits(a.index[1])];
    assert_eq!(
        pinned,
        PINNED_SEED42_GEAR1,
        "{:?}",
        [a.profile, a.index[0], a.index[1]]
    );
}

const PINNED_SEED42_GEAR1: [u64; 3] = [
    4_607_874_432_354_120_207,
    4_612_299_800_951_109_424,
    4_615_564_211_933_973_072,
];

#[test]
fn phases_differ_between_seeds_and_gears_and_are_stable_under_more_harmonics() {
    let base = seeded_phases(7, 2, 1);
    assert_ne!(base, seeded_phases(8, 2, 1));
    assert_ne!(base.profile, seeded_phases(7, 3, 1).profile);
    assert_ne!(base.index[0], seeded_phases(7, 3, 1).index[0]);
    let more = seeded_phases(7, 2, 3);
    assert_eq!(more.profile, base.profile);
    assert_eq!(more.index[0], base.index[0]);
    // The back flanks draw from a stream of their own: another phase, not
    // moved by the index harmonics, different per gear.
    assert_ne!(base.back_profile, base.profile);
    assert_eq!(more.back_profile, base.back_profile);
    assert_ne!(base.back_profile, seeded_phases(7, 3, 1).back_profile);
    assert!((0.0..TAU).contains(&base.back_profile));
}

#[test]
fn phases_are_uniform_on_the_circle() {
    let draws: Vec<f64> = (0..4000)
        .map(|seed| seeded_phases(seed, 1, 1).profile)
        .collect();
    assert!(draws.iter().all(|p| (0.0..TAU).contains(p)));
    // Mean of U(0, 2 pi) is pi with standard error 2 pi / sqrt(12 n) = 0.0287.
    let mean = draws.iter().sum::<f64>() / draws.len() as f64;
    assert!((mean - std::f64::consts::PI).abs() < 4.0 * 0.0287, "{mean}");
    // Circular mean vector length ~ 1/sqrt(n) for uniform phases.
    let (c, s) = draws
        .iter()
        .fold((0.0, 0.0), |(c, s), p| (c + p.cos(), s + p.sin()));
    assert!(c.hypot(s) / (draws.len() as f64) < 4.0 / (draws.len() as f64).sqrt());
}

#[test]
fn invalid_errors_are_rejected_by_name() {
    let pair = pair1();
    let bad = ProfileError {
        form: -1e-6,
        ..ProfileError::NONE
    };
    let err =
        GearErrors::new(&pair.pinion, bad, ProfileError::NONE, IndexError::default()).unwrap_err();
    assert!(err.to_string().contains("profile_form"), "{err}");
    let err =
        GearErrors::new(&pair.pinion, ProfileError::NONE, bad, IndexError::default()).unwrap_err();
    assert!(err.to_string().contains("back_profile_form"), "{err}");
    let bad = IndexError {
        harmonics: vec![Harmonic {
            amplitude: f64::NAN,
            phase: 0.0,
        }],
    };
    let err =
        GearErrors::new(&pair.pinion, ProfileError::NONE, ProfileError::NONE, bad).unwrap_err();
    assert!(err.to_string().contains("index_amplitude"), "{err}");
}
