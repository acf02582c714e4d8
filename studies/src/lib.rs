//! The studies: one binary per figure or study, and the library they share.
//!
//! The rotor's analysis is the `rotor` crate; this crate drives it. Plumbing: [`cli`]
//! (command-line conventions), [`run`] (the solver options), [`output`] (provenance,
//! parameters and shared writers), [`sweep`] (the `sweep` crate: parallel, resumable,
//! deterministic sweeps). Studies: [`fig3`], [`fig6`], [`bearings`] (pins, ring alone and ball bearing on one clearance), [`basins`] (basins of attraction over initial
//! conditions), [`regimes`] (regime map over T/Ta and the gap), [`runup`]; the writers and
//! figures of [`branches`], [`fig4`], [`lyapunov`] and [`orbit`]; the claims pages of
//! [`claims`]; [`report`], the one-command report of the paper's figures.

pub mod basins;
pub mod bearings;
pub mod branches;
pub mod calibrate;
pub mod claims;
pub mod cli;
pub mod fig3;
pub mod fig4;
pub mod fig6;
pub mod lyapunov;
pub mod orbit;
pub mod output;
pub mod regimes;
pub mod report;
pub mod run;
pub mod runup;
pub mod ta;
/// The sweep machinery (the `sweep` crate), under the name the studies have used.
pub use ::sweep;
