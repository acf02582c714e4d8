//! The run-up study: the rotor without a bearing settles on the closed-form steady whirl,
//! each run is the `orbit` trajectory of its bearing (bit for bit), the output does not
//! depend on the thread count, and bad options are refused before anything is written.

mod common;

use std::path::Path;

use common::{run_ok, study, text, workspace_root};
use rotor::curves::whirl_at;
use store::FileReader;

fn fig9(out: &Path, extra: &[&str]) {
    run_ok(
        study(env!("CARGO_BIN_EXE_fig9"))
            .args([
                "--torque-ratio",
                "5",
                "--samples",
                "400",
                "--no-plot",
                "--out",
            ])
            .arg(out)
            .args(extra),
    );
}

#[test]
fn free_rotor_settles_on_the_closed_form_whirl() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig9.h5");
    fig9(&out, &[]);
    let f = FileReader::open(&out).unwrap();
    let mut p =
        model::Params::from_toml_file(&workspace_root().join("data/params/calibrated.toml"))
            .unwrap();
    p.torque_ratio = 5.0;
    // The closed-form whirl sustained by T/Ta = 5 (bisection on its torque).
    let x = whirl_at(&p, 5.0).expect("a supercritical whirl clear of the pins");
    let (s, radius) = (x[5], x[0].hypot(x[2]));
    let end = f.read_f64("/free/final_state").unwrap().data;
    let (speed_err, radius_err) = (
        (end[5] - s).abs() / s,
        (end[0].hypot(end[2]) - radius).abs() / radius,
    );
    println!(
        "free rotor at T/Ta = 5: speed {} (closed form {s}), radius {} ({radius})",
        end[5],
        end[0].hypot(end[2])
    );
    assert!(
        speed_err < 1e-8 && radius_err < 1e-8,
        "{speed_err:e} {radius_err:e}"
    );
    assert_eq!(f.attr_i64("/free", "impacts").unwrap(), 0);
    assert!(f.attr_i64("/pinned", "impacts").unwrap() > 0);
    // Every sampled radius and speed is that of the sampled state.
    let samples = f.read_f64("/pinned/samples").unwrap();
    let (r, w) = (
        f.read_f64("/pinned/radius").unwrap().data,
        f.read_f64("/pinned/speed").unwrap().data,
    );
    assert_eq!(samples.shape, vec![401, 7]);
    for (i, row) in samples.data.chunks(7).enumerate() {
        assert_eq!(r[i].to_bits(), row[1].hypot(row[3]).to_bits());
        assert_eq!(w[i].to_bits(), row[6].to_bits());
    }
}

/// Each run-up is the `orbit` trajectory of its bearing from rest, sample for sample, and
/// the file is the same for one thread and for two.
#[test]
fn runs_are_orbit_trajectories_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("one.h5"), dir.path().join("two.h5"));
    fig9(&one, &["--threads", "1"]);
    fig9(&two, &["--threads", "2"]);
    let (a, b) = (
        FileReader::open(&one).unwrap(),
        FileReader::open(&two).unwrap(),
    );
    assert_eq!(a.datasets().unwrap().len(), 18);
    assert_eq!(a.dataset_difference(&b).unwrap(), None);
    for (group, sets) in [
        ("/pinned", &[][..]),
        ("/ring_only", &["--set", "n_pins=0"][..]),
    ] {
        let orbit = dir.path().join("orbit.h5");
        run_ok(
            study(env!("CARGO_BIN_EXE_orbit"))
                .args([
                    "--set",
                    "torque_ratio=5",
                    "--t-end",
                    "2000",
                    "--samples",
                    "400",
                    "--out",
                ])
                .arg(&orbit)
                .args(sets),
        );
        let o = FileReader::open(&orbit).unwrap();
        let ours = a.read_f64(&format!("{group}/samples")).unwrap().data;
        let theirs = o.read_f64("/samples").unwrap().data;
        assert!(
            ours.iter()
                .zip(&theirs)
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "{group}"
        );
        assert_eq!(ours.len(), theirs.len());
        let onsets = a.attr_i64(group, "impacts").unwrap() as usize;
        let kinds = o.read_i64("/events/kind").unwrap().data;
        assert_eq!(onsets, kinds.iter().filter(|&&k| k == 0).count(), "{group}");
    }
}

#[test]
fn bad_options_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.h5");
    for (args, message) in [
        (
            &["--t-end", "0"][..],
            "--t-end must be a positive number, got 0",
        ),
        (&["--samples", "0"], "--samples must be at least 1, got 0"),
        (
            &["--torque-ratio", "nan"],
            "--torque-ratio must be a positive number, got NaN",
        ),
    ] {
        let r = study(env!("CARGO_BIN_EXE_fig9"))
            .args(args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(!r.status.success(), "{args:?} accepted");
        assert!(text(&r).contains(message), "{args:?}: {}", text(&r));
        assert!(!out.exists());
    }
}
