//! Dataset comparison within relative and absolute tolerances: what agrees, what is counted, and the
//! largest differences reported, on files built with known perturbations.

use store::{Agreement, AttrValue, Difference, FileReader, FileWriter};

fn file(dir: &std::path::Path, name: &str, x: &[f64], k: &[i64], extra: bool) -> FileReader {
    let path = dir.join(name);
    let mut w = FileWriter::create(&path).unwrap();
    w.write_f64("/g/x", x, &[x.len()]).unwrap();
    w.write_i64("/g/k", k, &[k.len()]).unwrap();
    if extra {
        w.write_f64("/h/only", &[1.0], &[1]).unwrap();
    }
    w.commit().unwrap();
    FileReader::open(&path).unwrap()
}

#[test]
fn relative_agreement_counts_and_measures_the_differences() {
    let dir = tempfile::tempdir().unwrap();
    let base = [1.0, -2.0, f64::NAN, 0.0, 1e300];
    let a = file(dir.path(), "a.h5", &base, &[1, 2, 3], false);
    // One element off in its last bit, one by 1e-9 relative, one by -0.0 against 0.0.
    let mut x = base;
    x[0] = f64::from_bits(1.0f64.to_bits() + 1);
    x[1] = -2.0 * (1.0 + 1e-9);
    x[3] = -0.0;
    let b = file(dir.path(), "b.h5", &x, &[1, 2, 4], true);

    let find = |list: &[store::DatasetComparison], p: &str| {
        list.iter()
            .find(|c| c.path == p)
            .unwrap_or_else(|| panic!("{p} missing"))
            .difference
            .clone()
    };
    let bits = a.compare_datasets(&b, Agreement::Bits).unwrap();
    let paths: Vec<&str> = bits.iter().map(|c| c.path.as_str()).collect();
    assert_eq!(paths, ["/g/k", "/g/x", "/h/only"]);
    match find(&bits, "/g/x") {
        Some(Difference::Values(v)) => {
            assert_eq!((v.differing, v.total, v.first_index), (3, 5, 0));
            // The largest relative difference is the 1e-9 one, the largest absolute 2e-9.
            assert!((v.max_rel - 1e-9 / (1.0 + 1e-9)).abs() < 1e-15, "{v:?}");
            assert!((v.max_abs - 2e-9).abs() < 1e-15, "{v:?}");
        }
        other => panic!("/g/x: {other:?}"),
    }
    match find(&bits, "/g/k") {
        Some(Difference::Values(v)) => {
            assert_eq!((v.differing, v.first_index), (1, 2));
            assert_eq!(v.first_values, ("3".to_string(), "4".to_string()));
        }
        other => panic!("/g/k: {other:?}"),
    }
    assert_eq!(find(&bits, "/h/only"), Some(Difference::OnlyInSecond));
    assert_eq!(
        b.compare_datasets(&a, Agreement::Bits).unwrap()[2].difference,
        Some(Difference::OnlyInFirst)
    );

    // Within 1e-12 only the 1e-9 element still differs; within 1e-8 none does. NaN
    // against NaN and -0 against 0 agree; the integers stay exact.
    let loose = a
        .compare_datasets(
            &b,
            Agreement::Within {
                rtol: 1e-12,
                atol: 0.0,
            },
        )
        .unwrap();
    match find(&loose, "/g/x") {
        Some(Difference::Values(v)) => assert_eq!((v.differing, v.first_index), (1, 1)),
        other => panic!("/g/x: {other:?}"),
    }
    let looser = a
        .compare_datasets(
            &b,
            Agreement::Within {
                rtol: 1e-8,
                atol: 0.0,
            },
        )
        .unwrap();
    assert_eq!(find(&looser, "/g/x"), None);
    assert!(matches!(find(&looser, "/g/k"), Some(Difference::Values(_))));
    assert!(
        looser[1].describe().ends_with(": same"),
        "{}",
        looser[1].describe()
    );
    // An absolute floor covers the 2e-9 difference without any relative tolerance.
    let floor = a
        .compare_datasets(
            &b,
            Agreement::Within {
                rtol: 0.0,
                atol: 3e-9,
            },
        )
        .unwrap();
    assert_eq!(find(&floor, "/g/x"), None);
    let short = a
        .compare_datasets(
            &b,
            Agreement::Within {
                rtol: 0.0,
                atol: 1e-9,
            },
        )
        .unwrap();
    assert!(matches!(find(&short, "/g/x"), Some(Difference::Values(_))));
}

/// A file with one dataset and attributes on the root, a group and the dataset: `root`
/// and `leaf` are the values of the root's and the dataset's `result` attributes.
fn with_attrs(
    dir: &std::path::Path,
    name: &str,
    created: &str,
    root: f64,
    leaf: &[f64],
    extra: bool,
) -> FileReader {
    let path = dir.join(name);
    let mut w = FileWriter::create(&path).unwrap();
    w.write_f64("/g/x", &[1.0, 2.0], &[2]).unwrap();
    w.set_attr("/", store::schema::CREATED_UTC_ATTR, created)
        .unwrap();
    w.set_attr(
        "/",
        store::schema::COMMAND_LINE_ATTR,
        format!("run --out {name}"),
    )
    .unwrap();
    w.set_attr("/", "result", root).unwrap();
    w.set_attr("/", "missing", f64::NAN).unwrap();
    w.set_attr("/g", "count", 3_i64).unwrap();
    // The ignored names are ignored on the root only: here they are results.
    w.set_attr("/g", store::schema::CREATED_UTC_ATTR, created)
        .unwrap();
    w.set_attr("/g/x", "result", leaf.to_vec()).unwrap();
    if extra {
        w.set_attr("/g/x", "note", "only here").unwrap();
    }
    w.commit().unwrap();
    FileReader::open(&path).unwrap()
}

#[test]
fn attributes_compare_bit_for_bit_on_every_object_except_the_named_root_ones() {
    use store::compare::RUN_PROVENANCE_ATTRS;
    let dir = tempfile::tempdir().unwrap();
    let ignore = RUN_PROVENANCE_ATTRS;
    let a = with_attrs(
        dir.path(),
        "a.h5",
        "2026-01-01T00:00:00Z",
        0.1,
        &[1.5, 0.0],
        false,
    );
    // Another time and command line, the same results: once the root's provenance is
    // left out, only the group's attribute of the same name differs (it is not
    // provenance there); with nothing left out, the root's two differ as well.
    let same = with_attrs(
        dir.path(),
        "b.h5",
        "2026-01-02T00:00:00Z",
        0.1,
        &[1.5, 0.0],
        false,
    );
    let named = |list: &[store::compare::AttributeDifference]| -> Vec<(String, String)> {
        list.iter()
            .map(|d| (d.object.clone(), d.name.clone()))
            .collect()
    };
    let pair = |o: &str, n: &str| (o.to_string(), n.to_string());
    assert_eq!(
        named(&a.compare_attributes(&same, ignore).unwrap()),
        [pair("/g", "created_utc")]
    );
    assert_eq!(
        named(&a.compare_attributes(&same, &[]).unwrap()),
        [
            pair("/", "command_line"),
            pair("/", "created_utc"),
            pair("/g", "created_utc")
        ]
    );

    // One bit off in the root's result, -0 against 0 in the dataset's, an attribute in
    // the second file only: three differences, with both values (or absent).
    let next = f64::from_bits(0.1f64.to_bits() + 1);
    let c = with_attrs(
        dir.path(),
        "c.h5",
        "2026-01-01T00:00:00Z",
        next,
        &[1.5, -0.0],
        true,
    );
    let d = a.compare_attributes(&c, ignore).unwrap();
    assert_eq!(
        named(&d),
        [
            pair("/", "result"),
            pair("/g/x", "note"),
            pair("/g/x", "result")
        ]
    );
    assert_eq!(d[0].first, Some(AttrValue::F64(0.1)));
    assert_eq!(d[0].second, Some(AttrValue::F64(next)));
    assert_eq!(
        (
            d[1].first.as_ref(),
            d[1].second.as_ref().and_then(AttrValue::as_str)
        ),
        (None, Some("only here"))
    );
    assert_eq!(d[1].describe(), "/g/x@note: absent / Str(\"only here\")");
    assert_eq!(d[2].second, Some(AttrValue::F64Array(vec![1.5, -0.0])));
}
