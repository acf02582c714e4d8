//! The passage torque `Ta = 1.3 kappa^(4/3)` (paper, Eq. 7): the least constant torque
//! that takes the undamped, contact-free rotor from rest through its critical speed.
//!
//! # Equations
//!
//! Without contact and drag (MODEL.md §2 with `f = 0`, `tc = 0`, `cq = 0`), with
//! `z = u + i v` and `k = kappa^2`,
//!
//! ```text
//!     z'' + 2 zeta z' + z = -(e^{i phi})''
//!     phi''               = T + k Im((z + 2 zeta z') e^{-i phi}),     T = r Ta.
//! ```
//!
//! Near resonance, `z = A e^{i phi}` and `sigma = phi' - 1` obey the slow equations
//!
//! ```text
//!     A' = -i (1 + 2 sigma A)/2 - zeta A,      sigma' = T + k Im A,
//! ```
//!
//! which the rescaling `tau = c s`, `A = c a`, `sigma = varsigma / c`, with
//! `c = k^(-1/3) = kappa^(-2/3)`, turns into the parameter-free system ([`ReducedSlow`])
//!
//! ```text
//!     a' = -i/2 - i varsigma a - zeta_hat a,    varsigma' = T_hat + Im a,
//!     T_hat = T kappa^(-4/3),    zeta_hat = zeta kappa^(-2/3).
//! ```
//!
//! So the least passing torque is `T_min = C(zeta_hat) kappa^(4/3)` as `kappa -> 0`, and
//! the paper's `1.3` is `C(0)`. The full derivation is in `paper/ta-derivation.md`.
//!
//! # What "passes" means (checked for every run, see [`Criterion`])
//!
//! A run integrates the full six-dimensional equations from rest (DOP853, smooth: no
//! events) and is classified as
//!
//! The resonance has width `kappa^(2/3)` in speed (the slow system's detuning
//! `varsigma = (phi' - 1) kappa^(-2/3)`), and a rotor held at resonance swings in speed by
//! a few units of `varsigma` (about 3 over the time limit). The speed thresholds are
//! therefore set in both units:
//!
//! * pass speed `eta_p = max(1.6, 1 + 20 kappa^(2/3))` (1.6 for `kappa <= 0.005`; 1.6 at
//!   `kappa = 0.1` lies inside the swing of a captured rotor);
//! * capture speed `eta_c = 1 + 8 kappa^(2/3)` (below `eta_p` for every `kappa`).
//!
//! A run is
//!
//! * **passed** when the speed reaches `eta_p` at `t_pass` *and*, over the confirmation
//!   window `[t_pass, t_pass + W]` with `W = confirm / T`, the speed never drops below
//!   `eta_p - 0.1 (eta_p - 1)` and ends at least `min_rise * T * W` above `eta_p` (it
//!   keeps accelerating at no less than half the drive torque);
//! * **captured** when the speed has not reached `eta_p` by the time limit
//!   `t_limit = eta_p / T + slow_times * kappa^(-2/3)` (the time a free rotor needs to
//!   reach `eta_p`, about `1/T` to resonance, plus a multiple of the slow time scale of
//!   the resonance) and stayed below `eta_c` over the whole last
//!   `capture_window * kappa^(-2/3)` of the run: it is held at resonance;
//! * **undetermined** otherwise (fell back after reaching 1.6, or neither passed nor held
//!   at resonance at the time limit). An undetermined run stops the bisection with an
//!   error naming the case; it is never counted as either side.
//!
//! A run that has neither passed nor is held at resonance at its time limit is a slow
//! run: its limit is doubled (up to [`Criterion::extensions`] times) before it is
//! reported. Slow runs are real: with damping, the threshold can sit at the saddle-node
//! torque of the steady whirl ([`saddle_node`]), where the passage time diverges; the
//! time limit adds a multiple of the bottleneck delay [`bottleneck_time`] near it.
//!
//! The bisection keeps `r_lo` captured and `r_hi` passed, and stops when
//! `r_hi - r_lo < rel_tol * r_hi`; the final bracket width is checked against the
//! tolerance, and the captured run at `r_lo` is run again with four times the slow-time
//! allowance and must still be captured, so that a run classified as captured was not
//! merely slow.

use std::fmt;

use integrator::{HybridSystem, Integrator, Method, Settings, StepOutcome};
use model::params::minimum_torque;
use model::state::{DPHI, U, V};
use model::{Params, RotorSystem};

/// The exponent of `kappa` in the passage torque, `T_min ~ C kappa^(4/3)`.
pub const TORQUE_EXPONENT: f64 = 4.0 / 3.0;

/// The exponent of `kappa` in the damping scale, `zeta_hat = zeta kappa^(-2/3)`.
pub const DAMPING_EXPONENT: f64 = 2.0 / 3.0;

/// The slow time (and amplitude) scale of the resonance, `c = kappa^(-2/3) = k^(-1/3)`.
pub fn slow_scale(kappa: f64) -> f64 {
    kappa.powf(-DAMPING_EXPONENT)
}

/// `zeta_hat = zeta kappa^(-2/3)`.
pub fn zeta_hat(kappa: f64, zeta: f64) -> f64 {
    zeta * slow_scale(kappa)
}

/// `zeta = zeta_hat kappa^(2/3)`.
pub fn zeta_from_hat(kappa: f64, zeta_hat: f64) -> f64 {
    zeta_hat * kappa.powf(DAMPING_EXPONENT)
}

/// Errors of the study, each naming the case and the offending value.
#[derive(Debug)]
pub enum TaError {
    /// A parameter out of range.
    BadValue {
        /// Which quantity.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The parameters were rejected by the model.
    Params(model::params::ParamError),
    /// The integrator failed.
    Integrator {
        /// The case.
        kappa: f64,
        /// The case.
        zeta: f64,
        /// The torque ratio of the run.
        r: f64,
        /// The integrator's error.
        source: integrator::Error,
    },
    /// A run was neither clearly passed nor clearly captured.
    Undetermined {
        /// The case.
        kappa: f64,
        /// The case.
        zeta: f64,
        /// The run.
        run: Box<Passage>,
    },
    /// No bracket [captured, passed] was found.
    NoBracket {
        /// The case.
        kappa: f64,
        /// The case.
        zeta: f64,
        /// Lowest torque ratio tried and its verdict.
        lo: (f64, Verdict),
        /// Highest torque ratio tried and its verdict.
        hi: (f64, Verdict),
    },
    /// A consistency check of the bisection failed.
    Check {
        /// The case.
        kappa: f64,
        /// The case.
        zeta: f64,
        /// What failed.
        message: String,
    },
}

impl fmt::Display for TaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TaError::BadValue {
                name,
                value,
                reason,
            } => write!(f, "{name} = {value}: {reason}"),
            TaError::Params(e) => write!(f, "{e}"),
            TaError::Integrator {
                kappa,
                zeta,
                r,
                source,
            } => write!(
                f,
                "integration failed at kappa = {kappa}, zeta = {zeta}, r = {r}: {source}"
            ),
            TaError::Undetermined { kappa, zeta, run } => write!(
                f,
                "kappa = {kappa}, zeta = {zeta}, r = {}: the run neither passed nor was held \
                 at resonance ({}; speed at the end {:.4} at tau = {:.1}, max speed {:.4})",
                run.r, run.note, run.speed_end, run.t_end, run.max_speed
            ),
            TaError::NoBracket {
                kappa,
                zeta,
                lo,
                hi,
            } => write!(
                f,
                "kappa = {kappa}, zeta = {zeta}: no [captured, passed] bracket found \
                 (r = {} {}, r = {} {})",
                lo.0,
                lo.1.name(),
                hi.0,
                hi.1.name()
            ),
            TaError::Check {
                kappa,
                zeta,
                message,
            } => write!(f, "kappa = {kappa}, zeta = {zeta}: {message}"),
        }
    }
}

impl std::error::Error for TaError {}

impl From<model::params::ParamError> for TaError {
    fn from(e: model::params::ParamError) -> Self {
        TaError::Params(e)
    }
}

/// The outcome of one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Passed the critical speed and kept accelerating.
    Passed,
    /// Held at resonance up to the time limit.
    Captured,
    /// Neither (reported, never classified).
    Undetermined,
}

impl Verdict {
    /// Integer code in the output files.
    pub fn code(self) -> i64 {
        match self {
            Verdict::Captured => 0,
            Verdict::Passed => 1,
            Verdict::Undetermined => 2,
        }
    }
    /// Name in the output files.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Captured => "captured",
            Verdict::Passed => "passed",
            Verdict::Undetermined => "undetermined",
        }
    }
    /// The enum mapping attribute `"0=captured,1=passed,2=undetermined"`.
    pub fn mapping() -> &'static str {
        "0=captured,1=passed,2=undetermined"
    }
}

/// The passage criterion and time limits (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    /// Least speed that counts as past the resonance (default 1.6).
    pub pass_speed: f64,
    /// The pass speed is at least `1 + pass_slow kappa^(2/3)` (default 20).
    pub pass_slow: f64,
    /// Confirmation window `W = confirm / T` after reaching `pass_speed` (default 0.25:
    /// a free rotor would gain 0.25 in speed).
    pub confirm: f64,
    /// Least speed allowed in the confirmation window, `eta_p - fallback (eta_p - 1)`
    /// (default 0.1).
    pub fallback: f64,
    /// Least mean acceleration over the window, as a fraction of `T` (default 0.5).
    pub min_rise: f64,
    /// Allowance for the slow dynamics near the saddle-node torque, in units of the
    /// bottleneck delay [`bottleneck_time`] (default 3).
    pub bottleneck: f64,
    /// A run that has neither passed nor is held at resonance at its time limit gets the
    /// limit doubled up to this many times before it is reported undetermined
    /// (default 4).
    pub extensions: usize,
    /// Slow-time allowance of the time limit, in units of `kappa^(-2/3)` (default 150).
    pub slow_times: f64,
    /// A captured run stays below `1 + capture_slow kappa^(2/3)` over the capture window
    /// (default 8).
    pub capture_slow: f64,
    /// Capture window at the end of a run, in units of `kappa^(-2/3)` (default 50).
    pub capture_window: f64,
    /// Relative tolerance of the integrator (default 1e-10).
    pub rtol: f64,
    /// Absolute tolerance of the integrator (default 1e-12).
    pub atol: f64,
}

impl Default for Criterion {
    fn default() -> Self {
        Criterion {
            pass_speed: 1.6,
            pass_slow: 20.0,
            confirm: 0.25,
            fallback: 0.1,
            min_rise: 0.5,
            slow_times: 150.0,
            bottleneck: 3.0,
            extensions: 4,
            capture_slow: 8.0,
            capture_window: 50.0,
            rtol: 1e-10,
            atol: 1e-12,
        }
    }
}

impl Criterion {
    /// The integrator settings of every run.
    pub fn settings(&self) -> Settings {
        Settings::with_tolerances(self.rtol, self.atol)
    }

    /// The pass speed `eta_p = max(pass_speed, 1 + pass_slow kappa^(2/3))`.
    pub fn pass_speed_for(&self, kappa: f64) -> f64 {
        self.pass_speed
            .max(1.0 + self.pass_slow / slow_scale(kappa))
    }

    /// The capture speed `eta_c = 1 + capture_slow kappa^(2/3)`.
    pub fn capture_speed_for(&self, kappa: f64) -> f64 {
        1.0 + self.capture_slow / slow_scale(kappa)
    }

    /// The least speed allowed in the confirmation window.
    pub fn fallback_speed_for(&self, kappa: f64) -> f64 {
        let p = self.pass_speed_for(kappa);
        p - self.fallback * (p - 1.0)
    }

    /// The time limit of a run at torque `torque`: `eta_p / T + slow_times kappa^(-2/3)`
    /// plus `bottleneck` times the bottleneck delay [`bottleneck_time`] (damped rotor).
    pub fn time_limit(&self, kappa: f64, zeta: f64, torque: f64) -> f64 {
        self.pass_speed_for(kappa) / torque
            + self.slow_times * slow_scale(kappa)
            + self.bottleneck * bottleneck_time(kappa, zeta, torque)
    }
}

/// One run from rest at torque ratio `r`, classified.
#[derive(Clone, Debug, PartialEq)]
pub struct Passage {
    /// Torque ratio `r = T/Ta`.
    pub r: f64,
    /// Outcome.
    pub verdict: Verdict,
    /// Time the speed first reached `pass_speed` (NaN if never).
    pub t_pass: f64,
    /// Peak whirl radius `sqrt(u^2 + v^2)` up to `t_pass` (over the whole run if the
    /// speed never reached `pass_speed`).
    pub peak_radius: f64,
    /// Speed at the peak whirl radius.
    pub speed_at_peak: f64,
    /// Largest speed of the run.
    pub max_speed: f64,
    /// Least speed in the confirmation window (NaN if not reached).
    pub window_min_speed: f64,
    /// Speed at the end of the run.
    pub speed_end: f64,
    /// Largest speed over the capture window (NaN if the run passed).
    pub capture_max_speed: f64,
    /// Time the run ended.
    pub t_end: f64,
    /// The time limit of the run.
    pub t_limit: f64,
    /// Accepted steps.
    pub steps: u64,
    /// How many times the time limit was doubled (a slow run, see [`Criterion::extensions`]).
    pub extensions: usize,
    /// Why the verdict is what it is.
    pub note: &'static str,
}

impl Passage {
    /// Delay of the passage past a free rotor, `t_pass - pass_speed / T` (NaN if none).
    pub fn delay(&self, pass_speed: f64, torque: f64) -> f64 {
        self.t_pass - pass_speed / torque
    }
}

/// The contact-free, drag-free rotor from rest at `(kappa, zeta, r)`.
pub fn contact_free_params(kappa: f64, zeta: f64, r: f64) -> Result<Params, TaError> {
    let p = Params {
        kappa,
        zeta,
        torque_ratio: r,
        cq_hat: 0.0,
        n_pins: 0,
        pin_angles: None,
        ring: false,
        initial: [0.0; 6],
        ..Params::baseline()
    };
    p.validate()?;
    Ok(p)
}

/// Integrate one run from rest and classify it.
pub fn run_passage(kappa: f64, zeta: f64, r: f64, crit: &Criterion) -> Result<Passage, TaError> {
    if !(r.is_finite() && r > 0.0) {
        return Err(TaError::BadValue {
            name: "r",
            value: r,
            reason: "the torque ratio must be finite and positive",
        });
    }
    let p = contact_free_params(kappa, zeta, r)?;
    let torque = r * minimum_torque(kappa);
    let (sys, x0) = RotorSystem::from_params(&p);
    let fail = |source| TaError::Integrator {
        kappa,
        zeta,
        r,
        source,
    };
    let mut it = Integrator::new(sys, Method::Dop853, crit.settings(), 0.0, &x0).map_err(fail)?;
    let mut t_limit = crit.time_limit(kappa, zeta, torque);
    let capture_len = crit.capture_window * slow_scale(kappa);
    let mut capture_from = t_limit - capture_len;
    let window = crit.confirm / torque;
    let pass_speed = crit.pass_speed_for(kappa);
    let mut out = Passage {
        r,
        verdict: Verdict::Undetermined,
        t_pass: f64::NAN,
        peak_radius: 0.0,
        speed_at_peak: 0.0,
        max_speed: 0.0,
        window_min_speed: f64::NAN,
        speed_end: 0.0,
        capture_max_speed: f64::NAN,
        t_end: 0.0,
        t_limit,
        steps: 0,
        extensions: 0,
        note: "",
    };
    let mut buf = vec![0.0; x0.len()];
    let mut t_stop = t_limit;
    let mut prev_speed = 0.0;
    const SUB: usize = 4;
    loop {
        let outcome = it.step(t_stop).map_err(fail)?;
        let t_now = it.t();
        let Some(dense) = it.dense_output() else {
            return Err(TaError::Check {
                kappa,
                zeta,
                message: "the integrator gave no dense output".into(),
            });
        };
        let (ta, tb) = (dense.t_start(), dense.t_end());
        for j in 1..=SUB {
            let t = ta + (tb - ta) * j as f64 / SUB as f64;
            if dense.eval(t, &mut buf).is_err() {
                continue;
            }
            let speed = buf[DPHI];
            out.max_speed = out.max_speed.max(speed);
            if out.t_pass.is_nan() {
                let rad = buf[U].hypot(buf[V]);
                if rad > out.peak_radius {
                    out.peak_radius = rad;
                    out.speed_at_peak = speed;
                }
                if speed >= pass_speed && prev_speed < pass_speed {
                    // Locate the crossing on the dense output.
                    let t0 = ta + (tb - ta) * (j - 1) as f64 / SUB as f64;
                    let (mut lo, mut hi) = (t0, t);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if dense.eval(mid, &mut buf).is_err() {
                            break;
                        }
                        if buf[DPHI] >= pass_speed {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    out.t_pass = hi;
                    t_stop = hi + window;
                    out.window_min_speed = f64::INFINITY;
                }
            } else if t >= out.t_pass {
                out.window_min_speed = out.window_min_speed.min(speed);
            }
            if out.t_pass.is_nan() && t >= capture_from {
                out.capture_max_speed = if out.capture_max_speed.is_nan() {
                    speed
                } else {
                    out.capture_max_speed.max(speed)
                };
            }
            prev_speed = speed;
        }
        let done = matches!(outcome, StepOutcome::ReachedStop { .. }) || t_now >= t_stop;
        if done {
            let slow_but_moving = out.t_pass.is_nan()
                && (out.capture_max_speed.is_nan()
                    || out.capture_max_speed >= crit.capture_speed_for(kappa))
                && out.extensions < crit.extensions;
            if slow_but_moving {
                // Neither passed nor held at resonance: a slow run; look further.
                out.extensions += 1;
                t_limit *= 2.0;
                t_stop = t_limit;
                capture_from = t_limit - capture_len;
                out.capture_max_speed = f64::NAN;
                out.t_limit = t_limit;
                continue;
            }
            break;
        }
    }
    out.t_end = it.t();
    out.speed_end = it.state()[DPHI];
    out.steps = it.stats().accepted_steps;
    if out.t_pass.is_nan() {
        if out.capture_max_speed < crit.capture_speed_for(kappa) {
            out.verdict = Verdict::Captured;
            out.note = "held at resonance up to the time limit";
        } else {
            out.note = "below the pass speed at the time limit but not held at resonance";
        }
    } else {
        let rise_needed = pass_speed + crit.min_rise * torque * window;
        if out.window_min_speed < crit.fallback_speed_for(kappa) {
            out.note = "fell back below the fallback speed after reaching the pass speed";
        } else if out.speed_end < rise_needed {
            out.note = "stopped accelerating after reaching the pass speed";
        } else {
            out.verdict = Verdict::Passed;
            out.note = "reached the pass speed and kept accelerating";
        }
    }
    Ok(out)
}

/// Bisection options.
#[derive(Clone, Debug, PartialEq)]
pub struct Bisection {
    /// Stop when `r_hi - r_lo < rel_tol * r_hi` (default 1e-4).
    pub rel_tol: f64,
    /// Initial bracket `[guess / (1 + w), guess (1 + w)]`, `w = half_width` (default 0.03).
    pub half_width: f64,
    /// Widenings of the initial bracket allowed (each doubles `w`; default 8).
    pub max_widenings: usize,
}

impl Default for Bisection {
    fn default() -> Self {
        Bisection {
            rel_tol: 1e-4,
            half_width: 0.03,
            max_widenings: 8,
        }
    }
}

/// The least passing torque of one case, with its bracket and every run.
#[derive(Clone, Debug, PartialEq)]
pub struct Threshold {
    /// Eccentricity ratio.
    pub kappa: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// Highest captured torque ratio.
    pub r_lo: f64,
    /// Lowest passing torque ratio.
    pub r_hi: f64,
    /// The run at `r_hi` (passed).
    pub passed: Passage,
    /// The run at `r_lo` (captured).
    pub captured: Passage,
    /// The run at `r_lo` again with four times the slow-time and bottleneck allowances
    /// (captured).
    pub recheck: Passage,
    /// Every run of the bisection, in the order made (the recheck not included).
    pub runs: Vec<Passage>,
}

impl Threshold {
    /// `r_min = T_min / Ta`, the bracket midpoint.
    pub fn ratio(&self) -> f64 {
        0.5 * (self.r_lo + self.r_hi)
    }
    /// `T_min / kappa^(4/3) = 1.3 r_min`.
    pub fn coefficient(&self) -> f64 {
        model::params::TA_COEFFICIENT * self.ratio()
    }
    /// The bracket of the coefficient.
    pub fn coefficient_bracket(&self) -> (f64, f64) {
        let c = model::params::TA_COEFFICIENT;
        (c * self.r_lo, c * self.r_hi)
    }
    /// `zeta_hat = zeta kappa^(-2/3)`.
    pub fn zeta_hat(&self) -> f64 {
        zeta_hat(self.kappa, self.zeta)
    }
}

/// Find the least passing torque ratio of `(kappa, zeta)` by bisection, starting from a
/// bracket around `guess` (a torque ratio; [`reduced_threshold`] gives a good one).
pub fn find_threshold(
    kappa: f64,
    zeta: f64,
    guess: f64,
    crit: &Criterion,
    bis: &Bisection,
) -> Result<Threshold, TaError> {
    if !(bis.rel_tol > 0.0 && bis.rel_tol < 0.1) {
        return Err(TaError::BadValue {
            name: "rel_tol",
            value: bis.rel_tol,
            reason: "the bisection tolerance must lie in (0, 0.1)",
        });
    }
    if !(guess.is_finite() && guess > 0.0) {
        return Err(TaError::BadValue {
            name: "guess",
            value: guess,
            reason: "the initial guess must be finite and positive",
        });
    }
    let mut runs = Vec::new();
    let run = |r: f64, runs: &mut Vec<Passage>| -> Result<Passage, TaError> {
        let p = run_passage(kappa, zeta, r, crit)?;
        runs.push(p.clone());
        if p.verdict == Verdict::Undetermined {
            return Err(TaError::Undetermined {
                kappa,
                zeta,
                run: Box::new(p),
            });
        }
        Ok(p)
    };
    // Bracket: widen geometrically until lo is captured and hi passes.
    let mut w = bis.half_width;
    let mut lo = run(guess / (1.0 + w), &mut runs)?;
    let mut hi = run(guess * (1.0 + w), &mut runs)?;
    let mut widenings = 0;
    while lo.verdict != Verdict::Captured || hi.verdict != Verdict::Passed {
        if widenings == bis.max_widenings {
            return Err(TaError::NoBracket {
                kappa,
                zeta,
                lo: (lo.r, lo.verdict),
                hi: (hi.r, hi.verdict),
            });
        }
        widenings += 1;
        w *= 2.0;
        if lo.verdict == Verdict::Passed {
            // The threshold is below lo: lo becomes the new hi.
            hi = lo;
            lo = run(guess / (1.0 + w), &mut runs)?;
        } else {
            lo = hi;
            hi = run(guess * (1.0 + w), &mut runs)?;
        }
    }
    let ((_, lo), (_, hi)) = crate::bisect::bisect(
        (lo.r, lo),
        (hi.r, hi),
        crate::bisect::Midpoint::Arithmetic,
        // Until the width is below the tolerance (or not comparable to it).
        |_, lo, hi| {
            !matches!(
                (hi - lo).partial_cmp(&(bis.rel_tol * hi)),
                Some(std::cmp::Ordering::Greater | std::cmp::Ordering::Equal)
            )
        },
        |mid| {
            let p = run(mid, &mut runs)?;
            Ok::<_, TaError>((p.verdict != Verdict::Passed, p))
        },
    )?;
    // Checks: bracket, verdicts, and that the limit left room for a slow passage.
    let check = |ok: bool, message: String| -> Result<(), TaError> {
        if ok {
            Ok(())
        } else {
            Err(TaError::Check {
                kappa,
                zeta,
                message,
            })
        }
    };
    check(
        hi.r - lo.r < bis.rel_tol * hi.r && lo.r < hi.r,
        format!(
            "final bracket [{}, {}] is not narrower than rel_tol = {}",
            lo.r, hi.r, bis.rel_tol
        ),
    )?;
    check(
        lo.verdict == Verdict::Captured && hi.verdict == Verdict::Passed,
        format!(
            "bracket verdicts are {} at r = {} and {} at r = {}",
            lo.verdict.name(),
            lo.r,
            hi.verdict.name(),
            hi.r
        ),
    )?;
    // The captured end of the bracket, run again with four times the slow-time and
    // bottleneck allowances, must still be held at resonance: not a slow passage.
    let long = Criterion {
        slow_times: 4.0 * crit.slow_times,
        bottleneck: 4.0 * crit.bottleneck,
        extensions: 0,
        ..crit.clone()
    };
    let recheck = run_passage(kappa, zeta, lo.r, &long)?;
    check(
        recheck.verdict == Verdict::Captured,
        format!(
            "the captured run at r = {} is {} with four times the slow-time allowance \
             (t_limit = {:.1}): captured runs may be slow passages; raise slow_times",
            lo.r,
            recheck.verdict.name(),
            recheck.t_limit
        ),
    )?;
    Ok(Threshold {
        kappa,
        zeta,
        r_lo: lo.r,
        r_hi: hi.r,
        passed: hi,
        captured: lo,
        recheck,
        runs,
    })
}

pub use model::whirl::{SaddleNode, saddle_node, steady_drag};

/// The slow time scale near the saddle-node torque, `pi / sqrt(|T - T_sn| |D''| / 2)`:
/// above `T_sn` the time `eta' = T - D(eta)` takes through the ghost of the saddle-node;
/// below it the inverse rate of the saddle and node, which a passage that barely misses
/// (or barely makes) the capture lingers near. 0 without damping; at most `1e6`.
pub fn bottleneck_time(kappa: f64, zeta: f64, torque: f64) -> f64 {
    match saddle_node(kappa, zeta) {
        Some(sn) => (std::f64::consts::PI
            / ((torque - sn.torque).abs() * sn.curvature / 2.0).sqrt())
        .min(1e6),
        None => 0.0,
    }
}

/// The parameter-free slow system of the resonance (state `(Re a, Im a, varsigma)`):
/// `a' = -i/2 - i varsigma a - zeta_hat a`, `varsigma' = T_hat + Im a`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducedSlow {
    /// Scaled torque `T_hat = T kappa^(-4/3)`.
    pub t_hat: f64,
    /// Scaled damping `zeta_hat = zeta kappa^(-2/3)`.
    pub zeta_hat: f64,
}

impl HybridSystem for ReducedSlow {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let (p, q, s) = (x[0], x[1], x[2]);
        dx[0] = s * q - self.zeta_hat * p;
        dx[1] = -0.5 - s * p - self.zeta_hat * q;
        dx[2] = self.t_hat + q;
    }
    fn on_events(&mut self, _t: f64, _x: &mut [f64], _fired: &[usize]) -> integrator::EventAction {
        integrator::EventAction::Continue
    }
}

/// Starting detuning of the reduced system, `varsigma(0) = -REDUCED_START`, on the
/// quasi-static response `a = -i / (2 (i varsigma + zeta_hat))`.
pub const REDUCED_START: f64 = 40.0;
/// The reduced system counts as passed at `varsigma = REDUCED_PASS`.
pub const REDUCED_PASS: f64 = 20.0;

/// Whether the reduced system passes at `(t_hat, zeta_hat)`: started on the quasi-static
/// response far below resonance, `varsigma` reaches [`REDUCED_PASS`] before
/// `(REDUCED_START + REDUCED_PASS) / t_hat + 400`.
pub fn reduced_passes(t_hat: f64, zeta_hat: f64) -> Result<bool, integrator::Error> {
    let s0 = -REDUCED_START;
    let d = 2.0 * (s0 * s0 + zeta_hat * zeta_hat);
    let x0 = [-s0 / d, -zeta_hat / d, s0];
    let sys = ReducedSlow { t_hat, zeta_hat };
    let mut it = Integrator::new(
        sys,
        Method::Dop853,
        Settings {
            dense_output: false,
            ..Settings::with_tolerances(1e-10, 1e-12)
        },
        0.0,
        &x0,
    )?;
    // Just above the saddle-node torque 1/(2 zeta_hat), the passage crawls through the
    // bottleneck at varsigma = 0 (drag curvature 1/zeta_hat^3).
    let excess = t_hat - 0.5 / zeta_hat;
    let bottleneck = if zeta_hat > 0.0 && excess > 0.0 {
        std::f64::consts::PI / (excess / (2.0 * zeta_hat.powi(3))).sqrt()
    } else {
        0.0
    };
    let t_end = (REDUCED_START + REDUCED_PASS) / t_hat + 400.0 + 3.0 * bottleneck.min(1e6);
    loop {
        let o = it.step(t_end)?;
        if it.state()[2] >= REDUCED_PASS {
            return Ok(true);
        }
        if matches!(o, StepOutcome::ReachedStop { .. }) {
            return Ok(false);
        }
    }
}

/// The `kappa -> 0` limit of the coefficient, `C(zeta_hat) = T_hat_min`, from the reduced
/// system, by bisection to relative `rel_tol`.
pub fn reduced_threshold(zeta_hat: f64, rel_tol: f64) -> Result<f64, integrator::Error> {
    let (mut lo, mut hi) = (0.01, 4.0);
    while hi - lo > rel_tol * hi {
        let mid = 0.5 * (lo + hi);
        if reduced_passes(mid, zeta_hat)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Eccentricity ratios of the study's undamped sweep.
pub const KAPPAS: [f64; 4] = [0.003, 0.01, 0.03, 0.1];
/// Eccentricity ratios of the study's damping sweep (the "small kappa" of the collapse).
pub const DAMPING_KAPPAS: [f64; 2] = [0.003, 0.01];
/// Largest scaled damping of the study's damping sweep.
pub const ZETA_HAT_MAX: f64 = 1.5;
/// Relative tolerance of the reduced-system bisection that seeds the brackets.
pub const REDUCED_TOL: f64 = 1e-6;

/// The study's rotor from `p`: drag-free (`cq_hat = 0`) and from rest, or an error
/// naming the value; then [`contact_free_params`] at `p`'s `kappa` and `zeta`, `r = 1`.
pub fn study_rotor(p: &Params) -> anyhow::Result<Params> {
    anyhow::ensure!(
        p.cq_hat == 0.0,
        "the ta study is defined without drag: cq_hat must be 0, got {}",
        p.cq_hat
    );
    if let Some((i, x)) = p.initial.iter().enumerate().find(|(_, x)| **x != 0.0) {
        anyhow::bail!(
            "the ta study starts from rest: {} must be 0, got {x}",
            model::state::NAMES[i]
        );
    }
    Ok(contact_free_params(p.kappa, p.zeta, 1.0)?)
}

/// The reduced system's threshold as a torque ratio: the bracket guess of
/// [`find_threshold`] for `(kappa, zeta)`.
pub fn guess_for(kappa: f64, zeta: f64) -> anyhow::Result<f64> {
    use anyhow::Context;
    let zh = zeta_hat(kappa, zeta);
    let c = reduced_threshold(zh, REDUCED_TOL)
        .with_context(|| format!("reduced system at zeta_hat = {zh}"))?;
    Ok(c / model::params::TA_COEFFICIENT)
}

/// The threshold of one case, from the reduced system's guess.
pub fn single(
    kappa: f64,
    zeta: f64,
    crit: &Criterion,
    bis: &Bisection,
) -> anyhow::Result<Threshold> {
    Ok(find_threshold(
        kappa,
        zeta,
        guess_for(kappa, zeta)?,
        crit,
        bis,
    )?)
}

/// The study's full set of cases: the undamped sweep over [`KAPPAS`] and the damping
/// sweep over [`DAMPING_KAPPAS`] x `zeta_hats`, with the reduced system's limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Survey {
    /// The scaled dampings `0, step, ..., ZETA_HAT_MAX` of the damping sweep and of the
    /// reduced system.
    pub zeta_hats: Vec<f64>,
    /// The `kappa -> 0` limit of the coefficient at each of `zeta_hats`
    /// ([`reduced_threshold`] to [`REDUCED_TOL`]).
    pub reduced: Vec<f64>,
    /// Every case, in the order run: the undamped sweep, then the damped grid
    /// (`zeta_hat > 0`, `kappa` major).
    pub cases: Vec<Threshold>,
    /// The undamped sweep, one per [`KAPPAS`].
    pub sweep: Vec<Threshold>,
    /// The damping sweep `[kappa, zeta_hat]` (`zeta_hat = 0`: the undamped case).
    pub damped: Vec<Threshold>,
}

impl Survey {
    /// The scaled dampings `0, step, ..., ZETA_HAT_MAX` and the `(kappa, zeta)` of every
    /// case, in the order of [`Survey::cases`].
    pub fn cases(step: f64) -> (Vec<f64>, Vec<(f64, f64)>) {
        let n_zh = (ZETA_HAT_MAX / step).round() as usize + 1;
        let zeta_hats: Vec<f64> = (0..n_zh).map(|i| i as f64 * step).collect();
        let mut cases: Vec<(f64, f64)> = KAPPAS.iter().map(|&k| (k, 0.0)).collect();
        for &k in &DAMPING_KAPPAS {
            for &zh in &zeta_hats[1..] {
                cases.push((k, zeta_from_hat(k, zh)));
            }
        }
        (zeta_hats, cases)
    }

    /// Run every case (in parallel; one `advance` of `progress` per case) with
    /// `zeta_hat` step `step`.
    pub fn run(
        step: f64,
        crit: &Criterion,
        bis: &Bisection,
        progress: &dyn sweep::Progress,
    ) -> anyhow::Result<Survey> {
        use anyhow::Context;
        use rayon::prelude::*;
        let (zeta_hats, cases) = Survey::cases(step);
        let reduced: Vec<f64> = zeta_hats
            .par_iter()
            .map(|&zh| reduced_threshold(zh, REDUCED_TOL))
            .collect::<Result<_, _>>()
            .context("reduced system")?;
        progress.start("ta cases", cases.len(), 0);
        let results: Vec<anyhow::Result<Threshold>> = cases
            .par_iter()
            .map(|&(k, z)| {
                let r = single(k, z, crit, bis);
                progress.advance();
                r
            })
            .collect();
        progress.finish();
        let cases: Vec<Threshold> = results.into_iter().collect::<anyhow::Result<_>>()?;
        let find = |k: f64, z: f64| -> anyhow::Result<Threshold> {
            let t = cases.iter().find(|t| t.kappa == k && t.zeta == z);
            t.cloned()
                .with_context(|| format!("missing case kappa = {k}, zeta = {z}"))
        };
        let sweep = KAPPAS
            .iter()
            .map(|&k| find(k, 0.0))
            .collect::<anyhow::Result<_>>()?;
        let mut damped = Vec::new();
        for &k in &DAMPING_KAPPAS {
            for &zh in &zeta_hats {
                let z = if zh == 0.0 { 0.0 } else { zeta_from_hat(k, zh) };
                damped.push(find(k, z)?);
            }
        }
        Ok(Survey {
            zeta_hats,
            reduced,
            cases,
            sweep,
            damped,
        })
    }
}

impl fmt::Display for Threshold {
    /// `kappa = 0.01, zeta = 0 (zeta_hat = 0.0000): r in [1.000300, 1.000358] after 12
    /// runs, peak whirl radius 67.55`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "kappa = {}, zeta = {} (zeta_hat = {:.4}): r in [{:.6}, {:.6}] after {} runs, \
             peak whirl radius {:.2}",
            self.kappa,
            self.zeta,
            self.zeta_hat(),
            self.r_lo,
            self.r_hi,
            self.runs.len(),
            self.passed.peak_radius
        )
    }
}

impl fmt::Display for Survey {
    /// Two tables: the undamped coefficient and its bracket per `kappa`, then the reduced
    /// system's and each damped `kappa`'s coefficient per `zeta_hat`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "kappa      T_min/kappa^(4/3)   bracket                 peak radius"
        )?;
        for t in &self.sweep {
            let (lo, hi) = t.coefficient_bracket();
            let (c, peak) = (t.coefficient(), t.passed.peak_radius);
            writeln!(f, "{:<10} {c:<19.6} [{lo:.6}, {hi:.6}]  {peak:.2}", t.kappa)?;
        }
        let heads = DAMPING_KAPPAS.map(|k| format!("kappa={k:<8}"));
        writeln!(f, "zeta_hat   reduced   {}", heads.join(" "))?;
        let n = self.zeta_hats.len();
        for (j, z) in self.zeta_hats.iter().enumerate() {
            let row: Vec<String> = (0..DAMPING_KAPPAS.len())
                .map(|i| format!("{:<14.6}", self.damped[i * n + j].coefficient()))
                .collect();
            writeln!(f, "{z:<10.2} {:<9.6} {}", self.reduced[j], row.join(" "))?;
        }
        Ok(())
    }
}
