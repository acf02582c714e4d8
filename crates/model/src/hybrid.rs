//! The rotor as a hybrid system for the integrator: contact modes, their events and the
//! switching rules.
//!
//! Each contact `j` owns three event functions (see [`Rotor::event_functions`]):
//!
//! ```text
//!     3j    gap h_j            open: falls through 0 -> onset;  closed: rises -> release
//!     3j+1  sgn vt_j           falls through 0 -> slip reversal, or stick (Filippov)
//!           mu fN - |lambda|   falls through 0 -> unstick
//!     3j+2  delta_j'           falls through 0 -> force peak (logged, no switch)
//! ```
//!
//! At `vt = 0` the contact sticks when the flow on both sides points into the surface,
//! `vt' < 0` with friction of the positive slip and `vt' > 0` with that of the negative
//! slip; otherwise the slip reverses.
//!
//! A contact law may own further event functions ([`ContactLaw::n_law_events`]), after
//! the contacts' `3 nc`: the ball bearing's force clamp (switching) and its balls'
//! loading (observed). They change no mode; each is logged as a [`LawTransition`]
//! ([`RotorSystem::last_law_transitions`]).

use integrator::{Direction, EventAction, HybridSystem, TangentSystem};

use crate::contact::{Bearing, ContactLaw};
use crate::drive::{Drive, DriveLaw};
use crate::params::{FrictionLaw, Params};
use crate::real::{Dual, Duals, Real, seed};
use crate::rotor::{ContactMode, Rotor, SlipDir};
use crate::state::{MAX_DIM, with_scratch};

/// What happened at a contact event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(i64)]
pub enum EventKind {
    /// The contact closed.
    Onset = 0,
    /// The contact opened.
    Release = 1,
    /// The slip velocity changed sign.
    SlipReversal = 2,
    /// The slip velocity reached zero and stays there.
    Stick = 3,
    /// The friction needed to stick exceeded `mu fN`: slip resumes.
    Unstick = 4,
    /// A local maximum of the normal force (zero of the penetration rate).
    ForcePeak = 5,
}

impl EventKind {
    /// Every kind, in code order.
    pub const ALL: [EventKind; 6] = [
        EventKind::Onset,
        EventKind::Release,
        EventKind::SlipReversal,
        EventKind::Stick,
        EventKind::Unstick,
        EventKind::ForcePeak,
    ];

    /// The integer code written to files.
    pub fn code(self) -> i64 {
        self as i64
    }

    /// A short name.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Onset => "onset",
            EventKind::Release => "release",
            EventKind::SlipReversal => "slip_reversal",
            EventKind::Stick => "stick",
            EventKind::Unstick => "unstick",
            EventKind::ForcePeak => "force_peak",
        }
    }

    /// The code-to-name mapping, as written in the `kinds` attribute: `0=onset,1=release,...`.
    pub fn mapping() -> String {
        Self::ALL
            .iter()
            .map(|k| format!("{}={}", k.code(), k.name()))
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// One contact transition, as handed to observers after an event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// What happened.
    pub kind: EventKind,
    /// Index of the contact among all contact points.
    pub index: usize,
    /// The contact's identifier in logs: pins `0..np-1`, ring `-1`; the ball bearing's
    /// disk-race contact `-1` and its race's drag `-2`.
    pub contact: i64,
    /// Normal force at the event (at a force peak, the peak force).
    pub normal_force: f64,
    /// At a release: the largest normal force of the contact interval just ended (`NaN`
    /// if it had no peak); `NaN` otherwise.
    pub interval_peak: f64,
}

/// One event a contact law owns ([`ContactLaw::n_law_events`]), as handed to observers
/// after it: a ball loaded or unloaded, a damped contact's force clamped or released.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawTransition {
    /// Index of the event among the law's own ([`ContactLaw::law_event`]).
    pub event: usize,
    /// What the event is ([`ContactLaw::law_event_label`]).
    pub label: &'static str,
    /// Its identifier (a ball's number).
    pub id: i64,
    /// Whether the event function rose through zero (a ball loading, a clamp
    /// releasing) rather than fell.
    pub rising: bool,
}

/// The rotor with the discrete state of its contacts: the system the integrator runs.
#[derive(Clone, Debug)]
pub struct RotorSystem<C: ContactLaw = Bearing, D: DriveLaw = Drive> {
    rotor: Rotor<C, D>,
    modes: Vec<ContactMode>,
    peak: Vec<f64>,
    transitions: Vec<Transition>,
    law_transitions: Vec<LawTransition>,
    trial: Vec<ContactMode>,
}

impl RotorSystem {
    /// The system of a parameter set and its full initial state
    /// ([`Params::initial_state`]: the rotor's six, then the bearing law's own states).
    pub fn from_params(p: &Params) -> (Self, Vec<f64>) {
        let x0 = p.initial_state();
        (RotorSystem::new(Rotor::from_params(p), &x0), x0)
    }
}

impl<C: ContactLaw, D: DriveLaw> RotorSystem<C, D> {
    /// Names of the state's columns ([`Rotor::state_names`]): `u, du, v, dv, phi, dphi`,
    /// then the contact law's own (`psi, dpsi` for the turning race).
    pub fn state_names(&self) -> Vec<String> {
        self.rotor.state_names()
    }

    /// The rotor with the contact modes consistent with the initial state `x0`: a contact
    /// with negative gap starts closed, slipping in the direction of its slip velocity.
    pub fn new(rotor: Rotor<C, D>, x0: &[f64]) -> Self {
        let nc = rotor.n_contacts();
        let mut sys = RotorSystem {
            rotor,
            modes: vec![ContactMode::Open; nc],
            peak: vec![f64::NAN; nc],
            transitions: Vec::with_capacity(3 * nc + 4),
            law_transitions: Vec::new(),
            trial: vec![ContactMode::Open; nc],
        };
        for j in 0..nc {
            let kin = sys.rotor.contacts.kinematics(j, x0);
            if kin.gap < 0.0 {
                sys.modes[j] = ContactMode::Slip(SlipDir::of(kin.slip));
            }
        }
        // A closed contact at exactly zero slip (a ball bearing's race at rest) starts in
        // the mode the flow there selects: sticking, or slipping the way the flow goes.
        if sys.rotor.friction == FrictionLaw::Coulomb {
            for j in 0..nc {
                if sys.modes[j].is_closed() && sys.rotor.contacts.kinematics(j, x0).slip == 0.0 {
                    let new = sys.resolve_zero_slip(x0, j, None);
                    sys.modes[j] = new;
                }
            }
        }
        sys
    }

    /// The law's own events ([`LawTransition`]) of the last
    /// [`HybridSystem::on_events`] call, in order.
    pub fn last_law_transitions(&self) -> &[LawTransition] {
        &self.law_transitions
    }

    /// The rotor.
    pub fn rotor(&self) -> &Rotor<C, D> {
        &self.rotor
    }

    /// The current contact modes.
    pub fn modes(&self) -> &[ContactMode] {
        &self.modes
    }

    /// Set the contact modes (for restarting from a saved hybrid state).
    pub fn set_modes(&mut self, modes: &[ContactMode]) {
        self.modes.copy_from_slice(modes);
        self.peak.iter_mut().for_each(|p| *p = f64::NAN);
    }

    /// The transitions of the last [`HybridSystem::on_events`] call, in order.
    pub fn last_transitions(&self) -> &[Transition] {
        &self.transitions
    }

    fn record(&mut self, kind: EventKind, j: usize, normal_force: f64, interval_peak: f64) {
        let contact = self.rotor.contacts.id(j);
        self.transitions.push(Transition {
            kind,
            index: j,
            contact,
            normal_force,
            interval_peak,
        });
    }

    /// The mode a contact at zero slip velocity enters: stick when the flow on both sides
    /// points into `vt = 0`, else slip the way the flow goes.
    fn resolve_zero_slip(
        &mut self,
        x: &[f64],
        j: usize,
        coming_from: Option<SlipDir>,
    ) -> ContactMode {
        self.trial.copy_from_slice(&self.modes);
        self.trial[j] = ContactMode::Slip(SlipDir::Positive);
        let a_plus = self.rotor.slip_acceleration(x, &self.trial, j);
        self.trial[j] = ContactMode::Slip(SlipDir::Negative);
        let a_minus = self.rotor.slip_acceleration(x, &self.trial, j);
        if a_plus < 0.0 && a_minus > 0.0 {
            ContactMode::Stick
        } else if a_plus >= 0.0 && a_minus > 0.0 {
            ContactMode::Slip(SlipDir::Positive)
        } else if a_plus < 0.0 && a_minus <= 0.0 {
            ContactMode::Slip(SlipDir::Negative)
        } else {
            // Both fields point away from vt = 0 (a repelling surface): keep the side the
            // contact came from, or follow the slip velocity.
            ContactMode::Slip(
                coming_from.unwrap_or(SlipDir::of(self.rotor.contacts.kinematics(j, x).slip)),
            )
        }
    }
}

impl<C: ContactLaw, D: DriveLaw> HybridSystem for RotorSystem<C, D> {
    fn dim(&self) -> usize {
        self.rotor.dim()
    }

    fn n_events(&self) -> usize {
        3 * self.modes.len() + self.rotor.contacts.n_law_events()
    }

    #[inline]
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.rotor.field(x, &self.modes, dx);
    }

    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        self.rotor.event_functions(x, &self.modes, |i, v| g[i] = v);
    }

    fn event_rates(&self, _t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        let n = self.rotor.dim();
        let mut xd = [Dual::new(0.0, 0.0); MAX_DIM];
        seed(x, dx, &mut xd[..n]);
        self.rotor
            .event_functions(&xd[..n], &self.modes, |i, v: Dual<f64>| dg[i] = v.du);
    }

    /// One pass over the event functions in dual numbers: the values are their real
    /// parts, the same operations as [`events`](HybridSystem::events) performs.
    fn events_and_rates(&self, _t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        let n = self.rotor.dim();
        let mut xd = [Dual::new(0.0, 0.0); MAX_DIM];
        seed(x, dx, &mut xd[..n]);
        self.rotor
            .event_functions(&xd[..n], &self.modes, |i, v: Dual<f64>| {
                g[i] = v.re;
                dg[i] = v.du;
            });
    }

    /// Only the one function: a gap, a slip velocity or a penetration rate costs one
    /// contact's kinematics instead of every contact's forces.
    fn event(&self, i: usize, _t: f64, x: &[f64], _scratch: &mut [f64]) -> f64 {
        self.rotor.event_function(i, x, &self.modes)
    }

    fn event_rate(&self, i: usize, _t: f64, x: &[f64], dx: &[f64], _scratch: &mut [f64]) -> f64 {
        let n = self.rotor.dim();
        let mut xd = [Dual::new(0.0, 0.0); MAX_DIM];
        seed(x, dx, &mut xd[..n]);
        self.rotor.event_function(i, &xd[..n], &self.modes).du
    }

    fn direction(&self, i: usize) -> Direction {
        if i >= 3 * self.modes.len() {
            return Direction::Either;
        }
        let closed = self.modes[i / 3].is_closed();
        match (i % 3, closed) {
            (0, false) => Direction::Falling,
            (0, true) => Direction::Rising,
            _ => Direction::Falling,
        }
    }

    /// Which contacts are closed (bit `j` for contact `j`, the first 64): the step size
    /// an impact needs depends on the contacts touching, not on the slip direction.
    fn mode_key(&self) -> u64 {
        self.modes
            .iter()
            .take(64)
            .enumerate()
            .fold(0, |k, (j, m)| k | (u64::from(m.is_closed()) << j))
    }

    /// Force peaks are only observed: they are logged without cutting the step.
    fn switches(&self, i: usize) -> bool {
        if i >= 3 * self.modes.len() {
            return self
                .rotor
                .contacts
                .law_event_switches(i - 3 * self.modes.len());
        }
        i % 3 != 2
    }

    fn on_events(&mut self, _t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        self.transitions.clear();
        self.law_transitions.clear();
        let nc = self.modes.len();
        for &i in fired {
            if i >= 3 * nc {
                let event = i - 3 * nc;
                let (label, id) = self.rotor.contacts.law_event_label(event);
                let n = self.rotor.dim();
                let mut f = [0.0; MAX_DIM];
                self.rotor.field(x, &self.modes, &mut f[..n]);
                let rate = self.event_rate(i, 0.0, x, &f[..n], &mut []);
                self.law_transitions.push(LawTransition {
                    event,
                    label,
                    id,
                    rising: rate > 0.0,
                });
                continue;
            }
            let j = i / 3;
            let mode = self.modes[j];
            let kin = self.rotor.contacts.kinematics(j, x);
            let normal_force = self.rotor.contacts.normal_force(j, x, &kin).max(0.0);
            match (i % 3, mode) {
                (0, ContactMode::Open) => {
                    let new = match self.rotor.friction {
                        FrictionLaw::Tanh { .. } => ContactMode::Slip(SlipDir::Positive),
                        FrictionLaw::Coulomb if kin.slip != 0.0 => {
                            ContactMode::Slip(SlipDir::of(kin.slip))
                        }
                        FrictionLaw::Coulomb => {
                            self.modes[j] = ContactMode::Slip(SlipDir::Positive);
                            self.resolve_zero_slip(x, j, None)
                        }
                    };
                    self.modes[j] = new;
                    self.peak[j] = f64::NAN;
                    self.record(EventKind::Onset, j, normal_force, f64::NAN);
                }
                (0, _) => {
                    self.modes[j] = ContactMode::Open;
                    let peak = self.peak[j];
                    self.peak[j] = f64::NAN;
                    self.record(EventKind::Release, j, normal_force, peak);
                }
                (1, ContactMode::Slip(dir)) => {
                    let new = self.resolve_zero_slip(x, j, Some(dir));
                    self.modes[j] = new;
                    let kind = if new == ContactMode::Stick {
                        EventKind::Stick
                    } else {
                        EventKind::SlipReversal
                    };
                    if new != mode || kind == EventKind::Stick {
                        self.record(kind, j, normal_force, f64::NAN);
                    }
                }
                (1, ContactMode::Stick) => {
                    let mut lambda = 0.0;
                    self.rotor.contact_forces(x, &self.modes, |k, _, _, l| {
                        if k == j {
                            lambda = l;
                        }
                    });
                    // Friction at its limit +mu fN pushes along +t: the disk slips the
                    // other way.
                    self.modes[j] = ContactMode::Slip(if lambda > 0.0 {
                        SlipDir::Negative
                    } else {
                        SlipDir::Positive
                    });
                    self.record(EventKind::Unstick, j, normal_force, f64::NAN);
                }
                (2, m) if m.is_closed() => {
                    if self.peak[j].is_nan() || normal_force > self.peak[j] {
                        self.peak[j] = normal_force;
                    }
                    self.record(EventKind::ForcePeak, j, normal_force, f64::NAN);
                }
                _ => {}
            }
        }
        EventAction::Continue
    }
}

impl<C: ContactLaw, D: DriveLaw> RotorSystem<C, D> {
    /// The Jacobian-vector products of the first `K` columns of `vs` (column-major, length
    /// `n` each) into `out`, in one evaluation of the field over [`Duals<K>`]; returns the
    /// number of entries written, `K n`.
    fn jvp_lanes<const K: usize>(&self, x: &[f64], vs: &[f64], out: &mut [f64]) -> usize {
        let n = self.rotor.dim();
        let zero = Duals::<K>::cst(0.0);
        with_scratch(n, zero, |xd| {
            with_scratch(n, zero, |fd| {
                for (i, d) in xd.iter_mut().enumerate() {
                    d.re = x[i];
                    for (k, du) in d.du.iter_mut().enumerate() {
                        *du = vs[k * n + i];
                    }
                }
                self.rotor.field(xd, &self.modes, fd);
                for (i, f) in fd.iter().enumerate() {
                    for (k, du) in f.du.iter().enumerate() {
                        out[k * n + i] = *du;
                    }
                }
            })
        });
        K * n
    }
}

impl<C: ContactLaw, D: DriveLaw> TangentSystem for RotorSystem<C, D> {
    fn jvp(&self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        let n = self.rotor.dim();
        let mut xd = [Dual::new(0.0, 0.0); MAX_DIM];
        let mut fd = [Dual::new(0.0, 0.0); MAX_DIM];
        seed(x, v, &mut xd[..n]);
        self.rotor.field(&xd[..n], &self.modes, &mut fd[..n]);
        for (o, f) in out.iter_mut().zip(&fd[..n]) {
            *o = f.du;
        }
    }

    /// Six or eight columns at a time in one evaluation of the field over [`Duals`]
    /// (bit for bit [`TangentSystem::jvp`] per column), the rest one by one.
    fn jvp_columns(&self, t: f64, x: &[f64], vs: &[f64], out: &mut [f64]) {
        let n = self.rotor.dim();
        let (mut vs, mut out) = (vs, out);
        while vs.len() >= n && n > 0 {
            let k = vs.len() / n;
            let done = if k >= 8 {
                self.jvp_lanes::<8>(x, vs, out)
            } else if k >= 6 {
                self.jvp_lanes::<6>(x, vs, out)
            } else {
                self.jvp(t, x, &vs[..n], &mut out[..n]);
                n
            };
            vs = &vs[done..];
            out = &mut out[done..];
        }
    }

    fn event_gradient(&self, i: usize, _t: f64, x: &[f64], grad: &mut [f64]) {
        let n = self.rotor.dim();
        let mut xd = [Dual::new(0.0, 0.0); MAX_DIM];
        for k in 0..n {
            for (m, d) in xd[..n].iter_mut().enumerate() {
                *d = Dual::new(x[m], if m == k { 1.0 } else { 0.0 });
            }
            let mut value = 0.0;
            self.rotor
                .event_functions(&xd[..n], &self.modes, |idx, v: Dual<f64>| {
                    if idx == i {
                        value = v.du;
                    }
                });
            grad[k] = value;
        }
    }
}
