//! The cost of one right-hand-side evaluation, and of each kind of event-function call,
//! alone: `Rotor::field` (and the rotor system's event functions) in a tight loop, behind
//! `std::hint::black_box`, on the states the main run visited with their contact modes
//! ([`crate::census`]). Each cost is the fastest batch's time per call: noise on a shared
//! machine only adds time, so the fastest batch is the least disturbed one.
//!
//! The field is timed twice: on independent states, where consecutive evaluations overlap
//! in the processor, and with each input waiting on the last output component by
//! component (`x_j + 0 dx_j`), as a Runge-Kutta stage `y + h sum a_j k_j` waits on the
//! stage before it. These are the denominators of the overhead ratio
//! ([`crate::overhead`]).

use std::hint::black_box;
use std::time::{Duration, Instant};

use integrator::HybridSystem;
use model::state::MAX_DIM;
use model::{ContactMode, Params, Rotor, RotorSystem};

use crate::census::{Census, Samples};

/// The fastest batch's time per item, in ns, of `f` applied to every sample index in
/// turn: batches of about 10 ms, for at least `budget` and at least 5 batches.
pub fn ns_per_call(samples: usize, budget: Duration, mut f: impl FnMut(usize)) -> f64 {
    if samples == 0 {
        return 0.0;
    }
    let mut pass = || (0..samples).for_each(&mut f);
    // Warm up and size a batch to about 10 ms.
    let start = Instant::now();
    let mut passes = 0usize;
    while start.elapsed() < Duration::from_millis(10) || passes == 0 {
        pass();
        passes += 1;
    }
    let mut fastest = f64::INFINITY;
    let mut batches = 0;
    let start = Instant::now();
    while start.elapsed() < budget || batches < 5 {
        let t0 = Instant::now();
        (0..passes).for_each(|_| pass());
        let ns = t0.elapsed().as_secs_f64() * 1e9 / (passes * samples) as f64;
        fastest = fastest.min(ns);
        batches += 1;
    }
    fastest
}

/// The cost in ns of one call of each kind alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitCosts {
    /// One field evaluation.
    pub rhs_ns: f64,
    /// One field evaluation whose input waits on the previous output, component by
    /// component, as a Runge-Kutta stage waits on the stage before it.
    pub rhs_dependent_ns: f64,
    /// One `events` call (all event functions).
    pub events_ns: f64,
    /// One `event_rates` call.
    pub rates_ns: f64,
    /// One `events_and_rates` call.
    pub both_ns: f64,
    /// One event function or its rate alone, as root location asks for them.
    pub single_ns: f64,
}

impl UnitCosts {
    /// The smaller of each cost.
    pub fn min(self, o: UnitCosts) -> UnitCosts {
        UnitCosts {
            rhs_ns: self.rhs_ns.min(o.rhs_ns),
            rhs_dependent_ns: self.rhs_dependent_ns.min(o.rhs_dependent_ns),
            events_ns: self.events_ns.min(o.events_ns),
            rates_ns: self.rates_ns.min(o.rates_ns),
            both_ns: self.both_ns.min(o.both_ns),
            single_ns: self.single_ns.min(o.single_ns),
        }
    }
}

/// Times `f(system, sample, state, rate)` on every sample of `s`, the system's contact
/// modes switched to the sample's first when they differ (one system, as in the run).
fn on_samples(
    sys: &mut RotorSystem,
    s: &Samples,
    budget: Duration,
    mut f: impl FnMut(&RotorSystem, usize, &[f64], &[f64]),
) -> f64 {
    ns_per_call(s.len(), budget, |i| {
        if sys.modes() != s.modes(i) {
            sys.set_modes(s.modes(i));
        }
        f(sys, i, black_box(&s.x[i][..]), black_box(&s.dx[i][..]));
    })
}

/// Each cost of [`UnitCosts`] alone on the samples of `c`, each for about `budget`.
pub fn unit_costs(p: &Params, c: &Census, budget: Duration) -> UnitCosts {
    let rotor = Rotor::from_params(p);
    let dim = rotor.dim();
    let mut dx = [0.0; MAX_DIM];
    let rs = &c.rhs_samples;
    let rhs_ns = ns_per_call(rs.len(), budget, |i| {
        rotor.field(
            black_box(&rs.x[i][..]),
            black_box(rs.modes(i)),
            &mut dx[..dim],
        );
        black_box(&dx);
    });
    // `x_j + 0 dx_j`: the same state, but component j cannot be formed before the last
    // evaluation's component j exists (a Runge-Kutta stage `y + h sum a k` has the same
    // dependency), so consecutive evaluations overlap no more than in a run.
    let zero = black_box(0.0f64);
    let mut xin = [0.0; MAX_DIM];
    let rhs_dependent_ns = ns_per_call(rs.len(), budget, |i| {
        for j in 0..dim {
            xin[j] = rs.x[i][j] + zero * dx[j];
        }
        rotor.field(&xin[..dim], black_box(rs.modes(i)), &mut dx[..dim]);
    });
    let mut sys = crate::run::rotor_system(p);
    let mut g = vec![0.0; sys.n_events()];
    let mut dg = vec![0.0; sys.n_events()];
    let es = &c.event_samples;
    let events_ns = on_samples(&mut sys, es, budget, |sys, _, x, _| {
        sys.events(0.0, x, &mut g);
        black_box(&g);
    });
    let rates_ns = on_samples(&mut sys, es, budget, |sys, _, x, dx| {
        sys.event_rates(0.0, x, dx, &mut g);
        black_box(&g);
    });
    let both_ns = on_samples(&mut sys, es, budget, |sys, _, x, dx| {
        sys.events_and_rates(0.0, x, dx, &mut g, &mut dg);
        black_box((&g, &dg));
    });
    let ss = &c.single_samples;
    let single_ns = on_samples(&mut sys, ss, budget, |sys, i, x, dx| {
        black_box(match ss.which[i] {
            (k, true) => sys.event_rate(k, 0.0, x, dx, &mut g),
            (k, false) => sys.event(k, 0.0, x, &mut g),
        });
    });
    UnitCosts {
        rhs_ns,
        rhs_dependent_ns,
        events_ns,
        rates_ns,
        both_ns,
        single_ns,
    }
}

/// Shares of the sampled field evaluations by contact configuration.
pub fn mode_mix(s: &Samples) -> String {
    let n = s.len().max(1) as f64;
    let closed = |i: usize| s.modes(i).iter().filter(|m| m.is_closed()).count();
    let share =
        |f: &dyn Fn(usize) -> bool| 100.0 * (0..s.len()).filter(|&i| f(i)).count() as f64 / n;
    format!(
        "{:.1}% no contact, {:.1}% one, {:.1}% two or more, {:.1}% with a sticking contact",
        share(&|i| closed(i) == 0),
        share(&|i| closed(i) == 1),
        share(&|i| closed(i) >= 2),
        share(&|i| s.modes(i).contains(&ContactMode::Stick)),
    )
}
