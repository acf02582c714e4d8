//! Contact laws: where the disk touches the bearing, and how hard.
//!
//! A contact law describes one or more contact points by their kinematics at a state:
//!
//! ```text
//!     gap h (contact while h < 0), penetration delta = -h,
//!     unit normal n (from the disk centre towards the obstacle), tangent t = (-n_y, n_x),
//!     lever arm l of a tangential force about B,
//!     slip velocity vt of the disk material at the contact,
//!     penetration rate delta' .
//! ```
//!
//! The model turns them into forces: normal force `fN = K delta`, force on the disk
//! `-fN n + lambda t`, torque about `B` `lambda l`, with `lambda = -mu fN sgn(vt)` while
//! slipping and the value that keeps `vt = 0` while sticking. Everything is written over
//! [`Real`] so the same code gives the exact Jacobian through dual numbers.
//!
//! New bearings are one new type implementing [`ContactLaw`]; laws combine as tuples,
//! and `()` is "no bearing". [`Bearing`] is the law a parameter set selects with its
//! `bearing` key: the pinned bearing of the paper (pins, ring, both or neither) or the
//! [`TurningRace`] and the [`BallBearing`], laws with states of their own. A law chooses
//! its normal-force law ([`NormalLaw`]: linear, Hertz, Hunt-Crossley) through
//! [`ContactLaw::normal_force`]; the pins and the ring keep the linear default.

pub mod ball_bearing;
mod geometry;
pub mod normal;
mod pins;
mod ring;
pub mod turning_race;

pub use ball_bearing::BallBearing;
pub use normal::NormalLaw;
pub use pins::Pins;
pub use ring::Ring;
pub use turning_race::TurningRace;

use crate::params::{BearingKind, Params};
use crate::real::Real;
use crate::rotor::ContactMode;

/// The kinematics of one contact point at one state.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<R> {
    /// Gap `h`; the contact is closed while `h < 0`.
    pub gap: R,
    /// Unit normal from the disk centre towards the obstacle.
    pub normal: [R; 2],
    /// Unit tangent `(-n_y, n_x)`.
    pub tangent: [R; 2],
    /// Lever arm about `B` of a tangential force along `tangent`.
    pub lever: R,
    /// Slip velocity of the disk material at the contact, along `tangent`.
    pub slip: R,
    /// Penetration rate `delta' = -h'`.
    pub penetration_rate: R,
}

/// Material constants of one contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Normal stiffness `K` (unit `k1`).
    pub stiffness: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
}

/// A set of contact points between the disk and the bearing.
pub trait ContactLaw: Clone + std::fmt::Debug + Send + Sync {
    /// Number of contact points.
    fn n_contacts(&self) -> usize;

    /// The identifier of contact `j` in event logs: pins `0..np-1`, the ring `-1` (the
    /// ball bearing: its disk-race contact `-1`, its race's drag `-2`).
    fn id(&self, j: usize) -> i64;

    /// Stiffness and friction of contact `j`.
    fn surface(&self, j: usize) -> Surface;

    /// Kinematics of contact `j` at state `x`.
    fn kinematics<R: Real>(&self, j: usize, x: &[R]) -> Kinematics<R>;

    /// An event function with the sign and zero set of the gap of contact `j`, smooth
    /// wherever the state can be (the exact gap by default).
    fn event_gap<R: Real>(&self, j: usize, x: &[R]) -> R {
        self.kinematics(j, x).gap
    }

    /// The point of contact `j` in the fixed frame (unit `eps`), for impact maps.
    fn contact_point(&self, j: usize, x: &[f64]) -> [f64; 2];

    /// Number of state variables of the law's own (a ball-bearing race, say); they
    /// follow the rotor's six. Zero for rigid obstacles.
    fn extra_dim(&self) -> usize {
        0
    }

    /// Names of the law's own states, in order ([`extra_dim`](Self::extra_dim) of them):
    /// the columns after the rotor's `u, du, v, dv, phi, dphi`. The initial value of
    /// state `s` is the parameter key `s0` (`psi` from `psi0`), declared with the law's
    /// other keys in [`BearingKind::initial_keys`].
    fn extra_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Rates of the law's own states (stored from `offset` in `x` and `dx`) without
    /// contact forces.
    fn extra_rhs<R: Real>(&self, _offset: usize, _x: &[R], _dx: &mut [R]) {}

    /// Add to the rates of the law's own states the reaction of contact `j`, whose force
    /// on the disk is `-normal_force n + tangential t`. It must be linear in the two
    /// forces (a reaction is): the stick solve calls it with a unit tangential force
    /// alone to find how the law's states answer a sticking contact's friction.
    fn add_reaction<R: Real>(
        &self,
        _offset: usize,
        _j: usize,
        _kin: &Kinematics<R>,
        _normal_force: R,
        _tangential: R,
        _dx: &mut [R],
    ) {
    }

    /// Energy held by the law's own states (stored from `offset` in `x`), in the units of
    /// [`Energy`](crate::rotor::Energy): a spinning race's kinetic energy, say. Zero for
    /// rigid obstacles.
    fn extra_energy<R: Real>(&self, _offset: usize, _x: &[R]) -> R {
        R::zero()
    }

    /// The normal force of closed contact `j` at state `x` (kinematics `kin`): the linear
    /// law `K delta` by default, a law of its own ([`NormalLaw`]) otherwise.
    #[inline]
    fn normal_force<R: Real>(&self, j: usize, _x: &[R], kin: &Kinematics<R>) -> R {
        -(kin.gap * self.surface(j).stiffness)
    }

    /// The elastic energy of closed contact `j`: `K delta^2 / 2` by default.
    #[inline]
    fn contact_energy<R: Real>(&self, j: usize, _x: &[R], kin: &Kinematics<R>) -> R {
        let delta = -kin.gap;
        delta * delta * (0.5 * self.surface(j).stiffness)
    }

    /// The power of the law's dissipative forces other than friction (contact damping,
    /// the damping of a ball set) at state `x` with the contacts in `modes`: zero for
    /// elastic contacts.
    fn dissipation(&self, _offset: usize, _x: &[f64], _modes: &[ContactMode]) -> f64 {
        0.0
    }

    /// Number of event functions the law owns beyond the three of each contact (a
    /// damped contact's force clamp, a ball's loading); they follow the contacts' events.
    fn n_law_events(&self) -> usize {
        0
    }

    /// Whether a slip event function of this law that is exactly zero is moved to the
    /// smallest positive number (a contact that enters its slip mode at rest, a race
    /// whose drag is zero, must see leaving zero the wrong way as a crossing). False by
    /// default: the pins and the ring keep their event functions as they were.
    fn nudges_zero_slip(&self) -> bool {
        false
    }

    /// The law's event function `i` at state `x` with the contacts in `modes`.
    fn law_event<R: Real>(&self, _i: usize, _x: &[R], _modes: &[ContactMode]) -> R {
        R::cst(1.0)
    }

    /// Whether the law's event `i` switches (cuts the step, the default) or is only
    /// observed (logged).
    fn law_event_switches(&self, _i: usize) -> bool {
        true
    }

    /// What the law's event `i` is, for logs: a short name and an identifier (a ball's
    /// number, say).
    fn law_event_label(&self, i: usize) -> (&'static str, i64) {
        ("law", i as i64)
    }
}

/// No bearing at all: the free rotor.
impl ContactLaw for () {
    fn n_contacts(&self) -> usize {
        0
    }
    fn id(&self, j: usize) -> i64 {
        j as i64
    }
    fn surface(&self, _j: usize) -> Surface {
        Surface {
            stiffness: 0.0,
            friction: 0.0,
        }
    }
    fn kinematics<R: Real>(&self, _j: usize, _x: &[R]) -> Kinematics<R> {
        unreachable!("the empty bearing has no contact points")
    }
    fn contact_point(&self, _j: usize, _x: &[f64]) -> [f64; 2] {
        [f64::NAN; 2]
    }
}

/// Contact `j` of a pair of laws: contact `j` of the first law, or contact `j - na` of
/// the second (`na` the first law's count), with the offset of that law's own states.
macro_rules! pick {
    ($pair:ident, $j:expr, |$law:ident, $jj:ident| $e:expr) => {{
        let na = $pair.0.n_contacts();
        if $j < na {
            let ($law, $jj) = (&$pair.0, $j);
            $e
        } else {
            let ($law, $jj) = (&$pair.1, $j - na);
            $e
        }
    }};
    ($pair:ident, $j:expr, $offset:expr, |$law:ident, $jj:ident, $off:ident| $e:expr) => {{
        let na = $pair.0.n_contacts();
        if $j < na {
            let ($law, $jj, $off) = (&$pair.0, $j, $offset);
            $e
        } else {
            let ($law, $jj, $off) = (&$pair.1, $j - na, $offset + $pair.0.extra_dim());
            $e
        }
    }};
}

/// Two laws side by side: contacts of `A` first, then those of `B`.
impl<A: ContactLaw, B: ContactLaw> ContactLaw for (A, B) {
    fn n_contacts(&self) -> usize {
        self.0.n_contacts() + self.1.n_contacts()
    }
    fn id(&self, j: usize) -> i64 {
        pick!(self, j, |law, j| law.id(j))
    }
    fn surface(&self, j: usize) -> Surface {
        pick!(self, j, |law, j| law.surface(j))
    }
    #[inline]
    fn kinematics<R: Real>(&self, j: usize, x: &[R]) -> Kinematics<R> {
        pick!(self, j, |law, j| law.kinematics(j, x))
    }
    #[inline]
    fn event_gap<R: Real>(&self, j: usize, x: &[R]) -> R {
        pick!(self, j, |law, j| law.event_gap(j, x))
    }
    fn contact_point(&self, j: usize, x: &[f64]) -> [f64; 2] {
        pick!(self, j, |law, j| law.contact_point(j, x))
    }
    fn extra_dim(&self) -> usize {
        self.0.extra_dim() + self.1.extra_dim()
    }
    fn extra_names(&self) -> Vec<String> {
        let mut names = self.0.extra_names();
        names.extend(self.1.extra_names());
        names
    }
    fn extra_rhs<R: Real>(&self, offset: usize, x: &[R], dx: &mut [R]) {
        self.0.extra_rhs(offset, x, dx);
        self.1.extra_rhs(offset + self.0.extra_dim(), x, dx);
    }
    fn add_reaction<R: Real>(
        &self,
        offset: usize,
        j: usize,
        kin: &Kinematics<R>,
        f: R,
        t: R,
        dx: &mut [R],
    ) {
        pick!(self, j, offset, |law, j, offset| law
            .add_reaction(offset, j, kin, f, t, dx))
    }
    fn extra_energy<R: Real>(&self, offset: usize, x: &[R]) -> R {
        self.0.extra_energy(offset, x) + self.1.extra_energy(offset + self.0.extra_dim(), x)
    }
    #[inline]
    fn normal_force<R: Real>(&self, j: usize, x: &[R], kin: &Kinematics<R>) -> R {
        pick!(self, j, |law, j| law.normal_force(j, x, kin))
    }
    #[inline]
    fn contact_energy<R: Real>(&self, j: usize, x: &[R], kin: &Kinematics<R>) -> R {
        pick!(self, j, |law, j| law.contact_energy(j, x, kin))
    }
    fn dissipation(&self, offset: usize, x: &[f64], modes: &[ContactMode]) -> f64 {
        let na = self.0.n_contacts();
        self.0.dissipation(offset, x, &modes[..na])
            + self
                .1
                .dissipation(offset + self.0.extra_dim(), x, &modes[na..])
    }
    fn n_law_events(&self) -> usize {
        self.0.n_law_events() + self.1.n_law_events()
    }
    fn nudges_zero_slip(&self) -> bool {
        self.0.nudges_zero_slip() || self.1.nudges_zero_slip()
    }
    fn law_event<R: Real>(&self, i: usize, x: &[R], modes: &[ContactMode]) -> R {
        let (na, ea) = (self.0.n_contacts(), self.0.n_law_events());
        if i < ea {
            self.0.law_event(i, x, &modes[..na])
        } else {
            self.1.law_event(i - ea, x, &modes[na..])
        }
    }
    fn law_event_switches(&self, i: usize) -> bool {
        let ea = self.0.n_law_events();
        if i < ea {
            self.0.law_event_switches(i)
        } else {
            self.1.law_event_switches(i - ea)
        }
    }
    fn law_event_label(&self, i: usize) -> (&'static str, i64) {
        let ea = self.0.n_law_events();
        if i < ea {
            self.0.law_event_label(i)
        } else {
            self.1.law_event_label(i - ea)
        }
    }
}

/// The bearing of the paper: pins inside a ring (either may be empty).
pub type PinnedBearing = (Pins, Ring);

/// The bearing a parameter set selects (key `bearing`): every law the studies can run,
/// behind one type so that the rotor's type does not depend on the parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Bearing {
    /// Pins and ring as `n_pins`/`pin_angles` and `ring` say (bearings `"pins"`,
    /// `"ring"`, `"none"`): the same law objects, in the same order, as before the
    /// `bearing` key existed.
    Pinned(PinnedBearing),
    /// The ring on a freely turning race (bearing `"turning_race"`), two states of its own.
    TurningRace(TurningRace),
    /// The ball bearing (bearing `"ball"`): the disk in the bore of an inner race on a
    /// set of balls, two or six states of its own.
    Ball(BallBearing),
}

impl Bearing {
    /// The bearing of a parameter set ([`Params::bearing_kind`]).
    pub fn from_params(p: &Params) -> Self {
        match p.bearing_kind() {
            BearingKind::TurningRace => Bearing::TurningRace(TurningRace::from_params(p)),
            BearingKind::Ball => Bearing::Ball(BallBearing::from_params(p)),
            BearingKind::Pins | BearingKind::Ring | BearingKind::Free => {
                Bearing::Pinned((Pins::from_params(p), Ring::from_params(p)))
            }
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $law:ident => $e:expr) => {
        match $self {
            Bearing::Pinned($law) => $e,
            Bearing::TurningRace($law) => $e,
            Bearing::Ball($law) => $e,
        }
    };
}

impl ContactLaw for Bearing {
    #[inline]
    fn n_contacts(&self) -> usize {
        dispatch!(self, law => law.n_contacts())
    }
    fn id(&self, j: usize) -> i64 {
        dispatch!(self, law => law.id(j))
    }
    #[inline]
    fn surface(&self, j: usize) -> Surface {
        dispatch!(self, law => law.surface(j))
    }
    #[inline]
    fn kinematics<R: Real>(&self, j: usize, x: &[R]) -> Kinematics<R> {
        dispatch!(self, law => law.kinematics(j, x))
    }
    #[inline]
    fn event_gap<R: Real>(&self, j: usize, x: &[R]) -> R {
        dispatch!(self, law => law.event_gap(j, x))
    }
    fn contact_point(&self, j: usize, x: &[f64]) -> [f64; 2] {
        dispatch!(self, law => law.contact_point(j, x))
    }
    #[inline]
    fn extra_dim(&self) -> usize {
        dispatch!(self, law => law.extra_dim())
    }
    fn extra_names(&self) -> Vec<String> {
        dispatch!(self, law => law.extra_names())
    }
    #[inline]
    fn extra_rhs<R: Real>(&self, offset: usize, x: &[R], dx: &mut [R]) {
        dispatch!(self, law => law.extra_rhs(offset, x, dx))
    }
    #[inline]
    fn add_reaction<R: Real>(
        &self,
        offset: usize,
        j: usize,
        kin: &Kinematics<R>,
        normal_force: R,
        tangential: R,
        dx: &mut [R],
    ) {
        dispatch!(self, law => law.add_reaction(offset, j, kin, normal_force, tangential, dx))
    }
    fn extra_energy<R: Real>(&self, offset: usize, x: &[R]) -> R {
        dispatch!(self, law => law.extra_energy(offset, x))
    }
    #[inline]
    fn normal_force<R: Real>(&self, j: usize, x: &[R], kin: &Kinematics<R>) -> R {
        dispatch!(self, law => law.normal_force(j, x, kin))
    }
    #[inline]
    fn contact_energy<R: Real>(&self, j: usize, x: &[R], kin: &Kinematics<R>) -> R {
        dispatch!(self, law => law.contact_energy(j, x, kin))
    }
    fn dissipation(&self, offset: usize, x: &[f64], modes: &[ContactMode]) -> f64 {
        dispatch!(self, law => law.dissipation(offset, x, modes))
    }
    #[inline]
    fn n_law_events(&self) -> usize {
        dispatch!(self, law => law.n_law_events())
    }
    #[inline]
    fn nudges_zero_slip(&self) -> bool {
        dispatch!(self, law => law.nudges_zero_slip())
    }
    fn law_event<R: Real>(&self, i: usize, x: &[R], modes: &[ContactMode]) -> R {
        dispatch!(self, law => law.law_event(i, x, modes))
    }
    fn law_event_switches(&self, i: usize) -> bool {
        dispatch!(self, law => law.law_event_switches(i))
    }
    fn law_event_label(&self, i: usize) -> (&'static str, i64) {
        dispatch!(self, law => law.law_event_label(i))
    }
}
