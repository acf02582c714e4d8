//! Bad options are refused before any work: one line on standard error naming the option,
//! the value and why, status 1, nothing on standard output, and no backtrace even with
//! `RUST_BACKTRACE=1`.

use std::process::Command;

#[test]
fn bad_options_are_refused_in_one_line_without_a_backtrace() {
    let cases: [(&[&str], &[&str]); 6] = [
        (&["--reps", "0"], &["--reps", "got 0"]),
        (&["--scipy-timeout", "0"], &["--scipy-timeout", "got 0"]),
        (&["--scipy-timeout=-2"], &["--scipy-timeout", "got -2"]),
        (&["--scipy-timeout", "nan"], &["--scipy-timeout", "got NaN"]),
        (
            &["--scipy-timeout", "inf"],
            &["--scipy-timeout", "positive", "got inf"],
        ),
        (
            &["--scipy-timeout", "1e300"],
            &["--scipy-timeout 1e300", "timer"],
        ),
    ];
    for (args, needles) in cases {
        let what = format!("bench_integrator {}", args.join(" "));
        let out = Command::new(env!("CARGO_BIN_EXE_bench_integrator"))
            .args(args)
            .env("RUST_BACKTRACE", "1")
            .env("RUST_LIB_BACKTRACE", "1")
            .output()
            .expect("the binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(out.status.code(), Some(1), "{what}: {stderr}");
        assert!(out.stdout.is_empty(), "{what}: wrote to stdout");
        assert_eq!(lines.len(), 1, "{what}: not one line: {stderr}");
        assert!(lines[0].starts_with("error: "), "{what}: {stderr}");
        for n in needles {
            assert!(lines[0].contains(n), "{what}: {n:?} missing in {stderr}");
        }
        for n in ["backtrace", "panicked", ".rs:"] {
            assert!(!stderr.contains(n), "{what}: {n:?} in {stderr}");
        }
    }
}
