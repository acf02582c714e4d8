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
            AttrValue::StrArray(v) => list(f, v),
            AttrValue::F64Array(v) => list(f, v),
            AttrValue::I64Array(v) => list(f, v),
        }
    }
}

/// A list as `[a, b, ...]`, each element as `Debug` shows it.
fn list<T: fmt::Debug>(f: &mut fmt::Formatter<'_>, v: &[T]) -> fmt::Result {
    write!(f, "{v:?}")
}

impl From<&str> for AttrValue {
    fn from(s: &str) -> Self {
        AttrValue::Str(s.to_owned())
    }
}

/// `From<$t> for AttrValue`, each value into its variant.
macro_rules! attr_from {
    ($($t:ty => $variant:ident),* $(,)?) => {$(
        impl From<$t> for AttrValue {
            fn from(v: $t) -> Self {
                AttrValue::$variant(v)
            }
        }
    )*};
}
attr_from!(
    String => Str,
    f64 => F64,
    i64 => I64,
    Vec<f64> => F64Array,
    Vec<i64> => I64Array,
    Vec<String> => StrArray,
);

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
///
/// The n-D indexing is [`ndarray`]'s: [`Array::view`] and [`Array::into_ndarray`] give
/// the values as an `ndarray` array without copying, and any `ndarray` array (of any
/// memory layout) converts into an [`Array`] in its logical (row-major) order. The
/// fields stay public: a study reads `.data` and `.shape` directly.
#[derive(Debug, Clone, PartialEq)]
pub struct Array<T> {
    /// Shape, slowest-varying dimension first.
    pub shape: Vec<usize>,
    /// Values in row-major order; `data.len()` is the product of `shape`.
    pub data: Vec<T>,
}

impl<T> Array<T> {
    /// An array of the given shape holding `data` in row-major order; `None` when
    /// `data.len()` is not the product of `shape`.
    pub fn new(shape: Vec<usize>, data: Vec<T>) -> Option<Self> {
        let expected = shape.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n));
        (expected == Some(data.len())).then_some(Array { shape, data })
    }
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
    /// The values as an `ndarray` view of the array's shape (no copy); `None` if the
    /// public fields were set to a shape that does not hold `data.len()` values.
    pub fn view(&self) -> Option<ndarray::ArrayViewD<'_, T>> {
        ndarray::ArrayViewD::from_shape(self.shape.as_slice(), &self.data).ok()
    }
    /// The values as an owned `ndarray` array (no copy); `None` as for [`Array::view`].
    pub fn into_ndarray(self) -> Option<ndarray::ArrayD<T>> {
        ndarray::ArrayD::from_shape_vec(self.shape, self.data).ok()
    }
}

impl<T: Clone> Array<T> {
    /// An owned `ndarray` array of any dimension: no copy when it is in row-major
    /// (standard) layout, else its values copied in logical order.
    pub fn from_ndarray<D: ndarray::Dimension>(a: ndarray::Array<T, D>) -> Self {
        let shape = a.shape().to_vec();
        let data = if a.is_standard_layout() {
            // Row-major and contiguous: the values are `len` consecutive elements of the
            // buffer from the first element's offset.
            let len = a.len();
            let (mut data, offset) = a.into_raw_vec_and_offset();
            let start = offset.unwrap_or(0);
            data.truncate(start + len);
            data.drain(..start);
            data
        } else {
            a.iter().cloned().collect()
        };
        Array { shape, data }
    }
}

impl<T: Copy> Array<T> {
    /// Element at a multi-index (`None` if the index has the wrong rank or is out of range).
    pub fn get(&self, index: &[usize]) -> Option<T> {
        self.view()?.get(index).copied()
    }
}

/// An `ndarray` array of any dimension and memory layout, its values in logical
/// (row-major) order.
impl<T: Clone, S: ndarray::Data<Elem = T>, D: ndarray::Dimension> From<ndarray::ArrayBase<S, D>>
    for Array<T>
{
    fn from(a: ndarray::ArrayBase<S, D>) -> Self {
        let shape = a.shape().to_vec();
        let data = match a.as_slice() {
            Some(row_major) => row_major.to_vec(),
            None => a.iter().cloned().collect(),
        };
        Array { shape, data }
    }
}

impl<T: Clone, S: ndarray::Data<Elem = T>, D: ndarray::Dimension> From<&ndarray::ArrayBase<S, D>>
    for Array<T>
{
    fn from(a: &ndarray::ArrayBase<S, D>) -> Self {
        Array::from(a.view())
    }
}
