//! The driver: adaptive (or fixed) steps, event location, mode switches, restarts.
//!
//! Between events the state follows the current mode's field, `x' = f_m(t, x)`. When an
//! accepted step `[t_n, t_n + h]` contains a crossing, the step is cut at the earliest
//! root `t*` (far side), the system handles the events,
//!
//! ```text
//!     (m+, x+) = on_events(t*, x(t*)),
//! ```
//!
//! and integration restarts from `(t*, x+)` in mode `m+`: `f` and `g` are re-evaluated
//! there (FSAL is always invalidated at an event, as the field may have changed).

use crate::error::Error;
use crate::events::detect::EventScanner;
use crate::settings::Settings;
use crate::step_control::{ErrorWeights, PiController, error_norm, initial_step};
use crate::stepper::Stepper;
use crate::system::{EventAction, HybridSystem};
use crate::tableau::{DenseOutput, Method};

/// Why [`Integrator::step`] returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepOutcome {
    /// One step was accepted and ended at `t` without events.
    Step {
        /// The time reached.
        t: f64,
    },
    /// Events fired at `t` (indices in [`Integrator::fired`]); integration continues from
    /// the state the system returned.
    Events {
        /// The event time (far side of the crossing).
        t: f64,
    },
    /// The stop time was reached (no event before it).
    ReachedStop {
        /// The stop time.
        t: f64,
    },
    /// An event asked to stop ([`EventAction::Stop`]); further calls return this again
    /// until [`Integrator::resume`].
    Terminated {
        /// The event time.
        t: f64,
    },
}

/// How [`Integrator::integrate`] ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrateOutcome {
    /// The end time was reached.
    Reached {
        /// The end time.
        t: f64,
    },
    /// A terminal event stopped the integration.
    Terminated {
        /// The event time.
        t: f64,
    },
}

/// Work counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Calls of [`HybridSystem::rhs`] made by the integrator.
    pub rhs_evals: u64,
    /// Calls of [`HybridSystem::events`] or [`HybridSystem::event_rates`].
    pub event_evals: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Calls of [`HybridSystem::on_events`] (switching times).
    pub event_calls: u64,
    /// Events fired in total (an `on_events` call may fire several).
    pub fired_events: u64,
}

/// Receives the trajectory from [`Integrator::integrate`]. Every method defaults to a
/// no-op; `()` is the observer that observes nothing.
pub trait Observer<S: ?Sized> {
    /// After each accepted step: `dense` covers `[dense.t_start(), dense.t_end()]` (cut at
    /// the event time if the step ended in an event) and can be sampled anywhere in it.
    /// Not called when dense output is off (`Settings::dense_output = false` and no events).
    fn on_step(&mut self, _dense: &DenseOutput, _system: &S) {}

    /// After each accepted step, with its start `(t0, x0)` and end `(t1, x1)` (the end is
    /// the located state before the reset when the step ended in an event). Called for
    /// every step, with or without dense output; nothing is computed for it.
    fn on_accepted(&mut self, _t0: f64, _x0: &[f64], _t1: f64, _x1: &[f64], _system: &S) {}

    /// After each switching time `t`: the located state before the reset, the state after
    /// it, the events that fired (increasing order), and the system in its new mode.
    fn on_event(
        &mut self,
        _t: f64,
        _x_before: &[f64],
        _x_after: &[f64],
        _fired: &[usize],
        _system: &S,
    ) {
    }
}

impl<S: ?Sized> Observer<S> for () {}

/// Two observers side by side, both called in order.
impl<S: ?Sized, A: Observer<S>, B: Observer<S>> Observer<S> for (A, B) {
    fn on_step(&mut self, dense: &DenseOutput, system: &S) {
        self.0.on_step(dense, system);
        self.1.on_step(dense, system);
    }
    fn on_accepted(&mut self, t0: f64, x0: &[f64], t1: f64, x1: &[f64], system: &S) {
        self.0.on_accepted(t0, x0, t1, x1, system);
        self.1.on_accepted(t0, x0, t1, x1, system);
    }
    fn on_event(&mut self, t: f64, x_before: &[f64], x_after: &[f64], fired: &[usize], system: &S) {
        self.0.on_event(t, x_before, x_after, fired, system);
        self.1.on_event(t, x_before, x_after, fired, system);
    }
}

/// The step size last proposed in each of the most recently visited modes (keyed by
/// [`HybridSystem::mode_key`]); a fixed-size table, least recently stored entry replaced.
#[derive(Clone, Copy, Debug, Default)]
struct StepMemory {
    entries: [(u64, f64); 8],
    len: usize,
    next: usize,
}

impl StepMemory {
    fn remember(&mut self, key: u64, h: f64) {
        if let Some(e) = self.entries[..self.len].iter_mut().find(|e| e.0 == key) {
            e.1 = h;
            return;
        }
        if self.len < self.entries.len() {
            self.entries[self.len] = (key, h);
            self.len += 1;
        } else {
            self.entries[self.next] = (key, h);
            self.next = (self.next + 1) % self.entries.len();
        }
    }

    fn recall(&self, key: u64) -> Option<f64> {
        self.entries[..self.len]
            .iter()
            .find(|e| e.0 == key)
            .map(|e| e.1)
    }
}

/// An event-driven integrator of a [`HybridSystem`].
///
/// Only forward integration is supported. All buffers are allocated in
/// [`new`](Integrator::new); taking steps does not allocate.
#[derive(Debug)]
pub struct Integrator<S: HybridSystem> {
    system: S,
    method: Method,
    settings: Settings,
    weights: ErrorWeights,
    t: f64,
    x: Vec<f64>,
    stepper: Stepper,
    /// `stepper.k[0] == f(t, x)` and `g == g(t, x)` in the current mode.
    fresh: bool,
    g: Vec<f64>,
    dense: DenseOutput,
    scanner: EventScanner,
    controller: PiController,
    h: f64,
    last_rejected: bool,
    x_before: Vec<f64>,
    /// The step size last settled on in recently visited modes.
    h_memory: StepMemory,
    /// Start of the last accepted step.
    x_start: Vec<f64>,
    /// State at an observed event, and a scratch copy handed to the system.
    x_obs: Vec<f64>,
    x_obs_scratch: Vec<f64>,
    t_start: f64,
    terminated: bool,
    zeno_last: f64,
    zeno_count: usize,
    own_rhs_evals: u64,
    own_event_evals: u64,
    accepted: u64,
    rejected: u64,
    event_calls: u64,
    fired_events: u64,
}

fn check_state(x: &[f64], dim: usize) -> Result<(), Error> {
    if x.len() != dim {
        return Err(Error::StateLength {
            expected: dim,
            got: x.len(),
        });
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFiniteState {
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}

impl<S: HybridSystem> Integrator<S> {
    /// Sets up the integration of `system` from `(t0, x0)`.
    ///
    /// Validates the settings and the initial state, evaluates `f` and `g` at the start
    /// and selects the initial step. Events with `g(t0) = 0` do not fire.
    pub fn new(
        system: S,
        method: Method,
        settings: Settings,
        t0: f64,
        x0: &[f64],
    ) -> Result<Self, Error> {
        let dim = system.dim();
        let n_ev = system.n_events();
        settings.validate(dim)?;
        if !t0.is_finite() {
            return Err(Error::NonFiniteTime(t0));
        }
        check_state(x0, dim)?;
        let tab = method.tableau();
        let n_err = settings.error_dim.unwrap_or(dim);
        let mut it = Integrator {
            method,
            weights: ErrorWeights::new(&settings.rtol, &settings.atol, n_err),
            t: t0,
            x: x0.to_vec(),
            stepper: Stepper::new(tab, dim),
            fresh: false,
            g: vec![0.0; n_ev],
            dense: DenseOutput::new(dim, tab.n_dense_terms()),
            scanner: EventScanner::new(dim, n_ev, settings.event_subintervals),
            controller: PiController::new(tab.error_order, &settings),
            h: 0.0,
            last_rejected: false,
            x_before: vec![0.0; dim],
            h_memory: StepMemory::default(),
            x_start: vec![0.0; dim],
            x_obs: vec![0.0; dim],
            x_obs_scratch: vec![0.0; dim],
            t_start: t0,
            terminated: false,
            zeno_last: f64::NEG_INFINITY,
            zeno_count: 0,
            own_rhs_evals: 0,
            own_event_evals: 0,
            accepted: 0,
            rejected: 0,
            event_calls: 0,
            fired_events: 0,
            settings,
            system,
        };
        it.refresh();
        it.h = match (it.settings.fixed_step, it.settings.h_init) {
            (Some(h), _) | (None, Some(h)) => h,
            (None, None) => {
                let (mut y1, mut f1) = (vec![0.0; dim], vec![0.0; dim]);
                it.own_rhs_evals += 1;
                initial_step(
                    &it.system,
                    t0,
                    &it.x,
                    it.stepper.k(0),
                    tab.order,
                    &it.settings,
                    n_err,
                    &mut y1,
                    &mut f1,
                )
            }
        };
        Ok(it)
    }

    /// Re-evaluates `f` and `g` at the current state in the current mode if needed.
    fn refresh(&mut self) {
        if !self.fresh {
            self.system.rhs(self.t, &self.x, self.stepper.k_mut(0));
            self.system.events(self.t, &self.x, &mut self.g);
            self.own_rhs_evals += 1;
            self.own_event_evals += 1;
            self.fresh = true;
        }
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state (after the reset, if the last step ended in events).
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// The located state before the reset at the last switching time.
    pub fn state_before_events(&self) -> &[f64] {
        &self.x_before
    }

    /// The events that fired at the last switching time (increasing order).
    pub fn fired(&self) -> &[usize] {
        &self.scanner.fired
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The system, mutably. The field and the event functions are re-evaluated before the
    /// next step, so a mode or parameter change made here takes effect cleanly.
    pub fn system_mut(&mut self) -> &mut S {
        self.fresh = false;
        self.scanner.invalidate_rates();
        &mut self.system
    }

    /// Gives the system back.
    pub fn into_system(self) -> S {
        self.system
    }

    /// The method in use.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The settings in use.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The step size the controller proposes for the next step.
    pub fn next_step_size(&self) -> f64 {
        self.h
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        Stats {
            rhs_evals: self.stepper.rhs_evals + self.own_rhs_evals,
            event_evals: self.scanner.evals() + self.own_event_evals,
            accepted_steps: self.accepted,
            rejected_steps: self.rejected,
            event_calls: self.event_calls,
            fired_events: self.fired_events,
        }
    }

    /// The continuous extension of the last accepted step, if there is one.
    pub fn dense_output(&self) -> Option<&DenseOutput> {
        self.dense.is_ready().then_some(&self.dense)
    }

    /// The last step's interpolated state at `t`.
    pub fn dense_eval(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.dense.eval(t, out)
    }

    /// The last step's interpolated time derivative at `t`.
    pub fn dense_eval_derivative(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.dense.eval_derivative(t, out)
    }

    /// Restarts from a new state `(t, x)` (e.g. a shooting iterate), keeping the step size.
    pub fn restart(&mut self, t: f64, x: &[f64]) -> Result<(), Error> {
        if !t.is_finite() {
            return Err(Error::NonFiniteTime(t));
        }
        check_state(x, self.x.len())?;
        self.t = t;
        self.x.copy_from_slice(x);
        self.fresh = false;
        self.scanner.invalidate_rates();
        self.terminated = false;
        self.dense.invalidate();
        self.zeno_count = 0;
        self.zeno_last = f64::NEG_INFINITY;
        Ok(())
    }

    /// Clears the terminated state after an [`EventAction::Stop`], to integrate on.
    pub fn resume(&mut self) {
        self.terminated = false;
    }

    /// Takes one step towards `t_stop` (never past it) and says why it returned.
    pub fn step(&mut self, t_stop: f64) -> Result<StepOutcome, Error> {
        let mut budget = self.settings.max_steps;
        self.step_with_budget(t_stop, &mut budget, &mut ())
    }

    /// Integrates to `t_end`, reporting accepted steps and events to `observer`.
    pub fn integrate<O: Observer<S>>(
        &mut self,
        t_end: f64,
        observer: &mut O,
    ) -> Result<IntegrateOutcome, Error> {
        let mut budget = self.settings.max_steps;
        if self.terminated {
            return Ok(IntegrateOutcome::Terminated { t: self.t });
        }
        if t_end.is_nan() || t_end < self.t {
            return Err(Error::BackwardStop {
                t: self.t,
                t_stop: t_end,
            });
        }
        while self.t < t_end {
            let outcome = self.step_with_budget(t_end, &mut budget, observer)?;
            if self.settings.dense_output && self.dense.is_ready() {
                observer.on_step(&self.dense, &self.system);
            }
            match outcome {
                StepOutcome::Step { t } | StepOutcome::ReachedStop { t } => {
                    observer.on_accepted(self.t_start, &self.x_start, t, &self.x, &self.system);
                }
                StepOutcome::Events { t } | StepOutcome::Terminated { t } => {
                    observer.on_accepted(
                        self.t_start,
                        &self.x_start,
                        t,
                        &self.x_before,
                        &self.system,
                    );
                    observer.on_event(
                        t,
                        &self.x_before,
                        &self.x,
                        &self.scanner.fired,
                        &self.system,
                    );
                    if let StepOutcome::Terminated { t } = outcome {
                        return Ok(IntegrateOutcome::Terminated { t });
                    }
                }
            }
        }
        Ok(IntegrateOutcome::Reached { t: self.t })
    }

    fn step_with_budget<O: Observer<S>>(
        &mut self,
        t_stop: f64,
        budget: &mut usize,
        observer: &mut O,
    ) -> Result<StepOutcome, Error> {
        if t_stop.is_nan() || t_stop < self.t {
            return Err(Error::BackwardStop { t: self.t, t_stop });
        }
        if self.terminated {
            return Ok(StepOutcome::Terminated { t: self.t });
        }
        if t_stop == self.t {
            return Ok(StepOutcome::ReachedStop { t: self.t });
        }
        self.refresh();
        let t = self.t;
        let remaining = t_stop - t;
        let h_floor = self.settings.h_min.max(16.0 * f64::EPSILON * t.abs());
        // Take steps until one is accepted.
        let (h, last) = loop {
            if *budget == 0 {
                return Err(Error::MaxStepsExceeded {
                    t,
                    max_steps: self.settings.max_steps,
                });
            }
            *budget -= 1;
            let (h, last) = match self.settings.fixed_step {
                Some(hf) if hf * (1.0 + 1e-9) >= remaining => (remaining, true),
                Some(hf) => (hf, false),
                None => {
                    let h = self.h.min(self.settings.h_max);
                    if t + 1.01 * h >= t_stop {
                        (remaining, true)
                    } else {
                        (h, false)
                    }
                }
            };
            if self.settings.fixed_step.is_none() && h < h_floor && !last {
                return Err(Error::StepSizeUnderflow {
                    t,
                    h,
                    h_min: h_floor,
                });
            }
            self.stepper.step(&self.system, t, &self.x, h);
            if self.settings.fixed_step.is_some() {
                if self.stepper.y_new().iter().any(|v| !v.is_finite()) {
                    return Err(Error::NonFiniteStep { t, h });
                }
                break (h, last);
            }
            let err = error_norm(&self.stepper, h, &self.weights);
            let (accepted, h_new) = self.controller.decide(err, h, self.last_rejected);
            if accepted {
                // A step shortened to hit t_stop says little about the next one.
                if !last || h_new > self.h {
                    self.h = h_new;
                    self.h_memory.remember(self.system.mode_key(), self.h);
                }
                self.last_rejected = false;
                break (h, last);
            }
            self.rejected += 1;
            self.last_rejected = true;
            self.h = h_new;
            if h_new < h_floor {
                return Err(Error::StepSizeUnderflow {
                    t,
                    h: h_new,
                    h_min: h_floor,
                });
            }
        };
        self.accepted += 1;
        let t_new = if last { t_stop } else { t + h };
        let n_main = self.stepper.tab.n_main;
        let n_ev = self.g.len();

        // Events first on the step ends alone; the dense output (and DOP853's extra
        // stages) only when a crossing may lie inside or an observer wants it.
        let clear = n_ev == 0
            || self.scanner.screen(
                &self.system,
                t,
                &self.x,
                self.stepper.k(0),
                &self.g,
                t_new,
                self.stepper.y_new(),
                self.stepper.k(n_main),
                self.settings.hidden_crossings,
            );
        if !clear || self.settings.dense_output {
            self.stepper.extra_stages(&self.system, t, h);
            self.dense.build(&self.stepper, t, h);
            self.dense.truncate(t_new);
        } else {
            self.dense.invalidate();
        }
        self.x_start.copy_from_slice(&self.x);
        self.t_start = t;

        let event = if clear {
            None
        } else {
            self.scanner.scan(
                &self.system,
                &self.dense,
                &self.g,
                self.settings.hidden_crossings,
                self.settings.event_time_tol,
            )
        };

        // Observed events: handed over in time order, without cutting the step.
        for k in 0..self.scanner.observed.len() {
            let (t_obs, i) = self.scanner.observed[k];
            self.dense.eval_unchecked(t_obs, &mut self.x_obs);
            self.x_obs_scratch.copy_from_slice(&self.x_obs);
            self.system
                .on_events(t_obs, &mut self.x_obs_scratch, std::slice::from_ref(&i));
            self.fired_events += 1;
            observer.on_event(
                t_obs,
                &self.x_obs,
                &self.x_obs,
                std::slice::from_ref(&i),
                &self.system,
            );
        }

        let Some(t_event) = event else {
            self.t = t_new;
            self.x.copy_from_slice(self.stepper.y_new());
            self.stepper.fsal();
            self.g.copy_from_slice(&self.scanner.g_end);
            return Ok(if last {
                StepOutcome::ReachedStop { t: t_new }
            } else {
                StepOutcome::Step { t: t_new }
            });
        };

        // Cut the step at the event, hand the events to the system, restart.
        self.dense.truncate(t_event);
        self.dense.eval_unchecked(t_event, &mut self.x_before);
        self.x.copy_from_slice(&self.x_before);
        let key_before = self.system.mode_key();
        let action = self
            .system
            .on_events(t_event, &mut self.x, &self.scanner.fired);
        let key_after = self.system.mode_key();
        if key_after != key_before
            && self.settings.fixed_step.is_none()
            && let Some(h) = self.h_memory.recall(key_after)
        {
            self.h = h;
        }
        self.t = t_event;
        self.event_calls += 1;
        self.fired_events += self.scanner.fired.len() as u64;
        if let Some(index) = self.x.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteReset {
                t: t_event,
                index,
                value: self.x[index],
            });
        }
        self.fresh = false;
        self.scanner.invalidate_rates();
        self.refresh();

        let window = self.settings.zeno_window * t_event.abs().max(1.0);
        if t_event - self.zeno_last <= window {
            self.zeno_count += 1;
        } else {
            self.zeno_count = 1;
        }
        self.zeno_last = t_event;
        if self.zeno_count >= self.settings.zeno_max_events {
            return Err(Error::Zeno {
                t: t_event,
                count: self.zeno_count,
                window,
            });
        }

        match action {
            EventAction::Continue => Ok(StepOutcome::Events { t: t_event }),
            EventAction::Stop => {
                self.terminated = true;
                Ok(StepOutcome::Terminated { t: t_event })
            }
        }
    }
}
