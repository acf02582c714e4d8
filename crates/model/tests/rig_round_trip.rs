//! Rig data -> dimensionless -> rig data is the identity.

use model::{Params, RigData};

/// `[(name, a.name, b.name)]` for each field `name` listed.
macro_rules! field_pairs {
    ($a:expr, $b:expr; $($field:ident),+) => {
        [$((stringify!($field), $a.$field, $b.$field)),+]
    };
}

#[test]
fn dimensional_round_trip_is_identity() {
    let rig = RigData {
        mass: 2.7,
        gyration_radius: 0.041,
        eccentricity: 1.3e-4,
        shaft_stiffness: 5.6e4,
        shaft_damping: 3.1,
        pin_stiffness: 4.2e7,
        ring_stiffness: 9.9e8,
        torque: 0.35,
        drag: 2.0e-5,
        disk_radius: 0.058,
        clearance: 5.8e-4,
        pin_length: 2.0e-4,
    };
    let p = rig.to_dimensionless(&Params::baseline()).unwrap();
    let back = RigData::from_dimensionless(&p, &rig.scales());
    let pairs = field_pairs!(rig, back; mass, gyration_radius, eccentricity, shaft_stiffness,
        shaft_damping, pin_stiffness, ring_stiffness, torque, drag, disk_radius, clearance,
        pin_length);
    for (i, (name, a, b)) in pairs.iter().enumerate() {
        assert!(
            (a - b).abs() <= 1e-14 * a.abs(),
            "field {i} ({name}): {a} -> {b}"
        );
    }
    // And the dimensionless set is what the definitions say.
    assert!((p.kappa - 1.3e-4 / 0.041).abs() < 1e-16);
    let omega = (5.6e4_f64 / 2.7).sqrt();
    assert!((p.zeta - 3.1 / (2.0 * 2.7 * omega)).abs() < 1e-15);
}

#[test]
fn dimensionless_round_trip_is_identity() {
    let p = Params::baseline();
    let scales = model::Scales {
        mass: 1.5,
        shaft_stiffness: 2.0e4,
        eccentricity: 2e-4,
    };
    let rig = RigData::from_dimensionless(&p, &scales);
    let q = rig.to_dimensionless(&p).unwrap();
    for ((k, a), (_, b)) in p.resolved().iter().zip(q.resolved()) {
        assert!(
            (a - b).abs() <= 1e-14 * a.abs().max(1e-300),
            "{}: {a} -> {b}",
            k.key
        );
    }
}

#[test]
fn baseline_file_is_the_baseline() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/baseline.toml");
    let p = Params::from_toml_file(&path).unwrap();
    assert_eq!(p, Params::baseline());
}
