//! The orbit helpers behind `fig4` and `fig5`: the bearing outline in the disk-centre
//! frame and the steady-orbit statistics.

use integrator::Method;
use model::Params;
use rotor::regime::{Transient, bearing_outline, steady_orbit};

/// Curve 0 is the ring `|B| = R0`; every point of pin `i`'s arc is at distance `rho`
/// from the tip `P_i = (rho + g) e_i` and inside the ring, its ends on the ring.
#[test]
fn bearing_outline_geometry() {
    let p = Params::baseline();
    let r0 = p.get("R0").expect("R0");
    let (rho, g) = (p.disk_radius(), p.pin_gap());
    let curves = bearing_outline(&p);
    assert_eq!(curves.len(), 1 + p.pin_angle_list().len());
    for &(u, v) in &curves[0] {
        assert!((u.hypot(v) - r0).abs() < 1e-12);
    }
    for (arc, a) in curves[1..].iter().zip(p.pin_angle_list()) {
        let (pc, ps) = ((rho + g) * a.cos(), (rho + g) * a.sin());
        for &(u, v) in arc {
            assert!(((pc - u).hypot(ps - v) - rho).abs() < 1e-9);
            assert!(u.hypot(v) <= r0 * (1.0 + 1e-12));
        }
        for &(u, v) in [arc[0], arc[arc.len() - 1]].iter() {
            assert!((u.hypot(v) - r0).abs() < 1e-9);
        }
        // The arc's midpoint is the pin tip's gap g from the origin.
        let (u, v) = arc[arc.len() / 2];
        assert!((u.hypot(v) - g).abs() < 1e-9);
    }
}

/// The steady orbit of a rubbing regime (baseline, T/Ta = 4) hits pins; a contact-free
/// whirl (T/Ta = 19.5) has no impacts and the label says so.
#[test]
fn steady_orbit_statistics() {
    // 600 time units of transient, then `samples` points over 100 (DOP853, rtol 1e-9).
    let orbit = |p: &Params, samples| {
        steady_orbit(
            p,
            Method::Dop853,
            1e-9,
            &Transient::Fixed(600.0),
            100.0,
            samples,
        )
        .expect("runs")
    };
    let mut p = Params::baseline();
    p.apply_overrides(&["torque_ratio=4"]).expect("override");
    let o = orbit(&p, 500);
    println!("T/Ta = 4: {} ({} revolutions)", o.label(), o.revolutions);
    assert_eq!(o.path.len(), 501);
    assert!(o.impacts > 0 && o.impacts_per_revolution() > 0.0);
    assert!(o.contacts_hit.iter().all(|&c| (-1..4).contains(&c)));
    p.apply_overrides(&["torque_ratio=19.5"]).expect("override");
    let o = orbit(&p, 100);
    assert_eq!(o.impacts, 0);
    assert_eq!(o.label(), "no contact");
}
