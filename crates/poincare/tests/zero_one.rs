//! The 0-1 test against known regimes: Lorenz (chaotic, K -> 1), the Van der Pol limit
//! cycle (periodic, K -> 0), a two-frequency quasi-periodic series (K -> 0) and the
//! logistic map at r = 4 (chaotic, conjugate to the tent map) and r = 3.5 (period 4).

use poincare::problems::{Lorenz, VanDerPol};
use poincare::{Error, ZeroOneSettings, zero_one_test};

mod common;
use common::sampled;

fn x_series<S: integrator::HybridSystem>(sys: S, x0: &[f64], dt: f64, n: usize) -> Vec<f64> {
    let xs = sampled(sys, x0, dt, n);
    xs.iter().map(|x| x[0]).collect()
}

#[test]
fn lorenz_is_chaotic() {
    let phi = x_series(Lorenz::default(), &[1.0, 1.0, 1.0], 0.2, 2000);
    let r = zero_one_test(&phi, &ZeroOneSettings::default()).unwrap();
    println!("Lorenz: K = {}", r.k);
    assert!(r.k > 0.9, "K = {}", r.k);
    assert_eq!(r.k_c.len(), 100);
    assert_eq!(r.n_cut, 200);
}

#[test]
fn van_der_pol_is_regular() {
    let phi = x_series(VanDerPol { mu: 1.0 }, &[2.0, 0.0], 0.2, 2000);
    let r = zero_one_test(&phi, &ZeroOneSettings::default()).unwrap();
    println!("Van der Pol: K = {}", r.k);
    assert!(r.k < 0.1, "K = {}", r.k);
}

#[test]
fn quasi_periodic_and_maps() {
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    let phi: Vec<f64> = (0..2000)
        .map(|j| {
            let j = j as f64;
            (j * 0.7).cos() + 0.5 * (j * 0.7 * golden * 3.0).sin()
        })
        .collect();
    let r = zero_one_test(&phi, &ZeroOneSettings::default()).unwrap();
    println!("quasi-periodic: K = {}", r.k);
    assert!(r.k < 0.1, "K = {}", r.k);
    let logistic = |r: f64| {
        let mut x = 0.3;
        (0..3000)
            .map(|_| {
                x = r * x * (1.0 - x);
                x
            })
            .skip(1000)
            .collect::<Vec<f64>>()
    };
    let k4 = zero_one_test(&logistic(4.0), &ZeroOneSettings::default())
        .unwrap()
        .k;
    let k35 = zero_one_test(&logistic(3.5), &ZeroOneSettings::default())
        .unwrap()
        .k;
    println!("logistic: K(4) = {k4}, K(3.5) = {k35}");
    assert!(k4 > 0.9 && k35 < 0.1);
}

#[test]
fn reproducible_and_errors_name_values() {
    let phi: Vec<f64> = (0..500).map(|j| (j as f64 * 1.1).sin()).collect();
    let a = zero_one_test(&phi, &ZeroOneSettings::default()).unwrap();
    let b = zero_one_test(&phi, &ZeroOneSettings::default()).unwrap();
    assert_eq!(a, b);
    let e = zero_one_test(&phi[..40], &ZeroOneSettings::default()).unwrap_err();
    assert!(e.to_string().contains("40 samples"), "{e}");
    let e = zero_one_test(&[2.5; 200], &ZeroOneSettings::default()).unwrap_err();
    assert_eq!(e, Error::ConstantSeries { value: 2.5 });
    let mut bad = phi.clone();
    bad[17] = f64::NAN;
    let e = zero_one_test(&bad, &ZeroOneSettings::default()).unwrap_err();
    assert!(e.to_string().contains("index 17"), "{e}");
}
