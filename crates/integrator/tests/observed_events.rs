//! Observed events (those that do not switch the mode, e.g. a force peak): each root is
//! handed over once, at its time, however many plain steps follow it.
//!
//! Oracle: the harmonic oscillator `x = A cos(w t - p)` crossing a level, whose crossing
//! times are in closed form; the event is declared non-switching, so the integrator neither
//! cuts the step nor restarts at it.

use integrator::problems::HarmonicLevel;
use integrator::{Direction, EventAction, HybridSystem, Integrator, Method, Observer, Settings};

/// [`HarmonicLevel`] with its level crossing as an observed (non-switching) event.
struct Observed(HarmonicLevel);

impl HybridSystem for Observed {
    fn dim(&self) -> usize {
        2
    }
    fn n_events(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx)
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.0.events(t, x, g)
    }
    fn event_rates(&self, t: f64, x: &[f64], dx: &[f64], dg: &mut [f64]) {
        self.0.event_rates(t, x, dx, dg)
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Either
    }
    fn switches(&self, _i: usize) -> bool {
        false
    }
    fn on_events(&mut self, t: f64, x: &mut [f64], fired: &[usize]) -> EventAction {
        self.0.on_events(t, x, fired)
    }
}

#[derive(Default)]
struct Times(Vec<f64>);

impl<S> Observer<S> for Times {
    fn on_event(&mut self, t: f64, _xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        self.0.push(t);
    }
}

#[test]
fn observed_event_reported_once_per_root() {
    for method in Method::ALL {
        for hidden in [true, false] {
            let sys = HarmonicLevel::new(1.0, 0.3);
            let x0 = [1.0, 0.5];
            let exact = sys.crossing_times(x0, 40);
            let mut settings = Settings::with_tolerances(1e-10, 1e-10);
            settings.hidden_crossings = hidden;
            // Short steps: many plain steps after each crossing.
            settings.h_max = 0.05;
            let t_end = exact[39] + 0.3;
            let mut it = Integrator::new(Observed(sys), method, settings, 0.0, &x0).unwrap();
            let mut times = Times::default();
            it.integrate(t_end, &mut times).unwrap();
            assert_eq!(
                times.0.len(),
                40,
                "{method:?} hidden={hidden}: {} reports for 40 crossings",
                times.0.len()
            );
            assert_eq!(it.system().0.crossings, 40, "{method:?} hidden={hidden}");
            for (t, e) in times.0.iter().zip(&exact) {
                assert!(
                    (t - e).abs() <= 1e-8,
                    "{method:?} hidden={hidden}: {t} vs {e}"
                );
            }
        }
    }
}
