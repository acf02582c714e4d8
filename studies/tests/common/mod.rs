//! Running a study binary as a user does, shared by the tests that do.
//!
//! Each test file is its own crate and uses part of this module.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
