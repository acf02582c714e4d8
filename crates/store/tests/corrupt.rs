//! Reading damaged files: arbitrary bytes, and valid files with bytes flipped, cut or
//! inserted. Whatever the bytes, the reader never panics (nor prints a panic message), and
//! every failure is an error naming the file and what is wrong.

mod common;

use std::path::Path;

use proptest::prelude::*;
use store::{DType, Engine, FileReader, StoreError};

/// Everything a study reads: every group's and dataset's attributes, every dataset's
/// values, the parameters. Returns the first error.
fn read_everything(path: &Path) -> store::Result<usize> {
    let r = FileReader::open_with(path, Engine::Pure)?;
    let mut values = 0;
    let groups = r.groups()?;
    for g in std::iter::once("/".to_string()).chain(groups) {
        r.attrs(&g)?;
        r.parameters(&g)?;
        r.exists(&g);
    }
    for d in r.datasets()? {
        r.attrs(&d)?;
        values += match r.info(&d)?.dtype {
            DType::Float => r.read_f64(&d)?.data.len(),
            DType::Integer => r.read_i64(&d)?.data.len(),
            _ => 0,
        };
    }
    Ok(values)
}

/// The failure of reading `bytes`, written to a file, if any: it must name the file and say
/// what is wrong, in one line.
fn check(bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("damaged.h5");
    std::fs::write(&path, bytes).unwrap();
    if let Err(e) = read_everything(&path) {
        let text = e.to_string();
        prop_assert!(!text.contains('\n'), "more than one line: {text}");
        // Errors about one object of a file that opened (a name or type that no longer
        // matches) name the object; the caller names the file. Every other one names
        // the file itself.
        match &e {
            StoreError::Corrupt { file, what } => {
                prop_assert_eq!(file, &path);
                prop_assert!(text.contains(&path.display().to_string()), "{}", text);
                prop_assert!(!what.is_empty());
            }
            StoreError::NotFound { path: p }
            | StoreError::WrongKind { path: p, .. }
            | StoreError::TypeMismatch { path: p, .. } => {
                prop_assert!(p.starts_with('/'), "{}", text);
            }
            StoreError::AttrNotFound { path: p, name } => {
                prop_assert!(p.starts_with('/') && !name.is_empty(), "{}", text);
            }
            other => prop_assert!(false, "unexpected error kind: {other:?}"),
        }
    }
    Ok(())
}

fn sample() -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_sample(&dir.path().join("sample.h5"), Engine::Pure);
    std::fs::read(path).unwrap()
}

#[test]
fn the_sample_reads_whole() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("whole.h5");
    std::fs::write(&path, sample()).unwrap();
    // 7 + 7 + 6 + 24 + the empty and one-element datasets of the fixture.
    assert_eq!(read_everything(&path).unwrap(), 7 + 7 + 6 + 24 + 1);
}

#[test]
fn not_hdf5_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in [
        ("empty.h5", &b""[..]),
        ("text.h5", &b"kappa = 0.035\n"[..]),
        ("head.h5", &sample()[..64]),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        let e = read_everything(&path).unwrap_err();
        assert!(
            matches!(&e, StoreError::Corrupt { file, .. } if file == &path),
            "{name}: {e:?}"
        );
        assert!(e.to_string().contains(name), "{e}");
    }
}

#[test]
fn a_cut_file_is_corrupt_not_missing_its_objects() {
    let bytes = sample();
    let whole = tempfile::tempdir().unwrap();
    let whole = {
        let p = whole.path().join("whole.h5");
        std::fs::write(&p, &bytes).unwrap();
        FileReader::open(&p).unwrap()
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cut.h5");
    let (mut corrupt, mut refused_at_open) = (0, 0);
    for keep in (0..bytes.len()).step_by(bytes.len() / 97 + 1) {
        std::fs::write(&path, &bytes[..keep]).unwrap();
        let r = match FileReader::open(&path) {
            Ok(r) => r,
            Err(e) => {
                assert!(
                    e.to_string().contains(&path.display().to_string()),
                    "the file cut to {keep} bytes: the error does not name it: {e}"
                );
                refused_at_open += 1;
                continue;
            }
        };
        for d in common::SAMPLE_DATASETS {
            let (got, want) = match whole.info(d).unwrap().dtype {
                DType::Float => (
                    r.read_f64(d).map(|a| format!("{:?}", a.data)),
                    format!("{:?}", whole.read_f64(d).unwrap().data),
                ),
                _ => (
                    r.read_i64(d).map(|a| format!("{:?}", a.data)),
                    format!("{:?}", whole.read_i64(d).unwrap().data),
                ),
            };
            match got {
                Ok(v) => assert_eq!(v, want, "{d} of the file cut to {keep} bytes"),
                Err(StoreError::Corrupt { file, .. }) if file == path => corrupt += 1,
                Err(e) => panic!("{d} of the file cut to {keep} bytes: {e:?}"),
            }
        }
    }
    // The pure engine opens many cut files and finds the loss when it reads an object;
    // the reference library (feature libhdf5) refuses every cut file when it opens it.
    if cfg!(feature = "libhdf5") {
        assert!(refused_at_open > 0, "no cut file was refused");
    } else {
        assert!(corrupt > 0, "no cut was found corrupt");
    }
}

/// Asserts that opening `path` fails with an error naming `name`, whose cause says
/// `cause`.
fn assert_open_fails(path: &Path, name: &str, cause: &str) {
    let e = FileReader::open(path).unwrap_err();
    assert!(e.to_string().contains(name), "{e}");
    assert!(
        std::error::Error::source(&e)
            .unwrap()
            .to_string()
            .contains(cause),
        "{e}"
    );
}

#[test]
fn a_directory_or_a_missing_file_is_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    assert_open_fails(dir.path(), &dir.path().display().to_string(), "directory");
    assert_open_fails(&dir.path().join("missing.h5"), "missing.h5", "not found");
}

/// One edit of a valid file.
#[derive(Clone, Debug)]
enum Edit {
    /// Set byte `at` (modulo the length) to `to`.
    Set { at: usize, to: u8 },
    /// Cut the file to `keep` bytes (modulo the length).
    Truncate { keep: usize },
    /// Insert `n` zero bytes at `at`.
    Insert { at: usize, n: usize },
    /// Remove `n` bytes at `at`.
    Remove { at: usize, n: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        6 => (any::<usize>(), any::<u8>()).prop_map(|(at, to)| Edit::Set { at, to }),
        1 => any::<usize>().prop_map(|keep| Edit::Truncate { keep }),
        1 => (any::<usize>(), 1..16usize).prop_map(|(at, n)| Edit::Insert { at, n }),
        1 => (any::<usize>(), 1..16usize).prop_map(|(at, n)| Edit::Remove { at, n }),
    ]
}

fn apply(bytes: &mut Vec<u8>, e: &Edit) {
    if bytes.is_empty() {
        return;
    }
    let len = bytes.len();
    match *e {
        Edit::Set { at, to } => bytes[at % len] = to,
        Edit::Truncate { keep } => bytes.truncate(keep % len),
        Edit::Insert { at, n } => {
            let at = at % len;
            bytes.splice(at..at, std::iter::repeat_n(0, n));
        }
        Edit::Remove { at, n } => {
            let at = at % len;
            bytes.drain(at..(at + n).min(len));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        check(&bytes)?;
    }

    #[test]
    fn arbitrary_bytes_behind_a_signature(tail in proptest::collection::vec(any::<u8>(), 0..2048)) {
        // The HDF5 signature and a superblock version, then anything.
        let mut bytes = b"\x89HDF\r\n\x1a\n".to_vec();
        bytes.extend(tail);
        check(&bytes)?;
    }

    #[test]
    fn edited_valid_file(edits in proptest::collection::vec(edit(), 1..6)) {
        let mut bytes = sample();
        for e in &edits {
            apply(&mut bytes, e);
        }
        check(&bytes)?;
    }
}
