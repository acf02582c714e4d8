//! The closed forms of the steady whirl against the vector field they solve: on the whirl
//! the field is a rigid rotation at the speed `s` (the rates vanish in the frame turning
//! with the disk, to rounding), the speed's rate is zero at the whirl's torque ratio for
//! either drive, the drag is the field's own torque, and the grazing whirl's radius is the
//! clearance of the nearest obstacle.

mod common;

use common::turn_plane;
use model::params::DriveKind;
use model::state::{DPHI, DU, DV, PHI, U, V};
use model::whirl::{
    WhirlError, clearance, saddle_node, steady_drag, whirl, whirl_at, whirl_grazing, whirl_radius,
};
use model::{ContactMode, Params, Rotor};

fn params(overrides: &[&str]) -> Params {
    let mut p = Params::baseline();
    p.apply_overrides(overrides).unwrap();
    p
}

/// The whirl's state at angle `phi` (the section state turned by `phi`).
fn turned(x: &[f64; 6], phi: f64) -> [f64; 6] {
    let mut y = turn_plane(x, phi);
    y[PHI] = phi;
    y
}

/// The contact-free field at `x` with the whirl's own torque ratio, against the rigid
/// rotation at speed `w = x[DPHI]`: `(u', -w^2 u, v', -w^2 v, w, 0)`. Largest residual
/// relative to the largest rate.
fn residual(p: &Params, x: &[f64; 6]) -> f64 {
    let rotor = Rotor::from_params(p);
    let modes = vec![ContactMode::Open; rotor.n_contacts()];
    let mut f = [0.0; 6];
    rotor.field(x, &modes, &mut f);
    let w = x[DPHI];
    let rotation = [x[DU], -w * w * x[U], x[DV], -w * w * x[V], w, 0.0];
    let scale = rotation.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    f.iter()
        .zip(rotation)
        .map(|(a, b)| (a - b).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn the_whirl_solves_the_field_for_either_drive() {
    for drive in [
        &["drive=quadratic"][..],
        &["drive=linear", "motor_slope=0.7"][..],
    ] {
        for zeta in ["zeta=0.01", "zeta=0.2", "zeta=0"] {
            for s in [0.3, 0.9, 1.0, 1.05, 1.6, 3.0, 8.0] {
                if zeta == "zeta=0" && s == 1.0 {
                    continue; // resonance without damping: no steady whirl
                }
                let mut o = drive.to_vec();
                o.push(zeta);
                let mut p = params(&o);
                let (x, r) = whirl(&p, s);
                p.torque_ratio = r;
                for phi in [0.0, 0.7, 2.5, -4.0] {
                    let y = turned(&x, phi);
                    let e = residual(&p, &y);
                    assert!(e < 1e-12, "{o:?}, s = {s}, phi = {phi}: residual {e:e}");
                }
                assert!(
                    (x[U].hypot(x[V]) - whirl_radius(p.zeta, s)).abs() < 1e-12 * s * s,
                    "{o:?}, s = {s}"
                );
                // Another torque ratio does not hold the speed.
                p.torque_ratio = r + 0.1;
                assert!(residual(&p, &x) > 1e-6, "{o:?}, s = {s}");
            }
        }
    }
    assert_eq!(params(&["drive=linear"]).drive, DriveKind::Linear);
}

#[test]
fn the_drag_is_the_fields_own_torque() {
    // Without drive the speed's rate is the whirl's drag, negated.
    let p = params(&["torque_ratio=0", "cq_hat=0", "zeta=0.05"]);
    let rotor = Rotor::from_params(&p);
    let modes = vec![ContactMode::Open; rotor.n_contacts()];
    for s in [0.5, 0.98, 1.0, 1.3, 4.0] {
        let (x, _) = whirl(&p, s);
        let mut f = [0.0; 6];
        rotor.field(&turned(&x, 1.1), &modes, &mut f);
        let d = steady_drag(p.kappa, p.zeta, s);
        assert!(
            (f[DPHI] + d).abs() < 1e-12 * d.max(1e-300),
            "s = {s}: {} vs {d}",
            f[DPHI]
        );
    }
}

#[test]
fn the_grazing_whirl_touches_the_nearest_obstacle() {
    for (o, expected) in [
        (&[][..], 4.47 - 1.56),
        (&["lp=0.5"][..], 4.47 - 0.5),
        (&["ring=false"][..], 4.47 - 1.56),
        (&["bearing=ring"][..], 4.47),
        (&["bearing=turning_race", "R0=3"][..], 3.0),
        (&["zeta=0.1", "R0=6"][..], 6.0 - 1.56),
    ] {
        let p = params(o);
        assert_eq!(clearance(&p), Some(expected), "{o:?}");
        let (s, r) = whirl_grazing(&p).unwrap();
        assert!(s > 1.0, "{o:?}: subcritical grazing speed {s}");
        let (x, rs) = whirl(&p, s);
        let radius = x[U].hypot(x[V]);
        assert!(
            (radius - expected).abs() < 1e-12 * expected,
            "{o:?}: radius {radius}"
        );
        assert_eq!(r, rs, "{o:?}");
        // The disk touches the bearing there: some contact's gap is zero to rounding.
        let rotor = Rotor::from_params(&p);
        let gap = (0..rotor.n_contacts())
            .flat_map(|j| {
                [0.0, 0.3, 1.2, 2.9, 4.4, 5.9].map(|phi| {
                    use model::ContactLaw;
                    rotor
                        .contacts
                        .kinematics(j, &p.full_state(&turned(&x, phi)))
                        .gap
                })
            })
            .fold(f64::INFINITY, f64::min);
        assert!(gap > -1e-9, "{o:?}: the grazing whirl penetrates ({gap:e})");
        // At the pins' or the ring's angle the gap is zero.
        let angle = p.pin_angle_list().first().copied().unwrap_or(0.3);
        let at = p.full_state(&turned(&x, angle - x[V].atan2(x[U])));
        let touch = (0..rotor.n_contacts())
            .map(|j| {
                use model::ContactLaw;
                rotor.contacts.kinematics(j, &at).gap
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            touch.abs() < 1e-9,
            "{o:?}: gap {touch:e} at the contact's angle"
        );
    }
    // The damped whirl's largest radius, 1/(2 zeta sqrt(1 - zeta^2)) = 2.55 at zeta = 0.2,
    // stays inside the pins' 4.44.
    assert!(matches!(
        whirl_grazing(&params(&["zeta=0.2", "R0=6"])),
        Err(WhirlError::NoRoot { .. })
    ));
    assert_eq!(
        whirl_grazing(&params(&["bearing=none"])),
        Err(WhirlError::NoObstacle)
    );
    assert!(matches!(
        whirl_grazing(&params(&["lp=3.6"])),
        Err(WhirlError::TooClose { .. })
    ));
}

#[test]
fn the_whirl_at_a_torque_ratio_is_sustained_by_it_and_clears_the_bearing() {
    let p = Params::baseline();
    let g = clearance(&p).unwrap();
    // The search runs up from just above the critical speed, where the whirl needs r1.
    let (_, r1) = whirl(&p, 1.0 + 1e-9);
    for r in [r1 + 0.5, r1 + 3.0, 40.0] {
        let x = whirl_at(&p, r).unwrap_or_else(|| panic!("no whirl at {r}"));
        let (_, rs) = whirl(&p, x[DPHI]);
        assert!((rs - r).abs() < 1e-12 * r, "r = {r}: the whirl needs {rs}");
        assert!(x[DPHI] > 1.0 && x[U].hypot(x[V]) < g, "r = {r}: {x:?}");
        let mut q = p.clone();
        q.torque_ratio = r;
        assert!(residual(&q, &x) < 1e-12, "r = {r}");
    }
    assert_eq!(whirl_at(&p, f64::NAN), None);
    // Pins close to the axis: the whirl clears them only above the grazing.
    let q = params(&["lp=3.3"]);
    let (_, r_graze) = whirl_grazing(&q).unwrap();
    assert!(r_graze > r1 + 1.0, "grazing at {r_graze}");
    assert_eq!(whirl_at(&q, r_graze - 0.1), None);
    let x = whirl_at(&q, r_graze + 0.1).unwrap();
    assert!(x[U].hypot(x[V]) < clearance(&q).unwrap());
    // Without a bearing nothing bounds it.
    let free = params(&["lp=3.3", "bearing=none"]);
    let x = whirl_at(&free, r_graze - 0.1).expect("a free whirl");
    assert!((whirl(&free, x[DPHI]).1 - (r_graze - 0.1)).abs() < 1e-12 * r_graze);
}

#[test]
fn the_saddle_node_is_the_drags_maximum() {
    for (kappa, zeta) in [(0.035, 0.01), (0.01, 0.05), (0.1, 0.2)] {
        let sn = saddle_node(kappa, zeta).unwrap();
        assert_eq!(sn.torque, steady_drag(kappa, zeta, sn.speed));
        for de in [1e-6, 1e-4, 1e-2, 0.2] {
            for e in [sn.speed - de, sn.speed + de] {
                assert!(
                    steady_drag(kappa, zeta, e) <= sn.torque,
                    "{kappa}, {zeta}: {e}"
                );
            }
        }
        // D'(speed) = 0: the central difference vanishes to its truncation.
        let h = 1e-5;
        let slope = (steady_drag(kappa, zeta, sn.speed + h)
            - steady_drag(kappa, zeta, sn.speed - h))
            / (2.0 * h);
        assert!(
            slope.abs() < 1e-6 * sn.curvature,
            "{kappa}, {zeta}: slope {slope:e}"
        );
    }
    assert_eq!(saddle_node(0.035, 0.0), None);
}
