//! With `--features libhdf5`: each engine reads the other's files.
#![cfg(feature = "libhdf5")]

mod common;

use store::{Engine, FileReader};

#[test]
fn libhdf5_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_sample(&dir.path().join("c.h5"), Engine::LibHdf5);
    common::check_sample(&path, Engine::LibHdf5);
}

#[test]
fn libhdf5_reads_pure_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_sample(&dir.path().join("p.h5"), Engine::Pure);
    common::check_sample(&path, Engine::LibHdf5);
}

#[test]
fn pure_reads_libhdf5_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_sample(&dir.path().join("c.h5"), Engine::LibHdf5);
    common::check_sample(&path, Engine::Pure);
    let r = FileReader::open_with(&path, Engine::Pure).unwrap();
    assert_eq!(
        r.attr_str("/", "hdf5_engine").unwrap(),
        Engine::LibHdf5.name()
    );
}

#[test]
fn both_engines_see_the_same_content() {
    let dir = tempfile::tempdir().unwrap();
    for writer in Engine::all() {
        let path = common::write_sample(&dir.path().join(format!("{writer:?}.h5")), *writer);
        let a = FileReader::open_with(&path, Engine::Pure).unwrap();
        let b = FileReader::open_with(&path, Engine::LibHdf5).unwrap();
        assert_eq!(a.datasets().unwrap(), b.datasets().unwrap());
        assert_eq!(a.groups().unwrap(), b.groups().unwrap());
        for g in std::iter::once("/".to_owned()).chain(a.groups().unwrap()) {
            assert_eq!(a.attrs(&g).unwrap(), b.attrs(&g).unwrap(), "{g}");
        }
        for d in a.datasets().unwrap() {
            let (x, y) = (a.attrs(&d).unwrap(), b.attrs(&d).unwrap());
            assert_eq!(x, y, "{d}");
            assert_eq!(a.info(&d).unwrap(), b.info(&d).unwrap(), "{d}");
        }
    }
}
