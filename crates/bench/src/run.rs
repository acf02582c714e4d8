//! One run of our integrator, timed: DOP853 on the rotor from rest, every contact
//! transition logged. The wall time is that of `Integrator::integrate` alone, from its
//! call to its return, the log's pushes included and the set-up excluded.

use std::time::Instant;

use anyhow::{Context, Result, ensure};
use integrator::{Integrator, Method, Observer, Settings, Stats};
use model::{EventKind, Params, RotorSystem, Transition};

/// Every contact transition of a run with the state after it, as the studies' event log
/// keeps them (so that the run pays the same for its log).
#[derive(Clone, Debug, Default)]
pub struct TransitionLog {
    /// The time of each transition and the transition.
    pub events: Vec<(f64, Transition)>,
    /// The state after each transition, row after row.
    pub states: Vec<f64>,
}

impl TransitionLog {
    /// How many transitions were logged.
    pub fn len(&self) -> usize {
        self.events.len()
    }
    /// Whether nothing was logged.
    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }
    /// How many transitions of `kind` were logged.
    pub fn count(&self, kind: EventKind) -> usize {
        self.events.iter().filter(|(_, e)| e.kind == kind).count()
    }
    /// The time of the first onset at a pin (not the ring).
    pub fn first_pin_onset(&self) -> Option<f64> {
        let pin_onset = |e: &Transition| e.kind == EventKind::Onset && e.contact >= 0;
        self.events.iter().find(|(_, e)| pin_onset(e)).map(|e| e.0)
    }
}

impl Observer<RotorSystem> for TransitionLog {
    fn on_event(&mut self, t: f64, _: &[f64], x: &[f64], _: &[usize], system: &RotorSystem) {
        for &e in system.last_transitions() {
            self.events.push((t, e));
            self.states.extend_from_slice(x);
        }
    }
}

/// The rotor system of `p` in the contact modes of its initial state.
pub fn rotor_system(p: &Params) -> RotorSystem {
    RotorSystem::new(model::Rotor::from_params(p), &p.initial)
}

/// DOP853's settings at tolerances `(rtol, atol)`, without dense output (the event log
/// needs none: it is built only for steps with an event).
pub fn settings((rtol, atol): (f64, f64)) -> Settings {
    Settings {
        dense_output: false,
        ..Settings::with_tolerances(rtol, atol)
    }
}

/// An integrator on the rotor of `p` from `p.initial` at `tau = 0` ([`settings`]).
pub fn rotor_integrator(p: &Params, tol: (f64, f64)) -> Result<Integrator<RotorSystem>> {
    let it = Integrator::new(
        rotor_system(p),
        Method::Dop853,
        settings(tol),
        0.0,
        &p.initial,
    )?;
    Ok(it)
}

/// One run of our integrator.
#[derive(Clone, Debug)]
pub struct OurRun {
    /// Wall time of the integration in seconds.
    pub wall: f64,
    /// The integrator's work counters.
    pub stats: Stats,
    /// Every contact transition.
    pub log: TransitionLog,
    /// The state at the end.
    pub state: Vec<f64>,
}

/// Integrates the rotor of `p` at tolerances `tol` from rest to `t_end`, timed.
pub fn run_ours(p: &Params, tol: (f64, f64), t_end: f64) -> Result<OurRun> {
    let mut it = rotor_integrator(p, tol)?;
    let mut log = TransitionLog::default();
    let start = Instant::now();
    it.integrate(t_end, &mut log)?;
    let wall = start.elapsed().as_secs_f64();
    Ok(OurRun {
        wall,
        stats: it.stats(),
        log,
        state: it.state().to_vec(),
    })
}

/// [`run_ours`] `reps` times after one untimed warm-up run: the median wall time, and the
/// counters, log and state of the last run. Fails if the runs' counters differ.
pub fn time_ours(p: &Params, tol: (f64, f64), t_end: f64, reps: usize) -> Result<OurRun> {
    let warm_up = run_ours(p, tol, t_end)?;
    let mut walls = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps {
        let run = run_ours(p, tol, t_end)?;
        ensure!(
            run.stats == warm_up.stats,
            "runs differ between repetitions"
        );
        walls.push(run.wall);
        last = Some(run);
    }
    let mut run = last.context("no repetitions")?;
    run.wall = crate::median(&mut walls);
    Ok(run)
}
