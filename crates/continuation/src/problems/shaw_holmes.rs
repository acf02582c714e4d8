//! The harmonically forced linear oscillator with a rigid stop (Shaw & Holmes, 1983):
//!
//! ```text
//!     x'' + 2 zeta x' + x = cos(theta),   theta' = omega,   x <= d,
//!     at x = d (rising):  v+ = -e v-.
//! ```
//!
//! State `(x, v, theta)`. Period-one single-impact orbits in closed form: with the
//! particular solution `p(t)`, the free flow `E(s)` of `y'' + 2 zeta y' + y = 0` and
//! `T = 2 pi / omega`, the impact at `t0` with velocity `v` repeats when
//! `(d, v) - p(t0) = E(T) ((d, -e v) - p(t0))`: eliminating `v` gives
//! `(d - x_p(t0)) K1 = v_p(t0) K2`, `K1 = (E11 - 1)(1 + e E22) - e E12 E21`,
//! `K2 = (1 + e) E12`, so `cos(alpha + beta) = d K1 / (R sqrt(K1^2 + omega^2 K2^2))`,
//! then `v = ((E11 - 1)(d - x_p) - E12 v_p) / (e E12)`. Stability: the Jacobian of the
//! impact map `(t0, v0) -> (t1, v1)` by the implicit function theorem.

use std::f64::consts::PI;

use integrator::{Direction, EventAction, HybridSystem, TangentSystem};

use crate::continuation::Family;
use crate::section::Section;

/// The impact oscillator.
#[derive(Clone, Debug, PartialEq)]
pub struct ShawHolmes {
    /// Damping ratio `zeta` (`< 1`).
    pub zeta: f64,
    /// Forcing frequency `omega`.
    pub omega: f64,
    /// Restitution coefficient `e`.
    pub restitution: f64,
    /// Stop position `d`.
    pub d: f64,
}

/// A period-one single-impact orbit from the closed form.
#[derive(Clone, Debug, PartialEq)]
pub struct ShawHolmesOrbit {
    /// Forcing phase of the impact, in `[0, 2 pi)`.
    pub phase: f64,
    /// Impact (pre-impact) velocity.
    pub velocity: f64,
    /// State `(x, v, theta)` at phase `theta = 0` (post-impact flow).
    pub state_at_zero_phase: [f64; 3],
    /// Impact-map Jacobian, `[[dt1/dt0, dt1/dv0], [dv1/dt0, dv1/dv0]]`.
    pub jacobian: [[f64; 2]; 2],
    /// Multipliers `(re, im)`, decreasing modulus.
    pub multipliers: [(f64, f64); 2],
}

impl ShawHolmes {
    /// A new oscillator.
    pub fn new(zeta: f64, omega: f64, restitution: f64, d: f64) -> Self {
        ShawHolmes {
            zeta,
            omega,
            restitution,
            d,
        }
    }

    fn flow(&self, s: f64) -> [[f64; 2]; 2] {
        let z = self.zeta;
        let wd = (1.0 - z * z).sqrt();
        let (sn, c) = (wd * s).sin_cos();
        let ex = (-z * s).exp();
        [
            [ex * (c + z / wd * sn), ex * sn / wd],
            [-ex * sn / wd, ex * (c - z / wd * sn)],
        ]
    }

    fn particular(&self) -> (f64, f64) {
        let w = self.omega;
        let den = (1.0 - w * w).powi(2) + (2.0 * self.zeta * w).powi(2);
        ((1.0 - w * w) / den, 2.0 * self.zeta * w / den)
    }

    /// `(x_p, v_p, a_p)` of the particular solution at time `t`.
    fn p(&self, t: f64) -> [f64; 3] {
        let (a, b) = self.particular();
        let w = self.omega;
        let (s, c) = (w * t).sin_cos();
        let x = a * c + b * s;
        [x, w * (-a * s + b * c), -w * w * x]
    }

    /// The grazing frequency: the non-impacting amplitude `1/sqrt(D(omega))` equals `d`
    /// (`d > 0`; the larger root in `omega^2`), or `None`.
    pub fn grazing_omega(zeta: f64, d: f64) -> Option<f64> {
        // s^2 + (4 zeta^2 - 2) s + 1 - 1/d^2 = 0, s = omega^2.
        let b = 4.0 * zeta * zeta - 2.0;
        let c = 1.0 - 1.0 / (d * d);
        let disc = b * b - 4.0 * c;
        if disc < 0.0 {
            return None;
        }
        let s = (-b + disc.sqrt()) / 2.0;
        (s > 0.0).then(|| s.sqrt())
    }

    /// The stroboscopic section: forcing phase `theta = 0 mod 2 pi` (state index 2).
    pub fn section() -> Section {
        Section::Angle {
            index: 2,
            phase: 0.0,
            direction: Direction::Rising,
        }
    }

    /// The free-flight (non-impacting) period-one orbit, the particular solution
    /// `x = a cos(theta) + b sin(theta)`: its state at phase 0 and its least gap to the
    /// stop, `d - sqrt(a^2 + b^2)` (negative: the orbit is virtual, it would cross the stop).
    pub fn free_flight(&self) -> ([f64; 3], f64) {
        let (a, b) = self.particular();
        ([a, self.omega * b, 0.0], self.d - a.hypot(b))
    }

    /// `d K1 / (R sqrt(K1^2 + omega^2 K2^2))`: the closed form's cosine (orbits exist
    /// where it lies in `[-1, 1]`; its modulus reaches 1 at the fold).
    pub fn existence_cosine(&self) -> f64 {
        let (k1, k2, r, _) = self.constants();
        self.d * k1 / (r * k1.hypot(self.omega * k2))
    }

    fn constants(&self) -> (f64, f64, f64, f64) {
        let e = self.restitution;
        let m = self.flow(2.0 * PI / self.omega);
        let k1 = (m[0][0] - 1.0) * (1.0 + e * m[1][1]) - e * m[0][1] * m[1][0];
        let k2 = m[0][1] * (1.0 + e);
        let (a, b) = self.particular();
        (k1, k2, a.hypot(b), b.atan2(a))
    }

    /// The two period-one orbits of the closed form (`sign = +1` or `-1` picks the
    /// branch of the arccosine); `None` where they do not exist. Admissibility (positive
    /// velocity, no crossing of `x = d` in flight) is not checked.
    pub fn period_one(&self, sign: f64) -> Option<ShawHolmesOrbit> {
        let (w, z, e, d) = (self.omega, self.zeta, self.restitution, self.d);
        let period = 2.0 * PI / w;
        let m = self.flow(period);
        let (k1, k2, _r, psi) = self.constants();
        let c = self.existence_cosine();
        if c.is_nan() || c.abs() > 1.0 {
            return None;
        }
        let beta = (w * k2).atan2(k1);
        let phase = (sign * c.acos() - beta + psi).rem_euclid(2.0 * PI);
        let t0 = phase / w;
        let p0 = self.p(t0);
        let v = ((m[0][0] - 1.0) * (d - p0[0]) - m[0][1] * p0[1]) / (e * m[0][1]);
        // Impact-map Jacobian.
        let y0 = [d - p0[0], -e * v - p0[1]];
        let ey = [
            m[0][0] * y0[0] + m[0][1] * y0[1],
            m[1][0] * y0[0] + m[1][1] * y0[1],
        ];
        // M E y0, M = [[0, 1], [-1, -2 zeta]]
        let mey = [ey[1], -ey[0] - 2.0 * z * ey[1]];
        let ep = [
            m[0][0] * p0[1] + m[0][1] * p0[2],
            m[1][0] * p0[1] + m[1][1] * p0[2],
        ];
        let dz_dt0 = [-mey[0] - ep[0], -mey[1] - ep[1]];
        let dz_dv0 = [-e * m[0][1], -e * m[1][1]];
        let t1 = t0 + period;
        let p1 = self.p(t1);
        let z1 = [p1[0] + ey[0], p1[1] + ey[1]];
        let a1 = (w * t1).cos() - 2.0 * z * z1[1] - z1[0];
        let dt1_dt0 = -dz_dt0[0] / z1[1];
        let dt1_dv0 = -dz_dv0[0] / z1[1];
        let jac = [
            [dt1_dt0, dt1_dv0],
            [dz_dt0[1] + a1 * dt1_dt0, dz_dv0[1] + a1 * dt1_dv0],
        ];
        let tr = jac[0][0] + jac[1][1];
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let disc = tr * tr - 4.0 * det;
        let multipliers = if disc >= 0.0 {
            let s = disc.sqrt();
            let (l1, l2) = (0.5 * (tr + s), 0.5 * (tr - s));
            if l1.abs() >= l2.abs() {
                [(l1, 0.0), (l2, 0.0)]
            } else {
                [(l2, 0.0), (l1, 0.0)]
            }
        } else {
            let im = 0.5 * (-disc).sqrt();
            [(0.5 * tr, im), (0.5 * tr, -im)]
        };
        // State at phase 0 (time 0 mod T): flow from the impact (t0, post-impact) over
        // T - t0.
        let s = period - t0;
        let es = self.flow(s);
        let pz = self.p(period);
        let xz = pz[0] + es[0][0] * y0[0] + es[0][1] * y0[1];
        let vz = pz[1] + es[1][0] * y0[0] + es[1][1] * y0[1];
        Some(ShawHolmesOrbit {
            phase,
            velocity: v,
            state_at_zero_phase: [xz, vz, 0.0],
            jacobian: jac,
            multipliers,
        })
    }
}

impl HybridSystem for ShawHolmes {
    fn dim(&self) -> usize {
        3
    }
    fn n_events(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = x[2].cos() - 2.0 * self.zeta * x[1] - x[0];
        dx[2] = self.omega;
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = x[0] - self.d;
    }
    fn event_rates(&self, _t: f64, _x: &[f64], dx: &[f64], dg: &mut [f64]) {
        dg[0] = dx[0];
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Rising
    }
    fn on_events(&mut self, _t: f64, x: &mut [f64], _fired: &[usize]) -> EventAction {
        x[1] *= -self.restitution;
        EventAction::Continue
    }
}

impl TangentSystem for ShawHolmes {
    fn jvp(&self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[1];
        out[1] = -x[2].sin() * v[2] - 2.0 * self.zeta * v[1] - v[0];
        out[2] = 0.0;
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
        grad[0] = 1.0;
    }
    fn reset_jacobian(&self, _t: f64, _x: &[f64], _fired: &[usize], jac: &mut [f64]) -> bool {
        jac.fill(0.0);
        jac[0] = 1.0;
        jac[4] = -self.restitution;
        jac[8] = 1.0;
        true
    }
}

/// The oscillator as a family in the forcing frequency `omega`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InOmega {
    /// Damping ratio.
    pub zeta: f64,
    /// Restitution coefficient.
    pub restitution: f64,
    /// Stop position.
    pub d: f64,
}

impl Family for InOmega {
    type System = ShawHolmes;
    fn build(&self, p: f64) -> ShawHolmes {
        ShawHolmes::new(self.zeta, p, self.restitution, self.d)
    }
}
