//! Reading a file back through any engine.

use std::path::{Path, PathBuf};

use crate::engine::{Engine, ReadBackend, guard};
use crate::error::{Result, StoreError};
use crate::params::Parameter;
use crate::schema::{self, EnumMapping};
use crate::tree::{join_path, split_path};
use crate::value::{Array, AttrValue, DatasetInfo};

/// A file opened for reading.
pub struct FileReader {
    path: PathBuf,
    engine: Engine,
    inner: Box<dyn ReadBackend>,
}

impl std::fmt::Debug for FileReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FileReader")
            .field("path", &self.path)
            .field("engine", &self.engine)
            .finish_non_exhaustive()
    }
}

fn canon(path: &str) -> Result<String> {
    Ok(join_path(&split_path(path)?))
}

impl FileReader {
    /// Open with the default engine.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        Self::open_with(path, Engine::default())
    }

    /// Open with a chosen engine.
    pub fn open_with(path: impl AsRef<Path>, engine: Engine) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        if !path.is_file() {
            let kind = if path.is_dir() {
                std::io::ErrorKind::IsADirectory
            } else {
                std::io::ErrorKind::NotFound
            };
            return Err(StoreError::Io {
                path,
                source: std::io::Error::from(kind),
            });
        }
        let inner = guard::contain(&path, "/", || engine.open(&path))?;
        Ok(FileReader {
            path,
            engine,
            inner,
        })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The engine reading the file.
    pub fn engine(&self) -> Engine {
        self.engine
    }

    /// Child group and dataset names of the group at `path`.
    pub fn children(&self, path: &str) -> Result<(Vec<String>, Vec<String>)> {
        let path = canon(path)?;
        self.guarded(&path, |r| r.children(&path))
    }

    /// Runs one engine call on `object`, a panic or engine failure turned into
    /// [`StoreError::Corrupt`] naming the file.
    fn guarded<T>(&self, object: &str, f: impl FnOnce(&dyn ReadBackend) -> Result<T>) -> Result<T> {
        match guard::contain(&self.path, object, || f(self.inner.as_ref())) {
            Err(e @ StoreError::NotFound { .. }) => Err(self.explain_missing(object, e)),
            other => other,
        }
    }

    /// An object the engine cannot find may be one a damaged file lost: when its group
    /// cannot be read, or lists it, the file is corrupt rather than the object missing.
    fn explain_missing(&self, object: &str, missing: StoreError) -> StoreError {
        let Some((parent, name)) = object.rsplit_once('/') else {
            return missing;
        };
        if name.is_empty() {
            return missing;
        }
        let parent = if parent.is_empty() { "/" } else { parent };
        match self.guarded(parent, |r| r.children(parent)) {
            Err(StoreError::NotFound { .. }) => missing,
            Err(corrupt) => corrupt,
            Ok((groups, datasets)) if groups.iter().chain(&datasets).any(|c| c == name) => {
                StoreError::Corrupt {
                    file: self.path.clone(),
                    what: format!("`{object}` is listed in `{parent}` but cannot be read"),
                }
            }
            Ok(_) => missing,
        }
    }

    fn walk(&self, path: &str, groups: &mut Vec<String>, datasets: &mut Vec<String>) -> Result<()> {
        let (gs, ds) = self.guarded(path, |r| r.children(path))?;
        let prefix = if path == "/" { "" } else { path };
        for d in ds {
            datasets.push(format!("{prefix}/{d}"));
        }
        for g in gs {
            let full = format!("{prefix}/{g}");
            groups.push(full.clone());
            self.walk(&full, groups, datasets)?;
        }
        Ok(())
    }

    /// Full paths of every dataset in the file, sorted.
    pub fn datasets(&self) -> Result<Vec<String>> {
        let (mut g, mut d) = (Vec::new(), Vec::new());
        self.walk("/", &mut g, &mut d)?;
        d.sort();
        Ok(d)
    }

    /// Full paths of every group in the file except the root, sorted.
    pub fn groups(&self) -> Result<Vec<String>> {
        let (mut g, mut d) = (Vec::new(), Vec::new());
        self.walk("/", &mut g, &mut d)?;
        g.sort();
        Ok(g)
    }

    /// Whether an object (group or dataset) exists at `path`.
    pub fn exists(&self, path: &str) -> bool {
        canon(path).is_ok_and(|p| matches!(self.guarded(&p, |r| Ok(r.kind(&p))), Ok(Some(_))))
    }

    /// All attributes of a group or dataset, sorted by name.
    pub fn attrs(&self, path: &str) -> Result<Vec<(String, AttrValue)>> {
        let path = canon(path)?;
        self.guarded(&path, |r| r.attrs(&path))
    }

    /// One attribute of a group or dataset.
    pub fn attr(&self, path: &str, name: &str) -> Result<AttrValue> {
        let path = canon(path)?;
        self.guarded(&path, |r| r.attrs(&path))?
            .into_iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v)
            .ok_or_else(|| StoreError::AttrNotFound {
                path,
                name: name.to_owned(),
            })
    }

    /// A string attribute.
    pub fn attr_str(&self, path: &str, name: &str) -> Result<String> {
        match self.attr(path, name)? {
            AttrValue::Str(s) => Ok(s),
            other => Err(attr_type(path, name, &other, "string")),
        }
    }

    /// An f64 attribute (integer attributes are converted).
    pub fn attr_f64(&self, path: &str, name: &str) -> Result<f64> {
        match self.attr(path, name)? {
            AttrValue::F64(v) => Ok(v),
            AttrValue::I64(v) => Ok(v as f64),
            other => Err(attr_type(path, name, &other, "f64")),
        }
    }

    /// An i64 attribute.
    pub fn attr_i64(&self, path: &str, name: &str) -> Result<i64> {
        match self.attr(path, name)? {
            AttrValue::I64(v) => Ok(v),
            other => Err(attr_type(path, name, &other, "i64")),
        }
    }

    /// Element type and shape of a dataset.
    pub fn info(&self, path: &str) -> Result<DatasetInfo> {
        let path = canon(path)?;
        self.guarded(&path, |r| r.info(&path))
    }

    /// Read a float dataset with its shape.
    pub fn read_f64(&self, path: &str) -> Result<Array<f64>> {
        let path = canon(path)?;
        self.checked(&path, self.guarded(&path, |r| r.read_f64(&path))?)
    }

    /// Read an integer dataset with its shape.
    pub fn read_i64(&self, path: &str) -> Result<Array<i64>> {
        let path = canon(path)?;
        self.checked(&path, self.guarded(&path, |r| r.read_i64(&path))?)
    }

    /// A dataset read from a damaged file may hold fewer or more values than its shape
    /// says.
    fn checked<T>(&self, object: &str, a: Array<T>) -> Result<Array<T>> {
        let shape = format!("{:?}", a.shape);
        let len = a.data.len();
        Array::new(a.shape, a.data).ok_or_else(|| StoreError::Corrupt {
            file: self.path.clone(),
            what: format!("dataset `{object}` has shape {shape} but {len} values were read"),
        })
    }

    /// Read an integer-coded enum dataset and its mapping attribute.
    pub fn read_enum(&self, path: &str) -> Result<(Array<i64>, EnumMapping)> {
        let text = self.attr_str(path, schema::ENUM_MAPPING_ATTR)?;
        Ok((self.read_i64(path)?, EnumMapping::parse(&text)?))
    }

    /// Read back the parameters written by
    /// [`FileWriter::write_parameters`](crate::FileWriter::write_parameters) on `group`,
    /// sorted by key.
    pub fn parameters(&self, group: &str) -> Result<Vec<Parameter>> {
        let attrs = self.attrs(group)?;
        let get = |k: &str| attrs.iter().find(|(n, _)| n == k).map(|(_, v)| v);
        let mut out = Vec::new();
        for (name, value) in &attrs {
            if name.ends_with(schema::PARAM_UNIT_SUFFIX)
                || name.ends_with(schema::PARAM_DESCRIPTION_SUFFIX)
            {
                continue;
            }
            let unit_key = format!("{name}{}", schema::PARAM_UNIT_SUFFIX);
            let Some(unit) = get(&unit_key) else {
                continue; // not a parameter (no unit companion)
            };
            let description = get(&format!("{name}{}", schema::PARAM_DESCRIPTION_SUFFIX))
                .and_then(AttrValue::as_str)
                .unwrap_or_default();
            out.push(Parameter {
                key: name.clone(),
                value: value.clone(),
                unit: unit.as_str().unwrap_or_default().to_owned(),
                description: description.to_owned(),
            });
        }
        Ok(out)
    }
}

fn attr_type(path: &str, name: &str, found: &AttrValue, requested: &'static str) -> StoreError {
    StoreError::TypeMismatch {
        path: format!("{path}@{name}"),
        found: found.type_name().to_owned(),
        requested,
    }
}
