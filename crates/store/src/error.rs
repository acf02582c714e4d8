//! The crate's typed error.

use std::path::PathBuf;

/// Everything that can go wrong while writing or reading a store file.
///
/// Each variant names the offending object path and values so that a message
/// alone is enough to find the mistake.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The number of values does not match the product of the shape.
    #[error("dataset `{path}`: {len} values given but shape {shape:?} holds {expected}")]
    ShapeMismatch {
        /// Object path of the dataset.
        path: String,
        /// The shape that was asked for.
        shape: Vec<usize>,
        /// Product of `shape`.
        expected: usize,
        /// Number of values supplied.
        len: usize,
    },
    /// A dataset was given a rank-0 shape (write a 1-element 1-D dataset instead).
    #[error("dataset `{path}`: shape must have at least one dimension, got []")]
    EmptyShape {
        /// Object path of the dataset.
        path: String,
    },
    /// An object path is malformed (empty component, rank-0 shape, ...).
    #[error("invalid object path or name `{path}`: {reason}")]
    InvalidPath {
        /// The path or name as given.
        path: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A group, dataset or attribute of that name already exists.
    #[error("`{path}` already exists")]
    AlreadyExists {
        /// Object path (for attributes `object@name`).
        path: String,
    },
    /// A path component names a dataset where a group is needed, or vice versa.
    #[error("`{path}` is a {found}, not a {expected}")]
    WrongKind {
        /// Object path.
        path: String,
        /// What the path is.
        found: &'static str,
        /// What was needed.
        expected: &'static str,
    },
    /// No object at that path.
    #[error("no object `{path}` in the file")]
    NotFound {
        /// Object path.
        path: String,
    },
    /// The object has no attribute of that name.
    #[error("object `{path}` has no attribute `{name}`")]
    AttrNotFound {
        /// Object path.
        path: String,
        /// Attribute name.
        name: String,
    },
    /// A dataset or attribute has a type other than the one requested.
    #[error("`{path}` is stored as {found}, requested {requested}")]
    TypeMismatch {
        /// Object path (for attributes `object@name`).
        path: String,
        /// The stored type, as the engine describes it.
        found: String,
        /// The requested type.
        requested: &'static str,
    },
    /// An integer code is not in the enum mapping given with it.
    #[error("dataset `{path}`: code {code} is not in the enum mapping `{mapping}`")]
    UnknownEnumCode {
        /// Object path of the dataset.
        path: String,
        /// The offending code.
        code: i64,
        /// The mapping, in its attribute form.
        mapping: String,
    },
    /// An enum mapping attribute could not be parsed.
    #[error("enum mapping `{text}` is malformed: {reason}")]
    BadEnumMapping {
        /// The attribute text.
        text: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The writer was already committed.
    #[error("file `{path}` was already committed")]
    AlreadyCommitted {
        /// The final path of the file.
        path: PathBuf,
    },
    /// Operating-system I/O failure.
    #[error("I/O error on `{path}`: {source}")]
    Io {
        /// The file involved.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be read as HDF5: not an HDF5 file, truncated or damaged. The
    /// message names the file, the object being read and what the engine found.
    #[error("`{file}` is not a readable HDF5 file (corrupt, truncated or another format): {what}")]
    Corrupt {
        /// The file.
        file: PathBuf,
        /// What failed, and where in the file.
        what: String,
    },
    /// The HDF5 engine reported a failure.
    #[error("HDF5 engine {engine} failed on `{path}`: {message}")]
    Engine {
        /// Engine name (see [`crate::Engine::name`]).
        engine: &'static str,
        /// File or object path involved.
        path: String,
        /// The engine's message.
        message: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, StoreError>;
