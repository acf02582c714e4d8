//! The turning race: the bearing ring mounted on a race that turns freely about the
//! bearing's axis (bearing `"turning_race"`).
//!
//! The race has polar inertia `J_r` and two states of its own after the rotor's six, its
//! angle `psi` and speed `psi'`. The geometry is the ring's (a circle of radius `rho + R0`
//! about the origin, stiffness `kw`, friction `mu_ring`); the slip is taken against the
//! race's material, which moves at `psi'` times its distance from the axis:
//!
//! ```text
//!     h = R0 - |B|,   n = B/|B|,   t = (-n_y, n_x),   a = |B| + rho = R0 - h + rho,
//!     vt = B'.t + phi' rho - psi' a,   lever = rho,   delta' = n . B'
//! ```
//!
//! The race takes the opposite of the friction force, `-lambda t`, at the contact point:
//! its torque about the axis is `-lambda a`. The lever `a` (the distance of the disk's
//! contact point from the axis, not the race's own radius `R0 + rho`) keeps the angular
//! momentum of rotor and race exact: at the race's radius the penalty contact's
//! penetration would make the two friction forces a couple `lambda delta`.
//!
//! Units. `race_inertia = J_r/(m Rg^2)`, the unit of the disk's own polar inertia. The
//! contact torque `-lambda a` is in `k1 eps^2 = m omega^2 eps^2`, so
//!
//! ```text
//!     psi'' = -lambda a eps^2 / (race_inertia Rg^2) = -k lambda a / race_inertia,
//! ```
//!
//! i.e. the race's inertia in the unit `m eps^2` of the translation equations is
//! `race_inertia / k` ([`TurningRace::inertia`]). The race's kinetic energy is
//! `race_inertia psi'^2 / (2k)` (unit `k1 eps^2`, like the disk's `phi'^2/(2k)`), and the
//! angular momentum about the axis `L = G x G' + phi'/k + race_inertia psi'/k` is
//! conserved through impacts, slip and stick when drive and damping are off.

use super::{ContactLaw, Kinematics, Surface, geometry};
use crate::params::{KeyInfo, Params};
use crate::real::Real;

/// Names of the race's states, after the rotor's six.
pub const STATE_NAMES: [&str; 2] = ["psi", "dpsi"];

/// The race's parameter keys and the initial-value keys of its states (in the order of
/// [`STATE_NAMES`]), with their defaults.
pub const PARAMETER_KEYS: [(KeyInfo, f64); 1] = [(
    KeyInfo {
        key: "race_inertia",
        unit: "m Rg^2",
        meaning: "polar inertia of the turning race J_r/(m Rg^2)",
    },
    RACE_INERTIA,
)];

/// Initial-value keys of the race's states, in the order of [`STATE_NAMES`], with their
/// defaults (the race at rest at angle zero).
pub const INITIAL_KEYS: [(KeyInfo, f64); 2] = [
    (
        KeyInfo {
            key: "psi0",
            unit: "rad",
            meaning: "initial race angle",
        },
        0.0,
    ),
    (
        KeyInfo {
            key: "dpsi0",
            unit: "omega",
            meaning: "initial race speed psi'",
        },
        0.0,
    ),
];

/// Default `race_inertia`: a tenth of the disk's polar inertia.
pub const RACE_INERTIA: f64 = 0.1;

/// The ring on a freely turning race.
#[derive(Clone, Debug, PartialEq)]
pub struct TurningRace {
    /// Radial clearance `R0` from the disk rim to the race.
    pub clearance: f64,
    /// Disk radius `rho`.
    pub rho: f64,
    /// Polar inertia of the race in the unit `m eps^2`: `race_inertia / k`.
    pub inertia: f64,
    /// Stiffness and friction of the race surface.
    pub surface: Surface,
}

impl TurningRace {
    /// The turning race of a parameter set: the ring's clearance, stiffness and friction,
    /// and the key `race_inertia`.
    pub fn from_params(p: &Params) -> Self {
        TurningRace {
            clearance: p.r0,
            rho: p.disk_radius(),
            inertia: p.law_value("race_inertia").unwrap_or(RACE_INERTIA) / p.k(),
            surface: Surface {
                stiffness: p.ring_stiffness(),
                friction: p.ring_friction(),
            },
        }
    }

    /// Distance from the axis of the disk's contact point, `|B| + rho = R0 - h + rho`.
    #[inline]
    fn arm<R: Real>(&self, gap: R) -> R {
        -gap + (self.clearance + self.rho)
    }
}

impl ContactLaw for TurningRace {
    fn n_contacts(&self) -> usize {
        1
    }
    fn id(&self, _j: usize) -> i64 {
        -1
    }
    fn surface(&self, _j: usize) -> Surface {
        self.surface
    }
    #[inline]
    fn kinematics<R: Real>(&self, _j: usize, x: &[R]) -> Kinematics<R> {
        let mut kin = geometry::circle_wall(self.clearance, self.rho, x);
        kin.slip -= x[crate::state::ROTOR_DIM + 1] * self.arm(kin.gap);
        kin
    }
    /// The ring's smooth equivalent gap `(R0^2 - |B|^2) / (2 R0)`.
    #[inline]
    fn event_gap<R: Real>(&self, _j: usize, x: &[R]) -> R {
        geometry::circle_wall_event_gap(self.clearance, x)
    }
    fn contact_point(&self, _j: usize, x: &[f64]) -> [f64; 2] {
        geometry::circle_wall_contact_point(self.rho, x)
    }
    fn extra_dim(&self) -> usize {
        2
    }
    fn extra_names(&self) -> Vec<String> {
        STATE_NAMES.iter().map(|s| s.to_string()).collect()
    }
    fn extra_rhs<R: Real>(&self, offset: usize, x: &[R], dx: &mut [R]) {
        dx[offset] = x[offset + 1];
        dx[offset + 1] = R::zero();
    }
    /// The race takes `-tangential t` at the contact point: torque `-tangential a`.
    fn add_reaction<R: Real>(
        &self,
        offset: usize,
        _j: usize,
        kin: &Kinematics<R>,
        _normal_force: R,
        tangential: R,
        dx: &mut [R],
    ) {
        dx[offset + 1] -= tangential * self.arm(kin.gap) / self.inertia;
    }
    fn extra_energy<R: Real>(&self, offset: usize, x: &[R]) -> R {
        x[offset + 1] * x[offset + 1] * (0.5 * self.inertia)
    }
}
