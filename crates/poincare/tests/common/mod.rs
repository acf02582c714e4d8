//! Helpers shared by the test files: the vibrating-table ball of the tests, and return
//! maps and sampled series with the default integration from `t = 0`.
//!
//! Each test file is its own crate and uses part of this module.
#![allow(dead_code)]

use integrator::{HybridSystem, Method, Settings};
use poincare::problems::TableBall;
use poincare::{ReturnMap, Section, sample_states};

/// The ball on the vibrating table of the tests (`TableBall::new(1, 0.5, 1.4829, 1)`),
/// whose period-one orbit is stable with real multipliers.
pub fn table_ball() -> TableBall {
    TableBall::new(1.0, 0.5, 1.4829, 1.0)
}

/// The return map of `sys` on `section` from `x0` at `t = 0` up to `t_end` (DOP853,
/// default settings).
pub fn return_map<S: HybridSystem>(
    sys: S,
    section: Section,
    x0: &[f64],
    t_end: f64,
) -> ReturnMap<S> {
    ReturnMap::new(
        sys,
        section,
        Method::Dop853,
        Settings::default(),
        0.0,
        x0,
        t_end,
    )
    .unwrap()
}

/// `n` states of `sys` every `dt` after a transient of 100 from `x0` at `t = 0` (DOP853,
/// default settings).
pub fn sampled<S: HybridSystem>(sys: S, x0: &[f64], dt: f64, n: usize) -> Vec<Vec<f64>> {
    sample_states(
        sys,
        Method::Dop853,
        Settings::default(),
        0.0,
        x0,
        100.0,
        dt,
        n,
    )
    .unwrap()
    .0
}
