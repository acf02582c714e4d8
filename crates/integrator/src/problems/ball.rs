//! Bouncing ball with restitution, coming to rest.
//!
//! ```text
//!     h' = v,  v' = -g   (flying),      impact h = 0 falling:  v+ = -e v-,
//!     t_1 = sqrt(2 h0 / g),  v_1 = g t_1,  t_{k+1} = t_k + 2 e^k v_1 / g,
//!     t_inf = t_1 + 2 v_1 e / (g (1 - e)).
//! ```
//!
//! When the rebound speed `e |v-|` falls below `rest_speed` the ball switches to the
//! resting mode (`h = v = 0`, zero field, dormant event): without it the impacts
//! accumulate at `t_inf` (Zeno).

use crate::system::{Direction, EventAction, HybridSystem, TangentSystem};

/// Mode of the [`BouncingBall`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BallMode {
    /// In free flight (bouncing).
    Flying,
    /// At rest on the floor.
    Resting,
}

/// A ball dropped on a floor, state `[h, v]`.
#[derive(Clone, Debug, PartialEq)]
pub struct BouncingBall {
    /// Gravitational acceleration.
    pub gravity: f64,
    /// Coefficient of restitution `e` in `[0, 1)`.
    pub restitution: f64,
    /// Rebound speed below which the ball comes to rest (0: never).
    pub rest_speed: f64,
    /// Current mode.
    pub mode: BallMode,
    /// Impacts handled so far.
    pub impacts: usize,
}

impl BouncingBall {
    /// A flying ball.
    pub fn new(gravity: f64, restitution: f64, rest_speed: f64) -> Self {
        BouncingBall {
            gravity,
            restitution,
            rest_speed,
            mode: BallMode::Flying,
            impacts: 0,
        }
    }

    /// First impact time and speed when dropped from `h0` at rest at `t = 0`.
    fn first_impact(&self, h0: f64) -> (f64, f64) {
        let t1 = (2.0 * h0 / self.gravity).sqrt();
        (t1, self.gravity * t1)
    }

    /// The first `n` impact times when dropped from height `h0` at rest at `t = 0`.
    pub fn impact_times(&self, h0: f64, n: usize) -> Vec<f64> {
        let (mut t, v1) = self.first_impact(h0);
        let mut v = v1;
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push(t);
            v *= self.restitution;
            t += 2.0 * v / self.gravity;
        }
        out
    }

    /// Accumulation time of the impacts, `t_inf = t1 + 2 v1 e / (g (1 - e))`.
    pub fn accumulation_time(&self, h0: f64) -> f64 {
        let (t1, v1) = self.first_impact(h0);
        let e = self.restitution;
        t1 + 2.0 * v1 * e / (self.gravity * (1.0 - e))
    }
}

impl HybridSystem for BouncingBall {
    fn dim(&self) -> usize {
        2
    }
    fn n_events(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        match self.mode {
            BallMode::Flying => {
                dx[0] = x[1];
                dx[1] = -self.gravity;
            }
            BallMode::Resting => dx.fill(0.0),
        }
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = match self.mode {
            BallMode::Flying => x[0],
            BallMode::Resting => 1.0,
        };
    }
    fn event_rates(&self, _t: f64, _x: &[f64], dx: &[f64], dg: &mut [f64]) {
        dg[0] = match self.mode {
            BallMode::Flying => dx[0],
            BallMode::Resting => 0.0,
        };
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn on_events(&mut self, _t: f64, x: &mut [f64], _fired: &[usize]) -> EventAction {
        self.impacts += 1;
        let rebound = -self.restitution * x[1];
        if rebound.abs() < self.rest_speed {
            self.mode = BallMode::Resting;
            x[0] = 0.0;
            x[1] = 0.0;
        } else {
            x[1] = rebound;
        }
        EventAction::Continue
    }
}

impl TangentSystem for BouncingBall {
    fn jvp(&self, _t: f64, _x: &[f64], v: &[f64], out: &mut [f64]) {
        match self.mode {
            BallMode::Flying => {
                out[0] = v[1];
                out[1] = 0.0;
            }
            BallMode::Resting => out.fill(0.0),
        }
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad[0] = 1.0;
        grad[1] = 0.0;
    }
    fn reset_jacobian(&self, _t: f64, _x_minus: &[f64], _fired: &[usize], jac: &mut [f64]) -> bool {
        jac.fill(0.0);
        if self.mode == BallMode::Flying {
            jac[0] = 1.0;
            jac[3] = -self.restitution;
        }
        true
    }
}
