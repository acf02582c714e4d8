//! Running the rotor through the integrator, and the one recorder of its contact events.
//!
//! Every observer of the rotor's contact transitions (the [`ContactLog`] of a run, the
//! steady windows of [`crate::steady`], the contact intervals of [`crate::branches`], the
//! onsets of [`crate::basins`]) is a [`ContactRecorder`]: `contact_observer!` (crate-internal) makes it
//! an integrator observer of the rotor alone or wrapped ([`HostsRotor`]), and
//! [`record_contacts`] is the one place that decides which transitions are fresh.

use continuation::section::Shot;
use integrator::{HybridSystem, Integrator, Method, Settings};
use model::state::{U, V};
use model::{Params, RotorSystem, Transition};
use poincare::Sectioned;

/// The rotor system of a parameter set and its initial state.
pub fn rotor_system(p: &Params) -> (RotorSystem, Vec<f64>) {
    RotorSystem::from_params(p)
}

/// An integrator for the rotor of `p` from its initial state at `tau = 0`.
pub fn rotor_integrator(
    p: &Params,
    method: Method,
    settings: Settings,
) -> Result<Integrator<RotorSystem>, integrator::Error> {
    let (sys, x0) = rotor_system(p);
    Integrator::new(sys, method, settings, 0.0, &x0)
}

/// Every contact transition of a run, column by column (the `/events` group of the files).
///
/// The rotor-specific companion of [`integrator::observers::EventLog`]: it reads the
/// transitions (kind, contact, force) the rotor system reports at each switching time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContactLog {
    /// Event time `tau`.
    pub time: Vec<f64>,
    /// Event kind code ([`model::EventKind::code`]).
    pub kind: Vec<i64>,
    /// Contact identifier: pins `0..np-1`, ring `-1`.
    pub contact: Vec<i64>,
    /// State at the event, row-major `[n, dim]`.
    pub state: Vec<f64>,
    /// Normal force at the event; at a force peak, the peak force.
    pub normal_force: Vec<f64>,
    /// State dimension.
    pub dim: usize,
}

impl ContactLog {
    /// Number of events logged.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// Whether nothing was logged.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// How many events of a kind were logged.
    pub fn count(&self, kind: model::EventKind) -> usize {
        self.kind.iter().filter(|&&k| k == kind.code()).count()
    }
}

impl ContactRecorder for ContactLog {
    fn switching(&mut self, _t: f64, x_after: &[f64], _system: &RotorSystem) {
        self.dim = x_after.len();
    }

    fn transition(&mut self, t: f64, x_after: &[f64], tr: &Transition) {
        self.time.push(t);
        self.kind.push(tr.kind.code());
        self.contact.push(tr.contact);
        self.state.extend_from_slice(x_after);
        self.normal_force.push(tr.normal_force);
    }
}

/// The disk centre's distance `|B| = sqrt(u^2 + v^2)` from the bearing axis in a state.
pub fn radius(x: &[f64]) -> f64 {
    x[U].hypot(x[V])
}

/// A rotor system as an integrator runs it: alone, or wrapped in Poincare sections or in
/// a shot of the continuation.
pub trait HostsRotor {
    /// The rotor system inside.
    fn rotor(&self) -> &RotorSystem;
}

impl HostsRotor for RotorSystem {
    fn rotor(&self) -> &RotorSystem {
        self
    }
}

impl HostsRotor for Sectioned<RotorSystem> {
    fn rotor(&self) -> &RotorSystem {
        self.inner()
    }
}

impl HostsRotor for Shot<RotorSystem> {
    fn rotor(&self) -> &RotorSystem {
        self.inner()
    }
}

/// An observer of the rotor's contact transitions (see the module docs).
pub trait ContactRecorder {
    /// A switching time `t` with fresh transitions, before them; `x_after` is the state
    /// after it (the rotor's state first, then any wrapper's).
    fn switching(&mut self, _t: f64, _x_after: &[f64], _system: &RotorSystem) {}

    /// One fresh transition at the switching time `t`, in the order the rotor reports
    /// them.
    fn transition(&mut self, t: f64, x_after: &[f64], tr: &Transition);

    /// An accepted step from `(t0, x0)` to `(t1, x1)` (at an event, `x1` is the located
    /// state before the reset).
    fn step(&mut self, _t0: f64, _x0: &[f64], _t1: f64, _x1: &[f64]) {}
}

/// Hands `recorder` the rotor's transitions at a switching time where `fired` fired:
/// [`ContactRecorder::switching`], then each transition. They are fresh only when one of
/// the rotor's own events fired (a section crossing or a shot's return alone leaves those
/// of its last contact event in place); otherwise nothing is handed over.
pub fn record_contacts<R: ContactRecorder + ?Sized, S: HostsRotor + ?Sized>(
    recorder: &mut R,
    t: f64,
    x_after: &[f64],
    fired: &[usize],
    system: &S,
) {
    let sys = system.rotor();
    if !fired.iter().any(|&i| i < sys.n_events()) {
        return;
    }
    recorder.switching(t, x_after, sys);
    for tr in sys.last_transitions() {
        recorder.transition(t, x_after, tr);
    }
}

/// Makes a [`ContactRecorder`] an integrator [`Observer`](integrator::Observer) of any [`HostsRotor`] system:
/// accepted steps go to [`ContactRecorder::step`], switching times to
/// [`record_contacts`].
macro_rules! contact_observer {
    ($recorder:ty) => {
        impl<S: $crate::run::HostsRotor> integrator::Observer<S> for $recorder {
            fn on_accepted(&mut self, t0: f64, x0: &[f64], t1: f64, x1: &[f64], _system: &S) {
                $crate::run::ContactRecorder::step(self, t0, x0, t1, x1);
            }

            fn on_event(
                &mut self,
                t: f64,
                _x_before: &[f64],
                x_after: &[f64],
                fired: &[usize],
                system: &S,
            ) {
                $crate::run::record_contacts(self, t, x_after, fired, system);
            }
        }
    };
}
pub(crate) use contact_observer;

contact_observer!(ContactLog);
