//! Pins: point obstacles at the tips of radial pins.
//!
//! Pin `i` sits at angle `a_i`, its tip at `P_i = (rho + g) e_i`, `e_i = (cos a_i, sin a_i)`,
//! `g = R0 - lp`. With `d_i = P_i - B`:
//!
//! ```text
//!     h_i = |d_i| - rho,   n_i = d_i/|d_i|,   t_i = (-n_iy, n_ix),
//!     vt_i = B'.t_i + phi' |d_i|,   lever = |d_i|,   delta_i' = n_i . B'
//! ```

use nalgebra::Vector2;

use super::{ContactLaw, Kinematics, Surface, geometry};
use crate::params::Params;
use crate::real::Real;
use crate::state::DPHI;

/// A set of pins of equal stiffness and friction.
#[derive(Clone, Debug, PartialEq)]
pub struct Pins {
    /// Pin tips `P_i` in the fixed frame (unit `eps`).
    pub tips: Vec<[f64; 2]>,
    /// Disk radius `rho`.
    pub rho: f64,
    /// Stiffness and friction of every pin.
    pub surface: Surface,
}

impl Pins {
    /// The pins of a parameter set.
    pub fn from_params(p: &Params) -> Self {
        let rho = p.disk_radius();
        let radius = rho + p.pin_gap();
        let tips = p
            .pin_angle_list()
            .iter()
            .map(|a| [radius * a.cos(), radius * a.sin()])
            .collect();
        Pins {
            tips,
            rho,
            surface: Surface {
                stiffness: p.kp,
                friction: p.mu,
            },
        }
    }
}

impl Pins {
    /// `d_j = P_j - B`, from the disk centre to the tip of pin `j`.
    #[inline]
    fn to_tip<R: Real>(&self, j: usize, x: &[R]) -> Vector2<R> {
        geometry::from_point_to(&geometry::centre(x), self.tips[j])
    }
}

impl ContactLaw for Pins {
    fn n_contacts(&self) -> usize {
        self.tips.len()
    }
    fn id(&self, j: usize) -> i64 {
        j as i64
    }
    fn surface(&self, _j: usize) -> Surface {
        self.surface
    }
    #[inline]
    fn kinematics<R: Real>(&self, j: usize, x: &[R]) -> Kinematics<R> {
        let (dist, n) = geometry::length_and_direction(&self.to_tip(j, x));
        geometry::kinematics(x, dist - self.rho, n, dist, x[DPHI] * dist)
    }
    #[inline]
    fn event_gap<R: Real>(&self, j: usize, x: &[R]) -> R {
        let d = self.to_tip(j, x);
        d.dot(&d).sqrt() - self.rho
    }
    fn contact_point(&self, j: usize, _x: &[f64]) -> [f64; 2] {
        self.tips[j]
    }
}
