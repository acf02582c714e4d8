//! Canonical test problems with known answers.
//!
//! | problem | equation | oracle |
//! | --- | --- | --- |
//! | [`Lorenz`] (from `integrator`) | `x' = s (y - x), y' = x (r - z) - y, z' = x y - b z` | exponents `0.9056, 0, -14.5723`, sum `-(s + 1 + b)` |
//! | [`VanDerPol`] | `x'' - mu (1 - x^2) x' + x = 0` | a limit cycle: period 1 on any transversal section, exponents `0` and negative |
//! | [`TableBall`] | `y'' = -g`, impact on a table `A sin(w t)`, `v+ - s' = -e (v- - s')` | period-one orbit and its Floquet multipliers in closed form |

mod table_ball;
mod van_der_pol;

pub use integrator::problems::Lorenz;
pub use table_ball::{PeriodOneOrbit, TableBall};
pub use van_der_pol::VanDerPol;
