//! The rotor's event shortcuts agree with its full passes bit for bit in every contact
//! configuration and under both friction laws: one event function alone
//! (`event`, `event_rate`) equals the same entry of `events` / `event_rates`, and the
//! dual-number `events_and_rates` equals both. Root location evaluates only the function
//! it locates, so any difference would move located times and, through them, whole
//! trajectories.

mod common;

use common::{CASES, Rng, random_state};
use integrator::check_event_consistency;
use model::params::FrictionLaw;
use model::{Params, Rotor, RotorSystem};

#[test]
fn one_event_function_alone_is_the_full_pass_entry() {
    let mut p = Params::baseline();
    let mut rng = Rng::new(31);
    for friction in [FrictionLaw::Coulomb, FrictionLaw::Tanh { v0: 0.05 }] {
        p.friction = friction;
        let rotor = Rotor::from_params(&p);
        for case in CASES {
            for _ in 0..40 {
                let (x, modes) = random_state(&rotor, &p, case, &mut rng);
                let mut sys = RotorSystem::new(rotor.clone(), &x);
                sys.set_modes(&modes);
                if let Err(e) = check_event_consistency(&sys, 0.0, &x) {
                    panic!("{case:?}, {friction:?}, modes {modes:?}: {e}");
                }
            }
        }
    }
}
