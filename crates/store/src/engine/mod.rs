//! HDF5 engines behind the crate's API. Studies never name an engine type;
//! they may pick one with [`Engine`] but the default is right for them.

use std::path::Path;

use crate::error::{Result, StoreError};
use crate::tree::GroupNode;
use crate::value::{Array, AttrValue, DType, DatasetInfo};

/// The check every engine makes before reading a dataset as `requested`: its stored
/// type must be `expected`. Gives the dataset's shape.
pub(crate) fn expect_dtype(
    path: &str,
    info: &DatasetInfo,
    expected: DType,
    requested: &'static str,
) -> Result<Vec<usize>> {
    if info.dtype == expected {
        Ok(info.shape.clone())
    } else {
        Err(StoreError::TypeMismatch {
            path: path.to_owned(),
            found: info.dtype.to_string(),
            requested,
        })
    }
}

/// An error of engine `engine` on the object at `path`.
pub(crate) fn engine_error(
    engine: &'static str,
    path: impl Into<String>,
    e: impl std::fmt::Display,
) -> StoreError {
    StoreError::Engine {
        engine,
        path: path.into(),
        message: e.to_string(),
    }
}

/// The error for an object that is not the `expected` kind: absent (`kind` `None`), or
/// a dataset (`Some(true)`) or group (`Some(false)`) where the other was asked for.
pub(crate) fn missing(path: &str, kind: Option<bool>, expected: &'static str) -> StoreError {
    match kind {
        None => StoreError::NotFound {
            path: path.to_owned(),
        },
        Some(is_ds) => StoreError::WrongKind {
            path: path.to_owned(),
            found: if is_ds { "dataset" } else { "group" },
            expected,
        },
    }
}

/// What the store can hold of an attribute, for the error on any other type.
pub(crate) const MODELLED_ATTRIBUTES: &str = "string, f64, i64 or a 1-D array of them";

pub(crate) mod guard;
pub(crate) mod pure;

#[cfg(feature = "libhdf5")]
pub(crate) mod libhdf5;

/// Which HDF5 implementation writes or reads a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Engine {
    /// The pure-Rust `hdf5-pure` crate: no C library needed. Always available.
    Pure,
    /// The reference C library through the `hdf5-metno` bindings
    /// (only with the `libhdf5` feature).
    #[cfg(feature = "libhdf5")]
    LibHdf5,
}

impl Default for Engine {
    /// `Engine::LibHdf5` when the `libhdf5` feature is on, else [`Engine::Pure`].
    fn default() -> Self {
        #[cfg(feature = "libhdf5")]
        {
            Engine::LibHdf5
        }
        #[cfg(not(feature = "libhdf5"))]
        {
            Engine::Pure
        }
    }
}

impl Engine {
    /// Every engine compiled into this build.
    pub fn all() -> &'static [Engine] {
        &[
            Engine::Pure,
            #[cfg(feature = "libhdf5")]
            Engine::LibHdf5,
        ]
    }

    /// Name recorded in the `hdf5_engine` root attribute of files it writes.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Pure => "hdf5-pure 0.47",
            #[cfg(feature = "libhdf5")]
            Engine::LibHdf5 => "libhdf5 via hdf5-metno 0.15",
        }
    }

    /// Write `tree` as a complete HDF5 file at `path` (overwriting it).
    pub(crate) fn write(self, tree: &GroupNode, path: &Path) -> Result<()> {
        match self {
            Engine::Pure => pure::write(tree, path),
            #[cfg(feature = "libhdf5")]
            Engine::LibHdf5 => libhdf5::write(tree, path),
        }
    }

    /// Open `path` for reading.
    pub(crate) fn open(self, path: &Path) -> Result<Box<dyn ReadBackend>> {
        match self {
            Engine::Pure => Ok(Box::new(pure::Reader::open(path)?)),
            #[cfg(feature = "libhdf5")]
            Engine::LibHdf5 => Ok(Box::new(libhdf5::Reader::open(path)?)),
        }
    }
}

/// What a reading engine provides. Paths are canonical (`/a/b`, `/` for the root).
pub(crate) trait ReadBackend {
    /// Names of the child groups and child datasets of the group at `path`, in any order.
    fn members(&self, path: &str) -> Result<(Vec<String>, Vec<String>)>;
    /// Names of the child groups and child datasets of the group at `path`, sorted.
    fn children(&self, path: &str) -> Result<(Vec<String>, Vec<String>)> {
        let (mut groups, mut datasets) = self.members(path)?;
        groups.sort();
        datasets.sort();
        Ok((groups, datasets))
    }
    /// Whether `path` (not the root) is a dataset (`Some(true)`), a group (`Some(false)`)
    /// or absent.
    fn kind_below_root(&self, path: &str) -> Option<bool>;
    /// Whether `path` is a dataset (`Some(true)`), a group (`Some(false)`) or absent.
    fn kind(&self, path: &str) -> Option<bool> {
        if path == "/" {
            Some(false)
        } else {
            self.kind_below_root(path)
        }
    }
    /// All attributes of the group or dataset at `path`, sorted by name.
    fn attrs(&self, path: &str) -> Result<Vec<(String, AttrValue)>>;
    /// Type and shape of the dataset at `path`.
    fn info(&self, path: &str) -> Result<DatasetInfo>;
    /// The dataset at `path` as f64, with the shape the file gives it (a damaged file's
    /// may not hold as many values; the reader checks).
    fn read_f64(&self, path: &str) -> Result<Array<f64>>;
    /// The dataset at `path` as i64 (see [`ReadBackend::read_f64`]).
    fn read_i64(&self, path: &str) -> Result<Array<i64>>;
}
