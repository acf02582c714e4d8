//! Streaming rows to an HDF5 file as they are computed.
//!
//! # What `hdf5-pure` 0.47 can append
//!
//! `hdf5-pure` grows an existing file in place (`File::open_rw`,
//! `Dataset::append`): the target must be a **rank-1**, chunked dataset with an
//! unlimited first dimension. Each append is written and flushed before the
//! superblock is repointed, so a crash leaves the file valid with the previous
//! length. Rank ≥ 2 datasets cannot be appended to in this release, and a
//! [`FileWriter`](crate::FileWriter) file (contiguous datasets) cannot grow.
//!
//! [`RowLog`] builds on that: a single-file journal whose one dataset holds
//! fixed-width rows of f64 flattened into a rank-1 unlimited dataset, with the
//! row width in attribute [`ROW_LEN_ATTR`]. One [`RowLog::append_rows`] call is
//! one in-place append, so after a crash the log holds a whole number of the
//! rows appended so far (an incomplete trailing row, which should not happen,
//! is ignored by [`RowLog::rows`]). The log is always written by the pure
//! engine; it is plain HDF5, readable by [`FileReader`] with any engine and by
//! h5py, which suits rows that other tools read while they grow.
//!
//! The studies' resumable sweeps do not journal through it: their journal
//! (`studies::sweep::journal`) is a file of checksummed records, which a torn
//! write or a damaged byte cannot turn into a wrong result. A `RowLog` has no
//! such check: a damaged value in a chunk reads back as a value.

use std::path::{Path, PathBuf};

use hdf5_pure as h5;

use crate::error::{Result, StoreError};
use crate::reader::FileReader;
use crate::tree::check_name;
use crate::value::Array;

/// Attribute of the log dataset holding the row width.
pub const ROW_LEN_ATTR: &str = "row_len";

use crate::engine::pure::engine_err;

/// An append-only journal of fixed-width f64 rows in one HDF5 file.
pub struct RowLog {
    path: PathBuf,
    dataset: String,
    row_len: usize,
    file: h5::File,
}

impl std::fmt::Debug for RowLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RowLog")
            .field("path", &self.path)
            .field("dataset", &self.dataset)
            .field("row_len", &self.row_len)
            .finish_non_exhaustive()
    }
}

impl RowLog {
    /// Create (or truncate) a log at `path` whose root dataset `dataset` takes rows of
    /// `row_len` values, stored in chunks of `chunk_rows` rows.
    pub fn create(
        path: impl AsRef<Path>,
        dataset: &str,
        row_len: usize,
        chunk_rows: usize,
    ) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        check_name(dataset, dataset)?;
        if row_len == 0 || chunk_rows == 0 {
            return Err(StoreError::ShapeMismatch {
                path: format!("/{dataset}"),
                shape: vec![chunk_rows, row_len],
                expected: 0,
                len: 0,
            });
        }
        let mut b = h5::FileBuilder::new();
        b.create_dataset(dataset)
            .with_f64_data(&[])
            .with_shape(&[0])
            .with_maxshape(&[h5::MaxExtent::Unlimited])
            .with_chunks(&[(row_len * chunk_rows) as u64])
            .set_attr(ROW_LEN_ATTR, h5::AttrValue::I64(row_len as i64));
        let bytes = b
            .finish()
            .map_err(|e| engine_err(path.display().to_string(), e))?;
        crate::writer::write_bytes_synced(&path, &bytes)?;
        Self::open(path, dataset)
    }

    /// Open an existing log for appending.
    pub fn open(path: impl AsRef<Path>, dataset: &str) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let file =
            h5::File::open_rw(&path).map_err(|e| engine_err(path.display().to_string(), e))?;
        let ds = file.dataset(dataset).map_err(|_| StoreError::NotFound {
            path: format!("/{dataset}"),
        })?;
        let attrs = ds.attrs().map_err(|e| engine_err(dataset, e))?;
        let row_len = attrs
            .get(ROW_LEN_ATTR)
            .and_then(h5::AttrValue::as_i64)
            .and_then(|n| usize::try_from(n).ok())
            .filter(|&n| n > 0)
            .ok_or_else(|| StoreError::AttrNotFound {
                path: format!("/{dataset}"),
                name: ROW_LEN_ATTR.to_owned(),
            })?;
        Ok(RowLog {
            path,
            dataset: dataset.to_owned(),
            row_len,
            file,
        })
    }

    /// Values per row.
    pub fn row_len(&self) -> usize {
        self.row_len
    }

    /// Number of complete rows in the log.
    pub fn rows(&self) -> Result<usize> {
        let ds = self
            .file
            .dataset(&self.dataset)
            .map_err(|e| engine_err(self.dataset.as_str(), e))?;
        let n = ds
            .shape()
            .map_err(|e| engine_err(self.dataset.as_str(), e))?
            .first()
            .copied()
            .unwrap_or(0) as usize;
        Ok(n / self.row_len)
    }

    /// Append whole rows (`values.len()` a multiple of the row width), durably.
    pub fn append_rows(&mut self, values: &[f64]) -> Result<()> {
        if !values.len().is_multiple_of(self.row_len) {
            return Err(StoreError::ShapeMismatch {
                path: format!("/{}", self.dataset),
                shape: vec![values.len() / self.row_len + 1, self.row_len],
                expected: (values.len() / self.row_len + 1) * self.row_len,
                len: values.len(),
            });
        }
        if values.is_empty() {
            return Ok(());
        }
        let mut ds = self
            .file
            .dataset(&self.dataset)
            .map_err(|e| engine_err(self.dataset.as_str(), e))?;
        ds.append(values)
            .map_err(|e| engine_err(self.dataset.as_str(), e))
    }

    /// Read a log's rows as a `[rows, row_len]` array (any engine).
    pub fn read(reader: &FileReader, dataset: &str) -> Result<Array<f64>> {
        let row_len = usize::try_from(reader.attr_i64(dataset, ROW_LEN_ATTR)?)
            .unwrap_or(1)
            .max(1);
        let mut a = reader.read_f64(dataset)?;
        let rows = a.data.len() / row_len;
        a.data.truncate(rows * row_len);
        a.shape = vec![rows, row_len];
        Ok(a)
    }
}
