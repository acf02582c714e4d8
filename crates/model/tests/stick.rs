//! The stick (Filippov sliding) mode keeps every sticking contact's slip velocity
//! constant: d(vt)/dtau = 0, whatever the other contacts do.

mod common;

use common::{Case, Rng, random_state};
use model::{ContactMode, Params, Rotor};

#[test]
fn sticking_contacts_have_zero_slip_acceleration() {
    let p = Params::baseline();
    let rotor = Rotor::from_params(&p);
    let mut rng = Rng::new(21);
    for case in [Case::OnePinStick, Case::TwoPinsOneSticking, Case::RingStick] {
        for _ in 0..50 {
            let (x, mut modes) = random_state(&rotor, &p, case, &mut rng);
            if case == Case::TwoPinsOneSticking && rng.uniform(0.0, 1.0) < 0.5 {
                modes[0] = ContactMode::Stick; // both pins stick
            }
            for (j, m) in modes.iter().enumerate() {
                if *m == ContactMode::Stick {
                    let a = rotor.slip_acceleration(&x, &modes, j);
                    assert!(
                        a.abs() < 1e-11,
                        "{case:?}: contact {j} slip acceleration {a:e} while sticking"
                    );
                }
            }
        }
    }
}

#[test]
fn stick_force_lies_between_the_slip_forces_when_both_sides_point_in() {
    // Where vt' < 0 under positive slip and vt' > 0 under negative slip, the equivalent
    // (stick) force is a convex combination of the two slip forces: |lambda| <= mu fN.
    let p = Params::baseline();
    let rotor = Rotor::from_params(&p);
    let mut rng = Rng::new(22);
    let mut checked = 0;
    for _ in 0..2000 {
        let (x, mut modes) = random_state(&rotor, &p, Case::OnePinStick, &mut rng);
        modes[0] = ContactMode::Slip(model::SlipDir::Positive);
        let a_plus = rotor.slip_acceleration(&x, &modes, 0);
        modes[0] = ContactMode::Slip(model::SlipDir::Negative);
        let a_minus = rotor.slip_acceleration(&x, &modes, 0);
        if !(a_plus < 0.0 && a_minus > 0.0) {
            continue;
        }
        modes[0] = ContactMode::Stick;
        rotor.contact_forces(&x, &modes, |_, _, fnormal, lambda| {
            assert!(
                lambda.abs() <= p.mu * fnormal * (1.0 + 1e-12),
                "lambda {lambda} exceeds mu fN = {}",
                p.mu * fnormal
            );
        });
        checked += 1;
    }
    assert!(checked > 20, "only {checked} attracting states sampled");
}
