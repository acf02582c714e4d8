//! Forced double-well Duffing oscillator: a period doubling located by continuation in
//! the forcing amplitude against a brute-force sweep of the stroboscopic map.

use continuation::continuation::continue_branch;
use continuation::problems::Duffing;
use continuation::shooting::{ShootSettings, find_orbit, section_map};
use continuation::{BifurcationKind, Family};

mod common;
use common::{DuffingIn, duffing_section, first_of};

fn base() -> Duffing {
    Duffing {
        c: 0.3,
        k: -1.0,
        b: 1.0,
        force: 0.1,
        omega: 1.2,
    }
}

/// Brute force: iterate the stroboscopic map 600 times from `x`, report whether the
/// last points repeat with period one (returns the final point too).
fn period_one_after(sys: &Duffing, x: &[f64]) -> (bool, Vec<f64>) {
    let sec = duffing_section();
    let set = ShootSettings {
        returns: 600,
        ..ShootSettings::default()
    };
    let a = section_map(sys, &sec, x, &set).unwrap().x;
    let mut a0 = a.clone();
    a0[2] = 0.0;
    let one = ShootSettings::default();
    let b = section_map(sys, &sec, &a0, &one).unwrap().x;
    ((a0[0] - b[0]).abs() + (a0[1] - b[1]).abs() < 1e-6, a0)
}

#[test]
fn period_doubling_matches_sweep() {
    let sec = duffing_section();
    let d = base();
    let orbit = find_orbit(&d, &sec, &[1.0, 0.0, 0.0], &ShootSettings::default()).unwrap();
    let set = common::arclength(0.01, 0.02, 300, (f64::NEG_INFINITY, 0.4));
    let br = continue_branch(
        &DuffingIn::force(d.clone()),
        &sec,
        &orbit.x,
        d.force,
        1.0,
        &set,
    )
    .unwrap();
    for b in &br.bifurcations {
        println!(
            "{:?} at F = {:.10}, multipliers {:?}",
            b.kind, b.point.p, b.point.multipliers
        );
    }
    let pd = first_of(&br, BifurcationKind::PeriodDoubling).point.p;
    // Sweep F upwards with the attractor followed (start from the previous end point).
    let mut x = orbit.x.clone();
    let df = 1e-3;
    let mut f = pd - 0.01;
    let mut last_one = None;
    while f < pd + 0.01 {
        let (one, end) = period_one_after(&DuffingIn::force(d.clone()).build(f), &x);
        x = end;
        if one {
            last_one = Some(f);
        } else {
            break;
        }
        f += df;
    }
    let last_one = last_one.expect("period one below the PD");
    println!(
        "sweep: period one up to F = {last_one:.4}, period two at F = {f:.4}; continuation PD at {pd:.8}"
    );
    assert!(last_one <= pd + 1e-9 && pd <= f + 1e-9);
}
