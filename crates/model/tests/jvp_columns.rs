//! Many Jacobian-vector products in one pass of the field (`TangentSystem::jvp_columns`,
//! over `model::real::Duals`) against one dual-number pass per column (`jvp`, itself
//! checked against finite differences in `jacobian.rs`): equal bit for bit, in every
//! contact mode of the pin bearing (6 states) and of the turning race (8 states), for
//! every number of columns (the 8- and 6-lane passes and the column-by-column rest).

mod common;

use common::{CASES, Rng, at_race_states, at_random_states};
use integrator::TangentSystem;
use model::{Params, Rotor, RotorSystem};

/// `jvp_columns` on `cols` random directions against `jvp` column by column.
fn check_columns(sys: &RotorSystem, x: &[f64], cols: usize, rng: &mut Rng, what: &str) {
    let n = x.len();
    let vs: Vec<f64> = (0..n * cols).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let mut many = vec![f64::NAN; n * cols];
    sys.jvp_columns(0.0, x, &vs, &mut many);
    for j in 0..cols {
        let mut one = vec![f64::NAN; n];
        sys.jvp(0.0, x, &vs[j * n..(j + 1) * n], &mut one);
        for i in 0..n {
            assert_eq!(
                many[j * n + i].to_bits(),
                one[i].to_bits(),
                "{what}, {cols} columns: column {j}, component {i}: {} (together) vs {} (alone)",
                many[j * n + i],
                one[i]
            );
        }
    }
}

#[test]
fn pin_bearing_columns_together_are_the_columns_alone() {
    at_random_states(
        &Params::baseline(),
        &CASES,
        5,
        17,
        |case, x, _, sys, rng| {
            for cols in 1..=15 {
                check_columns(sys, x, cols, rng, &format!("{case:?}"));
            }
        },
    );
}

#[test]
fn turning_race_columns_together_are_the_columns_alone() {
    let mut p = Params::baseline();
    p.apply_overrides(&["bearing=turning_race", "race_inertia=0.7", "kw=1000"])
        .unwrap();
    let rotor = Rotor::from_params(&p);
    assert_eq!(rotor.dim(), 8);
    // Pressed into the race, which turns.
    at_race_states(&rotor, &p, 5, 19, |mode, x, sys, rng| {
        for cols in 1..=17 {
            check_columns(sys, x, cols, rng, &format!("race {mode:?}"));
        }
    });
}
