//! The studies: one binary per figure or study, and the library they share.
//!
//! Plumbing: [`cli`] (command-line conventions), [`run`] (the rotor through the
//! integrator), [`output`] (provenance and parameters in every file), [`steady`] (a run
//! from rest to its steady regime), [`sweep`] (parallel, resumable, deterministic
//! sweeps). Studies: [`calibrate`], [`fig3`], [`fig6`], [`ta`], [`regime`] (Lyapunov
//! exponents, 0-1 test, period, classification of one run), [`basins`] (basins of
//! attraction over initial conditions), [`regimes`] (regime map over T/Ta and the gap),
//! [`branches`] (periodic orbit branches of the rotor), [`curves`] (the whirl's grazing
//! in one and two parameters, with its closed form).

pub mod basins;
pub mod branches;
pub mod calibrate;
pub mod cli;
pub mod curves;
pub mod fig3;
pub mod fig6;
pub mod output;
pub mod regime;
pub mod regimes;
pub mod run;
pub mod runup;
pub mod steady;
pub mod sweep;
pub mod ta;
