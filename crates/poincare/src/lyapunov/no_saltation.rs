//! A tangent system with its saltation hidden: across every event
//!
//! ```text
//!     Phi+ = I Phi-      instead of      Phi+ = S Phi-,  S = R_x + (f+ - R_x f-) grad(g)^T / g',
//! ```
//!
//! obtained by reporting zero event gradients and no reset Jacobian to
//! [`Variational`](integrator::Variational). The trajectory itself is unchanged.

use integrator::TangentSystem;

/// Wraps a [`TangentSystem`] so that `Variational` applies the identity at its events.
///
/// Only for demonstrating (and testing) what neglecting the saltation does to Lyapunov
/// exponents and Floquet multipliers of impacting systems: the results are wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct NoSaltation<S>(pub S);

integrator::forward_hybrid_system!(NoSaltation);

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
