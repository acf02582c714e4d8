//! Typed errors of the `poincare` crate.
//!
//! Every variant names the offending value, so that a message such as
//! `series too short: 40 samples, the 0-1 test needs at least 100` can be acted upon
//! without a debugger.

use thiserror::Error;

/// What can go wrong when setting up or running an analysis.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// The integrator failed (step size underflow, Zeno, invalid settings, ...).
    #[error("integration failed: {0}")]
    Integrator(#[from] integrator::Error),
    /// A hyperplane normal has more components than the system has state components.
    #[error("section normal has {got} components, the system has dimension {dim}")]
    NormalLength {
        /// `system.dim()`.
        dim: usize,
        /// Length of the normal that was given.
        got: usize,
    },
    /// A hyperplane normal is zero (or empty).
    #[error("section normal is zero (norm {norm})")]
    ZeroNormal {
        /// Euclidean norm of the normal.
        norm: f64,
    },
    /// A state index (angle of an angle section, a coordinate to compare) is out of range.
    #[error("{name} index {index} is out of range for dimension {dim}")]
    IndexOutOfRange {
        /// What the index is for.
        name: &'static str,
        /// The offending index.
        index: usize,
        /// The dimension it must stay below.
        dim: usize,
    },
    /// An event index to record is not an event of the inner system.
    #[error("event index {index} is out of range: the inner system has {n_events} events")]
    EventIndex {
        /// The offending index.
        index: usize,
        /// `inner.n_events()`.
        n_events: usize,
    },
    /// A section number is out of range.
    #[error("section {index} does not exist: there are {count} sections")]
    SectionIndex {
        /// The offending section number.
        index: usize,
        /// Number of sections.
        count: usize,
    },
    /// A numeric parameter is NaN or infinite.
    #[error("{name} = {value} must be finite")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A setting is out of its valid range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        /// Field name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// A state passed to an analysis has the wrong length.
    #[error("state has {got} components, the system has dimension {expected}")]
    StateLength {
        /// `system.dim()`.
        expected: usize,
        /// Length of the state that was passed.
        got: usize,
    },
    /// A scalar series is too short for the analysis.
    #[error("series too short: {len} samples, {what} needs at least {min}")]
    SeriesTooShort {
        /// Length of the series.
        len: usize,
        /// Minimum length.
        min: usize,
        /// The analysis.
        what: &'static str,
    },
    /// A sample of a series (or a coordinate of a point) is NaN or infinite.
    #[error("non-finite sample at index {index}: {value}")]
    NonFiniteSample {
        /// Index of the sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The series is constant: the 0-1 test's correlation is undefined.
    #[error("series is constant (every sample equals {value}): no motion to test")]
    ConstantSeries {
        /// The constant value.
        value: f64,
    },
    /// Points of a sequence have different lengths.
    #[error("point {index} has {got} coordinates, point 0 has {expected}")]
    PointLength {
        /// Index of the offending point.
        index: usize,
        /// Length of point 0.
        expected: usize,
        /// Its length.
        got: usize,
    },
    /// A tangent vector collapsed during re-orthonormalisation (rank loss).
    #[error("tangent vector {column} collapsed at t = {t}: norm {norm:e} after orthogonalisation")]
    DegenerateTangent {
        /// Time of the re-orthonormalisation.
        t: f64,
        /// Column (exponent) index.
        column: usize,
        /// Its norm after orthogonalisation against the previous columns.
        norm: f64,
    },
    /// The clone trajectory's separation is zero or non-finite at a renormalisation.
    #[error("clone separation is {distance:e} at t = {t}: cannot renormalise")]
    DegenerateSeparation {
        /// Time of the renormalisation.
        t: f64,
        /// The separation.
        distance: f64,
    },
    /// A terminal event ([`integrator::EventAction::Stop`]) ended the integration before
    /// the analysis was complete.
    #[error("a terminal event stopped the integration at t = {t}, before t_end = {t_end}")]
    Terminated {
        /// Time of the terminal event.
        t: f64,
        /// The time the analysis needed to reach.
        t_end: f64,
    },
}
