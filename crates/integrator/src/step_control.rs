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
use crate::stepper::{Chunk, LANES, Stepper, n_chunks};
use crate::system::HybridSystem;
use crate::tableau::ErrorEstimate;

/// The tolerances of the first `n_err` components in chunks (padding lanes hold `1`).
#[derive(Clone, Debug)]
pub(crate) struct ErrorWeights {
    atol: Vec<Chunk>,
    rtol: Vec<Chunk>,
    n_err: usize,
}

impl ErrorWeights {
    pub(crate) fn new(rtol: &Tolerance, atol: &Tolerance, n_err: usize) -> Self {
        let nc = n_chunks(n_err);
        let mut w = ErrorWeights {
            atol: vec![[1.0; LANES]; nc],
            rtol: vec![[1.0; LANES]; nc],
            n_err,
        };
        for i in 0..n_err {
            w.atol[i / LANES][i % LANES] = atol.get(i);
            w.rtol[i / LANES][i % LANES] = rtol.get(i);
        }
        w
    }

    /// The weights `sk_i` of chunk `c` of a step from `y` to `y_new`.
    #[inline(always)]
    fn chunk(&self, c: usize, y: &Chunk, y_new: &Chunk) -> Chunk {
        let (atol, rtol) = (&self.atol[c], &self.rtol[c]);
        std::array::from_fn(|l| atol[l] + rtol[l] * y[l].abs().max(y_new[l].abs()))
    }

    /// The number of components of chunk `c` that count.
    #[inline(always)]
    fn lanes(&self, c: usize) -> usize {
        LANES.min(self.n_err - c * LANES)
    }
}

/// Weighted RMS norm of the local error estimate of the last step of `stepper`, of size
/// `h`, over the components of `w`, from the error combinations the stepper summed.
///
/// The components are weighted chunk by chunk; the squares are added in component order.
pub(crate) fn error_norm(stepper: &Stepper, h: f64, w: &ErrorWeights) -> f64 {
    let (y, y_new) = (stepper.y_chunks(), stepper.y_new_chunks());
    let n_err = w.n_err;
    let nce = n_chunks(n_err);
    match stepper.tab.error {
        ErrorEstimate::Single(_) => {
            let e = stepper.err_chunks(0);
            let mut sum = 0.0;
            for c in 0..nce {
                let sk = w.chunk(c, &y[c], &y_new[c]);
                let q: Chunk = std::array::from_fn(|l| {
                    let r = h * e[c][l] / sk[l];
                    r * r
                });
                for &ql in &q[..w.lanes(c)] {
                    sum += ql;
                }
            }
            (sum / n_err as f64).sqrt()
        }
        ErrorEstimate::Dual { .. } => {
            let (e5, e3) = (stepper.err_chunks(0), stepper.err_chunks(1));
            let (mut s5, mut s3) = (0.0, 0.0);
            for c in 0..nce {
                let sk = w.chunk(c, &y[c], &y_new[c]);
                let q5: Chunk = std::array::from_fn(|l| (e5[c][l] / sk[l]).powi(2));
                let q3: Chunk = std::array::from_fn(|l| (e3[c][l] / sk[l]).powi(2));
                for l in 0..w.lanes(c) {
                    s5 += q5[l];
                    s3 += q3[l];
                }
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
