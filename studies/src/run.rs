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
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventLog {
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

impl EventLog {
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

impl Observer<RotorSystem> for EventLog {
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

/// Samples the trajectory at evenly spaced times from the dense output (row-major
/// `[n, 1 + dim]`: time, then the state).
#[derive(Clone, Debug)]
pub struct Sampler {
    next: f64,
    dt: f64,
    t_end: f64,
    buf: Vec<f64>,
    /// The samples, row-major `[n, 1 + dim]`.
    pub rows: Vec<f64>,
}

impl Sampler {
    /// Samples every `dt` from `t0` to `t_end` inclusive.
    pub fn new(t0: f64, t_end: f64, dt: f64, dim: usize) -> Self {
        Sampler {
            next: t0,
            dt,
            t_end,
            buf: vec![0.0; dim],
            rows: Vec::new(),
        }
    }
    /// Number of samples taken.
    pub fn len(&self) -> usize {
        self.rows.len() / (1 + self.buf.len())
    }
    /// Whether no sample was taken.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
    /// Take the samples that fall in one step's dense output.
    pub fn on_dense(&mut self, dense: &integrator::DenseOutput) {
        while self.next <= dense.t_end() && self.next <= self.t_end * (1.0 + 1e-15) {
            let t = self.next.max(dense.t_start());
            if dense.eval(t, &mut self.buf).is_ok() {
                self.rows.push(t);
                self.rows.extend_from_slice(&self.buf);
            }
            self.next += self.dt;
        }
    }
}

/// An event log and, optionally, evenly spaced samples.
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    /// The event log.
    pub events: EventLog,
    /// The samples, if asked for.
    pub samples: Option<Sampler>,
}

impl Observer<RotorSystem> for Recorder {
    fn on_step(&mut self, dense: &integrator::DenseOutput, _system: &RotorSystem) {
        if let Some(s) = self.samples.as_mut() {
            s.on_dense(dense);
        }
    }
    fn on_event(
        &mut self,
        t: f64,
        x_before: &[f64],
        x_after: &[f64],
        fired: &[usize],
        system: &RotorSystem,
    ) {
        self.events.on_event(t, x_before, x_after, fired, system);
    }
}
