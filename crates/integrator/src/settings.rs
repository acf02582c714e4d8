//! Solver settings: tolerances, step bounds, event location, Zeno guard.
//!
//! The error of a step is measured in the weighted RMS norm
//!
//! ```text
//!     err = sqrt( 1/n' sum_{i < n'} ( e_i / (atol_i + rtol_i max(|x_i|, |x_i^new|)) )^2 ),
//! ```
//!
//! over the first `n' = error_dim.unwrap_or(dim)` components; a step is accepted when
//! `err <= 1`. Event roots are located to `|dt| <= event_time_tol * max(1, |t|)`.

use crate::error::Error;

/// A tolerance: one value for every component, or one value per component.
#[derive(Clone, Debug, PartialEq)]
pub enum Tolerance {
    /// The same tolerance for every component.
    Scalar(f64),
    /// One tolerance per component (length `system.dim()`).
    PerComponent(Vec<f64>),
}

impl Tolerance {
    /// The tolerance of component `i`.
    #[inline]
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Tolerance::Scalar(v) => *v,
            Tolerance::PerComponent(v) => v[i],
        }
    }

    /// Checks positivity and length against the dimension `dim`.
    pub(crate) fn validate(&self, name: &'static str, dim: usize) -> Result<(), Error> {
        let check = |index: usize, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(Error::NonPositiveTolerance { name, index, value })
            }
        };
        match self {
            Tolerance::Scalar(v) => check(0, *v),
            Tolerance::PerComponent(v) => {
                if v.len() != dim {
                    return Err(Error::ToleranceLength {
                        name,
                        expected: dim,
                        got: v.len(),
                    });
                }
                v.iter().enumerate().try_for_each(|(i, &x)| check(i, x))
            }
        }
    }
}

impl From<f64> for Tolerance {
    fn from(v: f64) -> Self {
        Tolerance::Scalar(v)
    }
}

/// Settings of [`Integrator`](crate::Integrator), documented field by field.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Relative tolerance (default `1e-10`).
    pub rtol: Tolerance,
    /// Absolute tolerance (default `1e-12`).
    pub atol: Tolerance,
    /// Number of leading state components that enter the error norm; `None` (default)
    /// means all. With [`Variational`](crate::Variational), `Some(n)` controls the error
    /// of the trajectory only and lets the tangent map ride along.
    pub error_dim: Option<usize>,
    /// Initial step size; `None` (default) selects it automatically (Hairer's `hinit`).
    pub h_init: Option<f64>,
    /// Smallest step size the controller may take (default `0`; a step below
    /// `16 eps |t|` is always an underflow).
    pub h_min: f64,
    /// Largest step size (default infinity).
    pub h_max: f64,
    /// Maximum number of step attempts (accepted plus rejected) in one call of
    /// [`Integrator::step`](crate::Integrator::step) or
    /// [`Integrator::integrate`](crate::Integrator::integrate) (default `10_000_000`).
    pub max_steps: usize,
    /// Safety factor of the step-size controller (default `0.9`).
    pub safety: f64,
    /// Lower bound of the step-size ratio `h_new / h` (default `0.2`).
    pub fac_min: f64,
    /// Upper bound of the step-size ratio `h_new / h` (default `10`).
    pub fac_max: f64,
    /// Exponent `beta` of the previous error in the PI controller
    /// `h_new = h * safety * err^(-alpha) * err_old^beta`, `alpha = 1/q - 0.75 beta`
    /// (default `0.04`, Hairer's choice for DOPRI5; `0` gives the classical I controller).
    pub pi_beta: f64,
    /// Fixed-step mode: `Some(h)` takes steps of exactly `h` (the last one shortened to
    /// land on the stop time) without error control; for convergence studies. After an
    /// event the grid restarts at the event time. Default `None`.
    pub fixed_step: Option<f64>,
    /// Event time tolerance: roots are located to
    /// `|dt| <= event_time_tol * max(1, |t|)`, and events whose roots lie within this
    /// distance of the earliest one fire together (default `1e-12`).
    pub event_time_tol: f64,
    /// Number of sub-intervals of each accepted step on which the event functions and
    /// their rates are sampled to find crossings a sign test at the step ends misses
    /// (default `4`, must be at least 1).
    pub event_subintervals: usize,
    /// Look for hidden crossings (two roots or a tangency inside one step) using the
    /// interior samples and the sign changes of `dg/dt` (default `true`). `false` leaves
    /// the plain sign test at the two step ends: only for demonstrating what it misses.
    pub hidden_crossings: bool,
    /// Zeno guard, window: an event that lies within `zeno_window * max(1, |t|)` of the
    /// previous event extends the current burst (default `1e-8`). An accumulation whose
    /// inter-event times shrink geometrically by a factor `q` passes through the window
    /// in about `ln(zeno_window / event_time_tol) / ln(1/q)` events before the arcs drop
    /// below the event tolerance and can no longer be resolved; keep `zeno_max_events`
    /// below that count (or the model should switch to a resting/sticking mode, as the
    /// bouncing ball does).
    pub zeno_window: f64,
    /// Zeno guard, count: a burst of this many events is reported as
    /// [`Error::Zeno`] instead of integrating on (default `20`).
    pub zeno_max_events: usize,
    /// Compute the dense output of every step even when the system has no events (default
    /// `true`). With `false` and no events, DOP853 saves its three extra stages per step,
    /// and the observer's `on_step` is not called.
    pub dense_output: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rtol: Tolerance::Scalar(1e-10),
            atol: Tolerance::Scalar(1e-12),
            error_dim: None,
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 10_000_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            pi_beta: 0.04,
            fixed_step: None,
            event_time_tol: 1e-12,
            event_subintervals: 4,
            hidden_crossings: true,
            zeno_window: 1e-8,
            zeno_max_events: 20,
            dense_output: true,
        }
    }
}

impl Settings {
    /// Default settings with scalar tolerances `rtol` and `atol`.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Settings {
            rtol: Tolerance::Scalar(rtol),
            atol: Tolerance::Scalar(atol),
            ..Self::default()
        }
    }

    /// Default settings in fixed-step mode with step `h`.
    pub fn fixed(h: f64) -> Self {
        Settings {
            fixed_step: Some(h),
            ..Self::default()
        }
    }

    /// Checks every field against its valid range for a system of dimension `dim`.
    pub fn validate(&self, dim: usize) -> Result<(), Error> {
        self.rtol.validate("rtol", dim)?;
        self.atol.validate("atol", dim)?;
        let invalid = |name, value, reason| {
            Err(Error::InvalidSetting {
                name,
                value,
                reason,
            })
        };
        if let Some(n) = self.error_dim
            && (n == 0 || n > dim)
        {
            return invalid("error_dim", n as f64, "must lie in 1..=dim");
        }
        if let Some(h) = self.h_init
            && !(h > 0.0 && h.is_finite())
        {
            return invalid("h_init", h, "must be positive and finite");
        }
        if !(self.h_min >= 0.0 && self.h_min.is_finite()) {
            return invalid("h_min", self.h_min, "must be non-negative and finite");
        }
        if !(self.h_max > 0.0 && self.h_max >= self.h_min) {
            return invalid("h_max", self.h_max, "must be positive and at least h_min");
        }
        if self.max_steps == 0 {
            return invalid("max_steps", 0.0, "must be at least 1");
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return invalid("safety", self.safety, "must lie in (0, 1]");
        }
        if !(self.fac_min > 0.0 && self.fac_min < 1.0) {
            return invalid("fac_min", self.fac_min, "must lie in (0, 1)");
        }
        if !(self.fac_max > 1.0 && self.fac_max.is_finite()) {
            return invalid("fac_max", self.fac_max, "must be finite and greater than 1");
        }
        if !(0.0..0.2).contains(&self.pi_beta) {
            return invalid("pi_beta", self.pi_beta, "must lie in [0, 0.2)");
        }
        if let Some(h) = self.fixed_step
            && !(h > 0.0 && h.is_finite())
        {
            return invalid("fixed_step", h, "must be positive and finite");
        }
        if !(self.event_time_tol > 0.0 && self.event_time_tol < 1e-2) {
            return invalid(
                "event_time_tol",
                self.event_time_tol,
                "must lie in (0, 1e-2)",
            );
        }
        if self.event_subintervals == 0 {
            return invalid("event_subintervals", 0.0, "must be at least 1");
        }
        if !(self.zeno_window >= 0.0 && self.zeno_window.is_finite()) {
            return invalid(
                "zeno_window",
                self.zeno_window,
                "must be non-negative and finite",
            );
        }
        if self.zeno_max_events < 2 {
            return invalid(
                "zeno_max_events",
                self.zeno_max_events as f64,
                "must be at least 2",
            );
        }
        Ok(())
    }
}
