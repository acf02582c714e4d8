//! Error norm, PI step-size control and initial step selection.
//!
//! The weighted RMS norm of an error estimate `e`,
//!
//! ```text
//!     err = sqrt( 1/n sum_i (e_i / sk_i)^2 ),    sk_i = atol_i + rtol_i max(|x_i|, |x_i^new|),
//! ```
//!
//! decides acceptance (`err <= 1`), and the PI controller (Gustafsson; Hairer–Wanner II,
//! Sect. IV.2) proposes
//!
//! ```text
//!     h_new = h * clamp( safety * err^(-alpha) * err_old^beta, fac_min, fac_max ),
//!     alpha = 1/q - 0.75 beta,
//! ```
//!
//! with `q` the order of the error estimate and `err_old` the error of the last accepted
//! step. After a rejection the step may not grow.

use crate::settings::{Settings, Tolerance};
use crate::system::HybridSystem;
use crate::tableau::{ErrorEstimate, Tableau};

/// The weight `sk_i` of component `i`.
#[inline]
fn weight(rtol: &Tolerance, atol: &Tolerance, i: usize, y: f64, y_new: f64) -> f64 {
    atol.get(i) + rtol.get(i) * y.abs().max(y_new.abs())
}

/// Weighted RMS norm of the local error estimate of a step of size `h` from `y` to
/// `y_new` with stages `k`, over the first `n_err` components.
#[allow(clippy::too_many_arguments)]
pub(crate) fn error_norm(
    tab: &Tableau,
    k: &[Vec<f64>],
    h: f64,
    y: &[f64],
    y_new: &[f64],
    rtol: &Tolerance,
    atol: &Tolerance,
    n_err: usize,
) -> f64 {
    match tab.error {
        ErrorEstimate::Single(e) => {
            let mut sum = 0.0;
            for i in 0..n_err {
                let mut ei = 0.0;
                for (j, &ej) in e.iter().enumerate() {
                    if ej != 0.0 {
                        ei += ej * k[j][i];
                    }
                }
                let r = h * ei / weight(rtol, atol, i, y[i], y_new[i]);
                sum += r * r;
            }
            (sum / n_err as f64).sqrt()
        }
        ErrorEstimate::Dual { e5, e3 } => {
            let (mut s5, mut s3) = (0.0, 0.0);
            for i in 0..n_err {
                let (mut a5, mut a3) = (0.0, 0.0);
                for j in 0..e5.len() {
                    let kj = k[j][i];
                    a5 += e5[j] * kj;
                    a3 += e3[j] * kj;
                }
                let sk = weight(rtol, atol, i, y[i], y_new[i]);
                s5 += (a5 / sk).powi(2);
                s3 += (a3 / sk).powi(2);
            }
            let mut deno = s5 + 0.01 * s3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            h.abs() * s5 / (n_err as f64 * deno).sqrt()
        }
    }
}

/// The PI step-size controller.
#[derive(Clone, Debug)]
pub(crate) struct PiController {
    alpha: f64,
    beta: f64,
    safety: f64,
    fac_min: f64,
    fac_max: f64,
    err_old: f64,
}

impl PiController {
    pub(crate) fn new(q: u32, settings: &Settings) -> Self {
        let beta = settings.pi_beta;
        PiController {
            alpha: 1.0 / q as f64 - 0.75 * beta,
            beta,
            safety: settings.safety,
            fac_min: settings.fac_min,
            fac_max: settings.fac_max,
            err_old: 1e-4,
        }
    }

    /// Decides on a step of size `h` with error `err`; returns whether it is accepted and
    /// the proposed next step size. A NaN error rejects with the smallest ratio.
    pub(crate) fn decide(&mut self, err: f64, h: f64, last_rejected: bool) -> (bool, f64) {
        if !err.is_finite() {
            return (false, h * self.fac_min);
        }
        let err_pow = err.powf(self.alpha);
        if err <= 1.0 {
            let ratio = self.safety / err_pow * self.err_old.powf(self.beta);
            let mut ratio = ratio.clamp(self.fac_min, self.fac_max);
            if last_rejected {
                ratio = ratio.min(1.0);
            }
            self.err_old = err.max(1e-4);
            (true, h * ratio)
        } else {
            let ratio = (self.safety / err_pow).max(self.fac_min);
            (false, h * ratio)
        }
    }
}

/// Hairer's initial step selection (`hinit`), using `y1` and `f1` as scratch.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<S: HybridSystem + ?Sized>(
    sys: &S,
    t0: f64,
    x0: &[f64],
    f0: &[f64],
    order: u32,
    settings: &Settings,
    n_err: usize,
    y1: &mut [f64],
    f1: &mut [f64],
) -> f64 {
    let norm = |v: &dyn Fn(usize) -> f64| {
        let mut s = 0.0;
        for (i, x) in x0.iter().enumerate().take(n_err) {
            let sk = settings.atol.get(i) + settings.rtol.get(i) * x.abs();
            s += (v(i) / sk).powi(2);
        }
        (s / n_err as f64).sqrt()
    };
    let d0 = norm(&|i| x0[i]);
    let d1 = norm(&|i| f0[i]);
    let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(settings.h_max);
    for i in 0..x0.len() {
        y1[i] = x0[i] + h0 * f0[i];
    }
    sys.rhs(t0 + h0, y1, f1);
    let d2 = norm(&|i| f1[i] - f0[i]) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 || !dm.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(1.0 / (order as f64 + 1.0))
    };
    (100.0 * h0).min(h1).min(settings.h_max).max(settings.h_min)
}
