//! The `bearing` key selects the same law objects the `ring` and `n_pins` keys always
//! built: runs through either path agree bit for bit (event times, fired events, states),
//! and the baseline's run equals the one of the pinned bearing built directly from its
//! parts, `(Pins, Ring)`, as before the key existed.

mod common;

use integrator::{EventLog, HybridSystem};
use model::{
    BearingKind, ContactLaw, Drive, Params, PinnedBearing, Pins, Ring, Rotor, RotorSystem,
};

/// One event as bits: time, fired events, state after it.
type EventBits = (u64, Vec<usize>, Vec<u64>);
/// A run as bits: its events and its end state.
type RunBits = (Vec<EventBits>, Vec<u64>);

/// Everything a run records: every event's time, fired events and states, and the end
/// state, as bits.
fn run<C: ContactLaw>(rotor: Rotor<C>, x0: &[f64], t_end: f64) -> RunBits {
    let sys = RotorSystem::new(rotor, x0);
    let mut it = common::dop853(sys, 1e-10, 1e-12, x0);
    let mut log = EventLog::default();
    it.integrate(t_end, &mut log).unwrap();
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let events = log
        .records
        .iter()
        .map(|r| (r.t.to_bits(), r.fired.clone(), bits(&r.x_after)))
        .collect();
    (events, bits(it.state()))
}

fn params(overrides: &[&str]) -> Params {
    let mut p = Params::baseline();
    p.apply_overrides(overrides)
        .unwrap_or_else(|e| panic!("{overrides:?}: {e}"));
    p
}

/// The pinned bearing built from its parts, as `Rotor::from_params` did before the key.
fn pinned_rotor(p: &Params) -> Rotor<PinnedBearing> {
    Rotor {
        k: p.k(),
        zeta: p.zeta,
        drive: Drive::from_params(p),
        contacts: (Pins::from_params(p), Ring::from_params(p)),
        friction: p.friction,
    }
}

fn full_run(p: &Params, t_end: f64) -> RunBits {
    let (sys, x0) = RotorSystem::from_params(p);
    assert_eq!(x0.len(), sys.dim());
    run(sys.rotor().clone(), &x0, t_end)
}

/// Asserts that the run of `a` up to `t_end` is, bit for bit, the run of `b` and the run
/// of `b`'s pinned bearing built from its parts; returns it.
fn assert_runs_agree(a: &Params, b: &Params, t_end: f64) -> RunBits {
    let ra = full_run(a, t_end);
    assert_eq!(ra, full_run(b, t_end), "against the run of b");
    assert_eq!(
        ra,
        run(pinned_rotor(b), &b.initial, t_end),
        "against b's pinned bearing built from its parts"
    );
    ra
}

#[test]
fn the_baseline_runs_as_the_pinned_bearing_built_from_its_parts() {
    let p = Params::baseline();
    assert_eq!(p.bearing_kind(), BearingKind::Pins);
    let (ea, xa) = full_run(&p, 150.0);
    let (eb, xb) = run(pinned_rotor(&p), &p.initial, 150.0);
    assert!(ea.len() > 20, "only {} events", ea.len());
    assert_eq!(ea, eb, "event logs differ");
    assert_eq!(xa, xb, "end states differ");
    // The key given explicitly changes nothing.
    assert_eq!(full_run(&params(&["bearing=pins"]), 150.0), (ea, xa));
}

#[test]
fn bearing_none_runs_as_ring_false_without_pins() {
    let a = params(&["bearing=none", "u0=1", "dphi0=1.5"]);
    let b = params(&["ring=false", "n_pins=0", "u0=1", "dphi0=1.5"]);
    assert_eq!(
        (a.bearing_kind(), b.bearing_kind()),
        (BearingKind::Free, BearingKind::Free)
    );
    let ra = Rotor::from_params(&a);
    assert_eq!(ra.n_contacts(), 0);
    // As the old keys, and as the pinned bearing of neither part, built directly.
    assert_runs_agree(&a, &b, 100.0);
}

#[test]
fn bearing_ring_runs_as_the_ring_without_pins() {
    let a = params(&["bearing=ring"]);
    let b = params(&["n_pins=0"]);
    assert_eq!(
        (a.bearing_kind(), b.bearing_kind()),
        (BearingKind::Ring, BearingKind::Ring)
    );
    let (events, _) = assert_runs_agree(&a, &b, 150.0);
    assert!(!events.is_empty(), "the disk never touched the ring");
}

#[test]
fn pins_without_the_ring_run_as_before() {
    let a = params(&["bearing=pins", "ring=false"]);
    let b = params(&["ring=false"]);
    assert_eq!(a.bearing_kind(), BearingKind::Pins);
    assert_eq!(Rotor::from_params(&a).n_contacts(), 4);
    assert_runs_agree(&a, &b, 150.0);
}

#[test]
fn state_names_follow_the_bearing() {
    let rotor = ["u", "du", "v", "dv", "phi", "dphi"];
    for b in ["pins", "ring", "none"] {
        let (sys, x0) = RotorSystem::from_params(&params(&[&format!("bearing={b}")]));
        assert_eq!(sys.state_names(), rotor, "{b}");
        assert_eq!(x0.len(), 6, "{b}");
    }
    let p = params(&["bearing=turning_race", "psi0=0.25", "dpsi0=-0.5", "du0=0.1"]);
    let (sys, x0) = RotorSystem::from_params(&p);
    let names = sys.state_names();
    assert_eq!(names, ["u", "du", "v", "dv", "phi", "dphi", "psi", "dpsi"]);
    assert_eq!(x0, [0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.25, -0.5]);
    assert_eq!(x0.len(), sys.dim());
    // Each column's initial value is the key named after it.
    for (name, x) in names.iter().zip(&x0) {
        assert_eq!(p.get(&format!("{name}0")), Some(*x), "{name}");
    }
}
