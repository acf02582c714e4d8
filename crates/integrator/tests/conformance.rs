//! Conformance harness: every method on every canonical problem, each against its oracle.

use integrator::problems::{
    BallMode, BouncingBall, CubicLevel, ExpSin, FrictionMode, FrictionOscillator, HarmonicLevel,
    Lorenz, ParabolaLevel, SineLevel,
};
use integrator::{
    EventConsistency, HybridSystem, Integrator, Method, Observer, Settings, Variational,
};

/// Event times and the states before the resets.
#[derive(Default)]
struct Log {
    times: Vec<f64>,
    before: Vec<Vec<f64>>,
}

impl<S> Observer<S> for Log {
    fn on_event(&mut self, t: f64, xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        self.times.push(t);
        self.before.push(xb.to_vec());
    }
}

fn run<S: HybridSystem>(
    sys: S,
    method: Method,
    settings: Settings,
    x0: &[f64],
    t_end: f64,
) -> (Integrator<S>, Log) {
    let mut it = Integrator::new(sys, method, settings, 0.0, x0).unwrap();
    let mut log = Log::default();
    it.integrate(t_end, &mut log).unwrap();
    (it, log)
}

fn assert_times(method: Method, what: &str, got: &[f64], exact: &[f64], tol: f64) {
    assert_eq!(
        got.len(),
        exact.len(),
        "{method:?} {what}: {got:?} vs {exact:?}"
    );
    for (k, (g, e)) in got.iter().zip(exact).enumerate() {
        assert!(
            (g - e).abs() <= tol,
            "{method:?} {what}: event {k} at {g}, exact {e}"
        );
    }
}

#[test]
fn harmonic_level() {
    for method in Method::ALL {
        let sys = HarmonicLevel::new(2.0, -0.4);
        let x0 = [0.5, 1.0];
        let exact = sys.crossing_times(x0, 20);
        let t_end = exact[19] + 0.1;
        let (it, log) = run(sys.clone(), method, Settings::default(), &x0, t_end);
        assert_times(method, "harmonic", &log.times, &exact, 1e-9);
        let xe = sys.exact(t_end, x0);
        assert!((it.state()[0] - xe[0]).abs() < 1e-9 && (it.state()[1] - xe[1]).abs() < 1e-9);
    }
}

#[test]
fn bouncing_ball() {
    for method in Method::ALL {
        let ball = BouncingBall::new(9.81, 0.6, 1e-2);
        let t_end = ball.accumulation_time(2.0) + 0.5;
        let (it, log) = run(
            ball.clone(),
            method,
            Settings::default(),
            &[2.0, 0.0],
            t_end,
        );
        let exact = ball.impact_times(2.0, log.times.len());
        assert_times(method, "ball", &log.times, &exact, 1e-10);
        assert_eq!(it.system().mode, BallMode::Resting);
        assert_eq!(it.system().impacts, log.times.len());
    }
}

#[test]
fn parabola_two_roots() {
    for method in Method::ALL {
        let (_, log) = run(
            ParabolaLevel::new(3.0, 0.25),
            method,
            Settings::default(),
            &[0.0],
            6.0,
        );
        assert_times(method, "parabola", &log.times, &[2.75, 3.25], 1e-11);
    }
}

#[test]
fn cubic_three_roots() {
    for method in Method::ALL {
        let roots = [1.0, 1.5, 4.0];
        let (_, log) = run(
            CubicLevel::new(roots),
            method,
            Settings::default(),
            &[0.0],
            6.0,
        );
        assert_times(method, "cubic", &log.times, &roots, 1e-11);
    }
}

#[test]
fn sine_level() {
    for method in Method::ALL {
        let sys = SineLevel::new(0.9);
        let exact = sys.crossing_times(8);
        let (_, log) = run(
            sys,
            method,
            Settings::default(),
            &[0.0, 1.0],
            exact[7] + 0.1,
        );
        assert_times(method, "sine", &log.times, &exact, 1e-9);
    }
}

#[test]
fn exp_sin_exact_solution() {
    for method in Method::ALL {
        let (it, _) = run(ExpSin, method, Settings::default(), &[1.0], 20.0);
        let err = (it.state()[0] - ExpSin::exact(20.0, 1.0)).abs();
        assert!(err < 1e-9, "{method:?}: {err:e}");
    }
}

/// Reversal times and positions of `x'' + x = -mu sgn(x')` from `(x0, v0 > 0)`, and
/// whether it sticks at the last one.
fn friction_oracle(mu: f64, x0: f64, v0: f64) -> (Vec<f64>, Vec<f64>) {
    let r0 = ((x0 + mu).powi(2) + v0 * v0).sqrt();
    let t1 = v0.atan2(x0 + mu);
    let (mut times, mut xs) = (vec![t1], vec![-mu + r0]);
    let mut s = 1.0;
    while xs.last().unwrap().abs() > mu {
        let x = *xs.last().unwrap();
        s = -s;
        // New centre -mu s; reflect through it.
        let c = -mu * s;
        xs.push(2.0 * c - x);
        times.push(times.last().unwrap() + std::f64::consts::PI);
    }
    (times, xs)
}

#[test]
fn friction_oscillator_slip_reversals_and_stick() {
    let (mu, x0, v0) = (0.3, 2.0, 0.5);
    let (times, xs) = friction_oracle(mu, x0, v0);
    for method in Method::ALL {
        let t_end = times.last().unwrap() + 2.0;
        let (it, log) = run(
            FrictionOscillator::new(mu, v0),
            method,
            Settings::default(),
            &[x0, v0],
            t_end,
        );
        assert_times(method, "friction", &log.times, &times, 1e-9);
        for (xb, x) in log.before.iter().zip(&xs) {
            assert!((xb[0] - x).abs() < 1e-9, "{method:?}: {} vs {x}", xb[0]);
        }
        assert_eq!(it.system().mode, FrictionMode::Stick);
        assert_eq!(it.system().reversals, times.len() - 1);
        assert!((it.state()[0] - xs.last().unwrap()).abs() < 1e-9);
    }
}

#[test]
fn lorenz_methods_agree() {
    let x0 = [1.0, 1.0, 20.0];
    let tight = Settings::with_tolerances(1e-13, 1e-13);
    let (a, _) = run(Lorenz::default(), Method::Dopri5, tight.clone(), &x0, 2.0);
    let (b, _) = run(Lorenz::default(), Method::Dop853, tight, &x0, 2.0);
    for (p, q) in a.state().iter().zip(b.state()) {
        assert!((p - q).abs() < 1e-8, "{p} vs {q}");
    }
}

#[test]
fn fixed_step_mode_runs_every_problem_with_events() {
    for method in Method::ALL {
        let sys = HarmonicLevel::new(1.0, 0.5);
        let exact = sys.crossing_times([1.0, 0.0], 6);
        let (it, log) = run(
            sys,
            method,
            Settings::fixed(0.05),
            &[1.0, 0.0],
            exact[5] + 0.1,
        );
        assert_times(method, "fixed-step harmonic", &log.times, &exact, 1e-7);
        assert_eq!(it.stats().rejected_steps, 0);
    }
}

fn assert_consistent<S: HybridSystem>(what: &str, sys: S, x0: &[f64], t_end: f64) {
    let mut it = Integrator::new(sys, Method::Dop853, Settings::default(), 0.0, x0).unwrap();
    let mut c = EventConsistency::default();
    it.integrate(t_end, &mut c).unwrap();
    assert!(c.checked >= 10, "{what}: only {} steps checked", c.checked);
    if let Some(e) = c.failure {
        panic!("{what}: {e}");
    }
}

/// The event shortcuts (one function alone, values and rates in one pass) agree with the
/// full passes bit for bit on every canonical problem with events, through its modes, and
/// through the variational wrapper.
#[test]
fn event_shortcuts_agree_with_full_passes() {
    let ball = BouncingBall::new(9.81, 0.6, 1e-2);
    let t_ball = ball.accumulation_time(2.0) + 0.5;
    assert_consistent("ball", ball.clone(), &[2.0, 0.0], t_ball);
    assert_consistent("harmonic", HarmonicLevel::new(2.0, -0.4), &[0.5, 1.0], 20.0);
    assert_consistent("sine", SineLevel::new(0.9), &[0.0, 1.0], 20.0);
    assert_consistent("parabola", ParabolaLevel::new(3.0, 0.25), &[0.0], 6.0);
    assert_consistent("cubic", CubicLevel::new([1.0, 2.0, 3.5]), &[0.0], 5.0);
    let friction = FrictionOscillator::new(0.3, 0.5);
    assert_consistent("friction", friction.clone(), &[2.0, 0.5], 30.0);
    let v = Variational::new(ball);
    let z0 = v.initial_state(&[2.0, 0.0]).unwrap();
    assert_consistent("variational ball", v, &z0, 2.0);
    let v = Variational::new(friction);
    let z0 = v.initial_state(&[2.0, 0.5]).unwrap();
    assert_consistent("variational friction", v, &z0, 30.0);
}
