//! Parameters files and overrides that are wrong: each is refused with one line naming
//! the file, the line and what is wrong; whatever the bytes, no panic. The committed
//! files still read to the values written in them.

use std::path::{Path, PathBuf};

use model::Params;
use model::params::{DriveKind, KEYS, ParamError};
use proptest::prelude::*;

fn params_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params")
}

fn write(dir: &Path, name: &str, text: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn error_of(text: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", text.as_bytes());
    let e = Params::from_toml_file(&p).unwrap_err().to_string();
    assert!(!e.contains('\n'), "not one line: {e}");
    assert!(e.contains(&p.display().to_string()), "file not named: {e}");
    (e, p.display().to_string())
}

#[test]
fn a_truncated_file_names_the_file_and_the_line() {
    let text = std::fs::read_to_string(params_dir().join("baseline.toml")).unwrap();
    // Cut just after `zeta = ` : the value is missing on that line.
    let at = text.find("zeta = ").unwrap() + "zeta = ".len();
    let line = text[..at].matches('\n').count() + 1;
    let (e, _) = error_of(&text[..at]);
    assert!(e.contains(&format!("line {line},")), "{e}");
    // Cut inside a string: an unterminated string.
    let at = text.find("\"quadratic\"").unwrap() + 4;
    let line = text[..at].matches('\n').count() + 1;
    let (e, _) = error_of(&text[..at]);
    assert!(e.contains(&format!("line {line},")), "{e}");
}

#[test]
fn broken_syntax_names_the_line_and_column() {
    let (e, _) = error_of("kappa = 0.03\nzeta = 0.01\nmu = = 0.2\n");
    assert!(e.contains("line 3, column 6"), "{e}");
    let (e, _) = error_of("[bearing\nkp = 1\n");
    assert!(e.contains("line 1,"), "{e}");
}

#[test]
fn not_utf8_names_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "latin1.toml", b"kappa = 0.03\n# r\xe9glage\n");
    let e = Params::from_toml_file(&p).unwrap_err().to_string();
    assert!(e.contains("latin1.toml") && e.contains("line 2,"), "{e}");
    assert!(e.contains("UTF-8"), "{e}");
}

#[test]
fn an_unknown_key_in_a_table_is_named_with_its_table_and_line() {
    let (e, _) = error_of("kappa = 0.03\n\n[bearing]\nkp = 900.0\nkapa = 0.04\n");
    assert!(
        e.contains("line 5")
            && e.contains("`bearing.kapa`")
            && e.contains("unknown parameter key `kapa`"),
        "{e}"
    );
    // Also in a nested and an inline table, and as an array of tables.
    let (e, _) = error_of("[a.b]\nzeta = 0.01\nnope = 1\n");
    assert!(e.contains("line 3") && e.contains("`a.b.nope`"), "{e}");
    let (e, _) = error_of("drive = \"quadratic\"\nrotor = { kappa = 0.03, mus = 1 }\n");
    assert!(e.contains("line 2") && e.contains("`rotor.mus`"), "{e}");
    let (e, _) = error_of("[[pins]]\nkp = 1.0\n");
    assert!(e.contains("`pins`"), "{e}");
}

#[test]
fn a_value_of_the_wrong_type_is_named_with_its_line() {
    let (e, _) = error_of("kappa = 0.03\n[drive_law]\ndrive = \"electric\"\n");
    assert!(
        e.contains("line 3") && e.contains("`drive_law.drive`"),
        "{e}"
    );
    assert!(e.contains("\"electric\""), "{e}");
}

#[test]
fn a_key_in_two_tables_is_refused_naming_both() {
    let (e, _) = error_of("[a]\nkappa = 0.03\n\n[b]\nkappa = 0.04\n");
    assert!(
        e.contains("`kappa` is given twice")
            && e.contains("`a.kappa` on line 2")
            && e.contains("`b.kappa` on line 5"),
        "{e}"
    );
    let (e, _) = error_of("kp = 900.0\n[bearing]\nkp = 1000.0\n");
    assert!(
        e.contains("`kp` on line 1") && e.contains("`bearing.kp` on line 3"),
        "{e}"
    );
    // A key given twice in one table is TOML's own error, with its line.
    let (e, _) = error_of("kappa = 0.03\nkappa = 0.04\n");
    assert!(e.contains("line 2,"), "{e}");
}

#[test]
fn tables_still_flatten() {
    let p = Params::from_toml_str("[rotor]\nkappa = 0.02\n[bearing]\nkp = 900.0\n", "t").unwrap();
    assert_eq!((p.kappa, p.kp), (0.02, 900.0));
}

#[test]
fn invalid_values_name_the_file() {
    let (e, _) = error_of("kp = -1.0\nlp = 9.0\n");
    assert!(e.contains("kp = -1") && e.contains("lp = 9"), "{e}");
}

#[test]
fn bad_overrides_are_named() {
    for (o, needle) in [
        ("kappa", "override `kappa` is not of the form key=value"),
        ("kapa=0.03", "unknown parameter key `kapa`"),
        (
            "kappa=abc",
            "parameter `kappa`: expected a number, got \"abc\"",
        ),
        ("kappa=", "parameter `kappa`: expected a number, got \"\""),
        ("kappa=nan", "kappa = NaN"),
        ("kp=inf", "kp = inf"),
        ("n_pins=2.5", "n_pins = 2.5"),
        ("ring=1", "parameter `ring`: expected true or false, got 1"),
        ("=1", "unknown parameter key ``"),
    ] {
        let e = Params::baseline()
            .apply_overrides(&[o])
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{o}: {e}");
        assert!(!e.contains('\n'), "{o}: {e}");
    }
}

/// The values a file states, read line by line independently of the TOML parser: `key =
/// value  # comment`, tables ignored (the committed files have none).
fn stated_values(text: &str) -> Vec<(String, String)> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            let (k, v) = l.split_once('=').unwrap();
            (k.trim().to_string(), v.trim().to_string())
        })
        .collect()
}

#[test]
fn committed_files_read_to_the_values_written_in_them() {
    let mut seen = 0;
    for entry in std::fs::read_dir(params_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        seen += 1;
        let text = std::fs::read_to_string(&path).unwrap();
        let p = Params::from_toml_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let stated = stated_values(&text);
        assert!(stated.len() >= 15, "{}", path.display());
        for (k, v) in &stated {
            match k.as_str() {
                "ring" => assert_eq!(p.ring.to_string(), *v),
                "drive" => assert_eq!(
                    p.drive,
                    if v == "\"linear\"" {
                        DriveKind::Linear
                    } else {
                        DriveKind::QuadraticDrag
                    }
                ),
                _ => {
                    assert!(KEYS.iter().any(|i| i.key == k), "{k}");
                    let want: f64 = v.parse().unwrap();
                    assert_eq!(p.get(k), Some(want), "{}: {k}", path.display());
                }
            }
        }
        // Keys the file leaves out keep the baseline's values.
        let base = Params::baseline();
        for info in KEYS {
            if !stated.iter().any(|(k, _)| k == info.key)
                && !matches!(info.key, "rho" | "kw" | "mu_ring")
            {
                assert_eq!(p.get(info.key), base.get(info.key), "{}", info.key);
            }
        }
    }
    assert!(seen >= 3, "only {seen} files in {}", params_dir().display());
}

/// Checks that reading `bytes` either succeeds with valid parameters or fails with one
/// line naming the file.
fn read_or_named_error(bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "fuzzed.toml", bytes);
    match Params::from_toml_file(&p) {
        Ok(params) => prop_assert!(params.validate().is_ok()),
        Err(e) => {
            let text = e.to_string();
            prop_assert!(text.contains(&p.display().to_string()), "{}", text);
            prop_assert!(!text.contains('\n'), "{}", text);
            if let ParamError::Toml { line, .. } = e {
                let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
                prop_assert!(line >= 1 && line <= lines, "line {} of {}", line, lines);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        read_or_named_error(&bytes)?;
    }

    #[test]
    fn arbitrary_text_of_toml_characters(text in "[a-z_=.\\[\\]{}\"',# 0-9\n+-]{0,200}") {
        read_or_named_error(text.as_bytes())?;
    }

    #[test]
    fn edited_baseline(edits in proptest::collection::vec((any::<usize>(), any::<u8>(), 0..3u8), 1..8)) {
        let mut bytes = std::fs::read(params_dir().join("baseline.toml")).unwrap();
        for (at, b, op) in edits {
            let at = at % (bytes.len() + 1);
            match op {
                0 if at < bytes.len() => bytes[at] = b,
                1 => bytes.insert(at, b),
                _ => bytes.truncate(at),
            }
        }
        read_or_named_error(&bytes)?;
    }

    #[test]
    fn arbitrary_overrides(o in "[a-z_0-9]{0,8}=?[a-z0-9.,\\[\\]e+-]{0,12}") {
        let mut p = Params::baseline();
        if let Err(e) = p.apply_overrides(&[o.as_str()]) {
            let text = e.to_string();
            prop_assert!(!text.contains('\n'), "{}", text);
            prop_assert!(!text.is_empty());
        }
    }
}
