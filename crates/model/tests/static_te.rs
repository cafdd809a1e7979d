//! Static equilibrium against closed forms.

mod common;

use common::{IDEAL, NO_BACKLASH, params};

#[test]
fn ideal_static_deflections_match_the_chain_of_compliances() {
    let p = params("paper-baseline", &[IDEAL, NO_BACKLASH]);
    let m5 = 0.05;
    let point = p.static_equilibrium(0.3, m5);
    let rb = &p.base_radius;
    let [_, i2, i] = p.ratios;
    let k = p.shafts.map(|s| s.stiffness);
    let kb = p.bearings.map(|b| b.stiffness);
    let km = p.meshes.each_ref().map(|m| m.mean_stiffness);
    // Forces through a rigid, loss-free train.
    let f2 = m5 / rb[3];
    let f1 = rb[2] * f2 / rb[1];
    assert!(
        (point.forces[0] / f1 - 1.0).abs() < 1e-14 && (point.forces[1] / f2 - 1.0).abs() < 1e-14
    );
    // Each mesh approaches by F / k.
    assert!((point.approach[0] / (f1 / km[0]) - 1.0).abs() < 1e-9);
    assert!((point.approach[1] / (f2 / km[1]) - 1.0).abs() < 1e-9);
    // The load lags by every compliance, each referred to the output:
    // shafts T/k (input, mid scaled by 1/i and 1/i2), meshes and bearings
    // F (1/k_m + 1/k_bp + 1/k_bw) over the wheel's base radius.
    let t1 = m5 / i;
    let t2 = m5 / i2;
    let lag = t1 / k[0] / i
        + f1 * (1.0 / km[0] + 1.0 / kb[0] + 1.0 / kb[1]) / rb[1] / i2
        + t2 / k[1] / i2
        + f2 * (1.0 / km[1] + 1.0 / kb[2] + 1.0 / kb[3]) / rb[3]
        + m5 / k[2];
    assert!(
        (point.lte() / -lag - 1.0).abs() < 1e-9,
        "{} vs {}",
        point.lte(),
        -lag
    );
}

#[test]
fn unloaded_static_te_is_the_kinematic_error_at_the_backlash_limit() {
    // With errors on and no load, each mesh sits where its smallest gap closes:
    // delta = min_k e_k + beta; for an ideal drive only the backlash remains.
    let p = params("paper-baseline", &[IDEAL]);
    let point = p.static_equilibrium(1.0, 0.0);
    let beta = p.meshes.each_ref().map(|m| m.beta);
    assert!(
        (point.approach[0] - beta[0]).abs() < 1e-18 && (point.approach[1] - beta[1]).abs() < 1e-18
    );
    let rb = &p.base_radius;
    let expected = -(beta[0] / rb[1] / p.ratios[1] + beta[1] / rb[3]);
    assert!((point.lte() - expected).abs() < 1e-15);
}

#[test]
fn reversing_the_load_crosses_the_backlash() {
    // Ideal gears, constant stiffness: from +M to -M the load angle moves by the
    // two compliances' lag twice plus the full backlash of both pairs, referred
    // to the output: 2 beta1 / (rb2 i2) + 2 beta2 / rb4.
    let p = params("paper-baseline", &[IDEAL]);
    let m5 = 0.05;
    let (ahead, behind) = (
        p.static_equilibrium(0.0, -m5),
        p.static_equilibrium(0.0, m5),
    );
    let rb = &p.base_radius;
    let beta = p.meshes.each_ref().map(|m| m.beta);
    let backlash = 2.0 * beta[0] / (rb[1] * p.ratios[1]) + 2.0 * beta[1] / rb[3];
    let stiff = params("paper-baseline", &[IDEAL, common::NO_BACKLASH]);
    let elastic =
        stiff.static_equilibrium(0.0, -m5).lte() - stiff.static_equilibrium(0.0, m5).lte();
    let shift = ahead.lte() - behind.lte();
    assert!(
        (shift - (backlash + elastic)).abs() < 1e-12 * shift.abs(),
        "{shift} vs {}",
        backlash + elastic
    );
    // Reversed, every pair presses on its back flanks alone.
    for (m, beta) in beta.iter().enumerate() {
        assert!(ahead.forces[m] < 0.0 && ahead.back_approach[m] < -beta);
        assert_eq!(ahead.sides[m].drive, 0.0);
        assert_eq!(ahead.sides[m].back, ahead.forces[m]);
    }
}

#[test]
fn a_reversed_load_mirrors_the_forward_static_te_on_the_back_flanks() {
    // No errors, constant stiffness: the back flanks are the drive flanks
    // mirrored about the line of centres and the bearings are isotropic, so
    // -M gives exactly the opposite of every rotation +M gives; the bearings
    // yield along n' instead of n (the same length, across the drive line too).
    let p = params("paper-baseline", &[IDEAL]);
    for theta in [0.0, 0.37, 4.1] {
        let (forward, reversed) = (
            p.static_equilibrium(theta, 0.05),
            p.static_equilibrium(theta, -0.05),
        );
        for b in 0..5 {
            let (a, r) = (forward.q[b], reversed.q[b]);
            assert!((a + r).abs() <= 1e-12 * a.abs(), "q{}: {a} vs {r}", b + 1);
        }
        for g in 0..4 {
            assert_eq!(forward.x[g], 0.0);
            let (along, back) = (forward.y[g].abs(), reversed.x[g].hypot(reversed.y[g]));
            assert!(
                (along - back).abs() <= 1e-12 * along,
                "gear {}: {along} vs {back}",
                g + 1
            );
            assert!(reversed.x[g] != 0.0);
        }
    }
}

#[test]
fn the_back_flanks_run_through_the_drive_flanks_stiffness_backwards() {
    // With no errors each side's pressing stiffness is its slots' k_t w summed.
    // The back side's, as the pinion turns forward, is the drive side's run
    // backwards in time: K_back(theta) = K_drive(c - theta) with c fixed by
    // the back flanks' roll constant, for the PEM's varying k(u).
    let p = params(
        "paper-baseline",
        &[&[
            "gear1.enable_profile_error=false",
            "gear2.enable_profile_error=false",
            "gear1.enable_index_error=false",
            "gear2.enable_index_error=false",
            "pair1.initial_mesh_phase_um=37",
        ]],
    );
    let mesh = &p.meshes[0];
    let pair = &p.geometry.pairs[0];
    let z = f64::from(pair.pinion.teeth);
    let pitch_angle = std::f64::consts::TAU / z;
    // xi(theta) = theta z / 2 pi + u0 / pb and the back fraction is
    // (C - 2 s_A) / pb - xi(theta): the mirror image is at c - theta.
    let u0 = 37e-6 / pair.base_pitch;
    let d = (mesh.map.back_roll_constant() - 2.0 * pair.contact_start) / pair.base_pitch;
    let c = (d - 2.0 * u0) * pitch_angle;
    // Deep on both sides, every slot on the path presses.
    let deep = spurdyn_model::mesh::Sides {
        drive: 1e-3,
        back: -1e-3,
    };
    let (mut varied, mut worst) = (0.0f64, 0.0f64);
    let n = 997;
    for j in 0..n {
        let theta = 3.0 + pitch_angle * j as f64 / n as f64;
        let back = mesh.static_springs(mesh.positions(theta, 0.0), deep).back.1;
        let drive = mesh
            .static_springs(mesh.positions(c - theta, 0.0), deep)
            .drive
            .1;
        worst = worst.max((back - drive).abs() / drive);
        varied = varied.max((back / mesh.mean_stiffness - 1.0).abs());
    }
    assert!(varied > 0.1, "k(u) should vary over the cycle: {varied}");
    assert!(worst < 1e-9, "worst relative difference {worst:e}");
}

#[test]
fn per_pair_and_weighted_agree_when_all_slots_carry_the_same_error() {
    // The two formulations (docs/model.md, "The dynamic model") are identical when all slots carry the
    // same error; with the errors off they must give the same static point.
    let per_pair = params("paper-baseline", &[IDEAL]);
    let weighted = params("paper-baseline", &[IDEAL, &["mesh.contact=weighted"]]);
    for theta in [0.0, 0.4, 2.9] {
        let (a, b) = (
            per_pair.static_equilibrium(theta, 0.05),
            weighted.static_equilibrium(theta, 0.05),
        );
        assert!(
            (a.lte() - b.lte()).abs() < 1e-15,
            "{} vs {}",
            a.lte(),
            b.lte()
        );
    }
}
