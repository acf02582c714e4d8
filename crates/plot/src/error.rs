//! Typed errors of the plotting layer.

use std::path::PathBuf;

/// Everything that can go wrong while building or saving a figure.
///
/// Bad data points (NaN or infinite coordinates) are never an error: they are skipped.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A file or directory could not be created, written or renamed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The path that failed.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The drawing library failed while rendering the named output.
    #[error("cannot render {path}: {message}")]
    Render {
        /// The output being rendered.
        path: PathBuf,
        /// What the drawing library reported.
        message: String,
    },
    /// PNG encoding failed.
    #[error("cannot encode PNG {path}: {message}")]
    Encode {
        /// The output being encoded.
        path: PathBuf,
        /// What the encoder reported.
        message: String,
    },
    /// A fixed axis range is unusable (not finite, empty, or non-positive on a log axis).
    #[error("invalid {axis} range [{lo}, {hi}]: {reason}")]
    InvalidRange {
        /// Which axis (`"x"`, `"y"`, `"z"`), prefixed by the panel title when there is one.
        axis: String,
        /// Lower bound given.
        lo: f64,
        /// Upper bound given.
        hi: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// The figure size is zero or too large.
    #[error("invalid figure size {width}x{height} (each side must be in 16..=16384 pixels)")]
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// The layout has fewer cells than the figure has panels, or no cells at all.
    #[error("layout {layout} has room for {cells} panels but the figure has {panels}")]
    LayoutOverflow {
        /// The layout, as text.
        layout: String,
        /// How many panels the layout can hold.
        cells: usize,
        /// How many panels were added.
        panels: usize,
    },
    /// A per-point attribute has the wrong length.
    #[error("{what} has {got} entries but the series has {expected} points")]
    LengthMismatch {
        /// Which attribute, e.g. `"scatter 'period 2' colours"`.
        what: String,
        /// Entries given.
        got: usize,
        /// Entries expected.
        expected: usize,
    },
    /// An enlargement was requested for a region the panel does not have.
    #[error("panel has {count} marked regions, no region number {index}")]
    NoSuchRegion {
        /// Index requested.
        index: usize,
        /// Regions present.
        count: usize,
    },
    /// A scalar option is out of its domain.
    #[error("invalid {what}: {value}")]
    InvalidValue {
        /// Which option.
        what: &'static str,
        /// The value given.
        value: f64,
    },
}

/// Result alias used throughout the crate.
pub type Result<T, E = PlotError> = std::result::Result<T, E>;
