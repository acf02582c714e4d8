//! Harmonic oscillator crossing a level: located crossing times against the closed form.
//!
//! Two separate oracles:
//! * location: every event time brackets the root of the *computed* trajectory to the
//!   event tolerance `1e-12 max(1, |t|)` (near side at `t - tol`, far side at `t`);
//! * accuracy: the event times agree with the analytic crossing times to within the
//!   global integration error, which for `rtol = atol = 1e-10` is the limiting factor
//!   (about `1e-11` after 1000 crossings in `t ~ 3`, growing linearly with time). The
//!   peer is SciPy's DOP853 on the same problem at the same tolerances
//!   (`crates/bench/peers/scipy_harmonic.py`): its worst errors, `5.12e-8` at
//!   `omega = 1` and `3.46e-11` at `omega = 1000` (`4.2e-11` and `1.1e-11` relative to
//!   `max(1, t)`), bound ours from above (ours: `1.49e-8` and `1.57e-11`, or `6.1e-12`
//!   and `5.2e-12` relative). Neither reaches `1e-12 max(1, t)` against the analytic
//!   times at this tolerance: the phase error `rtol 1e-10` admits is the larger term;
//! * location against the closed form without that error: each event time against the
//!   analytic crossing of the exact flow from the state at the start of its step.

use integrator::problems::HarmonicLevel;
use integrator::{DenseOutput, Integrator, Method, Observer, Settings};

/// Records event times and checks the bracket on each step's dense output.
#[derive(Default)]
struct Check {
    times: Vec<f64>,
    level: f64,
    last_dense_ok: bool,
    bracket_failures: usize,
}

impl<S> Observer<S> for Check {
    fn on_step(&mut self, dense: &DenseOutput, _s: &S) {
        // Remember whether the root lies within tol before the end of this (possibly cut) step.
        let t = dense.t_end();
        let tol = 1e-12 * t.abs().max(1.0);
        let mut near = [0.0; 2];
        let mut far = [0.0; 2];
        dense
            .eval((t - tol).max(dense.t_start()), &mut near)
            .unwrap();
        dense.eval(t, &mut far).unwrap();
        let (gn, gf) = (near[0] - self.level, far[0] - self.level);
        self.last_dense_ok = gn * gf <= 0.0 || gf == 0.0;
    }
    fn on_event(&mut self, t: f64, _xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        self.times.push(t);
        if !self.last_dense_ok {
            self.bracket_failures += 1;
        }
    }
}

/// Integrates through `n` crossings; returns the worst deviation from the exact times.
fn run(method: Method, omega: f64, n: usize, tol: f64) -> f64 {
    let sys = HarmonicLevel::new(omega, 0.3);
    let x0 = [1.0, 0.5];
    let exact = sys.crossing_times(x0, n);
    let mut it =
        Integrator::new(sys, method, Settings::with_tolerances(tol, tol), 0.0, &x0).unwrap();
    let mut obs = Check {
        level: 0.3,
        ..Default::default()
    };
    let t_end = exact[n - 1] + 0.25 * std::f64::consts::PI / omega;
    it.integrate(t_end, &mut obs).unwrap();
    assert_eq!(obs.times.len(), n, "{method:?}: crossing count");
    assert_eq!(it.system().crossings, n);
    assert_eq!(
        obs.bracket_failures, 0,
        "{method:?}: root not bracketed within the event tolerance"
    );
    let worst = obs
        .times
        .iter()
        .zip(&exact)
        .map(|(t, e)| (t - e).abs())
        .fold(0.0, f64::max);
    let worst_scaled = obs
        .times
        .iter()
        .zip(&exact)
        .map(|(t, e)| (t - e).abs() / e.abs().max(1.0))
        .fold(0.0, f64::max);
    eprintln!(
        "{method:?} omega={omega} tol={tol:e}: worst |t - t_exact| = {worst:e}, \
         / max(1, t) = {worst_scaled:e}"
    );
    worst
}

/// SciPy's `solve_ivp` DOP853 at `rtol = atol = 1e-10`, worst `|t - t_exact|` over the
/// first 1000 crossings, at `omega = 1` and `omega = 1000`
/// (`crates/bench/peers/scipy_harmonic.py`).
const SCIPY_DOP853_WORST: [(f64, f64); 2] = [(1.0, 5.117e-8), (1000.0, 3.461e-11)];

#[test]
fn dop853_no_less_accurate_than_scipy_dop853() {
    for (omega, scipy) in SCIPY_DOP853_WORST {
        let worst = run(Method::Dop853, omega, 1000, 1e-10);
        assert!(
            worst <= scipy,
            "omega = {omega}: worst {worst:e} above SciPy's {scipy:e}"
        );
    }
}

#[test]
fn thousand_crossings_located_to_event_tolerance() {
    for method in Method::ALL {
        // Fast oscillator: 1000 crossings in t ~ 3.1.
        let worst = run(method, 1000.0, 1000, 1e-10);
        assert!(worst < 1e-10, "{method:?}: {worst:e}");
    }
}

#[test]
fn thousand_crossings_over_long_time() {
    for method in Method::ALL {
        // omega = 1: t ~ 3000, the phase error of the trajectory accumulates.
        let worst = run(method, 1.0, 1000, 1e-10);
        assert!(worst < 1e-7, "{method:?}: {worst:e}");
    }
}

#[test]
fn crossing_times_within_1e12_at_tight_tolerance() {
    // With the trajectory error pushed below 1e-12, the analytic times are met to 1e-12.
    let worst = run(Method::Dop853, 1000.0, 1000, 1e-14);
    assert!(worst <= 1e-12, "{worst:e}");
}

/// Per crossing: the located time against the analytic crossing of the exact flow from the
/// state at the start of the step that contains it.
#[derive(Default)]
struct LocalCheck {
    sys: Option<HarmonicLevel>,
    step_start: (f64, [f64; 2]),
    /// Worst `|t - t_analytic| / max(1, |t|)`.
    worst_scaled: f64,
    events: usize,
}

impl<S> Observer<S> for LocalCheck {
    fn on_step(&mut self, dense: &DenseOutput, _s: &S) {
        let mut x = [0.0; 2];
        dense.eval(dense.t_start(), &mut x).unwrap();
        self.step_start = (dense.t_start(), x);
    }
    fn on_event(&mut self, t: f64, _xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        let sys = self.sys.as_ref().unwrap();
        let (t0, x0) = self.step_start;
        // The step may start on the far side of the previous crossing, a rounding away
        // from it: take the analytic crossing nearest to the located one.
        let nearest = sys
            .crossing_times(x0, 2)
            .into_iter()
            .map(|dt| t0 + dt)
            .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
            .unwrap();
        self.worst_scaled = self
            .worst_scaled
            .max((t - nearest).abs() / t.abs().max(1.0));
        self.events += 1;
    }
}

/// The located event times are within `1e-12 max(1, |t|)` of the analytic crossing times
/// of the flow through each step's initial state: location error, free of the trajectory
/// error accumulated before the step (which the tests above measure separately).
///
/// At `omega = 1000` one step's own integration error (`~1e-11` in the state at
/// `rtol = 1e-10`) moves a crossing by `~1e-14` in time, so the comparison measures the
/// location. (At `omega = 1` the same state error is `~1e-11` in time: there the
/// tolerance, not the location, limits the agreement; measured 1.8e-12 max(1, t) for
/// DOP853 and 2.7e-12 for DP5 on the steps through `t = 8.05`.)
#[test]
fn thousand_crossings_within_1e12_of_the_analytic_flow() {
    let omega = 1000.0;
    let mut worst = Vec::new();
    for method in Method::ALL {
        let sys = HarmonicLevel::new(omega, 0.3);
        let x0 = [1.0, 0.5];
        let exact = sys.crossing_times(x0, 1000);
        let mut obs = LocalCheck {
            sys: Some(sys.clone()),
            ..Default::default()
        };
        let settings = Settings::with_tolerances(1e-10, 1e-10);
        let mut it = Integrator::new(sys, method, settings, 0.0, &x0).unwrap();
        let t_end = exact[999] + 0.25 * std::f64::consts::PI / omega;
        it.integrate(t_end, &mut obs).unwrap();
        assert_eq!(obs.events, 1000, "{method:?}");
        eprintln!(
            "{method:?} omega={omega}: worst |t - t_analytic| / max(1, t) = {:e}",
            obs.worst_scaled
        );
        worst.push((method, obs.worst_scaled));
    }
    for (method, w) in worst {
        assert!(w <= 1e-12, "{method:?}: {w:e}");
    }
}
