//! Pointwise energy balance: dE/dtau along the vector field (exact, by dual numbers)
//! equals motor power plus damping and friction power, in every mode.

mod common;

use common::{CASES, Rng, random_state};
use model::real::{Dual, seed};
use model::{Params, Rotor};

fn check(p: &Params, seed_value: u64) {
    let rotor = Rotor::from_params(p);
    let mut rng = Rng::new(seed_value);
    for case in CASES {
        for _ in 0..50 {
            let (x, modes) = random_state(&rotor, p, case, &mut rng);
            let mut f = [0.0; 6];
            rotor.field(&x, &modes, &mut f);
            let mut xd = [Dual::new(0.0, 0.0); 6];
            seed(&x, &f, &mut xd);
            let de_dt = rotor.energy(&xd, &modes).total().du;
            let pb = rotor.power(&x, &modes);
            let scale = pb.drive.abs() + pb.damping.abs() + pb.friction.abs();
            let err = (de_dt - pb.total()).abs() / scale;
            assert!(
                err < 1e-10,
                "{case:?}: dE/dt = {de_dt}, balance {pb:?} = {} (rel err {err:e})",
                pb.total()
            );
            if matches!(
                case,
                common::Case::OnePinSlip | common::Case::TwoPins | common::Case::Ring
            ) {
                assert!(
                    pb.friction < 0.0,
                    "{case:?}: slipping friction must dissipate, got {}",
                    pb.friction
                );
            }
        }
    }
}

#[test]
fn energy_rate_equals_power_balance_in_every_mode() {
    check(&Params::baseline(), 1);
}

#[test]
fn energy_rate_equals_power_balance_with_linear_motor_and_tanh_friction() {
    let mut p = Params::baseline();
    p.apply_overrides(&[
        "drive=linear",
        "motor_slope=0.7",
        "friction_v0=0.1",
        "zeta=0.05",
    ])
    .unwrap();
    check(&p, 2);
}

#[test]
fn conservative_without_damping_drive_and_friction() {
    let mut p = Params::baseline();
    p.apply_overrides(&["zeta=0", "cq_hat=0", "torque_ratio=0", "mu=0"])
        .unwrap();
    let rotor = Rotor::from_params(&p);
    let mut rng = Rng::new(9);
    // Stick modes are left out: with mu = 0 a contact cannot stick.
    for case in CASES
        .into_iter()
        .filter(|c| !format!("{c:?}").contains("Stick"))
    {
        let (x, modes) = random_state(&rotor, &p, case, &mut rng);
        let mut f = [0.0; 6];
        rotor.field(&x, &modes, &mut f);
        let mut xd = [Dual::new(0.0, 0.0); 6];
        seed(&x, &f, &mut xd);
        let de_dt = rotor.energy(&xd, &modes).total().du;
        let e = rotor.energy(&x, &modes).total();
        assert!(
            de_dt.abs() < 1e-12 * e.max(1.0) * 100.0,
            "{case:?}: dE/dt = {de_dt} with E = {e}"
        );
    }
}
