//! Continuous extensions: the interpolant's local error inside one step scales as
//! `h^(q+1)` with `q = 4` (DOPRI5) and `q = 7` (DOP853), and it matches the step ends.

use integrator::problems::ExpSin;
use integrator::{Integrator, Method, Settings};

/// Largest interpolation error of a single fixed step of size `h` from `t = 0.3`.
fn interpolation_error(method: Method, h: f64) -> f64 {
    let t0 = 0.3;
    let y0 = ExpSin::exact(t0, 1.0);
    let mut it = Integrator::new(ExpSin, method, Settings::fixed(h), t0, &[y0]).unwrap();
    it.step(t0 + h).unwrap();
    let mut out = [0.0];
    let mut worst: f64 = 0.0;
    for s in [0.2, 0.35, 0.5, 0.65, 0.8] {
        let t = t0 + s * h;
        it.dense_eval(t, &mut out).unwrap();
        worst = worst.max((out[0] - ExpSin::exact(t, 1.0)).abs());
    }
    worst
}

#[test]
fn interpolant_local_orders() {
    for (method, q, hs) in [
        (Method::Dopri5, 4.0, [0.2, 0.1, 0.05]),
        (Method::Dop853, 7.0, [0.4, 0.2, 0.1]),
    ] {
        let errs: Vec<f64> = hs.iter().map(|&h| interpolation_error(method, h)).collect();
        let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        eprintln!("{method:?}: interpolation errors {errs:?}, local orders {orders:?}");
        for p in orders {
            assert!(
                (p - (q + 1.0)).abs() <= 0.5,
                "{method:?}: local order {p}, expected {}",
                q + 1.0
            );
        }
    }
}

#[test]
fn interpolant_matches_step_ends() {
    for method in Method::ALL {
        let mut it = Integrator::new(ExpSin, method, Settings::default(), 0.0, &[1.0]).unwrap();
        it.step(10.0).unwrap();
        let d = it.dense_output().unwrap();
        let (mut a, mut b) = ([0.0], [0.0]);
        d.eval(d.t_start(), &mut a).unwrap();
        d.eval(d.t_end(), &mut b).unwrap();
        assert_eq!(a[0], 1.0);
        assert!((b[0] - it.state()[0]).abs() <= 4.0 * f64::EPSILON);
        d.eval_derivative(d.t_start(), &mut a).unwrap();
        assert!((a[0] - 1.0).abs() <= 1e-14, "{}", a[0]);
    }
}
