//! A contact law with degrees of freedom of its own: the library's turning race
//! (bearing `"turning_race"`, [`model::TurningRace`]), the bearing ring mounted on a race
//! that turns freely about the bearing's axis (states `psi, psi'` after the rotor's six).
//! Friction at the ring spins the race; the disk may roll on it without slip (stick).
//!
//! Oracles: the stick mode keeps the slip against the moving race constant; the energy
//! rate equals the power balance with the race's kinetic energy counted; and without
//! drive and damping the angular momentum about the bearing's axis,
//!
//! ```text
//!     L = G x G' + phi'/k + race_inertia psi'/k,     G = B + (cos phi, sin phi),
//! ```
//!
//! is conserved through impacts, slip and stick (the shaft force is central, the contact
//! forces are internal). `L` is written with the key `race_inertia = J_r/(m Rg^2)` as the
//! parameters give it, so it also checks the law's unit conversion (`J_r/(m eps^2) =
//! race_inertia / k`). A race too heavy to turn is the fixed ring: the event times of the
//! ring-only bearing.

mod common;

use common::{
    Rng, angular_momentum, assert_jacobian_columns, at_race_states, event_times, pressing_the_race,
    tight_integrator,
};
use integrator::Observer;
use model::real::{Dual, seed};
use model::{ContactLaw, ContactMode, Params, Rotor, RotorSystem, SlipDir, TurningRace};

/// The race's speed.
const W: usize = 7;

/// The parameters of the turning race with `race_inertia` given in the unit `m eps^2`
/// the translation equations use (`J = race_inertia / k`), the race as stiff as the pins.
fn race_params(extra: &[&str], inertia: f64) -> Params {
    let mut p = Params::baseline();
    let k = p.k();
    let mut o: Vec<String> = vec![
        "bearing=turning_race".into(),
        format!("race_inertia={}", inertia * k),
        "kw=1000".into(),
    ];
    o.extend(extra.iter().map(|s| s.to_string()));
    p.apply_overrides(&o).unwrap();
    p
}

fn rotor(p: &Params) -> Rotor<TurningRace> {
    Rotor {
        k: p.k(),
        zeta: p.zeta,
        drive: model::Drive::from_params(p),
        contacts: TurningRace::from_params(p),
        friction: p.friction,
    }
}

#[test]
fn the_parameters_select_the_library_law() {
    let p = race_params(&[], 0.7);
    let r = Rotor::from_params(&p);
    assert!(
        matches!(&r.contacts, model::Bearing::TurningRace(law) if *law == TurningRace::from_params(&p))
    );
    assert_eq!(r.dim(), 8);
    assert_eq!(
        r.state_names(),
        ["u", "du", "v", "dv", "phi", "dphi", "psi", "dpsi"]
    );
    // The race's inertia in the unit m eps^2 is race_inertia / k.
    let law = TurningRace::from_params(&p);
    assert!((law.inertia - 0.7).abs() < 1e-12 * 0.7, "{}", law.inertia);
    assert_eq!(law.n_contacts(), 1);
}

#[test]
fn stick_keeps_the_slip_against_the_race_constant() {
    let mut rng = Rng::new(41);
    for inertia in [0.05, 1.0, 20.0] {
        let p = race_params(&[], inertia);
        let rotor = rotor(&p);
        for _ in 0..50 {
            let x = pressing_the_race(&p, &mut rng);
            let a = rotor.slip_acceleration(&x, &[ContactMode::Stick], 0);
            assert!(
                a.abs() < 1e-11,
                "J = {inertia}: slip acceleration {a:e} while sticking"
            );
        }
    }
}

#[test]
fn energy_rate_equals_the_power_balance_with_the_race() {
    let p = race_params(&[], 0.7);
    let mut rng = Rng::new(42);
    let rotor = rotor(&p);
    for mode in [
        ContactMode::Slip(SlipDir::Positive),
        ContactMode::Slip(SlipDir::Negative),
        ContactMode::Stick,
    ] {
        for _ in 0..50 {
            let x = pressing_the_race(&p, &mut rng);
            let mut f = [0.0; 8];
            rotor.field(&x, &[mode], &mut f);
            let mut xd = [Dual::new(0.0, 0.0); 8];
            seed(&x, &f, &mut xd);
            let energy = rotor.energy(&xd, &[mode]);
            let pb = rotor.power(&x, &[mode]);
            let scale =
                pb.drive.abs() + pb.damping.abs() + pb.friction.abs() + energy.bearing.du.abs();
            let err = (energy.total().du - pb.total()).abs() / scale;
            assert!(
                err < 1e-10,
                "{mode:?}: dE/dt {} against {pb:?} ({err:e})",
                energy.total().du
            );
            assert!(energy.bearing.du != 0.0, "{mode:?}: the race took no power");
        }
    }
}

/// The largest change of `L` over the accepted steps, and the contact transitions seen.
struct Watch {
    k: f64,
    inertia: f64,
    l0: f64,
    worst: f64,
    sticks: usize,
    onsets: usize,
}

impl Observer<RotorSystem> for Watch {
    fn on_accepted(&mut self, _t0: f64, _x0: &[f64], _t1: f64, x1: &[f64], _s: &RotorSystem) {
        let dl = (angular_momentum(self.k, self.inertia, x1) - self.l0).abs();
        self.worst = self.worst.max(dl);
    }
    fn on_event(&mut self, _t: f64, _xb: &[f64], _xa: &[f64], _f: &[usize], s: &RotorSystem) {
        for tr in s.last_transitions() {
            match tr.kind {
                model::EventKind::Stick => self.sticks += 1,
                model::EventKind::Onset => self.onsets += 1,
                _ => {}
            }
        }
    }
}

/// No damping, no drag and no drive torque: what makes `L` a conserved quantity.
const UNDRIVEN_UNDAMPED: [&str; 3] = ["zeta=0", "cq_hat=0", "torque_ratio=0"];

#[test]
fn angular_momentum_is_conserved_through_impacts_slip_and_stick() {
    // A spinning disk whirling out to the ring, the race at rest, neither driven nor
    // damped: the system and initial state the parameters build.
    let mut set = UNDRIVEN_UNDAMPED.to_vec();
    set.extend(["mu=0.3", "dphi0=3", "du0=1"]);
    let p = race_params(&set, 2.0);
    let inertia = p.get("race_inertia").unwrap();
    let (sys, x0) = RotorSystem::from_params(&p);
    assert_eq!(x0.len(), 8);
    let l0 = angular_momentum(p.k(), inertia, &x0);
    let mut it = tight_integrator(sys, &x0);
    let mut watch = Watch {
        k: p.k(),
        inertia,
        l0,
        worst: 0.0,
        sticks: 0,
        onsets: 0,
    };
    it.integrate(300.0, &mut watch).unwrap();
    let x = it.state();
    println!(
        "L0 = {l0}, worst |L - L0| = {:e}, {} onsets, {} sticks, race speed {}",
        watch.worst, watch.onsets, watch.sticks, x[W]
    );
    assert!(
        watch.onsets >= 5,
        "the disk must hit the ring ({} onsets)",
        watch.onsets
    );
    assert!(
        x[W].abs() > 1e-3,
        "friction must spin the race, speed {}",
        x[W]
    );
    assert!(
        watch.worst < 1e-11 * l0.abs().max(1.0),
        "|L - L0| up to {:e}",
        watch.worst
    );
}

#[test]
fn a_race_too_heavy_to_turn_is_the_fixed_ring() {
    let mut ring = Params::baseline();
    ring.apply_overrides(&["bearing=ring", "u0=3"]).unwrap();
    let mut race = Params::baseline();
    race.apply_overrides(&["bearing=turning_race", "race_inertia=1e12", "u0=3"])
        .unwrap();
    let a = event_times(&ring, 120.0);
    let b = event_times(&race, 120.0);
    let n = 50;
    assert!(a.len() >= n, "only {} ring events", a.len());
    for (i, (ea, eb)) in a.iter().zip(&b).take(n).enumerate() {
        assert_eq!(ea.1, eb.1, "event {i}: fired {:?} against {:?}", ea.1, eb.1);
        assert!(
            (ea.0 - eb.0).abs() < 1e-8,
            "event {i}: ring at {} and race at {} ({:e})",
            ea.0,
            eb.0,
            ea.0 - eb.0
        );
    }
}

#[test]
fn the_jacobian_is_exact_in_every_mode() {
    let p = race_params(&[], 0.7);
    let rotor = rotor(&p);
    at_race_states(&rotor, &p, 20, 43, |mode, x, sys, _| {
        let field = |y: &[f64; 8]| {
            let mut f = [0.0; 8];
            rotor.field(y, &[mode], &mut f);
            f
        };
        assert_jacobian_columns(sys, x, field, &format!("{mode:?}"));
    });
}
