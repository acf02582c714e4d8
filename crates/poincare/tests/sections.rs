//! Sections against analytic crossings: harmonic oscillator (hyperplane and angle),
//! inner events still handled, the tangent flow untouched by section events, and the
//! impact map of the vibrating-table ball on its period-one orbit.

use std::f64::consts::PI;

use integrator::problems::HarmonicLevel;
use integrator::{Direction, Integrator, Method, Settings, Variational};
use poincare::{Error, ImpactMap, ReturnMap, Section, Sectioned};

mod common;
use common::{return_map, table_ball};

/// `x = cos(w t)`, `v = -w sin(w t)` crossing the line `x = c` downwards: the crossings
/// are `t = (acos(c) + 2 pi k) / w`. The inner system's own level event (at 0.5) fires
/// too, between the section crossings.
#[test]
fn hyperplane_crossing_times_to_1e12() {
    let w = 1.3;
    let c = 0.3;
    let sys = HarmonicLevel::new(w, 0.5);
    let section = Section::hyperplane(vec![1.0, 0.0], c, Direction::Falling).unwrap();
    let map = ReturnMap::new(
        sys,
        section,
        Method::Dop853,
        Settings::with_tolerances(1e-13, 1e-15),
        0.0,
        &[1.0, 0.0],
        60.0,
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for (k, p) in map.enumerate() {
        let p = p.unwrap();
        let exact = (c.acos() + 2.0 * PI * k as f64) / w;
        worst = worst.max((p.t - exact).abs());
        assert!((p.x[0] - c).abs() < 1e-13, "{p:?}");
        assert!(p.x[1] < 0.0);
        count += 1;
    }
    println!("hyperplane: {count} crossings, worst |t - t_exact| = {worst:e}");
    assert_eq!(count, 13);
    assert!(worst < 1e-12, "worst crossing-time error {worst:e}");
}

#[test]
fn inner_events_still_fire_and_are_recorded() {
    let sys = HarmonicLevel::new(1.0, 0.5);
    let section = Section::hyperplane(vec![0.0, 1.0], 0.0, Direction::Either).unwrap();
    let wrapped = Sectioned::new(sys, vec![section], &[1.0, 0.0])
        .unwrap()
        .with_recorded_events(&[0])
        .unwrap();
    let mut it = Integrator::new(
        wrapped,
        Method::Dop853,
        Settings::default(),
        0.0,
        &[1.0, 0.0],
    )
    .unwrap();
    it.integrate(10.0, &mut ()).unwrap();
    let s = it.system();
    // Level 0.5 crossed at t = pi/3, 5pi/3, 7pi/3: three inner events, as without sections.
    assert_eq!(s.inner().crossings, 3);
    assert_eq!(s.recorded_events().len(), 3);
    let exact = HarmonicLevel::new(1.0, 0.5).crossing_times([1.0, 0.0], 3);
    for (e, t) in s.recorded_events().iter().zip(exact) {
        assert!((e.t - t).abs() < 5e-11, "{} vs {t}", e.t);
    }
    // v = 0 at t = pi, 2 pi, 3 pi.
    let ts: Vec<f64> = s.crossings().iter().map(|p| p.t).collect();
    assert_eq!(ts.len(), 3);
    for (k, t) in ts.iter().enumerate() {
        assert!((t - PI * (k + 1) as f64).abs() < 5e-11, "{ts:?}");
    }
}

/// The angle section on the table phase of the ball, `theta' = w`, which grows linearly
/// through impacts: crossings of `theta = phi0 mod 2 pi` at
/// `t = (phi0 - theta_0 + 2 pi k) / w` exactly.
#[test]
fn angle_section_on_table_phase() {
    let ball = table_ball();
    let orbit = ball.period_one_orbit(true).unwrap();
    let phi0 = 2.0;
    let section = Section::angle(2, phi0, Direction::Rising).unwrap();
    let map = return_map(ball, section, &orbit.state, 40.0);
    let mut n = 0;
    for (k, p) in map.enumerate() {
        let p = p.unwrap();
        let exact = phi0 - orbit.theta0 + 2.0 * PI * k as f64;
        assert!((p.t - exact).abs() < 1e-12, "t = {}, exact {exact}", p.t);
        assert!(
            ((p.x[2] - phi0).rem_euclid(2.0 * PI)).min((phi0 - p.x[2]).rem_euclid(2.0 * PI))
                < 1e-12
        );
        n += 1;
    }
    assert_eq!(n, 7);
    // Falling direction on an increasing angle: no crossing at all.
    let section = Section::angle(2, phi0, Direction::Falling).unwrap();
    let ball = table_ball();
    let map = return_map(ball, section, &orbit.state, 40.0);
    assert_eq!(map.count(), 0);
}

#[test]
fn impact_map_of_the_period_one_orbit() {
    let ball = table_ball();
    let orbit = ball.period_one_orbit(true).unwrap();
    let map = ImpactMap::new(
        ball,
        &[0],
        Method::Dop853,
        Settings::default(),
        0.0,
        &orbit.state,
        20.0 * orbit.period + 1.0,
    )
    .unwrap();
    let pts: Vec<_> = map.map(|p| p.unwrap()).collect();
    assert_eq!(pts.len(), 20);
    for (k, p) in pts.iter().enumerate() {
        // Impact k + 1 one period after the previous one, at the same phase and speeds.
        assert!((p.t - (k + 1) as f64 * orbit.period).abs() < 1e-9, "{p:?}");
        assert!((p.x_before[1] + orbit.v_plus).abs() < 1e-9);
        assert!((p.x_after[1] - orbit.v_plus).abs() < 1e-9);
    }
}

/// Section events do not disturb the state-transition matrix: the harmonic oscillator's
/// `Phi(t)` is the rotation, with or without a section crossed many times.
#[test]
fn variational_across_sections_is_exact() {
    let w = 1.0;
    let sec = Section::hyperplane(vec![1.0, 0.0], 0.2, Direction::Either).unwrap();
    let sys = Sectioned::new(HarmonicLevel::new(w, 5.0), vec![sec], &[1.0, 0.0]).unwrap();
    let var = Variational::new(sys);
    let z0 = var.initial_state(&[1.0, 0.0]).unwrap();
    let mut it = Integrator::new(var, Method::Dop853, Settings::default(), 0.0, &z0).unwrap();
    let t = 20.0;
    it.integrate(t, &mut ()).unwrap();
    assert_eq!(it.system().inner().crossings().len(), 6);
    let v = it.system();
    let z = it.state();
    let (s, c) = (w * t).sin_cos();
    let exact = [[c, s / w], [-w * s, c]];
    for i in 0..2 {
        for j in 0..2 {
            assert!((v.phi(z, i, j) - exact[i][j]).abs() < 1e-9);
        }
    }
}

#[test]
fn section_errors_name_values() {
    let e = Section::hyperplane(vec![0.0, 0.0], 1.0, Direction::Rising).unwrap_err();
    assert_eq!(e, Error::ZeroNormal { norm: 0.0 });
    let e = Sectioned::new(
        HarmonicLevel::new(1.0, 0.5),
        vec![Section::angle(4, 0.0, Direction::Rising).unwrap()],
        &[1.0, 0.0],
    )
    .unwrap_err();
    assert!(e.to_string().contains("index 4"), "{e}");
    let e = Sectioned::new(HarmonicLevel::new(1.0, 0.5), vec![], &[1.0, 0.0])
        .unwrap()
        .with_recorded_events(&[3])
        .unwrap_err();
    assert!(e.to_string().contains("event index 3"), "{e}");
}

/// Regression: a periodic event function (`sin(x_i - phi0)`, `sin((x_i - phi0) / 2)`)
/// misses crossings when a step spans several branches, as in the free flight of an
/// impact oscillator (a polynomial, integrated exactly in long steps); the first
/// version of the angle section found 12 of these 40 crossings. The branch-tracking
/// linear event functions find them all.
#[test]
fn angle_section_in_long_polynomial_steps() {
    let ball = table_ball();
    let orbit = ball.period_one_orbit(true).unwrap();
    let sec = Section::angle(2, 0.0, Direction::Rising).unwrap();
    let map = return_map(ball, sec, &orbit.state, 40.0 * orbit.period);
    let ts: Vec<f64> = map.map(|p| p.unwrap().t).collect();
    assert_eq!(ts.len(), 40);
    for (k, t) in ts.iter().enumerate() {
        assert!((t - (2.0 * PI * (k + 1) as f64 - orbit.theta0)).abs() < 1e-9);
    }
}

/// An angle swinging back and forth across several branches, `x = 7 sin t`: crossings
/// of `x = 0 mod 2 pi` where `sin t = 2 pi k / 7`, `k in {-1, 0, 1}`, rising where
/// `cos t > 0`, falling where `cos t < 0`.
#[test]
fn angle_section_both_directions() {
    let amp = 7.0;
    let t_end = 30.0;
    let mut exact_up = Vec::new();
    let mut exact_down = Vec::new();
    for k in [-1.0, 0.0, 1.0] {
        let a = (2.0 * PI * k / amp).asin();
        for m in 0..6 {
            let base = 2.0 * PI * m as f64;
            for (t, up) in [(a + base, true), (PI - a + base, false)] {
                if t > 1e-9 && t < t_end {
                    if up {
                        exact_up.push(t)
                    } else {
                        exact_down.push(t)
                    }
                }
            }
        }
    }
    exact_up.sort_by(f64::total_cmp);
    exact_down.sort_by(f64::total_cmp);
    for (dir, exact) in [
        (Direction::Rising, &exact_up),
        (Direction::Falling, &exact_down),
    ] {
        let sec = Section::angle(0, 0.0, dir).unwrap();
        let map = return_map(HarmonicLevel::new(1.0, 100.0), sec, &[0.0, amp], t_end);
        let ts: Vec<f64> = map.map(|p| p.unwrap().t).collect();
        assert_eq!(ts.len(), exact.len(), "{dir:?}: {ts:?} vs {exact:?}");
        for (t, e) in ts.iter().zip(exact.iter()) {
            assert!((t - e).abs() < 1e-9, "{dir:?}: {t} vs {e}");
        }
    }
    let sec = Section::angle(0, 0.0, Direction::Either).unwrap();
    let map = return_map(HarmonicLevel::new(1.0, 100.0), sec, &[0.0, amp], t_end);
    assert_eq!(map.count(), exact_up.len() + exact_down.len());
}

/// The section wrapper keeps its event shortcuts (one function alone, values and rates in
/// one pass) equal to its full passes bit for bit, for the inner impact event, an angle
/// section's two slots and a hyperplane's one, through the ball's impacts.
#[test]
fn sectioned_event_shortcuts_agree_with_full_passes() {
    let ball = table_ball();
    let orbit = ball.period_one_orbit(true).unwrap();
    let sections = vec![
        Section::angle(2, 0.0, Direction::Rising).unwrap(),
        Section::hyperplane(vec![1.0, 0.0, 0.0], 0.1, Direction::Either).unwrap(),
    ];
    let wrapped = Sectioned::new(ball, sections, &orbit.state).unwrap();
    let mut it = Integrator::new(
        wrapped,
        Method::Dop853,
        Settings::default(),
        0.0,
        &orbit.state,
    )
    .unwrap();
    let mut check = integrator::EventConsistency::default();
    it.integrate(20.0 * orbit.period, &mut check).unwrap();
    assert!(check.checked >= 20, "{} steps", check.checked);
    assert_eq!(check.failure, None);
    assert!(!it.system().crossings().is_empty());
}
