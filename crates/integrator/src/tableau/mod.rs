//! Explicit embedded Runge–Kutta pairs with continuous extensions.
//!
//! An `s`-stage explicit method advances `x' = f(t, x)` by
//!
//! ```text
//!     k_i = f(t + c_i h, x + h sum_{j<i} a_ij k_j),     x_new = x + h sum_i b_i k_i,
//! ```
//!
//! estimates its local error from an embedded lower-order solution, and interpolates
//! inside the step with a polynomial in `s = (t - t_old)/h` written in Hairer's nested
//! form
//!
//! ```text
//!     x(s) = x_old + s (F0 + (1-s) (F1 + s (F2 + (1-s) (F3 + ...)))).
//! ```

pub(crate) mod dop853;
pub(crate) mod dopri5;

pub use dop853::DOP853;
pub use dopri5::DOPRI5;

use crate::error::Error;
use crate::stepper::Stepper;

/// The embedded error estimator of a [`Tableau`].
#[derive(Debug)]
pub enum ErrorEstimate {
    /// `e = h sum_i e_i k_i` over the main stages and the FSAL stage (DOPRI5).
    Single(&'static [f64]),
    /// Hairer's combined 5th/3rd-order estimate of DOP853 over the main stages.
    Dual {
        /// Weights of the 5th-order estimate.
        e5: &'static [f64],
        /// Weights of the 3rd-order estimate.
        e3: &'static [f64],
    },
}

/// Coefficients of an explicit embedded pair with dense output.
///
/// Stage `n_main` is the FSAL stage `f(t + h, x_new)` and row `a[n_main]` holds the
/// weights `b`; stages after it are the extra stages of the dense output.
#[derive(Debug)]
pub struct Tableau {
    /// Short name.
    pub name: &'static str,
    /// Order of the propagated solution.
    pub order: u32,
    /// Exponent `q` of the error estimate, `err ~ h^q`, used by the controller.
    pub error_order: u32,
    /// Nodes `c_i` of all stages (main, FSAL, extra).
    pub c: &'static [f64],
    /// Rows of the strictly lower-triangular matrix: `a[i].len() == i`.
    pub a: &'static [&'static [f64]],
    /// Number of main stages (stage `n_main` is the FSAL stage).
    pub n_main: usize,
    /// The error estimator.
    pub error: ErrorEstimate,
    /// Rows `d_r` of the dense-output terms `F_{3+r} = h sum_i d_ri k_i`.
    pub dense_rows: &'static [&'static [f64]],
}

impl Tableau {
    /// Total number of stages stored (main, FSAL and extra).
    pub fn n_stages(&self) -> usize {
        self.c.len()
    }

    /// Number of stages needed by the dense output.
    pub fn n_dense_stages(&self) -> usize {
        self.dense_rows.iter().map(|r| r.len()).max().unwrap_or(0)
    }

    /// Number of terms `F0, F1, ...` of the continuous extension.
    pub fn n_dense_terms(&self) -> usize {
        3 + self.dense_rows.len()
    }
}

/// The Runge–Kutta methods on offer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand–Prince 5(4), 4th-order dense output.
    Dopri5,
    /// Hairer's DOP853, 8(5,3) with 7th-order dense output.
    Dop853,
}

impl Method {
    /// Every method, for conformance testing.
    pub const ALL: [Method; 2] = [Method::Dopri5, Method::Dop853];

    /// The coefficients of this method.
    pub fn tableau(self) -> &'static Tableau {
        match self {
            Method::Dopri5 => &DOPRI5,
            Method::Dop853 => &DOP853,
        }
    }

    /// Order of the propagated solution (5 or 8).
    pub fn order(self) -> u32 {
        self.tableau().order
    }
}

/// Components per block of the dense output's evaluation.
const BLOCK: usize = 8;

/// The continuous extension of one accepted step, valid on `[t_start, t_end]`.
///
/// `t_end` is the end of the step, or the event time when an event cut the step short.
/// Each term is stored over a whole number of blocks of `BLOCK` (8) components (the
/// padding held at zero), so that evaluation runs over fixed-size blocks.
#[derive(Clone, Debug)]
pub struct DenseOutput {
    dim: usize,
    /// Components stored per term: `dim` rounded up to whole blocks.
    stride: usize,
    t_old: f64,
    h: f64,
    t_end: f64,
    y_old: Vec<f64>,
    /// Terms `F_j`, `coef[j * stride + i]`.
    coef: Vec<f64>,
    n_terms: usize,
    ready: bool,
}

impl DenseOutput {
    pub(crate) fn new(dim: usize, n_terms: usize) -> Self {
        let stride = dim.div_ceil(BLOCK) * BLOCK;
        DenseOutput {
            dim,
            stride,
            t_old: 0.0,
            h: 0.0,
            t_end: 0.0,
            y_old: vec![0.0; stride],
            coef: vec![0.0; stride * n_terms],
            n_terms,
            ready: false,
        }
    }

    /// Fills the continuous extension from the stages of the step `[t_old, t_old + h]`
    /// held in `stepper`.
    pub(crate) fn build(&mut self, stepper: &Stepper, t_old: f64, h: f64) {
        let (n, st) = (self.dim, self.stride);
        let tab = stepper.tab;
        self.t_old = t_old;
        self.h = h;
        self.t_end = t_old + h;
        let y_old = &stepper.y_chunks().as_flattened()[..n];
        let y_new = stepper.y_new();
        self.y_old[..n].copy_from_slice(y_old);
        let (f0, f1) = (stepper.k(0), stepper.k(tab.n_main));
        let (c01, rest) = self.coef.split_at_mut(3 * st);
        let (c0, c12) = c01.split_at_mut(st);
        let (c1, c2) = c12.split_at_mut(st);
        for i in 0..n {
            let dy = y_new[i] - y_old[i];
            let bspl = h * f0[i] - dy;
            c0[i] = dy;
            c1[i] = bspl;
            c2[i] = dy - h * f1[i] - bspl;
        }
        stepper.dense_terms(h, rest, st);
        self.ready = true;
    }

    pub(crate) fn truncate(&mut self, t_end: f64) {
        self.t_end = t_end;
    }

    pub(crate) fn invalidate(&mut self) {
        self.ready = false;
    }

    pub(crate) fn is_ready(&self) -> bool {
        self.ready
    }

    /// Start of the interval covered.
    pub fn t_start(&self) -> f64 {
        self.t_old
    }

    /// End of the interval covered (the event time if an event ended the step).
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    fn check(&self, t: f64) -> Result<(), Error> {
        if !self.ready {
            return Err(Error::NoDenseOutput);
        }
        if t >= self.t_old && t <= self.t_end {
            Ok(())
        } else {
            Err(Error::OutsideDenseInterval {
                t,
                t_start: self.t_old,
                t_end: self.t_end,
            })
        }
    }

    /// The interpolated state at `t` in `[t_start, t_end]`, written into `out`.
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.check(t)?;
        self.eval_unchecked(t, out);
        Ok(())
    }

    /// The time derivative of the interpolant at `t` in `[t_start, t_end]`.
    pub fn eval_derivative(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.check(t)?;
        self.eval_derivative_unchecked(t, out);
        Ok(())
    }

    /// The step fraction `s = (t - t_old) / h` at `t` and `1 - s`, the variables of the
    /// interpolant.
    #[inline]
    fn fractions(&self, t: f64) -> (f64, f64) {
        let s = (t - self.t_old) / self.h;
        (s, 1.0 - s)
    }

    /// Coefficients of term `j` for the block of components starting at `lo`.
    #[inline]
    fn coef_block(&self, j: usize, lo: usize) -> &[f64; BLOCK] {
        self.coef[j * self.stride + lo..][..BLOCK]
            .try_into()
            .expect("whole blocks")
    }

    /// State at `t` without range check (the polynomial extrapolates outside).
    ///
    /// Nested evaluation, term by term over blocks of components (each component sees the
    /// same operations in the same order as the nested form reads).
    pub(crate) fn eval_unchecked(&self, t: f64, out: &mut [f64]) {
        let (s, s1) = self.fractions(t);
        for (b, out) in out[..self.dim].chunks_mut(BLOCK).enumerate() {
            let lo = b * BLOCK;
            let mut v = [0.0; BLOCK];
            for j in (0..self.n_terms).rev() {
                let f = if j % 2 == 0 { s } else { s1 };
                let c = self.coef_block(j, lo);
                for (vi, &ci) in v.iter_mut().zip(c) {
                    *vi = (*vi + ci) * f;
                }
            }
            let y: &[f64; BLOCK] = self.y_old[lo..][..BLOCK].try_into().expect("whole blocks");
            let full: [f64; BLOCK] = std::array::from_fn(|i| y[i] + v[i]);
            out.copy_from_slice(&full[..out.len()]);
        }
    }

    /// Time derivative at `t` without range check.
    pub(crate) fn eval_derivative_unchecked(&self, t: f64, out: &mut [f64]) {
        let (s, s1) = self.fractions(t);
        for (b, out) in out[..self.dim].chunks_mut(BLOCK).enumerate() {
            let lo = b * BLOCK;
            let (mut v, mut dv) = ([0.0; BLOCK], [0.0; BLOCK]);
            for j in (0..self.n_terms).rev() {
                let c = self.coef_block(j, lo);
                if j % 2 == 0 {
                    for ((vi, dvi), &ci) in v.iter_mut().zip(dv.iter_mut()).zip(c) {
                        *vi += ci;
                        *dvi = *dvi * s + *vi;
                        *vi *= s;
                    }
                } else {
                    for ((vi, dvi), &ci) in v.iter_mut().zip(dv.iter_mut()).zip(c) {
                        *vi += ci;
                        *dvi = *dvi * s1 - *vi;
                        *vi *= s1;
                    }
                }
            }
            let full: [f64; BLOCK] = std::array::from_fn(|i| dv[i] / self.h);
            out.copy_from_slice(&full[..out.len()]);
        }
    }
}
