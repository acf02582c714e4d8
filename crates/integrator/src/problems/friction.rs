//! Friction oscillator: a vector field that jumps across the switching surface `v = 0`.
//!
//! ```text
//!     x' = v,   v' = -x - mu_f0 s,      s = sgn(v) held as the mode,   g = v,
//! ```
//!
//! At `v = 0` the mode flips (`s -> -s`) when the spring can overcome static friction,
//! `|x| > mu_f0`; otherwise the mass sticks for good (no forcing). The state is not
//! reset, but `f` jumps by `(0, 2 mu_f0 s)`, so the saltation matrix is
//! `S = I + (f+ - f-) e_v^T / v'-`.

use crate::system::{EventAction, HybridSystem, TangentSystem};

/// Mode of the [`FrictionOscillator`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionMode {
    /// Slipping with `sgn(v) = sign` (`+1` or `-1`).
    Slip(f64),
    /// Stuck at `v = 0`.
    Stick,
}

/// `x'' + x = -mu_f0 sgn(x')`, state `[x, v]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionOscillator {
    /// Friction force amplitude `mu F0` (per unit mass).
    pub mu_f0: f64,
    /// Current mode.
    pub mode: FrictionMode,
    /// Slip reversals so far.
    pub reversals: usize,
}

impl FrictionOscillator {
    /// An oscillator slipping in the direction of the initial velocity `v0`.
    pub fn new(mu_f0: f64, v0: f64) -> Self {
        let s = if v0 >= 0.0 { 1.0 } else { -1.0 };
        FrictionOscillator {
            mu_f0,
            mode: FrictionMode::Slip(s),
            reversals: 0,
        }
    }
}

impl HybridSystem for FrictionOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn n_events(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        match self.mode {
            FrictionMode::Slip(s) => {
                dx[0] = x[1];
                dx[1] = -x[0] - self.mu_f0 * s;
            }
            FrictionMode::Stick => dx.fill(0.0),
        }
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = match self.mode {
            FrictionMode::Slip(_) => x[1],
            FrictionMode::Stick => 1.0,
        };
    }
    fn event_rates(&self, _t: f64, _x: &[f64], dx: &[f64], dg: &mut [f64]) {
        dg[0] = match self.mode {
            FrictionMode::Slip(_) => dx[1],
            FrictionMode::Stick => 0.0,
        };
    }
    fn on_events(&mut self, _t: f64, x: &mut [f64], _fired: &[usize]) -> EventAction {
        if let FrictionMode::Slip(s) = self.mode {
            if x[0].abs() > self.mu_f0 {
                self.mode = FrictionMode::Slip(-s);
                self.reversals += 1;
            } else {
                self.mode = FrictionMode::Stick;
                x[1] = 0.0;
            }
        }
        EventAction::Continue
    }
}

impl TangentSystem for FrictionOscillator {
    fn jvp(&self, _t: f64, _x: &[f64], v: &[f64], out: &mut [f64]) {
        match self.mode {
            FrictionMode::Slip(_) => {
                out[0] = v[1];
                out[1] = -v[0];
            }
            FrictionMode::Stick => out.fill(0.0),
        }
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad[0] = 0.0;
        grad[1] = 1.0;
    }
}
