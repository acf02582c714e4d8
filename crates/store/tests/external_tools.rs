//! Interop proof with the reference tools: `h5dump` (libhdf5) and h5py through
//! `.ci/check_hdf5.py`.
//!
//! These tests need the tools, so they are `#[ignore]`d: on a machine without them
//! `cargo test` reports them as ignored rather than passing without checking anything.
//! `.ci/run` installs the tools and runs them with `-- --ignored`, and there a missing
//! tool fails the test.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use store::Engine;

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.ci/check_hdf5.py")
}

/// Panics, naming the tool and how to install it, unless `cmd args` runs and succeeds.
fn require(cmd: &str, args: &[&str], install: &str) {
    let ok = Command::new(cmd)
        .args(args)
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(ok, "`{cmd} {}` failed: {install}", args.join(" "));
}

fn require_h5dump() {
    require("h5dump", &["--version"], "install hdf5-tools");
}

fn require_h5py() {
    require("python3", &["-c", "import h5py"], "pip install h5py");
}

/// `.ci/check_hdf5.py` run by `python3` on the file at `path` with the options `args`.
fn check_hdf5_py(path: &Path, args: &[&str]) -> std::process::Output {
    Command::new("python3")
        .arg(script())
        .arg(path)
        .args(args)
        .output()
        .unwrap()
}

fn write_for(engine: Engine, dir: &Path) -> PathBuf {
    common::write_sample(&dir.join(format!("sample-{engine:?}.h5")), engine)
}

/// `h5dump` of the file at `path`. Read-only inspection needs no file locks; HDF5 1.10's
/// locking is known to refuse files spuriously on some file systems and under load.
fn h5dump(path: &Path) -> std::process::Output {
    Command::new("h5dump")
        .env("HDF5_USE_FILE_LOCKING", "FALSE")
        .arg(path)
        .output()
        .unwrap()
}

/// Calls `check` with each engine and the sample file it wrote in a fresh folder.
fn for_each_engine_file(mut check: impl FnMut(Engine, &Path)) {
    let dir = tempfile::tempdir().unwrap();
    for &engine in Engine::all() {
        let path = write_for(engine, dir.path());
        check(engine, &path);
    }
}

#[test]
#[ignore = "needs h5dump and h5py; .ci/run installs them and runs them with --ignored"]
fn h5dump_reads_every_engine_file() {
    require_h5dump();
    for_each_engine_file(|engine, path| {
        let out = h5dump(path);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && stderr.trim().is_empty(),
            "h5dump failed on {engine:?} file:\n{stderr}\n{stdout}"
        );
        for needle in [
            "DATASET \"time\"",
            "DATASET \"cube\"",
            "( 2, 3, 4 )",
            "ATTRIBUTE \"git_commit\"",
            "ATTRIBUTE \"kappa.unit\"",
            "0.035",
            "\"0=free,1=pin,2=ring\"",
            "unicode ok: ", // h5dump prints non-ASCII bytes as octal escapes
        ] {
            assert!(
                stdout.contains(needle),
                "{engine:?}: `{needle}` missing:\n{stdout}"
            );
        }
        println!("h5dump OK on {engine:?} file");
    });
}

#[test]
#[ignore = "needs h5dump and h5py; .ci/run installs them and runs them with --ignored"]
fn h5py_reads_every_dataset_and_attribute() {
    require_h5py();
    for_each_engine_file(|engine, path| {
        let mut args = Vec::new();
        for d in common::SAMPLE_DATASETS {
            args.extend(["--expect-dataset", d]);
        }
        args.extend([
            "--expect-attr",
            "/@git_commit",
            "--expect-attr",
            "/parameters/model@kappa.unit",
        ]);
        let out = check_hdf5_py(path, &args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "check_hdf5.py failed on {engine:?} file:\n{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // strings must come back as str, not bytes
        assert!(stdout.contains("@git_commit = str"), "{stdout}");
        assert!(
            stdout.contains("/grid/cube (dataset) int64 shape=(2, 3, 4)"),
            "{stdout}"
        );
        println!("h5py OK on {engine:?} file");
    });
    // and the script fails on a missing dataset
    let dir = tempfile::tempdir().unwrap();
    let path = write_for(Engine::Pure, dir.path());
    let out = check_hdf5_py(&path, &["--expect-dataset", "/not/there"]);
    assert_eq!(out.status.code(), Some(1));
}

#[test]
#[ignore = "needs h5dump and h5py; .ci/run installs them and runs them with --ignored"]
fn appended_row_log_opens_in_tools() {
    require_h5dump();
    require_h5py();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("log.h5");
    let mut log = store::append::RowLog::create(&path, "rows", 2, 3).unwrap();
    for i in 0..7 {
        log.append_rows(&[f64::from(i), -f64::from(i)]).unwrap();
    }
    drop(log);
    // h5dump sees the unlimited dimension and the rows appended.
    {
        let out = h5dump(&path);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{stdout}");
        assert!(stdout.contains("( 14 ) / ( H5S_UNLIMITED )"), "{stdout}");
    }
    // h5py reads every row.
    {
        let out = check_hdf5_py(&path, &["--expect-dataset", "/rows"]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{stdout}");
        assert!(stdout.contains("float64 shape=(14,)"), "{stdout}");
    }
}
