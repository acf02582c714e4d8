//! Telling periodic, quasi-periodic and chaotic motion of hybrid systems apart.
//!
//! The crate is generic: it works on anything that implements the integrator's
//! [`HybridSystem`](integrator::HybridSystem) (and, for tangent dynamics,
//! [`TangentSystem`](integrator::TangentSystem)); it knows nothing about rotors.
//!
//! * [`section`]: hyperplane and angle sections located as events ([`Sectioned`]),
//!   the return map ([`ReturnMap`]) and the impact map ([`ImpactMap`]),
//! * [`lyapunov`]: the full spectrum by QR re-orthonormalisation of the tangent flow
//!   (saltation included), and an independent clone (two-trajectory) estimate of the
//!   largest exponent,
//! * [`zero_one`]: the 0-1 test for chaos,
//! * [`period`]: period detection on section points, rotation and winding numbers,
//! * [`classify`](mod@classify): the regime, decided when independent indicators agree,
//! * [`problems`]: test problems with known answers (Lorenz, Van der Pol, a ball on a
//!   vibrating table),
//! * [`sampling`]: stroboscopic sampling of a trajectory (series for the 0-1 test),
//! * [`rng`]: a tiny seeded generator.
//!
//! ```
//! use integrator::{Direction, Method, Settings};
//! use poincare::{ReturnMap, Section, problems::VanDerPol};
//!
//! let section = Section::coordinate(0, 0.0, 2, Direction::Rising).unwrap();
//! let map = ReturnMap::new(VanDerPol { mu: 1.0 }, section, Method::Dop853,
//!     Settings::default(), 0.0, &[2.0, 0.0], 50.0).unwrap();
//! let points: Vec<_> = map.map(|p| p.unwrap()).collect();
//! assert!(points.len() >= 6);
//! assert!(points.iter().all(|p| p.x[0].abs() < 1e-12 && p.x[1] > 0.0));
//! ```

pub mod classify;
pub mod error;
mod gram_schmidt;
pub mod lyapunov;
pub mod period;
pub mod problems;
pub mod rng;
pub mod sampling;
pub mod section;
pub mod zero_one;

pub use classify::{
    Classification, ClassifySettings, Indicator, Indicators, LyapunovEvidence, Regime, Verdict,
    classify,
};
pub use error::Error;
pub use lyapunov::{
    CloneEstimate, CloneSettings, HistoryPoint, LyapunovSettings, LyapunovSpectrum, NoSaltation,
    largest_exponent_clone, lyapunov_spectrum,
};
pub use period::{Period, PeriodSettings, detect_period, rotation_number, winding_number};
pub use sampling::sample_states;
pub use section::{EventPoint, ImpactMap, ReturnMap, Section, SectionPoint, Sectioned};
pub use zero_one::{ZeroOneResult, ZeroOneSettings, zero_one_test};
