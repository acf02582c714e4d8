//! Whether two output files hold the same results: every dataset bit for bit and every
//! attribute but the named provenance ones.
#![allow(dead_code)]

use std::path::Path;

use store::{Agreement, FileReader};

/// Panics, naming every dataset and attribute that differs, unless the files at `a` and
/// `b` hold the same datasets (paths, types, shapes, values bit for bit) and the same
/// attributes on every object except the root attributes in `ignore_root`. Returns the
/// number of datasets and attributes compared, so that a caller can check the comparison
/// covered something.
pub fn assert_same_results(a: &Path, b: &Path, ignore_root: &[&str]) -> (usize, usize) {
    let open =
        |p: &Path| FileReader::open(p).unwrap_or_else(|e| panic!("opening {}: {e}", p.display()));
    let (ra, rb) = (open(a), open(b));
    let datasets = ra.compare_datasets(&rb, Agreement::Bits).unwrap();
    let differing: Vec<String> = datasets
        .iter()
        .filter(|c| c.difference.is_some())
        .map(|c| c.describe())
        .collect();
    let attributes = ra.compare_attributes(&rb, ignore_root).unwrap();
    let attr_lines: Vec<String> = attributes.iter().map(|d| d.describe()).collect();
    assert!(
        differing.is_empty() && attr_lines.is_empty(),
        "{} and {} differ:\n  datasets: {}\n  attributes: {}",
        a.display(),
        b.display(),
        differing.join("\n    "),
        attr_lines.join("\n    ")
    );
    let mut objects = vec!["/".to_string()];
    objects.extend(ra.groups().unwrap());
    objects.extend(ra.datasets().unwrap());
    let n_attrs = objects
        .iter()
        .map(|o| ra.attrs(o).unwrap().len())
        .sum::<usize>();
    (datasets.len(), n_attrs)
}
