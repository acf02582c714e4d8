//! Engine-independent values: attributes, arrays, dataset descriptions.

use std::fmt;

/// Value of an attribute.
///
/// Strings are written as variable-length UTF-8 (h5py reads them as `str`).
/// When reading files written by other tools, narrower numeric types are
/// widened (`f32` to [`AttrValue::F64`], any integer that fits to
/// [`AttrValue::I64`]) and fixed-length strings become [`AttrValue::Str`].
#[derive(Debug, Clone, PartialEq)]
pub enum AttrValue {
    /// A UTF-8 string.
    Str(String),
    /// A 64-bit float.
    F64(f64),
    /// A 64-bit signed integer.
    I64(i64),
    /// A 1-D array of strings.
    StrArray(Vec<String>),
    /// A 1-D array of 64-bit floats.
    F64Array(Vec<f64>),
    /// A 1-D array of 64-bit signed integers.
    I64Array(Vec<i64>),
}

impl AttrValue {
    /// The string, if this is [`AttrValue::Str`].
    pub fn as_str(&self) -> Option<&str> {
        match self {
            AttrValue::Str(s) => Some(s),
            _ => None,
        }
    }
    /// The float, if this is [`AttrValue::F64`].
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            AttrValue::F64(v) => Some(*v),
            _ => None,
        }
    }
    /// The integer, if this is [`AttrValue::I64`].
    pub fn as_i64(&self) -> Option<i64> {
        match self {
            AttrValue::I64(v) => Some(*v),
            _ => None,
        }
    }
    /// Short type name used in error messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            AttrValue::Str(_) => "string",
            AttrValue::F64(_) => "f64",
            AttrValue::I64(_) => "i64",
            AttrValue::StrArray(_) => "string array",
            AttrValue::F64Array(_) => "f64 array",
            AttrValue::I64Array(_) => "i64 array",
        }
    }
}

impl fmt::Display for AttrValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AttrValue::Str(s) => write!(f, "{s:?}"),
            AttrValue::F64(v) => write!(f, "{v:?}"),
            AttrValue::I64(v) => write!(f, "{v}"),
            AttrValue::StrArray(v) => write!(f, "{v:?}"),
            AttrValue::F64Array(v) => write!(f, "{v:?}"),
            AttrValue::I64Array(v) => write!(f, "{v:?}"),
        }
    }
}

impl From<&str> for AttrValue {
    fn from(s: &str) -> Self {
        AttrValue::Str(s.to_owned())
    }
}
impl From<String> for AttrValue {
    fn from(s: String) -> Self {
        AttrValue::Str(s)
    }
}
impl From<f64> for AttrValue {
    fn from(v: f64) -> Self {
        AttrValue::F64(v)
    }
}
impl From<i64> for AttrValue {
    fn from(v: i64) -> Self {
        AttrValue::I64(v)
    }
}
impl From<Vec<f64>> for AttrValue {
    fn from(v: Vec<f64>) -> Self {
        AttrValue::F64Array(v)
    }
}
impl From<Vec<i64>> for AttrValue {
    fn from(v: Vec<i64>) -> Self {
        AttrValue::I64Array(v)
    }
}
impl From<Vec<String>> for AttrValue {
    fn from(v: Vec<String>) -> Self {
        AttrValue::StrArray(v)
    }
}

/// Element type of a dataset as seen by the store.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DType {
    /// Floating point (written as IEEE f64; any width is read as f64).
    Float,
    /// Integer (written as i64; any width that fits is read as i64).
    Integer,
    /// Strings (not written by this crate; listed when found).
    String,
    /// Anything else, described by the engine.
    Other(String),
}

impl fmt::Display for DType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DType::Float => f.write_str("float"),
            DType::Integer => f.write_str("integer"),
            DType::String => f.write_str("string"),
            DType::Other(s) => f.write_str(s),
        }
    }
}

/// Element type and shape of a dataset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DatasetInfo {
    /// Element type.
    pub dtype: DType,
    /// Shape, slowest-varying dimension first (C order).
    pub shape: Vec<usize>,
}

/// An n-dimensional array in row-major (C) order, as read from a dataset.
#[derive(Debug, Clone, PartialEq)]
pub struct Array<T> {
    /// Shape, slowest-varying dimension first.
    pub shape: Vec<usize>,
    /// Values in row-major order; `data.len()` is the product of `shape`.
    pub data: Vec<T>,
}

impl<T> Array<T> {
    /// Number of dimensions.
    pub fn ndim(&self) -> usize {
        self.shape.len()
    }
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// Whether the array holds no element.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}

impl<T: Copy> Array<T> {
    /// Element at a multi-index (`None` if the index has the wrong rank or is out of range).
    pub fn get(&self, index: &[usize]) -> Option<T> {
        if index.len() != self.shape.len() {
            return None;
        }
        let mut flat = 0usize;
        for (&i, &n) in index.iter().zip(&self.shape) {
            if i >= n {
                return None;
            }
            flat = flat * n + i;
        }
        self.data.get(flat).copied()
    }
}
