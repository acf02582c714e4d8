//! Typed errors of the continuation crate.

use thiserror::Error;

/// Everything that can go wrong while shooting, continuing or computing basins.
#[derive(Debug, Error)]
pub enum Error {
    /// The integrator failed.
    #[error("integration failed: {0}")]
    Integrator(#[from] integrator::Error),
    /// A state has the wrong length.
    #[error("state length {got}, expected {expected}")]
    StateLength {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A value that must be finite is not.
    #[error("{name} is not finite: {value}")]
    NonFinite {
        /// What the value is.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// A setting is out of its range.
    #[error("invalid setting {name} = {value}")]
    InvalidSetting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// An angle section for shooting counts crossings either way.
    #[error(
        "angle section crossed either way (Direction::Either): shooting needs Rising or Falling"
    )]
    AngleEitherWay,
    /// The section was not reached `returns` times before `t_max`.
    #[error("section reached {reached} of {returns} times before t_max = {t_max}")]
    NoReturn {
        /// Crossings reached.
        reached: usize,
        /// Crossings wanted.
        returns: usize,
        /// The time limit.
        t_max: f64,
    },
    /// Newton's method did not converge.
    #[error("Newton did not converge in {iterations} iterations (residual {residual:e})")]
    NewtonFailed {
        /// Iterations made.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
    },
    /// A linear system was singular.
    #[error("singular linear system (pivot ratio {ratio:e})")]
    Singular {
        /// Smallest over largest absolute diagonal entry of U.
        ratio: f64,
    },
    /// The eigenvalue solver failed.
    #[error("eigenvalue solver did not converge on a {dim}x{dim} matrix")]
    Eigen {
        /// Matrix dimension.
        dim: usize,
    },
    /// Continuation step fell below its minimum.
    #[error("continuation step {step:e} fell below the minimum {min:e} at parameter {parameter}")]
    StepTooSmall {
        /// The step.
        step: f64,
        /// The minimum step.
        min: f64,
        /// Where it happened.
        parameter: f64,
    },
    /// A root bracket was not a bracket.
    #[error("test function does not change sign: {a:e} and {b:e}")]
    NoBracket {
        /// Value at one end.
        a: f64,
        /// Value at the other end.
        b: f64,
    },
    /// Branch switching onto a doubled branch was asked at another kind of point.
    #[error("branch switching needs a period doubling, got a {kind:?} point")]
    NotPeriodDoubling {
        /// The kind given.
        kind: crate::continuation::BifurcationKind,
    },
    /// A rayon pool could not be built.
    #[error("thread pool: {0}")]
    Pool(String),
}
