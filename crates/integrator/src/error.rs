//! Typed errors of the integrator.
//!
//! Every variant carries the offending value, so that a message such as
//! `step size underflow at t = 3.2: h = 1e-17 < h_min = 1e-14` can be acted upon
//! without a debugger.

use thiserror::Error;

/// What can go wrong when setting up or running an integration.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// The initial state does not have `system.dim()` components.
    #[error("initial state has {got} components, the system has dimension {expected}")]
    StateLength {
        /// `system.dim()`.
        expected: usize,
        /// Length of the state that was passed.
        got: usize,
    },
    /// A component of the initial (or reset) state is NaN or infinite.
    #[error("non-finite initial state: x[{index}] = {value}")]
    NonFiniteState {
        /// Index of the offending component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The system's `on_events` produced a NaN or infinite state.
    #[error("non-finite state after on_events at t = {t}: x[{index}] = {value}")]
    NonFiniteReset {
        /// The event time.
        t: f64,
        /// Index of the offending component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The initial time is NaN or infinite.
    #[error("non-finite initial time t0 = {0}")]
    NonFiniteTime(f64),
    /// A tolerance is not strictly positive (or NaN).
    #[error("tolerance {name}[{index}] = {value} must be positive and finite")]
    NonPositiveTolerance {
        /// `"rtol"` or `"atol"`.
        name: &'static str,
        /// Component index (0 for a scalar tolerance).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A per-component tolerance vector has the wrong length.
    #[error("tolerance {name} has {got} components, the system has dimension {expected}")]
    ToleranceLength {
        /// `"rtol"` or `"atol"`.
        name: &'static str,
        /// `system.dim()`.
        expected: usize,
        /// Length of the vector that was given.
        got: usize,
    },
    /// A numeric setting is out of its valid range.
    #[error("invalid setting {name} = {value}: {reason}")]
    InvalidSetting {
        /// Field name in [`Settings`](crate::Settings).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// The step size controller asked for a step below the minimum.
    #[error("step size underflow at t = {t}: h = {h:e} < h_min = {h_min:e}")]
    StepSizeUnderflow {
        /// Time at which the step was attempted.
        t: f64,
        /// The step size that was rejected.
        h: f64,
        /// The effective minimum step size.
        h_min: f64,
    },
    /// More step attempts than `Settings::max_steps` in one call.
    #[error("more than max_steps = {max_steps} step attempts, stopped at t = {t}")]
    MaxStepsExceeded {
        /// Time reached.
        t: f64,
        /// The limit that was hit.
        max_steps: usize,
    },
    /// The vector field produced a NaN or infinity in a fixed step.
    #[error("non-finite solution in a fixed step at t = {t} (h = {h:e})")]
    NonFiniteStep {
        /// Start of the step.
        t: f64,
        /// Step size.
        h: f64,
    },
    /// Too many events at practically the same time (Zeno accumulation).
    #[error(
        "Zeno accumulation at t = {t}: {count} consecutive events each within {window:e} of the previous one"
    )]
    Zeno {
        /// Time of the last event.
        t: f64,
        /// Number of events in the burst.
        count: usize,
        /// The time window of `Settings::zeno_window`, scaled by `max(1, |t|)`.
        window: f64,
    },
    /// The requested stop time lies before the current time (only forward integration
    /// is supported).
    #[error("stop time {t_stop} lies before the current time {t}")]
    BackwardStop {
        /// Current time.
        t: f64,
        /// Requested stop time.
        t_stop: f64,
    },
    /// A dense-output evaluation outside the step it covers.
    #[error("dense output requested at t = {t}, outside the step [{t_start}, {t_end}]")]
    OutsideDenseInterval {
        /// Requested time.
        t: f64,
        /// Start of the covered interval.
        t_start: f64,
        /// End of the covered interval.
        t_end: f64,
    },
    /// There is no dense output yet (no step accepted, or dense output was disabled).
    #[error("no dense output available (no accepted step yet, or Settings::dense_output = false)")]
    NoDenseOutput,
}
