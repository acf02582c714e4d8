//! Shared plumbing of the study binaries: command-line conventions, running the rotor
//! through the integrator, and writing results through the `store` crate.

pub mod cli;
pub mod output;
pub mod run;
pub mod ta;
