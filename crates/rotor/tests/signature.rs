//! The orbit signatures: each rule on constructed impact logs whose kind is known by
//! construction, the contact log's impacts, and runs of the calibrated rotor whose orbit
//! the paper names.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::Path;

use model::EventKind;
use rotor::run::ContactLog;
use rotor::signature::{
    OrbitKind, Signature, SignatureSettings, classify, impacts_of, of_log_after, of_steady,
};
use rotor::steady::{Impact, SteadyCriteria, steady_run};

/// Four pins at 0, pi/2, pi, 3 pi/2 (the paper's bearing).
const FOUR: [f64; 4] = [0.0, FRAC_PI_2, PI, 3.0 * FRAC_PI_2];

/// Impacts of `periods` repetitions of `(contact, force)`, one time unit apart.
fn log(period: &[(i64, f64)], periods: usize) -> Vec<Impact> {
    (0..periods * period.len())
        .map(|j| {
            let (contact, force) = period[j % period.len()];
            Impact {
                time: j as f64,
                force,
                u: 0.0,
                v: 0.0,
                contact,
            }
        })
        .collect()
}

fn sig(impacts: &[Impact], revolutions: f64) -> Signature {
    classify(impacts, revolutions, &FOUR, &SignatureSettings::default())
}

#[test]
fn names_codes_and_mapping_agree() {
    let names = [
        "whirl",
        "lemon",
        "star",
        "ring-rub",
        "periodic",
        "irregular",
    ];
    assert_eq!(
        OrbitKind::mapping(),
        "-1=failed,0=whirl,1=lemon,2=star,3=ring_rub,4=periodic,5=irregular"
    );
    for (code, (k, name)) in OrbitKind::ALL.into_iter().zip(names).enumerate() {
        assert_eq!(k.name(), name);
        assert_eq!(k.code(), code as i64);
        assert_eq!(OrbitKind::from_name(name), Some(k));
        assert_eq!(OrbitKind::from_code(code as i64), Some(k));
    }
    assert_eq!(OrbitKind::from_name("ring_rub"), Some(OrbitKind::RingRub));
    assert_eq!(OrbitKind::from_name("failed"), None);
    assert_eq!(OrbitKind::from_code(-1), None);
    let d = SignatureSettings::default();
    assert_eq!(
        (
            d.force_rel_tol,
            d.min_repeats,
            d.max_period_impacts,
            d.revolution_tol
        ),
        (0.02, 3, 64, 0.05)
    );
}

#[test]
fn no_impact_is_a_whirl() {
    let s = sig(&[], 40.0);
    assert_eq!(s.kind, OrbitKind::Whirl);
    assert_eq!(
        (s.period_impacts, s.period_revolutions, s.force_levels),
        (0, 0, 0)
    );
    assert!(s.sequence.is_empty() && s.contacts.is_empty() && !s.ring_contact);
}

#[test]
fn any_ring_contact_is_a_ring_rub() {
    // A periodic, locked orbit of pins and ring: the ring contact decides.
    let s = sig(&log(&[(0, 1.0), (-1, 0.5), (2, 1.0)], 20), 20.0);
    assert_eq!(s.kind, OrbitKind::RingRub);
    assert!(s.ring_contact);
    assert_eq!(s.contacts, vec![-1, 0, 2]);
    assert_eq!((s.period_impacts, s.period_revolutions), (3, 1));
    // A single ring contact among irregular pin impacts, too.
    let mut imp = log(&[(0, 1.0), (2, 1.0)], 20);
    imp[7].contact = -1;
    assert_eq!(sig(&imp, 20.0).kind, OrbitKind::RingRub);
}

#[test]
fn two_opposite_pins_in_turn_are_a_lemon() {
    // One force level: pins 0 and 2 each revolution.
    let s = sig(&log(&[(0, 1.0), (2, 1.0)], 24), 24.0);
    assert_eq!(s.kind, OrbitKind::Lemon);
    assert_eq!(s.sequence, vec![0, 2]);
    assert_eq!(
        (s.period_impacts, s.period_revolutions, s.force_levels),
        (2, 1, 1)
    );
    assert_eq!(s.contacts, vec![0, 2]);
    assert_eq!(s.label(), "lemon: pins 0,2 per 1 rev, 1 force level");
    // Pins 1 and 3 are opposite too.
    assert_eq!(
        sig(&log(&[(3, 1.0), (1, 1.0)], 24), 24.0).kind,
        OrbitKind::Lemon
    );
    // Two force levels over a period of two revolutions (the period-doubled lemon).
    let s = sig(&log(&[(0, 1.0), (2, 0.7), (0, 0.7), (2, 1.0)], 12), 24.0);
    assert_eq!(s.kind, OrbitKind::Lemon);
    assert_eq!(s.sequence, vec![0, 2, 0, 2]);
    assert_eq!(
        (s.period_impacts, s.period_revolutions, s.force_levels),
        (4, 2, 2)
    );
    assert_eq!(s.label(), "lemon: pins 0,2 per 2 revs, 2 force levels");
}

#[test]
fn a_lemon_alternates_between_opposite_pins() {
    // The same pin twice in a row: not a lemon.
    let twice = sig(&log(&[(0, 1.0), (0, 1.0), (2, 1.0), (2, 1.0)], 12), 12.0);
    assert_eq!(twice.kind, OrbitKind::Periodic);
    assert_eq!(twice.sequence, vec![0, 0, 2, 2]);
    // Neighbouring pins: not opposite.
    let neighbours = sig(&log(&[(0, 1.0), (1, 1.0)], 24), 24.0);
    assert_eq!(neighbours.kind, OrbitKind::Periodic);
    // Pins not exactly opposite (beyond 1e-9) on a bearing of its own.
    let skew = [0.0, PI + 1e-6];
    let s = classify(
        &log(&[(0, 1.0), (1, 1.0)], 24),
        24.0,
        &skew,
        &SignatureSettings::default(),
    );
    assert_eq!(s.kind, OrbitKind::Periodic);
    // Opposite within 1e-9 across the 2 pi wrap.
    let wrap = [-FRAC_PI_2, FRAC_PI_2 + 1e-12];
    let s = classify(
        &log(&[(0, 1.0), (1, 1.0)], 24),
        24.0,
        &wrap,
        &SignatureSettings::default(),
    );
    assert_eq!(s.kind, OrbitKind::Lemon);
}

#[test]
fn every_pin_in_angular_order_is_a_star_in_either_sense() {
    let ccw = sig(&log(&[(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0)], 10), 10.0);
    assert_eq!(ccw.kind, OrbitKind::Star);
    assert_eq!(
        (ccw.period_impacts, ccw.period_revolutions, ccw.force_levels),
        (4, 1, 1)
    );
    assert_eq!(ccw.label(), "star: pins 0,1,2,3 per 1 rev, 1 force level");
    // Starting anywhere, clockwise.
    let cw = sig(&log(&[(2, 1.0), (1, 1.0), (0, 1.0), (3, 1.0)], 10), 10.0);
    assert_eq!(cw.kind, OrbitKind::Star);
    assert_eq!(cw.sequence, vec![2, 1, 0, 3]);
    // Angular order is the pins' angles', not their numbers'.
    let shuffled = [0.0, PI, FRAC_PI_2, 3.0 * FRAC_PI_2];
    let s = classify(
        &log(&[(0, 1.0), (2, 1.0), (1, 1.0), (3, 1.0)], 10),
        10.0,
        &shuffled,
        &SignatureSettings::default(),
    );
    assert_eq!(s.kind, OrbitKind::Star);
}

#[test]
fn every_pin_out_of_angular_order_is_periodic() {
    let s = sig(&log(&[(0, 1.0), (2, 1.0), (1, 1.0), (3, 1.0)], 10), 10.0);
    assert_eq!(s.kind, OrbitKind::Periodic);
    assert_eq!(s.period_impacts, 4);
    // Every pin, but not equally often.
    let s = sig(
        &log(&[(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0), (0, 0.5)], 10),
        10.0,
    );
    assert_eq!(s.kind, OrbitKind::Periodic);
    // Three of four pins in order: not every pin.
    let s = sig(&log(&[(0, 1.0), (1, 1.0), (2, 1.0)], 10), 10.0);
    assert_eq!(s.kind, OrbitKind::Periodic);
}

#[test]
fn a_single_pin_each_revolution_is_periodic() {
    let s = sig(&log(&[(1, 0.8)], 30), 30.0);
    assert_eq!(s.kind, OrbitKind::Periodic);
    assert_eq!(s.sequence, vec![1]);
    assert_eq!(
        (s.period_impacts, s.period_revolutions, s.force_levels),
        (1, 1, 1)
    );
    assert_eq!(s.label(), "periodic: pin 1 per 1 rev, 1 force level");
    // Once every three revolutions.
    let s = sig(&log(&[(1, 0.8)], 30), 90.0);
    assert_eq!((s.kind, s.period_revolutions), (OrbitKind::Periodic, 3));
}

#[test]
fn repeating_impacts_not_locked_to_the_rotation_are_irregular() {
    // A lemon's contacts, 1.5 revolutions a period.
    let s = sig(&log(&[(0, 1.0), (2, 1.0)], 24), 36.0);
    assert_eq!(s.kind, OrbitKind::Irregular);
    assert_eq!((s.period_impacts, s.period_revolutions), (2, 0));
    // Within the tolerance of an integer: locked.
    let s = sig(&log(&[(0, 1.0), (2, 1.0)], 24), 24.0 * 1.04);
    assert_eq!((s.kind, s.period_revolutions), (OrbitKind::Lemon, 1));
    // Beyond it.
    let s = sig(&log(&[(0, 1.0), (2, 1.0)], 24), 24.0 * 1.06);
    assert_eq!(s.kind, OrbitKind::Irregular);
    // Less than one revolution per period.
    let s = sig(&log(&[(0, 1.0), (2, 1.0)], 24), 12.0);
    assert_eq!(s.kind, OrbitKind::Irregular);
}

#[test]
fn a_random_sequence_is_irregular() {
    // A linear congruential generator: contacts and forces without a period.
    let mut x: u64 = 12345;
    let mut next = || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        x >> 33
    };
    let imp: Vec<Impact> = (0..300)
        .map(|j| Impact {
            time: j as f64,
            force: if next() % 2 == 0 { 0.5 } else { 1.0 },
            u: 0.0,
            v: 0.0,
            contact: (next() % 4) as i64,
        })
        .collect();
    let s = sig(&imp, 75.0);
    assert_eq!(s.kind, OrbitKind::Irregular);
    assert_eq!((s.period_impacts, s.period_revolutions), (0, 0));
    assert!(s.sequence.is_empty());
    assert_eq!(s.contacts, vec![0, 1, 2, 3]);
    // No period, so the levels are over every impact: the two forces drawn.
    assert_eq!(s.force_levels, 2);
}

#[test]
fn a_period_needs_its_repeats() {
    // Two periods and a half of a lemon: fewer than three full periods recorded.
    let s = sig(&log(&[(0, 1.0), (2, 1.0)], 3)[..5], 2.5);
    assert_eq!(s.kind, OrbitKind::Irregular);
    // Three full periods: enough.
    assert_eq!(
        sig(&log(&[(0, 1.0), (2, 1.0)], 3), 3.0).kind,
        OrbitKind::Lemon
    );
    // A period longer than max_period_impacts is not looked for: pins 0 and 1 in turn,
    // pin 0 twice at the end of every 65 impacts.
    let long: Vec<(i64, f64)> = (0..65).map(|j| (j % 2, 1.0)).collect();
    let s = sig(&log(&long, 4), 4.0);
    assert_eq!((s.kind, s.period_impacts), (OrbitKind::Irregular, 0));
    let set = SignatureSettings {
        max_period_impacts: 65,
        ..Default::default()
    };
    let s = classify(&log(&long, 4), 4.0, &FOUR, &set);
    assert_eq!((s.kind, s.period_impacts), (OrbitKind::Periodic, 65));
}

#[test]
fn forces_within_the_tolerance_are_one_level() {
    // Forces 1% apart (the tolerance is 2% of the largest): one level, and the period
    // holds with forces that wander within it.
    let s = sig(&log(&[(0, 1.0), (2, 1.01)], 24), 24.0);
    assert_eq!((s.kind, s.force_levels), (OrbitKind::Lemon, 1));
    let mut imp = log(&[(0, 1.0), (2, 1.0)], 24);
    for (j, i) in imp.iter_mut().enumerate() {
        i.force += 0.009 * ((j % 3) as f64 - 1.0);
    }
    let s = sig(&imp, 24.0);
    assert_eq!((s.kind, s.period_impacts), (OrbitKind::Lemon, 2));
    // 5% apart: two levels.
    let s = sig(&log(&[(0, 1.0), (2, 1.05)], 24), 24.0);
    assert_eq!((s.kind, s.force_levels), (OrbitKind::Lemon, 2));
    // Forces beyond the tolerance from one period to the next break the period.
    let mut imp = log(&[(0, 1.0), (2, 1.0)], 24);
    imp[11].force = 1.1;
    assert_eq!(sig(&imp, 24.0).kind, OrbitKind::Irregular);
}

/// A contact log of pin 0 and pin 2 in turn, one interval every 5 time units from
/// `t = 2.5`, two force peaks each (the second the larger), on a rotor turning at
/// `phi = 2 pi t / 10`.
fn lemon_log(t_end: f64) -> ContactLog {
    let mut log = ContactLog {
        dim: 6,
        ..Default::default()
    };
    let mut push = |t: f64, kind: EventKind, contact: i64, force: f64| {
        log.time.push(t);
        log.kind.push(kind.code());
        log.contact.push(contact);
        log.state
            .extend_from_slice(&[t, 0.0, -t, 0.0, TAU * t / 10.0, TAU / 10.0]);
        log.normal_force.push(force);
    };
    let mut t = 2.5;
    let mut k = 0;
    while t + 1.0 < t_end {
        let c = if k % 2 == 0 { 0 } else { 2 };
        push(t, EventKind::Onset, c, 0.0);
        push(t + 0.2, EventKind::ForcePeak, c, 0.5);
        push(t + 0.4, EventKind::Stick, c, 0.4);
        push(t + 0.6, EventKind::ForcePeak, c, 0.9);
        push(t + 0.8, EventKind::Release, c, 0.0);
        t += 5.0;
        k += 1;
    }
    log
}

#[test]
fn a_contact_log_gives_one_impact_per_interval_at_its_largest_peak() {
    let mut log = lemon_log(12.0);
    // An interval of pin 1 still open at the end, overlapping nothing: no impact.
    log.time.extend([11.5, 11.6]);
    log.kind
        .extend([EventKind::Onset.code(), EventKind::ForcePeak.code()]);
    log.contact.extend([1, 1]);
    log.state.extend([0.0; 12]);
    log.normal_force.extend([0.0, 2.0]);
    let imp = impacts_of(&log);
    let want = [(2.5 + 0.6, 0), (7.5 + 0.6, 2)];
    assert_eq!(imp.len(), want.len(), "{imp:?}");
    for (i, (t, c)) in imp.iter().zip(want) {
        assert_eq!((i.time, i.force, i.contact), (t, 0.9, c));
        assert_eq!((i.u, i.v), (t, -t));
    }
    // Overlapping intervals of two contacts are kept apart, in the order of release.
    let mut two = ContactLog {
        dim: 6,
        ..Default::default()
    };
    for (t, k, c, f) in [
        (0.0, EventKind::Onset, 0, 0.0),
        (0.1, EventKind::Onset, 1, 0.0),
        (0.2, EventKind::ForcePeak, 0, 0.3),
        (0.3, EventKind::ForcePeak, 1, 0.7),
        (0.4, EventKind::Release, 1, 0.0),
        (0.5, EventKind::Release, 0, 0.0),
    ] {
        two.time.push(t);
        two.kind.push(k.code());
        two.contact.push(c);
        two.state.extend([0.0; 6]);
        two.normal_force.push(f);
    }
    let imp = impacts_of(&two);
    let got: Vec<(i64, f64)> = imp.iter().map(|i| (i.contact, i.force)).collect();
    assert_eq!(got, vec![(1, 0.7), (0, 0.3)]);
}

#[test]
fn the_second_half_of_a_logged_lemon_is_a_lemon() {
    let t_end = 400.0;
    let log = lemon_log(t_end);
    let phi_end = TAU * t_end / 10.0;
    let s = of_log_after(
        &log,
        t_end / 2.0,
        (0.0, t_end, phi_end),
        &FOUR,
        &SignatureSettings::default(),
    );
    // 20 revolutions, one pin every half revolution.
    assert_eq!(s.kind, OrbitKind::Lemon);
    assert_eq!((s.period_impacts, s.period_revolutions), (2, 1));
    // Nothing after the last event: a whirl.
    let s = of_log_after(
        &log,
        t_end,
        (0.0, t_end, phi_end),
        &FOUR,
        &SignatureSettings::default(),
    );
    assert_eq!(s.kind, OrbitKind::Whirl);
}

// ---- Runs of the calibrated rotor from rest, as fig3 runs them. ----

fn calibrated() -> model::Params {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/params/calibrated.toml");
    model::Params::from_toml_file(&path).unwrap()
}

/// The signature of the run from rest at `torque_ratio`, with fig3's solver (DOP853,
/// `rtol` [`rotor::DEFAULT_RTOL`], `atol = rtol / 100`) and steady criteria.
fn run(torque_ratio: f64, set: &[(&str, f64)]) -> Signature {
    let mut p = calibrated();
    p.torque_ratio = torque_ratio;
    for &(k, v) in set {
        p.set(k, model::params::Value::Number(v)).unwrap();
    }
    p.validate().unwrap();
    let settings =
        integrator::Settings::with_tolerances(rotor::DEFAULT_RTOL, rotor::DEFAULT_RTOL * 1e-2);
    let r = steady_run(
        &p,
        integrator::Method::Dop853,
        &settings,
        &SteadyCriteria::default(),
    )
    .unwrap();
    assert!(r.settled, "T/Ta = {torque_ratio} {set:?} did not settle");
    of_steady(&r, &p, &SignatureSettings::default())
}

/// Above the upper threshold the run-up clears the pins: an impactless whirl.
#[test]
fn torque_30_from_rest_is_a_whirl() {
    let s = run(30.0, &[]);
    assert_eq!(s.kind, OrbitKind::Whirl, "{}", s.label());
}

/// The paper's lemon at T/Ta = 14.45: pins 0 and 2 in turn.
#[test]
fn torque_14_45_from_rest_is_a_lemon() {
    let s = run(14.45, &[]);
    assert_eq!(s.kind, OrbitKind::Lemon, "{}", s.label());
    assert_eq!(s.contacts, vec![0, 2], "{}", s.label());
}

/// With more damping and no friction the run from rest at T/Ta = 14.45 hits every pin.
#[test]
fn torque_14_45_damped_frictionless_from_rest_is_a_star() {
    let s = run(14.45, &[("zeta", 0.08), ("mu", 0.0)]);
    assert_eq!(s.contacts, vec![0, 1, 2, 3], "{}", s.label());
    assert_eq!(s.kind, OrbitKind::Star, "{}", s.label());
}
