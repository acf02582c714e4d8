//! Checks of the orbit helpers behind `fig4` and `fig5`: the bearing outline in the
//! disk-centre frame, the steady-orbit statistics, and the two binaries end to end.

use std::process::Command;

use integrator::Method;
use model::Params;
use studies::regime::{Transient, bearing_outline, steady_orbit};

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
    let mut p = Params::baseline();
    p.apply_overrides(&["torque_ratio=4"]).expect("override");
    let o = steady_orbit(
        &p,
        Method::Dop853,
        1e-9,
        &Transient::Fixed(600.0),
        100.0,
        500,
    )
    .expect("runs");
    println!("T/Ta = 4: {} ({} revolutions)", o.label(), o.revolutions);
    assert_eq!(o.path.len(), 501);
    assert!(o.impacts > 0 && o.impacts_per_revolution() > 0.0);
    assert!(o.contacts_hit.iter().all(|&c| (-1..4).contains(&c)));
    p.apply_overrides(&["torque_ratio=19.5"]).expect("override");
    let o = steady_orbit(
        &p,
        Method::Dop853,
        1e-9,
        &Transient::Fixed(600.0),
        100.0,
        100,
    )
    .expect("runs");
    assert_eq!(o.impacts, 0);
    assert_eq!(o.label(), "no contact");
}

/// `fig5` writes its file and figures; `fig4` says how to make a missing fig3 file.
#[test]
fn binaries_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("fig5.h5");
    let st = Command::new(env!("CARGO_BIN_EXE_fig5"))
        .args(["--duration", "50", "--out"])
        .arg(&out)
        .status()
        .expect("fig5 runs");
    assert!(st.success());
    assert!(out.is_file() && out.with_extension("png").is_file());
    let o = Command::new(env!("CARGO_BIN_EXE_fig4"))
        .arg("--from")
        .arg(dir.path().join("missing.h5"))
        .arg("--out")
        .arg(dir.path().join("fig4.h5"))
        .output()
        .expect("fig4 runs");
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--bin fig3"), "{err}");
    assert!(!dir.path().join("fig4.h5").exists());
}
