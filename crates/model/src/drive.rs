//! Drive laws: the torque of a motor without speed control (a non-ideal drive).
//!
//! ```text
//!     quadratic drag (baseline):   T(phi') = r Ta - cq phi'|phi'|,   cq = cq_hat Ta
//!     linear motor curve:          T(phi') = Ta (r - b phi')
//! ```
//!
//! in the torque unit `m Rg^2 omega^2`. A new law is one type implementing [`DriveLaw`].

use crate::params::{DriveKind, Params};
use crate::real::Real;

/// A drive torque as a function of the rotor speed `phi'`.
pub trait DriveLaw: Clone + std::fmt::Debug + Send + Sync {
    /// The torque at speed `dphi` (unit `m Rg^2 omega^2`).
    fn torque<R: Real>(&self, dphi: R) -> R;
}

/// `T = t0 - cq phi'|phi'|`: constant torque with the paper's small quadratic drag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticDrag {
    /// Constant torque `T0 = r Ta`.
    pub t0: f64,
    /// Drag coefficient `cq = cq_hat Ta`.
    pub cq: f64,
}

impl DriveLaw for QuadraticDrag {
    #[inline]
    fn torque<R: Real>(&self, dphi: R) -> R {
        -(dphi * dphi.abs() * self.cq) + self.t0
    }
}

/// `T = a - b phi'`: the torque-speed curve of a DC motor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearMotor {
    /// Stall torque `a`.
    pub a: f64,
    /// Slope `b`.
    pub b: f64,
}

impl DriveLaw for LinearMotor {
    #[inline]
    fn torque<R: Real>(&self, dphi: R) -> R {
        -(dphi * self.b) + self.a
    }
}

/// The drive laws a parameters file can select (key `drive`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// See [`QuadraticDrag`].
    Quadratic(QuadraticDrag),
    /// See [`LinearMotor`].
    Linear(LinearMotor),
}

impl Drive {
    /// The drive law of a parameter set.
    pub fn from_params(p: &Params) -> Self {
        let ta = p.ta();
        match p.drive {
            DriveKind::QuadraticDrag => Drive::Quadratic(QuadraticDrag {
                t0: p.torque_ratio * ta,
                cq: p.cq_hat * ta,
            }),
            DriveKind::Linear => Drive::Linear(LinearMotor {
                a: p.torque_ratio * ta,
                b: p.motor_slope * ta,
            }),
        }
    }
}

impl DriveLaw for Drive {
    #[inline]
    fn torque<R: Real>(&self, dphi: R) -> R {
        match self {
            Drive::Quadratic(d) => d.torque(dphi),
            Drive::Linear(d) => d.torque(dphi),
        }
    }
}
