//! Crossings a sign test at the step ends misses: two roots or a tangency inside one step.
//!
//! Each test runs twice: with `hidden_crossings = false` (the plain sign test) to show
//! that the step really hides the roots, and with the default settings to show that
//! they are found, in order, at the right times.

use integrator::problems::{CubicLevel, ParabolaLevel, SineLevel};
use integrator::{DenseOutput, HybridSystem, Integrator, Method, Observer, Settings};

/// Logs event times and the extent of every accepted step.
#[derive(Default)]
struct Log {
    events: Vec<f64>,
    steps: Vec<(f64, f64)>,
}

impl<S> Observer<S> for Log {
    fn on_step(&mut self, dense: &DenseOutput, _s: &S) {
        self.steps.push((dense.t_start(), dense.t_end()));
    }
    fn on_event(&mut self, t: f64, _xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        self.events.push(t);
    }
}

fn run<S: HybridSystem>(sys: S, method: Method, settings: Settings, x0: &[f64], t_end: f64) -> Log {
    let mut it = Integrator::new(sys, method, settings, 0.0, x0).unwrap();
    let mut log = Log::default();
    it.integrate(t_end, &mut log).unwrap();
    log
}

fn sign_only() -> Settings {
    Settings {
        hidden_crossings: false,
        ..Settings::default()
    }
}

/// The parabola `g = w^2 - (t - 5)^2` (roots `5 -+ w`) run over `[0, 10]`.
fn parabola(w: f64, method: Method, settings: Settings) -> Log {
    run(ParabolaLevel::new(5.0, w), method, settings, &[0.0], 10.0)
}

/// Asserts that the run found exactly the events `roots`, in order, each within `tol`.
fn assert_found(log: &Log, roots: &[f64], tol: f64, method: Method) {
    assert_eq!(
        log.events.len(),
        roots.len(),
        "{method:?}: {:?}",
        log.events
    );
    for (t, r) in log.events.iter().zip(roots) {
        assert!(
            (t - r).abs() <= tol,
            "{method:?}: {t} vs {r} in {:?}",
            log.events
        );
    }
}

/// Whether one logged step contains the whole interval `[a, b]`.
fn one_step_spans(log: &Log, a: f64, b: f64) -> bool {
    log.steps.iter().any(|&(s, e)| s < a && e > b)
}

#[test]
fn grazing_double_crossing() {
    // g = 0.1^2 - (t - 5)^2: positive on (4.9, 5.1), far inside one long step.
    for method in Method::ALL {
        let missed = parabola(0.1, method, sign_only());
        assert!(
            missed.events.is_empty(),
            "{method:?}: sign test found {:?}",
            missed.events
        );
        assert!(
            one_step_spans(&missed, 4.9, 5.1),
            "{method:?}: steps {:?}",
            missed.steps
        );

        let found = parabola(0.1, method, Settings::default());
        assert_found(&found, &[4.9, 5.1], 1e-11, method);
    }
}

#[test]
fn tangency_touch() {
    // g = (1e-5)^2 - (t - 5)^2: touches zero from below, with a maximum of 1e-10 above it,
    // i.e. a grazing excursion of 2e-5 in time, far more than the event tolerance.
    for method in Method::ALL {
        let missed = parabola(1e-5, method, sign_only());
        assert!(missed.events.is_empty(), "{method:?}");
        assert!(one_step_spans(&missed, 5.0 - 1e-5, 5.0 + 1e-5));

        let found = parabola(1e-5, method, Settings::default());
        assert_found(&found, &[5.0 - 1e-5, 5.0 + 1e-5], 1e-11, method);
    }
}

#[test]
fn sine_maximum_just_above_level() {
    // sin t = 1 - 1e-8: two roots 2.8e-4 apart around each maximum, inside one step.
    let level = 1.0 - 1e-8;
    let settings = Settings::with_tolerances(1e-12, 1e-12);
    for method in Method::ALL {
        let sys = SineLevel::new(level);
        let exact = sys.crossing_times(6);
        let t_end = 5.0 * std::f64::consts::PI;
        let missed = run(
            sys.clone(),
            method,
            Settings {
                hidden_crossings: false,
                ..settings.clone()
            },
            &[0.0, 1.0],
            t_end,
        );
        assert!(
            missed.events.len() < 6,
            "{method:?}: sign test found all {:?}",
            missed.events
        );

        let found = run(sys, method, settings.clone(), &[0.0, 1.0], t_end);
        assert_eq!(found.events.len(), 6, "{method:?}: {:?}", found.events);
        for (t, e) in found.events.iter().zip(&exact) {
            // The slope at the roots is only 1.4e-4, so a state error of 1e-12 moves them
            // by about 1e-8.
            assert!((t - e).abs() < 1e-7, "{method:?}: {t} vs {e}");
        }
    }
}

#[test]
fn three_roots_in_one_step_earliest_first() {
    // One sign change across the step (g: - to +), three roots inside: the earliest must
    // come first, then the two others.
    for method in Method::ALL {
        let roots = [3.0, 4.5, 6.5];
        // One step over the whole interval (the solution x = t is exact).
        let one_step = |hidden| Settings {
            h_init: Some(10.0),
            hidden_crossings: hidden,
            ..Settings::default()
        };
        let missed = run(
            CubicLevel::new(roots),
            method,
            one_step(false),
            &[0.0],
            10.0,
        );
        assert!(
            missed.events.len() < 3,
            "{method:?}: sign test found {:?}",
            missed.events
        );

        let found = run(CubicLevel::new(roots), method, one_step(true), &[0.0], 10.0);
        assert_found(&found, &roots, 1e-11, method);
    }
}

/// SciPy issue 9228: `y' = 3t^2 + 12t - 4`, `y(-8) = -120`, i.e.
/// `y = (t + 6)(t + 2)(t - 2)`, event `y = 0` on `(-8, 4)`: SciPy's `solve_ivp` reports
/// only the root at -6 because the steps jump over the other two.
struct Scipy9228;

impl HybridSystem for Scipy9228 {
    fn dim(&self) -> usize {
        1
    }
    fn n_events(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _x: &[f64], dx: &mut [f64]) {
        dx[0] = 3.0 * t * t + 12.0 * t - 4.0;
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = x[0];
    }
    fn event_rates(&self, _t: f64, _x: &[f64], dx: &[f64], dg: &mut [f64]) {
        dg[0] = dx[0];
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> integrator::EventAction {
        integrator::EventAction::Continue
    }
}

#[test]
fn scipy_9228_triple_root() {
    for method in Method::ALL {
        let run_from = |settings: Settings| {
            let mut it = Integrator::new(Scipy9228, method, settings, -8.0, &[-120.0]).unwrap();
            let mut log = Log::default();
            it.integrate(4.0, &mut log).unwrap();
            log
        };
        // The solution is a cubic, integrated exactly: one step may cover the whole
        // interval, as SciPy's steps nearly did.
        let one_step = |hidden| Settings {
            h_init: Some(12.0),
            hidden_crossings: hidden,
            ..Settings::default()
        };
        let missed = run_from(one_step(false));
        assert!(
            missed.events.len() < 3,
            "{method:?}: the sign test alone found {:?}",
            missed.events
        );
        for settings in [one_step(true), Settings::default()] {
            let found = run_from(settings);
            assert_eq!(found.events.len(), 3, "{method:?}: {:?}", found.events);
            for (t, r) in found.events.iter().zip([-6.0, -2.0, 2.0]) {
                assert!((t - r).abs() <= 1e-11, "{method:?}: {:?}", found.events);
            }
        }
    }
}
