//! `orbit` as a user runs it: its one-line summary, the figure drawn beside the file when
//! samples are asked for (and not with `--no-plot`), and a bad value refused with nothing
//! written.

mod common;

use common::{run_ok, study, text};
use rotor::signature::OrbitKind;

#[test]
fn orbit_draws_its_samples_unless_told_not_to() {
    let dir = tempfile::tempdir().unwrap();
    let (drawn, plain) = (dir.path().join("drawn.h5"), dir.path().join("plain.h5"));
    let orbit = || study(env!("CARGO_BIN_EXE_orbit"));
    let out = run_ok(
        orbit()
            .args([
                "--set",
                "torque_ratio=14.45",
                "--t-end",
                "50",
                "--samples",
                "500",
                "--out",
            ])
            .arg(&drawn),
    );
    let line = text(&out);
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).lines().count(),
        1,
        "{line}"
    );
    assert!(
        line.starts_with("orbit: tau = 50 in ") && line.contains(" impacts, "),
        "{line}"
    );
    assert!(line.contains("(+ .png, .svg)"), "{line}");
    common::assert_schema("orbit", &drawn, &[]);
    // The signature attributes of the second half, whatever it is this early.
    let f = store::FileReader::open(&drawn).unwrap();
    let name = f.attr_str("/", "signature").unwrap();
    assert!(OrbitKind::from_name(&name).is_some(), "{name}");
    assert!(f.attr_i64("/", "signature_period").unwrap() >= 0);
    assert!(f.attr_i64("/", "force_levels").unwrap() >= 0);
    for ext in ["png", "svg"] {
        let f = drawn.with_extension(ext);
        assert!(
            f.metadata().is_ok_and(|m| m.len() > 1000),
            "{} missing",
            f.display()
        );
    }
    run_ok(
        orbit()
            .args(["--t-end", "50", "--samples", "500", "--no-plot", "--out"])
            .arg(&plain),
    );
    assert!(plain.exists() && !plain.with_extension("png").exists());

    let never = dir.path().join("never.h5");
    let bad = orbit()
        .args(["--t-end=-1", "--out"])
        .arg(&never)
        .output()
        .unwrap();
    common::assert_refused(
        "--t-end=-1",
        &bad,
        1,
        &["--t-end must be a positive number"],
    );
    assert!(!never.exists());
}

/// The signature of the second half of a long run: on the calibrated rotor from rest at
/// T/Ta = 14.45 the paper's lemon (pins 0 and 2 in turn), at T/Ta = 30 the impactless
/// whirl.
#[test]
fn orbit_names_the_second_half_of_its_run() {
    let dir = tempfile::tempdir().unwrap();
    for (torque, kind) in [("14.45", "lemon"), ("30", "whirl")] {
        let out = dir.path().join(format!("orbit-{torque}.h5"));
        run_ok(
            study(env!("CARGO_BIN_EXE_orbit"))
                .args(["--params", "data/params/calibrated.toml", "--set"])
                .arg(format!("torque_ratio={torque}"))
                .args(["--t-end", "1500", "--out"])
                .arg(&out),
        );
        let f = store::FileReader::open(&out).unwrap();
        let label = f.attr_str("/", "signature_label").unwrap();
        assert_eq!(f.attr_str("/", "signature").unwrap(), kind, "{label}");
        if kind == "lemon" {
            assert!(label.contains("pins 0,2"), "{label}");
            assert!(f.attr_i64("/", "signature_period").unwrap() >= 1, "{label}");
        }
    }
}
