//! Comparing the datasets of two files, dataset by dataset.
//!
//! Two float elements `a`, `b` agree
//!
//! ```text
//!     bit for bit:            bits(a) = bits(b)                  (NaN = NaN, 0 != -0)
//!     within (rtol, atol):    |a - b| <= atol + rtol max(|a|, |b|)      (or both NaN)
//! ```
//!
//! and integers agree when equal. Attributes are not compared here: provenance (time,
//! command line) differs between any two runs; the parameters are attributes and are
//! compared by the caller when wanted ([`FileReader::parameters`]).

use crate::error::Result;
use crate::reader::FileReader;
use crate::value::{DType, DatasetInfo};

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
    /// bit, NaNs included). Attributes are not compared: provenance (time, command line)
    /// differs between any two runs. This is the check behind "the same inputs give the
    /// same datasets".
    pub fn dataset_difference(&self, other: &FileReader) -> Result<Option<String>> {
        Ok(self
            .compare_datasets(other, Agreement::Bits)?
            .iter()
            .find(|c| c.difference.is_some())
            .map(DatasetComparison::describe))
    }
}
