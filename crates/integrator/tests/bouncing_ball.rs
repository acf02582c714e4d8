//! Bouncing ball with restitution: impact times in closed form, accumulation, rest.

use integrator::problems::{BallMode, BouncingBall};
use integrator::{Error, Integrator, Method, Observer, Settings};

/// One logged event: time, impact speed, and the mode the ball is in afterwards.
#[derive(Debug, Clone, Copy)]
struct Logged {
    t: f64,
    speed: f64,
    mode: BallMode,
}

#[derive(Default)]
struct Log(Vec<Logged>);

impl Observer<BouncingBall> for Log {
    fn on_event(&mut self, t: f64, xb: &[f64], _xa: &[f64], _fired: &[usize], s: &BouncingBall) {
        self.0.push(Logged {
            t,
            speed: xb[1].abs(),
            mode: s.mode,
        });
    }
}

const H0: f64 = 1.0;
const G: f64 = 9.81;
const E: f64 = 0.8;

/// The ball dropped from `H0` with the rest speed `rest`, run by `method` (default
/// settings) to one time unit past its accumulation time: the integrator, the log of its
/// impacts and the accumulation time.
fn drop_ball(method: Method, rest: f64) -> (Integrator<BouncingBall>, Log, f64) {
    let ball = BouncingBall::new(G, E, rest);
    let t_inf = ball.accumulation_time(H0);
    let mut it = Integrator::new(ball, method, Settings::default(), 0.0, &[H0, 0.0]).unwrap();
    let mut log = Log::default();
    it.integrate(t_inf + 1.0, &mut log).unwrap();
    (it, log, t_inf)
}

#[test]
fn impact_times_and_rest_event() {
    for method in Method::ALL {
        let (it, log, t_inf) = drop_ball(method, 1e-3);
        let exact = it.system().impact_times(H0, log.0.len());
        // Each impact time against the closed form. The trajectory is quadratic, so the
        // steppers are exact and the only error is event location: each impact is placed
        // at most tol = 1e-12 max(1, t) late (far side), and the restart from there shifts
        // the later impacts, so the bound grows with the impact count.
        for (k, (ev, te)) in log.0.iter().zip(&exact).enumerate() {
            let err = (ev.t - te).abs();
            let bound = 3.0 * (k + 1) as f64 * 1e-12 * te.max(1.0);
            assert!(
                err < bound,
                "{method:?} impact {k}: t = {} exact {te} err {err:e}",
                ev.t
            );
        }
        // The last logged event says the ball came to rest, and only the last.
        let last = log.0.last().unwrap();
        assert_eq!(last.mode, BallMode::Resting, "{method:?}");
        assert!(
            log.0[..log.0.len() - 1]
                .iter()
                .all(|e| e.mode == BallMode::Flying)
        );
        assert!(E * last.speed < 1e-3, "{method:?}: came to rest too late");
        assert!(
            E * log.0[log.0.len() - 2].speed >= 1e-3,
            "{method:?}: came to rest too early"
        );
        // Expected number of impacts: first k with e^k v1 < rest speed.
        let v1 = (2.0 * G * H0).sqrt();
        let n_expected = ((1e-3 / v1).ln() / E.ln()).floor() as usize + 1;
        assert_eq!(log.0.len(), n_expected, "{method:?}");
        assert_eq!(it.state(), &[0.0, 0.0]);
        assert!(last.t < t_inf);
        eprintln!(
            "{method:?}: {} impacts, rest at {} (t_inf = {t_inf}), {:?}",
            log.0.len(),
            last.t,
            it.stats()
        );
    }
}

#[test]
fn accumulation_point_reached_without_hanging() {
    // With a tiny rest speed the impacts crowd towards t_inf; the last impact lies
    // within the closed-form tail sum of t_inf.
    for method in Method::ALL {
        let (it, log, t_inf) = drop_ball(method, 1e-7);
        let last = log.0.last().unwrap();
        assert_eq!(last.mode, BallMode::Resting);
        // Remaining flight time after the last impact: 2 e v / (g (1 - e)) with v the last
        // impact speed.
        let tail = 2.0 * E * last.speed / (G * (1.0 - E));
        assert!(
            (last.t + tail - t_inf).abs() < 1e-9,
            "{method:?}: {} + {tail} vs {t_inf}",
            last.t
        );
        assert_eq!(it.t(), t_inf + 1.0);
    }
}

#[test]
fn zeno_without_rest_mode_is_an_error_not_a_hang() {
    for method in Method::ALL {
        let ball = BouncingBall::new(G, E, 0.0);
        let t_inf = ball.accumulation_time(H0);
        let mut it = Integrator::new(ball, method, Settings::default(), 0.0, &[H0, 0.0]).unwrap();
        let result = it.integrate(t_inf + 1.0, &mut ());
        match result {
            Err(Error::Zeno { t, count, .. }) => {
                assert!(
                    (t - t_inf).abs() < 1e-6,
                    "{method:?}: Zeno at {t}, t_inf {t_inf}"
                );
                assert!(count >= Settings::default().zeno_max_events);
            }
            Err(Error::StepSizeUnderflow { t, .. }) => {
                assert!(
                    (t - t_inf).abs() < 1e-6,
                    "{method:?}: underflow at {t}, t_inf {t_inf}"
                );
            }
            other => panic!("{method:?}: expected a Zeno error, got {other:?}"),
        }
    }
}
