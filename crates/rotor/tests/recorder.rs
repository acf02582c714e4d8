//! The one recorder of the rotor's contact events on the rotor wrapped in a Poincare
//! section, whose crossings are events too: after a crossing alone the rotor's last
//! transitions are stale, and a recorder must not log them again.

use integrator::observers::EventLog;
use integrator::{Direction, HybridSystem, Integrator, Method, Settings};
use model::{EventKind, Params};
use poincare::{Section, Sectioned};
use rotor::run::{ContactLog, rotor_system};

#[test]
fn a_log_in_a_section_holds_only_the_transitions_of_the_rotors_own_events() {
    let mut p = Params::baseline();
    p.apply_overrides(&["torque_ratio=14.45"]).unwrap();
    let (sys, x0) = rotor_system(&p);
    let m = sys.n_events();
    let section = Section::angle(model::state::PHI, 0.0, Direction::Rising).unwrap();
    let sys = Sectioned::new(sys, vec![section], &x0).unwrap();
    let settings = Settings::with_tolerances(1e-12, 1e-14);
    let mut it = Integrator::new(sys, Method::Dop853, settings, 0.0, &x0).unwrap();
    // The integrator's own log of every switching time (the oracle) beside the recorder.
    let mut obs = (ContactLog::default(), EventLog::default());
    it.integrate(150.0, &mut obs).unwrap();
    let (log, events) = obs;
    let crossings = it.system().crossings().len();
    let own: Vec<f64> = events
        .records
        .iter()
        .filter(|r| r.fired.iter().any(|&i| i < m))
        .map(|r| r.t)
        .collect();
    println!(
        "{} transitions ({} onsets), {} switching times with a rotor event, {crossings} crossings",
        log.len(),
        log.count(EventKind::Onset),
        own.len()
    );
    assert!(log.count(EventKind::Onset) >= 5, "the test needs contacts");
    assert!(crossings >= 10, "the test needs section crossings");
    // Every logged transition belongs to a switching time where one of the rotor's own
    // events fired (a stale one logged again would carry a crossing's time), and every
    // such switching time reports its transitions.
    let mut times = log.time.clone();
    times.dedup();
    let stale: Vec<f64> = times.iter().copied().filter(|t| !own.contains(t)).collect();
    assert!(stale.is_empty(), "transitions logged at {stale:?}");
    assert_eq!(
        times, own,
        "logged times against the rotor's switching times"
    );
    assert_eq!(log.dim, x0.len());
    assert_eq!(log.state.len(), log.len() * x0.len());
}
