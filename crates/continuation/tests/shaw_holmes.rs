//! Shaw-Holmes impact oscillator: period-one orbits, multipliers, fold, period doubling
//! and grazing against the closed form.

use continuation::continuation::continue_branch;
use continuation::problems::ShawHolmes;
use continuation::{BifurcationKind, ContSettings, ShootSettings, find_orbit, multipliers};

mod common;
use common::{
    E, ZETA, bisect, branch_through_period_doubling, first_of, impacting_orbit, in_omega,
    period_doubling_residual,
};

#[test]
fn orbit_and_multipliers_match_closed_form() {
    let set = ShootSettings::default();
    for &(d, w, sign) in &[
        (0.0, 2.0, 1.0),
        (0.0, 2.6, 1.0),
        (0.5, 1.6, 1.0),
        (0.5, 1.8, -1.0),
        (0.2, 1.5, 1.0),
    ] {
        let sys = ShawHolmes::new(ZETA, w, E, d);
        let exact = sys.period_one(sign).unwrap();
        assert!(exact.velocity > 0.0);
        let mut guess = exact.state_at_zero_phase;
        guess[0] += 1e-3;
        guess[1] -= 1e-3;
        let orbit = find_orbit(&sys, &ShawHolmes::section(), &guess, &set).unwrap();
        let ex = (orbit.x[0] - exact.state_at_zero_phase[0]).abs();
        let ev = (orbit.x[1] - exact.state_at_zero_phase[1]).abs();
        let mu = multipliers(&ShawHolmes::section(), &orbit.ret.dp, 3).unwrap();
        let emu = (0..2)
            .map(|i| (mu[i].0 - exact.multipliers[i].0).hypot(mu[i].1 - exact.multipliers[i].1))
            .fold(0.0f64, f64::max);
        println!(
            "d={d} omega={w}: |dx|={ex:.1e} |dv|={ev:.1e} multipliers {mu:?} exact {:?} err {emu:.1e} ({} iters)",
            exact.multipliers, orbit.iterations
        );
        assert!(ex < 1e-9 && ev < 1e-9);
        assert!(emu < 1e-8);
    }
}

#[test]
fn period_doubling_matches_closed_form() {
    // d = 0: the stable branch loses stability through -1 near omega = 2.67.
    let w_pd = bisect(|w| period_doubling_residual(w, 0.0), 2.6, 2.75);
    let br = branch_through_period_doubling();
    let b = first_of(&br, BifurcationKind::PeriodDoubling);
    println!(
        "PD: continuation omega = {:.12}, closed form {:.12}, diff {:.1e}, multipliers {:?}",
        b.point.p,
        w_pd,
        b.point.p - w_pd,
        b.point.multipliers
    );
    assert!((b.point.p - w_pd).abs() < 1e-8);
}

#[test]
fn fold_matches_closed_form() {
    // d = 0.5: the stable branch and the saddle branch meet at a fold near omega = 1.87.
    // (The saddle branch then grazes: tests/grazing.rs.)
    let d = 0.5;
    let c = |w: f64| ShawHolmes::new(ZETA, w, E, d).existence_cosine().abs() - 1.0;
    let w_fold = bisect(c, 1.85, 1.9);
    let w0 = 1.7;
    let x0 = impacting_orbit(w0, d);
    let set = ContSettings {
        h0: 0.02,
        steps: 400,
        p_max: 1.95,
        h_max: 0.02,
        grazing: false,
        ..ContSettings::default()
    };
    let br = continue_branch(&in_omega(d), &ShawHolmes::section(), &x0, w0, 1.0, &set).unwrap();
    let fold = first_of(&br, BifurcationKind::Fold);
    println!(
        "fold: continuation omega = {:.12}, closed form {:.12}, diff {:.1e}",
        fold.point.p,
        w_fold,
        fold.point.p - w_fold
    );
    assert!((fold.point.p - w_fold).abs() < 1e-8);
}
