//! The two-sided mesh against the one-sided model it replaced, where the two
//! must agree: drives that never touch a back flank. The pinned numbers are
//! the one-sided model's (commit ace65e9, `spurdyn simulate ... --integrator
//! reference --tolerance-scale 0.01 --t-end 2`, window [1, 2] s).

mod common;

use common::params;
use spurdyn_model::metrics::Accumulator;
use spurdyn_model::{DriveParams, IntegratorKind, Simulation};

/// LTE peak-to-peak, RMS and mean over [settle, t_end] of a reference run at
/// a hundredth of its tolerances, and whether any sample saw a back flank.
fn run(p: &std::sync::Arc<DriveParams>) -> ([f64; 3], bool) {
    let kind = IntegratorKind::Reference {
        tolerance_scale: 0.01,
    };
    let mut sim = Simulation::new(p.clone(), kind);
    let mut acc = Accumulator::new(p, p.settle, p.t_end);
    let n = (p.t_end * p.output_rate).round() as u64;
    let mut back = false;
    for k in 0..=n {
        sim.advance_to(k as f64 / p.output_rate).unwrap();
        let sample = sim.sample();
        back |= sample.contact1 < 0 || sample.contact2 < 0 || sample.contact1 == 2;
        acc.push(&sample);
    }
    let m = acc.metrics(p.output_rate).unwrap();
    ([m.lte_pp_rad, m.lte_rms_rad, m.lte_mean_rad], back)
}

const NO_PROFILE_ERRORS: [&str; 4] = [
    "gear1.enable_profile_error=false",
    "gear2.enable_profile_error=false",
    "gear3.enable_profile_error=false",
    "gear4.enable_profile_error=false",
];

#[test]
fn index_errors_only_and_no_back_contact_give_the_one_sided_results() {
    // 40 um of backlash, a torque drive and a 2 N m load: the meshes never
    // leave their drive flanks, the back flanks never come near, and index
    // errors are the same on both models' drive flanks.
    let mut edits: Vec<&str> = NO_PROFILE_ERRORS.to_vec();
    edits.extend([
        "pair1.normal_backlash_um=40",
        "pair2.normal_backlash_um=40",
        "drive={kind=\"torque\",speed_rev_s=1}",
        "load.torque={kind=\"constant\",torque_nm=2.0}",
        "run.t_end_s=2",
    ]);
    let p = params("paper-baseline", &[&edits]);
    let ([pp, rms, mean], back) = run(&p);
    assert!(!back);
    let one_sided = [
        0.0001832597395987669,
        3.914629921711961e-05,
        -0.0005268681295816226,
    ];
    for (name, (new, old)) in ["p-p", "RMS", "mean"]
        .iter()
        .zip([pp, rms, mean].iter().zip(one_sided))
    {
        assert!(
            (new - old).abs() <= 1e-9 * one_sided[0],
            "{name}: {new} vs {old}"
        );
    }
}

#[test]
fn the_centred_profile_slope_moves_only_the_mean_of_a_stiff_drive() {
    // 75 N m: neither mesh leaves its drive flank. The centred slope takes
    // fHa / 2 off every drive-flank error of every gear: pair m's contact
    // closes Delta_m = (fHa_p + fHa_w) / 2 sooner, the load leads by Delta_1 /
    // (rb2 i2) + Delta_2 / rb4 more, and nothing else changes, once pair 2's
    // mesh phase is moved back by the rb3 Delta_1 / rb2 that pair 1's shift
    // turns its pinion through.
    let base = params("paper-baseline", &[]);
    let slope = |g: usize| base.geometry.gears[g].errors.profile.slope;
    let rb = base.base_radius;
    let delta = [(slope(0) + slope(1)) / 2.0, (slope(2) + slope(3)) / 2.0];
    let offset = delta[0] / (rb[1] * base.ratios[1]) + delta[1] / rb[3];
    let phase_um = -rb[2] * delta[0] / rb[1] * 1e6;
    let phase = format!("pair2.initial_mesh_phase_um={phase_um}");
    let p = params(
        "paper-baseline",
        &[&[
            "load.torque={kind=\"constant\",torque_nm=75.0}",
            "run.t_end_s=2",
            phase.as_str(),
        ]],
    );
    let ([pp, rms, mean], back) = run(&p);
    assert!(!back);
    let one_sided = [
        0.00025241511336694493,
        6.008675475745396e-05,
        -0.007086618804938985,
    ];
    let tolerance = 1e-9 * one_sided[0];
    assert!(
        (pp - one_sided[0]).abs() <= tolerance,
        "p-p {pp} vs {}",
        one_sided[0]
    );
    assert!(
        (rms - one_sided[1]).abs() <= tolerance,
        "RMS {rms} vs {}",
        one_sided[1]
    );
    assert!(
        (mean - one_sided[2] - offset).abs() <= tolerance,
        "mean moved by {} against the computed {offset}",
        mean - one_sided[2]
    );
}
