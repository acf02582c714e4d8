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
//! * [`Variational`]: the state-transition matrix with saltation at events,
//! * [`problems`]: canonical test problems with known answers.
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
pub mod integrator;
pub mod problems;
pub mod settings;
mod step_control;
mod stepper;
pub mod system;
pub mod tableau;
pub mod variational;

pub use error::Error;
pub use integrator::{IntegrateOutcome, Integrator, Observer, Stats, StepOutcome};
pub use settings::{Settings, Tolerance};
pub use system::{Direction, EventAction, HybridSystem, TangentSystem};
pub use tableau::{DenseOutput, Method};
pub use variational::Variational;
