//! The non-ideal DeLaval rotor in a pinned back-up bearing (MODEL.md).
//!
//! A disk of unbalance `eps` on a massless shaft, driven by a motor of limited power
//! through its critical speed, inside a bearing whose pins (and ring) take the impacts.
//! This crate holds the physics and nothing else (no I/O):
//!
//! - [`params`]: the dimensionless parameter set, TOML files, `key=value` overrides and
//!   validation; [`rig`]: conversion from and to dimensional rig data;
//! - [`drive`]: drive laws (constant torque with quadratic drag, linear motor curve);
//! - [`contact`]: contact laws (pins, ring, the turning race) behind one trait;
//! - [`rotor`]: the vector field in each contact mode, energy and power balance;
//! - [`hybrid`]: the rotor as a hybrid system for the `integrator` crate (events,
//!   Coulomb slip/stick switching, exact Jacobian-vector products);
//! - [`whirl`]: the steady synchronous whirl in closed form and its grazing of the bearing;
//! - [`real`]: the scalar layer (f64 and dual numbers) everything is written over.

pub mod contact;
pub mod drive;
pub mod hybrid;
pub mod params;
pub mod params_toml;
pub mod real;
pub mod rig;
pub mod rotor;
pub mod state;
pub mod whirl;

pub use contact::{
    BallBearing, Bearing, ContactLaw, Kinematics, NormalLaw, PinnedBearing, Pins, Ring, Surface,
    TurningRace,
};
pub use drive::{Drive, DriveLaw, LinearMotor, QuadraticDrag};
pub use hybrid::{EventKind, LawTransition, RotorSystem, Transition};
pub use params::{BearingKind, ParamError, Params};
pub use rig::{BallBearingData, RigData, Scales};
pub use rotor::{ContactMode, Energy, PowerBalance, Rotor, SlipDir};
