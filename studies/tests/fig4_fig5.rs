//! `fig4` and `fig5` end to end (the orbit helpers behind them are checked in
//! `crates/rotor/tests/orbits.rs`).

mod common;

use model::Params;
use rotor::regime::bearing_outline;
use rotor::signature::OrbitKind;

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
    common::assert_schema("fig5", &out, &["/orbits/<i>/orbit"]);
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
        let name = f
            .attr_str(&format!("/{run}"), "signature")
            .expect("signature");
        assert!(OrbitKind::from_name(&name).is_some(), "{run}: {name}");
    }
    // From rest at T/Ta = 14.45 the calibrated rotor settles on the lemon (pins 0, 2).
    let rest = f.attr_str("/rest", "signature").expect("signature");
    let label = f.attr_str("/rest", "signature_label").expect("label");
    assert_eq!(rest, "lemon", "{label}");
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
