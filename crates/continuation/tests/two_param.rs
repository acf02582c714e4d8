//! Two-parameter curves of the Shaw-Holmes impact oscillator in the (forcing frequency,
//! stop position) plane against the closed form: the grazing curve
//! `(1 - omega^2)^2 + (2 zeta omega)^2 = 1/d^2`, and the period-doubling curve
//! `det(J + I) = 0` of the closed-form impact map.

use continuation::continuation::continue_branch;
use continuation::problems::{InOmega, ShawHolmes};
use continuation::two_param::{CurveSettings, Family2, follow_curve};
use continuation::{BifurcationKind, ContSettings};

mod common;
use common::bisect;

const ZETA: f64 = 0.05;
const E: f64 = 0.8;

/// `p` the forcing frequency, `q` the stop position.
struct Plane;

impl Family2 for Plane {
    type System = ShawHolmes;
    fn build(&self, p: f64, q: f64) -> ShawHolmes {
        ShawHolmes::new(ZETA, p, E, q)
    }
}

/// The slice `d = const` in the forcing frequency.
fn at_d(d: f64) -> InOmega {
    InOmega {
        zeta: ZETA,
        restitution: E,
        d,
    }
}

#[test]
fn grazing_curve_matches_closed_form() {
    // Free-flight orbits approaching the stop from above in omega; d from 0.2 to 0.3.
    let d0 = 0.2;
    let w0: f64 = 2.6;
    let (x0, _) = ShawHolmes::new(ZETA, w0, E, d0).free_flight();
    let cont = ContSettings {
        h0: 0.01,
        h_max: 0.01,
        steps: 60,
        p_min: 2.0,
        p_max: 2.7,
        ..ContSettings::default()
    };
    let br = continue_branch(&at_d(d0), &ShawHolmes::section(), &x0, w0, -1.0, &cont).unwrap();
    let start = br
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::Grazing)
        .expect("grazing at d0");
    let qs: Vec<f64> = (1..=5).map(|j| d0 + 0.02 * j as f64).collect();
    let set = CurveSettings {
        cont: ContSettings {
            h0: 0.005,
            h_max: 0.01,
            steps: 40,
            ..ContSettings::default()
        },
        backoff: 0.03,
        reach: 0.3,
    };
    let curve = follow_curve(&Plane, &ShawHolmes::section(), start, d0, -1.0, &qs, &set).unwrap();
    assert!(curve.stopped.is_none(), "{:?}", curve.stopped);
    assert_eq!(curve.points.len(), qs.len() + 1);
    let mut worst = 0.0f64;
    for cp in &curve.points {
        let exact = ShawHolmes::grazing_omega(ZETA, cp.q).unwrap();
        println!(
            "d = {:.2}: omega_graze = {:.12} (closed form {:.12}, diff {:.1e})",
            cp.q,
            cp.point.p,
            exact,
            cp.point.p - exact
        );
        worst = worst.max((cp.point.p - exact).abs());
        assert_eq!(cp.events, vec![0]);
    }
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn period_doubling_curve_matches_closed_form() {
    // The stable impacting branch loses stability through -1 near omega = 2.67 at d = 0.
    let pd = |w: f64, d: f64| {
        let o = ShawHolmes::new(ZETA, w, E, d).period_one(1.0).unwrap();
        let j = o.jacobian;
        1.0 + j[0][0] + j[1][1] + (j[0][0] * j[1][1] - j[0][1] * j[1][0])
    };
    let d0 = 0.0;
    let w0 = 2.5;
    let x0 = ShawHolmes::new(ZETA, w0, E, d0)
        .period_one(1.0)
        .unwrap()
        .state_at_zero_phase;
    let cont = ContSettings {
        h0: 0.02,
        h_max: 0.05,
        steps: 20,
        p_max: 2.8,
        ..ContSettings::default()
    };
    let br = continue_branch(&at_d(d0), &ShawHolmes::section(), &x0, w0, 1.0, &cont).unwrap();
    let start = br
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .expect("period doubling at d0");
    let qs: Vec<f64> = (1..=5).map(|j| d0 + 0.02 * j as f64).collect();
    let set = CurveSettings {
        cont: ContSettings {
            h0: 0.01,
            h_max: 0.02,
            steps: 200,
            ..ContSettings::default()
        },
        backoff: 0.1,
        reach: 0.3,
    };
    let curve = follow_curve(&Plane, &ShawHolmes::section(), start, d0, 1.0, &qs, &set).unwrap();
    assert!(curve.stopped.is_none(), "{:?}", curve.stopped);
    let mut worst = 0.0f64;
    let mut prev = start.point.p;
    for cp in &curve.points {
        let exact = bisect(|w| pd(w, cp.q), prev - 0.2, prev + 0.2);
        prev = exact;
        println!(
            "d = {:.2}: omega_PD = {:.12} (closed form {:.12}, diff {:.1e}), multipliers {:?}",
            cp.q,
            cp.point.p,
            exact,
            cp.point.p - exact,
            cp.point.multipliers
        );
        worst = worst.max((cp.point.p - exact).abs());
    }
    assert!(worst < 1e-8, "{worst:e}");
}
