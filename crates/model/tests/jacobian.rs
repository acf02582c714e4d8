//! The exact (dual-number) Jacobian of the vector field against central finite
//! differences, in every contact mode, at seeded random states.

mod common;

use common::{CASES, Case, Rng, central_difference, random_state};
use integrator::{HybridSystem, TangentSystem};
use model::{Params, Rotor, RotorSystem};

fn check_jacobian(p: &Params, cases: &[Case], seed: u64) {
    let rotor = Rotor::from_params(p);
    let mut rng = Rng::new(seed);
    for &case in cases {
        for _ in 0..20 {
            let (x, modes) = random_state(&rotor, p, case, &mut rng);
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&modes);
            for k in 0..6 {
                let mut e = [0.0; 6];
                e[k] = 1.0;
                let mut jcol = [0.0; 6];
                sys.jvp(0.0, &x, &e, &mut jcol);
                let fd = central_difference(&x, k, |y| {
                    let mut f = [0.0; 6];
                    rotor.field(y, &modes, &mut f);
                    f
                });
                let scale = jcol.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                for i in 0..6 {
                    let err = (fd[i] - jcol[i]).abs() / scale;
                    assert!(
                        err < 1e-7,
                        "{case:?}: dF{i}/dx{k}: exact {} vs fd {} (rel err {err:e}) at {x:?}",
                        jcol[i],
                        fd[i]
                    );
                }
            }
        }
    }
}

#[test]
fn jacobian_matches_central_differences_in_every_mode() {
    check_jacobian(&Params::baseline(), &CASES, 7);
}

#[test]
fn tanh_friction_jacobian_matches_central_differences() {
    let mut p = Params::baseline();
    p.apply_overrides(&["friction_v0=0.05"]).unwrap();
    check_jacobian(&p, &[Case::OnePinSlip, Case::TwoPins, Case::Ring], 11);
}

#[test]
fn event_gradients_match_central_differences() {
    let p = Params::baseline();
    let rotor = Rotor::from_params(&p);
    let mut rng = Rng::new(3);
    for case in CASES {
        for _ in 0..5 {
            let (x, modes) = random_state(&rotor, &p, case, &mut rng);
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&modes);
            for i in 0..sys.n_events() {
                let mut grad = [0.0; 6];
                sys.event_gradient(i, 0.0, &x, &mut grad);
                let scale = grad.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                for k in 0..6 {
                    let fd = central_difference(&x, k, |y| {
                        let mut g = [0.0; 15];
                        sys.events(0.0, y, &mut g);
                        g
                    });
                    assert!(
                        (fd[i] - grad[k]).abs() / scale < 1e-7,
                        "{case:?} event {i} d/dx{k}: {} vs {}",
                        grad[k],
                        fd[i]
                    );
                }
            }
        }
    }
}

#[test]
fn event_rates_are_gradients_along_the_field() {
    let p = Params::baseline();
    let rotor = Rotor::from_params(&p);
    let mut rng = Rng::new(5);
    for case in CASES {
        let (x, modes) = random_state(&rotor, &p, case, &mut rng);
        let mut sys = RotorSystem::new(rotor.clone(), &x);
        sys.set_modes(&modes);
        let mut f = [0.0; 6];
        sys.rhs(0.0, &x, &mut f);
        let mut rates = [0.0; 15];
        sys.event_rates(0.0, &x, &f, &mut rates);
        for i in 0..15 {
            let mut grad = [0.0; 6];
            sys.event_gradient(i, 0.0, &x, &mut grad);
            let dot: f64 = grad.iter().zip(&f).map(|(a, b)| a * b).sum();
            assert!(
                (dot - rates[i]).abs() <= 1e-12 * dot.abs().max(1.0),
                "{case:?} event {i}: {dot} vs {}",
                rates[i]
            );
        }
    }
}
