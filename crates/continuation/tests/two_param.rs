//! Two-parameter curves of the Shaw-Holmes impact oscillator in the (forcing frequency,
//! stop position) plane against the closed form: the grazing curve
//! `(1 - omega^2)^2 + (2 zeta omega)^2 = 1/d^2`, and the period-doubling curve
//! `det(J + I) = 0` of the closed-form impact map.

use continuation::BifurcationKind;
use continuation::continuation::{Bifurcation, continue_branch};
use continuation::problems::ShawHolmes;
use continuation::two_param::{Curve, CurveSettings, Family2, follow_curve};

mod common;
use common::{
    E, ZETA, bisect, branch_through_period_doubling, first_of, in_omega, period_doubling_residual,
};

/// `p` the forcing frequency, `q` the stop position.
struct Plane;

impl Family2 for Plane {
    type System = ShawHolmes;
    fn build(&self, p: f64, q: f64) -> ShawHolmes {
        ShawHolmes::new(ZETA, p, E, q)
    }
}

/// The curve of the bifurcation `start` at stop `d0`, approached along `approach`,
/// followed to the stops `d0 + 0.02 j`, `j = 1..=5` (returned with it) by arclength
/// steps `(h0, h_max, steps)` and backing off by `backoff` (reach 0.3); checked to reach
/// them all.
fn follow_to_five_stops(
    start: &Bifurcation,
    d0: f64,
    approach: f64,
    (h0, h_max, steps): (f64, f64, usize),
    backoff: f64,
) -> (Vec<f64>, Curve) {
    let qs: Vec<f64> = (1..=5).map(|j| d0 + 0.02 * j as f64).collect();
    let set = CurveSettings {
        cont: common::arclength(h0, h_max, steps, (f64::NEG_INFINITY, f64::INFINITY)),
        backoff,
        reach: 0.3,
    };
    let curve = follow_curve(
        &Plane,
        &ShawHolmes::section(),
        start,
        d0,
        approach,
        &qs,
        &set,
    )
    .unwrap();
    assert!(curve.stopped.is_none(), "{:?}", curve.stopped);
    (qs, curve)
}

#[test]
fn grazing_curve_matches_closed_form() {
    // Free-flight orbits approaching the stop from above in omega; d from 0.2 to 0.3.
    let d0 = 0.2;
    let w0: f64 = 2.6;
    let (x0, _) = ShawHolmes::new(ZETA, w0, E, d0).free_flight();
    let cont = common::arclength(0.01, 0.01, 60, (2.0, 2.7));
    let br = continue_branch(&in_omega(d0), &ShawHolmes::section(), &x0, w0, -1.0, &cont).unwrap();
    let start = first_of(&br, BifurcationKind::Grazing);
    let (qs, curve) = follow_to_five_stops(start, d0, -1.0, (0.005, 0.01, 40), 0.03);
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
    let d0 = 0.0;
    let br = branch_through_period_doubling();
    let start = first_of(&br, BifurcationKind::PeriodDoubling);
    let (_, curve) = follow_to_five_stops(start, d0, 1.0, (0.01, 0.02, 200), 0.1);
    let mut worst = 0.0f64;
    let mut prev = start.point.p;
    for cp in &curve.points {
        let exact = bisect(
            |w| period_doubling_residual(w, cp.q),
            prev - 0.2,
            prev + 0.2,
        );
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
