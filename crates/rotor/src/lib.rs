//! The impacting rotor's analysis, as a library: everything the studies compute about
//! the rotor of `model`, with no command line, files, figures or progress bars.
//!
//! ```text
//!     Params ─▶ run (system, integrator, contact log) ─▶ steady (run from rest to its
//!     steady regime) ─▶ regime (Lyapunov exponents, 0-1 test, period, class)
//!                    └▶ branches (periodic impact orbits and their branches, explored from seeds)
//!     orbits (a trajectory with its contact log; steady orbits at chosen parameters)
//!     regime_map (the regimes map: its grid, one cell, the Floquet multipliers)
//!     curves (the whirl's grazing in one and two parameters)
//!     ta (the passage torque Ta and its threshold bisection)
//!     calibrate (the unpublished parameters against the paper's thresholds)
//!     bearing (one rotor in the pinned bearing, the ring alone, the ball bearing, none)
//!     bearings (a run from rest in one bearing: passage, forces, dissipation, whirl)
//!     basins (the attractor of each initial condition of a grid, basin entropy)
//!     torque_sweep (the runs from rest over T/Ta of Figures 3 and 4, compared across machines)
//!     signature (the name of a settled orbit: whirl, lemon, star, ring-rub, periodic, irregular)
//!     whirl_direction (forward, backward or no whirl of the disk centre, the whirl ratio)
//! ```
//!
//! The studies (`studies/`) drive these over grids, journal them, store them in HDF5
//! and draw them.

pub mod basins;
pub mod bearing;
pub mod bearings;
pub mod bisect;
pub mod branches;
pub mod calibrate;
pub mod claims;
pub mod curves;
pub mod orbits;
pub mod regime;
pub mod regime_map;
pub mod run;
pub mod signature;
pub mod steady;
pub mod ta;
pub mod torque_sweep;
pub mod whirl_direction;

/// Default relative tolerance of the runs of the sweeps over torque, gap and initial
/// conditions (`fig3`, `regimes`, `basins`).
pub const DEFAULT_RTOL: f64 = 1e-9;

/// `n` evenly spaced values over `range`, both ends included:
/// `lo + (hi - lo) i / (n - 1)`; one value is `lo`.
pub fn linspace(range: (f64, f64), n: usize) -> Vec<f64> {
    let d = (n.max(2) - 1) as f64;
    (0..n)
        .map(|i| range.0 + (range.1 - range.0) * i as f64 / d)
        .collect()
}
