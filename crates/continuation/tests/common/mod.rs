//! Helpers shared by the test files: the Shaw-Holmes oscillator's setups and closed
//! forms, the forced Duffing oscillator's families and section, and bisection.
//!
//! Each test file is its own crate and uses part of this module.
#![allow(dead_code)]

use continuation::continuation::{Bifurcation, continue_branch};
use continuation::problems::{Duffing, InOmega, ShawHolmes};
use continuation::{BifurcationKind, Branch, ContSettings, Family, Section};
use integrator::Direction;

/// Bisection to machine precision on a closed-form scalar function with a sign change on
/// `[a, b]`.
pub fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) < 0.0, "no bracket");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) * fa > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// Damping ratio of the Shaw-Holmes oscillator in these tests.
pub const ZETA: f64 = 0.05;
/// Its coefficient of restitution.
pub const E: f64 = 0.8;

/// The Shaw-Holmes oscillator with its stop at `d`, in the forcing frequency.
pub fn in_omega(d: f64) -> InOmega {
    InOmega {
        zeta: ZETA,
        restitution: E,
        d,
    }
}

/// The closed-form impacting period-one orbit (the root of sign `+1`) at forcing
/// frequency `w` and stop `d`: its state at phase 0.
pub fn impacting_orbit(w: f64, d: f64) -> [f64; 3] {
    ShawHolmes::new(ZETA, w, E, d)
        .period_one(1.0)
        .unwrap()
        .state_at_zero_phase
}

/// The closed-form period-doubling condition `det(J + I)` of the impacting period-one
/// orbit's impact map at `(w, d)`: zero at a period doubling.
pub fn period_doubling_residual(w: f64, d: f64) -> f64 {
    let o = ShawHolmes::new(ZETA, w, E, d).period_one(1.0).unwrap();
    let j = o.jacobian;
    1.0 + j[0][0] + j[1][1] + (j[0][0] * j[1][1] - j[0][1] * j[1][0])
}

/// The stable impacting branch with the stop at the equilibrium (`d = 0`), continued
/// from `omega = 2.5` upwards to `2.8`, through its period doubling near `2.66`.
pub fn branch_through_period_doubling() -> Branch {
    let (w0, d) = (2.5, 0.0);
    let set = arclength(0.02, 0.05, 20, (f64::NEG_INFINITY, 2.8));
    continue_branch(
        &in_omega(d),
        &ShawHolmes::section(),
        &impacting_orbit(w0, d),
        w0,
        1.0,
        &set,
    )
    .unwrap()
}

/// The first bifurcation of `kind` on the branch (panics, naming the kind, without one).
pub fn first_of(br: &Branch, kind: BifurcationKind) -> &Bifurcation {
    br.bifurcations
        .iter()
        .find(|b| b.kind == kind)
        .unwrap_or_else(|| panic!("no {kind:?} detected"))
}

/// The parameter values of the branch's bifurcations of `kind`, in branch order.
pub fn parameters_of(br: &Branch, kind: BifurcationKind) -> Vec<f64> {
    br.bifurcations
        .iter()
        .filter(|b| b.kind == kind)
        .map(|b| b.point.p)
        .collect()
}

/// The stroboscopic section of the forced Duffing oscillator (forcing phase, index 2).
pub fn duffing_section() -> Section {
    Section::Angle {
        index: 2,
        phase: 0.0,
        direction: Direction::Rising,
    }
}

/// The forced Duffing oscillator in one of its parameters: `base` with that parameter set
/// to the family's `p`.
pub struct DuffingIn {
    base: Duffing,
    set: fn(&mut Duffing, f64),
}

impl DuffingIn {
    /// In the forcing frequency.
    pub fn omega(base: Duffing) -> Self {
        DuffingIn {
            base,
            set: |d, p| d.omega = p,
        }
    }

    /// In the forcing amplitude.
    pub fn force(base: Duffing) -> Self {
        DuffingIn {
            base,
            set: |d, p| d.force = p,
        }
    }
}

impl Family for DuffingIn {
    type System = Duffing;
    fn build(&self, p: f64) -> Duffing {
        let mut d = self.base.clone();
        (self.set)(&mut d, p);
        d
    }
}

/// Continuation settings: a first step `h0`, steps up to `h_max`, at most `steps` of them,
/// the parameter within `p_range`; the rest as [`ContSettings::default`].
pub fn arclength(h0: f64, h_max: f64, steps: usize, p_range: (f64, f64)) -> ContSettings {
    ContSettings {
        h0,
        h_max,
        steps,
        p_min: p_range.0,
        p_max: p_range.1,
        ..ContSettings::default()
    }
}
