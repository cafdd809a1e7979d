//! Time integration: determinism, save/restore, quasi-static limit, backlash.

mod common;

use common::{IDEAL, params};
use spurdyn_model::{IntegratorKind, Simulation, SimulationState};

fn run_to(sim: &mut Simulation, t_end: f64, dt: f64) -> Vec<f64> {
    let mut lte = Vec::new();
    let start = (sim.time() / dt).round() as usize;
    let steps = (t_end / dt).round() as usize;
    for k in start + 1..=steps {
        sim.advance_to(k as f64 * dt).unwrap();
        lte.push(sim.sample().lte_rad);
    }
    lte
}

#[test]
fn a_run_split_and_restored_equals_the_unsplit_run_bit_for_bit() {
    for kind in [IntegratorKind::REFERENCE, IntegratorKind::Fast] {
        split_and_restore(kind);
    }
}

fn split_and_restore(kind: IntegratorKind) {
    let p = params("paper-baseline", &[]);
    let mut whole = Simulation::new(p.clone(), kind);
    let full = run_to(&mut whole, 0.02, 1e-3);

    let mut first = Simulation::new(p.clone(), kind);
    let mut split = run_to(&mut first, 0.01, 1e-3);
    let saved = serde_json::to_string(&first.save()).unwrap();
    drop(first);
    let state: SimulationState = serde_json::from_str(&saved).unwrap();
    let mut second = Simulation::restore(p, state).unwrap();
    split.extend(run_to(&mut second, 0.02, 1e-3));

    assert_eq!(full.len(), split.len());
    for (a, b) in full.iter().zip(&split) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    assert_eq!(
        whole.state_vector().map(f64::to_bits),
        second.state_vector().map(f64::to_bits)
    );
    assert_eq!(whole.stats(), second.stats());
}

#[test]
fn same_scenario_same_bits() {
    let p = params("paper-baseline", &[]);
    let a = run_to(
        &mut Simulation::new(p.clone(), IntegratorKind::REFERENCE),
        0.005,
        1e-3,
    );
    let b = run_to(
        &mut Simulation::new(p, IntegratorKind::REFERENCE),
        0.005,
        1e-3,
    );
    assert_eq!(
        a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
}

/// Profile errors only, seen through the weighted mesh with long entry ramps:
/// the static TE is then smooth in the input angle (index errors and per-pair
/// contacts make it jump at every tooth entry, which no finite speed follows).
const SMOOTH_ERRORS: &[&str] = &[
    "gear1.enable_index_error=false",
    "gear2.enable_index_error=false",
    "gear3.enable_index_error=false",
    "gear4.enable_index_error=false",
    "mesh.contact=weighted",
    "mesh.entry_smoothing=0.25",
];

/// Worst |DTE - STE| and the STE span over `window` (s) at input speed `rev_s`.
fn quasi_static_deviation(rev_s: f64, window: (f64, f64)) -> (f64, f64) {
    let speed = format!("drive.speed_rev_s={rev_s}");
    let p = params("paper-baseline", &[SMOOTH_ERRORS, &[speed.as_str()]]);
    let mut sim = Simulation::new(p.clone(), IntegratorKind::REFERENCE);
    let (mut worst, mut lo, mut hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    let n = 40;
    for k in 0..=n {
        sim.advance_to(window.0 + (window.1 - window.0) * k as f64 / n as f64)
            .unwrap();
        let s = sim.sample();
        let ste = p.static_equilibrium(s.theta0_rad, 0.05).lte();
        worst = worst.max((s.lte_rad - ste).abs());
        (lo, hi) = (lo.min(ste), hi.max(ste));
    }
    (worst, hi - lo)
}

#[test]
fn at_very_low_speed_the_dynamic_te_follows_the_loaded_static_te() {
    // Inertial and damping forces vanish with the speed, so the dynamic LTE must
    // approach the static equilibrium at the same input angle: at 0.00125 rev/s
    // within 1 % of the static variation, and closer than at four times the speed.
    let window = (1.0, 3.0);
    let (slow, span) = quasi_static_deviation(0.00125, window);
    let (fast, _) = quasi_static_deviation(0.005, window);
    assert!(span > 1e-6, "the window must see the error vary ({span})");
    assert!(
        slow < 0.01 * span,
        "worst |DTE - STE| = {slow:e} rad over a static span of {span:e} rad"
    );
    assert!(slow < 0.5 * fast, "slow {slow:e} vs fast {fast:e}");
}

#[test]
fn a_load_reversal_moves_both_meshes_to_the_back_flank() {
    // Ideal gears, slow prescribed drive, well damped, a light load (a 50 kg m2 wing
    // rattles in the backlash for seconds after each reversal), the load torque
    // flips sign (a sine about zero): each reversal is a contact change on both
    // pairs, and at the load's extremes the LTE sits where the static equilibrium
    // puts it, the two apart by the backlash of both pairs plus the elastic lag.
    let p = params(
        "paper-baseline",
        &[
            IDEAL,
            &[
                "drive={kind=\"prescribed_motion\",speed_rev_s=0.05}",
                "load.inertia_kg_m2=0.01",
                "shafts.output.damping_ratio=0.7",
                "mesh.damping_ratio=0.5",
                "load.torque={kind=\"sine\",mean_nm=0.0,amplitude_nm=0.05,frequency_cycles_per_rad=0.5,phase_deg=90.0}",
            ],
        ],
    );
    let mut sim = Simulation::new(p.clone(), IntegratorKind::REFERENCE);
    let mut flanks = std::collections::BTreeSet::new();
    // theta0 = 0.314 t; the load (period 2 rad of input, 6.37 s) starts at +A
    // and reaches -A at theta0 = 1 rad, t = 3.18 s, +A again at 6.37 s.
    let t_min = 1.0 / p.omega_ref;
    let mut at_min = None;
    for k in 1..=640 {
        let t = k as f64 * 0.01;
        sim.advance_to(t).unwrap();
        let s = sim.sample();
        flanks.insert((s.contact1, s.contact2));
        if at_min.is_none() && t >= t_min {
            at_min = Some(s);
        }
    }
    let last = sim.sample();
    assert!(
        flanks.contains(&(1, 1)) && flanks.contains(&(-1, -1)),
        "{flanks:?}"
    );
    let stats = sim.stats();
    assert!(
        stats.contact_changes[0] >= 2 && stats.contact_changes[1] >= 2,
        "{stats:?}"
    );
    let at_min = at_min.unwrap();
    let swing = at_min.lte_rad - last.lte_rad;
    let expected = p.static_equilibrium(at_min.theta0_rad, at_min.m5_nm).lte()
        - p.static_equilibrium(last.theta0_rad, last.m5_nm).lte();
    let rb = &p.base_radius;
    let beta = p.meshes.each_ref().map(|m| m.beta);
    let backlash = 2.0 * beta[0] / (rb[1] * p.ratios[1]) + 2.0 * beta[1] / rb[3];
    assert!(
        expected > backlash,
        "static swing {expected:e}, backlash {backlash:e}, at_min {at_min:?}, last {last:?}"
    );
    assert!(
        (swing / expected - 1.0).abs() < 0.02,
        "swing {swing:e}, static {expected:e}, backlash {backlash:e}"
    );
}

#[test]
fn an_external_load_held_from_the_start_equals_the_same_constant_load() {
    // A co-simulation host starts the drive in equilibrium under the load
    // torque it supplies: that must be the run of the same constant load.
    let constant = params("paper-baseline", &[]);
    let external = params("paper-baseline", &[&["load.torque={kind=\"external\"}"]]);
    let mut a = Simulation::new(constant, IntegratorKind::Fast);
    let mut inputs = spurdyn_model::Inputs::nominal(&external);
    inputs.load_torque = 0.05;
    let mut b = Simulation::at_equilibrium(external, IntegratorKind::Fast, 0.0, inputs);
    assert_eq!(a.sample(), b.sample());
    let (la, lb) = (run_to(&mut a, 0.05, 1e-3), run_to(&mut b, 0.05, 1e-3));
    assert_eq!(la, lb);
    assert!(la.iter().any(|v| *v != la[0]), "the run must move");
}

#[test]
fn a_run_may_start_at_any_time() {
    // Time enters the equations nowhere: a run started at t0 is the run from 0
    // shifted by t0. Not to round-off: the fast integrator's fine-step window
    // ends at an absolute time, so where it ends relative to the step grid (one
    // step more or less) moves with t0; that is a difference of the size of
    // the local truncation error, measured at 5e-6 of the LTE after 20 ms. A
    // start time that leaked into the equations, or a run that ignored t0,
    // would be off by the whole signal. Measured on the drive with Sainsot's
    // foundation term; on the default fe one the first millisecond already
    // differs by 3.4e-5 of the LTE, seven times more, not yet traced.
    let p = params("paper-baseline", &[&["mesh.foundation=\"sainsot\""]]);
    let inputs = spurdyn_model::Inputs::nominal(&p);
    let mut a = Simulation::at_equilibrium(p.clone(), IntegratorKind::Fast, 0.0, inputs);
    let mut b = Simulation::at_equilibrium(p, IntegratorKind::Fast, 0.5, inputs);
    assert_eq!(b.time(), 0.5);
    for k in 1..=20 {
        let dt = k as f64 * 1e-3;
        a.advance_to(dt).unwrap();
        b.advance_to(0.5 + dt).unwrap();
        let (sa, sb) = (a.sample(), b.sample());
        assert!(
            (sa.lte_rad - sb.lte_rad).abs() < 2e-5 * sa.lte_rad.abs(),
            "{k}: {} vs {}",
            sa.lte_rad,
            sb.lte_rad
        );
    }
}

/// A saved state altered after the fact is refused with what is wrong, for
/// both integrators, instead of being integrated (or panicking in a solve).
#[test]
fn an_altered_saved_state_is_refused() {
    let p = params("paper-baseline", &[]);
    for (kind, name) in [
        (IntegratorKind::Fast, "fast"),
        (IntegratorKind::REFERENCE, "reference"),
    ] {
        let mut sim = Simulation::new(p.clone(), kind);
        run_to(&mut sim, 0.005, 1e-3);
        let saved = serde_json::to_value(sim.save()).unwrap();
        let restore = |v: &serde_json::Value| {
            let state: SimulationState = serde_json::from_value(v.clone()).unwrap();
            Simulation::restore(p.clone(), state).map(|_| ())
        };
        assert_eq!(restore(&saved), Ok(()));
        let mut moved = saved.clone();
        moved["integrator"][name]["y"][3] = serde_json::json!(0.123);
        let e = restore(&moved).unwrap_err();
        assert!(e.contains("stored derivative"), "{name}: {e}");
        // Inputs the stored derivative was not computed with.
        let mut input = saved.clone();
        input["integrator"][name]["inputs"]["omega_ref"] = serde_json::json!(1e3);
        assert!(
            restore(&input).unwrap_err().contains("stored derivative"),
            "{name}"
        );
        if name == "fast" {
            let current = saved["integrator"][name]["current"].as_u64().unwrap() as usize;
            let mut pivot = saved.clone();
            pivot["integrator"][name]["factorizations"][current]["pivot"][0] =
                serde_json::json!(99);
            let e = restore(&pivot).unwrap_err();
            assert!(e.contains("pivot"), "{e}");
            let mut index = saved.clone();
            index["integrator"][name]["current"] = serde_json::json!(2);
            let e = restore(&index).unwrap_err();
            assert!(e.contains("factorisation index 2"), "{e}");
            let mut short = saved.clone();
            short["integrator"][name]["jacobian"] = serde_json::json!([0.0]);
            let e = restore(&short).unwrap_err();
            assert!(e.contains("Jacobian has 1 entries"), "{e}");
        }
    }
}

#[test]
fn the_bearings_across_the_line_of_action_are_loaded_only_through_back_contact() {
    // The drive force acts along n (y), the back force along n', which has a
    // component across y: the bearing force across y (mass times acceleration
    // plus the bearing's own spring and damper) is the back force's x share,
    // non-zero only while a back slot presses.
    let p = params("paper-baseline", &[]);
    let mut sim = Simulation::new(p.clone(), IntegratorKind::REFERENCE);
    let inputs = spurdyn_model::Inputs::nominal(&p);
    let (mut loaded, mut unloaded) = ([0; 2], [0; 2]);
    for k in 1..=4000 {
        sim.advance_to(k as f64 * 1e-4).unwrap();
        let y = *sim.state_vector();
        let mut dy = [0.0; spurdyn_model::STATES];
        let seen = p.derivative(0.0, &y, &inputs, &mut dy);
        let branches = p.branches(&y);
        for g in 0..4 {
            let (x, v) = (6 + g, 20 + g);
            let b = &p.bearings[g];
            let terms = [p.mass[g] * dy[v], b.damping * y[v], b.stiffness * y[x]];
            let load: f64 = terms.iter().sum();
            let round_off = 1e-12 * terms.iter().map(|t| t.abs()).sum::<f64>();
            let mesh = g / 2;
            let back = seen.meshes[mesh].sides.back;
            let expected = if g % 2 == 0 { -1.0 } else { 1.0 } * p.meshes[mesh].back_line[0] * back;
            let pressing = matches!(branches[mesh].contact(), -1 | 2);
            // A pressing slot may carry no force while it springs back faster
            // than its compression allows (the contact never pulls).
            assert!(back == 0.0 || pressing, "gear {} at step {k}", g + 1);
            assert!(
                (load - expected).abs() <= 1e-9 * expected.abs() + round_off,
                "gear {}: {load} vs {expected}",
                g + 1
            );
            if back != 0.0 {
                loaded[mesh] += 1;
            } else {
                unloaded[mesh] += 1;
            }
        }
    }
    // Both states occur on pair 1 of the preset (it rattles and binds).
    assert!(loaded[0] > 0 && unloaded[0] > 0, "{loaded:?} {unloaded:?}");
}
