//! Shooting on an angle section crossed falling (the phase decreasing), against the
//! closed form of a forced linear system: `x' = -a x + b cos(theta)`, `theta' = -w`.
//! Its periodic orbit is `x = A cos(theta) + B sin(theta)`, `A = a b / (a^2 + w^2)`, so
//! at `theta = 0` it sits at `x = A`; one return takes `2 pi / w` and moves the phase by
//! `-2 pi`; the Floquet multiplier of one return is `exp(-2 pi a / w)`. An angle
//! section crossed either way is refused.

use std::f64::consts::PI;

use continuation::Error;
use continuation::section::Section;
use continuation::shooting::{ShootSettings, find_orbit, multipliers};
use integrator::{Direction, EventAction, HybridSystem, TangentSystem};

#[derive(Clone, Debug)]
struct Forced {
    a: f64,
    b: f64,
    w: f64,
}

impl HybridSystem for Forced {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -self.a * x[0] + self.b * x[1].cos();
        dx[1] = -self.w;
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for Forced {
    fn jvp(&self, _t: f64, x: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = -self.a * v[0] - self.b * x[1].sin() * v[1];
        out[1] = 0.0;
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
    }
}

fn falling(phase: f64) -> Section {
    Section::Angle {
        index: 1,
        phase,
        direction: Direction::Falling,
    }
}

#[test]
fn periodic_orbit_through_a_falling_angle_section() {
    let sys = Forced {
        a: 0.3,
        b: 1.5,
        w: 2.0,
    };
    let amplitude = sys.a * sys.b / (sys.a * sys.a + sys.w * sys.w);
    for returns in [1, 2] {
        let set = ShootSettings {
            returns,
            ..ShootSettings::default()
        };
        let orbit = find_orbit(&sys, &falling(0.0), &[0.0, 0.1], &set).expect("an orbit");
        let k = returns as f64;
        assert!(
            (orbit.x[0] - amplitude).abs() < 1e-9,
            "returns {returns}: x = {} against {amplitude}",
            orbit.x[0]
        );
        assert!(orbit.x[1].abs() < 1e-12, "on the section: {}", orbit.x[1]);
        let period = 2.0 * PI * k / sys.w;
        assert!(
            (orbit.period - period).abs() < 1e-9,
            "returns {returns}: period {} against {period}",
            orbit.period
        );
        // The phase came down by 2 pi per return.
        assert!(
            (orbit.ret.x[1] - (-2.0 * PI * k)).abs() < 1e-9,
            "returns {returns}: phase {}",
            orbit.ret.x[1]
        );
        let mu = multipliers(&falling(0.0), &orbit.ret.dp, 2).expect("multipliers");
        let expected = (-2.0 * PI * sys.a * k / sys.w).exp();
        assert_eq!(mu.len(), 1);
        assert!(
            (mu[0].0 - expected).abs() < 1e-8 && mu[0].1 == 0.0,
            "returns {returns}: multiplier {:?} against {expected}",
            mu[0]
        );
    }
}

#[test]
fn an_angle_crossed_either_way_is_refused() {
    let sys = Forced {
        a: 0.3,
        b: 1.5,
        w: 2.0,
    };
    let either = Section::Angle {
        index: 1,
        phase: 0.0,
        direction: Direction::Either,
    };
    let err = find_orbit(&sys, &either, &[0.0, 0.0], &ShootSettings::default()).unwrap_err();
    assert!(matches!(err, Error::AngleEitherWay), "{err}");
}
