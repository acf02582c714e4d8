//! The bench's report: runs the measurements in turn (the main run and its overhead
//! ratio, the SciPy peer, the RK4 peer, the accuracy table) and prints every figure, in
//! the layout the crate's README describes (other tools read these lines).

use std::time::Duration;

use anyhow::Result;
use model::{EventKind, Params};

use crate::accuracy::{TOL_REF, accuracy};
use crate::overhead::Overhead;
use crate::rk4::{step, time_rk4};
use crate::run::{OurRun, time_ours};
use crate::scipy::{Peer, ScipyOutcome};
use crate::{R_MAIN, R_SCIPY, T_CHECK, T_MAIN, T_SCIPY, TOL_MAIN, baseline};

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Rounds of the main run and its unit costs.
    pub rounds: usize,
    /// How long each unit cost is timed in each round.
    pub budget: Duration,
    /// Repetitions of each peer-comparison run (the median counts).
    pub reps: usize,
    /// The SciPy peer, or `None` to skip it.
    pub scipy: Option<Peer>,
}

impl Options {
    /// The quick (`--quick`) or full settings: 8 or 24 rounds of 25 or 40 ms a cost.
    pub fn new(quick: bool, reps: usize, scipy: Option<Peer>) -> Options {
        Options {
            rounds: if quick { 8 } else { 24 },
            budget: Duration::from_millis(if quick { 25 } else { 40 }),
            reps,
            scipy,
        }
    }
}

/// Runs everything and prints the report on standard output.
pub fn run(o: &Options) -> Result<()> {
    let p = baseline(R_MAIN)?;
    println!("bench_integrator: baseline rotor (MODEL.md §4), from rest, exact Coulomb friction");
    println!(
        "  main run: {} rounds of the run followed by its unit costs, the fastest of each compared",
        o.rounds
    );
    println!(
        "  (a shared machine's speed can drift 2x over seconds); peers: median of {} runs",
        o.reps
    );
    println!();
    let m = Overhead::measure(&p, TOL_MAIN, T_MAIN, o.rounds, o.budget)?;
    print_overhead(&m);
    println!();
    print_scipy(o)?;
    println!();
    let h = step(&p);
    println!(
        "== RK4 peer: fixed step h = 0.02/sqrt(kp) = {h:.6e}, modes from the state each step (no stick), r = {R_MAIN}, tau = 0..{T_MAIN}"
    );
    let rk = time_rk4(&p, h, T_MAIN, o.reps.min(3))?;
    println!(
        "  wall {:.4} s, rhs evals {}, steps {}, {:.1} ns per evaluation in the run",
        rk.wall,
        rk.evals,
        rk.steps,
        rk.wall * 1e9 / rk.evals as f64
    );
    println!(
        "  SPEED RATIO rk4 / ours {:.1}x   (target >= 10x)",
        rk.wall / m.run.wall
    );
    println!();
    print_accuracy(&p, h)
}

/// Section 1: the main run, its counters, the unit costs and the ratios.
pub fn print_overhead(m: &Overhead) {
    let (s, c, u, log) = (&m.run.stats, &m.census, &m.costs, &m.run.log);
    let (rtol, atol) = TOL_MAIN;
    println!(
        "== ours: DOP853 rtol {rtol:e} atol {atol:e}, r = {R_MAIN}, tau = 0..{T_MAIN}, event log on"
    );
    println!(
        "  wall time                  {:>12.4} s   fastest round (median {:.4} s)",
        m.run.wall, m.wall_median
    );
    println!("  rhs evaluations            {:>12}", s.rhs_evals);
    println!(
        "  steps                      {:>12}   accepted, + {} rejected",
        s.accepted_steps, s.rejected_steps
    );
    println!(
        "  events                     {:>12}   switching times ({} events fired, {} logged transitions)",
        s.event_calls,
        s.fired_events,
        log.len()
    );
    println!(
        "    by kind                               {} onsets, {} releases, {} slip reversals, {} sticks, {} unsticks, {} force peaks",
        log.count(EventKind::Onset),
        log.count(EventKind::Release),
        log.count(EventKind::SlipReversal),
        log.count(EventKind::Stick),
        log.count(EventKind::Unstick),
        log.count(EventKind::ForcePeak)
    );
    println!(
        "  event-function evaluations {:>12}   (Stats.event_evals; calls: {} events + {} event_rates + {} events_and_rates + {} of one function)",
        s.event_evals, c.event_calls, c.rate_calls, c.both_calls, c.single_calls
    );
    println!(
        "  ns per rhs evaluation      {:>12.1}   alone, on {} visited states with their modes",
        u.rhs_ns,
        c.rhs_samples.len()
    );
    println!(
        "    mode mix of those states              {}",
        crate::field_cost::mode_mix(&c.rhs_samples)
    );
    println!(
        "  ns per events / event_rates / events_and_rates / one-function call {:.1} / {:.1} / {:.1} / {:.1}   alone, on {} visited states",
        u.events_ns,
        u.rates_ns,
        u.both_ns,
        u.single_ns,
        c.event_samples.len()
    );
    println!(
        "  ns per rhs evaluation      {:>12.1}   alone, each input waiting on the last output (as a stage waits on the one before)",
        u.rhs_dependent_ns
    );
    println!(
        "  ns per rhs evaluation, in the run {:>9.1}   (wall / rhs evaluations)",
        m.ns_per_eval_in_run()
    );
    println!(
        "  RATIO wall / (rhs evals x ns per eval) {:>6.2}   target <= 1.5",
        m.ratio()
    );
    println!(
        "    against the dependent cost           {:>6.2}",
        m.ratio_dependent()
    );
    let [rhs, ev, rest] = m.split();
    println!(
        "    wall split: rhs {rhs:.1}%, event functions {ev:.1}%, rest {rest:.1}% (stepping, dense output, root finding, switching)"
    );
    println!(
        "    wall / (rhs + event-function cost)  {:>6.2}",
        m.ratio_with_events()
    );
}

/// Section 2: the SciPy peer against ours at `rtol 1e-9` and `1e-10`.
pub fn print_scipy(o: &Options) -> Result<()> {
    println!(
        "== SciPy peer: solve_ivp DOP853 + numba rhs, sgn(vt) friction, no events, rtol 1e-9 atol 1e-12, r = {R_SCIPY}, from rest"
    );
    let Some(peer) = &o.scipy else {
        println!("  skipped (--no-scipy)");
        return Ok(());
    };
    let p5 = baseline(R_SCIPY)?;
    for t_end in T_SCIPY {
        let outcome = match peer.run(R_SCIPY, t_end, o.reps.min(3)) {
            Err(e) => {
                println!("  skipped: SciPy peer unavailable: {e:#}");
                break;
            }
            Ok(outcome) => outcome,
        };
        println!("  -- tau = 0..{t_end}");
        match &outcome {
            ScipyOutcome::Done(sp) => println!(
                "  scipy ({}): wall {:.4} s, nfev {}, steps {}, status {}, reached tau = {}",
                sp.versions, sp.wall, sp.nfev, sp.steps, sp.status, sp.t_reached
            ),
            ScipyOutcome::TimedOut(limit) => println!(
                "  scipy: did not finish in {limit} s (stopped; step size collapse once a contact should stick)"
            ),
        }
        for rtol in [1e-9, 1e-10] {
            let ours = time_ours(&p5, (rtol, TOL_MAIN.1), t_end, o.reps)?;
            print_speed(rtol, &ours, &outcome);
        }
    }
    Ok(())
}

/// One line of section 2: our run and the speed ratio `scipy wall / our wall`.
fn print_speed(rtol: f64, ours: &OurRun, scipy: &ScipyOutcome) {
    let (bound, nfev_ratio) = match scipy {
        ScipyOutcome::Done(sp) => (
            "",
            format!("nfev ratio {:.2}", sp.nfev / ours.stats.rhs_evals as f64),
        ),
        ScipyOutcome::TimedOut(_) => (">", "lower bound".to_string()),
    };
    println!(
        "  ours rtol {rtol:e}: wall {:.5} s, rhs evals {}, steps {}, events {} ({} sticks)  ->  SPEED RATIO {bound}{:.0}x  (target >= 100x; {nfev_ratio})",
        ours.wall,
        ours.stats.rhs_evals,
        ours.stats.accepted_steps,
        ours.stats.event_calls,
        ours.log.count(EventKind::Stick),
        scipy.wall() / ours.wall,
    );
}

/// Section 4: the accuracy table.
pub fn print_accuracy(p: &Params, h: f64) -> Result<()> {
    let a = accuracy(p, h)?;
    let (ref_rtol, ref_atol) = TOL_REF;
    println!(
        "== accuracy at r = {R_MAIN} against our DOP853 at rtol {ref_rtol:e} atol {ref_atol:e} (first pin onset at tau = {})",
        a.reference_onset
            .map_or("none".into(), |t| format!("{t:.12}")),
    );
    let mut header = format!("  {:<34} {:>20}", "", "|error| first onset");
    for t in T_CHECK {
        header += &format!(" {:>20}", format!("max|error| tau={t}"));
    }
    println!("{header}");
    for row in &a.rows {
        let onset = row.onset_error.map_or("n/a".into(), |e| format!("{e:.2e}"));
        let mut line = format!("  {:<34} {onset:>20}", row.name);
        for e in &row.state_errors {
            line += &format!(" {e:>20.2e}");
        }
        println!("{line}");
    }
    Ok(())
}
