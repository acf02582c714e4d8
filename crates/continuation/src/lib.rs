//! Periodic orbits of hybrid systems and their continuation.
//!
//! * [`section`]: sections and the stopping wrapper [`section::Shot`],
//! * [`shooting`]: the section map `P^k`, its saltation-aware derivative, Newton,
//!   Floquet multipliers,
//! * [`continuation`]: pseudo-arclength continuation in a parameter ([`Family`]),
//!   bifurcation test functions and their location, grazing detection,
//! * [`grazing`]: signed distances to grazing, least free-flight gaps,
//! * [`multishoot`]: multiple shooting through several sections,
//! * [`switching`]: branch switching at a period doubling onto the doubled branch,
//! * [`two_param`]: two-parameter curves of folds, period doublings, grazings,
//! * [`basins`]: basins of attraction on a grid, basin entropy,
//! * [`problems`]: test systems with known answers (Shaw-Holmes impact oscillator,
//!   forced Duffing).

pub mod basins;
pub mod continuation;
pub mod error;
pub mod grazing;
pub mod linalg;
pub mod multishoot;
pub mod problems;
pub mod section;
pub mod shooting;
pub mod switching;
pub mod two_param;

pub use continuation::{Bifurcation, BifurcationKind, Branch, BranchPoint, ContSettings, Family};
pub use error::Error;
pub use section::Section;
pub use shooting::{PeriodicOrbit, ShootSettings, find_orbit, multipliers, section_map};
