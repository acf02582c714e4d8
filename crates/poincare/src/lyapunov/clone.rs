//! The largest exponent from a perturbed copy of the trajectory (two-trajectory
//! Benettin method).
//!
//! ```text
//!     y(t_{k-1}) = x(t_{k-1}) + d0 u_{k-1},    d_k = |y(t_k) - x(t_k)|,
//!     u_k = (y(t_k) - x(t_k)) / d_k,           lambda_1 = (1 / (t_K - t_0)) sum_k ln(d_k / d0).
//! ```
//!
//! At each renormalisation the copy also takes the reference's discrete mode (its
//! system is re-cloned from the reference's), so the two never sit in inconsistent
//! modes. A renormalisation is postponed (in steps of `T / 64`, at most 64 times) while
//! the two trajectories have handled different numbers of events: right after an
//! impact of one and before the other's, their distance measures the reset jump, not
//! the tangent growth.

use integrator::{HybridSystem, IntegrateOutcome, Integrator, Method, Settings};

use super::{Blocks, EventCounter, HistoryPoint, check_times, default_settings};
use crate::error::Error;
use crate::rng::SplitMix64;

/// Settings of [`largest_exponent_clone`].
#[derive(Clone, Debug, PartialEq)]
pub struct CloneSettings {
    /// Transient before the averaging starts (default `100`).
    pub t_transient: f64,
    /// Averaging time (default `1000`).
    pub t_total: f64,
    /// Renormalisation interval `T` (default `1`). Keep `d0 exp(lambda_1 T)` small
    /// against the attractor.
    pub t_renorm: f64,
    /// Separation `d0` (Euclidean, all components; default `1e-8`).
    pub d0: f64,
    /// Initial direction of the perturbation; `None` (default) draws a random unit
    /// vector from `seed`.
    pub direction: Option<Vec<f64>>,
    /// Seed of the random initial direction (default `1`).
    pub seed: u64,
    /// Integration method (default DOP853).
    pub method: Method,
    /// Integrator settings of both trajectories (default `rtol = 1e-10`, `atol = 1e-12`).
    pub integrator: Settings,
    /// Number of blocks of the block-averaged standard error (default `10`).
    pub blocks: usize,
    /// Record the running estimate every this many intervals (default `1`; `0`: never).
    pub history_stride: usize,
}

impl Default for CloneSettings {
    fn default() -> Self {
        CloneSettings {
            t_transient: 100.0,
            t_total: 1000.0,
            t_renorm: 1.0,
            d0: 1e-8,
            direction: None,
            seed: 1,
            method: Method::Dop853,
            integrator: default_settings(),
            blocks: 10,
            history_stride: 1,
        }
    }
}

/// The clone estimate of the largest exponent.
#[derive(Clone, Debug, PartialEq)]
pub struct CloneEstimate {
    /// The largest exponent.
    pub exponent: f64,
    /// Block-averaged standard error (`NaN` with fewer than 2 blocks).
    pub std_error: f64,
    /// Running estimates.
    pub history: Vec<HistoryPoint>,
    /// Renormalisations in the average.
    pub intervals: usize,
    /// Renormalisations postponed because the event counts differed.
    pub postponed: usize,
    /// Renormalisations done with different event counts after all postponements (their
    /// growth includes a reset jump; should be 0).
    pub mismatched: usize,
    /// Averaging time actually used.
    pub averaging_time: f64,
}

fn run_to<S: HybridSystem>(
    it: &mut Integrator<S>,
    t: f64,
    counter: &mut EventCounter,
) -> Result<(), Error> {
    match it.integrate(t, counter)? {
        IntegrateOutcome::Reached { .. } => Ok(()),
        IntegrateOutcome::Terminated { t: te } => Err(Error::Terminated { t: te, t_end: t }),
    }
}

/// Estimates the largest Lyapunov exponent of `system` from `(t0, x0)` by following a
/// perturbed copy (see the module docs).
pub fn largest_exponent_clone<S: HybridSystem + Clone>(
    system: S,
    t0: f64,
    x0: &[f64],
    settings: &CloneSettings,
) -> Result<CloneEstimate, Error> {
    check_times(settings.t_transient, settings.t_total, settings.t_renorm)?;
    let d0 = settings.d0;
    if !(d0 > 0.0 && d0.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "d0",
            value: d0,
            reason: "must be positive and finite",
        });
    }
    let n = system.dim();
    if x0.len() != n {
        return Err(Error::StateLength {
            expected: n,
            got: x0.len(),
        });
    }
    let mut u = match &settings.direction {
        Some(d) if d.len() != n => {
            return Err(Error::StateLength {
                expected: n,
                got: d.len(),
            });
        }
        Some(d) => d.clone(),
        None => {
            let mut rng = SplitMix64::new(settings.seed);
            (0..n).map(|_| rng.normal()).collect()
        }
    };
    let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(Error::ZeroNormal { norm });
    }
    u.iter_mut().for_each(|v| *v *= d0 / norm);
    let y0: Vec<f64> = x0.iter().zip(&u).map(|(a, b)| a + b).collect();
    let mut reference = Integrator::new(
        system.clone(),
        settings.method,
        settings.integrator.clone(),
        t0,
        x0,
    )?;
    let mut copy = Integrator::new(
        system,
        settings.method,
        settings.integrator.clone(),
        t0,
        &y0,
    )?;
    let tr = settings.t_renorm;
    let n_tr = (settings.t_transient / tr).ceil() as usize;
    let n_avg = ((settings.t_total / tr).round() as usize).max(1);
    let (mut cr, mut cc) = (EventCounter::default(), EventCounter::default());
    let mut blocks = Blocks::new(settings.blocks, n_avg, 1);
    let mut history = Vec::new();
    let (mut sum, mut postponed, mut mismatched) = (0.0, 0, 0);
    let mut t_prev = t0;
    let mut t_start = t0;
    let mut y = vec![0.0; n];
    for k in 1..=(n_tr + n_avg) {
        let mut t_k = (t0 + k as f64 * tr).max(t_prev + tr / 64.0);
        run_to(&mut reference, t_k, &mut cr)?;
        run_to(&mut copy, t_k, &mut cc)?;
        let mut tries = 0;
        while cr.0 != cc.0 && tries < 64 {
            tries += 1;
            postponed += 1;
            t_k += tr / 64.0;
            run_to(&mut reference, t_k, &mut cr)?;
            run_to(&mut copy, t_k, &mut cc)?;
        }
        if cr.0 != cc.0 {
            mismatched += 1;
        }
        let x = reference.state();
        let d = copy
            .state()
            .iter()
            .zip(x)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::DegenerateSeparation {
                t: t_k,
                distance: d,
            });
        }
        for ((yi, ci), xi) in y.iter_mut().zip(copy.state()).zip(x) {
            *yi = xi + (ci - xi) * (d0 / d);
        }
        *copy.system_mut() = reference.system().clone();
        copy.restart(t_k, &y)?;
        cc.0 = cr.0;
        let dt = t_k - t_prev;
        t_prev = t_k;
        if k == n_tr {
            t_start = t_k;
        }
        if k <= n_tr {
            continue;
        }
        let j = k - n_tr;
        let l = (d / d0).ln();
        sum += l;
        blocks.add(j - 1, dt, &[l]);
        if settings.history_stride > 0 && j.is_multiple_of(settings.history_stride) {
            history.push(HistoryPoint {
                t: t_k - t_start,
                exponents: vec![sum / (t_k - t_start)],
            });
        }
    }
    let averaging_time = t_prev - t_start;
    Ok(CloneEstimate {
        exponent: sum / averaging_time,
        std_error: blocks.std_error()[0],
        history,
        intervals: n_avg,
        postponed,
        mismatched,
        averaging_time,
    })
}
