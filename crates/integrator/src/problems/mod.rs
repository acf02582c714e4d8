//! Canonical test problems with known answers, kept in the library so that every
//! stepper is tested on them (and so that downstream crates can reuse them).
//!
//! | problem | equation | oracle |
//! | --- | --- | --- |
//! | [`HarmonicLevel`] | `x'' = -w^2 x`, event `x = level` | crossing times in closed form |
//! | [`BouncingBall`] | `h'' = -g`, impact `h = 0`, `v+ = -e v-` | impact times, accumulation time |
//! | [`ParabolaLevel`] | `x' = 1`, event `a^2 - (x - c)^2 = 0` | two roots `c -+ a` inside one step |
//! | [`CubicLevel`] | `x' = 1`, event `(x - r1)(x - r2)(x - r3) = 0` | three roots, earliest first |
//! | [`SineLevel`] | `(s, c)' = (c, -s)`, event `s = level` | `asin(level)`, tangency near the top |
//! | [`ExpSin`] | `y' = y cos t` | `y = y0 exp(sin t)` |
//! | [`FrictionOscillator`] | `x'' + x = -mu F0 sgn(x')` | field jump across `x' = 0` (saltation) |
//! | [`Lorenz`] | Lorenz 1963 | smooth chaotic flow (Jacobian for tangent dynamics) |

mod ball;
mod friction;
mod harmonic;
mod level;
mod smooth;

pub use ball::{BallMode, BouncingBall};
pub use friction::{FrictionMode, FrictionOscillator};
pub use harmonic::HarmonicLevel;
pub use level::{CubicLevel, ParabolaLevel, SineLevel};
pub use smooth::{ExpSin, Lorenz};
