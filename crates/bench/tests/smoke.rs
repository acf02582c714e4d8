//! The bench's library on small problems, against oracles: the RK4 peer and our DOP853
//! integrate the same rotor, so they agree where the flow is smooth and converge to each
//! other as the RK4 step shrinks across contacts; and the overhead figures the bench
//! prints are one set of definitions (`RATIO = wall / (rhs_evals x rhs_ns)`), whichever
//! way they are formed.

use std::time::Duration;

use bench::overhead::Overhead;
use bench::rk4::{rk4, step};
use bench::run::run_ours;
use bench::{R_MAIN, TOL_MAIN, baseline, max_diff};

#[test]
fn rk4_peer_and_dop853_agree_on_the_rotor() {
    let p = baseline(R_MAIN).unwrap();
    let h = step(&p);
    let tight = (1e-12, 1e-14);
    // Before the first impact (tau = 8.06) the flow is smooth: RK4's error at this step is
    // O(h^4) ~ 1e-13 (the two differ by 4e-14), and ours is below its tolerance.
    let ours = run_ours(&p, tight, 6.0).unwrap();
    assert!(ours.log.is_empty(), "a contact before tau = 6");
    let diff = max_diff(&rk4(&p, h, 6.0).state, &ours.state);
    assert!(diff < 1e-12, "rk4 and DOP853 differ by {diff:e} at tau = 6");
    // Across the first impacts RK4 resolves a switch only to its step (first order or
    // better): quartering the step must shrink its error at least fourfold, and its first
    // pin onset (the root of the gap's linear interpolant) converges to the located one.
    let ours = run_ours(&p, tight, 10.0).unwrap();
    let onset = ours
        .log
        .first_pin_onset()
        .expect("a pin onset before tau = 10");
    let (coarse, fine) = (rk4(&p, h, 10.0), rk4(&p, h / 4.0, 10.0));
    let (e1, e4) = (
        max_diff(&coarse.state, &ours.state),
        max_diff(&fine.state, &ours.state),
    );
    assert!(
        e4 < e1 / 4.0 && e1 < 1e-2,
        "state errors {e1:e} (h), {e4:e} (h/4)"
    );
    let d1 = (coarse.first_pin_onset.unwrap() - onset).abs();
    let d4 = (fine.first_pin_onset.unwrap() - onset).abs();
    assert!(
        d4 < d1 && d1 < h * h,
        "onset errors {d1:e} (h), {d4:e} (h/4)"
    );
    assert_eq!(coarse.evals, 4 * coarse.steps);
    assert_eq!(coarse.steps, (10.0 / h).ceil() as u64);
}

#[test]
fn overhead_ratios_are_one_definition() {
    let p = baseline(R_MAIN).unwrap();
    // Two rounds to tau = 20 (3,651 field evaluations, 34 switching times).
    let m = Overhead::measure(&p, TOL_MAIN, 20.0, 2, Duration::from_millis(2)).unwrap();
    assert_eq!(m.census.stats, m.run.stats, "the census changed the run");
    assert!(m.run.stats.event_calls > 0 && m.census.single_calls > 0);
    let u = m.costs;
    for c in [
        u.rhs_ns,
        u.rhs_dependent_ns,
        u.events_ns,
        u.rates_ns,
        u.both_ns,
        u.single_ns,
    ] {
        assert!(c.is_finite() && c > 0.0, "a unit cost of {c} ns");
    }
    assert!(
        m.run.wall <= m.wall_median,
        "the fastest round is slower than the median"
    );
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    // wall = rhs_evals x (ns per evaluation in the run), so the RATIO is that over rhs_ns.
    let ratio = m.ratio();
    assert!(close(ratio, m.ns_per_eval_in_run() / u.rhs_ns), "{ratio}");
    let dependent = m.ns_per_eval_in_run() / u.rhs_dependent_ns;
    assert!(close(m.ratio_dependent(), dependent));
    // The field's share of the wall is 100 / RATIO, and the three shares add up to 100.
    let [rhs, ev, rest] = m.split();
    assert!(close(rhs, 100.0 / ratio), "rhs share {rhs}%, ratio {ratio}");
    assert!(close(rhs + ev + rest, 100.0), "{rhs} + {ev} + {rest}");
    // wall / (rhs + event cost) = 100 / (rhs share + event share).
    assert!(close(m.ratio_with_events(), 100.0 / (rhs + ev)));
}
