//! Many Jacobian-vector products in one pass of the field (`TangentSystem::jvp_columns`,
//! over `model::real::Duals`) against one dual-number pass per column (`jvp`, itself
//! checked against finite differences in `jacobian.rs`): equal bit for bit, in every
//! contact mode of the pin bearing (6 states) and of the turning race (8 states), for
//! every number of columns (the 8- and 6-lane passes and the column-by-column rest).

mod common;

use common::{CASES, Rng, random_state};
use integrator::TangentSystem;
use model::state::{DPHI, DU, DV, PHI, U, V};
use model::{ContactMode, Params, Rotor, RotorSystem, SlipDir};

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
    let p = Params::baseline();
    let rotor = Rotor::from_params(&p);
    let mut rng = Rng::new(17);
    for case in CASES {
        for _ in 0..5 {
            let (x, modes) = random_state(&rotor, &p, case, &mut rng);
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&modes);
            for cols in 1..=15 {
                check_columns(&sys, &x, cols, &mut rng, &format!("{case:?}"));
            }
        }
    }
}

#[test]
fn turning_race_columns_together_are_the_columns_alone() {
    let mut p = Params::baseline();
    p.apply_overrides(&["bearing=turning_race", "race_inertia=0.7", "kw=1000"])
        .unwrap();
    let rotor = Rotor::from_params(&p);
    assert_eq!(rotor.dim(), 8);
    let mut rng = Rng::new(19);
    for mode in [
        ContactMode::Open,
        ContactMode::Slip(SlipDir::Positive),
        ContactMode::Slip(SlipDir::Negative),
        ContactMode::Stick,
    ] {
        for _ in 0..5 {
            // Pressed into the race, which turns.
            let (r, a) = (
                p.r0 + rng.uniform(0.001, 0.02),
                rng.uniform(0.0, std::f64::consts::TAU),
            );
            let mut x = [0.0; 8];
            x[U] = r * a.cos();
            x[V] = r * a.sin();
            x[DU] = rng.uniform(-2.0, 2.0);
            x[DV] = rng.uniform(-2.0, 2.0);
            x[PHI] = rng.uniform(-10.0, 10.0);
            x[DPHI] = rng.uniform(-1.0, 3.0);
            x[6] = rng.uniform(-3.0, 3.0);
            x[7] = rng.uniform(-1.0, 1.0);
            let mut sys = RotorSystem::new(rotor.clone(), &x);
            sys.set_modes(&[mode]);
            for cols in 1..=17 {
                check_columns(&sys, &x, cols, &mut rng, &format!("race {mode:?}"));
            }
        }
    }
}
