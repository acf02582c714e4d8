//! Parameters files and overrides that are wrong: each is refused with one line naming
//! the file, the line and what is wrong; whatever the bytes, no panic. The committed
//! files still read to the values written in them.

use std::path::{Path, PathBuf};

use model::Params;
use model::params::{BearingKind, DriveKind, KEYS, ParamError};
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

/// Asserts that the file `text` is refused ([`error_of`]) with an error containing each of
/// `needles`.
fn assert_refused_naming(text: &str, needles: &[&str]) {
    let (e, _) = error_of(text);
    for needle in needles {
        assert!(e.contains(needle), "{e}");
    }
}

#[test]
fn broken_syntax_names_the_line_and_column() {
    assert_refused_naming(
        "kappa = 0.03\nzeta = 0.01\nmu = = 0.2\n",
        &["line 3, column 6"],
    );
    assert_refused_naming("[bearing\nkp = 1\n", &["line 1,"]);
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
    for (text, needles) in [
        (
            "kappa = 0.03\n\n[bearing]\nkp = 900.0\nkapa = 0.04\n",
            &["line 5", "`bearing.kapa`", "unknown parameter key `kapa`"][..],
        ),
        // Also in a nested and an inline table, and as an array of tables.
        ("[a.b]\nzeta = 0.01\nnope = 1\n", &["line 3", "`a.b.nope`"]),
        (
            "drive = \"quadratic\"\nrotor = { kappa = 0.03, mus = 1 }\n",
            &["line 2", "`rotor.mus`"],
        ),
        ("[[pins]]\nkp = 1.0\n", &["`pins`"]),
    ] {
        assert_refused_naming(text, needles);
    }
}

#[test]
fn a_value_of_the_wrong_type_is_named_with_its_line() {
    let text = "kappa = 0.03\n[drive_law]\ndrive = \"electric\"\n";
    assert_refused_naming(text, &["line 3", "`drive_law.drive`", "\"electric\""]);
}

#[test]
fn a_key_in_two_tables_is_refused_naming_both() {
    for (text, needles) in [
        (
            "[a]\nkappa = 0.03\n\n[b]\nkappa = 0.04\n",
            &[
                "`kappa` is given twice",
                "`a.kappa` on line 2",
                "`b.kappa` on line 5",
            ][..],
        ),
        (
            "kp = 900.0\n[bearing]\nkp = 1000.0\n",
            &["`kp` on line 1", "`bearing.kp` on line 3"],
        ),
        // A key given twice in one table is TOML's own error, with its line.
        ("kappa = 0.03\nkappa = 0.04\n", &["line 2,"]),
    ] {
        assert_refused_naming(text, needles);
    }
}

#[test]
fn tables_still_flatten() {
    let p = Params::from_toml_str("[rotor]\nkappa = 0.02\n[bearing]\nkp = 900.0\n", "t").unwrap();
    assert_eq!((p.kappa, p.kp), (0.02, 900.0));
}

#[test]
fn invalid_values_name_the_file() {
    assert_refused_naming("kp = -1.0\nlp = 9.0\n", &["kp = -1", "lp = 9"]);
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
                // The ball bearing's flags, stored as 1 and 0.
                flag if model::contact::ball_bearing::FLAG_KEYS.contains(&flag) => assert_eq!(
                    p.get(flag).map(|x| x != 0.0).map(|b| b.to_string()),
                    Some(v.clone()),
                    "{}: {flag}",
                    path.display()
                ),
                "bearing" => assert_eq!(format!("\"{}\"", p.bearing_kind().name()), *v),
                "drive" => assert_eq!(
                    p.drive,
                    if v == "\"linear\"" {
                        DriveKind::Linear
                    } else {
                        DriveKind::QuadraticDrag
                    }
                ),
                _ => {
                    let b = p.bearing_kind();
                    assert!(
                        KEYS.iter().any(|i| i.key == k) || b.declares(k),
                        "{}: {k}",
                        path.display()
                    );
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

/// The error of `overrides` on the baseline, checked to be one line.
fn override_error(overrides: &[&str]) -> String {
    let e = Params::baseline()
        .apply_overrides(overrides)
        .map(|_| ())
        .expect_err(&format!("{overrides:?} accepted"))
        .to_string();
    assert!(!e.contains('\n'), "{overrides:?}: {e}");
    e
}

#[test]
fn a_bad_bearing_is_refused_naming_it_and_the_accepted_ones() {
    let e = override_error(&["bearing=ballz"]);
    assert!(
        e.contains("parameter `bearing`") && e.contains("\"ballz\""),
        "{e}"
    );
    for b in BearingKind::ALL {
        assert!(
            e.contains(&format!("\"{}\"", b.name())),
            "{} not listed: {e}",
            b.name()
        );
    }
    let e = override_error(&["bearing=1"]);
    assert!(
        e.contains("parameter `bearing`") && e.contains("got 1"),
        "{e}"
    );
    let (e, _) = error_of("kappa = 0.03\nbearing = \"balls\"\n");
    assert!(
        e.contains("line 2") && e.contains("\"balls\"") && e.contains("\"turning_race\""),
        "{e}"
    );
}

#[test]
fn a_law_key_is_refused_unless_the_bearing_declares_it() {
    for (overrides, key) in [
        (&["psi0=0.5"][..], "psi0"),
        (&["bearing=pins", "dpsi0=1"][..], "dpsi0"),
        (&["race_inertia=0.2", "bearing=ring"][..], "race_inertia"),
        (&["bearing=none", "psi0=0"][..], "psi0"),
    ] {
        let e = override_error(overrides);
        let chosen = Params::baseline().bearing_kind();
        assert!(e.contains(&format!("{key} = ")), "{overrides:?}: {e}");
        assert!(e.contains("not a key of bearing"), "{overrides:?}: {e}");
        assert!(e.contains("\"turning_race\""), "{overrides:?}: {e}");
        let named = overrides
            .iter()
            .find_map(|o| o.strip_prefix("bearing="))
            .unwrap_or(chosen.name());
        assert!(
            e.contains(&format!("bearing \"{named}\"")),
            "{overrides:?}: {e}"
        );
    }
    // In a file too, with the file named.
    let (e, _) = error_of("psi0 = 0.5\n");
    assert!(
        e.contains("psi0 = 0.5") && e.contains("bearing \"pins\""),
        "{e}"
    );
    // A key no bearing declares stays unknown.
    let e = override_error(&["bearing=turning_race", "zr0=1"]);
    assert!(e.contains("unknown parameter key `zr0`"), "{e}");
    // The declared keys are accepted with their bearing, in any order.
    let mut p = Params::baseline();
    p.apply_overrides(&[
        "psi0=0.5",
        "race_inertia=0.2",
        "bearing=turning_race",
        "dpsi0=-1",
    ])
    .unwrap();
    assert_eq!(p.bearing_kind(), BearingKind::TurningRace);
    assert_eq!(p.law_initial(), [0.5, -1.0]);
    assert_eq!(p.get("race_inertia"), Some(0.2));
    assert_eq!(p.initial_state().len(), 8);
    // Left out, they take the law's defaults: the race at rest.
    let mut q = Params::baseline();
    q.apply_overrides(&["bearing=turning_race"]).unwrap();
    assert_eq!(q.law_initial(), [0.0, 0.0]);
    assert!(q.get("race_inertia").is_some_and(|j| j > 0.0));
    // Bad values of them are refused naming the key.
    for (o, needle) in [
        ("race_inertia=0", "race_inertia = 0"),
        ("race_inertia=-1", "race_inertia = -1"),
        ("psi0=nan", "psi0 = NaN"),
        ("dpsi0=inf", "dpsi0 = inf"),
    ] {
        let e = override_error(&["bearing=turning_race", o]);
        assert!(e.contains(needle), "{o}: {e}");
    }
}

#[test]
fn a_bearing_contradicting_ring_or_the_pins_is_refused_naming_both_keys() {
    for (overrides, other) in [
        (&["bearing=none", "ring=true"][..], "ring = true"),
        (&["ring=true", "bearing=none"][..], "ring = true"),
        (&["bearing=ring", "ring=false"][..], "ring = false"),
        (&["bearing=turning_race", "ring=false"][..], "ring = false"),
        (&["bearing=ring", "n_pins=4"][..], "n_pins = 4"),
        (&["n_pins=3", "bearing=none"][..], "n_pins = 3"),
        (
            &["bearing=turning_race", "pin_angles=0,1"][..],
            "pin_angles = [0.0, 1.0]",
        ),
        (&["bearing=pins", "n_pins=0"][..], "n_pins = 0"),
    ] {
        let e = override_error(overrides);
        let b = overrides
            .iter()
            .find_map(|o| o.strip_prefix("bearing="))
            .unwrap();
        assert!(
            e.contains(&format!("bearing = \"{b}\"")),
            "{overrides:?}: {e}"
        );
        assert!(
            e.contains(&format!("conflicts with {other}")),
            "{overrides:?}: {e}"
        );
    }
    // In one file, whatever the order of the keys.
    for text in [
        "bearing = \"none\"\nring = true\n",
        "ring = true\nbearing = \"none\"\n",
        "[b]\nring = true\n[a]\nbearing = \"none\"\n",
    ] {
        let (e, _) = error_of(text);
        assert!(
            e.contains("bearing = \"none\"") && e.contains("conflicts with ring = true"),
            "{text:?}: {e}"
        );
    }
    // Settings that agree are accepted.
    for (overrides, kind) in [
        (
            &["bearing=none", "ring=false", "n_pins=0"][..],
            BearingKind::Free,
        ),
        (&["bearing=ring", "ring=true"][..], BearingKind::Ring),
        (
            &["bearing=pins", "ring=false", "n_pins=6"][..],
            BearingKind::Pins,
        ),
        (
            &["bearing=turning_race", "n_pins=0"][..],
            BearingKind::TurningRace,
        ),
    ] {
        let mut p = Params::baseline();
        p.apply_overrides(overrides)
            .unwrap_or_else(|e| panic!("{overrides:?}: {e}"));
        assert_eq!(p.bearing_kind(), kind, "{overrides:?}");
    }
}

#[test]
fn the_old_keys_still_select_the_bearing() {
    for (overrides, kind, ring, pins) in [
        (&[][..], BearingKind::Pins, true, 4),
        (&["ring=false"][..], BearingKind::Pins, false, 4),
        (&["n_pins=0"][..], BearingKind::Ring, true, 0),
        (&["n_pins=0", "ring=false"][..], BearingKind::Free, false, 0),
        (&["bearing=ring"][..], BearingKind::Ring, true, 0),
        (&["bearing=none"][..], BearingKind::Free, false, 0),
        (
            &["bearing=turning_race"][..],
            BearingKind::TurningRace,
            true,
            0,
        ),
    ] {
        let mut p = Params::baseline();
        p.apply_overrides(overrides).unwrap();
        assert_eq!(p.bearing_kind(), kind, "{overrides:?}");
        assert_eq!(
            (p.ring, p.pin_angle_list().len()),
            (ring, pins),
            "{overrides:?}"
        );
    }
    // A file with ring = false and no pins is the bearing "none".
    let p = Params::from_toml_str("ring = false\nn_pins = 0\n", "t").unwrap();
    assert_eq!(p.bearing_kind(), BearingKind::Free);
    // A later source's bearing replaces an earlier one's ring and pins: the baseline
    // file states n_pins = 4 and ring = true.
    let mut p = Params::from_toml_file(&params_dir().join("baseline.toml")).unwrap();
    p.apply_overrides(&["bearing=none"]).unwrap();
    assert_eq!((p.ring, p.pin_angle_list().len()), (false, 0));
    // And forgets the race's keys when the bearing changes.
    let mut p = Params::from_toml_file(&params_dir().join("turning_race.toml")).unwrap();
    assert_eq!(p.bearing_kind(), BearingKind::TurningRace);
    p.apply_overrides(&["bearing=ring"]).unwrap();
    assert_eq!((p.get("psi0"), p.law_initial().len()), (None, 0));
}

#[test]
fn the_bearing_and_its_keys_round_trip_through_toml() {
    for overrides in [
        &[
            "bearing=turning_race",
            "race_inertia=0.3",
            "psi0=1.5",
            "dpsi0=-0.25",
        ][..],
        &["bearing=none"][..],
        &["bearing=ring", "kw=5000"][..],
        &["ring=false", "n_pins=0"][..],
    ] {
        let mut p = Params::baseline();
        p.apply_overrides(overrides).unwrap();
        let q = Params::from_toml_str(&p.to_toml(), "round trip")
            .unwrap_or_else(|e| panic!("{overrides:?}: {e}\n{}", p.to_toml()));
        assert_eq!(q.bearing_kind(), p.bearing_kind(), "{overrides:?}");
        assert_eq!(q.resolved().len(), p.resolved().len(), "{overrides:?}");
        for (a, b) in p.resolved().iter().zip(q.resolved()) {
            assert_eq!((a.0.key, a.1), (b.0.key, b.1), "{overrides:?}");
        }
        assert_eq!(q.initial_state(), p.initial_state(), "{overrides:?}");
    }
}
