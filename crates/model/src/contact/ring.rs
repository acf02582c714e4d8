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

use super::{ContactLaw, Kinematics, Surface, geometry};
use crate::params::Params;
use crate::real::Real;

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
        geometry::circle_wall(self.clearance, self.rho, x)
    }
    #[inline]
    fn event_gap<R: Real>(&self, _j: usize, x: &[R]) -> R {
        geometry::circle_wall_event_gap(self.clearance, x)
    }
    fn contact_point(&self, _j: usize, x: &[f64]) -> [f64; 2] {
        geometry::circle_wall_contact_point(self.rho, x)
    }
}
