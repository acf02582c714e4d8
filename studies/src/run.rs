//! Running the rotor through the integrator: solver choice, the event log.

use clap::{Args, ValueEnum};
use integrator::{Integrator, Method, Observer, Settings};
use model::{Params, RotorSystem};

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
    /// Relative tolerance (default: the study's; 1e-10 for single trajectories).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default: rtol / 100).
    #[arg(long)]
    pub atol: Option<f64>,
}

impl SolverArgs {
    /// The integrator settings these options give, with the study's default tolerance.
    pub fn settings_or(&self, default_rtol: f64) -> anyhow::Result<Settings> {
        let rtol = self.rtol.unwrap_or(default_rtol);
        let atol = self.atol.unwrap_or(rtol * 1e-2);
        for (name, v) in [("--rtol", rtol), ("--atol", atol)] {
            anyhow::ensure!(
                v.is_finite() && v > 0.0 && v < 1.0,
                "{name} must be in (0, 1), got {v}"
            );
        }
        Ok(Settings::with_tolerances(rtol, atol))
    }

    /// The integrator settings for a single trajectory (default rtol 1e-10).
    pub fn settings(&self) -> anyhow::Result<Settings> {
        self.settings_or(1e-10)
    }
}

/// The rotor system of a parameter set and its full initial state (the rotor's six, then
/// the bearing law's own states).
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
