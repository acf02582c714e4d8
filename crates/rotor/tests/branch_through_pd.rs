//! The branch through a period doubling of our Figure 3 passes through the sweep's dots.
//!
//! At the calibrated parameters the runs from rest of Fig. 3 settle, for `T/Ta` between
//! about 16 and 20, on a lemon orbit hitting pins 1 and 3 that repeats after two rotor
//! revolutions (four peak forces per period). Its branch, continued in `T/Ta` from the
//! orbit found by Newton at one sweep value, loses stability in a period doubling near
//! `T/Ta = 21.98`. The oracles:
//! * the sweep's dots (peak forces of the steady impacts of `fig3`'s own runs from rest)
//!   at every value of its default grid, one in seven from 16.015 to 20, where they show
//!   four force levels, lie on the branch's orbit at that value: every dot within `1e-3`
//!   relative of one of the orbit's four peak forces (the early ones still carry the
//!   transient), the last eight within `1e-6`, and every one of the four peaks is met;
//! * at the located period doubling a multiplier sits at `-1` (distance `< 1e-6`), the
//!   branch is stable below it and unstable above it.

use std::path::Path;

use continuation::BifurcationKind;
use integrator::{Method, Settings};
use model::Params;
use rotor::branches::{
    BranchParameter, FollowSettings, OrbitSettings, RotorFamily, find_rotor_orbit, follow_branch,
};
use rotor::steady::{SteadyCriteria, steady_run};

fn calibrated() -> Params {
    Params::from_toml_file(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/params/calibrated.toml"
    )))
    .expect("data/params/calibrated.toml")
}

/// The default Fig. 3 grid: 2000 values on [1, 30].
fn grid_value(i: usize) -> f64 {
    1.0 + 29.0 * i as f64 / 1999.0
}

/// Worst relative distance of a dot to the orbit's peaks, and whether every peak is met.
fn dots_on_orbit(dots: &[f64], peaks: &[f64], tol: f64) -> (f64, bool) {
    let mut met = vec![false; peaks.len()];
    let mut worst = 0.0f64;
    for &d in dots {
        let (j, e) = peaks
            .iter()
            .enumerate()
            .map(|(j, &f)| (j, (d - f).abs() / f))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("peaks");
        worst = worst.max(e);
        if e <= tol {
            met[j] = true;
        }
    }
    (worst, met.iter().all(|&m| m))
}

/// Number of clusters of the dots (sorted, a new cluster after a relative gap of 1e-3).
fn clusters(dots: &[f64]) -> usize {
    let mut d = dots.to_vec();
    d.sort_by(f64::total_cmp);
    1 + d.windows(2).filter(|w| w[1] - w[0] > 1e-3 * w[1]).count()
}

#[test]
fn period_doubling_branch_passes_through_the_fig3_dots() {
    let p = calibrated();
    let fam = RotorFamily::new(p.clone(), BranchParameter::TorqueRatio).unwrap();
    // The first guess from the same kind of run from rest as the sweep's (its tolerance).
    let set = OrbitSettings {
        transient_rtol: rotor::DEFAULT_RTOL,
        ..OrbitSettings::default()
    };
    let fig3_settings = Settings::with_tolerances(rotor::DEFAULT_RTOL, 1e-11);

    let start = find_rotor_orbit(&fam, grid_value(1035), &set).unwrap();
    assert_eq!(start.k, 2, "two section returns per period");
    assert!(start.stable());
    let mut follow = FollowSettings {
        max_points: 80,
        ..FollowSettings::default()
    };
    follow.cont.p_max = 22.6;
    let branch = follow_branch(&fam, &start, 1.0, &follow, |_| {}).unwrap();
    let shoot = continuation::ShootSettings {
        returns: 2,
        ..set.shoot.clone()
    };

    // Every run of the default Fig. 3 grid (every 7th value from T/Ta = 16.015 to 20)
    // whose dots show four force levels lies on the branch.
    let mut on_branch = Vec::new();
    for i in (1035..=1310).step_by(7) {
        let r = grid_value(i);
        let mut pr = p.clone();
        pr.torque_ratio = r;
        let run = steady_run(
            &pr,
            Method::Dop853,
            &fig3_settings,
            &SteadyCriteria::default(),
        )
        .unwrap();
        let dots: Vec<f64> = run.impacts.iter().map(|i| i.force).collect();
        if !run.settled || dots.len() < 100 || clusters(&dots) != 4 {
            continue;
        }
        // The branch's orbit at exactly this value: Newton from the nearest branch point.
        let near = branch
            .orbits
            .iter()
            .min_by(|a, b| (a.p - r).abs().total_cmp(&(b.p - r).abs()))
            .unwrap();
        let orbit =
            continuation::find_orbit(&fam.system(r), &branch.section, &near.x, &shoot).unwrap();
        let at =
            rotor::branches::evaluate(&fam, &branch.section, &orbit.x, r, 2, &set.shoot).unwrap();
        let peaks = at.peak_forces();
        assert_eq!(peaks.len(), 4, "T/Ta = {r}: four impacts per period");
        // The sweep records from the end of its transient (tau = 300 to 500), where the
        // slowest mode of the orbit (multiplier modulus about 0.87 per period) has not
        // died out: the early dots approach the orbit, the last ones sit on it.
        let (worst, all_met) = dots_on_orbit(&dots, &peaks, 1e-3);
        let (late, _) = dots_on_orbit(&dots[dots.len() - 8..], &peaks, 1e-6);
        eprintln!(
            "T/Ta = {r:.6}: {} dots, orbit peaks {peaks:.4?}, relative distance: worst {worst:.2e}, last 8 dots {late:.2e}",
            dots.len()
        );
        assert!(worst <= 1e-3, "T/Ta = {r}: a dot {worst:e} off the orbit");
        assert!(
            late <= 1e-6,
            "T/Ta = {r}: the last dots {late:e} off the orbit"
        );
        assert!(all_met, "T/Ta = {r}: a peak of the orbit without a dot");
        on_branch.push(r);
    }
    assert!(
        on_branch.len() >= 3,
        "sweep values on the branch: {on_branch:?}"
    );

    // The period doubling ending the stable part of the branch.
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .expect("a period doubling on the branch");
    eprintln!(
        "period doubling at T/Ta = {:.10}, multiplier distance to -1 {:.1e}",
        pd.p, pd.critical_distance
    );
    assert!(pd.critical_distance < 1e-6);
    assert!(
        pd.p > on_branch[on_branch.len() - 1] && pd.p < 22.5,
        "{}",
        pd.p
    );
    for o in &branch.orbits {
        if o.p < pd.p - 0.05 {
            assert!(o.stable(), "stable below the doubling: T/Ta = {}", o.p);
        } else if o.p > pd.p + 0.05 {
            assert!(!o.stable(), "unstable above the doubling: T/Ta = {}", o.p);
        }
    }
}
