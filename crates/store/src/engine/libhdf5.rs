//! Engine on the reference C library via `hdf5-metno` (feature `libhdf5`).
//!
//! libhdf5 serialises every call behind a global lock: write from one thread.
//!
//! Files are opened and created with libhdf5's advisory file locking off (see [`options`]).

use std::path::Path;

use h5::types::{FixedAscii, FixedUnicode, TypeDescriptor, VarLenAscii, VarLenUnicode};
use hdf5 as h5;

use super::missing;
use crate::error::{Result, StoreError};
use crate::tree::{Data, GroupNode};
use crate::value::{Array, AttrValue, DType, DatasetInfo};

const NAME: &str = "libhdf5";

fn engine_err(path: impl Into<String>, e: impl std::fmt::Display) -> StoreError {
    super::engine_error(NAME, path, e)
}

fn vlen(s: &str, at: &str) -> Result<VarLenUnicode> {
    s.parse::<VarLenUnicode>().map_err(|e| engine_err(at, e))
}

/// A scalar attribute.
fn scalar_attr<T: h5::H5Type>(loc: &h5::Location, name: &str, v: &T) -> h5::Result<()> {
    loc.new_attr::<T>()
        .create(name)
        .and_then(|a| a.write_scalar(v))
}

/// A 1-D array attribute.
fn array_attr<T: h5::H5Type>(loc: &h5::Location, name: &str, v: &[T]) -> h5::Result<()> {
    loc.new_attr::<T>()
        .shape([v.len()])
        .create(name)
        .and_then(|a| a.write_raw(v))
}

fn write_attr(loc: &h5::Location, at: &str, name: &str, value: &AttrValue) -> Result<()> {
    let ctx = format!("{at}@{name}");
    let written = match value {
        AttrValue::Str(s) => scalar_attr(loc, name, &vlen(s, &ctx)?),
        AttrValue::F64(v) => scalar_attr(loc, name, v),
        AttrValue::I64(v) => scalar_attr(loc, name, v),
        AttrValue::F64Array(v) => array_attr(loc, name, v),
        AttrValue::I64Array(v) => array_attr(loc, name, v),
        AttrValue::StrArray(v) => {
            let vals = v
                .iter()
                .map(|s| vlen(s, &ctx))
                .collect::<Result<Vec<_>>>()?;
            array_attr(loc, name, &vals)
        }
    };
    written.map_err(|e| engine_err(ctx.as_str(), e))
}

/// A dataset of `a`'s shape and element type holding `a`, written through `ndarray`.
fn new_dataset<T: h5::H5Type>(
    g: &h5::Group,
    name: &str,
    a: &Array<T>,
    err: impl Fn(h5::Error) -> StoreError,
) -> Result<h5::Dataset> {
    let d = g
        .new_dataset::<T>()
        .shape(a.shape.as_slice())
        .create(name)
        .map_err(&err)?;
    if !a.is_empty() {
        let view = a
            .view()
            .ok_or_else(|| err(h5::Error::from("shape and data disagree")))?;
        d.write(view).map_err(&err)?;
    }
    Ok(d)
}

fn fill(g: &h5::Group, at: &str, node: &GroupNode) -> Result<()> {
    for (name, value) in &node.attrs {
        write_attr(g, at, name, value)?;
    }
    let prefix = if at == "/" { "" } else { at };
    for (name, ds) in &node.datasets {
        let path = format!("{prefix}/{name}");
        let err = |e: h5::Error| engine_err(path.as_str(), e);
        let d = match &ds.data {
            Data::F64(a) => new_dataset(g, name, a, err)?,
            Data::I64(a) => new_dataset(g, name, a, err)?,
        };
        for (aname, value) in &ds.attrs {
            write_attr(&d, &path, aname, value)?;
        }
    }
    for (name, child) in &node.groups {
        let path = format!("{prefix}/{name}");
        let cg = g
            .create_group(name)
            .map_err(|e| engine_err(path.as_str(), e))?;
        fill(&cg, &path, child)?;
    }
    Ok(())
}

/// The file options of every open and create: libhdf5's file locking off.
///
/// libhdf5 opens a file without close-on-exec and takes a `flock` on it, and a `flock`
/// belongs to the open file description, which every child process spawned meanwhile by
/// any thread (the provenance's `git`, a plotting tool) inherits and keeps until it exits.
/// With locking on, such a child still holding the exclusive lock of a file this engine
/// wrote made the next open of the published file fail ("unable to lock file, errno 11"),
/// and a leftover temporary file could not be rewritten. The lock guards nothing here:
/// a file is written under a temporary name only its writer uses and appears under its
/// final name by an atomic rename once complete, so a reader never sees a file being
/// written, and nothing opens a published file for writing. (The `HDF5_USE_FILE_LOCKING`
/// environment variable, when set, still overrides this.)
fn options() -> h5::FileBuilder {
    let mut b = h5::File::with_options();
    b.with_fapl(|p| p.file_locking(false));
    b
}

pub(crate) fn write(tree: &GroupNode, path: &Path) -> Result<()> {
    let shown = path.display().to_string();
    let f = options()
        .create(path)
        .map_err(|e| engine_err(shown.as_str(), e))?;
    fill(&f, "/", tree)?;
    f.close().map_err(|e| engine_err(shown.as_str(), e))
}

/// A file opened with libhdf5.
pub(crate) struct Reader {
    file: h5::File,
}

impl Reader {
    pub(crate) fn open(path: &Path) -> Result<Self> {
        let file = options()
            .open(path)
            .map_err(|e| engine_err(path.display().to_string(), e))?;
        Ok(Reader { file })
    }

    fn group(&self, path: &str) -> Result<h5::Group> {
        match crate::engine::ReadBackend::kind(self, path) {
            Some(false) => self.file.group(path).map_err(|e| engine_err(path, e)),
            other => Err(missing(path, other, "group")),
        }
    }

    fn dataset(&self, path: &str) -> Result<h5::Dataset> {
        match crate::engine::ReadBackend::kind(self, path) {
            Some(true) => self.file.dataset(path).map_err(|e| engine_err(path, e)),
            other => Err(missing(path, other, "dataset")),
        }
    }

    /// The dataset at `path`, stored as `expected`, as an n-D array of `T`.
    fn read<T: h5::H5Type + Clone>(
        &self,
        path: &str,
        expected: DType,
        requested: &'static str,
    ) -> Result<Array<T>> {
        use crate::engine::ReadBackend;
        super::expect_dtype(path, &self.info(path)?, expected, requested)?;
        self.dataset(path)?
            .read_dyn::<T>()
            .map(Array::from_ndarray)
            .map_err(|e| engine_err(path, e))
    }
}

fn dtype(t: &TypeDescriptor) -> DType {
    match t {
        TypeDescriptor::Float(_) => DType::Float,
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) => DType::Integer,
        TypeDescriptor::FixedAscii(_)
        | TypeDescriptor::FixedUnicode(_)
        | TypeDescriptor::VarLenAscii
        | TypeDescriptor::VarLenUnicode => DType::String,
        other => DType::Other(other.to_string()),
    }
}

fn read_strings(a: &h5::Attribute, t: &TypeDescriptor) -> h5::Result<Vec<String>> {
    Ok(match t {
        TypeDescriptor::VarLenUnicode => a
            .read_raw::<VarLenUnicode>()?
            .iter()
            .map(|s| s.as_str().to_owned())
            .collect(),
        TypeDescriptor::VarLenAscii => a
            .read_raw::<VarLenAscii>()?
            .iter()
            .map(|s| s.as_str().to_owned())
            .collect(),
        TypeDescriptor::FixedAscii(_) => a
            .read_raw::<FixedAscii<4096>>()?
            .iter()
            .map(|s| s.as_str().to_owned())
            .collect(),
        _ => a
            .read_raw::<FixedUnicode<4096>>()?
            .iter()
            .map(|s| s.as_str().to_owned())
            .collect(),
    })
}

/// A scalar attribute's one value, or an array attribute's values.
fn one_or_many<T>(
    scalar: bool,
    mut values: Vec<T>,
    one: fn(T) -> AttrValue,
    many: fn(Vec<T>) -> AttrValue,
) -> AttrValue {
    if scalar {
        one(values.swap_remove(0))
    } else {
        many(values)
    }
}

fn read_attr(a: &h5::Attribute, ctx: &str) -> Result<AttrValue> {
    let err = |e: h5::Error| engine_err(ctx, e);
    let t = a.dtype().and_then(|d| d.to_descriptor()).map_err(err)?;
    let scalar = a.shape().is_empty();
    Ok(match dtype(&t) {
        DType::Float => one_or_many(
            scalar,
            a.read_raw::<f64>().map_err(err)?,
            AttrValue::F64,
            AttrValue::F64Array,
        ),
        DType::Integer => one_or_many(
            scalar,
            a.read_raw::<i64>().map_err(err)?,
            AttrValue::I64,
            AttrValue::I64Array,
        ),
        DType::String => one_or_many(
            scalar,
            read_strings(a, &t).map_err(err)?,
            AttrValue::Str,
            AttrValue::StrArray,
        ),
        DType::Other(found) => {
            return Err(StoreError::TypeMismatch {
                path: ctx.to_owned(),
                found,
                requested: super::MODELLED_ATTRIBUTES,
            });
        }
    })
}

impl crate::engine::ReadBackend for Reader {
    fn members(&self, path: &str) -> Result<(Vec<String>, Vec<String>)> {
        let g = self.group(path)?;
        let (mut groups, mut datasets) = (Vec::new(), Vec::new());
        for name in g.member_names().map_err(|e| engine_err(path, e))? {
            match g.loc_type_by_name(&name) {
                Ok(h5::LocationType::Group) => groups.push(name),
                Ok(h5::LocationType::Dataset) => datasets.push(name),
                _ => {}
            }
        }
        Ok((groups, datasets))
    }

    fn kind_below_root(&self, path: &str) -> Option<bool> {
        // Walk the path so that a missing parent is not an error inside libhdf5.
        let mut at = String::new();
        let parts: Vec<&str> = path.trim_start_matches('/').split('/').collect();
        for (i, p) in parts.iter().enumerate() {
            let parent = if at.is_empty() {
                "/".to_owned()
            } else {
                at.clone()
            };
            at.push('/');
            at.push_str(p);
            let g = self.file.group(&parent).ok()?;
            if !g.link_exists(p) {
                return None;
            }
            match g.loc_type_by_name(p).ok()? {
                h5::LocationType::Group => {}
                h5::LocationType::Dataset => return (i + 1 == parts.len()).then_some(true),
                _ => return None,
            }
        }
        Some(false)
    }

    fn attrs(&self, path: &str) -> Result<Vec<(String, AttrValue)>> {
        let loc: h5::Location = match self.kind(path) {
            Some(true) => (**self.dataset(path)?).clone(),
            Some(false) => (*self.group(path)?).clone(),
            None => return Err(missing(path, None, "group or dataset")),
        };
        let mut out = Vec::new();
        let mut names = loc.attr_names().map_err(|e| engine_err(path, e))?;
        names.sort();
        for name in names {
            let ctx = format!("{path}@{name}");
            let a = loc.attr(&name).map_err(|e| engine_err(ctx.as_str(), e))?;
            out.push((name, read_attr(&a, &ctx)?));
        }
        Ok(out)
    }

    fn info(&self, path: &str) -> Result<DatasetInfo> {
        let d = self.dataset(path)?;
        let t = d
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map_err(|e| engine_err(path, e))?;
        Ok(DatasetInfo {
            dtype: dtype(&t),
            shape: d.shape(),
        })
    }

    fn read_f64(&self, path: &str) -> Result<Array<f64>> {
        self.read(path, DType::Float, "f64")
    }

    fn read_i64(&self, path: &str) -> Result<Array<i64>> {
        self.read(path, DType::Integer, "i64")
    }
}
