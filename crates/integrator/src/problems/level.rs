//! Event functions with two roots inside one step, and tangencies.
//!
//! ```text
//!     ParabolaLevel:  x' = 1,             g = a^2 - (x - c)^2,   roots x = c -+ a,
//!     CubicLevel:     x' = 1,             g = (x - r1)(x - r2)(x - r3),
//!     SineLevel:      s' = c,  c' = -s,   g = s - level,         roots asin(level) + 2 pi k,
//!                                                                pi - asin(level) + 2 pi k.
//! ```
//!
//! With `x' = 1` the solution is exact for every stepper and steps grow as long as
//! `h_max` allows, so both roots of the parabola lie far inside one step: the sign test
//! at the step ends sees `g < 0` twice and misses them. `SineLevel` with
//! `level = 1 - d` touches the level for a time `~ 2 sqrt(2 d)` around each maximum.

use super::OneEvent;

/// `x' = 1` and the event `half_width^2 - (x - center)^2 = 0` (either direction).
#[derive(Clone, Debug, PartialEq)]
pub struct ParabolaLevel {
    /// Centre `c` of the interval where `g > 0`.
    pub center: f64,
    /// Half-width `a` of that interval.
    pub half_width: f64,
    /// Events handled so far.
    pub crossings: usize,
}

impl ParabolaLevel {
    /// The parabola with roots `center -+ half_width`.
    pub fn new(center: f64, half_width: f64) -> Self {
        ParabolaLevel {
            center,
            half_width,
            crossings: 0,
        }
    }
}

impl OneEvent for ParabolaLevel {
    fn g(&self, x: &[f64]) -> f64 {
        let d = x[0] - self.center;
        self.half_width * self.half_width - d * d
    }
    fn g_rate(&self, x: &[f64], dx: &[f64]) -> f64 {
        -2.0 * (x[0] - self.center) * dx[0]
    }
}

/// `(s, c)' = (c, -s)` (so `s = sin t` from `[0, 1]`) and the event `s = level`.
#[derive(Clone, Debug, PartialEq)]
pub struct SineLevel {
    /// The level.
    pub level: f64,
    /// Events handled so far.
    pub crossings: usize,
}

impl SineLevel {
    /// A sine and the level `level`.
    pub fn new(level: f64) -> Self {
        SineLevel {
            level,
            crossings: 0,
        }
    }

    /// The first `n` crossing times `t > 0` of `sin t = level` (`|level| < 1`).
    pub fn crossing_times(&self, n: usize) -> Vec<f64> {
        use std::f64::consts::PI;
        let a = self.level.asin();
        let mut out = Vec::with_capacity(n + 2);
        let mut k = 0.0;
        while out.len() < n {
            for t in [a + 2.0 * PI * k, PI - a + 2.0 * PI * k] {
                if t > 0.0 {
                    out.push(t);
                }
            }
            k += 1.0;
        }
        out.truncate(n);
        out
    }
}

impl OneEvent for SineLevel {
    fn field(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
    }
    fn g(&self, x: &[f64]) -> f64 {
        x[0] - self.level
    }
    fn g_rate(&self, _x: &[f64], dx: &[f64]) -> f64 {
        dx[0]
    }
}

/// `x' = 1` and the event `(x - r1)(x - r2)(x - r3) = 0` (either direction): three roots
/// in one step, of which a sign test at the step ends sees one change and a root finder
/// on the whole step may converge to any.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicLevel {
    /// The three roots.
    pub roots: [f64; 3],
    /// Events handled so far.
    pub crossings: usize,
}

impl CubicLevel {
    /// The cubic with the given roots.
    pub fn new(roots: [f64; 3]) -> Self {
        CubicLevel {
            roots,
            crossings: 0,
        }
    }
}

impl OneEvent for CubicLevel {
    fn g(&self, x: &[f64]) -> f64 {
        let [a, b, c] = self.roots;
        (x[0] - a) * (x[0] - b) * (x[0] - c)
    }
    fn g_rate(&self, x: &[f64], dx: &[f64]) -> f64 {
        let [a, b, c] = self.roots;
        let (p, q, r) = (x[0] - a, x[0] - b, x[0] - c);
        (q * r + p * r + p * q) * dx[0]
    }
}

one_event_system!(ParabolaLevel: 1, SineLevel: 2, CubicLevel: 1);
