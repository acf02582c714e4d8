//! A file checked against the schema registry: the documented datasets pass, an
//! undocumented one, a wrong type and a wrong unit are each reported.

use store::{FileReader, FileWriter, schema};

#[test]
fn a_file_is_checked_against_the_registry() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("basins.h5");
    let mut w = FileWriter::create(&path).unwrap();
    // Documented: the axis by its placeholder row, the labels by their own row (i64,
    // although the placeholder row `/basins/<x>` says f64 and matches the path too).
    w.put("/basins/u0", &[0.1, 0.2], &[2], "eps", "axis")
        .unwrap();
    w.write_i64("/basins/labels", &[0, 1, 1, 0], &[2, 2])
        .unwrap();
    // Wrong unit, wrong type, undocumented.
    w.put("/basins/t_end", &[1.0; 4], &[2, 2], "s", "end")
        .unwrap();
    w.put("/basins/status", &[1.0; 4], &[2, 2], "1", "status")
        .unwrap();
    w.put("/extra", &[1.0], &[1], "1", "not documented")
        .unwrap();
    let r = FileReader::open(w.commit().unwrap()).unwrap();

    let report = schema::check_file("basins", &r).unwrap();
    assert_eq!(report.undocumented, ["/extra"]);
    assert_eq!(report.mismatched.len(), 2, "{:?}", report.mismatched);
    assert!(report.mismatched[0].starts_with("/basins/status: type Float"));
    assert!(report.mismatched[1].starts_with("/basins/t_end: unit"));
    assert!(!report.is_consistent());
    assert!(
        report
            .missing
            .iter()
            .any(|m| m.starts_with("/basins/fractions"))
    );
    assert!(
        !report
            .missing
            .iter()
            .any(|m| m.starts_with("/basins/labels"))
    );

    // Another study documents none of these.
    let other = schema::check_file("fig3", &r).unwrap();
    assert_eq!(other.undocumented.len(), 5);
}
