//! Grazing of the Shaw-Holmes impact oscillator's period-one orbit, detected, located and
//! continued past, in both directions, against the closed form:
//!
//! ```text
//!     free flight:  x(theta = 0) = a,  x'(theta = 0) = omega b,   least gap d - sqrt(a^2 + b^2),
//!     (a, b) = ((1 - omega^2), 2 zeta omega) / D,   D = (1 - omega^2)^2 + (2 zeta omega)^2,
//!     grazing:      sqrt(a^2 + b^2) = 1/sqrt(D) = d.
//! ```

use continuation::continuation::continue_branch;
use continuation::problems::ShawHolmes;
use continuation::{BifurcationKind, Branch, ContSettings};

mod common;
use common::{E, ZETA, impacting_orbit, in_omega, parameters_of};

/// The free-flight (non-impacting) period-one orbit at phase 0 and its least gap.
fn free_orbit(w: f64, d: f64) -> ([f64; 3], f64) {
    ShawHolmes::new(ZETA, w, E, d).free_flight()
}

/// Asserts that the branch has exactly one grazing, within `1e-8` of the closed form's
/// frequency `w_graze`.
fn assert_one_grazing_at(br: &Branch, w_graze: f64) {
    let g = parameters_of(br, BifurcationKind::Grazing);
    println!(
        "grazings located at {g:?}; closed form {w_graze:.12}; bifurcations {:?}",
        br.bifurcations
            .iter()
            .map(|b| (b.kind, b.point.p))
            .collect::<Vec<_>>()
    );
    assert_eq!(g.len(), 1, "one grazing");
    println!(
        "grazing: |omega - closed form| = {:.1e}",
        (g[0] - w_graze).abs()
    );
    assert!((g[0] - w_graze).abs() < 1e-8);
}

/// The branch continued from the period-one orbit `x0` at frequency `w0` and stop `d`
/// along `direction` with `set`, asserted to graze once, at the closed form's frequency.
fn branch_through_grazing(
    d: f64,
    w0: f64,
    x0: &[f64; 3],
    direction: f64,
    set: &ContSettings,
) -> Branch {
    let w_graze = ShawHolmes::grazing_omega(ZETA, d).unwrap();
    let br = continue_branch(&in_omega(d), &ShawHolmes::section(), x0, w0, direction, set).unwrap();
    assert_one_grazing_at(&br, w_graze);
    br
}

/// Checks every free-flight point of the branch against the closed form; returns how many.
fn check_free_points(br: &Branch, d: f64) -> usize {
    let mut count = 0;
    for pt in br.points.iter().filter(|p| p.gaps[0].fired == 0) {
        let (x, least) = free_orbit(pt.p, d);
        let err = (pt.x[0] - x[0]).abs().max((pt.x[1] - x[1]).abs());
        let gerr = (pt.gaps[0].least_gap - least).abs();
        assert!(err < 1e-9, "free orbit at omega {}: error {err:e}", pt.p);
        assert!(gerr < 1e-9, "least gap at omega {}: error {gerr:e}", pt.p);
        count += 1;
    }
    count
}

#[test]
fn impacting_branch_grazes_and_continues_in_free_flight() {
    // From the stable impacting orbit at omega = 1.7 upwards: fold near 1.87, the saddle
    // branch back down to the grazing (impact velocity -> 0), then the free-flight branch
    // from the grazing upwards.
    let (d, w0) = (0.5, 1.7);
    let set = common::arclength(0.02, 0.02, 400, (f64::NEG_INFINITY, 2.1));
    let br = branch_through_grazing(d, w0, &impacting_orbit(w0, d), 1.0, &set);
    let bif = &br.bifurcations.last().unwrap();
    assert_eq!(bif.events, vec![0]);
    // Beyond it: free flight, the signature updated, up to p_max.
    let last = br.points.last().unwrap();
    assert_eq!(last.gaps[0].fired, 0, "the branch ends in free flight");
    assert!(last.p > 2.0);
    let free = check_free_points(&br, d);
    println!("{free} free-flight points agree with the closed form to 1e-9");
    assert!(free >= 5);
}

#[test]
fn free_flight_branch_grazes_and_continues_on_impacting_orbits() {
    // d = 0.2: the free-flight orbit exists above the grazing frequency, the impacting one
    // with small impact velocity below it. From omega = 2.6 downwards: the least gap
    // reaches zero at the grazing, then impacting orbits (strongly unstable near the
    // grazing, multipliers ~ -1/sqrt(omega_g - omega)).
    let (d, w0) = (0.2, 2.6);
    let set = common::arclength(0.01, 0.01, 60, (2.3, 2.7));
    let br = branch_through_grazing(d, w0, &free_orbit(w0, d).0, -1.0, &set);
    assert!(check_free_points(&br, d) >= 5);
    // Beyond it: impacting orbits matching the closed form, down to p_min.
    let impacting: Vec<_> = br.points.iter().filter(|p| p.gaps[0].fired > 0).collect();
    assert!(impacting.len() >= 5, "continued on impacting orbits");
    let mut worst = 0.0f64;
    for pt in &impacting {
        let sys = ShawHolmes::new(ZETA, pt.p, E, d);
        let err = [1.0, -1.0]
            .iter()
            .filter_map(|&s| sys.period_one(s))
            .map(|o| {
                (pt.x[0] - o.state_at_zero_phase[0])
                    .abs()
                    .max((pt.x[1] - o.state_at_zero_phase[1]).abs())
            })
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(err);
    }
    println!(
        "{} impacting points beyond the grazing, worst distance to the closed form {worst:.1e}",
        impacting.len()
    );
    assert!(worst < 1e-9);
    assert!(br.points.last().unwrap().p < 2.31);
}

#[test]
fn grazing_into_a_nonsmooth_fold_ends_the_branch_there() {
    // d = 0.5: the impacting (saddle) orbit near the grazing lies on the same side as the
    // free-flight one, where Newton from the grazing orbit finds only the free one. The
    // grazing is located and the branch ends there (continue from the impacting side:
    // `impacting_branch_grazes_and_continues_in_free_flight`).
    let (d, w0) = (0.5, 2.0);
    let set = common::arclength(0.02, 0.02, 100, (1.5, f64::INFINITY));
    let br = branch_through_grazing(d, w0, &free_orbit(w0, d).0, -1.0, &set);
    assert!(br.points.iter().all(|p| p.gaps[0].fired == 0));
}
