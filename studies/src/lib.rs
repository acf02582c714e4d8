//! Shared plumbing of the study binaries: command-line conventions, running the rotor
//! through the integrator, and writing results through the `store` crate.

pub mod cli;
pub mod fig3;
pub mod fig6;
pub mod output;
pub mod run;
pub mod steady;
pub mod sweep;
