//! Engine on the pure-Rust `hdf5-pure` crate.

use std::collections::BTreeMap;
use std::path::Path;

use hdf5_pure as h5;

use crate::error::{Result, StoreError};
use crate::tree::{Data, DatasetNode, GroupNode};
use crate::value::{Array, AttrValue, DType, DatasetInfo};

const NAME: &str = "hdf5-pure";

pub(crate) fn engine_err(path: impl Into<String>, e: impl std::fmt::Display) -> StoreError {
    super::engine_error(NAME, path, e)
}

fn to_h5(value: &AttrValue) -> h5::AttrValue {
    match value {
        AttrValue::Str(s) => h5::AttrValue::VarLenString(s.clone()),
        AttrValue::F64(v) => h5::AttrValue::F64(*v),
        AttrValue::I64(v) => h5::AttrValue::I64(*v),
        AttrValue::StrArray(v) => h5::AttrValue::VarLenStringArray(v.clone()),
        AttrValue::F64Array(v) => h5::AttrValue::F64Array(v.clone()),
        AttrValue::I64Array(v) => h5::AttrValue::I64Array(v.clone()),
    }
}

/// Convert an attribute read by hdf5-pure; `None` for types the store does not model.
fn from_h5(value: &h5::AttrValue) -> Option<AttrValue> {
    use h5::AttrValue as A;
    Some(match value {
        A::F64(v) => AttrValue::F64(*v),
        A::F32(v) => AttrValue::F64(f64::from(*v)),
        A::F64Array(v) => AttrValue::F64Array(v.clone()),
        A::F32Array(v) => AttrValue::F64Array(v.iter().map(|x| f64::from(*x)).collect()),
        A::I8(_) | A::I16(_) | A::I32(_) | A::I64(_) | A::U8(_) | A::U16(_) | A::U32(_) => {
            AttrValue::I64(value.as_i64()?)
        }
        A::U64(v) => AttrValue::I64(i64::try_from(*v).ok()?),
        A::I8Array(_)
        | A::I16Array(_)
        | A::I32Array(_)
        | A::I64Array(_)
        | A::U8Array(_)
        | A::U16Array(_)
        | A::U32Array(_)
        | A::U64Array(_) => AttrValue::I64Array(value.to_i64s()?),
        A::String(s) | A::AsciiString(s) | A::VarLenString(s) | A::VarLenAsciiString(s) => {
            AttrValue::Str(s.clone())
        }
        A::StringSized { value: s, .. } | A::AsciiStringSized { value: s, .. } => {
            AttrValue::Str(s.clone())
        }
        other => AttrValue::StrArray(other.as_strings()?.to_vec()),
    })
}

macro_rules! fill {
    ($builder:expr, $node:expr) => {{
        let b = $builder;
        let node: &GroupNode = $node;
        for (name, value) in &node.attrs {
            b.set_attr(name, to_h5(value));
        }
        for (name, ds) in &node.datasets {
            let db = b.create_dataset(name);
            dataset(db, ds);
        }
        for (name, child) in &node.groups {
            let mut gb = b.create_group(name);
            fill_group(&mut gb, child);
            b.add_group(gb.finish());
        }
    }};
}

fn dataset(db: &mut h5::DatasetBuilder, ds: &DatasetNode) {
    match &ds.data {
        Data::F64(a) => db.with_f64_data(&a.data),
        Data::I64(a) => db.with_i64_data(&a.data),
    };
    let shape: Vec<u64> = ds.data.shape().iter().map(|&n| n as u64).collect();
    db.with_shape(&shape);
    for (name, value) in &ds.attrs {
        db.set_attr(name, to_h5(value));
    }
}

fn fill_group(gb: &mut h5::GroupBuilder, node: &GroupNode) {
    fill!(gb, node);
}

/// Serialise the tree into HDF5 bytes.
pub(crate) fn to_bytes(tree: &GroupNode, path: &Path) -> Result<Vec<u8>> {
    let mut fb = h5::FileBuilder::new();
    fill!(&mut fb, tree);
    fb.finish()
        .map_err(|e| engine_err(path.display().to_string(), e))
}

pub(crate) fn write(tree: &GroupNode, path: &Path) -> Result<()> {
    let bytes = to_bytes(tree, path)?;
    crate::writer::write_bytes_synced(path, &bytes)
}

/// A file opened with hdf5-pure (read fully into memory).
pub(crate) struct Reader {
    file: h5::File,
}

impl Reader {
    pub(crate) fn open(path: &Path) -> Result<Self> {
        let file = h5::File::open(path).map_err(|e| engine_err(path.display().to_string(), e))?;
        Ok(Reader { file })
    }

    fn group(&self, path: &str) -> Result<h5::Group> {
        if path == "/" {
            return Ok(self.file.root());
        }
        self.file
            .group(path)
            .map_err(|_| self.missing(path, "group"))
    }

    fn dataset(&self, path: &str) -> Result<h5::Dataset> {
        self.file
            .dataset(path)
            .map_err(|_| self.missing(path, "dataset"))
    }

    fn missing(&self, path: &str, expected: &'static str) -> StoreError {
        super::missing(path, crate::engine::ReadBackend::kind(self, path), expected)
    }

    /// The dataset at `path`, stored as `expected`, read by `values` with the shape the
    /// file gives it.
    fn read<T>(
        &self,
        path: &str,
        expected: DType,
        requested: &'static str,
        values: fn(&h5::Dataset) -> std::result::Result<Vec<T>, h5::Error>,
    ) -> Result<Array<T>> {
        use crate::engine::ReadBackend;
        let shape = super::expect_dtype(path, &self.info(path)?, expected, requested)?;
        let data = values(&self.dataset(path)?).map_err(|e| engine_err(path, e))?;
        Ok(Array { shape, data })
    }
}

fn map_attrs(
    path: &str,
    attrs: std::collections::HashMap<String, h5::AttrValue>,
) -> Result<Vec<(String, AttrValue)>> {
    let mut out = BTreeMap::new();
    for (name, value) in attrs {
        let v = from_h5(&value).ok_or_else(|| StoreError::TypeMismatch {
            path: format!("{path}@{name}"),
            found: value.type_name().to_owned(),
            requested: super::MODELLED_ATTRIBUTES,
        })?;
        out.insert(name, v);
    }
    Ok(out.into_iter().collect())
}

fn dtype(d: &h5::DType) -> DType {
    use h5::DType as D;
    match d {
        D::F32 | D::F64 => DType::Float,
        D::I8 | D::I16 | D::I32 | D::I64 | D::U8 | D::U16 | D::U32 | D::U64 => DType::Integer,
        D::String | D::VariableLengthString => DType::String,
        other => DType::Other(other.to_string()),
    }
}

impl crate::engine::ReadBackend for Reader {
    fn members(&self, path: &str) -> Result<(Vec<String>, Vec<String>)> {
        let g = self.group(path)?;
        let groups = g.groups().map_err(|e| engine_err(path, e))?;
        let datasets = g.datasets().map_err(|e| engine_err(path, e))?;
        Ok((groups, datasets))
    }

    fn kind_below_root(&self, path: &str) -> Option<bool> {
        if self.file.dataset(path).is_ok() {
            Some(true)
        } else if self.file.group(path).is_ok() {
            Some(false)
        } else {
            None
        }
    }

    fn attrs(&self, path: &str) -> Result<Vec<(String, AttrValue)>> {
        let raw = match self.kind(path) {
            Some(true) => self.dataset(path)?.attrs(),
            Some(false) => self.group(path)?.attrs(),
            None => {
                return Err(StoreError::NotFound {
                    path: path.to_owned(),
                });
            }
        }
        .map_err(|e| engine_err(path, e))?;
        map_attrs(path, raw)
    }

    fn info(&self, path: &str) -> Result<DatasetInfo> {
        let ds = self.dataset(path)?;
        let shape = ds.shape().map_err(|e| engine_err(path, e))?;
        let d = ds.dtype().map_err(|e| engine_err(path, e))?;
        Ok(DatasetInfo {
            dtype: dtype(&d),
            shape: shape.iter().map(|&n| n as usize).collect(),
        })
    }

    fn read_f64(&self, path: &str) -> Result<Array<f64>> {
        self.read(path, DType::Float, "f64", h5::Dataset::read_f64)
    }

    fn read_i64(&self, path: &str) -> Result<Array<i64>> {
        self.read(path, DType::Integer, "i64", h5::Dataset::read_i64)
    }
}
