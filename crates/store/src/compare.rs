//! Comparing the datasets of two files, dataset by dataset.
//!
//! Two float elements `a`, `b` agree
//!
//! ```text
//!     bit for bit:            bits(a) = bits(b)                  (NaN = NaN, 0 != -0)
//!     within (rtol, atol):    |a - b| <= atol + rtol max(|a|, |b|)      (or both NaN)
//! ```
//!
//! and integers agree when equal.
//!
//! Attributes are compared separately ([`FileReader::compare_attributes`]), on every
//! object (the root, every group, every dataset), float values bit for bit as above,
//! leaving out the root attributes the caller names: provenance such as the creation
//! time and the command line ([`RUN_PROVENANCE_ATTRS`]) differs between any two runs
//! of the same inputs, and the writing engine's name ([`schema::HDF5_ENGINE_ATTR`])
//! between engines.

use crate::error::Result;
use crate::reader::FileReader;
use crate::schema;
use crate::value::{AttrValue, DType, DatasetInfo};

/// The root attributes that differ between two runs of the same inputs and the same
/// build: when the file was created, and the command line (which names the output file
/// and options such as `--threads` that do not change the results). Everything else a
/// run stores, its results included, is expected to be the same.
pub const RUN_PROVENANCE_ATTRS: &[&str] = &[schema::CREATED_UTC_ATTR, schema::COMMAND_LINE_ATTR];

/// How two float elements must agree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Agreement {
    /// The same bits (the check behind "the same inputs give the same datasets").
    Bits,
    /// `|a - b| <= atol + rtol max(|a|, |b|)` (both NaN agree); integers still exactly.
    Within {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance, for values near zero.
        atol: f64,
    },
}

impl Agreement {
    fn floats(self, a: f64, b: f64) -> bool {
        match self {
            Agreement::Bits => a.to_bits() == b.to_bits(),
            Agreement::Within { rtol, atol } => {
                (a.is_nan() && b.is_nan())
                    || a == b
                    || (a - b).abs() <= atol + rtol * a.abs().max(b.abs())
            }
        }
    }
}

/// The values of a dataset present in both files with the same type and shape, where
/// some elements disagree.
#[derive(Clone, Debug, PartialEq)]
pub struct ValueDifference {
    /// Elements that disagree.
    pub differing: usize,
    /// Elements in the dataset.
    pub total: usize,
    /// Flat (row-major) index of the first disagreeing element.
    pub first_index: usize,
    /// The first disagreeing element in each file, formatted.
    pub first_values: (String, String),
    /// Largest `|a - b|` over the disagreeing elements with finite values.
    pub max_abs: f64,
    /// Largest `|a - b| / max(|a|, |b|)` over the same elements.
    pub max_rel: f64,
}

/// How one dataset of the first file differs from the second's.
#[derive(Clone, Debug, PartialEq)]
pub enum Difference {
    /// Only the first file has it.
    OnlyInFirst,
    /// Only the second file has it.
    OnlyInSecond,
    /// Both have it, with another type or shape.
    Layout(DatasetInfo, DatasetInfo),
    /// Same type and shape, some values disagree.
    Values(ValueDifference),
    /// A type this crate does not read (strings, compound types).
    NotCompared(DType),
}

/// One dataset path of either file and how it compares (`None`: it agrees).
#[derive(Clone, Debug, PartialEq)]
pub struct DatasetComparison {
    /// Full path of the dataset.
    pub path: String,
    /// How it differs, if it does.
    pub difference: Option<Difference>,
}

impl DatasetComparison {
    /// One line: `path: what differs`, or `path: same`.
    pub fn describe(&self) -> String {
        let p = &self.path;
        match &self.difference {
            None => format!("{p}: same"),
            Some(Difference::OnlyInFirst) => format!("{p}: only in the first file"),
            Some(Difference::OnlyInSecond) => format!("{p}: only in the second file"),
            Some(Difference::Layout(a, b)) => {
                format!(
                    "{p}: {} {:?} and {} {:?}",
                    a.dtype, a.shape, b.dtype, b.shape
                )
            }
            Some(Difference::Values(v)) => format!(
                "{p}[{}]: {} and {} ({} of {} elements differ, max |a-b| {:e}, max relative {:e})",
                v.first_index,
                v.first_values.0,
                v.first_values.1,
                v.differing,
                v.total,
                v.max_abs,
                v.max_rel
            ),
            Some(Difference::NotCompared(t)) => format!("{p}: {t} datasets are not compared"),
        }
    }
}

/// Compares two equally long slices element by element.
fn values<T: Copy>(
    a: &[T],
    b: &[T],
    agree: impl Fn(T, T) -> bool,
    show: impl Fn(T) -> String,
    as_f64: impl Fn(T) -> f64,
) -> Option<ValueDifference> {
    let mut out: Option<ValueDifference> = None;
    for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
        if agree(x, y) {
            continue;
        }
        let d = out.get_or_insert_with(|| ValueDifference {
            differing: 0,
            total: a.len(),
            first_index: i,
            first_values: (show(x), show(y)),
            max_abs: 0.0,
            max_rel: 0.0,
        });
        d.differing += 1;
        let (fx, fy) = (as_f64(x), as_f64(y));
        let abs = (fx - fy).abs();
        if abs.is_finite() {
            d.max_abs = d.max_abs.max(abs);
            d.max_rel = d.max_rel.max(abs / fx.abs().max(fy.abs()));
        }
    }
    out
}

impl FileReader {
    /// Every dataset path of either file, sorted, with how it compares under `agreement`.
    pub fn compare_datasets(
        &self,
        other: &FileReader,
        agreement: Agreement,
    ) -> Result<Vec<DatasetComparison>> {
        let (mine, theirs) = (self.datasets()?, other.datasets()?);
        let mut paths: Vec<String> = mine.iter().chain(&theirs).cloned().collect();
        paths.sort();
        paths.dedup();
        let mut out = Vec::with_capacity(paths.len());
        for path in paths {
            let difference = match (mine.contains(&path), theirs.contains(&path)) {
                (true, false) => Some(Difference::OnlyInFirst),
                (false, true) => Some(Difference::OnlyInSecond),
                _ => self.compare_one(other, &path, agreement)?,
            };
            out.push(DatasetComparison { path, difference });
        }
        Ok(out)
    }

    fn compare_one(
        &self,
        other: &FileReader,
        path: &str,
        agreement: Agreement,
    ) -> Result<Option<Difference>> {
        let (a, b) = (self.info(path)?, other.info(path)?);
        if a != b {
            return Ok(Some(Difference::Layout(a, b)));
        }
        Ok(match a.dtype {
            DType::Float => {
                let (x, y) = (self.read_f64(path)?.data, other.read_f64(path)?.data);
                values(
                    &x,
                    &y,
                    |p, q| agreement.floats(p, q),
                    |v| format!("{v:e}"),
                    |v| v,
                )
                .map(Difference::Values)
            }
            DType::Integer => {
                let (x, y) = (self.read_i64(path)?.data, other.read_i64(path)?.data);
                values(&x, &y, |p, q| p == q, |v| v.to_string(), |v| v as f64)
                    .map(Difference::Values)
            }
            t @ (DType::String | DType::Other(_)) => Some(Difference::NotCompared(t)),
        })
    }

    /// The first way the datasets of `other` differ from this file's, or `None` when the
    /// two files hold the same datasets (same paths, shapes and values, floats bit for
    /// bit, NaNs included). Attributes are not compared here (see
    /// [`FileReader::compare_attributes`]): provenance (time, command line) differs between
    /// any two runs. This is the check behind "the same inputs give the same datasets".
    pub fn dataset_difference(&self, other: &FileReader) -> Result<Option<String>> {
        Ok(self
            .compare_datasets(other, Agreement::Bits)?
            .iter()
            .find(|c| c.difference.is_some())
            .map(DatasetComparison::describe))
    }
}

/// Whether two attribute values are the same, floats bit for bit (NaN = NaN, 0 != -0).
fn same_attr(a: &AttrValue, b: &AttrValue) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    match (a, b) {
        (AttrValue::F64(x), AttrValue::F64(y)) => x.to_bits() == y.to_bits(),
        (AttrValue::F64Array(x), AttrValue::F64Array(y)) => bits(x) == bits(y),
        _ => a == b,
    }
}

/// One attribute that is in one file only or has another value in the other.
#[derive(Clone, Debug, PartialEq)]
pub struct AttributeDifference {
    /// Path of the object (group or dataset) that carries it; `/` for the root.
    pub object: String,
    /// Name of the attribute.
    pub name: String,
    /// Its value in the first file (`None`: absent).
    pub first: Option<AttrValue>,
    /// Its value in the second file (`None`: absent).
    pub second: Option<AttrValue>,
}

impl AttributeDifference {
    /// One line: `object@name: first / second`.
    pub fn describe(&self) -> String {
        let show = |v: &Option<AttrValue>| match v {
            None => "absent".to_string(),
            Some(v) => format!("{v:?}"),
        };
        format!(
            "{}@{}: {} / {}",
            self.object,
            self.name,
            show(&self.first),
            show(&self.second)
        )
    }
}

impl FileReader {
    /// Every attribute of every object (the root, groups and datasets) of either file
    /// that differs between the two: present in one only, or with another type or value
    /// (floats bit for bit). Root attributes named in `ignore_root` are left out (e.g.
    /// [`RUN_PROVENANCE_ATTRS`]); attributes of other objects never are. Sorted by object
    /// path, then name; empty when the files carry the same attributes.
    pub fn compare_attributes(
        &self,
        other: &FileReader,
        ignore_root: &[&str],
    ) -> Result<Vec<AttributeDifference>> {
        let objects = |r: &FileReader| -> Result<Vec<String>> {
            let mut v = vec!["/".to_string()];
            v.extend(r.groups()?);
            v.extend(r.datasets()?);
            Ok(v)
        };
        let mut paths = objects(self)?;
        paths.extend(objects(other)?);
        paths.sort();
        paths.dedup();
        let attrs = |r: &FileReader, p: &str| -> Result<Vec<(String, AttrValue)>> {
            if p == "/" || r.exists(p) {
                r.attrs(p)
            } else {
                Ok(Vec::new())
            }
        };
        let mut out = Vec::new();
        for path in paths {
            let (mine, theirs) = (attrs(self, &path)?, attrs(other, &path)?);
            let mut names: Vec<&str> = mine
                .iter()
                .chain(&theirs)
                .map(|(n, _)| n.as_str())
                .collect();
            names.sort_unstable();
            names.dedup();
            for name in names {
                if path == "/" && ignore_root.contains(&name) {
                    continue;
                }
                let find = |list: &[(String, AttrValue)]| {
                    list.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone())
                };
                let (first, second) = (find(&mine), find(&theirs));
                let same = match (&first, &second) {
                    (Some(a), Some(b)) => same_attr(a, b),
                    _ => false,
                };
                if !same {
                    out.push(AttributeDifference {
                        object: path.clone(),
                        name: name.to_string(),
                        first,
                        second,
                    });
                }
            }
        }
        Ok(out)
    }
}
