//! The whirl direction of the disk centre (`rotor::whirl_direction`) against oracles:
//! constructed circular orbits (forward and backward, `w / W = +1` and `-1` exactly), the
//! contact-free synchronous whirl of the calibrated rotor (it turns with the rotor:
//! `w / W = 1`), and the dry whip of a disk rubbing on the ring, checked by an
//! independent winding count on evenly sampled states of the same steady part and by
//! the rolling disk's `w / W = -rho / |B|`.

use std::f64::consts::PI;
use std::path::Path;

use model::Params;
use model::params::Value;
use model::state::{DPHI, DU, DV, PHI, U, V};
use rotor::regime::{RegimeSettings, Transient, analyse, steady_orbit};
use rotor::whirl_direction::{
    AXIS_FRACTION, DIRECTION_THRESHOLD, Direction, WHIRL_MAPPING, clearance, whirl_of_states,
};

fn calibrated() -> Params {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/calibrated.toml");
    Params::from_toml_file(&path).unwrap()
}

/// States of a circular orbit of radius `a` turning at `w` while the rotor turns at
/// `big_w`, `n + 1` of them evenly over `[0, t]`.
fn circle(a: f64, w: f64, big_w: f64, t: f64, n: usize) -> Vec<(f64, Vec<f64>)> {
    (0..=n)
        .map(|k| {
            let tk = t * k as f64 / n as f64;
            let mut x = vec![0.0; 6];
            x[U] = a * (w * tk).cos();
            x[V] = a * (w * tk).sin();
            x[DU] = -a * w * (w * tk).sin();
            x[DV] = a * w * (w * tk).cos();
            x[PHI] = big_w * tk;
            x[DPHI] = big_w;
            (tk, x)
        })
        .collect()
}

fn whirl(states: &[(f64, Vec<f64>)], r_min: f64) -> rotor::whirl_direction::Whirl {
    whirl_of_states(states.iter().map(|(t, x)| (*t, x.as_slice())), r_min).unwrap()
}

#[test]
fn a_constructed_forward_circle_has_ratio_plus_one() {
    // 50 turns, 64 steps a turn.
    let (w, t) = (2.5, 50.0 * 2.0 * PI / 2.5);
    let wh = whirl(&circle(1.3, w, w, t, 50 * 64), 1e-3);
    assert_eq!(wh.direction, Direction::Forward);
    assert!((wh.ratio - 1.0).abs() <= 1e-12, "ratio {}", wh.ratio);
    assert!(
        (wh.angle - 50.0 * 2.0 * PI).abs() <= 1e-10,
        "angle {}",
        wh.angle
    );
}

#[test]
fn a_constructed_backward_circle_has_ratio_minus_one() {
    let (w, t) = (2.5, 50.0 * 2.0 * PI / 2.5);
    let wh = whirl(&circle(1.3, -w, w, t, 50 * 64), 1e-3);
    assert_eq!(wh.direction, Direction::Backward);
    assert!((wh.ratio + 1.0).abs() <= 1e-12, "ratio {}", wh.ratio);
}

#[test]
fn the_threshold_and_the_axis_decide_none() {
    let (big_w, t) = (2.0, 100.0 * 2.0 * PI / 2.0);
    // A centre turning at 0.04 of the rotor's speed, below c = 0.05: none; at 0.06,
    // forward; at -0.06, backward.
    for (frac, want) in [
        (0.04, Direction::None),
        (0.06, Direction::Forward),
        (-0.06, Direction::Backward),
    ] {
        let wh = whirl(&circle(1.0, frac * big_w, big_w, t, 20_000), 1e-3);
        assert!(
            (wh.ratio - frac).abs() <= 1e-12,
            "{frac}: ratio {}",
            wh.ratio
        );
        assert_eq!(wh.direction, want, "{frac}");
    }
    assert_eq!(DIRECTION_THRESHOLD, 0.05);
    // A synchronous whirl inside the axis radius has no direction and no angle.
    let wh = whirl(&circle(0.5e-3, big_w, big_w, t, 20_000), 1e-3);
    assert_eq!(wh.direction, Direction::None);
    assert_eq!(wh.angle, 0.0);
    // A centre at rest on the axis: atan2(0, 0) never enters.
    let still: Vec<(f64, Vec<f64>)> = (0..=10)
        .map(|k| (k as f64, vec![0.0, 0.0, 0.0, 0.0, big_w * k as f64, big_w]))
        .collect();
    let wh = whirl(&still, 1e-3);
    assert_eq!(
        (wh.direction, wh.angle, wh.ratio),
        (Direction::None, 0.0, 0.0)
    );
    // A rotor that does not turn forward: no direction, no ratio.
    let wh = whirl(&circle(1.0, 1.0, 0.0, 100.0, 1000), 1e-3);
    assert_eq!(wh.direction, Direction::None);
    assert!(wh.ratio.is_nan());
    // A rattle that does not go round the axis: none.
    let rattle: Vec<(f64, Vec<f64>)> = (0..=10_000)
        .map(|k| {
            let t = k as f64 * 0.05;
            let mut x = vec![0.0; 6];
            x[U] = 2.0 + 0.5 * (3.0 * t).cos();
            x[V] = 0.5 * (3.0 * t).sin();
            x[PHI] = 3.0 * t;
            (t, x)
        })
        .collect();
    let wh = whirl(&rattle, 1e-3);
    assert_eq!(wh.direction, Direction::None, "ratio {}", wh.ratio);
    assert_eq!(WHIRL_MAPPING, "-1=failed,0=none,1=forward,2=backward");
    assert_eq!(
        (
            Direction::None.code(),
            Direction::Forward.code(),
            Direction::Backward.code()
        ),
        (0, 1, 2)
    );
}

#[test]
fn the_clearance_is_the_nearest_obstacle_with_the_disk_centred() {
    let p = calibrated();
    let (sys, x0) = rotor::run::rotor_system(&p);
    let g = clearance(&sys, &x0);
    assert!((g - (4.47 - 1.56)).abs() <= 1e-12, "pins: {g}");
    let mut q = calibrated();
    q.set("bearing", Value::Text("ring".into())).unwrap();
    let (sys, x0) = rotor::run::rotor_system(&q);
    assert!((clearance(&sys, &x0) - 4.47).abs() <= 1e-12);
    let mut q = calibrated();
    q.set("bearing", Value::Text("none".into())).unwrap();
    let (sys, x0) = rotor::run::rotor_system(&q);
    assert_eq!(clearance(&sys, &x0), 1.0);
    assert_eq!(AXIS_FRACTION, 1e-3);
}

/// Contact-free at T/Ta = 30: the unbalance whirl is synchronous, it turns with the
/// rotor, `w / W = 1`.
#[test]
fn the_contact_free_whirl_at_30_is_synchronous_forward() {
    let mut p = calibrated();
    p.torque_ratio = 30.0;
    let s = RegimeSettings {
        clone_estimate: false,
        ..RegimeSettings::default()
    };
    let rep = analyse(&p, &s).unwrap();
    let wh = rep.whirl;
    assert!(
        wh.max_radius < p.pin_gap(),
        "not contact-free: largest |B| {} >= gap {}",
        wh.max_radius,
        p.pin_gap()
    );
    assert_eq!(wh.direction, Direction::Forward, "{wh:?}");
    assert!((wh.ratio - 1.0).abs() <= 1e-3, "ratio {}", wh.ratio);
    // The ratio's mean speed is the report's.
    assert!(
        (wh.mean_speed - rep.mean_speed).abs() <= 1e-12 * rep.mean_speed,
        "{} vs {}",
        wh.mean_speed,
        rep.mean_speed
    );
}

/// The ring alone with friction 0.3 at T/Ta = 5: the disk is caught on the ring and
/// rolls on it against the rotation (dry whip). Oracles: the direction and ratio of the
/// disk centre's winding counted independently on evenly sampled positions of the same
/// steady part (a separate run from the same state at the end of the transient), and
/// the rolling disk's `w / W = -rho / |B|` (no slip at the contact point, `|B| w + rho
/// phi' = 0`), to the slip and the contact's penetration (within 1 %).
#[test]
fn dry_whip_on_the_ring_is_backward() {
    let mut p = calibrated();
    p.torque_ratio = 5.0;
    p.set("bearing", Value::Text("ring".into())).unwrap();
    p.set("mu", Value::Number(0.3)).unwrap();
    let s = RegimeSettings {
        clone_estimate: false,
        ..RegimeSettings::default()
    };
    let rep = analyse(&p, &s).unwrap();
    let wh = rep.whirl;
    assert_eq!(wh.direction, Direction::Backward, "{wh:?}");
    let r0 = p.get("R0").unwrap();
    assert!(
        wh.max_radius > r0,
        "never touched the ring: {}",
        wh.max_radius
    );

    // Independently: 40 samples per unit time over the same steady part, the winding
    // as the sum of wrapped differences of the polar angle atan2(v, u).
    let Transient::Fixed(t_s) = s.transient else {
        panic!("fixed transient expected")
    };
    let n = 40_000;
    let orbit = steady_orbit(&p, s.method, s.rtol, &Transient::Fixed(t_s), s.t_total, n).unwrap();
    let mut winding = 0.0;
    for pair in orbit.path.windows(2) {
        let (a, b) = (pair[0][2].atan2(pair[0][1]), pair[1][2].atan2(pair[1][1]));
        let mut d = b - a;
        while d > PI {
            d -= 2.0 * PI;
        }
        while d <= -PI {
            d += 2.0 * PI;
        }
        assert!(d.abs() < 0.5, "undersampled: {d} rad between samples");
        winding += d;
    }
    let ratio = winding / s.t_total / orbit.mean_speed;
    assert!(ratio < -DIRECTION_THRESHOLD, "sampled ratio {ratio}");
    assert!(
        (wh.ratio - ratio).abs() <= 0.01 * ratio.abs(),
        "ratio {} vs sampled {ratio}",
        wh.ratio
    );
    // Rolling: the mean |B| of the samples in contact.
    let radii: Vec<f64> = orbit
        .path
        .iter()
        .map(|x| x[1].hypot(x[2]))
        .filter(|r| *r >= r0)
        .collect();
    assert!(
        radii.len() * 10 >= orbit.path.len() * 9,
        "in contact for {} of {} samples",
        radii.len(),
        orbit.path.len()
    );
    let b = radii.iter().sum::<f64>() / radii.len() as f64;
    let rolling = -p.disk_radius() / b;
    println!(
        "dry whip: ratio {}, sampled {ratio}, rolling {rolling} (mean |B| {b})",
        wh.ratio
    );
    assert!(
        (wh.ratio - rolling).abs() <= 0.01 * rolling.abs(),
        "ratio {} vs rolling {rolling}",
        wh.ratio
    );
}
