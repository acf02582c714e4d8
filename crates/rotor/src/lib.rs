//! The impacting rotor's analysis, as a library: everything the studies compute about
//! the rotor of `model`, with no command line, files, figures or progress bars.
//!
//! ```text
//!     Params ─▶ run (system, integrator, contact log) ─▶ steady (run from rest to its
//!     steady regime) ─▶ regime (Lyapunov exponents, 0-1 test, period, class)
//!                    └▶ branches (periodic impact orbits and their branches)
//!     curves (the whirl's grazing in one and two parameters)
//!     ta (the passage torque Ta and its threshold bisection)
//!     calibrate (the unpublished parameters against the paper's thresholds)
//! ```
//!
//! The studies (`studies/`) drive these over grids, journal them, store them in HDF5
//! and draw them.

pub mod branches;
pub mod calibrate;
pub mod curves;
pub mod regime;
pub mod run;
pub mod steady;
pub mod ta;
