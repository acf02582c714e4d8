//! Smooth problems: one with an exact solution, and the Lorenz system.
//!
//! ```text
//!     ExpSin:  y' = y cos t,                                  y(t) = y0 exp(sin t),
//!     Lorenz:  x' = s (y - x),  y' = x (r - z) - y,  z' = x y - b z.
//! ```

use crate::system::{EventAction, HybridSystem, TangentSystem};

/// `y' = y cos t` (nonlinear in `t`, exact solution `y0 exp(sin t)`), no events.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExpSin;

impl ExpSin {
    /// Exact solution at `t` from `y0` at `t = 0`.
    pub fn exact(t: f64, y0: f64) -> f64 {
        y0 * t.sin().exp()
    }
}

impl HybridSystem for ExpSin {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[0] * t.cos();
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for ExpSin {
    fn jvp(&self, t: f64, _x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[0] * t.cos();
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
    }
}

/// The Lorenz system, no events.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lorenz {
    /// Prandtl number `s`.
    pub sigma: f64,
    /// Rayleigh number `r`.
    pub rho: f64,
    /// Geometric factor `b`.
    pub beta: f64,
}

impl Default for Lorenz {
    /// The classical parameters `s = 10, r = 28, b = 8/3`.
    fn default() -> Self {
        Lorenz {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }
}

impl HybridSystem for Lorenz {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = self.sigma * (x[1] - x[0]);
        dx[1] = x[0] * (self.rho - x[2]) - x[1];
        dx[2] = x[0] * x[1] - self.beta * x[2];
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for Lorenz {
    fn jvp(&self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = self.sigma * (v[1] - v[0]);
        out[1] = (self.rho - x[2]) * v[0] - v[1] - x[0] * v[2];
        out[2] = x[1] * v[0] + x[0] * v[1] - self.beta * v[2];
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
    }
}
