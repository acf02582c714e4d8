//! Event-driven integration of piecewise-smooth (hybrid) systems.
//!
//! The integrator knows nothing about rotors: a model reaches it through
//! [`HybridSystem`] (vector field, event functions, mode switches) and, for tangent
//! dynamics, [`TangentSystem`].

pub mod system;

pub use system::{Direction, EventAction, HybridSystem, TangentSystem};
