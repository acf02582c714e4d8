//! The options every study shares (`studies::cli::CommonArgs`): a study refuses those
//! that have no meaning for it, in one line naming the option, with a non-zero exit and
//! nothing written (not even the output directory), whatever `RUST_BACKTRACE` says.

use std::process::Command;

/// Each study, the arguments it needs to start, and the shared options it refuses.
const REFUSED: &[(&str, &str, &[&str], &[&str])] = &[
    ("basins", env!("CARGO_BIN_EXE_basins"), &[], &["--range"]),
    (
        "branches",
        env!("CARGO_BIN_EXE_branches"),
        &[],
        &["--fresh"],
    ),
    (
        "calibrate",
        env!("CARGO_BIN_EXE_calibrate"),
        &[],
        &["--fresh", "--range"],
    ),
    (
        "fig4",
        env!("CARGO_BIN_EXE_fig4"),
        &[],
        &["--no-plot", "--fresh", "--range"],
    ),
    (
        "fig5",
        env!("CARGO_BIN_EXE_fig5"),
        &[],
        &["--quick", "--no-plot", "--fresh", "--range"],
    ),
    (
        "fig9",
        env!("CARGO_BIN_EXE_fig9"),
        &[],
        &["--quick", "--fresh", "--range"],
    ),
    (
        "lyapunov",
        env!("CARGO_BIN_EXE_lyapunov"),
        &[],
        &["--quick", "--no-plot", "--fresh", "--range"],
    ),
    (
        "orbit",
        env!("CARGO_BIN_EXE_orbit"),
        &["--t-end", "1"],
        &["--quick", "--fresh", "--range"],
    ),
    ("regimes", env!("CARGO_BIN_EXE_regimes"), &[], &["--range"]),
    ("ta", env!("CARGO_BIN_EXE_ta"), &[], &["--fresh", "--range"]),
];

#[test]
fn a_shared_option_without_meaning_for_a_study_is_refused() {
    for &(name, bin, needs, refused) in REFUSED {
        for &option in refused {
            let dir = tempfile::tempdir().unwrap();
            let mut cmd = Command::new(bin);
            cmd.current_dir(dir.path())
                .env("RUST_BACKTRACE", "1")
                .args(needs)
                .args(["--no-progress", "--threads", "1", option]);
            if option == "--range" {
                cmd.arg("1:2");
            }
            let out = cmd.output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{name} {option}: accepted");
            assert_eq!(
                err,
                format!("error: {name}: {option} does not apply to this study\n"),
                "{name} {option}"
            );
            assert!(out.stdout.is_empty(), "{name} {option}: printed on stdout");
            let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
            assert!(left.is_empty(), "{name} {option}: wrote {left:?}");
        }
    }
}
