//! Lyapunov exponents of hybrid flows.
//!
//! The exponents are the growth rates of the singular values of the state-transition
//! matrix `Phi(t) = dx(t)/dx(0)`,
//!
//! ```text
//!     lambda_i = lim_{t -> inf} (1/t) ln sigma_i(Phi(t)),
//! ```
//!
//! computed here in two independent ways:
//!
//! * [`lyapunov_spectrum`] (Benettin et al. 1980, Shimada and Nagashima 1979): the
//!   tangent flow of [`Variational`](integrator::Variational) applied to an orthonormal
//!   frame `Q`, re-orthonormalised every `T` by `Phi_T Q_{k-1} = Q_k R_k` (modified
//!   Gram-Schmidt) and `lambda_i = (1/(K T)) sum_k ln |R_k,ii|`. The saltation matrices
//!   are applied by `Variational` at every event, so impacting systems need nothing more
//!   than a correct [`TangentSystem`](integrator::TangentSystem) (its `reset_jacobian`
//!   and event gradients).
//! * [`largest_exponent_clone`] (the two-trajectory method): a copy perturbed by `d0`,
//!   pulled back to distance `d0` every `T`, `lambda_1 = (1/(K T)) sum_k ln(d_k / d0)`.
//!   It needs only a [`HybridSystem`](integrator::HybridSystem) that is `Clone`: no
//!   Jacobian, no saltation, hence an independent check of both.
//!
//! [`NoSaltation`] hides the event gradients and reset Jacobian of a system so that
//! `Variational` carries the tangent flow across events with the identity: the wrong
//! answer, kept to show why saltation matters.

mod clone;
mod no_saltation;
mod qr;

pub use clone::{CloneEstimate, CloneSettings, largest_exponent_clone};
pub use no_saltation::NoSaltation;
pub use qr::{LyapunovSettings, LyapunovSpectrum, lyapunov_spectrum};

use integrator::{Observer, Settings};

use crate::error::Error;

/// A running estimate of the exponents, `(1/t) sum ln(growth)` after averaging time `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct HistoryPoint {
    /// Averaging time elapsed (since the end of the transient).
    pub t: f64,
    /// The running estimates at that time.
    pub exponents: Vec<f64>,
}

/// Checks the common timing settings of both methods.
pub(crate) fn check_times(t_transient: f64, t_total: f64, t_renorm: f64) -> Result<(), Error> {
    if !(t_transient >= 0.0 && t_transient.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "t_transient",
            value: t_transient,
            reason: "must be non-negative and finite",
        });
    }
    if !(t_renorm > 0.0 && t_renorm.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "t_renorm",
            value: t_renorm,
            reason: "must be positive and finite",
        });
    }
    if !(t_total >= t_renorm && t_total.is_finite()) {
        return Err(Error::InvalidSetting {
            name: "t_total",
            value: t_total,
            reason: "must be finite and at least t_renorm",
        });
    }
    Ok(())
}

/// Block statistics of per-interval log growths: accumulates `ln` increments into
/// `blocks` consecutive blocks of (nearly) equal numbers of intervals.
#[derive(Clone, Debug)]
pub(crate) struct Blocks {
    n_blocks: usize,
    n_intervals: usize,
    width: usize,
    sums: Vec<f64>,
    times: Vec<f64>,
}

impl Blocks {
    pub(crate) fn new(n_blocks: usize, n_intervals: usize, width: usize) -> Self {
        let n_blocks = n_blocks.clamp(1, n_intervals.max(1));
        Blocks {
            n_blocks,
            n_intervals,
            width,
            sums: vec![0.0; n_blocks * width],
            times: vec![0.0; n_blocks],
        }
    }

    /// Adds interval `k` (0-based) of duration `dt` with log growths `logs`.
    pub(crate) fn add(&mut self, k: usize, dt: f64, logs: &[f64]) {
        let b = (k * self.n_blocks / self.n_intervals.max(1)).min(self.n_blocks - 1);
        for (s, l) in self.sums[b * self.width..(b + 1) * self.width]
            .iter_mut()
            .zip(logs)
        {
            *s += l;
        }
        self.times[b] += dt;
    }

    /// The standard error of the mean of the block estimates, per component
    /// (`NaN` with fewer than two blocks).
    pub(crate) fn std_error(&self) -> Vec<f64> {
        let nb = self.n_blocks;
        (0..self.width)
            .map(|i| {
                if nb < 2 {
                    return f64::NAN;
                }
                let est: Vec<f64> = (0..nb)
                    .map(|b| self.sums[b * self.width + i] / self.times[b])
                    .collect();
                let mean = est.iter().sum::<f64>() / nb as f64;
                let var = est.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (nb - 1) as f64;
                (var / nb as f64).sqrt()
            })
            .collect()
    }
}

/// Observer counting switching times.
#[derive(Default)]
pub(crate) struct EventCounter(pub(crate) u64);

impl<S: ?Sized> Observer<S> for EventCounter {
    fn on_event(&mut self, _t: f64, _xb: &[f64], _xa: &[f64], _fired: &[usize], _s: &S) {
        self.0 += 1;
    }
}

/// Default integrator settings for tangent dynamics: `rtol = 1e-10`, `atol = 1e-12`.
pub(crate) fn default_settings() -> Settings {
    Settings::with_tolerances(1e-10, 1e-12)
}
