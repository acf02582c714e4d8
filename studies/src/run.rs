//! Running the rotor through the integrator: solver choice, the event log.

use clap::{Args, ValueEnum};
use integrator::{Integrator, Method, Observer, Settings};
use model::{Params, Rotor, RotorSystem};

/// The embedded Runge-Kutta pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Hairer's DOP853 (order 8, dense output of order 7).
    Dop853,
    /// Dormand-Prince 5(4).
    Dp5,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::Dop853 => Method::Dop853,
            MethodArg::Dp5 => Method::Dopri5,
        }
    }
}

/// Solver options shared by the studies.
#[derive(Args, Debug, Clone)]
pub struct SolverArgs {
    /// Runge-Kutta pair.
    #[arg(long, value_enum, default_value_t = MethodArg::Dop853)]
    pub method: MethodArg,
    /// Relative tolerance.
    #[arg(long, default_value_t = 1e-10)]
    pub rtol: f64,
    /// Absolute tolerance.
    #[arg(long, default_value_t = 1e-12)]
    pub atol: f64,
}

impl SolverArgs {
    /// The integrator settings these options give.
    pub fn settings(&self) -> Settings {
        Settings::with_tolerances(self.rtol, self.atol)
    }
}

/// The rotor system of a parameter set and its initial state.
pub fn rotor_system(p: &Params) -> (RotorSystem, Vec<f64>) {
    let x0 = p.initial.to_vec();
    (RotorSystem::new(Rotor::from_params(p), &x0), x0)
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
