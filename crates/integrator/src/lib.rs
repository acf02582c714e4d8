//! Event-driven integration of piecewise-smooth (hybrid) systems.
//!
//! The integrator knows nothing about rotors: a model reaches it through
//! [`HybridSystem`] (vector field, event functions, mode switches) and, for tangent
//! dynamics, [`TangentSystem`].
//!
//! * [`tableau`]: DOPRI5 and DOP853 with their continuous extensions ([`Method`]),
//! * [`Settings`]: tolerances, step bounds, event location and Zeno guard,
//! * [`Integrator`]: the driver, [`Integrator::step`] / [`Integrator::integrate`] with an
//!   [`Observer`],
//! * [`EventLog`], [`Sampler`]: ready-made observers,
//! * [`Variational`]: the state-transition matrix with saltation at events,
//! * [`problems`]: canonical test problems with known answers.
//!
//! # Semantics worth knowing
//!
//! * Forward integration only (`t_stop >= t`).
//! * An event time is the far end of a bracket of width `<= event_time_tol max(1, |t|)`
//!   around the root of the *computed* trajectory; the state handed to `on_events` lies
//!   on the far side, so the restarted integration does not detect the same crossing
//!   again. Events with `g(t0) = 0` at the start (or at a restart) do not fire.
//! * Every event within the tolerance of the earliest one fires in the same
//!   `on_events` call, indices ascending.
//! * After `on_events` the field and the event functions are re-evaluated in the new
//!   mode: FSAL is always invalidated at an event (one extra `rhs` call per event).
//! * Hidden crossings: one extremum of each `g_i` per sub-interval is resolved
//!   (`Settings::event_subintervals`, default 4). An excursion beyond zero that lasts
//!   less than the event tolerance, or that is smaller than the interpolation error, can
//!   be missed.
//! * Zeno: a burst of `zeno_max_events` events each within `zeno_window` of the previous
//!   one is an error, not a hang; models should provide a resting/sticking mode.
//! * No allocation while stepping (a counting-allocator test guards it); an observer or
//!   a system that allocates in its own callbacks is its own business.
//!
//! ```
//! use integrator::{Integrator, Method, Settings, problems::HarmonicLevel};
//!
//! let sys = HarmonicLevel::new(1.0, 0.5);
//! let mut it = Integrator::new(sys, Method::Dop853, Settings::default(), 0.0, &[1.0, 0.0]).unwrap();
//! it.integrate(10.0, &mut ()).unwrap();
//! assert_eq!(it.system().crossings, 3);
//! ```

pub mod error;
mod events;
pub mod hermite;
pub mod integrator;
pub mod observers;
pub mod problems;
pub mod settings;
mod step_control;
mod stepper;
pub mod system;
pub mod tableau;
pub mod variational;

pub use error::Error;
pub use integrator::{IntegrateOutcome, Integrator, Observer, Stats, StepOutcome};
pub use observers::{EventConsistency, EventLog, EventRecord, Sampler};
pub use settings::{Settings, Tolerance};
pub use system::{Direction, EventAction, HybridSystem, TangentSystem, check_event_consistency};
pub use tableau::{DenseOutput, Method};
pub use variational::Variational;
