//! The tabulated mesh stiffness: lookup accuracy, slot structure, models.

use spurdyn_geometry::{Material, MeshMap, MeshPosition, PairDesign, PairGeometry, Thinning};
use spurdyn_stiffness::{MeshStiffness, PemOptions, PemPair, StiffnessError};

fn paper_pair(index: usize) -> PairGeometry {
    let (m, z2, b) = [(0.25e-3, 90, 3e-3), (0.5e-3, 360, 5e-3)][index];
    PairGeometry::new(&PairDesign {
        module: m,
        pressure_angle: 20f64.to_radians(),
        teeth_pinion: 18,
        teeth_wheel: z2,
        profile_shift_pinion: 0.0,
        profile_shift_wheel: 0.0,
        face_width: b,
        centre_distance: None,
    })
    .unwrap()
}

fn pem(p: &PairGeometry) -> PemPair {
    PemPair::new(
        p,
        &Material::stainless_steel(),
        &Material::ti6al4v(),
        &PemOptions::default(),
    )
}

/// A small deterministic generator for test positions (xorshift64*).
fn positions(n: usize) -> impl Iterator<Item = f64> {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    (0..n).map(move |_| {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    })
}

#[test]
fn table_lookup_equals_direct_evaluation_to_1e_6() {
    for index in 0..2 {
        let p = paper_pair(index);
        let model = pem(&p);
        let mesh = MeshStiffness::pem(&p, &model, 0.01).unwrap();
        let mut worst: f64 = 0.0;
        for t in positions(2000) {
            let s = p.contact_start + t * (p.contact_end - p.contact_start);
            let direct = model.stiffness(s);
            worst = worst.max((mesh.single_pair(s) / direct - 1.0).abs());
        }
        assert!(
            worst < 1e-6,
            "pair {}: worst relative error {worst}",
            index + 1
        );
    }
}

#[test]
fn mesh_value_is_the_sum_of_its_smoothed_slots() {
    let p = paper_pair(0);
    let model = pem(&p);
    let mesh = MeshStiffness::pem(&p, &model, 0.01).unwrap();
    let map = MeshMap::new(&p, 0.0, 0, &Thinning::NONE);
    let ramp = 0.01 * p.base_pitch;
    for fraction in positions(500) {
        let value = mesh.at(fraction);
        let slots = map.slots(MeshPosition { cycle: 0, fraction });
        assert_eq!(value.count, slots.len());
        let mut total = 0.0;
        for (k, slot) in slots.iter().enumerate() {
            let s = slot.position;
            let a = ((s - p.contact_start) / ramp)
                .min((p.contact_end - s) / ramp)
                .min(1.0);
            let w = if a <= 0.0 {
                0.0
            } else {
                a * a * (3.0 - 2.0 * a)
            };
            let expected = w * model.stiffness(s);
            assert!(
                (value.slots[k] - expected).abs() <= 1e-6 * expected.max(1.0),
                "slot {k}"
            );
            total += value.slots[k];
        }
        assert!((value.total - total).abs() <= 1e-9 * total);
    }
}

#[test]
fn constant_model_is_constant_and_shares_by_weight() {
    let p = paper_pair(1);
    let mesh = MeshStiffness::constant(&p, 7e7, 0.01).unwrap();
    for fraction in positions(200) {
        let v = mesh.at(fraction);
        assert!((v.total - 7e7).abs() < 1e-6);
        assert!((v.slots.iter().sum::<f64>() - 7e7).abs() < 1e-6);
    }
    assert_eq!(mesh.mean(), 7e7);
    assert!(matches!(
        MeshStiffness::constant(&p, f64::NAN, 0.01),
        Err(StiffnessError::Constant(_))
    ));
}

#[test]
fn smoothing_outside_its_range_is_an_error_naming_it() {
    let p = paper_pair(0);
    let err = MeshStiffness::iso6336(&p, 4e7, 1.2).unwrap_err();
    assert!(err.to_string().contains("entry_smoothing"), "{err}");
    assert!(MeshStiffness::iso6336(&p, 4e7, -0.1).is_err());
}

#[test]
fn mesh_cycle_mean_matches_a_brute_force_average() {
    let p = paper_pair(0);
    let mesh = MeshStiffness::pem(&p, &pem(&p), 0.01).unwrap();
    let n = 200_000;
    let brute: f64 = (0..n)
        .map(|i| mesh.at((i as f64 + 0.5) / n as f64).total)
        .sum::<f64>()
        / n as f64;
    assert!(
        (brute / mesh.mean() - 1.0).abs() < 1e-6,
        "{brute} vs {}",
        mesh.mean()
    );
}

#[test]
fn one_lookup_with_a_companion_gives_the_bits_of_two_separate_lookups() {
    let p = paper_pair(0);
    let meshes = [
        MeshStiffness::pem(&p, &pem(&p), 0.01).unwrap(),
        MeshStiffness::iso6336(&p, 4e7, 0.01).unwrap(),
        MeshStiffness::constant(&p, 7e7, 0.01).unwrap(),
    ];
    let pem_table = &meshes[0];
    // As hard to tabulate as the PEM stiffness (a scaled copy of it): lands
    // on its grid, so the shared-stencil path is taken.
    let alike = |s: f64| 1e-13 * pem_table.single_pair(s);
    // Easier (a coarser grid) and harder (a finer one).
    let linear = |s: f64| 1e-3 * s;
    let wiggly = |s: f64| 1e-6 * (2e6 * s).sin();
    let intervals = pem_table.table_resolution().unwrap().0;
    let companion = pem_table.companion(alike);
    assert_eq!(companion.table().intervals(), intervals);
    assert!(pem_table.companion(linear).table().intervals() < intervals);
    assert!(pem_table.companion(wiggly).table().intervals() > intervals);
    for mesh in &meshes {
        for f in [&alike as &dyn Fn(f64) -> f64, &linear, &wiggly] {
            let companion = mesh.companion(f);
            for fraction in positions(2000) {
                let (value, values) = mesh.at_with(fraction, &companion);
                assert_eq!(value, mesh.at(fraction));
                let slots = MeshMap::new(&p, 0.0, 0, &Thinning::NONE)
                    .slots(MeshPosition { cycle: 3, fraction });
                for (k, slot) in slots.iter().enumerate() {
                    assert_eq!(values[k].to_bits(), companion.at(slot.position).to_bits());
                }
                assert!(values[slots.len()..].iter().all(|v| *v == 0.0));
            }
        }
    }
}
