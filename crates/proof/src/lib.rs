//! Computer-assisted proofs for the dynamics of impacting rotors: the foundations.
//!
//! Every number this crate returns about a solution is an *enclosure*: an interval, or a
//! vector or matrix of intervals, proved to contain the exact value, not an estimate of it.
//!
//! - [`interval`]: outward-rounded interval arithmetic (`+ − × ÷ √ sin cos`), with the
//!   reason each bound holds in the module docs.
//! - [`taylor`]: a validated Taylor integrator for smooth ODEs `x' = f(x)` whose vector
//!   field is written once, generically over [`taylor::Scalar`]: Taylor coefficients by
//!   automatic differentiation over intervals ([`taylor::series`]), a verified a priori
//!   enclosure and the Lagrange remainder ([`taylor::enclosure`]), Lohner's QR method
//!   against the wrapping effect and the variational equations ([`taylor::lohner`]).
//! - [`events`]: crossings of a section `g(x) = 0` enclosed by interval Newton, with
//!   transversality proved or reported as an error; the Poincaré map and its derivative.
//! - [`krawczyk`]: the Krawczyk test for a fixed point on a box, and enclosures of the
//!   multipliers.
//! - [`rotor`]: the rotor in its pinned bearing over [`taylor::Scalar`] (the field of each
//!   contact mode, the gaps as event functions), its Poincaré map through a mode sequence
//!   with the saltation matrices, and the proof of a periodic orbit.
//!
//! Scope: the arithmetic assumes IEEE 754 binary64 with round-to-nearest, as Rust
//! guarantees on its tier-1 targets (no x87 extended precision).
#![deny(missing_docs)]

pub mod events;
pub mod interval;
pub mod krawczyk;
pub mod matrix;
pub mod rotor;
pub mod taylor;

pub use interval::Interval;
