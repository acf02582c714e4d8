//! Branch switching at the Shaw-Holmes period doubling (d = 0, omega ~ 2.659) onto the
//! period-two branch, checked against brute force: the attractor reached by a long
//! simulation at a parameter of the doubled branch is that branch's orbit.

use continuation::BifurcationKind;
use continuation::problems::ShawHolmes;
use continuation::section::Shot;
use continuation::switching::continue_doubled;
use integrator::{Integrator, Method, Settings};

mod common;
use common::{E, ZETA, branch_through_period_doubling, first_of, impacting_orbit, in_omega};

/// The last `keep` stroboscopic points of a simulation over `returns` forcing periods.
fn simulate(w: f64, x0: &[f64], returns: usize, keep: usize) -> Vec<Vec<f64>> {
    let sys = ShawHolmes::new(ZETA, w, E, 0.0);
    let mut shot = Shot::new(sys, ShawHolmes::section(), x0, returns);
    shot.record = true;
    let mut it = Integrator::new(
        shot,
        Method::Dop853,
        Settings::with_tolerances(1e-12, 1e-13),
        0.0,
        x0,
    )
    .unwrap();
    it.integrate(1e7, &mut ()).unwrap();
    let pts = &it.system().points;
    pts[pts.len() - keep..].to_vec()
}

#[test]
fn doubled_branch_is_the_attractor_beyond_the_period_doubling() {
    let br = branch_through_period_doubling();
    let pd = first_of(&br, BifurcationKind::PeriodDoubling);
    let dset = common::arclength(0.005, 0.01, 30, (pd.point.p - 0.1, pd.point.p + 0.05));
    let (start, doubled) =
        continue_doubled(&in_omega(0.0), &ShawHolmes::section(), pd, 1e-3, &dset).unwrap();
    println!(
        "PD at {:.10}; doubled start at p = {:.10} (split {:.2e}, {} returns)",
        pd.point.p, start.p, start.split, start.returns
    );
    assert_eq!(start.returns, 2);
    assert!(start.split > 1e-4);
    // The doubled branch's points, away from the bifurcation, against simulations.
    let mut checked = 0;
    for pt in doubled
        .points
        .iter()
        .filter(|p| (p.p - pd.point.p).abs() > 0.01)
    {
        let stable = pt.multipliers.iter().all(|m| m.0.hypot(m.1) < 0.98);
        if !stable {
            continue;
        }
        // Start the simulation off the orbit, near the unstable period-one orbit.
        let mut s0 = impacting_orbit(pt.p, 0.0).to_vec();
        s0[0] += 1e-3;
        let pts = simulate(pt.p, &s0, 3000, 2);
        let err = pts
            .iter()
            .map(|q| (q[0] - pt.x[0]).abs().max((q[1] - pt.x[1]).abs()))
            .fold(f64::INFINITY, f64::min);
        let other = (pts[0][0] - pts[1][0]).abs();
        println!(
            "omega = {:.6}: doubled orbit {:?}, simulation {:?}, distance {err:.1e}, multipliers {:?}",
            pt.p,
            &pt.x[..2],
            pts,
            pt.multipliers
        );
        assert!(other > 1e-3, "the attractor has period two");
        // The simulation's impacts near t ~ 1.9e4 are located to 1e-12 |t| ~ 2e-8 in time
        // (the integrator's event tolerance), which bounds its accuracy.
        assert!(err < 1e-7, "{err:e}");
        checked += 1;
    }
    assert!(checked >= 3, "{checked} stable doubled points checked");
}
