//! Round trip and failure behaviour with the pure-Rust engine.

mod common;

use store::{Engine, FileReader, FileWriter, StoreError};

#[test]
fn pure_engine_round_trip() {
    let (_dir, path) = common::sample_round_trip(Engine::Pure, Engine::Pure);
    let r = FileReader::open_with(&path, Engine::Pure).unwrap();
    assert_eq!(r.attr_str("/", "hdf5_engine").unwrap(), Engine::Pure.name());
}

#[test]
fn default_engine_round_trip() {
    common::sample_round_trip(Engine::default(), Engine::default());
}

#[test]
fn shape_mismatch_names_the_values() {
    let dir = tempfile::tempdir().unwrap();
    let mut w = FileWriter::create(dir.path().join("x.h5")).unwrap();
    let err = w.write_f64("/a/b", &[1.0, 2.0, 3.0], &[2, 2]).unwrap_err();
    match &err {
        StoreError::ShapeMismatch {
            path,
            shape,
            expected,
            len,
        } => {
            assert_eq!(path, "/a/b");
            assert_eq!(shape, &[2, 2]);
            assert_eq!((*expected, *len), (4, 3));
        }
        other => panic!("{other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("/a/b") && msg.contains("[2, 2]") && msg.contains('3'),
        "{msg}"
    );
    assert!(matches!(
        w.write_i64("/s", &[1], &[]),
        Err(StoreError::EmptyShape { .. })
    ));
}

#[test]
fn bad_paths_and_duplicates_are_typed_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mut w = FileWriter::create(dir.path().join("x.h5")).unwrap();
    assert!(matches!(
        w.write_f64("/a//b", &[1.0], &[1]),
        Err(StoreError::InvalidPath { .. })
    ));
    w.write_f64("/a/b", &[1.0], &[1]).unwrap();
    assert!(matches!(
        w.write_f64("/a/b", &[1.0], &[1]),
        Err(StoreError::AlreadyExists { .. })
    ));
    assert!(matches!(
        w.write_f64("/a/b/c", &[1.0], &[1]),
        Err(StoreError::WrongKind { .. })
    ));
    assert!(matches!(
        w.set_attr("/missing", "x", 1.0),
        Err(StoreError::NotFound { .. })
    ));
    w.set_attr("/a/b", "unit", "m").unwrap();
    assert!(matches!(
        w.set_attr("/a/b", "unit", "s"),
        Err(StoreError::AlreadyExists { .. })
    ));
    let mapping = store::EnumMapping::new(&[(0, "free")]).unwrap();
    let err = w.write_enum("/k", &[0, 3], &[2], &mapping).unwrap_err();
    assert!(err.to_string().contains("code 3"), "{err}");
    assert!(matches!(
        w.write_parameters("/p", &[store::Parameter::new("x.unit", 1.0, "1", "")]),
        Err(StoreError::InvalidPath { .. })
    ));
}

#[test]
fn no_file_under_final_name_without_commit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out").join("run.h5");
    {
        let mut w = FileWriter::create(&path).unwrap();
        w.write_f64("/x", &[1.0, 2.0], &[2]).unwrap();
        // dropped without commit: a failed run
    }
    assert!(!path.exists());
    // a panic half-way through a run
    let p2 = path.clone();
    let result = std::panic::catch_unwind(move || {
        let mut w = FileWriter::create(&p2).unwrap();
        w.write_f64("/x", &[1.0], &[1]).unwrap();
        panic!("simulated failure");
    });
    assert!(result.is_err());
    assert!(!path.exists());
    let leftovers: Vec<_> = std::fs::read_dir(path.parent().unwrap()).unwrap().collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn failed_run_keeps_previous_file_intact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let mut w = FileWriter::create(&path).unwrap();
    w.write_f64("/x", &[1.0], &[1]).unwrap();
    w.commit().unwrap();
    let before = std::fs::read(&path).unwrap();
    {
        let mut w = FileWriter::create(&path).unwrap();
        w.write_f64("/x", &[2.0], &[1]).unwrap();
    }
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn failed_commit_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    // the final name is taken by a non-empty directory: the rename must fail
    let path = dir.path().join("busy.h5");
    std::fs::create_dir(&path).unwrap();
    std::fs::write(path.join("keep"), b"x").unwrap();
    let mut w = FileWriter::create(&path).unwrap();
    w.write_f64("/x", &[1.0], &[1]).unwrap();
    let temp = w.temp_path().to_path_buf();
    assert!(matches!(w.commit(), Err(StoreError::Io { .. })));
    assert!(!temp.exists());
    assert!(path.is_dir());
}

#[test]
fn file_paths_of_the_writer() {
    let dir = tempfile::tempdir().unwrap();
    let w = FileWriter::create(dir.path().join("a.h5")).unwrap();
    assert!(w.temp_path().to_string_lossy().ends_with("a.h5.tmp"));
    assert_eq!(w.temp_path().parent(), w.final_path().parent());
}

/// `dataset_difference`: `None` for the same datasets written twice (attributes aside),
/// and the first differing value, shape or path otherwise; a float that differs in the
/// last bit only, and a NaN against itself, are told apart correctly.
#[test]
fn dataset_difference_compares_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, x: f64, shape: &[usize], extra: bool, stamp: &str| {
        let path = dir.path().join(name);
        let mut w = FileWriter::create(&path).unwrap();
        w.write_f64("/g/x", &[1.0, x, f64::NAN, 4.0], shape)
            .unwrap();
        w.write_i64("/g/k", &[3, 1, 4], &[3]).unwrap();
        if extra {
            w.write_i64("/g/extra", &[0], &[1]).unwrap();
        }
        w.set_attr("/", "stamp", stamp).unwrap();
        w.commit().unwrap();
        FileReader::open(&path).unwrap()
    };
    let a = write("a.h5", 0.1, &[4], false, "first");
    let same = write("same.h5", 0.1, &[4], false, "second");
    assert_eq!(a.dataset_difference(&same).unwrap(), None);
    let bit = write(
        "bit.h5",
        f64::from_bits(0.1f64.to_bits() + 1),
        &[4],
        false,
        "x",
    );
    let d = a.dataset_difference(&bit).unwrap().expect("a difference");
    assert!(d.starts_with("/g/x[1]"), "{d}");
    let shape = write("shape.h5", 0.1, &[2, 2], false, "x");
    let d = a.dataset_difference(&shape).unwrap().expect("a difference");
    assert!(d.starts_with("/g/x") && d.contains("[2, 2]"), "{d}");
    let extra = write("extra.h5", 0.1, &[4], true, "x");
    let d = a.dataset_difference(&extra).unwrap().expect("a difference");
    assert!(d.contains("/g/extra"), "{d}");
}
