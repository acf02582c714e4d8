//! Running the rotor through the integrator, and the log of its contact events.

use integrator::{Integrator, Method, Observer, Settings};
use model::{Params, RotorSystem};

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

impl Observer<RotorSystem> for ContactLog {
    fn on_event(
        &mut self,
        t: f64,
        _x_before: &[f64],
        x_after: &[f64],
        _fired: &[usize],
        system: &RotorSystem,
    ) {
        self.dim = x_after.len();
        for tr in system.last_transitions() {
            self.time.push(t);
            self.kind.push(tr.kind.code());
            self.contact.push(tr.contact);
            self.state.extend_from_slice(x_after);
            self.normal_force.push(tr.normal_force);
        }
    }
}
