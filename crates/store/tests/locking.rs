//! With `--features libhdf5`: a published file opens whatever advisory lock another open
//! description of it holds.
//!
//! libhdf5 opens files without close-on-exec and takes a `flock` on them, and a `flock`
//! belongs to the open file description, which a child process inherits. A child spawned
//! by any thread (the provenance's `git`, a plotting tool) while libhdf5 writes a file
//! keeps that file's exclusive lock alive after the writer has closed and published it,
//! and a libhdf5 open of the published file then failed ("unable to lock file, errno 11").
//! The test holds such a lock itself, from a second open description, deterministically.
#![cfg(feature = "libhdf5")]

mod common;

use std::fs::File;

use store::{Engine, FileWriter};

#[test]
fn a_file_locked_by_another_description_still_opens() {
    let dir = tempfile::tempdir().unwrap();
    for writer in Engine::all() {
        let path = common::write_sample(&dir.path().join(format!("{writer:?}.h5")), *writer);
        // What a child inherits from a libhdf5 write: an exclusive lock on the inode.
        let held = File::open(&path).unwrap();
        held.try_lock().unwrap();
        for reader in Engine::all() {
            common::check_sample(&path, *reader);
        }
        drop(held);
    }
}

#[test]
fn a_locked_leftover_temporary_does_not_stop_a_commit() {
    // A leftover `<name>.tmp` (a killed run) still locked by a child of that run.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let temp = FileWriter::create_with(&path, Engine::LibHdf5)
        .unwrap()
        .temp_path()
        .to_path_buf();
    std::fs::write(&temp, b"left by a killed run").unwrap();
    let held = File::open(&temp).unwrap();
    held.try_lock().unwrap();
    let path = common::write_sample(&path, Engine::LibHdf5);
    drop(held);
    common::check_sample(&path, Engine::LibHdf5);
    assert!(!temp.exists(), "the temporary file was not published");
}
