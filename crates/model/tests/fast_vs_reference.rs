//! The fast integrator against the reference, and its Jacobian against finite
//! differences.

mod common;

use common::{IDEAL, params};
use spurdyn_model::system::{Matrix, STATES};
use spurdyn_model::{Inputs, IntegratorKind, Simulation};

fn lte(preset: &str, kind: IntegratorKind, t_end: f64) -> Vec<(f64, f64)> {
    let p = params(preset, &[]);
    let mut sim = Simulation::new(p, kind);
    (1..=(t_end * 1000.0) as usize)
        .map(|k| {
            sim.advance_to(k as f64 * 1e-3).unwrap();
            (sim.time(), sim.sample().lte_rad)
        })
        .collect()
}

#[test]
fn fast_agrees_with_reference_on_lte_to_half_a_percent_of_peak_to_peak() {
    // From 0.1 s to 0.6 s both presets' LTE histories agree to 0.5 % of their
    // peak-to-peak at every sample (measured on the two-sided mesh with 50 us
    // coarse steps: at most 0.10 % for both). Later the rattling response amplifies any perturbation:
    // by 0.7-1 s the fast run is 0.4-0.9 % away (the reference at a tenth of
    // its tolerances 0.02-0.11 %), so histories are compared only where they
    // are determined and the rest in distribution (`cargo xtask accuracy`).
    for preset in ["paper-baseline", "paper-optimized"] {
        let reference = lte(preset, IntegratorKind::REFERENCE, 0.6);
        let fast = lte(preset, IntegratorKind::Fast, 0.6);
        let window = |s: &[(f64, f64)]| {
            s.iter()
                .filter(|(t, _)| *t >= 0.1)
                .map(|(_, v)| *v)
                .collect::<Vec<_>>()
        };
        let (r, f) = (window(&reference), window(&fast));
        let pp = r.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
            - r.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        let worst = r
            .iter()
            .zip(&f)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 0.005 * pp,
            "{preset}: max |dLTE| = {worst:e} rad, {:.3} % of p-p {pp:e}",
            100.0 * worst / pp
        );
    }
}

#[test]
fn jacobian_matches_finite_differences_inside_a_branch_on_either_flank() {
    // Ideal gears with constant stiffness (no slow position dependence), loaded
    // and moving: every column of the analytic Jacobian against central
    // differences of the right-hand side, with the load forward (drive flanks)
    // and reversed (back flanks, along the other line of action).
    let across = [6, 7, 8, 9, 20, 21, 22, 23];
    for mean in [0.05, -0.05] {
        let load = format!(
            "load.torque={{kind=\"sine\",mean_nm={mean},amplitude_nm=0.02,frequency_cycles_per_rad=0.3}}"
        );
        let p = params("paper-baseline", &[IDEAL, &[load.as_str()]]);
        let mut y = p.initial_state(0.0, 0.7, p.omega_ref, 0.0);
        for (i, v) in y.iter_mut().enumerate().skip(15).take(13) {
            *v += 1e-6 * (i as f64).sin();
        }
        let inputs = Inputs {
            motor_torque: 0.0,
            load_torque: 0.0,
            omega_ref: p.omega_ref,
        };
        let branches = p.branches(&y);
        let expected = if mean > 0.0 { 1 } else { -1 };
        assert!(
            branches.iter().all(|b| b.contact() == expected),
            "{branches:?}"
        );
        let mut jac: Matrix = [0.0; STATES * STATES];
        p.jacobian(&y, &inputs, &mut jac);
        // The translations across the drive lines of action (x1..x4 and
        // their rates) couple to the rest only through back-flank contact.
        let coupled = (0..STATES).any(|r| {
            (0..STATES)
                .any(|c| across.contains(&r) != across.contains(&c) && jac[r * STATES + c] != 0.0)
        });
        assert_eq!(coupled, mean < 0.0, "load {mean}");
        // Central differences carry round-off of the row's size over h: compare
        // each entry to 1e-6 of its row's largest entry.
        let row_scale: Vec<f64> = (0..STATES)
            .map(|r| {
                jac[r * STATES..(r + 1) * STATES]
                    .iter()
                    .fold(0.0, |m: f64, v| m.max(v.abs()))
            })
            .collect();
        for c in 0..STATES {
            let h = 1e-9 * y[c].abs().max(1e-6);
            let (mut up, mut down) = (y, y);
            up[c] += h;
            down[c] -= h;
            let (mut fu, mut fd) = ([0.0; STATES], [0.0; STATES]);
            p.derivative(0.0, &up, &inputs, &mut fu);
            p.derivative(0.0, &down, &inputs, &mut fd);
            for r in 0..STATES {
                let fd_value = (fu[r] - fd[r]) / (2.0 * h);
                let analytic = jac[r * STATES + c];
                assert!(
                    (fd_value - analytic).abs() <= 1e-6 * row_scale[r],
                    "load {mean}: d f{r} / d y{c}: {analytic} vs {fd_value}"
                );
            }
        }
    }
}

#[test]
fn positions_depend_only_on_rates_in_every_drive_mode() {
    // The fast integrator eliminates the positions from its linear systems,
    // which needs d(position')/d(position) = 0: check it for each drive law.
    let drives = [
        "drive={kind=\"speed_servo\",speed_rev_s=0.005}",
        "drive={kind=\"torque\",torque_nm=0.001}",
        "drive={kind=\"prescribed_motion\",speed_rev_s=0.005}",
    ];
    let positions: Vec<usize> = (0..14).chain([28]).collect();
    for drive in drives {
        let p = params("paper-baseline", &[&[drive]]);
        let y = p.initial_state(0.0, 0.3, p.omega_ref, 0.0);
        let inputs = Inputs {
            motor_torque: 0.001,
            load_torque: 0.0,
            omega_ref: p.omega_ref,
        };
        let mut jac: Matrix = [0.0; STATES * STATES];
        p.jacobian(&y, &inputs, &mut jac);
        for &r in &positions {
            for &c in &positions {
                assert_eq!(jac[r * STATES + c], 0.0, "{drive}: ({r}, {c})");
            }
        }
    }
}

/// The derivative and the branch from one evaluation of the springs (what
/// the fast integrator takes at a step's end) are, bit for bit, the
/// derivative and the branch taken apart: along a rattling run, at every
/// millisecond, every contact state included.
#[test]
fn the_derivative_with_its_branch_is_the_two_apart() {
    let p = params("paper-baseline", &[]);
    let mut sim = spurdyn_model::Simulation::new(p.clone(), spurdyn_model::IntegratorKind::Fast);
    let mut contacts = std::collections::BTreeSet::new();
    for k in 1..=2000 {
        sim.advance_to(k as f64 * 1e-3).unwrap();
        let y = *sim.state_vector();
        let inputs = Inputs::nominal(&p);
        let (mut apart, mut together) =
            ([0.0; spurdyn_model::STATES], [0.0; spurdyn_model::STATES]);
        p.derivative(sim.time(), &y, &inputs, &mut apart);
        let (_, branches) = p.derivative_and_branches(sim.time(), &y, &inputs, &mut together);
        assert_eq!(apart.map(f64::to_bits), together.map(f64::to_bits));
        assert_eq!(branches, p.branches(&y));
        contacts.extend(branches.map(|b| b.contact()));
    }
    assert!(contacts.len() >= 3, "{contacts:?}");
}
