//! Checks of the orbit helpers behind `fig4` and `fig5`: the bearing outline in the
//! disk-centre frame, the steady-orbit statistics, and the two binaries end to end.

mod common;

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

/// `fig5` run as a user runs it (from the workspace root, so on
/// `data/params/calibrated.toml`) writes its file and figures, and what it wrote holds:
/// the bearing outline is that of the parameters file (the ring at `R0`, one arc per
/// pin), each orbit has its `20 duration + 1` evenly spaced samples from its `t_start`,
/// every contact onset lies on a contact surface (the ring `|B| = R0` or a pin's arc,
/// `|B - P_i| = rho`) to the event location's accuracy, and the impacts per revolution
/// are the onsets over the revolutions. `fig4` says how to make a missing fig3 file.
#[test]
fn binaries_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("fig5.h5");
    common::run_ok(
        common::study(env!("CARGO_BIN_EXE_fig5"))
            .args(["--duration", "50", "--out"])
            .arg(&out),
    );
    assert!(out.is_file() && out.with_extension("png").is_file());
    let f = store::FileReader::open(&out).expect("fig5 file");
    let mut p =
        Params::from_toml_file(&common::workspace_root().join("data/params/calibrated.toml"))
            .expect("calibrated parameters");
    p.apply_overrides(&["torque_ratio=14.45"])
        .expect("override");
    let r0 = p.get("R0").expect("R0");
    let outline = bearing_outline(&p);
    for (i, curve) in outline.iter().enumerate() {
        let c = f.read_f64(&format!("/bearing/curve_{i}")).expect("outline");
        assert_eq!(c.shape, vec![curve.len(), 2]);
        let flat: Vec<f64> = curve.iter().flat_map(|&(a, b)| [a, b]).collect();
        assert_eq!(c.data, flat, "curve {i}");
    }
    assert!(!f.exists(&format!("/bearing/curve_{}", outline.len())));
    let (rho, g) = (p.disk_radius(), p.pin_gap());
    let tips: Vec<(f64, f64)> = p
        .pin_angle_list()
        .iter()
        .map(|a| ((rho + g) * a.cos(), (rho + g) * a.sin()))
        .collect();
    let mut onsets = 0;
    for run in ["rest", "displaced"] {
        let orbit = f.read_f64(&format!("/{run}/orbit")).expect("orbit");
        assert_eq!(orbit.shape, vec![1001, 3], "{run}");
        let t0 = f.attr_f64(&format!("/{run}"), "t_start").expect("t_start");
        for (i, row) in orbit.data.chunks(3).enumerate() {
            let t = t0 + 50.0 * i as f64 / 1000.0;
            assert!(
                (row[0] - t).abs() <= 1e-9 * t,
                "{run}: sample {i} at {}",
                row[0]
            );
        }
        let pts = f
            .read_f64(&format!("/{run}/impact_points"))
            .expect("impact points");
        let n = f.attr_i64(&format!("/{run}"), "impacts").expect("impacts");
        assert_eq!(pts.shape, vec![n as usize, 2], "{run}");
        for q in pts.data.chunks(2) {
            let ring = (q[0].hypot(q[1]) - r0).abs();
            let pin = tips
                .iter()
                .map(|t| ((q[0] - t.0).hypot(q[1] - t.1) - rho).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                ring.min(pin) < 1e-8,
                "{run}: onset at ({}, {}) off every contact surface (ring {ring:e}, pin {pin:e})",
                q[0],
                q[1]
            );
        }
        let revs = f
            .attr_f64(&format!("/{run}"), "revolutions")
            .expect("revolutions");
        let ipr = f
            .attr_f64(&format!("/{run}"), "impacts_per_revolution")
            .expect("impacts per revolution");
        assert!(revs > 0.0);
        assert!(
            (ipr - n as f64 / revs).abs() <= 1e-12 * ipr.abs().max(1.0),
            "{run}"
        );
        onsets += n;
    }
    assert!(onsets > 0, "T/Ta = 14.45 impacts");

    let o = common::study(env!("CARGO_BIN_EXE_fig4"))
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
