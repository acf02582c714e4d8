//! The exact (dual-number) Jacobian of the vector field against central finite
//! differences, in every contact mode, at seeded random states.

mod common;

use common::{CASES, Case, assert_jacobian_columns, at_random_states, central_difference};
use integrator::{HybridSystem, TangentSystem};
use model::Params;

fn check_jacobian(p: &Params, cases: &[Case], seed: u64) {
    at_random_states(p, cases, 20, seed, |case, x, modes, sys, _| {
        let field = |y: &[f64; 6]| {
            let mut f = [0.0; 6];
            sys.rotor().field(y, modes, &mut f);
            f
        };
        assert_jacobian_columns(sys, x, field, &format!("{case:?}"));
    });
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
    at_random_states(&Params::baseline(), &CASES, 5, 3, |case, x, _, sys, _| {
        for i in 0..sys.n_events() {
            let mut grad = [0.0; 6];
            sys.event_gradient(i, 0.0, x, &mut grad);
            let scale = grad.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            for k in 0..6 {
                let fd = central_difference(x, k, |y| {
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
    });
}

#[test]
fn event_rates_are_gradients_along_the_field() {
    at_random_states(&Params::baseline(), &CASES, 1, 5, |case, x, _, sys, _| {
        let mut f = [0.0; 6];
        sys.rhs(0.0, x, &mut f);
        let mut rates = [0.0; 15];
        sys.event_rates(0.0, x, &f, &mut rates);
        for i in 0..15 {
            let mut grad = [0.0; 6];
            sys.event_gradient(i, 0.0, x, &mut grad);
            let dot: f64 = grad.iter().zip(&f).map(|(a, b)| a * b).sum();
            assert!(
                (dot - rates[i]).abs() <= 1e-12 * dot.abs().max(1.0),
                "{case:?} event {i}: {dot} vs {}",
                rates[i]
            );
        }
    });
}
