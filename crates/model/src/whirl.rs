//! The steady synchronous whirl in closed form, and where it grazes the bearing.
//!
//! Without contact and at constant speed `phi' = s` the disk centre whirls on a circle
//! (MODEL.md §5, "Free whirl"),
//!
//! ```text
//!     z = u + i v = s^2 e^{i phi} / (1 - s^2 + 2 i zeta s),
//!     radius a = s^2 / sqrt(D),   D = (1 - s^2)^2 + (2 zeta s)^2,
//! ```
//!
//! and the rotation equation balances when the drive torque equals the whirl's drag
//!
//! ```text
//!     D(s) = -k Im((z + 2 zeta z') e^{-i phi}) = 2 zeta k s^5 / D      (unit m Rg^2 omega^2),
//! ```
//!
//! that is, at the torque ratio `r = cq_hat s^2 + D(s)/Ta` for the quadratic drag drive
//! and `r = b s + D(s)/Ta` for the linear motor curve. The whirl grazes the bearing when
//! its radius reaches the clearance of the nearest obstacle ([`clearance`]): the pins'
//! `g = R0 - lp` (the tips sit at `rho + g` from the axis, the disk of radius `rho` touches
//! one when `|B| = g`), or the ring's `R0` without pins; `a = g` is
//!
//! ```text
//!     (a^2 - 1) S^2 - 2 a^2 (1 - 2 zeta^2) S + a^2 = 0,   S = s^2,
//! ```
//!
//! whose larger root is the supercritical whirl's.

use thiserror::Error;

use crate::params::{BearingKind, DriveKind, Params};
use crate::state::ROTOR_DIM;

/// Why there is no grazing whirl.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum WhirlError {
    /// The bearing has no contact to graze (`bearing = "none"`).
    #[error("bearing \"none\": the whirl has nothing to graze")]
    NoObstacle,
    /// The clearance is at most the unbalance: the supercritical whirl (radius above 1)
    /// never reaches it.
    #[error("clearance {clearance} <= 1: no supercritical whirl reaches it")]
    TooClose {
        /// The clearance of the nearest obstacle (unit `eps`).
        clearance: f64,
    },
    /// No whirl of that radius at this damping.
    #[error("no whirl of radius {radius} (damping ratio {zeta})")]
    NoRoot {
        /// The radius asked for.
        radius: f64,
        /// The damping ratio.
        zeta: f64,
    },
}

/// The drag torque of the steady whirl at speed `eta` (unit `m Rg^2 omega^2`),
/// `D(eta) = 2 zeta k eta^5 / ((1 - eta^2)^2 + 4 zeta^2 eta^2)`, `k = kappa^2`.
pub fn steady_drag(kappa: f64, zeta: f64, eta: f64) -> f64 {
    let e2 = eta * eta;
    2.0 * zeta * kappa * kappa * e2 * e2 * eta / ((1.0 - e2).powi(2) + 4.0 * zeta * zeta * e2)
}

/// The whirl's radius at speed `s`, `s^2 / sqrt((1 - s^2)^2 + (2 zeta s)^2)`.
pub fn whirl_radius(zeta: f64, s: f64) -> f64 {
    let d = (1.0 - s * s).powi(2) + (2.0 * zeta * s).powi(2);
    s * s / d.sqrt()
}

/// The circular whirl at speed `s`: its state on the section `phi = 0`,
/// `(u, u', v, v', 0, s)`, and the torque ratio `T/Ta` that sustains it with the
/// parameters' drive law.
pub fn whirl(p: &Params, s: f64) -> ([f64; ROTOR_DIM], f64) {
    let z = p.zeta;
    let d = (1.0 - s * s).powi(2) + (2.0 * z * s).powi(2);
    let (ac, as_) = (s * s * (1.0 - s * s) / d, 2.0 * z * s.powi(3) / d);
    let drag = 2.0 * p.k() * z * s.powi(5) / (d * p.ta());
    let r = match p.drive {
        DriveKind::QuadraticDrag => p.cq_hat * s * s + drag,
        DriveKind::Linear => p.motor_slope * s + drag,
    };
    ([ac, s * as_, -as_, s * ac, 0.0, s], r)
}

/// The clearance of the nearest obstacle to the disk centre (unit `eps`): the pins'
/// `R0 - lp` when there are pins, else the ring's (or the turning race's) `R0`; `None`
/// without a bearing.
pub fn clearance(p: &Params) -> Option<f64> {
    match p.bearing_kind() {
        BearingKind::Pins if !p.pin_angle_list().is_empty() => Some(p.pin_gap()),
        BearingKind::Free => None,
        _ => p.ring.then_some(p.r0),
    }
}

/// Where the supercritical whirl grazes the nearest obstacle ([`clearance`]): its speed
/// and torque ratio `(s, T/Ta)`.
pub fn whirl_grazing(p: &Params) -> Result<(f64, f64), WhirlError> {
    let a = clearance(p).ok_or(WhirlError::NoObstacle)?;
    if a <= 1.0 {
        return Err(WhirlError::TooClose { clearance: a });
    }
    let z = p.zeta;
    let (qa, qb, qc) = (a * a - 1.0, -2.0 * a * a * (1.0 - 2.0 * z * z), a * a);
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return Err(WhirlError::NoRoot { radius: a, zeta: z });
    }
    let s2 = (-qb + disc.sqrt()) / (2.0 * qa);
    let s = s2.sqrt();
    Ok((s, whirl(p, s).1))
}

/// The supercritical whirl sustained by `T/Ta = r` when it clears the bearing: its
/// section state (by bisection on the speed of [`whirl`] above the critical speed), or
/// `None` (no such speed up to 1000, or the whirl touches the nearest obstacle).
pub fn whirl_at(p: &Params, r: f64) -> Option<[f64; ROTOR_DIM]> {
    if !r.is_finite() {
        return None;
    }
    let (mut a, mut b) = (1.0 + 1e-9, 1.0);
    while whirl(p, b).1 < r {
        b *= 2.0;
        if b > 1e3 {
            return None;
        }
    }
    if whirl(p, a).1 > r {
        return None;
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if whirl(p, m).1 < r {
            a = m;
        } else {
            b = m;
        }
    }
    let (x, _) = whirl(p, 0.5 * (a + b));
    let limit = clearance(p).unwrap_or(f64::INFINITY);
    (x[0].hypot(x[2]) < limit).then_some(x)
}

/// The saddle-node of the damped steady whirl: the largest drag torque near resonance.
/// Below it the rotor has a steady state at resonance (a capture); above it there is none,
/// and the rotor passes after a delay that diverges at the saddle-node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SaddleNode {
    /// `T_sn = max D(eta)` near `eta = 1`.
    pub torque: f64,
    /// The speed of the maximum.
    pub speed: f64,
    /// `|D''(eta)|` at the maximum.
    pub curvature: f64,
}

/// The saddle-node torque of `(kappa, zeta)` ([`steady_drag`]'s maximum on
/// `[0.5, 1.5]`; `None` without damping: no bound).
pub fn saddle_node(kappa: f64, zeta: f64) -> Option<SaddleNode> {
    if zeta.is_nan() || zeta <= 0.0 {
        return None;
    }
    let d = |e: f64| steady_drag(kappa, zeta, e);
    // Coarse scan of [0.5, 1.5] (the peak sits at 1 + O(zeta^2), width zeta), then golden
    // section around the best sample.
    let n = 20_000;
    let h = 1.0 / n as f64;
    let best = (0..=n)
        .map(|i| 0.5 + i as f64 * h)
        .fold((1.0, f64::NEG_INFINITY), |acc, e| {
            let v = d(e);
            if v > acc.1 { (e, v) } else { acc }
        })
        .0;
    let (mut a, mut b) = (best - h, best + h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-13 {
        let (c1, c2) = (b - g * (b - a), a + g * (b - a));
        if d(c1) > d(c2) {
            b = c2;
        } else {
            a = c1;
        }
    }
    let speed = 0.5 * (a + b);
    let torque = d(speed);
    let dh = 1e-3 * zeta;
    let curvature = ((d(speed + dh) - 2.0 * torque + d(speed - dh)) / (dh * dh)).abs();
    Some(SaddleNode {
        torque,
        speed,
        curvature,
    })
}
