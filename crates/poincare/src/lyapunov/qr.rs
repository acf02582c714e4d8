//! The full spectrum by re-orthonormalisation of the tangent flow (Benettin / QR).
//!
//! ```text
//!     Phi_{[t_{k-1}, t_k]} Q_{k-1} = Q_k R_k,     t_k = t_0 + k T,
//!     lambda_i = (1 / (K T)) sum_{k=1}^{K} ln |R_k,ii|,
//! ```
//!
//! with `Q_0 = I` at the end of the transient. The sum of the exponents is the mean of
//! `ln |det Phi|`, i.e. the time average of `tr(df/dx)` plus the mean of
//! `ln |det S|` over the events: an identity the tests check.

use faer::MatMut;
use faer::prelude::{Reborrow, ReborrowMut};
use integrator::{Integrator, Method, Settings, TangentSystem, Variational};

use super::{Blocks, HistoryPoint, check_times, default_settings};
use crate::error::Error;
use crate::gram_schmidt;

/// Settings of [`lyapunov_spectrum`].
#[derive(Clone, Debug, PartialEq)]
pub struct LyapunovSettings {
    /// Time integrated (with re-orthonormalisation, so the frame aligns) before the
    /// averaging starts (default `100`).
    pub t_transient: f64,
    /// Averaging time (default `1000`), rounded to a whole number of intervals.
    pub t_total: f64,
    /// Re-orthonormalisation interval `T` (default `1`). Keep `lambda_max T` below ~ 20 so
    /// the columns stay well conditioned.
    pub t_renorm: f64,
    /// Integration method (default DOP853).
    pub method: Method,
    /// Integrator settings (default `rtol = 1e-10`, `atol = 1e-12`, error control on
    /// the state and the tangent vectors). Use `error_dim: Some(n)` to control the state
    /// only.
    pub integrator: Settings,
    /// Number of blocks of the block-averaged standard error (default `10`).
    pub blocks: usize,
    /// Record the running estimate every this many intervals (default `1`; `0` records
    /// nothing).
    pub history_stride: usize,
    /// The flow is autonomous, so one exponent (the one closest to zero) belongs to the
    /// direction of the flow (default `true`).
    pub autonomous: bool,
}

impl Default for LyapunovSettings {
    fn default() -> Self {
        LyapunovSettings {
            t_transient: 100.0,
            t_total: 1000.0,
            t_renorm: 1.0,
            method: Method::Dop853,
            integrator: default_settings(),
            blocks: 10,
            history_stride: 1,
            autonomous: true,
        }
    }
}

/// The Lyapunov spectrum with its convergence estimates.
#[derive(Clone, Debug, PartialEq)]
pub struct LyapunovSpectrum {
    /// The exponents, in the order of the frame's columns (decreasing in practice).
    pub exponents: Vec<f64>,
    /// Block-averaged standard error of each exponent (`NaN` with fewer than 2 blocks).
    pub std_error: Vec<f64>,
    /// Spread (max - min) of each running estimate over the last quarter of the
    /// averaging time: a second, distribution-free convergence measure.
    pub spread: Vec<f64>,
    /// Running estimates (every `history_stride` intervals).
    pub history: Vec<HistoryPoint>,
    /// Index of the exponent along the flow (closest to zero) when the flow is
    /// autonomous, `None` otherwise.
    pub flow_index: Option<usize>,
    /// Averaging time actually used (`K T`).
    pub averaging_time: f64,
    /// Number of re-orthonormalisations in the average, `K`.
    pub intervals: usize,
    /// Switching times (events) met during the averaging.
    pub events: u64,
    /// The state at the end.
    pub final_state: Vec<f64>,
    /// The time at the end.
    pub final_time: f64,
}

impl LyapunovSpectrum {
    /// The largest exponent.
    pub fn largest(&self) -> f64 {
        self.exponents
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The sum of the exponents.
    pub fn sum(&self) -> f64 {
        self.exponents.iter().sum()
    }

    /// The exponent along the flow, when identified.
    pub fn flow_exponent(&self) -> Option<f64> {
        self.flow_index.map(|i| self.exponents[i])
    }

    /// The largest exponent other than the flow's (the largest one if none is
    /// identified), with its index: the one that decides chaos versus regular motion of
    /// an autonomous flow.
    pub fn largest_transverse(&self) -> (usize, f64) {
        self.largest_transverse_besides(0)
    }

    /// [`largest_transverse`](Self::largest_transverse) with `neutral` more directions
    /// known to carry a zero exponent (a coordinate nothing depends on, whose unit change
    /// the tangent flow keeps): after the flow's, the `neutral` exponents closest to zero
    /// (the first of equals) are set aside too, then the largest of the rest is taken.
    /// Without an identified flow exponent nothing is set aside.
    pub fn largest_transverse_besides(&self, neutral: usize) -> (usize, f64) {
        let mut aside: Vec<usize> = self.flow_index.into_iter().collect();
        if !aside.is_empty() {
            for _ in 0..neutral {
                let nearest = (0..self.exponents.len())
                    .filter(|i| !aside.contains(i))
                    .min_by(|&a, &b| self.exponents[a].abs().total_cmp(&self.exponents[b].abs()));
                aside.extend(nearest);
            }
        }
        self.exponents
            .iter()
            .copied()
            .enumerate()
            .filter(|(i, _)| !aside.contains(i))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
    }
}

/// Modified Gram-Schmidt with one re-orthogonalisation pass on the `n` column-major
/// columns of `phi` (`n x n`), in place; writes `ln |R_ii|` into `logs`.
fn orthonormalise(phi: &mut [f64], n: usize, t: f64, logs: &mut [f64]) -> Result<(), Error> {
    let mut frame = MatMut::from_column_major_slice_mut(phi, n, n);
    for j in 0..n {
        let (done, rest) = frame.rb_mut().split_at_col_mut(j);
        let mut col = rest.col_mut(0);
        let norm0 = gram_schmidt::norm(col.rb());
        let norm = gram_schmidt::orthogonalise(done.rb(), col.rb_mut(), 2);
        if !(norm > 1e-300 * norm0.max(1e-300) && norm.is_finite()) {
            return Err(Error::DegenerateTangent { t, column: j, norm });
        }
        for c in col.iter_mut() {
            *c /= norm;
        }
        logs[j] = norm.ln();
    }
    Ok(())
}

/// Integrates `system` from `(t0, x0)` with its tangent flow and returns the full
/// Lyapunov spectrum (see the module docs).
pub fn lyapunov_spectrum<S: TangentSystem>(
    system: S,
    t0: f64,
    x0: &[f64],
    settings: &LyapunovSettings,
) -> Result<LyapunovSpectrum, Error> {
    check_times(settings.t_transient, settings.t_total, settings.t_renorm)?;
    let n = system.dim();
    if x0.len() != n {
        return Err(Error::StateLength {
            expected: n,
            got: x0.len(),
        });
    }
    let var = Variational::new(system);
    let mut z = var.initial_state(x0)?;
    // Nothing here observes the steps, so the dense output (DOP853's three extra stages
    // and the interpolant, for all n + n^2 components) is built only where an event may
    // lie inside a step, as the event location needs: the steps, and so the exponents,
    // are the same bit for bit.
    let int_settings = Settings {
        dense_output: false,
        ..settings.integrator.clone()
    };
    let mut it = Integrator::new(var, settings.method, int_settings, t0, &z)?;
    let tr = settings.t_renorm;
    let n_tr = (settings.t_transient / tr).ceil() as usize;
    let n_avg = ((settings.t_total / tr).round() as usize).max(1);
    let mut logs = vec![0.0; n];
    let mut sums = vec![0.0; n];
    let mut blocks = Blocks::new(settings.blocks, n_avg, n);
    let mut history = Vec::new();
    let quarter = n_avg - n_avg / 4;
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![f64::NEG_INFINITY; n];
    let mut counter = super::EventCounter::default();
    let mut events_at_start = 0;
    for k in 1..=(n_tr + n_avg) {
        let t_k = t0 + k as f64 * tr;
        if let integrator::IntegrateOutcome::Terminated { t } = it.integrate(t_k, &mut counter)? {
            return Err(Error::Terminated { t, t_end: t_k });
        }
        z.copy_from_slice(it.state());
        orthonormalise(&mut z[n..], n, t_k, &mut logs)?;
        it.restart(t_k, &z)?;
        if k == n_tr {
            events_at_start = counter.0;
        }
        if k <= n_tr {
            continue;
        }
        let j = k - n_tr; // 1-based interval of the average
        blocks.add(j - 1, tr, &logs);
        for (s, l) in sums.iter_mut().zip(&logs) {
            *s += l;
        }
        let elapsed = j as f64 * tr;
        if j >= quarter {
            for i in 0..n {
                let e = sums[i] / elapsed;
                lo[i] = lo[i].min(e);
                hi[i] = hi[i].max(e);
            }
        }
        if settings.history_stride > 0 && j.is_multiple_of(settings.history_stride) {
            history.push(HistoryPoint {
                t: elapsed,
                exponents: sums.iter().map(|s| s / elapsed).collect(),
            });
        }
    }
    let averaging_time = n_avg as f64 * tr;
    let exponents: Vec<f64> = sums.iter().map(|s| s / averaging_time).collect();
    let flow_index = settings.autonomous.then(|| {
        exponents
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(i, _)| i)
            .unwrap_or(0)
    });
    Ok(LyapunovSpectrum {
        std_error: blocks.std_error(),
        spread: hi.iter().zip(&lo).map(|(h, l)| h - l).collect(),
        exponents,
        history,
        flow_index,
        averaging_time,
        intervals: n_avg,
        events: counter.0 - events_at_start,
        final_state: z[..n].to_vec(),
        final_time: it.t(),
    })
}
