//! Energy conservation of the undamped, unforced drive: without backlash, and
//! rattling between both flanks through its backlash.

mod common;

use common::{FREE, IDEAL, NO_BACKLASH, params, released};
use spurdyn_model::{DriveParams, STATES};

/// The undamped drive's energy at `y` with ideal gears at constant mesh
/// stiffness: kinetic, shafts', bearings' and each mesh's, which is
/// `k (delta - beta)^2 / 2` while its drive flanks press (drive approach
/// beyond the half backlash) and `k (delta' + beta)^2 / 2` while its back
/// flanks do (back approach, along n', below minus it); piecewise quadratic.
fn energy(p: &DriveParams, y: &[f64; STATES]) -> f64 {
    let [i1, _, i] = p.ratios;
    let r = [1.0, i1, i1, i, i];
    let rb = p.base_radius;
    let k = p.shafts.map(|s| s.stiffness);
    let v = &y[14..28];
    let mut kinetic = 0.5 * p.inertia[0] * v[0] * v[0];
    for b in 0..5 {
        let omega = v[0] / r[b] + v[1 + b];
        kinetic += 0.5 * p.inertia[1 + b] * omega * omega;
    }
    for g in 0..4 {
        kinetic += 0.5 * p.mass[g] * (v[6 + g].powi(2) + v[10 + g].powi(2));
    }
    let mut potential =
        0.5 * (k[0] * y[1].powi(2) + k[1] * (y[2] - y[3]).powi(2) + k[2] * (y[4] - y[5]).powi(2));
    for m in 0..2 {
        let (pinion, wheel) = (2 * m, 2 * m + 1);
        let mesh = &p.meshes[m];
        let [nx, ny] = mesh.back_line;
        let turning = rb[pinion] * y[1 + pinion] - rb[wheel] * y[1 + wheel];
        let along = y[10 + pinion] - y[10 + wheel];
        let across = y[6 + pinion] - y[6 + wheel];
        let drive = turning + along - mesh.beta;
        let back = turning + ny * along + nx * across + mesh.beta;
        potential += 0.5 * mesh.mean_stiffness * (drive.max(0.0).powi(2) + back.min(0.0).powi(2));
    }
    for g in 0..4 {
        potential += 0.5 * p.bearings[g].stiffness * (y[6 + g].powi(2) + y[10 + g].powi(2));
    }
    kinetic + potential
}

#[test]
fn undamped_free_drive_conserves_energy_over_1000_periods_of_its_slowest_mode() {
    // Ideal gears, no backlash, constant stiffness: a linear conservative system.
    // A light load and stiff output side raise the slowest elastic mode to
    // ~4.9 kHz so that 1000 of its periods take 0.2 s of simulated time.
    let p = params(
        "paper-baseline",
        &[
            IDEAL,
            NO_BACKLASH,
            FREE,
            &[
                "load.inertia_kg_m2=1e-5",
                "shafts.output.diameter_mm=60",
                "shafts.mid.diameter_mm=8",
                "gear4.body={kind=\"explicit\",mass_kg=0.05,inertia_kg_m2=1e-5}",
            ],
        ],
    );
    let modes = p.modes().unwrap();
    let slowest = modes.iter().find(|m| !m.rigid_body).unwrap();
    // Start in the slowest elastic mode's shape (absolute coordinates), at rest.
    let [i1, _, i] = p.ratios;
    let r = [1.0, i1, i1, i, i];
    let phi: Vec<f64> = slowest.shape.iter().map(|v| 1e-3 * v).collect();
    let mut y = [0.0; STATES];
    y[0] = phi[0];
    for b in 0..5 {
        y[1 + b] = phi[1 + b] - phi[0] / r[b];
    }
    y[6..14].copy_from_slice(&phi[6..14]);

    let energy = |y: &[f64; STATES]| energy(&p, y);
    let e0 = energy(&y);
    // The energy error of an explicit method is its accumulated truncation
    // error, a steady drift from the slow mode's (h w)^6 amplitude error: over
    // the 1000 periods it is 5.1e-8 at 1e-4 of the default tolerances and
    // 5.2e-9 at 1e-5 of them.
    let mut sim = released(&p, y, 0.0, 1e-5);
    let period = 1.0 / slowest.frequency_hz;
    let mut worst: f64 = 0.0;
    for k in 1..=1000 {
        sim.advance_to(k as f64 * period).unwrap();
        worst = worst.max((energy(sim.state_vector()) / e0 - 1.0).abs());
    }
    assert!(worst < 1e-8, "worst relative energy change {worst:e}");
}

#[test]
fn a_free_rattle_between_both_flanks_conserves_energy_over_many_impacts() {
    // Ideal gears at constant stiffness in their backlash, nothing damped or
    // driven: pinion 1 thrown forward hits its drive flanks, rebounds across
    // the backlash onto its back flanks (along the other line of action, so
    // the bearings across it take the impact too), and so on. Every impact is
    // elastic; the energy changes only by the integrator's error, which falls
    // with its tolerance (measured: worst 1.5e-6 at 1e-3 of the default
    // tolerances, 2.0e-7 at 1e-4, under 1e-7 at 1e-5 over 150-300 contact
    // changes a pair).
    // Pair 2 with 4 um of backlash: the mid shaft's swing, which pair 1's
    // impacts keep taking away, spans a few micrometres along its line.
    let p = params(
        "paper-baseline",
        &[IDEAL, FREE, &["pair2.normal_backlash_um=4"]],
    );
    let mut y = [0.0; STATES];
    // The mid shaft turning back at 5 mm/s along pair 2's line of action and
    // pinion 1 sliding forward at 10 mm/s along pair 1's: each backlash is
    // crossed in about a millisecond.
    let rb = p.base_radius;
    let mid = -5e-3 / rb[2];
    y[14 + 2] = mid;
    y[14 + 3] = mid;
    y[14 + 1] = (1e-2 + rb[1] * mid) / rb[0];
    let e0 = energy(&p, &y);
    let mut sim = released(&p, y, 0.0, 1e-5);
    let (mut worst, mut back_contacts) = (0.0f64, [0; 2]);
    for k in 1..=2000 {
        sim.advance_to(k as f64 * 5e-5).unwrap();
        let state = sim.state_vector();
        worst = worst.max((energy(&p, state) / e0 - 1.0).abs());
        let sample = sim.sample();
        back_contacts[0] += usize::from(sample.contact1 == -1);
        back_contacts[1] += usize::from(sample.contact2 == -1);
    }
    let changes = sim.stats().contact_changes;
    assert!(
        changes.iter().all(|&c| c > 50) && back_contacts.iter().all(|&b| b > 0),
        "a rattle: {changes:?} contact changes, {back_contacts:?} samples on the back flanks"
    );
    assert!(
        worst < 1e-7,
        "worst relative energy change {worst:e} over {changes:?} contact changes"
    );
}
