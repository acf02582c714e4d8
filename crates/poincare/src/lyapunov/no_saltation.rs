//! A tangent system with its saltation hidden: across every event
//!
//! ```text
//!     Phi+ = I Phi-      instead of      Phi+ = S Phi-,  S = R_x + (f+ - R_x f-) grad(g)^T / g',
//! ```
//!
//! obtained by reporting zero event gradients and no reset Jacobian to
//! [`Variational`](integrator::Variational). The trajectory itself is unchanged.

use integrator::{Direction, EventAction, HybridSystem, TangentSystem};

/// Wraps a [`TangentSystem`] so that `Variational` applies the identity at its events.
///
/// Only for demonstrating (and testing) what neglecting the saltation does to Lyapunov
/// exponents and Floquet multipliers of impacting systems: the results are wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct NoSaltation<S>(pub S);

impl<S: HybridSystem> HybridSystem for NoSaltation<S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn n_events(&self) -> usize {
        self.0.n_events()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx);
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.0.events(t, x, g);
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        self.0.event_rates(t, x, dx, dg);
    }
    fn events_and_rates(&self, t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        self.0.events_and_rates(t, x, dx, g, dg);
    }
    fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
        self.0.event(i, t, x, scratch)
    }
    fn event_rate(&self, i: usize, t: f64, x: &[f64], dx: &[f64], scratch: &mut [f64]) -> f64 {
        self.0.event_rate(i, t, x, dx, scratch)
    }
    fn direction(&self, i: usize) -> Direction {
        self.0.direction(i)
    }
    fn switches(&self, i: usize) -> bool {
        self.0.switches(i)
    }
    fn mode_key(&self) -> u64 {
        self.0.mode_key()
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        self.0.on_events(t, x, fired)
    }
}

impl<S: TangentSystem> TangentSystem for NoSaltation<S> {
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        self.0.jvp(t, x, v, out);
    }
    fn jvp_columns(&self, t: f64, x: &[f64], vs: &[f64], out: &mut [f64]) {
        self.0.jvp_columns(t, x, vs, out);
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
    }
    fn reset_jacobian(&self, _t: f64, _x: &[f64], _fired: &[usize], _jac: &mut [f64]) -> bool {
        false
    }
}
