//! The study's drive and load laws: a torque drive started in steady state,
//! input-torque shaping against a load sine, and phases locked to a gear's
//! index error.

mod common;

use std::f64::consts::TAU;

use common::{IDEAL, NO_BACKLASH, params};
use spurdyn_model::{DriveParams, IntegratorKind, Sample, Simulation};

/// `t_end` s of `p` on the fast integrator, sampled every millisecond.
fn run(p: &std::sync::Arc<DriveParams>, t_end: f64) -> Vec<Sample> {
    let mut sim = Simulation::new(p.clone(), IntegratorKind::Fast);
    (1..=(t_end * 1e3).round() as usize)
        .map(|k| {
            sim.advance_to(k as f64 * 1e-3).unwrap();
            sim.sample()
        })
        .collect()
}

const TORQUE_DRIVE: &str = "drive={kind=\"torque\",speed_rev_s=1.0}";

/// With no torque given, the torque drive gets the mean load over the ratio:
/// it starts at the nominal speed and, with nothing lost to friction, stays
/// there on average, errors and rattle included.
#[test]
fn a_torque_drive_at_the_nominal_torque_holds_the_nominal_speed() {
    let p = params("paper-baseline", &[&[TORQUE_DRIVE]]);
    let samples = run(&p, 10.0);
    let mean = samples.iter().map(|s| s.omega5_rad_s).sum::<f64>() / samples.len() as f64;
    let nominal = TAU / 100.0;
    assert!(
        ((mean - nominal) / nominal).abs() < 1e-3,
        "mean load speed {mean} against {nominal}"
    );
    assert_eq!(samples[0].m0_nm, 0.05 / 100.0);
}

/// Without errors and backlash a constant torque gives a constant twist:
/// the static compliance chain's under the load.
#[test]
fn a_constant_torque_without_errors_twists_the_drive_statically() {
    let p = params("paper-baseline", &[IDEAL, NO_BACKLASH, &[TORQUE_DRIVE]]);
    let samples = run(&p, 2.0);
    let twist = p.static_equilibrium(0.0, 0.05).q[4];
    assert!(twist < 0.0);
    for s in &samples[500..] {
        assert!(
            ((s.lte_rad - twist) / twist).abs() < 1e-4,
            "LTE {} against the static twist {twist} at {} s",
            s.lte_rad,
            s.t_s
        );
    }
}

/// A slow sine on the input torque and one on the load, in a stiff,
/// backlash-free drive: each twists the drive by what the output shaft
/// transmits, `T = M5 + J5 a5` with the rigid train's acceleration
/// `a5 = (i M0 - M5) / J`, `J` the inertia referred to the output. So the same
/// sine referred through the ratio (`A_in = A_load / i`) does not twist the
/// drive alike: the load's sine is mostly taken up by the load's own inertia,
/// the input's passes to the load. Their twists differ by `J5 / J_in` (`J_in`
/// the rest of the train referred to the output), which the runs show. The
/// rigid split puts all of `J_in` before the output shaft; gear 4 (5 % of
/// `J_in`) sits between mesh and shaft, so the load sine's small twist is
/// predicted to ~1.5 % and the ratio to ~3 % (measured); hence 2 % and 5 %.
#[test]
fn input_and_load_sines_twist_the_drive_by_the_torque_they_transmit() {
    let load_sine = "load.torque={kind=\"sine\",mean_nm=0.5,amplitude_nm=0.2,frequency_cycles_per_rad=0.015915494309189534}";
    let input_sine = "drive={kind=\"torque\",speed_rev_s=1.0,shaping={kind=\"sine\",amplitude_nm=0.002,frequency_cycles_per_rad=0.015915494309189534}}";
    let constant = "load.torque={kind=\"constant\",torque_nm=0.5}";
    let cases = [
        params(
            "paper-baseline",
            &[IDEAL, NO_BACKLASH, &[TORQUE_DRIVE, load_sine]],
        ),
        params(
            "paper-baseline",
            &[IDEAL, NO_BACKLASH, &[constant, input_sine]],
        ),
    ];
    let mut swings = Vec::new();
    for p in &cases {
        let i = p.ratios[2];
        let j_total = p.reflected_inertia * i * i;
        let j5 = p.inertia[5];
        let samples = run(p, 12.0);
        let (mut lo, mut hi, mut worst) = (f64::MAX, f64::MIN, 0.0_f64);
        let mut predicted = Vec::new();
        for s in &samples[2000..] {
            let transmitted = s.m5_nm + j5 * (i * s.m0_nm - s.m5_nm) / j_total;
            let twist = p.static_equilibrium(s.theta0_rad, transmitted).q[4];
            predicted.push(twist);
            worst = worst.max((s.lte_rad - twist).abs());
            lo = lo.min(s.lte_rad);
            hi = hi.max(s.lte_rad);
        }
        let swing = hi - lo;
        let predicted_swing = predicted.iter().copied().fold(f64::MIN, f64::max)
            - predicted.iter().copied().fold(f64::MAX, f64::min);
        assert!(
            worst < 0.02 * predicted_swing,
            "LTE off its quasi-static twist by {worst:e}, swing {predicted_swing:e}"
        );
        swings.push((swing, j5, j_total - j5));
    }
    let [(load, j5, j_in), (input, ..)] = swings[..] else {
        unreachable!()
    };
    let ratio = input / load;
    assert!(
        (ratio / (j5 / j_in) - 1.0).abs() < 0.05,
        "input/load twist {ratio}, J5/J_in {}",
        j5 / j_in
    );
}

/// Static LTE along the input angle.
fn static_lte(p: &DriveParams, angles: impl Iterator<Item = f64>) -> Vec<f64> {
    angles
        .map(|theta| {
            p.static_equilibrium(theta, p.load.torque(theta, 0.0, 0.0))
                .q[4]
        })
        .collect()
}

/// Two gear sets that differ only in gear 1's index phase, by five of its
/// teeth (100 deg, a whole mesh cycle of both pairs): with the load sine
/// locked to gear 1's index harmonic the second is the first turned by
/// those teeth; with the sine on the motor angle it is not.
#[test]
fn a_phase_locked_to_an_index_harmonic_follows_the_gear_set() {
    let only_gear1_index: &[&str] = &[
        "gear2.enable_index_error=false",
        "gear3.enable_index_error=false",
        "gear4.enable_index_error=false",
        "load.torque={kind=\"sine\",mean_nm=0.05,amplitude_nm=0.2,frequency_cycles_per_rad=0.15915494309189535,phase_deg=30.0,phase_reference=\"gear1.index\"}",
    ];
    let set = |psi: f64, reference: &str| {
        let phase = format!("gear1.errors.index_phases_deg=[{psi:?}]");
        let reference = format!("load.torque.phase_reference=\"{reference}\"");
        params(
            "paper-baseline",
            &[only_gear1_index, &[phase.as_str(), reference.as_str()]],
        )
    };
    let shift = TAU * 5.0 / 18.0;
    let angles = || (0..2000).map(|k| 0.01 * k as f64);
    let scale = |lte: &[f64]| {
        lte.iter().copied().fold(f64::MIN, f64::max) - lte.iter().copied().fold(f64::MAX, f64::min)
    };
    for (reference, locked) in [("gear1.index", true), ("motor", false)] {
        let first = static_lte(&set(40.0, reference), angles().map(|a| a + shift));
        let second = static_lte(&set(140.0, reference), angles());
        let worst = first
            .iter()
            .zip(&second)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let relative = worst / scale(&first);
        if locked {
            assert!(
                relative < 1e-9,
                "locked: {relative:e} of the LTE range apart"
            );
        } else {
            assert!(relative > 0.05, "unlocked: only {relative:e} apart");
        }
    }
}

/// A load law given in time and the same law given in the input angle agree
/// when the input turns at a constant speed (prescribed motion at 1 rev/s:
/// theta0 = 2 pi t, so f cycles per radian are 2 pi f cycles per second):
/// the load torque to round-off at every sample (the integrated input
/// angle's, 5e-10 of the amplitude), and the LTE to within each
/// integrator's own error (its distance from the reference at a hundredth of
/// the tolerance), which is what the two laws may differ by: the angle law
/// has a slope in the Jacobian that the time law has not, and ROS2's W holds
/// it. The rattling drive is chaotic, so its runs are compared before
/// round-off grows (0.3 s); the drive without errors and backlash over 3 s.
#[test]
fn a_load_law_in_time_equals_the_same_law_in_angle_at_constant_speed() {
    let prescribed = "drive={kind=\"prescribed_motion\",speed_rev_s=1.0}";
    let in_angle = "load.torque={kind=\"sine\",mean_nm=0.05,amplitude_nm=0.2,frequency_cycles_per_rad=0.3,phase_deg=30}";
    let hz = 0.3 * TAU;
    let in_time = format!(
        "load.torque={{kind=\"sine_in_time\",mean_nm=0.05,amplitude_nm=0.2,frequency_hz={hz},phase_deg=30}}"
    );
    let reference = |scale: f64| IntegratorKind::Reference {
        tolerance_scale: scale,
    };
    for (sets, t_end) in [(&[IDEAL, NO_BACKLASH][..], 3.0_f64), (&[][..], 0.3)] {
        let series = |law: &str, kind: IntegratorKind| -> Vec<Sample> {
            let mut all: Vec<&[&str]> = sets.to_vec();
            let own = [prescribed, law];
            all.push(&own);
            let mut sim = Simulation::new(params("paper-baseline", &all), kind);
            (1..=(t_end * 1e3).round() as usize)
                .map(|k| {
                    sim.advance_to(k as f64 * 1e-3).unwrap();
                    sim.sample()
                })
                .collect()
        };
        let largest = |a: &[Sample], b: &[Sample]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x.lte_rad - y.lte_rad).abs())
                .fold(0.0, f64::max)
        };
        let truth = series(in_angle, reference(0.01));
        for kind in [IntegratorKind::Fast, reference(1.0)] {
            let (angle, time) = (series(in_angle, kind), series(&in_time, kind));
            for (x, y) in angle.iter().zip(&time) {
                assert!(
                    // theta0 is integrated: its round-off over 30 000 steps.
                    (x.m5_nm - y.m5_nm).abs() < 1e-10,
                    "{kind:?} M5 at {} s: {} vs {}",
                    x.t_s,
                    x.m5_nm,
                    y.m5_nm
                );
            }
            let (apart, error) = (largest(&angle, &time), largest(&angle, &truth));
            assert!(
                apart <= error,
                "{kind:?} over {t_end} s: the laws part by {apart:e} rad, the integrator's error is {error:e} rad"
            );
        }
    }
}
