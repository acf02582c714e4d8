//! Regime classification from the indicators of the other modules, on systems of known
//! regime: Lorenz (chaotic), the Van der Pol limit cycle and the vibrating-table ball's
//! period-one orbit (periodic, period 1), two incommensurate oscillators (quasi-periodic);
//! and a forced disagreement that must be reported, not hidden.

use integrator::{Direction, EventAction, HybridSystem, TangentSystem};
use poincare::problems::{Lorenz, VanDerPol};
use poincare::{
    ClassifySettings, Indicator, Indicators, LyapunovEvidence, LyapunovSettings, PeriodSettings,
    Regime, Section, ZeroOneSettings, classify, detect_period, lyapunov_spectrum, zero_one_test,
};

mod common;
use common::{return_map, sampled, table_ball};

/// Two uncoupled oscillators of frequencies 1 and the golden mean: a 2-torus.
#[derive(Clone, Copy, Debug)]
struct Torus {
    w: f64,
}

impl HybridSystem for Torus {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
        dx[2] = x[3];
        dx[3] = -self.w * self.w * x[2];
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _f: &[usize]) -> EventAction {
        EventAction::Continue
    }
}

impl TangentSystem for Torus {
    fn jvp(&self, t: f64, _x: &[f64], v: &[f64], out: &mut [f64]) {
        self.rhs(t, v, out);
    }
    fn event_gradient(&self, _i: usize, _t: f64, _x: &[f64], g: &mut [f64]) {
        g.fill(0.0);
    }
}

/// The QR spectrum's settings: over `t_total`, renormalising every `t_renorm`.
fn qr(t_total: f64, t_renorm: f64) -> LyapunovSettings {
    LyapunovSettings {
        t_total,
        t_renorm,
        ..Default::default()
    }
}

/// Runs the three indicators from `x0`: the QR spectrum with `ls`, the 0-1 test on
/// `observable` sampled every `dt`, and period detection with `period` on the return map
/// of `section` up to `t_map`, on its points after `t_skip`.
fn indicators<S: TangentSystem + Clone>(
    sys: S,
    x0: &[f64],
    ls: LyapunovSettings,
    dt: f64,
    observable: impl Fn(&[f64]) -> f64,
    (section, t_skip, t_map): (Section, f64, f64),
    period: &PeriodSettings,
) -> Indicators {
    let spec = lyapunov_spectrum(sys.clone(), 0.0, x0, &ls).unwrap();
    let xs = sampled(sys.clone(), x0, dt, 2000);
    let phi: Vec<f64> = xs.iter().map(|x| observable(x)).collect();
    let k = zero_one_test(&phi, &ZeroOneSettings::default()).unwrap().k;
    let map = return_map(sys, section, x0, t_map);
    let pts: Vec<Vec<f64>> = map
        .map(|p| p.unwrap())
        .filter(|p| p.t > t_skip)
        .map(|p| p.x)
        .collect();
    Indicators {
        lyapunov: Some(LyapunovEvidence::from_spectrum(&spec)),
        zero_one_k: Some(k),
        period: Some(detect_period(&pts, period).unwrap()),
    }
}

#[test]
fn known_regimes() {
    let cs = ClassifySettings::default();
    let ps = PeriodSettings::default();
    let section = Section::coordinate(2, 27.0, 3, Direction::Falling).unwrap();
    let lorenz = indicators(
        Lorenz::default(),
        &[1.0, 1.0, 1.0],
        qr(1000.0, 1.0),
        0.2,
        |x| x[0],
        (section, 50.0, 300.0),
        &ps,
    );
    let section = Section::coordinate(0, 0.0, 2, Direction::Rising).unwrap();
    let vdp = indicators(
        VanDerPol { mu: 1.0 },
        &[2.0, 0.0],
        qr(1000.0, 1.0),
        0.2,
        |x| x[0],
        (section, 100.0, 250.0),
        &ps,
    );
    let ball = table_ball();
    let orbit = ball.period_one_orbit(true).unwrap();
    let tp = orbit.period;
    let section = Section::angle(2, 0.0, Direction::Rising).unwrap();
    let bi = indicators(
        ball,
        &orbit.state,
        qr(200.0 * tp, tp),
        0.7,
        |x| x[0],
        (section, 0.0, 40.0 * tp),
        &PeriodSettings {
            angles: vec![2],
            ..Default::default()
        },
    );
    let w = (1.0 + 5f64.sqrt()) / 2.0;
    let section = Section::coordinate(0, 0.0, 4, Direction::Rising).unwrap();
    let torus = indicators(
        Torus { w },
        &[1.0, 0.0, 0.7, 0.0],
        qr(2000.0, 1.0),
        0.5,
        |x| x[0] + x[2],
        (section, 0.0, 300.0),
        &ps,
    );
    // Each regime by every indicator (the table ball's support not counted).
    for (name, found, regime, support) in [
        ("Lorenz", &lorenz, Regime::Chaotic, Some(3)),
        ("Van der Pol", &vdp, Regime::Periodic(1), Some(3)),
        ("table ball", &bi, Regime::Periodic(1), None),
        ("torus", &torus, Regime::QuasiPeriodic, Some(3)),
    ] {
        let c = classify(found, &cs);
        println!("{name}: {c:?}");
        assert_eq!(c.regime, regime, "{name}");
        assert!(c.unanimous(), "{name}");
        if let Some(n) = support {
            assert_eq!(c.support, n, "{name}");
        }
    }

    // Forced disagreement: period detection with a tolerance as large as the attractor
    // calls Lorenz period 1. The majority still decides, and the dissent is on record.
    let mut forced = lorenz.clone();
    forced.period = Some(Some(poincare::Period {
        k: 1,
        mismatch: 0.5,
    }));
    let c = classify(&forced, &cs);
    assert_eq!(c.regime, Regime::Chaotic);
    assert_eq!(c.dissent, vec![Indicator::Period]);
    assert_eq!(c.support, 2);
    assert!(!c.unanimous());
    assert_eq!(c.indicators, forced);
}
