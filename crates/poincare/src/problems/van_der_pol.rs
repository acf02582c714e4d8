//! The Van der Pol oscillator, a smooth limit cycle:
//!
//! ```text
//!     x' = y,    y' = mu (1 - x^2) y - x,
//!     df/dx = [[0, 1], [-2 mu x y - 1, mu (1 - x^2)]].
//! ```

use integrator::{EventAction, HybridSystem, TangentSystem};

/// The Van der Pol oscillator, state `[x, y]`, no events.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VanDerPol {
    /// The nonlinearity `mu > 0`.
    pub mu: f64,
}

impl HybridSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for VanDerPol {
    fn jvp(&self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[1];
        out[1] = (-2.0 * self.mu * x[0] * x[1] - 1.0) * v[0] + self.mu * (1.0 - x[0] * x[0]) * v[1];
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
    }
}
