//! A ball bouncing on a sinusoidally vibrating table (exact model, not the high-bounce
//! approximation), written as an autonomous flow with the table phase as a state:
//!
//! ```text
//!     y' = v,   v' = -g,   theta' = w,          table  s = A sin(theta),
//!     impact  g(x) = y - A sin(theta) = 0 falling:   v+ = (1 + e) A w cos(theta) - e v-,
//!     R_x = [[1, 0, 0], [0, -e, -(1 + e) A w sin(theta)], [0, 0, 1]].
//! ```
//!
//! The phase is a state because the reset depends on it: with `t` as an explicit time,
//! the saltation matrix would need the term `-dR/dt grad(g)^T / g'`, which a reset
//! Jacobian with respect to the state cannot express.
//!
//! **Period-one orbit.** One impact per forcing period `T = 2 pi / w`, leaving the table
//! with `V = g T / 2` at the phase `theta0` with `A w cos(theta0) = g T (1 - e) / (2 (1 + e))`.
//! Implicit differentiation of the impact map `(t_k, v_k) -> (t_{k+1}, v_{k+1})`
//! (`s(t_k) + v_k tau - g tau^2 / 2 = s(t_{k+1})`, `tau = t_{k+1} - t_k`) at the orbit,
//! with `u = A w cos(theta0)` and `a = -A w^2 sin(theta0)`, gives
//!
//! ```text
//!     J = [[1, b], [(1 + e) a, (1 + e) a b - e + e g b]],     b = T / (V + u),
//!     det J = e (V - u) / (V + u),
//! ```
//!
//! whose eigenvalues `mu_1, mu_2` give the flow's exponents `ln |mu_i| / T`; the third
//! exponent (along the flow) is zero.

use std::f64::consts::PI;

use integrator::{Direction, EventAction, HybridSystem, TangentSystem};

/// The ball on a vibrating table, state `[y, v, theta]`.
///
/// There is no sticking mode: a chattering sequence that accumulates ends in the
/// integrator's Zeno error.
#[derive(Clone, Debug, PartialEq)]
pub struct TableBall {
    /// Gravitational acceleration `g`.
    pub gravity: f64,
    /// Coefficient of restitution `e` in `(0, 1]`.
    pub restitution: f64,
    /// Table amplitude `A`.
    pub amplitude: f64,
    /// Table angular frequency `w`.
    pub omega: f64,
    /// Impacts handled so far.
    pub impacts: usize,
}

/// The period-one orbit of a [`TableBall`] and its Floquet data.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodOneOrbit {
    /// Table phase at impact.
    pub theta0: f64,
    /// Ball velocity right after the impact, `g T / 2`.
    pub v_plus: f64,
    /// The state right after an impact, `[A sin(theta0), v_plus, theta0]`.
    pub state: [f64; 3],
    /// Period `T = 2 pi / w`.
    pub period: f64,
    /// The impact map's Jacobian, row-major.
    pub jacobian: [[f64; 2]; 2],
    /// Moduli of the two multipliers, largest first.
    pub multiplier_moduli: [f64; 2],
    /// Whether the multipliers are real.
    pub real_multipliers: bool,
    /// The two transverse exponents `ln |mu_i| / T`, largest first.
    pub exponents: [f64; 2],
}

impl TableBall {
    /// A ball on a table of amplitude `amplitude` and angular frequency `omega`.
    pub fn new(gravity: f64, restitution: f64, amplitude: f64, omega: f64) -> Self {
        TableBall {
            gravity,
            restitution,
            amplitude,
            omega,
            impacts: 0,
        }
    }

    /// The period-one orbit with impact phase `theta0 = +acos(..)` (`positive_phase`,
    /// table decelerating at impact) or `-acos(..)`, or `None` if the amplitude is too
    /// small for it to exist.
    pub fn period_one_orbit(&self, positive_phase: bool) -> Option<PeriodOneOrbit> {
        let (g, e, a_, w) = (self.gravity, self.restitution, self.amplitude, self.omega);
        let t = 2.0 * PI / w;
        let v = g * t / 2.0;
        let c = g * t * (1.0 - e) / (2.0 * (1.0 + e) * a_ * w);
        if c.is_nan() || c.abs() > 1.0 {
            return None;
        }
        let theta0 = if positive_phase { c.acos() } else { -c.acos() };
        let u = a_ * w * theta0.cos();
        let acc = -a_ * w * w * theta0.sin();
        let b = t / (v + u);
        let jac = [
            [1.0, b],
            [(1.0 + e) * acc, (1.0 + e) * acc * b - e + e * g * b],
        ];
        let tr = jac[0][0] + jac[1][1];
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let disc = tr * tr - 4.0 * det;
        let (moduli, real) = if disc >= 0.0 {
            let s = disc.sqrt();
            let (m1, m2) = ((0.5 * (tr + s)).abs(), (0.5 * (tr - s)).abs());
            ([m1.max(m2), m1.min(m2)], true)
        } else {
            let m = det.abs().sqrt();
            ([m, m], false)
        };
        Some(PeriodOneOrbit {
            theta0,
            v_plus: v,
            state: [a_ * theta0.sin(), v, theta0],
            period: t,
            jacobian: jac,
            multiplier_moduli: moduli,
            real_multipliers: real,
            exponents: [moduli[0].ln() / t, moduli[1].ln() / t],
        })
    }
}

impl HybridSystem for TableBall {
    fn dim(&self) -> usize {
        3
    }
    fn n_events(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.gravity;
        dx[2] = self.omega;
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = x[0] - self.amplitude * x[2].sin();
    }
    fn event_rates(&self, _t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        dg[0] = dx[0] - self.amplitude * x[2].cos() * dx[2];
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn on_events(&mut self, _t: f64, x: &mut [f64], _fired: &[usize]) -> EventAction {
        let e = self.restitution;
        x[1] = (1.0 + e) * self.amplitude * self.omega * x[2].cos() - e * x[1];
        self.impacts += 1;
        EventAction::Continue
    }
}

impl TangentSystem for TableBall {
    fn jvp(&self, _t: f64, _x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[1];
        out[1] = 0.0;
        out[2] = 0.0;
    }
    fn event_gradient(&self, _i: usize, _t: f64, x: &[f64], grad: &mut [f64]) {
        grad[0] = 1.0;
        grad[1] = 0.0;
        grad[2] = -self.amplitude * x[2].cos();
    }
    fn reset_jacobian(&self, _t: f64, x_minus: &[f64], _fired: &[usize], jac: &mut [f64]) -> bool {
        let e = self.restitution;
        jac.fill(0.0);
        jac[0] = 1.0;
        jac[4] = -e;
        jac[5] = -(1.0 + e) * self.amplitude * self.omega * x_minus[2].sin();
        jac[8] = 1.0;
        true
    }
}
