//! The driver's contract: typed errors on bad input, step outcomes, terminal events,
//! simultaneous events, no event at the initial time, dense output access.

use integrator::problems::{ExpSin, HarmonicLevel};
use integrator::{
    Direction, Error, EventAction, HybridSystem, IntegrateOutcome, Integrator, Method, Observer,
    Settings, StepOutcome, Tolerance,
};

/// `x' = 1` with events `x - r_i` (rising) at given roots; optionally terminal.
struct Ramp {
    roots: Vec<f64>,
    stop: bool,
    calls: Vec<(f64, Vec<usize>)>,
}

impl Ramp {
    fn new(roots: &[f64], stop: bool) -> Self {
        Ramp {
            roots: roots.to_vec(),
            stop,
            calls: Vec::new(),
        }
    }
}

impl HybridSystem for Ramp {
    fn dim(&self) -> usize {
        1
    }
    fn n_events(&self) -> usize {
        self.roots.len()
    }
    fn rhs(&self, _t: f64, _x: &[f64], dx: &mut [f64]) {
        dx[0] = 1.0;
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        for (g, r) in g.iter_mut().zip(&self.roots) {
            *g = x[0] - r;
        }
    }
    fn event_rates(&self, _t: f64, _x: &[f64], dx: &[f64], dg: &mut [f64]) {
        dg.fill(dx[0]);
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Rising
    }
    fn on_events(&mut self, t: f64, _x: &mut [f64], fired: &[usize]) -> EventAction {
        self.calls.push((t, fired.to_vec()));
        if self.stop {
            EventAction::Stop
        } else {
            EventAction::Continue
        }
    }
}

/// `x' = x^2`: blows up at `t = 1` from `x0 = 1`.
struct Blowup;

impl HybridSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[0] * x[0];
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

#[test]
fn nan_in_initial_state_is_reported_with_its_index() {
    let err = Integrator::new(
        HarmonicLevel::new(1.0, 0.0),
        Method::Dopri5,
        Settings::default(),
        0.0,
        &[1.0, f64::NAN],
    )
    .unwrap_err();
    assert!(matches!(err, Error::NonFiniteState { index: 1, value } if value.is_nan()));
    assert!(err.to_string().contains("x[1] = NaN"), "{err}");
}

#[test]
fn wrong_state_length() {
    let err = Integrator::new(
        ExpSin,
        Method::Dop853,
        Settings::default(),
        0.0,
        &[1.0, 2.0],
    )
    .unwrap_err();
    assert_eq!(
        err,
        Error::StateLength {
            expected: 1,
            got: 2
        }
    );
}

/// The error of an integrator of the harmonic oscillator (state `[1, 0]`) with settings
/// `s`, which must be refused.
fn harmonic_error(s: Settings) -> Error {
    Integrator::new(
        HarmonicLevel::new(1.0, 0.0),
        Method::Dopri5,
        s,
        0.0,
        &[1.0, 0.0],
    )
    .unwrap_err()
}

#[test]
fn non_positive_tolerances_are_rejected_with_their_value() {
    let s = Settings::with_tolerances(-1e-3, 1e-12);
    let err = Integrator::new(ExpSin, Method::Dopri5, s, 0.0, &[1.0]).unwrap_err();
    assert!(err.to_string().contains("rtol[0] = -0.001"), "{err}");
    // Per component: a zero one, and too few of them for the two states.
    for (atol, expected) in [
        (
            vec![1e-12, 0.0],
            Error::NonPositiveTolerance {
                name: "atol",
                index: 1,
                value: 0.0,
            },
        ),
        (
            vec![1e-12],
            Error::ToleranceLength {
                name: "atol",
                expected: 2,
                got: 1,
            },
        ),
    ] {
        let s = Settings {
            atol: Tolerance::PerComponent(atol),
            ..Settings::default()
        };
        assert_eq!(harmonic_error(s), expected);
    }
}

#[test]
fn invalid_settings_name_the_field() {
    let s = Settings {
        fixed_step: Some(-0.1),
        ..Settings::default()
    };
    let err = Integrator::new(ExpSin, Method::Dopri5, s, 0.0, &[1.0]).unwrap_err();
    assert!(err.to_string().contains("fixed_step = -0.1"), "{err}");
}

#[test]
fn blow_up_gives_step_size_underflow_near_the_singularity() {
    for method in Method::ALL {
        let mut it = Integrator::new(Blowup, method, Settings::default(), 0.0, &[1.0]).unwrap();
        match it.integrate(2.0, &mut ()) {
            Err(Error::StepSizeUnderflow { t, .. }) => {
                assert!((t - 1.0).abs() < 1e-3, "{method:?}: t = {t}")
            }
            Err(Error::MaxStepsExceeded { t, .. }) => {
                assert!((t - 1.0).abs() < 1e-3, "{method:?}: t = {t}")
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
}

#[test]
fn max_steps_is_enforced() {
    let s = Settings {
        max_steps: 5,
        ..Settings::default()
    };
    let mut it = Integrator::new(ExpSin, Method::Dopri5, s, 0.0, &[1.0]).unwrap();
    let err = it.integrate(100.0, &mut ()).unwrap_err();
    assert!(
        matches!(err, Error::MaxStepsExceeded { max_steps: 5, .. }),
        "{err}"
    );
}

#[test]
fn backward_stop_is_an_error() {
    let mut it = Integrator::new(ExpSin, Method::Dopri5, Settings::default(), 1.0, &[1.0]).unwrap();
    assert_eq!(
        it.step(0.5),
        Err(Error::BackwardStop {
            t: 1.0,
            t_stop: 0.5
        })
    );
}

#[test]
fn step_outcomes_and_dense_output() {
    let mut it = Integrator::new(ExpSin, Method::Dop853, Settings::default(), 0.0, &[1.0]).unwrap();
    let mut out = [0.0];
    let mut n = 0;
    loop {
        let t_old = it.t();
        let outcome = it.step(3.0).unwrap();
        n += 1;
        let dense = it.dense_output().unwrap();
        assert_eq!(dense.t_start(), t_old);
        // Sample the step's interior against the exact solution, state and derivative.
        let tm = 0.5 * (dense.t_start() + dense.t_end());
        it.dense_eval(tm, &mut out).unwrap();
        assert!((out[0] - ExpSin::exact(tm, 1.0)).abs() < 1e-9);
        it.dense_eval_derivative(tm, &mut out).unwrap();
        assert!((out[0] - ExpSin::exact(tm, 1.0) * tm.cos()).abs() < 1e-8);
        assert!(matches!(
            it.dense_eval(dense.t_end() + 1.0, &mut out),
            Err(Error::OutsideDenseInterval { .. })
        ));
        match outcome {
            StepOutcome::Step { t } => assert!(t < 3.0),
            StepOutcome::ReachedStop { t } => {
                assert_eq!(t, 3.0);
                break;
            }
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(n as u64, it.stats().accepted_steps);
    assert_eq!(it.step(3.0).unwrap(), StepOutcome::ReachedStop { t: 3.0 });
}

#[test]
fn terminal_event_stops_and_resume_continues() {
    for method in Method::ALL {
        let mut it = Integrator::new(
            Ramp::new(&[1.0, 2.0], true),
            method,
            Settings::default(),
            0.0,
            &[0.0],
        )
        .unwrap();
        let out = it.integrate(5.0, &mut ()).unwrap();
        let IntegrateOutcome::Terminated { t } = out else {
            panic!("{out:?}")
        };
        assert!((t - 1.0).abs() <= 1e-12, "{t}");
        assert!(it.state()[0] >= 1.0, "state on the far side");
        assert!(matches!(
            it.step(5.0).unwrap(),
            StepOutcome::Terminated { .. }
        ));
        it.resume();
        let out = it.integrate(5.0, &mut ()).unwrap();
        assert!(
            matches!(out, IntegrateOutcome::Terminated { t } if (t - 2.0).abs() <= 2e-12),
            "{method:?}: {out:?} {:?}",
            it.system().calls
        );
        it.resume();
        assert_eq!(
            it.integrate(5.0, &mut ()).unwrap(),
            IntegrateOutcome::Reached { t: 5.0 }
        );
        assert_eq!(it.system().calls.len(), 2);
    }
}

#[test]
fn events_within_tolerance_fire_together_sorted() {
    // Roots 1, 1 + 3e-13 (within the 1e-12 event tolerance), 1 + 1e-9 (outside) and 1
    // again, listed out of order.
    for method in Method::ALL {
        let roots = [1.0 + 1e-9, 1.0, 1.0 + 3e-13, 1.0];
        let mut it = Integrator::new(
            Ramp::new(&roots, false),
            method,
            Settings::default(),
            0.0,
            &[0.0],
        )
        .unwrap();
        it.integrate(2.0, &mut ()).unwrap();
        let calls = &it.system().calls;
        assert_eq!(calls.len(), 2, "{method:?}: {calls:?}");
        assert_eq!(calls[0].1, vec![1, 2, 3]);
        assert_eq!(calls[1].1, vec![0]);
        assert!(
            calls[0].0 >= 1.0 + 2.9e-13 && calls[0].0 <= 1.0 + 2e-12,
            "{}",
            calls[0].0
        );
        assert!((calls[1].0 - (1.0 + 1e-9)).abs() <= 1e-12);
        assert_eq!(it.stats().event_calls, 2);
        assert_eq!(it.stats().fired_events, 4);
    }
}

#[test]
fn event_at_the_initial_time_does_not_fire() {
    for method in Method::ALL {
        // g(t0) = 0 exactly, rising away from zero.
        let mut it = Integrator::new(
            Ramp::new(&[0.0], false),
            method,
            Settings::default(),
            0.0,
            &[0.0],
        )
        .unwrap();
        it.integrate(1.0, &mut ()).unwrap();
        assert!(it.system().calls.is_empty(), "{:?}", it.system().calls);
        // Starting on the level of a harmonic oscillator: the first crossing is the next one.
        let sys = HarmonicLevel::new(1.0, 0.3);
        let exact = sys.crossing_times([0.3, 1.0], 3);
        let mut it = Integrator::new(sys, method, Settings::default(), 0.0, &[0.3, 1.0]).unwrap();
        #[derive(Default)]
        struct Times(Vec<f64>);
        impl<S> Observer<S> for Times {
            fn on_event(&mut self, t: f64, _: &[f64], _: &[f64], _: &[usize], _: &S) {
                self.0.push(t);
            }
        }
        let mut times = Times::default();
        it.integrate(exact[2] + 0.1, &mut times).unwrap();
        assert_eq!(times.0.len(), 3);
        assert!(times.0[0] > 0.1);
        for (t, e) in times.0.iter().zip(&exact) {
            assert!((t - e).abs() < 1e-9);
        }
    }
}

#[test]
fn observer_sees_steps_cut_at_events() {
    struct Check {
        last_end: f64,
        ok: bool,
    }
    impl<S> Observer<S> for Check {
        fn on_step(&mut self, d: &integrator::DenseOutput, _: &S) {
            self.ok &= d.t_start() == self.last_end;
            self.last_end = d.t_end();
        }
        fn on_event(&mut self, t: f64, _: &[f64], _: &[f64], _: &[usize], _: &S) {
            self.ok &= t == self.last_end;
        }
    }
    for method in Method::ALL {
        let mut it = Integrator::new(
            HarmonicLevel::new(5.0, 0.1),
            method,
            Settings::default(),
            0.0,
            &[1.0, 0.0],
        )
        .unwrap();
        let mut c = Check {
            last_end: 0.0,
            ok: true,
        };
        it.integrate(10.0, &mut c).unwrap();
        assert!(c.ok && c.last_end == 10.0);
    }
}

#[test]
fn per_component_tolerances_and_system_mut_restart() {
    let s = Settings {
        rtol: Tolerance::PerComponent(vec![1e-10, 1e-6]),
        atol: Tolerance::PerComponent(vec![1e-12, 1e-6]),
        ..Settings::default()
    };
    let mut it = Integrator::new(
        HarmonicLevel::new(1.0, 2.0),
        Method::Dopri5,
        s,
        0.0,
        &[1.0, 0.0],
    )
    .unwrap();
    it.integrate(1.0, &mut ()).unwrap();
    // Change the frequency mid-run: the field is re-evaluated before the next step.
    it.system_mut().omega = 2.0;
    let x1 = it.state().to_vec();
    it.integrate(2.0, &mut ()).unwrap();
    let exact = HarmonicLevel::new(2.0, 2.0).exact(1.0, [x1[0], x1[1]]);
    assert!(
        (it.state()[0] - exact[0]).abs() < 1e-7,
        "{:?} vs {exact:?}",
        it.state()
    );
}

#[test]
fn event_log_and_sampler() {
    use integrator::{EventLog, Sampler};
    for method in Method::ALL {
        let sys = HarmonicLevel::new(1.0, 0.5);
        let exact = sys.crossing_times([1.0, 0.0], 3);
        let mut it =
            Integrator::new(sys.clone(), method, Settings::default(), 0.0, &[1.0, 0.0]).unwrap();
        let mut both = (EventLog::default(), Sampler::uniform(0.0, 10.0, 0.1));
        it.integrate(10.0, &mut both).unwrap();
        let (log, sampler) = both;
        assert_eq!(log.records.len(), 3);
        for (r, e) in log.records.iter().zip(&exact) {
            assert!((r.t - e).abs() < 1e-9);
            assert_eq!(r.fired, vec![0]);
            assert_eq!(r.x_before, r.x_after);
        }
        assert_eq!(sampler.samples.len(), 101);
        for (t, x) in &sampler.samples {
            let e = sys.exact(*t, [1.0, 0.0]);
            assert!(
                (x[0] - e[0]).abs() < 1e-9 && (x[1] - e[1]).abs() < 1e-9,
                "{t}"
            );
        }
    }
}
