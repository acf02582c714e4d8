//! The cost of the event-driven integrator on the baseline rotor, and two peers on the
//! same model (`cargo run --release -p bench --bin bench_integrator [-- --quick]`; the
//! crate's README says what every printed figure is).
//!
//! 1. **Our run** ([`overhead`]): DOP853 at `rtol 1e-10`, `atol 1e-12`, the baseline rotor
//!    at `r = 14.45` from rest to `tau = 2000`, every contact transition logged
//!    ([`run::TransitionLog`]). The run and the costs of its parts alone ([`field_cost`],
//!    on the states the run visited, recorded by [`census`]) are measured in turn over
//!    several rounds and the fastest of each is compared: the overhead ratio
//!    `wall / (rhs_evals x ns_per_eval)`.
//! 2. **SciPy peer** ([`scipy`], `peers/scipy_rotor.py`): `solve_ivp` DOP853 with a numba
//!    right-hand side, `sgn(vt)` friction, no events, against our integrator on the same
//!    problems: the speed ratio `scipy wall / our wall`.
//! 3. **RK4 peer** ([`rk4`]): classical fixed-step RK4 on the main problem: the speed ratio
//!    `rk4 wall / our wall`; and the accuracy of both against a reference run
//!    ([`accuracy`]).
//!
//! [`report`] runs them in that order and prints every figure; [`check`] prints the field
//! at the SciPy peer's check states.

pub mod accuracy;
pub mod census;
pub mod check;
pub mod cli;
pub mod field_cost;
pub mod overhead;
pub mod report;
pub mod rk4;
pub mod run;
pub mod scipy;

use model::Params;

/// The torque ratio of the main run and of the RK4 peer.
pub const R_MAIN: f64 = 14.45;
/// The end time of the main run.
pub const T_MAIN: f64 = 2000.0;
/// The tolerances `(rtol, atol)` of the main run.
pub const TOL_MAIN: (f64, f64) = (1e-10, 1e-12);
/// The torque ratio of the SciPy peer's problems.
pub const R_SCIPY: f64 = 5.0;
/// The SciPy peer's end times: the issue's `tau = 150`, and `tau = 100`, which ends before
/// the first stick phase (`tau = 101.22`), where SciPy's step size collapses.
pub const T_SCIPY: [f64; 2] = [100.0, 150.0];
/// The times at which the state is compared with the reference. The transient is
/// strongly chaotic: differences grow about a hundredfold per 5 time units, so later
/// states (`tau = 50`) differ by O(1) between any two tolerances.
pub const T_CHECK: [f64; 2] = [10.0, 20.0];

/// The baseline parameters (MODEL.md §4) at torque ratio `r`, validated.
pub fn baseline(r: f64) -> anyhow::Result<Params> {
    let mut p = Params::baseline();
    p.torque_ratio = r;
    p.validate()?;
    Ok(p)
}

/// The median of `v` (sorted in place; NaN when `v` is empty). For an odd length the two
/// middle indices coincide.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    0.5 * (v[(n - 1) / 2] + v[n / 2])
}

/// The largest absolute difference between two states.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}
