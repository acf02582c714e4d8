//! Convergence on `y' = y cos t`, `y = exp(sin t)`: error proportional to the tolerance
//! in adaptive mode, and the classical orders 5 and 8 in fixed-step mode.

use integrator::problems::{ExpSin, HarmonicLevel};
use integrator::{Integrator, Method, Settings};

const T_END: f64 = 10.0;

fn global_error(method: Method, settings: Settings) -> f64 {
    let mut it = Integrator::new(ExpSin, method, settings, 0.0, &[1.0]).unwrap();
    it.integrate(T_END, &mut ()).unwrap();
    assert_eq!(it.t(), T_END);
    (it.state()[0] - ExpSin::exact(T_END, 1.0)).abs()
}

/// Least-squares slope of `ln y` against `ln x`.
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let lx: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
    let ly: Vec<f64> = ys.iter().map(|y| y.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn error_proportional_to_tolerance() {
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    for method in Method::ALL {
        let errs: Vec<f64> = tols
            .iter()
            .map(|&tol| global_error(method, Settings::with_tolerances(tol, tol)))
            .collect();
        let p = slope(&tols, &errs);
        eprintln!("{method:?}: errors {errs:?}, slope {p:.3}");
        assert!((0.8..=1.2).contains(&p), "{method:?}: slope {p}");
        for (tol, err) in tols.iter().zip(&errs) {
            assert!(*err < 100.0 * tol, "{method:?}: tol {tol:e} error {err:e}");
        }
    }
}

/// Observed orders `log2(err(h) / err(h/2))` of fixed-step runs.
fn observed_orders(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn fixed_step_order_5_dopri5() {
    let hs = [0.2, 0.1, 0.05, 0.025];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| global_error(Method::Dopri5, Settings::fixed(h)))
        .collect();
    let orders = observed_orders(&errs);
    eprintln!("DOPRI5 on exp(sin t): errors {errs:?}, observed orders {orders:?}");
    for q in &orders[1..] {
        assert!((q - 5.0).abs() <= 0.3, "observed order {q}");
    }
}

#[test]
fn fixed_step_order_8_dop853() {
    // Harmonic oscillator on [0, 100]: the errors of h = 0.8, 0.4, 0.2 sit in the
    // asymptotic range and well above round-off. (On exp(sin t) DOP853 is still
    // pre-asymptotic at these steps, 8.5, and hits round-off below h = 0.1.)
    let sys = HarmonicLevel::new(1.0, 10.0);
    let t_end = 100.0;
    let exact = sys.exact(t_end, [1.0, 0.0]);
    let errs: Vec<f64> = [0.8, 0.4, 0.2]
        .iter()
        .map(|&h| {
            let mut it = Integrator::new(
                sys.clone(),
                Method::Dop853,
                Settings::fixed(h),
                0.0,
                &[1.0, 0.0],
            )
            .unwrap();
            it.integrate(t_end, &mut ()).unwrap();
            it.state()
                .iter()
                .zip(&exact)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let orders = observed_orders(&errs);
    eprintln!("DOP853 on the harmonic oscillator: errors {errs:?}, observed orders {orders:?}");
    for q in &orders {
        assert!((q - 8.0).abs() <= 0.3, "observed order {q}");
    }
}
