//! The integrator's overhead on the main problem (baseline rotor at `r = 14.45`, from rest
//! to `tau = 2000`, DOP853 at `rtol 1e-10`, `atol 1e-12`, event log on): how much longer
//! the run takes than its field evaluations alone would.
//!
//! ```text
//! RATIO = wall / (rhs_evals x rhs_ns)
//! ```
//!
//! with `wall` the run's wall time ([`crate::run`]), `rhs_evals` its field evaluations
//! (`Stats::rhs_evals`) and `rhs_ns` the cost of one evaluation alone
//! ([`crate::field_cost`]); also against the dependent cost `rhs_dependent_ns`, and the
//! wall split into the field's share `rhs_evals x rhs_ns / wall`, the event functions'
//! share (each kind of call counted by [`crate::census`] times its cost alone) and the
//! rest. The run and the unit costs are measured in turn over several rounds and the
//! fastest of each is compared: a shared machine's speed drifts over seconds, so costs
//! measured at different moments do not compare, and noise only adds time.

use std::time::Duration;

use anyhow::{Context, Result, ensure};
use model::Params;

use crate::census::{Census, census};
use crate::field_cost::{UnitCosts, unit_costs};
use crate::run::{OurRun, run_ours};

/// The main run measured against the cost of its parts.
#[derive(Clone, Debug)]
pub struct Overhead {
    /// The fastest round's run (its wall time the fastest).
    pub run: OurRun,
    /// The median round's wall time.
    pub wall_median: f64,
    /// What the run evaluates.
    pub census: Census,
    /// The fastest of each unit cost over the rounds.
    pub costs: UnitCosts,
}

impl Overhead {
    /// Measures the run of `p` at `tol` to `t_end`: the census, one untimed run, then
    /// `rounds` rounds of one timed run followed by the unit costs (`budget` each). Fails
    /// if any run's counters differ from the others' or from the census's.
    pub fn measure(
        p: &Params,
        tol: (f64, f64),
        t_end: f64,
        rounds: usize,
        budget: Duration,
    ) -> Result<Overhead> {
        let census = census(p, tol, t_end)?;
        let mut run = run_ours(p, tol, t_end)?;
        let mut walls = Vec::with_capacity(rounds);
        let mut costs: Option<UnitCosts> = None;
        for _ in 0..rounds {
            let round = run_ours(p, tol, t_end)?;
            ensure!(round.stats == run.stats, "runs differ between repetitions");
            walls.push(round.wall);
            let u = unit_costs(p, &census, budget);
            costs = Some(costs.map_or(u, |m| m.min(u)));
        }
        ensure!(
            census.stats == run.stats,
            "the instrumented run differs from the timed one"
        );
        run.wall = walls.iter().copied().fold(f64::INFINITY, f64::min);
        Ok(Overhead {
            run,
            wall_median: crate::median(&mut walls),
            census,
            costs: costs.context("no rounds")?,
        })
    }

    /// `rhs_evals x rhs_ns`, in seconds: the field's cost alone.
    pub fn rhs_seconds(&self) -> f64 {
        self.run.stats.rhs_evals as f64 * self.costs.rhs_ns * 1e-9
    }

    /// The event-function calls of each kind times their costs alone, in seconds.
    pub fn event_seconds(&self) -> f64 {
        let (c, u) = (&self.census, &self.costs);
        (c.event_calls as f64 * u.events_ns
            + c.rate_calls as f64 * u.rates_ns
            + c.both_calls as f64 * u.both_ns
            + c.single_calls as f64 * u.single_ns)
            * 1e-9
    }

    /// The RATIO `wall / (rhs_evals x rhs_ns)`.
    pub fn ratio(&self) -> f64 {
        self.run.wall / self.rhs_seconds()
    }

    /// `wall / (rhs_evals x rhs_dependent_ns)`.
    pub fn ratio_dependent(&self) -> f64 {
        self.run.wall / (self.run.stats.rhs_evals as f64 * self.costs.rhs_dependent_ns * 1e-9)
    }

    /// The shares of the wall time in percent: the field, the event functions, the rest
    /// (they add up to 100).
    pub fn split(&self) -> [f64; 3] {
        let (rhs, ev) = (self.rhs_seconds(), self.event_seconds());
        let w = self.run.wall;
        [100.0 * rhs / w, 100.0 * ev / w, 100.0 * (w - rhs - ev) / w]
    }

    /// `wall / (rhs + event-function cost)`.
    pub fn ratio_with_events(&self) -> f64 {
        self.run.wall / (self.rhs_seconds() + self.event_seconds())
    }

    /// The wall time per field evaluation in the run, in ns.
    pub fn ns_per_eval_in_run(&self) -> f64 {
        self.run.wall * 1e9 / self.run.stats.rhs_evals as f64
    }
}
