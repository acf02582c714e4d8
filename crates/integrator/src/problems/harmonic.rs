//! Harmonic oscillator crossing a level.
//!
//! ```text
//!     x' = v,  v' = -w^2 x,      g(x) = x - level  (either direction),
//!     x(t) = A cos(w t - p),     A = sqrt(x0^2 + (v0/w)^2),  p = atan2(v0/w, x0).
//! ```

use super::OneEvent;
use crate::system::TangentSystem;
use std::f64::consts::PI;

/// `x'' = -omega^2 x` with the event `x = level`, counting its crossings.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicLevel {
    /// Angular frequency.
    pub omega: f64,
    /// The level whose crossings are events.
    pub level: f64,
    /// Number of crossings handled so far.
    pub crossings: usize,
}

impl HarmonicLevel {
    /// An oscillator of angular frequency `omega` and the level `level`.
    pub fn new(omega: f64, level: f64) -> Self {
        HarmonicLevel {
            omega,
            level,
            crossings: 0,
        }
    }

    /// Exact state `[x, v]` at time `t` from `[x0, v0]` at time 0.
    pub fn exact(&self, t: f64, x0: [f64; 2]) -> [f64; 2] {
        let w = self.omega;
        let (s, c) = (w * t).sin_cos();
        [x0[0] * c + x0[1] / w * s, -x0[0] * w * s + x0[1] * c]
    }

    /// The first `n` crossing times `t > 0` of the level, from `[x0, v0]` at time 0.
    pub fn crossing_times(&self, x0: [f64; 2], n: usize) -> Vec<f64> {
        let w = self.omega;
        let amp = (x0[0] * x0[0] + (x0[1] / w).powi(2)).sqrt();
        let p = (x0[1] / w).atan2(x0[0]);
        if self.level.abs() >= amp {
            return Vec::new();
        }
        let q = (self.level / amp).acos();
        let mut times = Vec::with_capacity(n + 2);
        let mut k = 0.0;
        while times.len() < n + 2 {
            for phase in [p + q + 2.0 * PI * (k - 1.0), p - q + 2.0 * PI * k] {
                let t = phase / w;
                if t > 0.0 {
                    times.push(t);
                }
            }
            k += 1.0;
        }
        times.sort_by(f64::total_cmp);
        times.truncate(n);
        times
    }
}

impl OneEvent for HarmonicLevel {
    fn field(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
    }
    fn g(&self, x: &[f64]) -> f64 {
        x[0] - self.level
    }
    fn g_rate(&self, _x: &[f64], dx: &[f64]) -> f64 {
        dx[0]
    }
}

one_event_system!(HarmonicLevel: 2);

impl TangentSystem for HarmonicLevel {
    fn jvp(&self, _t: f64, _x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[1];
        out[1] = -self.omega * self.omega * v[0];
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad[0] = 1.0;
        grad[1] = 0.0;
    }
}
