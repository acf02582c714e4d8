//! Ready-made observers: an event log, a sampler of the dense output, and a conformance
//! check of a system's event shortcuts along a run ([`EventConsistency`]).
//!
//! ```text
//!     EventLog:  [(t_k, fired_k, x(t_k-), x(t_k+))],       Sampler:  [(s_j, x(s_j))],
//! ```
//!
//! the latter for a sorted list of sample times `s_j`, each taken from the continuous
//! extension of the step that covers it. Both store what they record (they allocate as
//! they grow); the integrator itself stores nothing.

use crate::integrator::Observer;
use crate::system::{HybridSystem, check_event_consistency};
use crate::tableau::DenseOutput;

/// One switching time as seen by [`EventLog`].
#[derive(Clone, Debug, PartialEq)]
pub struct EventRecord {
    /// Event time.
    pub t: f64,
    /// The events that fired, increasing order.
    pub fired: Vec<usize>,
    /// The located state before the reset.
    pub x_before: Vec<f64>,
    /// The state after the reset.
    pub x_after: Vec<f64>,
}

/// Records every switching time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventLog {
    /// The records, in time order.
    pub records: Vec<EventRecord>,
}

impl<S: ?Sized> Observer<S> for EventLog {
    fn on_event(
        &mut self,
        t: f64,
        x_before: &[f64],
        x_after: &[f64],
        fired: &[usize],
        _system: &S,
    ) {
        self.records.push(EventRecord {
            t,
            fired: fired.to_vec(),
            x_before: x_before.to_vec(),
            x_after: x_after.to_vec(),
        });
    }
}

/// Samples the trajectory at given times (sorted ascending) from the dense output.
///
/// At an event time the sample is the located state before the reset.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sampler {
    times: Vec<f64>,
    next: usize,
    /// The samples taken so far, `(t, x(t))`.
    pub samples: Vec<(f64, Vec<f64>)>,
}

impl Sampler {
    /// A sampler for `times` (sorted into ascending order).
    pub fn new(mut times: Vec<f64>) -> Self {
        times.sort_by(f64::total_cmp);
        Sampler {
            times,
            next: 0,
            samples: Vec::new(),
        }
    }

    /// A sampler at `t0, t0 + dt, ...` up to and including `t1` (within rounding).
    pub fn uniform(t0: f64, t1: f64, dt: f64) -> Self {
        let n = if dt > 0.0 && t1 >= t0 {
            ((t1 - t0) / dt + 1e-9).floor() as usize
        } else {
            0
        };
        Sampler::new((0..=n).map(|k| t0 + k as f64 * dt).collect())
    }
}

impl<S: ?Sized> Observer<S> for Sampler {
    fn on_step(&mut self, dense: &DenseOutput, _system: &S) {
        while let Some(&t) = self.times.get(self.next) {
            if t < dense.t_start() {
                // Before the integration started: never reachable.
                self.next += 1;
                continue;
            }
            if t > dense.t_end() {
                break;
            }
            let mut x = vec![0.0; dense.dim()];
            if dense.eval(t, &mut x).is_ok() {
                self.samples.push((t, x));
            }
            self.next += 1;
        }
    }
}

/// Runs [`check_event_consistency`] at the end of every accepted step and keeps the
/// first mismatch: a conformance test for a system (or a wrapper around one) through
/// every mode a run visits. It allocates at each check: for tests, not production runs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventConsistency {
    /// Steps checked.
    pub checked: usize,
    /// The first mismatch found, with its step time.
    pub failure: Option<String>,
}

impl<S: HybridSystem> Observer<S> for EventConsistency {
    fn on_accepted(&mut self, _t0: f64, _x0: &[f64], t1: f64, x1: &[f64], system: &S) {
        self.checked += 1;
        if self.failure.is_none() {
            self.failure = check_event_consistency(system, t1, x1).err();
        }
    }
}
