//! Stroboscopic sampling of a trajectory at equal time steps,
//!
//! ```text
//!     x_k = x(t0 + k dt),   k = 1..n,
//! ```
//!
//! the series the 0-1 test wants from a flow (choose `dt` near the mean return time:
//! oversampling makes chaos look regular). Each sample time is a stop time of the
//! integrator, so the samples are integration points, not interpolated.

use integrator::{HybridSystem, IntegrateOutcome, Integrator, Method, Settings};

use crate::error::Error;

/// Samples the state of `system` from `(t0, x0)` at `t0 + k dt`, `k = 1..=n`, after a
/// transient of `t_transient`; returns the samples and the integrator (to go on).
#[allow(clippy::too_many_arguments)]
pub fn sample_states<S: HybridSystem>(
    system: S,
    method: Method,
    settings: Settings,
    t0: f64,
    x0: &[f64],
    t_transient: f64,
    dt: f64,
    n: usize,
) -> Result<(Vec<Vec<f64>>, Integrator<S>), Error> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "dt",
            value: dt,
            reason: "must be positive and finite",
        });
    }
    if !(t_transient >= 0.0 && t_transient.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "t_transient",
            value: t_transient,
            reason: "must be non-negative and finite",
        });
    }
    let mut it = Integrator::new(system, method, settings, t0, x0)?;
    let start = t0 + t_transient;
    let mut out = Vec::with_capacity(n);
    for k in 0..=n {
        let t = start + k as f64 * dt;
        if let IntegrateOutcome::Terminated { t: te } = it.integrate(t, &mut ())? {
            return Err(Error::Terminated { t: te, t_end: t });
        }
        if k > 0 {
            out.push(it.state().to_vec());
        }
    }
    Ok((out, it))
}
