//! A validated Taylor integrator for `x' = f(x)`:
//!
//! ```text
//! φ(s, x) ∈ Σ_{k=0}^{p} x_k(x) s^k + s^{p+1} x_{p+1}(E),   s ∈ [0, h],
//! ```
//!
//! where `x_k(x)` are the Taylor coefficients of the solution through `x` ([`series`]) and
//! `E` a verified enclosure of all solutions over the step ([`enclosure`]); sets of
//! initial conditions are carried in Lohner's form `c + B r` with `B` orthogonal
//! ([`lohner`]), together with the derivative of the flow.

pub mod enclosure;
pub mod lohner;
pub mod series;

pub use lohner::{C1Set, Integrator, ProofError, Step};
pub use series::{Dual, Scalar, Series, VectorField};
