//! Natural modes: closed-form limit, energy consistency of the matrices, and
//! agreement with the spectrum of a free-vibration simulation.

mod common;

use common::{FREE, IDEAL, NO_BACKLASH, params, released};
use spurdyn_model::modes::{DOF, Flanks};
use spurdyn_model::signal::amplitude_spectrum;

#[test]
fn stiff_shafts_and_bearings_leave_the_three_inertia_gear_chain() {
    // A free motor (torque drive), shafts and bearings far stiffer than the
    // meshes: the drive becomes three
    // rigid groups (motor + gear 1, gears 2 + 3, gear 4 + load) joined by the two
    // mesh springs along their lines of action. Its characteristic equation
    // det(K - w^2 M) = 0 reduces to w^2 (a w^4 - b w^2 + c) = 0.
    let p = params(
        "paper-baseline",
        &[
            IDEAL,
            FREE,
            &[
                "shafts.input.diameter_mm=60",
                "shafts.mid.diameter_mm=60",
                "shafts.output.diameter_mm=400",
                "bearings.stiffness_n_per_m=1e13",
            ],
        ],
    );
    let j = p.inertia;
    let (ia, ib, ic) = (j[0] + j[1], j[2] + j[3], j[4] + j[5]);
    let rb = p.base_radius;
    let (k1, k2) = (p.meshes[0].mean_stiffness, p.meshes[1].mean_stiffness);
    // With u = w^2: M^-1 K has rows (k1 rb1^2/ia, -k1 rb1 rb2/ia, 0),
    // (-k1 rb1 rb2/ib, (k1 rb2^2 + k2 rb3^2)/ib, -k2 rb3 rb4/ib), (0, -k2 rb3 rb4/ic, k2 rb4^2/ic);
    // its trace and second invariant give u^2 - tr u + s2 = 0.
    let (a11, a12) = (k1 * rb[0] * rb[0] / ia, -k1 * rb[0] * rb[1] / ia);
    let (a21, a22, a23) = (
        -k1 * rb[0] * rb[1] / ib,
        (k1 * rb[1] * rb[1] + k2 * rb[2] * rb[2]) / ib,
        -k2 * rb[2] * rb[3] / ib,
    );
    let (a32, a33) = (-k2 * rb[2] * rb[3] / ic, k2 * rb[3] * rb[3] / ic);
    let trace = a11 + a22 + a33;
    let s2 = a11 * a22 - a12 * a21 + a22 * a33 - a23 * a32 + a11 * a33;
    let root = (trace * trace - 4.0 * s2).sqrt();
    let expected =
        [(trace - root) / 2.0, (trace + root) / 2.0].map(|u| u.sqrt() / std::f64::consts::TAU);
    let modes = p.modes().unwrap();
    assert!(modes[0].rigid_body && modes[0].frequency_hz == 0.0);
    assert!(!modes[1].rigid_body);
    for (m, f) in modes[1..3].iter().zip(expected) {
        assert!(
            (m.frequency_hz / f - 1.0).abs() < 1e-3,
            "{} Hz vs closed form {f} Hz",
            m.frequency_hz
        );
    }
}

#[test]
fn stiffness_matrix_stores_the_potential_energy_of_the_force_laws() {
    // 1/2 q^T K q must equal the energy in every spring for any small
    // displacement: shafts 1/2 k twist^2, meshes 1/2 k delta^2, bearings 1/2 k r^2.
    let p = params("paper-baseline", &[IDEAL, NO_BACKLASH, FREE]);
    let lin = p.linearized();
    let q: Vec<f64> = (0..DOF)
        .map(|i| 1e-6 * ((i as f64 * 1.7).sin() + 0.3))
        .collect();
    let quadratic: f64 = (0..DOF)
        .map(|i| {
            (0..DOF)
                .map(|j| q[i] * lin.stiffness[i * DOF + j] * q[j])
                .sum::<f64>()
        })
        .sum::<f64>()
        / 2.0;
    let rb = p.base_radius;
    let k = p.shafts.map(|s| s.stiffness);
    let delta1 = rb[0] * q[1] - rb[1] * q[2] + q[10] - q[11];
    let delta2 = rb[2] * q[3] - rb[3] * q[4] + q[12] - q[13];
    let mut energy = 0.5
        * (k[0] * (q[0] - q[1]).powi(2)
            + k[1] * (q[2] - q[3]).powi(2)
            + k[2] * (q[4] - q[5]).powi(2));
    energy += 0.5
        * (p.meshes[0].mean_stiffness * delta1 * delta1
            + p.meshes[1].mean_stiffness * delta2 * delta2);
    energy += (6..14)
        .map(|i| 0.5 * p.bearings[(i - 6) % 4].stiffness * q[i] * q[i])
        .sum::<f64>();
    assert!((quadratic / energy - 1.0).abs() < 1e-12);
}

#[test]
fn free_vibration_spectrum_peaks_at_the_natural_frequencies() {
    // The ideal, undamped drive held in equilibrium on its drive flanks (a
    // motor torque balancing the load, at rest) and released from a twisted
    // input shaft vibrates in its modes; the spectrum of the input shaft twist
    // must peak at the modal frequencies that participate. The preload (0.24
    // N on pair 1) is sixty times the mesh force the twist adds, so no flank
    // separates and the motion is the linear one.
    let p = params(
        "paper-baseline",
        &[
            IDEAL,
            NO_BACKLASH,
            FREE,
            &[
                "drive={kind=\"torque\",torque_nm=0.0005}",
                "load.torque={kind=\"constant\",torque_nm=0.05}",
            ],
        ],
    );
    let modes = p.modes().unwrap();
    let mut y = p.initial_state(0.0, 0.0, 0.0, 0.0);
    y[1] += 2e-7; // theta1 - theta0: a twisted input shaft
    let mut sim = released(&p, y, 0.0005, 1e-2);
    // Sampled well above the highest mode (91 kHz) so nothing aliases.
    let (rate, n) = (250_000.0, 50_000);
    let mut twist = Vec::with_capacity(n);
    for k in 1..=n {
        sim.advance_to(k as f64 / rate).unwrap();
        twist.push(sim.state_vector()[1]);
        let sample = sim.sample();
        assert!(
            sample.contact1 == 1 && sample.contact2 == 1,
            "left the drive flanks at {k}"
        );
    }
    let spectrum = amplitude_spectrum(&twist, rate).unwrap();
    // The three strongest local maxima.
    let a = &spectrum.amplitudes;
    let mut peaks: Vec<(f64, f64)> = (1..a.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
        .map(|i| (a[i], spectrum.frequencies_hz[i]))
        .collect();
    peaks.sort_by(|x, y| y.0.total_cmp(&x.0));
    let elastic: Vec<f64> = modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.frequency_hz)
        .collect();
    for (_, f) in peaks.iter().take(3) {
        let nearest = elastic
            .iter()
            .map(|m| (m - f).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 2.0 * spectrum.resolution_hz,
            "peak at {f} Hz is {nearest} Hz from every mode: {elastic:?}"
        );
    }
}

#[test]
fn the_back_flanks_give_the_drive_flanks_modes_and_both_stiffen_them() {
    // The bearings are isotropic, and the back line of action is the drive
    // line rotated by 2 alpha': a mesh on its back flanks has the same modes
    // as on its drive flanks (the bearing coordinates rotated), while both
    // flanks at once add a second mesh spring and raise the mesh modes.
    let p = params("paper-baseline", &[IDEAL]);
    let frequencies = |flanks| -> Vec<f64> {
        p.modes_about(flanks)
            .unwrap()
            .iter()
            .map(|m| m.frequency_hz)
            .collect()
    };
    let drive = frequencies([Flanks::Drive; 2]);
    for flanks in [
        [Flanks::Back, Flanks::Back],
        [Flanks::Back, Flanks::Drive],
        [Flanks::Drive, Flanks::Back],
    ] {
        // A symmetric eigensolver resolves eigenvalues (f^2) to round-off of
        // the largest one, so the 1.7 Hz load mode beside 90 kHz mesh modes is
        // good to about 1e-7 of itself: compare f^2 against the largest f^2.
        let largest = drive.iter().fold(0.0f64, |m, f| m.max(f * f));
        for (a, b) in drive.iter().zip(frequencies(flanks)) {
            assert!(
                (a * a - b * b).abs() <= 1e-12 * largest,
                "{flanks:?}: {a} vs {b}"
            );
        }
    }
    let both = frequencies([Flanks::Both, Flanks::Drive]);
    let highest = |f: &[f64]| f.iter().copied().fold(0.0, f64::max);
    assert!(
        highest(&both) > 1.05 * highest(&drive),
        "{both:?} vs {drive:?}"
    );
    // Bearings across the line of action take part only with back contact.
    let across_share = |flanks| {
        p.modes_about(flanks)
            .unwrap()
            .iter()
            .map(|m| m.shape[6..10].iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    assert!(across_share([Flanks::Back; 2]) > 0.0);
}
