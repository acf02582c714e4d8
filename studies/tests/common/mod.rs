//! Running a study binary as a user does, shared by the tests that do.
//!
//! Each test file is its own crate and uses part of this module.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use store::FileReader;

/// The workspace root, where the studies find `data/params/`.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A command for the study binary at `bin` (`env!("CARGO_BIN_EXE_<name>")`), run from
/// the workspace root.
pub fn study(bin: &str) -> Command {
    let mut c = Command::new(bin);
    c.current_dir(workspace_root());
    c
}

/// A run's standard output and error, one after the other.
pub fn text(out: &Output) -> String {
    format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Runs `cmd` and returns its output; panics with that output unless it succeeded.
pub fn run_ok(cmd: &mut Command) -> Output {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{:?} did not start: {e}", cmd.get_program()));
    assert!(
        out.status.success(),
        "{:?} failed: {}",
        cmd.get_program(),
        text(&out)
    );
    out
}

/// Runs the study `name` with `args` (words separated by spaces), then `--threads N
/// --out FILE`, on one and on two threads (`one.h5` and `two.h5` in `dir`); asserts that
/// the two files hold the same datasets bit for bit and returns their readers, one
/// thread's first.
pub fn one_and_two_threads(name: &str, args: &str, dir: &Path) -> (FileReader, FileReader) {
    let run = |threads: &str, file: &str| {
        let out = dir.join(file);
        run_ok(
            study(bin(name))
                .args(args.split_whitespace())
                .args(["--threads", threads, "--out"])
                .arg(&out),
        );
        FileReader::open(&out).unwrap()
    };
    let (ra, rb) = (run("1", "one.h5"), run("2", "two.h5"));
    assert_eq!(ra.dataset_difference(&rb).unwrap(), None);
    (ra, rb)
}

/// Checks a study's output file against the schema registry (`store::schema`): every
/// dataset is documented with its type and unit, and every documented dataset of the
/// study is written except those matching an `optional` prefix (a dataset of another
/// option, `"/sweep/regime"` without `--regimes`).
pub fn assert_schema(study: &str, path: &Path, optional: &[&str]) {
    let f = FileReader::open(path).unwrap();
    let report = store::schema::check_file(study, &f).unwrap();
    assert!(
        report.is_consistent(),
        "{study}: {} against the schema: undocumented {:#?}, mismatched {:#?}",
        path.display(),
        report.undocumented,
        report.mismatched
    );
    let missing: Vec<&String> = report
        .missing
        .iter()
        .filter(|m| !optional.iter().any(|o| m.starts_with(o)))
        .collect();
    assert!(
        missing.is_empty(),
        "{study}: documented but not written: {missing:#?}"
    );
}

/// The path of this package's binary `name` (`env!("CARGO_BIN_EXE_<name>")`).
pub fn bin(name: &str) -> &'static str {
    macro_rules! binaries {
        ($($b:ident),*) => {
            match name {
                $(stringify!($b) => env!(concat!("CARGO_BIN_EXE_", stringify!($b))),)*
                other => panic!("no binary `{other}` in the studies package"),
            }
        };
    }
    binaries!(
        basins,
        bearings,
        branches,
        calibrate,
        calibrate_claims,
        claims,
        compare,
        fig3,
        fig4,
        fig5,
        fig6,
        fig9,
        lyapunov,
        orbit,
        prove,
        regimes,
        report,
        ta
    )
}

/// A study command with backtraces asked for, as a user debugging might have set.
pub fn with_backtraces(bin: &str) -> Command {
    let mut c = study(bin);
    c.env("RUST_BACKTRACE", "1").env("RUST_LIB_BACKTRACE", "1");
    c
}

/// Asserts `out` is a refusal: status `code`, nothing on stdout, exactly one line on
/// stderr, `error: ` and containing every needle, no backtrace.
pub fn assert_refused(what: &str, out: &Output, code: i32, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(out.status.code(), Some(code), "{what}: {}", text(out));
    assert!(
        out.stdout.is_empty(),
        "{what}: wrote to stdout: {}",
        text(out)
    );
    assert_eq!(lines.len(), 1, "{what}: not one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{what}: {stderr}");
    for n in needles {
        assert!(lines[0].contains(n), "{what}: {n:?} missing in {stderr}");
    }
    for n in ["backtrace", "panicked", "at src/", ".rs:"] {
        assert!(!stderr.contains(n), "{what}: {n:?} in {stderr}");
    }
}

/// Asserts nothing was written in `dir` (the parent of every `--out` of the tests).
pub fn assert_nothing_written(what: &str, dir: &Path) {
    let left: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "{what}: left {left:?}");
}
