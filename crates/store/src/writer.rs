//! Writing a file: build in memory, commit atomically under the final name.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::engine::Engine;
use crate::error::{Result, StoreError};
use crate::params::Parameter;
use crate::provenance::Provenance;
use crate::schema::{self, EnumMapping};
use crate::tree::{Data, DatasetNode, GroupNode, check_name, join_path, split_path};
use crate::value::{Array, AttrValue};

/// Builds one HDF5 file and publishes it atomically.
///
/// Objects are collected in memory; [`FileWriter::commit`] has the engine write
/// the whole file to a temporary name in the same directory
/// (`<final name>.tmp`), flushes it to disk, and renames it to the final name.
/// A run that fails or panics before `commit`, or a commit that fails, leaves
/// nothing under the final name (an existing file of that name is left as it
/// was), and dropping an uncommitted writer removes any temporary file.
///
/// Paths are `/`-separated (`/events/time`); missing parent groups are
/// created. Names may not be empty, `.`, `..`, or contain `/` or NUL.
///
/// ```
/// # fn main() -> store::Result<()> {
/// # let dir = tempfile::tempdir().unwrap();
/// # let path = dir.path().join("demo.h5");
/// let mut w = store::FileWriter::create(&path)?;
/// w.write_f64("/events/time", &[0.1, 0.25, 0.4], &[3])?;
/// w.set_unit("/events/time", "s", "impact times")?;
/// w.write_i64("/grid", &[1, 2, 3, 4, 5, 6], &[2, 3])?;
/// let path = w.commit()?;
/// let r = store::FileReader::open(&path)?;
/// assert_eq!(r.read_i64("/grid")?.shape, vec![2, 3]);
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct FileWriter {
    final_path: PathBuf,
    temp_path: PathBuf,
    engine: Engine,
    tree: GroupNode,
    done: bool,
}

impl FileWriter {
    /// Start a file that will appear at `path` on commit, with the default engine.
    /// The parent directory is created if missing.
    pub fn create(path: impl AsRef<Path>) -> Result<Self> {
        Self::create_with(path, Engine::default())
    }

    /// Start a file written by a chosen engine.
    pub fn create_with(path: impl AsRef<Path>, engine: Engine) -> Result<Self> {
        let final_path = path.as_ref().to_path_buf();
        let Some(file_name) = final_path.file_name() else {
            return Err(StoreError::InvalidPath {
                path: final_path.display().to_string(),
                reason: "a file path must end in a file name",
            });
        };
        let mut tmp_name = file_name.to_os_string();
        tmp_name.push(".tmp");
        let temp_path = final_path.with_file_name(tmp_name);
        if let Some(parent) = final_path.parent().filter(|p| !p.as_os_str().is_empty()) {
            fs::create_dir_all(parent).map_err(|source| StoreError::Io {
                path: parent.to_path_buf(),
                source,
            })?;
        }
        Ok(FileWriter {
            final_path,
            temp_path,
            engine,
            tree: GroupNode::default(),
            done: false,
        })
    }

    /// The name the file gets on commit.
    pub fn final_path(&self) -> &Path {
        &self.final_path
    }

    /// The temporary name used while the file is written.
    pub fn temp_path(&self) -> &Path {
        &self.temp_path
    }

    /// The engine that will write the file.
    pub fn engine(&self) -> Engine {
        self.engine
    }

    /// Create a group (and its parents). Creating an existing group is a no-op.
    pub fn create_group(&mut self, path: &str) -> Result<()> {
        let parts = split_path(path)?;
        self.tree.group_mut(&parts)?;
        Ok(())
    }

    fn insert(&mut self, path: &str, data: Data, len: usize) -> Result<()> {
        let parts = split_path(path)?;
        let canonical = join_path(&parts);
        let shape = data.shape();
        if shape.is_empty() {
            return Err(StoreError::EmptyShape { path: canonical });
        }
        let expected = shape
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n))
            .unwrap_or(usize::MAX);
        if expected != len {
            return Err(StoreError::ShapeMismatch {
                path: canonical,
                shape: shape.to_vec(),
                expected,
                len,
            });
        }
        self.tree.insert_dataset(
            &parts,
            DatasetNode {
                data,
                attrs: Default::default(),
            },
        )
    }

    /// Write an f64 dataset of the given shape (row-major `data`, product of
    /// `shape` elements; a 1-D dataset has `shape = [data.len()]`).
    pub fn write_f64(&mut self, path: &str, data: &[f64], shape: &[usize]) -> Result<()> {
        self.write_array_f64(path, unchecked(shape, data))
    }

    /// Write an i64 dataset of the given shape (see [`FileWriter::write_f64`]).
    pub fn write_i64(&mut self, path: &str, data: &[i64], shape: &[usize]) -> Result<()> {
        self.write_array_i64(path, unchecked(shape, data))
    }

    /// Write a dataset (`data` of `shape`, as [`FileWriter::write_f64`]) with its
    /// [`UNIT_ATTR`](crate::schema::UNIT_ATTR) and
    /// [`DESCRIPTION_ATTR`](crate::schema::DESCRIPTION_ATTR) attributes (as
    /// [`FileWriter::set_unit`]) in one call; `f64` or `i64` elements.
    pub fn put<T: Element>(
        &mut self,
        path: &str,
        data: &[T],
        shape: &[usize],
        unit: &str,
        description: &str,
    ) -> Result<()> {
        T::write(self, path, data, shape)?;
        self.set_unit(path, unit, description)
    }

    /// Write an f64 dataset from an [`Array`] or any `ndarray` array (of any dimension
    /// at least one and any memory layout; the file holds it in row-major order):
    ///
    /// ```
    /// # fn main() -> store::Result<()> {
    /// # let dir = tempfile::tempdir().unwrap();
    /// # let path = dir.path().join("grid.h5");
    /// let grid = ndarray::Array2::from_shape_fn((2, 3), |(i, j)| (10 * i + j) as f64);
    /// let mut w = store::FileWriter::create(&path)?;
    /// w.write_array_f64("/grid", &grid.t())?; // the transpose, 3 x 2
    /// let back = store::FileReader::open(w.commit()?)?.read_f64("/grid")?;
    /// assert_eq!(back.view(), Some(grid.t().into_dyn()));
    /// # Ok(()) }
    /// ```
    pub fn write_array_f64(&mut self, path: &str, array: impl Into<Array<f64>>) -> Result<()> {
        let array = array.into();
        let len = array.data.len();
        self.insert(path, Data::F64(array), len)
    }

    /// Write an i64 dataset from an [`Array`] or any `ndarray` array (see
    /// [`FileWriter::write_array_f64`]).
    pub fn write_array_i64(&mut self, path: &str, array: impl Into<Array<i64>>) -> Result<()> {
        let array = array.into();
        let len = array.data.len();
        self.insert(path, Data::I64(array), len)
    }

    /// Write an integer-coded enum dataset: i64 codes plus the
    /// [`schema::ENUM_MAPPING_ATTR`] attribute. Every code must be in `mapping`.
    pub fn write_enum(
        &mut self,
        path: &str,
        codes: &[i64],
        shape: &[usize],
        mapping: &EnumMapping,
    ) -> Result<()> {
        if let Some(&code) = codes.iter().find(|c| mapping.name_of(**c).is_none()) {
            return Err(StoreError::UnknownEnumCode {
                path: join_path(&split_path(path)?),
                code,
                mapping: mapping.to_attr(),
            });
        }
        self.write_i64(path, codes, shape)?;
        self.set_attr(path, schema::ENUM_MAPPING_ATTR, mapping.to_attr())
    }

    /// Set an attribute on the root (`/`), a group or a dataset that already
    /// exists in this writer. Setting the same name twice is an error.
    pub fn set_attr(&mut self, path: &str, name: &str, value: impl Into<AttrValue>) -> Result<()> {
        let parts = split_path(path)?;
        check_name(name, name)?;
        let attrs = self.tree.attrs_mut(&parts)?;
        if attrs.contains_key(name) {
            return Err(StoreError::AlreadyExists {
                path: format!("{}@{name}", join_path(&parts)),
            });
        }
        attrs.insert(name.to_owned(), value.into());
        Ok(())
    }

    /// Set the [`schema::UNIT_ATTR`] and [`schema::DESCRIPTION_ATTR`]
    /// attributes of a dataset or group (use unit `"1"` for dimensionless).
    pub fn set_unit(&mut self, path: &str, unit: &str, description: &str) -> Result<()> {
        self.set_attr(path, schema::UNIT_ATTR, unit)?;
        self.set_attr(path, schema::DESCRIPTION_ATTR, description)
    }

    /// Write the provenance attributes on the root group (see [`schema`]).
    pub fn write_provenance(&mut self, provenance: &Provenance) -> Result<()> {
        for (name, value) in provenance.attributes() {
            self.set_attr("/", name, value)?;
        }
        Ok(())
    }

    /// Write parameters as attributes of `group` (created if missing), following
    /// the parameter convention in [`schema`]: `key`, `key.unit`, `key.description`.
    pub fn write_parameters(&mut self, group: &str, params: &[Parameter]) -> Result<()> {
        self.create_group(group)?;
        for p in params {
            p.validate()?;
            self.set_attr(group, &p.key, p.value.clone())?;
            self.set_attr(
                group,
                &format!("{}{}", p.key, schema::PARAM_UNIT_SUFFIX),
                p.unit.as_str(),
            )?;
            self.set_attr(
                group,
                &format!("{}{}", p.key, schema::PARAM_DESCRIPTION_SUFFIX),
                p.description.as_str(),
            )?;
        }
        Ok(())
    }

    /// Write the file under its temporary name, flush it, and rename it to the
    /// final name. Returns the final path. On error nothing is left under either name.
    pub fn commit(mut self) -> Result<PathBuf> {
        self.done = true;
        let mut tree = std::mem::take(&mut self.tree);
        tree.attrs.insert(
            schema::HDF5_ENGINE_ATTR.to_owned(),
            AttrValue::Str(self.engine.name().to_owned()),
        );
        let result = self
            .engine
            .write(&tree, &self.temp_path)
            .and_then(|()| sync_file(&self.temp_path))
            .and_then(|()| {
                fs::rename(&self.temp_path, &self.final_path).map_err(|source| StoreError::Io {
                    path: self.final_path.clone(),
                    source,
                })
            });
        if let Err(e) = result {
            let _ = fs::remove_file(&self.temp_path);
            return Err(e);
        }
        if let Some(dir) = self
            .final_path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
        {
            // Make the rename durable; failure to sync a directory is not fatal.
            if let Ok(d) = fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(self.final_path.clone())
    }
}

impl Drop for FileWriter {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_file(&self.temp_path);
        }
    }
}

fn sync_file(path: &Path) -> Result<()> {
    let io = |source| StoreError::Io {
        path: path.to_path_buf(),
        source,
    };
    fs::File::open(path).map_err(io)?.sync_all().map_err(io)
}

/// `data` with a shape the writer checks against its length before anything is kept.
/// The element types of a dataset: `f64` and `i64` ([`FileWriter::put`]).
pub trait Element: Clone + sealed::Sealed {
    /// Writes `data` of `shape` at `path` (`write_f64` or `write_i64`).
    fn write(w: &mut FileWriter, path: &str, data: &[Self], shape: &[usize]) -> Result<()>;
}

mod sealed {
    /// Only the crate's element types are [`Element`](super::Element)s.
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for i64 {}
}

/// `Element` for a type, by the writer method of its elements.
macro_rules! element {
    ($t:ty, $write:ident) => {
        impl Element for $t {
            fn write(w: &mut FileWriter, path: &str, data: &[$t], shape: &[usize]) -> Result<()> {
                w.$write(path, data, shape)
            }
        }
    };
}
element!(f64, write_f64);
element!(i64, write_i64);

fn unchecked<T: Clone>(shape: &[usize], data: &[T]) -> Array<T> {
    Array {
        shape: shape.to_vec(),
        data: data.to_vec(),
    }
}

/// Write bytes to `path` and flush them to disk.
pub(crate) fn write_bytes_synced(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| StoreError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut f = fs::File::create(path).map_err(io)?;
    f.write_all(bytes).map_err(io)?;
    f.sync_all().map_err(io)
}
