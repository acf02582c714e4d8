//! The forced Duffing oscillator, smooth (no events):
//!
//! ```text
//!     x'' + c x' + k x + b x^3 = F cos(theta),    theta' = omega,
//! ```
//!
//! state `(x, v, theta)`. First-order harmonic balance `x = a cos(omega t - phi)` gives
//! `((k - omega^2) a + 3/4 b a^3)^2 + (c omega a)^2 = F^2`.

use integrator::{EventAction, HybridSystem, TangentSystem};

/// The forced Duffing oscillator.
#[derive(Clone, Debug, PartialEq)]
pub struct Duffing {
    /// Damping `c`.
    pub c: f64,
    /// Linear stiffness `k`.
    pub k: f64,
    /// Cubic stiffness `b`.
    pub b: f64,
    /// Forcing amplitude `F`.
    pub force: f64,
    /// Forcing frequency `omega`.
    pub omega: f64,
}

impl Duffing {
    /// Harmonic balance: `omega^2` as a function of the amplitude `a`, both branches
    /// (`sign = +1` above, `-1` below the backbone), `None` if `F < c omega a` has no root.
    pub fn hb_omega(&self, a: f64, sign: f64) -> Option<f64> {
        // (k - w^2 + 3/4 b a^2)^2 a^2 + c^2 w^2 a^2 = F^2, quadratic in s = w^2:
        // (s - q)^2 + c^2 s - F^2/a^2 = 0, q = k + 3/4 b a^2.
        let q = self.k + 0.75 * self.b * a * a;
        let bb = self.c * self.c - 2.0 * q;
        let cc = q * q - (self.force / a).powi(2);
        let disc = bb * bb - 4.0 * cc;
        if disc < 0.0 {
            return None;
        }
        let s = (-bb + sign * disc.sqrt()) / 2.0;
        (s > 0.0).then(|| s.sqrt())
    }
}

impl HybridSystem for Duffing {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.force * x[2].cos() - self.c * x[1] - self.k * x[0] - self.b * x[0].powi(3);
        dx[2] = self.omega;
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for Duffing {
    fn jvp(&self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[1];
        out[1] = -self.force * x[2].sin() * v[2]
            - self.c * v[1]
            - (self.k + 3.0 * self.b * x[0] * x[0]) * v[0];
        out[2] = 0.0;
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
    }
}
