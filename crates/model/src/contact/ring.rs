//! The ring: the bearing wall, a circle of radius `rho + R0` about the origin.
//!
//! ```text
//!     h_w = R0 - |B|,   n_w = B/|B|,   t_w = (-n_wy, n_wx),
//!     vt_w = B'.t_w + phi' rho,   lever = rho,   delta_w' = n_w . B'
//! ```
//!
//! The contact point is `B + rho n_w`. Events use the smooth equivalent gap
//! `(R0^2 - |B|^2) / (2 R0)`, which has the sign and zero set of `h_w` and no kink at
//! `B = 0`. The ring alone is the "pins removed" bearing of the paper's Fig. 9.

use super::{ContactLaw, Kinematics, Surface};
use crate::params::Params;
use crate::real::Real;
use crate::state::{DPHI, DU, DV, U, V};

/// The bearing ring; `present = false` makes it a law with no contact point.
#[derive(Clone, Debug, PartialEq)]
pub struct Ring {
    /// Whether the ring is there.
    pub present: bool,
    /// Radial clearance `R0` from the disk rim to the ring.
    pub clearance: f64,
    /// Disk radius `rho`.
    pub rho: f64,
    /// Stiffness and friction of the ring.
    pub surface: Surface,
}

impl Ring {
    /// The ring of a parameter set.
    pub fn from_params(p: &Params) -> Self {
        Ring {
            present: p.ring,
            clearance: p.r0,
            rho: p.disk_radius(),
            surface: Surface {
                stiffness: p.ring_stiffness(),
                friction: p.ring_friction(),
            },
        }
    }
}

impl ContactLaw for Ring {
    fn n_contacts(&self) -> usize {
        usize::from(self.present)
    }
    fn id(&self, _j: usize) -> i64 {
        -1
    }
    fn surface(&self, _j: usize) -> Surface {
        self.surface
    }
    #[inline]
    fn kinematics<R: Real>(&self, _j: usize, x: &[R]) -> Kinematics<R> {
        let r2 = x[U] * x[U] + x[V] * x[V];
        // The normal is undefined at the centre, where the ring is R0 away; any unit
        // vector will do there.
        let (r, n) = if r2.value() > 0.0 {
            let r = r2.sqrt();
            (r, [x[U] / r, x[V] / r])
        } else {
            (R::zero(), [R::cst(1.0), R::zero()])
        };
        let t = [-n[1], n[0]];
        Kinematics {
            gap: -r + self.clearance,
            normal: n,
            tangent: t,
            lever: R::cst(self.rho),
            slip: x[DU] * t[0] + x[DV] * t[1] + x[DPHI] * self.rho,
            penetration_rate: n[0] * x[DU] + n[1] * x[DV],
        }
    }
    #[inline]
    fn event_gap<R: Real>(&self, _j: usize, x: &[R]) -> R {
        (-(x[U] * x[U] + x[V] * x[V]) + self.clearance * self.clearance) / (2.0 * self.clearance)
    }
    fn contact_point(&self, _j: usize, x: &[f64]) -> [f64; 2] {
        let r = x[U].hypot(x[V]);
        if r > 0.0 {
            [x[U] + self.rho * x[U] / r, x[V] + self.rho * x[V] / r]
        } else {
            [self.rho, 0.0]
        }
    }
}
