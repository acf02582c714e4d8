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

/// Runs the study at `bin` with `args`, then `--threads N --out FILE`, on one and on two
/// threads (`one.h5` and `two.h5` in `dir`); asserts that the two files hold the same
/// datasets bit for bit and returns their readers, one thread's first.
pub fn one_and_two_threads(bin: &str, args: &[&str], dir: &Path) -> (FileReader, FileReader) {
    let run = |threads: &str, name: &str| {
        let out = dir.join(name);
        run_ok(
            study(bin)
                .args(args)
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
