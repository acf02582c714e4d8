//! `compare` on real study output: two runs of the same inputs agree bit for bit (exit
//! 0); a slightly changed torque is named among the parameters and its datasets differ (exit 1)
//! unless the tolerance covers them; an unreadable file is an error naming it (exit 2).

mod common;

use common::{run_ok, study, text};

fn orbit(out: &std::path::Path, torque: &str, t_end: &str) {
    run_ok(
        study(env!("CARGO_BIN_EXE_orbit"))
            .args(["--params", "data/params/baseline.toml", "--set"])
            .arg(format!("torque_ratio={torque}"))
            .args(["--t-end", t_end, "--out"])
            .arg(out),
    );
}

#[test]
fn compare_tells_same_runs_from_changed_ones() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        dir.path().join("a.h5"),
        dir.path().join("b.h5"),
        dir.path().join("c.h5"),
    );
    // To tau = 20: 17 impacts, along which the changed run only drifts.
    orbit(&a, "14.45", "20");
    orbit(&b, "14.45", "20");
    orbit(&c, "14.450000001", "20");
    let compare = || study(env!("CARGO_BIN_EXE_compare"));

    let same = compare().arg(&a).arg(&b).output().unwrap();
    assert_eq!(same.status.code(), Some(0), "{}", text(&same));
    assert!(text(&same).contains(" 0 differ"), "{}", text(&same));

    let changed = compare().arg(&a).arg(&c).output().unwrap();
    let t = text(&changed);
    assert_eq!(changed.status.code(), Some(1), "{t}");
    assert!(t.contains("torque_ratio: 14.45 / 14.450000001"), "{t}");
    assert!(t.contains("/final_state["), "{t}");

    // A 1e-9 change of the torque moves the state by about 1e-7 (the onset forces, zero
    // in one run, by 5e-8): a relative tolerance alone does not cover those, an absolute
    // floor does.
    let rel = compare()
        .arg(&a)
        .arg(&c)
        .args(["--rtol", "1e-3"])
        .output()
        .unwrap();
    assert_eq!(rel.status.code(), Some(1), "{}", text(&rel));
    assert!(
        text(&rel).contains("/events/normal_force[0]"),
        "{}",
        text(&rel)
    );
    let loose = compare()
        .arg(&a)
        .arg(&c)
        .args(["--rtol", "1e-3", "--atol", "1e-6"])
        .output()
        .unwrap();
    assert_eq!(loose.status.code(), Some(0), "{}", text(&loose));

    let missing = dir.path().join("missing.h5");
    let bad = compare().arg(&a).arg(&missing).output().unwrap();
    assert_eq!(bad.status.code(), Some(2), "{}", text(&bad));
    assert!(text(&bad).contains("missing.h5"), "{}", text(&bad));

    let neg = compare().arg(&a).arg(&b).arg("--rtol=-1").output().unwrap();
    assert_eq!(neg.status.code(), Some(2));
    assert!(text(&neg).contains("--rtol must be a non-negative number, got -1"));
}

/// A reader that goes away (`compare ... | head`) ends the program quietly with the
/// shell's broken-pipe status, not a panic message.
#[test]
fn closed_stdout_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.h5");
    orbit(&a, "14.45", "5");
    // A pipe whose reading end is closed before the program starts.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = study(env!("CARGO_BIN_EXE_compare"))
        .arg(&a)
        .arg(&a)
        .stdout(writer)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
