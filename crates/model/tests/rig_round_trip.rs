//! Rig data -> dimensionless -> rig data is the identity.

use model::{Params, RigData};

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
    let pairs = [
        (rig.mass, back.mass),
        (rig.gyration_radius, back.gyration_radius),
        (rig.eccentricity, back.eccentricity),
        (rig.shaft_stiffness, back.shaft_stiffness),
        (rig.shaft_damping, back.shaft_damping),
        (rig.pin_stiffness, back.pin_stiffness),
        (rig.ring_stiffness, back.ring_stiffness),
        (rig.torque, back.torque),
        (rig.drag, back.drag),
        (rig.disk_radius, back.disk_radius),
        (rig.clearance, back.clearance),
        (rig.pin_length, back.pin_length),
    ];
    for (i, (a, b)) in pairs.iter().enumerate() {
        assert!((a - b).abs() <= 1e-14 * a.abs(), "field {i}: {a} -> {b}");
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
