//! Variational equations and saltation matrices.
//!
//! The state-transition matrix `Phi = dx(t)/dx(t0)` solves, along each smooth arc,
//!
//! ```text
//!     Phi' = (df/dx)(t, x) Phi,      Phi(t0) = I,
//! ```
//!
//! and jumps at an event `i` at time `t*` (state `x-` before, `x+ = R(x-)` after) by the
//! saltation matrix
//!
//! ```text
//!     Phi+ = S Phi-,    S = R_x + (f+ - R_x f-) grad(g_i)^T / (dg_i/dt)-,
//! ```
//!
//! with `f- = f_old(t*, x-)`, `f+ = f_new(t*, x+)`, `grad g_i` and `(dg_i/dt)-` taken at
//! `x-` in the mode before the event, and `R_x` the reset Jacobian (identity when
//! [`TangentSystem::reset_jacobian`] returns `false`).
//!
//! [`Variational`] integrates the augmented state `[x; Phi]`, `Phi` stored
//! **column-major** (`z[n + j n + i] = Phi_ij`), so each column is one contiguous
//! Jacobian-vector product.
//!
//! **Simultaneous events.** When several events fire at once, the wrapper hands them to
//! the inner system one at a time in index order, `on_events(t, x, &[i])`, and applies
//! each one's saltation with the field, gradient and rate of the intermediate mode. This
//! assumes the system's response to a set of events equals the composition of its
//! responses to each event in index order (true when `on_events` loops over `fired`).
//! At a true corner (two transversal surfaces crossed at the same instant) the flow
//! map is not differentiable and no single matrix is exact.

use crate::error::Error;
use crate::system::{Direction, EventAction, HybridSystem, TangentSystem};

/// A [`TangentSystem`] augmented with its state-transition matrix.
///
/// Dimension `n + n^2`; the events are those of the inner system, on `x` only. Use
/// `Settings { error_dim: Some(n), .. }` to control the error of `x` only, or leave
/// `None` to control every component of `Phi` too.
#[derive(Clone, Debug)]
pub struct Variational<S: TangentSystem> {
    inner: S,
    n: usize,
    x_minus: Vec<f64>,
    f_minus: Vec<f64>,
    f_plus: Vec<f64>,
    grad: Vec<f64>,
    rates: Vec<f64>,
    rf: Vec<f64>,
    jac: Vec<f64>,
    col: Vec<f64>,
}

impl<S: TangentSystem> Variational<S> {
    /// Wraps `inner`.
    pub fn new(inner: S) -> Self {
        let n = inner.dim();
        let m = inner.n_events();
        Variational {
            inner,
            n,
            x_minus: vec![0.0; n],
            f_minus: vec![0.0; n],
            f_plus: vec![0.0; n],
            grad: vec![0.0; n],
            rates: vec![0.0; m],
            rf: vec![0.0; n],
            jac: vec![0.0; n * n],
            col: vec![0.0; n],
        }
    }

    /// The augmented initial state `[x0; I]`; `x0` must have the inner dimension.
    pub fn initial_state(&self, x0: &[f64]) -> Result<Vec<f64>, Error> {
        let n = self.n;
        if x0.len() != n {
            return Err(Error::StateLength {
                expected: n,
                got: x0.len(),
            });
        }
        let mut z = vec![0.0; n + n * n];
        z[..n].copy_from_slice(x0);
        for j in 0..n {
            z[n + j * n + j] = 1.0;
        }
        Ok(z)
    }

    /// Dimension of the inner state.
    pub fn inner_dim(&self) -> usize {
        self.n
    }

    /// The inner system.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The inner system, mutably.
    pub fn inner_mut(&mut self) -> &mut S {
        &mut self.inner
    }

    /// Gives the inner system back.
    pub fn into_inner(self) -> S {
        self.inner
    }

    /// Splits an augmented state into `x` and the column-major `Phi`.
    pub fn split<'a>(&self, z: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        z.split_at(self.n)
    }

    /// `Phi_ij` from an augmented state.
    pub fn phi(&self, z: &[f64], i: usize, j: usize) -> f64 {
        z[self.n + j * self.n + i]
    }

    /// Applies the saltation of the single event `i` at time `t` to `z` in place,
    /// calling the inner `on_events(t, x, &[i])`.
    fn salt_one(&mut self, t: f64, z: &mut [f64], i: usize) -> EventAction {
        let n = self.n;
        let (x, phi) = z.split_at_mut(n);
        self.x_minus.copy_from_slice(x);
        self.inner.rhs(t, &self.x_minus, &mut self.f_minus);
        self.inner
            .event_gradient(i, t, &self.x_minus, &mut self.grad);
        self.rates.fill(0.0);
        self.inner
            .event_rates(t, &self.x_minus, &self.f_minus, &mut self.rates);
        let rate = self.rates[i];

        let action = self.inner.on_events(t, x, &[i]);
        self.inner.rhs(t, x, &mut self.f_plus);
        let has_reset = self
            .inner
            .reset_jacobian(t, &self.x_minus, &[i], &mut self.jac);

        // rf = R_x f-
        if has_reset {
            matvec(&self.jac, &self.f_minus, &mut self.rf);
        } else {
            self.rf.copy_from_slice(&self.f_minus);
        }
        // jump direction d = (f+ - R_x f-) / rate, stored in f_plus
        for (fp, rf) in self.f_plus.iter_mut().zip(&self.rf) {
            *fp = (*fp - rf) / rate;
        }
        for col in phi.chunks_exact_mut(n) {
            let gv: f64 = self.grad.iter().zip(col.iter()).map(|(g, v)| g * v).sum();
            if has_reset {
                matvec(&self.jac, col, &mut self.col);
                col.copy_from_slice(&self.col);
            }
            for (c, d) in col.iter_mut().zip(&self.f_plus) {
                *c += d * gv;
            }
        }
        action
    }
}

/// `out = A v`, `A` row-major `n x n`.
fn matvec(a: &[f64], v: &[f64], out: &mut [f64]) {
    let n = v.len();
    for (i, o) in out.iter_mut().enumerate() {
        *o = a[i * n..(i + 1) * n]
            .iter()
            .zip(v)
            .map(|(a, b)| a * b)
            .sum();
    }
}

impl<S: TangentSystem> HybridSystem for Variational<S> {
    fn dim(&self) -> usize {
        self.n + self.n * self.n
    }

    fn n_events(&self) -> usize {
        self.inner.n_events()
    }

    fn rhs(&self, t: f64, z: &[f64], dz: &mut [f64]) {
        let n = self.n;
        let (x, phi) = z.split_at(n);
        let (dx, dphi) = dz.split_at_mut(n);
        self.inner.rhs(t, x, dx);
        self.inner.jvp_columns(t, x, phi, dphi);
    }

    fn events(&self, t: f64, z: &[f64], g: &mut [f64]) {
        self.inner.events(t, &z[..self.n], g);
    }

    fn event_rates(&self, t: f64, z: &[f64], dz: &[f64], dg: &mut [f64]) {
        self.inner.event_rates(t, &z[..self.n], &dz[..self.n], dg);
    }

    fn events_and_rates(&self, t: f64, z: &[f64], dz: &[f64], g: &mut [f64], dg: &mut [f64]) {
        self.inner
            .events_and_rates(t, &z[..self.n], &dz[..self.n], g, dg);
    }

    fn event(&self, i: usize, t: f64, z: &[f64], scratch: &mut [f64]) -> f64 {
        self.inner.event(i, t, &z[..self.n], scratch)
    }

    fn event_rate(&self, i: usize, t: f64, z: &[f64], dz: &[f64], scratch: &mut [f64]) -> f64 {
        self.inner
            .event_rate(i, t, &z[..self.n], &dz[..self.n], scratch)
    }

    fn switches(&self, i: usize) -> bool {
        self.inner.switches(i)
    }

    fn mode_key(&self) -> u64 {
        self.inner.mode_key()
    }

    fn direction(&self, i: usize) -> Direction {
        self.inner.direction(i)
    }

    fn on_events(&mut self, t: f64, z: &mut [f64], fired: &[usize]) -> EventAction {
        let mut action = EventAction::Continue;
        for &i in fired {
            if self.salt_one(t, z, i) == EventAction::Stop {
                action = EventAction::Stop;
            }
        }
        action
    }
}
