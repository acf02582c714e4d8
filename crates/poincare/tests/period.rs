//! Period detection and rotation numbers: a synthetic period-3 sequence, the logistic
//! map's period-4 cycle, the Van der Pol limit cycle and the table ball's period-one
//! orbit on their sections (period 1), Lorenz on `z = 27` (no period), and the winding
//! number of a rigid rotation by the golden angle.

use std::f64::consts::PI;

use integrator::Direction;
use poincare::problems::{Lorenz, VanDerPol};
use poincare::{Error, PeriodSettings, Section, detect_period, rotation_number, winding_number};

mod common;
use common::{return_map, table_ball};

#[test]
fn synthetic_period_three() {
    let cycle = [[0.1, 2.0], [0.7, -1.0], [0.4, 0.5]];
    // A transient that converges onto the cycle, then the exact cycle.
    let pts: Vec<Vec<f64>> = (0..60)
        .map(|k| {
            let c = cycle[k % 3];
            let eps = if k < 20 {
                0.3 * 0.5f64.powi(k as i32)
            } else {
                0.0
            };
            vec![c[0] + eps, c[1] - eps]
        })
        .collect();
    let p = detect_period(&pts, &PeriodSettings::default())
        .unwrap()
        .unwrap();
    assert_eq!(p.k, 3);
    assert_eq!(p.mismatch, 0.0);
    // A perturbation of 1e-3 on one point breaks it at tol 1e-6 but not at 1e-2.
    let mut noisy = pts.clone();
    noisy[55][0] += 1e-3;
    assert_eq!(
        detect_period(&noisy, &PeriodSettings::default()).unwrap(),
        None
    );
    let loose = PeriodSettings {
        tol: 1e-2,
        ..Default::default()
    };
    assert_eq!(detect_period(&noisy, &loose).unwrap().unwrap().k, 3);
    // Comparing only the second coordinate (where 55 is exact) finds it again.
    let second = PeriodSettings {
        coordinates: Some(vec![1]),
        ..Default::default()
    };
    assert_eq!(detect_period(&noisy, &second).unwrap().unwrap().k, 3);
}

#[test]
fn logistic_period_four() {
    let mut x = 0.3;
    let pts: Vec<[f64; 1]> = (0..2000)
        .map(|_| {
            x = 3.5 * x * (1.0 - x);
            [x]
        })
        .skip(1900)
        .collect();
    let p = detect_period(&pts, &PeriodSettings::default())
        .unwrap()
        .unwrap();
    assert_eq!(p.k, 4);
}

#[test]
fn limit_cycle_and_impact_orbit_on_their_sections() {
    let sec = Section::coordinate(0, 0.0, 2, Direction::Rising).unwrap();
    let map = return_map(VanDerPol { mu: 1.0 }, sec, &[2.0, 0.0], 250.0);
    let pts: Vec<Vec<f64>> = map
        .map(|p| p.unwrap())
        .filter(|p| p.t > 100.0)
        .map(|p| p.x)
        .collect();
    assert!(pts.len() >= 20, "{}", pts.len());
    let p = detect_period(&pts, &PeriodSettings::default())
        .unwrap()
        .unwrap();
    println!(
        "Van der Pol on x = 0: period {} (mismatch {:e})",
        p.k, p.mismatch
    );
    assert_eq!(p.k, 1);

    // The ball on its angle section theta = 0 mod 2 pi, the phase compared modulo 2 pi.
    let ball = table_ball();
    let orbit = ball.period_one_orbit(true).unwrap();
    let sec = Section::angle(2, 0.0, Direction::Rising).unwrap();
    let map = return_map(ball, sec, &orbit.state, 40.0 * orbit.period);
    let pts: Vec<Vec<f64>> = map.map(|p| p.unwrap().x).collect();
    assert_eq!(pts.len(), 40);
    let s = PeriodSettings {
        angles: vec![2],
        ..Default::default()
    };
    assert_eq!(detect_period(&pts, &s).unwrap().unwrap().k, 1);
    // One turn of the table per return.
    assert!((rotation_number(&pts, 2).unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn lorenz_has_no_period() {
    let sec = Section::coordinate(2, 27.0, 3, Direction::Falling).unwrap();
    let map = return_map(Lorenz::default(), sec, &[1.0, 1.0, 1.0], 400.0);
    let pts: Vec<Vec<f64>> = map
        .map(|p| p.unwrap())
        .filter(|p| p.t > 50.0)
        .map(|p| p.x)
        .collect();
    assert!(pts.len() > 200, "{}", pts.len());
    let s = PeriodSettings {
        k_max: 40,
        ..Default::default()
    };
    assert_eq!(detect_period(&pts, &s).unwrap(), None);
}

#[test]
fn winding_of_a_rigid_rotation() {
    let alpha = (3.0 - 5f64.sqrt()) / 2.0; // golden angle, in turns (< 1/2)
    let pts: Vec<[f64; 2]> = (0..1000)
        .map(|k| {
            let a = 2.0 * PI * alpha * k as f64;
            [1.0 + 0.5 * a.cos(), -2.0 + 0.5 * a.sin()]
        })
        .collect();
    let w = winding_number(&pts, 0, 1, (1.0, -2.0)).unwrap();
    assert!((w - alpha).abs() < 1e-12, "{w} vs {alpha}");
    assert_eq!(
        detect_period(&pts, &PeriodSettings::default()).unwrap(),
        None
    );
}

#[test]
fn errors_name_values() {
    let pts = vec![vec![0.0, 1.0]; 4];
    let e = detect_period(&pts, &PeriodSettings::default()).unwrap_err();
    assert!(e.to_string().contains("4 samples"), "{e}");
    let mut pts = vec![vec![0.0, 1.0]; 20];
    pts[7] = vec![0.0];
    let e = detect_period(&pts, &PeriodSettings::default()).unwrap_err();
    assert_eq!(
        e,
        Error::PointLength {
            index: 7,
            expected: 2,
            got: 1
        }
    );
}
