//! State-transition matrix across events against central finite differences of the flow
//! map: a slip reversal of a friction oscillator (the field jumps, no reset) and an
//! impact of a bouncing ball (velocity reset).

use integrator::problems::{BouncingBall, FrictionOscillator};
use integrator::{HybridSystem, Integrator, Method, Settings, TangentSystem, Variational};

/// Flow map `x0 -> x(t_end)` of a freshly built system.
fn flow<S: HybridSystem>(
    make: &dyn Fn(&[f64]) -> S,
    method: Method,
    x0: &[f64],
    t_end: f64,
) -> Vec<f64> {
    let settings = Settings::with_tolerances(1e-13, 1e-13);
    let mut it = Integrator::new(make(x0), method, settings, 0.0, x0).unwrap();
    it.integrate(t_end, &mut ()).unwrap();
    it.state().to_vec()
}

/// Central differences of the flow map, `fd[i][j] = dx_i(t_end)/dx0_j`.
fn finite_differences<S: HybridSystem>(
    make: &dyn Fn(&[f64]) -> S,
    method: Method,
    x0: &[f64],
    t_end: f64,
) -> Vec<Vec<f64>> {
    let n = x0.len();
    let d = 1e-5;
    let mut fd = vec![vec![0.0; n]; n];
    for j in 0..n {
        let (mut xp, mut xm) = (x0.to_vec(), x0.to_vec());
        xp[j] += d;
        xm[j] -= d;
        let (fp, fm) = (
            flow(make, method, &xp, t_end),
            flow(make, method, &xm, t_end),
        );
        for i in 0..n {
            fd[i][j] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    fd
}

/// The STM from the variational integration, `phi[i][j]`, and the inner system afterwards.
fn stm<S: TangentSystem>(
    sys: S,
    method: Method,
    x0: &[f64],
    t_end: f64,
    error_dim: Option<usize>,
) -> (Vec<Vec<f64>>, S) {
    let n = x0.len();
    let var = Variational::new(sys);
    let z0 = var.initial_state(x0).unwrap();
    let settings = Settings {
        error_dim,
        ..Settings::with_tolerances(1e-13, 1e-13)
    };
    let mut it = Integrator::new(var, method, settings, 0.0, &z0).unwrap();
    it.integrate(t_end, &mut ()).unwrap();
    let z = it.state();
    let phi = (0..n)
        .map(|i| (0..n).map(|j| it.system().phi(z, i, j)).collect())
        .collect();
    (phi, it.into_system().into_inner())
}

/// For every method: the STM of the system `make(x0)` over `[0, t_end]`, with and without
/// `error_dim`, agrees with the finite differences to `1e-6` after exactly one switch
/// (`switches` of the system afterwards), and the finite differences are at least `1e-2`
/// from `smooth`, the STM without the switch (the switch matters for the test).
fn check_one_switch<S: TangentSystem>(
    make: &dyn Fn(&[f64]) -> S,
    x0: &[f64],
    t_end: f64,
    switches: fn(&S) -> usize,
    smooth: &[Vec<f64>],
) {
    for method in Method::ALL {
        let fd = finite_differences(make, method, x0, t_end);
        for error_dim in [None, Some(2)] {
            let (phi, sys) = stm(make(x0), method, x0, t_end, error_dim);
            assert_eq!(switches(&sys), 1, "{method:?}");
            let diff = max_diff(&phi, &fd);
            eprintln!("{method:?} error_dim {error_dim:?}: |Phi - FD| = {diff:e}");
            assert!(diff < 1e-6, "{method:?}: Phi {phi:?} FD {fd:?}");
        }
        assert!(
            max_diff(&fd, smooth) > 1e-2,
            "the switch must matter for this test"
        );
    }
}

fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn saltation_across_friction_reversal() {
    let mu = 0.5;
    let x0 = [2.0, 1.0];
    let t_end: f64 = 2.0; // one reversal, at t = atan(1/2.5) ~ 0.38
    let make = |x: &[f64]| FrictionOscillator::new(mu, x[1]);
    // Without the saltation the STM would be the rotation by t_end.
    let (s, c) = t_end.sin_cos();
    let smooth = vec![vec![c, s], vec![-s, c]];
    check_one_switch(&make, &x0, t_end, |sys| sys.reversals, &smooth);
}

#[test]
fn saltation_across_impact_with_reset() {
    let x0 = [1.0, 0.3];
    let t_end = 0.8; // first impact at ~0.48, apex after it at ~0.8 + ...
    let make = |_: &[f64]| BouncingBall::new(9.81, 0.7, 0.0);
    let smooth = vec![vec![1.0, t_end], vec![0.0, 1.0]];
    check_one_switch(&make, &x0, t_end, |sys| sys.impacts, &smooth);
}

/// Two uncoupled friction oscillators, state `[x1, v1, x2, v2]`, event `i` = slip of
/// oscillator `i`. With equal initial conditions both reverse at the same instant.
#[derive(Clone)]
struct Pair([FrictionOscillator; 2]);

impl HybridSystem for Pair {
    fn dim(&self) -> usize {
        4
    }
    fn n_events(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        for k in 0..2 {
            self.0[k].rhs(t, &x[2 * k..2 * k + 2], &mut dx[2 * k..2 * k + 2]);
        }
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        for k in 0..2 {
            self.0[k].events(t, &x[2 * k..2 * k + 2], &mut g[k..k + 1]);
        }
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        for k in 0..2 {
            self.0[k].event_rates(
                t,
                &x[2 * k..2 * k + 2],
                &dx[2 * k..2 * k + 2],
                &mut dg[k..k + 1],
            );
        }
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> integrator::EventAction {
        for &k in fired {
            self.0[k].on_events(t, &mut x[2 * k..2 * k + 2], &[0]);
        }
        integrator::EventAction::Continue
    }
}

impl TangentSystem for Pair {
    fn jvp(&self, t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        for k in 0..2 {
            self.0[k].jvp(
                t,
                &x[2 * k..2 * k + 2],
                &v[2 * k..2 * k + 2],
                &mut out[2 * k..2 * k + 2],
            );
        }
    }
    fn event_gradient(&self, i: usize, t: f64, x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
        self.0[i].event_gradient(0, t, &x[2 * i..2 * i + 2], &mut grad[2 * i..2 * i + 2]);
    }
}

#[test]
fn simultaneous_events_apply_saltations_in_index_order() {
    let (mu, x0) = (0.5, [2.0, 1.0, 2.0, 1.0]);
    let t_end = 2.0;
    let make = |x: &[f64]| {
        Pair([
            FrictionOscillator::new(mu, x[1]),
            FrictionOscillator::new(mu, x[3]),
        ])
    };
    for method in Method::ALL {
        let fd = finite_differences(&make, method, &x0, t_end);
        let var = Variational::new(make(&x0));
        let z0 = var.initial_state(&x0).unwrap();
        let mut it = Integrator::new(
            var,
            method,
            Settings::with_tolerances(1e-13, 1e-13),
            0.0,
            &z0,
        )
        .unwrap();
        let mut fired = Vec::new();
        while it.t() < t_end {
            if let integrator::StepOutcome::Events { .. } = it.step(t_end).unwrap() {
                fired.push(it.fired().to_vec());
            }
        }
        assert_eq!(
            fired,
            vec![vec![0, 1]],
            "{method:?}: both reversals in one call"
        );
        let z = it.state();
        let phi: Vec<Vec<f64>> = (0..4)
            .map(|i| (0..4).map(|j| it.system().phi(z, i, j)).collect())
            .collect();
        let diff = max_diff(&phi, &fd);
        assert!(diff < 1e-6, "{method:?}: |Phi - FD| = {diff:e}");
    }
}
