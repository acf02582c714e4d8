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

/// A problem with one event function (crossings either way): its field, its event
/// function and the rate of that function, all [`one_event_system!`] needs to make it a
/// [`HybridSystem`](crate::HybridSystem).
trait OneEvent {
    /// The vector field `dx = f(x)`; by default `x' = 1` in one dimension, on which
    /// every stepper is exact, so that the event function alone is put to the test.
    fn field(&self, _x: &[f64], dx: &mut [f64]) {
        dx[0] = 1.0;
    }
    /// The event function `g(x)`.
    fn g(&self, x: &[f64]) -> f64;
    /// The rate `grad g(x) . dx` of the event function along `dx`.
    fn g_rate(&self, x: &[f64], dx: &[f64]) -> f64;
}

/// `one_event_system!(Problem: dim, ...)`: the [`HybridSystem`](crate::HybridSystem) of
/// each listed [`OneEvent`] problem of state dimension `dim`, which counts the events it
/// handles in its field `crossings`.
macro_rules! one_event_system {
    ($($problem:ty: $dim:expr),+) => {$(
        impl $crate::HybridSystem for $problem {
            fn dim(&self) -> usize {
                $dim
            }
            fn n_events(&self) -> usize {
                1
            }
            fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
                $crate::problems::OneEvent::field(self, x, dx);
            }
            fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
                g[0] = $crate::problems::OneEvent::g(self, x);
            }
            fn event_rates(&self, _t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
                dg[0] = $crate::problems::OneEvent::g_rate(self, x, dx);
            }
            fn on_events(
                &mut self,
                _t: f64,
                _x: &mut [f64],
                _fired: &[usize],
            ) -> $crate::EventAction {
                self.crossings += 1;
                $crate::EventAction::Continue
            }
        }
    )+};
}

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
