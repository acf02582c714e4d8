//! What the main run evaluates: a run through a wrapper system that counts the calls of
//! the field and of each kind of event-function call, and records the states (with their
//! contact modes) each was made at. [`crate::field_cost`] times those calls alone on the
//! recorded states. The wrapper changes nothing in the run: its counters
//! ([`Census::stats`]) are those of the plain run, which the bench checks.

use std::cell::{Cell, RefCell};

use anyhow::{Result, ensure};
use integrator::{Direction, EventAction, HybridSystem, Integrator, Method, Stats};
use model::state::ROTOR_DIM;
use model::{ContactMode, Params, RotorSystem};

/// How many visited states of each kind of call are kept.
pub const N_SAMPLES: usize = 4096;
/// In how many runs of consecutive visits, evenly spread over the run, they are kept.
pub const N_CHUNKS: usize = 16;

/// A state the integrator evaluated something at, with the contact modes in force.
#[derive(Clone, Debug)]
struct Visit {
    x: [f64; ROTOR_DIM],
    dx: [f64; ROTOR_DIM],
    modes: Vec<ContactMode>,
    /// For a call of one event function: its index, and whether its rate was asked for.
    which: (usize, bool),
}

/// The rotor system with call counters and a record of the states of every call.
struct Recording {
    inner: RotorSystem,
    rhs_calls: Cell<u64>,
    event_calls: Cell<u64>,
    rate_calls: Cell<u64>,
    both_calls: Cell<u64>,
    single_calls: Cell<u64>,
    rhs_visits: RefCell<Vec<Visit>>,
    event_visits: RefCell<Vec<Visit>>,
    single_visits: RefCell<Vec<Visit>>,
}

impl Recording {
    /// Counts one call on `count` and records its state, rate and event function.
    fn record(
        &self,
        count: &Cell<u64>,
        to: &RefCell<Vec<Visit>>,
        x: &[f64],
        dx: &[f64],
        which: (usize, bool),
    ) {
        count.set(count.get() + 1);
        let mut v = Visit {
            x: [0.0; ROTOR_DIM],
            dx: [0.0; ROTOR_DIM],
            modes: self.inner.modes().to_vec(),
            which,
        };
        v.x.copy_from_slice(&x[..ROTOR_DIM]);
        v.dx[..dx.len().min(ROTOR_DIM)].copy_from_slice(&dx[..dx.len().min(ROTOR_DIM)]);
        to.borrow_mut().push(v);
    }
}

/// `fn name(&self, args) -> ret { self.inner.name(args) }` for each method listed.
macro_rules! forward {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(fn $name(&self, $($arg: $ty),*) -> $ret { self.inner.$name($($arg),*) })*
    };
}

impl HybridSystem for Recording {
    forward! {
        dim() -> usize;
        n_events() -> usize;
        direction(i: usize) -> Direction;
        switches(i: usize) -> bool;
        mode_key() -> u64;
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx);
        self.record(&self.rhs_calls, &self.rhs_visits, x, dx, (0, false));
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.inner.events(t, x, g);
        self.event_calls.set(self.event_calls.get() + 1);
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        self.inner.event_rates(t, x, dx, dg);
        self.record(&self.rate_calls, &self.event_visits, x, dx, (0, false));
    }
    fn events_and_rates(&self, t: f64, x: &[f64], dx: &[f64], g: &mut [f64], dg: &mut [f64]) {
        self.inner.events_and_rates(t, x, dx, g, dg);
        self.record(&self.both_calls, &self.event_visits, x, dx, (0, false));
    }
    fn event(&self, i: usize, t: f64, x: &[f64], scratch: &mut [f64]) -> f64 {
        self.record(&self.single_calls, &self.single_visits, x, &[], (i, false));
        self.inner.event(i, t, x, scratch)
    }
    fn event_rate(&self, i: usize, t: f64, x: &[f64], dx: &[f64], scratch: &mut [f64]) -> f64 {
        self.record(&self.single_calls, &self.single_visits, x, dx, (i, true));
        self.inner.event_rate(i, t, x, dx, scratch)
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        self.inner.on_events(t, x, fired)
    }
}

/// Visited states in one flat layout: state, rate and contact modes of each sample.
#[derive(Clone, Debug)]
pub struct Samples {
    /// The states.
    pub x: Vec<[f64; ROTOR_DIM]>,
    /// The rates handed to the call (zero where it took none).
    pub dx: Vec<[f64; ROTOR_DIM]>,
    /// The contact modes in force, `n_contacts` a sample.
    modes: Vec<ContactMode>,
    /// For a call of one event function: its index, and whether its rate was asked for.
    pub which: Vec<(usize, bool)>,
    n_contacts: usize,
}

impl Samples {
    /// How many samples there are.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// The contact modes of sample `i`.
    pub fn modes(&self, i: usize) -> &[ContactMode] {
        &self.modes[i * self.n_contacts..(i + 1) * self.n_contacts]
    }
}

/// [`N_CHUNKS`] runs of consecutive visits, evenly spread over the run, [`N_SAMPLES`]
/// visits in all: consecutive calls keep the run's mode sequence (and so its branch
/// pattern).
fn chunks(v: Vec<Visit>, n_contacts: usize) -> Samples {
    let len = N_SAMPLES / N_CHUNKS;
    let mut out = Samples {
        x: Vec::with_capacity(N_SAMPLES),
        dx: Vec::with_capacity(N_SAMPLES),
        modes: Vec::with_capacity(N_SAMPLES * n_contacts),
        which: Vec::with_capacity(N_SAMPLES),
        n_contacts,
    };
    let span = v.len().saturating_sub(len);
    for c in 0..N_CHUNKS {
        let start = span * c / (N_CHUNKS - 1);
        for s in v.iter().skip(start).take(len) {
            out.x.push(s.x);
            out.dx.push(s.dx);
            out.modes.extend_from_slice(&s.modes);
            out.which.push(s.which);
        }
    }
    out
}

/// What the instrumented run saw.
#[derive(Clone, Debug)]
pub struct Census {
    /// The integrator's counters (those of the plain run).
    pub stats: Stats,
    /// Calls of `HybridSystem::events`.
    pub event_calls: u64,
    /// Calls of `HybridSystem::event_rates`.
    pub rate_calls: u64,
    /// Calls of `HybridSystem::events_and_rates`.
    pub both_calls: u64,
    /// Calls of one event function or its rate (`event`, `event_rate`).
    pub single_calls: u64,
    /// States of field evaluations.
    pub rhs_samples: Samples,
    /// States of `event_rates` and `events_and_rates` calls.
    pub event_samples: Samples,
    /// States of calls of one event function or its rate.
    pub single_samples: Samples,
}

/// Runs the rotor of `p` at tolerances `tol` from rest to `t_end` through the recording
/// wrapper. Fails if the field calls counted differ from `Stats::rhs_evals`.
pub fn census(p: &Params, tol: (f64, f64), t_end: f64) -> Result<Census> {
    let sys = crate::run::rotor_system(p);
    let nc = sys.rotor().n_contacts();
    let rec = Recording {
        inner: sys,
        rhs_calls: Cell::new(0),
        event_calls: Cell::new(0),
        rate_calls: Cell::new(0),
        both_calls: Cell::new(0),
        single_calls: Cell::new(0),
        rhs_visits: RefCell::default(),
        event_visits: RefCell::default(),
        single_visits: RefCell::default(),
    };
    let settings = crate::run::settings(tol);
    let mut it = Integrator::new(rec, Method::Dop853, settings, 0.0, &p.initial)?;
    it.integrate(t_end, &mut ())?;
    let stats = it.stats();
    let rec = it.into_system();
    ensure!(
        rec.rhs_calls.get() == stats.rhs_evals,
        "Stats.rhs_evals ({}) differs from the rhs calls counted ({})",
        stats.rhs_evals,
        rec.rhs_calls.get()
    );
    Ok(Census {
        stats,
        event_calls: rec.event_calls.get(),
        rate_calls: rec.rate_calls.get(),
        both_calls: rec.both_calls.get(),
        single_calls: rec.single_calls.get(),
        rhs_samples: chunks(rec.rhs_visits.into_inner(), nc),
        event_samples: chunks(rec.event_visits.into_inner(), nc),
        single_samples: chunks(rec.single_visits.into_inner(), nc),
    })
}
