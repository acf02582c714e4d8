//! The shooting wrapper [`Shot`] keeps the event shortcuts of the system it wraps
//! consistent with its full passes, bit for bit, with and without masked events: root
//! location uses the one-function shortcut, the step ends the full passes.

use continuation::problems::ShawHolmes;
use continuation::section::Shot;
use integrator::{EventConsistency, Integrator, Method, Settings};

#[test]
fn shot_event_shortcuts_agree_with_its_full_passes() {
    let sys = ShawHolmes::new(0.05, 2.0, 0.8, 0.0);
    let x0 = sys
        .period_one(1.0)
        .expect("a period-one orbit")
        .state_at_zero_phase;
    for mask in [&[][..], &[0][..]] {
        let shot = Shot::new(sys.clone(), ShawHolmes::section(), &x0, 20).with_mask(mask);
        let mut it = Integrator::new(shot, Method::Dop853, Settings::default(), 0.0, &x0).unwrap();
        let mut check = EventConsistency::default();
        it.integrate(1e3, &mut check).unwrap();
        assert_eq!(it.system().crossed(), 20, "mask {mask:?}");
        assert!(
            check.checked >= 20,
            "mask {mask:?}: {} steps",
            check.checked
        );
        assert_eq!(check.failure, None, "mask {mask:?}");
    }
}
