//! Calibration of the unpublished parameters against the two thresholds the paper states
//! (MODEL.md §4): above `r = 27.5` a run from rest never touches a pin, below `r = 1.5` it
//! never touches a pin and stays below the critical speed.
//!
//! # The two thresholds
//!
//! Each run starts from rest and is integrated in short chunks by [`touch_run`], which
//! stops as soon as the outcome is known ([`Outcome`]):
//!
//! * **pin touch**: the first onset of a contact with a pin (contact id `>= 0`);
//! * **passed**: the speed is above [`TouchOptions::pass_speed`] and the largest radius
//!   `|B|` over the last [`TouchOptions::pass_window`] stayed below
//!   [`TouchOptions::pass_clear`] times the pin gap `g = R0 - lp`. Past resonance the
//!   free whirl decays and the synchronous response shrinks as the speed grows, so the
//!   envelope of `|B|` only decreases: no pin can be touched later;
//! * **settled**: after [`TouchOptions::min_time`], two successive windows of
//!   [`TouchOptions::window`] agree in mean speed (relative
//!   [`TouchOptions::speed_tol`]) and the largest radius does not grow (relative
//!   [`TouchOptions::radius_tol`]): the rotor is captured (sub- or supercritical) without
//!   touching;
//! * **limit**: [`TouchOptions::max_time`] reached without any of the above (counted as
//!   "no pin touch", flagged).
//!
//! Definitions (`touch(r)`: the run at `r` touches a pin; `quiet(r)`: it does not touch a
//! pin and its final mean speed is below 1, the critical speed):
//!
//! * **upper threshold** `r_up`: on a geometric scan grid over
//!   [`ThresholdOptions::upper_range`], the largest grid value that touches, `r_a`, and
//!   the next one, `r_b`; the bracket `[r_a, r_b]` is bisected (keeping a touching left
//!   end and a non-touching right end) and `r_up` is its midpoint. Every run above `r_b`
//!   on the grid passes without touching.
//! * **lower threshold** `r_lo`: on a linear scan grid over
//!   [`ThresholdOptions::lower_range`], the first grid value that is not quiet, `r_b`, and
//!   the one before, `r_a`; bisected the same way, `r_lo` is the midpoint. Every grid run
//!   below `r_a` is quiet.
//!
//! The scan reports how often the predicate changes along the grid
//! ([`Threshold::changes`]): more than one change means the relation is not monotone on
//! the grid, and the threshold is the outermost boundary as defined above.
//!
//! # The objective
//!
//! `J = ln(r_up / 27.5)^2 + ln(r_lo / 1.5)^2`. Bisection makes `J` piecewise constant on
//! the scale of the bisection tolerance, and the touch/no-touch switch is discontinuous
//! in the parameters, so it is minimised with the derivative-free Nelder-Mead simplex
//! (argmin) in logarithmic coordinates (`ln kappa`, `ln cq_hat`, optionally `ln kp`,
//! `mu`). A candidate outside the bounds, with non-finite values, with parameters the
//! model rejects, or with a failing run gets the penalty [`PENALTY`] (plus its squared
//! distance to the box, so the simplex is pushed back) and a logged reason; it never
//! stops the calibration.

use std::sync::Mutex;

use anyhow::Result;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use integrator::{Method, Observer, Settings};
use model::state::{DPHI, PHI, U, V};
use model::{EventKind, Params, RotorSystem};
use rayon::prelude::*;
use sweep::Progress;

use crate::bisect::{Midpoint, bisect};
use crate::run::rotor_integrator;

/// The paper's upper threshold: above it a run from rest never touches a pin.
pub const TARGET_UPPER: f64 = 27.5;
/// The paper's lower threshold: below it a run never touches and stays subcritical.
pub const TARGET_LOWER: f64 = 1.5;
/// Objective value of a rejected candidate (before the distance-to-box term).
pub const PENALTY: f64 = 100.0;
/// Default relative tolerance of the threshold runs.
pub const DEFAULT_RTOL: f64 = 1e-8;

/// How a run from rest ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// A pin was touched (first onset).
    PinTouch = 0,
    /// Past resonance and clear of the pins: no pin can be touched later.
    Passed = 1,
    /// Captured in a steady state without touching a pin.
    Settled = 2,
    /// The time limit came first (counted as no pin touch).
    Limit = 3,
    /// The integration failed.
    Failed = -1,
}

/// Stop rules of [`touch_run`] (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TouchOptions {
    /// Integration chunk between checks.
    pub chunk: f64,
    /// Speed above which passage may be declared.
    pub pass_speed: f64,
    /// Length of the radius window checked for passage.
    pub pass_window: f64,
    /// Fraction of the pin gap the radius must stay below for passage.
    pub pass_clear: f64,
    /// Window of the settle test.
    pub window: f64,
    /// No settle before this time.
    pub min_time: f64,
    /// Give up here.
    pub max_time: f64,
    /// Relative mean-speed tolerance of the settle test.
    pub speed_tol: f64,
    /// Relative radius-growth tolerance of the settle test.
    pub radius_tol: f64,
}

impl Default for TouchOptions {
    fn default() -> Self {
        TouchOptions {
            chunk: 2.0,
            pass_speed: 1.5,
            pass_window: 25.0,
            pass_clear: 0.9,
            window: 50.0,
            min_time: 300.0,
            max_time: 1500.0,
            speed_tol: 2e-3,
            radius_tol: 2e-3,
        }
    }
}

/// The result of one run from rest.
#[derive(Clone, Debug, PartialEq)]
pub struct TouchRun {
    /// Torque ratio.
    pub r: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// Time of the first pin onset (NaN if none).
    pub t_touch: f64,
    /// Time the run stopped.
    pub t_end: f64,
    /// Mean speed over the last window (the last chunk if shorter).
    pub mean_speed: f64,
    /// Largest radius `|B|` of the run.
    pub max_radius: f64,
    /// Whether the ring was touched before the run stopped.
    pub ring_touch: bool,
    /// The error of a failed run.
    pub error: Option<String>,
}

impl TouchRun {
    /// Whether a pin was touched.
    pub fn touches_pin(&self) -> bool {
        self.outcome == Outcome::PinTouch
    }
    /// No pin touched and final mean speed below the critical speed 1.
    pub fn quiet(&self) -> bool {
        !self.touches_pin() && self.outcome != Outcome::Failed && self.mean_speed < 1.0
    }
}

#[derive(Default)]
struct TouchObserver {
    pin_touch: Option<f64>,
    ring_touch: bool,
    max_radius: f64,
}

impl Observer<RotorSystem> for TouchObserver {
    fn on_accepted(&mut self, _t0: f64, _x0: &[f64], _t1: f64, x1: &[f64], _s: &RotorSystem) {
        self.max_radius = self.max_radius.max(x1[U].hypot(x1[V]));
    }
    fn on_event(&mut self, t: f64, _xb: &[f64], xa: &[f64], _f: &[usize], s: &RotorSystem) {
        self.max_radius = self.max_radius.max(xa[U].hypot(xa[V]));
        for tr in s.last_transitions() {
            if tr.kind == EventKind::Onset {
                if tr.contact >= 0 {
                    self.pin_touch.get_or_insert(t);
                } else {
                    self.ring_touch = true;
                }
            }
        }
    }
}

/// Run the rotor of `p` (its initial state; rest by default) until the pin-touch outcome
/// is known. Never panics; an integration error gives [`Outcome::Failed`].
pub fn touch_run(p: &Params, method: Method, settings: &Settings, o: &TouchOptions) -> TouchRun {
    let mut out = TouchRun {
        r: p.torque_ratio,
        outcome: Outcome::Failed,
        t_touch: f64::NAN,
        t_end: 0.0,
        mean_speed: f64::NAN,
        max_radius: 0.0,
        ring_touch: false,
        error: None,
    };
    if let Err(e) = touch_run_inner(p, method, settings, o, &mut out) {
        out.outcome = Outcome::Failed;
        out.error = Some(format!("{e:#}"));
    }
    out
}

fn touch_run_inner(
    p: &Params,
    method: Method,
    settings: &Settings,
    o: &TouchOptions,
    out: &mut TouchRun,
) -> Result<()> {
    p.validate()?;
    anyhow::ensure!(
        o.chunk > 0.0 && o.window >= o.chunk && o.pass_window >= o.chunk,
        "bad touch options {o:?}"
    );
    let gap = p.pin_gap();
    let settings = Settings {
        dense_output: false,
        ..settings.clone()
    };
    let mut it = rotor_integrator(p, method, settings)?;
    let mut obs = TouchObserver::default();
    let per_window = (o.window / o.chunk).round().max(1.0) as usize;
    let per_pass = (o.pass_window / o.chunk).round().max(1.0) as usize;
    // Per chunk: (phi at its end, largest radius in it).
    let mut phis: Vec<f64> = vec![it.state()[PHI]];
    let mut radii: Vec<f64> = Vec::new();
    loop {
        let t0 = it.t();
        let t1 = (t0 + o.chunk).min(o.max_time);
        obs.max_radius = 0.0;
        it.integrate(t1, &mut obs)?;
        let x = it.state();
        anyhow::ensure!(
            x.iter().all(|v| v.is_finite()),
            "non-finite state at tau = {t1}"
        );
        phis.push(x[PHI]);
        radii.push(obs.max_radius);
        out.max_radius = out.max_radius.max(obs.max_radius);
        out.t_end = it.t();
        out.ring_touch = obs.ring_touch;
        let k = radii.len();
        let w = per_window.min(k);
        out.mean_speed = (phis[k] - phis[k - w]) / (o.chunk * w as f64);
        if let Some(t) = obs.pin_touch {
            out.outcome = Outcome::PinTouch;
            out.t_touch = t;
            return Ok(());
        }
        if x[DPHI] > o.pass_speed && k >= per_pass {
            let recent = radii[k - per_pass..].iter().copied().fold(0.0, f64::max);
            if recent < o.pass_clear * gap {
                out.outcome = Outcome::Passed;
                return Ok(());
            }
        }
        if it.t() >= o.min_time && k >= 2 * per_window {
            let s1 = (phis[k] - phis[k - per_window]) / o.window;
            let s0 = (phis[k - per_window] - phis[k - 2 * per_window]) / o.window;
            let r1 = radii[k - per_window..].iter().copied().fold(0.0, f64::max);
            let r0 = radii[k - 2 * per_window..k - per_window]
                .iter()
                .copied()
                .fold(0.0, f64::max);
            if (s1 - s0).abs() <= o.speed_tol * s1.abs().max(s0.abs()).max(0.1)
                && r1 - r0 <= o.radius_tol * r1.max(r0)
            {
                out.outcome = Outcome::Settled;
                return Ok(());
            }
        }
        if it.t() >= o.max_time * (1.0 - 1e-12) {
            out.outcome = Outcome::Limit;
            return Ok(());
        }
    }
}

/// Scan grids and bisection depth of the two thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThresholdOptions {
    /// Geometric scan interval of the upper threshold.
    pub upper_range: (f64, f64),
    /// Points of the upper scan.
    pub upper_points: usize,
    /// Linear scan interval of the lower threshold.
    pub lower_range: (f64, f64),
    /// Points of the lower scan.
    pub lower_points: usize,
    /// Bisection steps after each scan.
    pub bisections: usize,
    /// Stop rules of every run.
    pub touch: TouchOptions,
}

impl Default for ThresholdOptions {
    fn default() -> Self {
        ThresholdOptions {
            upper_range: (8.0, 80.0),
            upper_points: 16,
            lower_range: (0.5, 6.0),
            lower_points: 23,
            bisections: 12,
            touch: TouchOptions::default(),
        }
    }
}

impl ThresholdOptions {
    /// Small grids for tests and `--quick`.
    pub fn quick() -> Self {
        ThresholdOptions {
            upper_points: 6,
            lower_points: 6,
            bisections: 5,
            ..Default::default()
        }
    }
}

/// How a threshold was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bracket {
    /// Bracketed inside the scan interval and bisected.
    Found = 0,
    /// The boundary lies below the scan interval: the value is the interval's low end,
    /// the bracket `(NaN, low end)`.
    BelowRange = 1,
    /// The boundary lies above the scan interval: the value is the interval's high end,
    /// the bracket `(high end, NaN)`.
    AboveRange = 2,
    /// A run failed.
    Failed = -1,
}

/// One threshold.
#[derive(Clone, Debug, PartialEq)]
pub struct Threshold {
    /// The threshold (bracket midpoint, or the clipped scan end).
    pub value: f64,
    /// The final bracket `(a, b)`.
    pub bracket: (f64, f64),
    /// How it was found.
    pub status: Bracket,
    /// Changes of the predicate along the scan grid (1: monotone on the grid).
    pub changes: usize,
    /// Every run made, scan first, then bisection.
    pub runs: Vec<TouchRun>,
}

fn scan_and_bisect(
    p: &Params,
    method: Method,
    settings: &Settings,
    o: &ThresholdOptions,
    grid: Vec<f64>,
    // `true` where the run is on the "far" side of the boundary we look for.
    upper: bool,
) -> Threshold {
    let run_at = |r: f64| {
        let mut q = p.clone();
        q.torque_ratio = r;
        touch_run(&q, method, settings, &o.touch)
    };
    let runs: Vec<TouchRun> = grid.par_iter().map(|&r| run_at(r)).collect();
    let fail = |runs: Vec<TouchRun>| Threshold {
        value: f64::NAN,
        bracket: (f64::NAN, f64::NAN),
        status: Bracket::Failed,
        changes: 0,
        runs,
    };
    if runs.iter().any(|r| r.outcome == Outcome::Failed) {
        return fail(runs);
    }
    // Upper: the predicate is touch; lower: the predicate is "not quiet".
    let pred = |t: &TouchRun| if upper { t.touches_pin() } else { !t.quiet() };
    let flags: Vec<bool> = runs.iter().map(pred).collect();
    let changes = flags.windows(2).filter(|w| w[0] != w[1]).count();
    let n = grid.len();
    // The grid index of the first point past the boundary: after the last touching
    // point (upper), at the first point that is not quiet (lower); 0 or n: clipped.
    let e = if upper {
        flags.iter().rposition(|&f| f).map_or(0, |i| i + 1)
    } else {
        flags.iter().position(|&f| f).unwrap_or(n)
    };
    let clipped = match e {
        0 => Some((Bracket::BelowRange, grid[0], (f64::NAN, grid[0]))),
        e if e == n => Some((Bracket::AboveRange, grid[n - 1], (grid[n - 1], f64::NAN))),
        _ => None,
    };
    if let Some((status, value, bracket)) = clipped {
        return Threshold {
            value,
            bracket,
            status,
            changes,
            runs,
        };
    }
    let (a, b) = (grid[e - 1], grid[e]);
    let mut runs = runs;
    let midpoint = if upper {
        Midpoint::Geometric
    } else {
        Midpoint::Arithmetic
    };
    // Upper: a touches, b does not. Lower: a quiet, b not (the predicate is "not quiet").
    let ends = bisect(
        (a, ()),
        (b, ()),
        midpoint,
        |k, _, _| k >= o.bisections,
        |m| {
            let t = run_at(m);
            let failed = t.outcome == Outcome::Failed;
            let f = pred(&t);
            runs.push(t);
            if failed {
                Err(())
            } else {
                Ok((f == upper, ()))
            }
        },
    );
    let ((a, ()), (b, ())) = match ends {
        Ok(ends) => ends,
        Err(()) => return fail(runs),
    };
    Threshold {
        value: 0.5 * (a + b),
        bracket: (a, b),
        status: Bracket::Found,
        changes,
        runs,
    }
}

fn upper_grid(o: &ThresholdOptions) -> Vec<f64> {
    let (lo, hi) = o.upper_range;
    let n = o.upper_points.max(2);
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

fn lower_grid(o: &ThresholdOptions) -> Vec<f64> {
    crate::linspace(o.lower_range, o.lower_points.max(2))
}

/// The upper threshold of `p` (its torque ratio is ignored).
pub fn upper_threshold(
    p: &Params,
    method: Method,
    settings: &Settings,
    o: &ThresholdOptions,
) -> Threshold {
    scan_and_bisect(p, method, settings, o, upper_grid(o), true)
}

/// The lower threshold of `p` (its torque ratio is ignored).
pub fn lower_threshold(
    p: &Params,
    method: Method,
    settings: &Settings,
    o: &ThresholdOptions,
) -> Threshold {
    scan_and_bisect(p, method, settings, o, lower_grid(o), false)
}

/// A free parameter of the fit and its bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeParam {
    /// Parameter key (MODEL.md §4).
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Whether the optimiser works on `ln(value)`.
    pub log: bool,
}

impl FreeParam {
    /// Why `v` is not a value of this parameter, with its squared distance outside the
    /// range in the search coordinate, as a fraction of the range's width (`1` for a
    /// non-finite value); `None` for a value inside `[lo, hi]`. A search's penalty for a
    /// candidate outside its ranges grows with the sum of these distances.
    pub fn outside(&self, v: f64) -> Option<(String, f64)> {
        if !v.is_finite() {
            return Some((format!("{} = {v} is not finite", self.key), 1.0));
        }
        if v >= self.lo && v <= self.hi {
            return None;
        }
        let reason = format!("{} = {v} outside [{}, {}]", self.key, self.lo, self.hi);
        let (a, b, x) = (
            self.to_x(self.lo),
            self.to_x(self.hi),
            self.to_x(v.max(self.lo * 1e-300)),
        );
        let d = if v < self.lo { a - x } else { x - b } / (b - a).max(1e-300);
        Some((reason, if d.is_finite() { d * d } else { 1.0 }))
    }

    /// The default bounds of a key (`kappa`, `cq_hat`, `kp`, `mu`; see `paper/calibration.md`).
    pub fn default_for(key: &str) -> Result<FreeParam> {
        let (lo, hi, log) = match key {
            "kappa" => (0.01, 0.1, true),
            "cq_hat" => (0.5, 6.0, true),
            "kp" => (200.0, 5000.0, true),
            "mu" => (0.0, 0.3, false),
            "zeta" => (0.002, 0.05, true),
            other => anyhow::bail!(
                "cannot calibrate {other:?}: free parameters are kappa, cq_hat, kp, mu, zeta"
            ),
        };
        Ok(FreeParam {
            key: key.into(),
            lo,
            hi,
            log,
        })
    }
    /// The search coordinate of the value `v`: `ln v` for a logarithmic range.
    pub(crate) fn to_x(&self, v: f64) -> f64 {
        if self.log { v.ln() } else { v }
    }
    /// The value at the search coordinate `x`.
    pub(crate) fn value_of(&self, x: f64) -> f64 {
        if self.log { x.exp() } else { x }
    }
}

/// Phase of the calibration an evaluation belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The landscape grid over `kappa` x `cq_hat`.
    Landscape = 0,
    /// The Nelder-Mead search.
    Search = 1,
    /// The sensitivity study around the best point.
    Sensitivity = 2,
}

/// One evaluation of the objective.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Phase.
    pub phase: Phase,
    /// Values of the free parameters (natural units), in [`Calibration::free`] order.
    pub values: Vec<f64>,
    /// The full parameter set's `kappa`, `cq_hat`, `zeta`, `kp`, `mu`.
    pub model: [f64; 5],
    /// Upper threshold (NaN if not evaluated).
    pub upper: f64,
    /// Lower threshold (NaN if not evaluated).
    pub lower: f64,
    /// Bracket status of the upper and lower thresholds ([`Bracket`] codes).
    pub status: [i64; 2],
    /// Changes of the predicate along the upper and lower scans.
    pub changes: [i64; 2],
    /// Objective value.
    pub objective: f64,
    /// Whether this evaluation was penalised.
    pub penalised: bool,
    /// Why it was penalised or flagged (empty if nothing to say).
    pub reason: String,
    /// Runs made.
    pub runs: usize,
}

/// The objective of two thresholds: the sum of squared log ratios to the targets.
pub fn objective(upper: f64, lower: f64) -> f64 {
    (upper / TARGET_UPPER).ln().powi(2) + (lower / TARGET_LOWER).ln().powi(2)
}

/// The calibration problem: base parameters, free parameters, how thresholds are found.
pub struct Calibration {
    /// Parameters the free ones are set into.
    pub base: Params,
    /// Free parameters.
    pub free: Vec<FreeParam>,
    /// Runge-Kutta pair.
    pub method: Method,
    /// Integrator settings.
    pub settings: Settings,
    /// Threshold scans.
    pub options: ThresholdOptions,
    log: Mutex<Vec<Evaluation>>,
    phase: Mutex<Phase>,
}

fn model_of(p: &Params) -> [f64; 5] {
    [p.kappa, p.cq_hat, p.zeta, p.kp, p.mu]
}

impl Calibration {
    /// A calibration of `free` starting from `base`.
    pub fn new(
        base: Params,
        free: Vec<FreeParam>,
        method: Method,
        settings: Settings,
        options: ThresholdOptions,
    ) -> Self {
        Calibration {
            base,
            free,
            method,
            settings,
            options,
            log: Mutex::new(Vec::new()),
            phase: Mutex::new(Phase::Search),
        }
    }

    /// Set the phase recorded with the next evaluations.
    pub fn set_phase(&self, phase: Phase) {
        if let Ok(mut p) = self.phase.lock() {
            *p = phase;
        }
    }

    /// Append an evaluation made elsewhere (e.g. by a derived calibration) to the log.
    pub fn record(&self, e: Evaluation) {
        if let Ok(mut l) = self.log.lock() {
            l.push(e);
        }
    }

    /// Every evaluation so far, in order.
    pub fn evaluations(&self) -> Vec<Evaluation> {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// The parameter set of natural values `values` (free order); errors name the problem.
    pub fn params_of(&self, values: &[f64]) -> Result<Params> {
        anyhow::ensure!(
            values.len() == self.free.len(),
            "{} values for {} free parameters",
            values.len(),
            self.free.len()
        );
        let mut p = self.base.clone();
        for (f, &v) in self.free.iter().zip(values) {
            p.set(&f.key, model::params::Value::Number(v))?;
        }
        p.validate()?;
        Ok(p)
    }

    /// Natural values of optimiser coordinates.
    pub fn values_of(&self, x: &[f64]) -> Vec<f64> {
        self.free
            .iter()
            .zip(x)
            .map(|(f, &x)| f.value_of(x))
            .collect()
    }

    /// Optimiser coordinates of natural values.
    pub fn coords_of(&self, values: &[f64]) -> Vec<f64> {
        self.free
            .iter()
            .zip(values)
            .map(|(f, &v)| f.to_x(v))
            .collect()
    }

    /// Evaluate the objective at natural values `values` (logged; never fails).
    pub fn evaluate(&self, values: &[f64]) -> Evaluation {
        let phase = self.phase.lock().map(|p| *p).unwrap_or(Phase::Search);
        let e = self.evaluate_unlogged(values, phase);
        self.log_all(std::slice::from_ref(&e));
        e
    }

    /// Evaluate many points in parallel; logged in input order.
    pub fn evaluate_many(&self, points: &[Vec<f64>], phase: Phase) -> Vec<Evaluation> {
        self.evaluate_reporting(points, phase, &())
    }

    /// [`Calibration::evaluate_many`], one `advance` of `progress` per point.
    fn evaluate_reporting(
        &self,
        points: &[Vec<f64>],
        phase: Phase,
        progress: &dyn Progress,
    ) -> Vec<Evaluation> {
        let out: Vec<Evaluation> = points
            .par_iter()
            .map(|v| {
                let e = self.evaluate_unlogged(v, phase);
                progress.advance();
                e
            })
            .collect();
        self.log_all(&out);
        out
    }

    /// Append to the log, naming the penalised candidates on standard error.
    fn log_all(&self, evals: &[Evaluation]) {
        if let Ok(mut l) = self.log.lock() {
            l.extend(evals.iter().cloned());
        }
        for e in evals.iter().filter(|e| e.penalised) {
            eprintln!(
                "calibrate: penalised candidate {:?}: {}",
                e.values, e.reason
            );
        }
    }

    fn evaluate_unlogged(&self, values: &[f64], phase: Phase) -> Evaluation {
        let mut e = Evaluation {
            phase,
            values: values.to_vec(),
            model: [f64::NAN; 5],
            upper: f64::NAN,
            lower: f64::NAN,
            status: [Bracket::Failed as i64; 2],
            changes: [0; 2],
            objective: PENALTY,
            penalised: true,
            reason: String::new(),
            runs: 0,
        };
        // Bounds and finiteness first.
        let mut dist = 0.0;
        let mut why = Vec::new();
        for (f, &v) in self.free.iter().zip(values) {
            if let Some((reason, d2)) = f.outside(v) {
                why.push(reason);
                dist += d2;
            }
        }
        if !why.is_empty() {
            e.objective = PENALTY + dist;
            e.reason = why.join("; ");
            return e;
        }
        let p = match self.params_of(values) {
            Ok(p) => p,
            Err(err) => {
                e.reason = format!("rejected by the model: {err:#}");
                return e;
            }
        };
        e.model = model_of(&p);
        let (up, lo) = rayon::join(
            || upper_threshold(&p, self.method, &self.settings, &self.options),
            || lower_threshold(&p, self.method, &self.settings, &self.options),
        );
        e.runs = up.runs.len() + lo.runs.len();
        e.upper = up.value;
        e.lower = lo.value;
        e.status = [up.status as i64, lo.status as i64];
        e.changes = [up.changes as i64, lo.changes as i64];
        let mut notes = Vec::new();
        for (name, t) in [("upper", &up), ("lower", &lo)] {
            if t.status == Bracket::Failed {
                let err = t
                    .runs
                    .iter()
                    .find_map(|r| r.error.as_ref().map(|m| format!("r = {}: {m}", r.r)))
                    .unwrap_or_default();
                notes.push(format!("{name} threshold: a run failed ({err})"));
            } else if t.status != Bracket::Found {
                notes.push(format!(
                    "{name} threshold outside the scan range, clipped to {}",
                    t.value
                ));
            }
            if t.changes > 1 {
                notes.push(format!("{name} scan not monotone ({} changes)", t.changes));
            }
            let limits = t
                .runs
                .iter()
                .filter(|r| r.outcome == Outcome::Limit)
                .count();
            if limits > 0 {
                notes.push(format!("{name}: {limits} runs hit the time limit"));
            }
        }
        e.reason = notes.join("; ");
        if up.status == Bracket::Failed || lo.status == Bracket::Failed {
            e.objective = PENALTY;
            return e;
        }
        e.objective = objective(up.value, lo.value);
        e.penalised = false;
        e
    }
}

impl CostFunction for &Calibration {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Self::Param) -> Result<f64, argmin::core::Error> {
        let v = self.values_of(x);
        Ok(self.evaluate(&v).objective)
    }
}

/// The initial simplex: the start point and one vertex per coordinate, displaced by
/// `step` (coordinate units) times a seed-dependent factor in `[0.75, 1.25]`, with a
/// seed-dependent sign.
pub fn initial_simplex(start: &[f64], step: f64, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = poincare::rng::SplitMix64::new(seed);
    let mut out = vec![start.to_vec()];
    for i in 0..start.len() {
        let mut v = start.to_vec();
        let f = 0.75 + 0.5 * rng.next_f64();
        let s = if rng.next_f64() < 0.5 { -1.0 } else { 1.0 };
        v[i] += s * f * step;
        out.push(v);
    }
    out
}

/// Result of the Nelder-Mead search.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult {
    /// Best natural values found.
    pub best: Vec<f64>,
    /// Objective there.
    pub objective: f64,
    /// Iterations made.
    pub iterations: u64,
    /// Why the search stopped.
    pub termination: String,
}

/// Minimise with Nelder-Mead from `start` (natural values).
pub fn search(
    cal: &Calibration,
    start: &[f64],
    step: f64,
    seed: u64,
    max_iters: u64,
    sd_tol: f64,
) -> Result<SearchResult> {
    cal.set_phase(Phase::Search);
    let x0 = cal.coords_of(start);
    let simplex = initial_simplex(&x0, step, seed);
    let solver = NelderMead::new(simplex).with_sd_tolerance(sd_tol)?;
    let res = Executor::new(cal, solver)
        .configure(|s| s.max_iters(max_iters))
        .run()?;
    let state = res.state();
    let best_x = state
        .get_best_param()
        .cloned()
        .ok_or_else(|| anyhow::anyhow!("Nelder-Mead returned no best point"))?;
    Ok(SearchResult {
        best: cal.values_of(&best_x),
        objective: state.get_best_cost(),
        iterations: state.get_iter(),
        termination: format!("{:?}", state.get_termination_status()),
    })
}

/// The sizes of the three phases of [`Calibration::run`] and the search's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Landscape points per axis (`kappa` x `cq_hat`, log spaced over the bounds); 0 (or
    /// either key not free) skips the landscape.
    pub landscape: usize,
    /// Initial simplex size in optimiser coordinates ([`initial_simplex`]).
    pub step: f64,
    /// Seed of the initial simplex.
    pub seed: u64,
    /// Nelder-Mead iterations.
    pub max_iters: u64,
    /// Nelder-Mead stop: standard deviation of the simplex costs.
    pub sd_tol: f64,
    /// Whether to run the sensitivity study.
    pub sensitivity: bool,
}

/// The parameters the sensitivity study moves, in the order of its rows (and of
/// [`Evaluation::model`]'s columns).
pub const SENSITIVITY_KEYS: [&str; 5] = ["kappa", "cq_hat", "zeta", "kp", "mu"];

/// The factors the sensitivity study applies to each of [`SENSITIVITY_KEYS`].
pub const SENSITIVITY_FACTORS: [f64; 2] = [0.9, 1.1];

/// One row of the sensitivity study: one parameter moved by one factor.
#[derive(Clone, Debug, PartialEq)]
pub struct SensitivityRow {
    /// The parameter moved.
    pub key: String,
    /// The factor applied to it.
    pub factor: f64,
    /// The evaluation of the moved set (values in [`SENSITIVITY_KEYS`] order).
    pub evaluation: Evaluation,
}

/// What [`Calibration::run`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct CalibrationResult {
    /// The landscape evaluations, `kappa` major (empty if skipped).
    pub landscape: Vec<Evaluation>,
    /// The landscape's `kappa` and `cq_hat` axes (empty if skipped).
    pub axes: (Vec<f64>, Vec<f64>),
    /// The Nelder-Mead search.
    pub search: SearchResult,
    /// The best successful evaluation of the search.
    pub best: Evaluation,
    /// The parameter set of [`CalibrationResult::best`].
    pub best_params: Params,
    /// The sensitivity rows (empty if skipped).
    pub sensitivity: Vec<SensitivityRow>,
    /// Every evaluation, in order (landscape, search, sensitivity).
    pub evaluations: Vec<Evaluation>,
}

/// `n >= 2` log-spaced values over `[lo, hi]`, with exact ends.
fn log_axis(f: &FreeParam, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let s = i as f64 / (n - 1) as f64;
            // exp(ln(x)) may round just outside the bounds: clamp into them.
            let v = (f.lo.ln() + (f.hi.ln() - f.lo.ln()) * s).exp();
            v.clamp(f.lo, f.hi)
        })
        .collect()
}

impl Calibration {
    /// The landscape over `kappa` x `cq_hat` (the other free parameters at `start`):
    /// its axes and evaluations, or nothing when skipped.
    fn landscape(
        &self,
        start: &[f64],
        n: usize,
        progress: &dyn Progress,
    ) -> ((Vec<f64>, Vec<f64>), Vec<Evaluation>) {
        let index = |key: &str| self.free.iter().position(|f| f.key == key);
        let (Some(ik), Some(ic)) = (index("kappa"), index("cq_hat")) else {
            return Default::default();
        };
        if n < 2 {
            return Default::default();
        }
        let (ka, ca) = (log_axis(&self.free[ik], n), log_axis(&self.free[ic], n));
        let mut points = Vec::new();
        for &k in &ka {
            for &c in &ca {
                let mut v = start.to_vec();
                v[ik] = k;
                v[ic] = c;
                points.push(v);
            }
        }
        progress.note(&format!("calibrate: landscape of {} points", points.len()));
        progress.start("landscape", points.len(), 0);
        let evals = self.evaluate_reporting(&points, Phase::Landscape, progress);
        progress.finish();
        ((ka, ca), evals)
    }

    /// The sensitivity study around `best`: each of [`SENSITIVITY_KEYS`] times each of
    /// [`SENSITIVITY_FACTORS`]; also logged here with this fit's free-parameter columns.
    fn sensitivity(&self, best: &Params, progress: &dyn Progress) -> Vec<SensitivityRow> {
        let free = SENSITIVITY_KEYS
            .iter()
            .map(|k| FreeParam {
                key: (*k).into(),
                lo: 0.0,
                hi: f64::INFINITY,
                log: false,
            })
            .collect();
        let sens = Calibration::new(
            best.clone(),
            free,
            self.method,
            self.settings.clone(),
            self.options,
        );
        let base: Vec<f64> = SENSITIVITY_KEYS
            .iter()
            .map(|k| best.get(k).unwrap_or(f64::NAN))
            .collect();
        let mut points = Vec::new();
        let mut labels = Vec::new();
        for (i, k) in SENSITIVITY_KEYS.iter().enumerate() {
            for f in SENSITIVITY_FACTORS {
                let mut v = base.clone();
                v[i] *= f;
                points.push(v);
                labels.push(((*k).to_string(), f));
            }
        }
        progress.note(&format!("calibrate: sensitivity, {} points", points.len()));
        progress.start("sensitivity", points.len(), 0);
        let evals = sens.evaluate_reporting(&points, Phase::Sensitivity, progress);
        progress.finish();
        let mut rows = Vec::new();
        for ((key, factor), e) in labels.into_iter().zip(evals) {
            let mut logged = e.clone();
            logged.values = self
                .free
                .iter()
                .map(
                    |fp| match SENSITIVITY_KEYS.iter().position(|k| *k == fp.key) {
                        Some(j) => e.model[j],
                        None => f64::NAN,
                    },
                )
                .collect();
            self.record(logged);
            rows.push(SensitivityRow {
                key,
                factor,
                evaluation: e,
            });
        }
        rows
    }

    /// The whole calibration: the landscape, then Nelder-Mead from the best of the start
    /// point (the base parameters' values) and the landscape, then the sensitivity
    /// study around the best point of the search. Notes and the progress of the
    /// landscape and the sensitivity go to `progress`.
    pub fn run(&self, plan: &Plan, progress: &dyn Progress) -> Result<CalibrationResult> {
        let start: Vec<f64> = self
            .free
            .iter()
            .map(|f| self.base.get(&f.key).unwrap_or(f64::NAN))
            .collect();
        let (axes, landscape) = self.landscape(&start, plan.landscape, progress);
        let from = landscape
            .iter()
            .filter(|e| !e.penalised)
            .min_by(|a, b| a.objective.total_cmp(&b.objective))
            .map_or(start, |b| b.values.clone());
        progress.note(&format!("calibrate: Nelder-Mead from {from:?}"));
        let search = search(
            self,
            &from,
            plan.step,
            plan.seed,
            plan.max_iters,
            plan.sd_tol,
        )?;
        let best = self
            .evaluations()
            .into_iter()
            .filter(|e| e.phase == Phase::Search && !e.penalised)
            .min_by(|a, b| a.objective.total_cmp(&b.objective))
            .ok_or_else(|| anyhow::anyhow!("no successful evaluation in the search"))?;
        let best_params = self.params_of(&best.values)?;
        let sensitivity = if plan.sensitivity {
            self.sensitivity(&best_params, progress)
        } else {
            Vec::new()
        };
        Ok(CalibrationResult {
            landscape,
            axes,
            search,
            best,
            best_params,
            sensitivity,
            evaluations: self.evaluations(),
        })
    }

    /// The free parameters and their bounds, `key in [lo, hi]`, joined by `sep`.
    pub fn bounds(&self, sep: &str) -> String {
        self.free
            .iter()
            .map(|f| format!("{} in [{}, {}]", f.key, f.lo, f.hi))
            .collect::<Vec<_>>()
            .join(sep)
    }

    /// The calibrated parameter file: a header of comments on the fit (targets, results,
    /// free parameters, scans) and every key of `r.best_params`, the fitted ones marked
    /// `# fitted` and the keys of `overrides` (`key=value`, as given on the command line)
    /// `# set (--set)`. `quick` and `seed` name how the study was run. Fails if the text
    /// does not read back to `r.best_params`.
    pub fn params_toml(
        &self,
        r: &CalibrationResult,
        seed: u64,
        quick: bool,
        overrides: &[String],
    ) -> Result<String> {
        let (best, o) = (&r.best, &self.options);
        let set_keys: Vec<&str> = overrides
            .iter()
            .filter_map(|kv| kv.split_once('=').map(|(k, _)| k.trim()))
            .collect();
        let status = |s: i64| {
            if s == Bracket::Found as i64 {
                "bracketed and bisected"
            } else {
                "NOT bracketed: clipped to the scan range"
            }
        };
        let mut s = format!(
            "# Calibrated parameters (study `calibrate`{}, seed {seed}); baseline.toml kept for comparison.\n",
            if quick { ", --quick" } else { "" }
        );
        s.push_str(
            "# Fit targets (paper, Sec. 3; MODEL.md §4), each a threshold found on runs from rest:\n",
        );
        for (name, value, target, st) in [
            ("upper", best.upper, TARGET_UPPER, best.status[0]),
            ("lower", best.lower, TARGET_LOWER, best.status[1]),
        ] {
            s.push_str(&format!(
                "#   {name} threshold {value:.4} (target {target}, {:+.2} %), {}\n",
                100.0 * (value / target - 1.0),
                status(st)
            ));
        }
        s.push_str(&format!(
            "#   objective ln(up/27.5)^2 + ln(lo/1.5)^2 = {:.3e}; Nelder-Mead {} iterations ({})\n",
            best.objective, r.search.iterations, r.search.termination
        ));
        s.push_str(&format!("#   free: {}\n", self.bounds(", ")));
        s.push_str(&format!(
            "#   scans: {}; rtol {:?}\n",
            o.scans(),
            self.settings.rtol
        ));
        s.push_str("# Every evaluation: data/out/calibrate.h5. Method and sensitivity: paper/calibration.md.\n");
        if set_keys.is_empty() {
            s.push_str(
                "# Values not listed in `free` are those of the start file (baseline.toml).\n\n",
            );
        } else {
            s.push_str(&format!(
                "# Values not listed in `free` are those of the start file (baseline.toml), except\n\
                 # those set on the command line ({}).\n\n",
                overrides.join(", ")
            ));
        }
        s.push_str(&model::params_toml::annotated(&r.best_params, |k| {
            if self.free.iter().any(|f| f.key == k) {
                "  # fitted"
            } else if set_keys.contains(&k) {
                "  # set (--set)"
            } else {
                ""
            }
        }));
        let back = Params::from_toml_str(&s, "calibrated.toml")?;
        anyhow::ensure!(
            back == r.best_params,
            "calibrated.toml does not read back to the fitted parameters"
        );
        Ok(s)
    }
}

impl CalibrationResult {
    /// The best point in words: `best kappa = 0.034757, cq_hat = 1.952956: upper 27.7796
    /// (+1.02 %), lower 1.4797 (-1.35 %), objective 2.882e-4` (free parameters of `cal`).
    pub fn best_summary(&self, cal: &Calibration) -> String {
        let b = &self.best;
        let values: Vec<String> = (cal.free.iter().zip(&b.values))
            .map(|(f, x)| format!("{} = {x:.6}", f.key))
            .collect();
        format!(
            "best {}: upper {:.4} ({:+.2} %), lower {:.4} ({:+.2} %), objective {:.3e}",
            values.join(", "),
            b.upper,
            100.0 * (b.upper / TARGET_UPPER - 1.0),
            b.lower,
            100.0 * (b.lower / TARGET_LOWER - 1.0),
            b.objective,
        )
    }
}

impl std::fmt::Display for SensitivityRow {
    /// `kappa x 0.9: upper 31.6210, lower 1.4797` and the reason, if any, in brackets.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let e = &self.evaluation;
        write!(
            f,
            "{} x {}: upper {:.4}, lower {:.4}",
            self.key, self.factor, e.upper, e.lower
        )?;
        if !e.reason.is_empty() {
            write!(f, " ({})", e.reason)?;
        }
        Ok(())
    }
}

impl ThresholdOptions {
    /// The scans in words: `upper 6 pts on [8, 80], lower 6 pts on [0.5, 6], 5 bisections`.
    pub fn scans(&self) -> String {
        self.scans_in(["", "pts", "", ""])
    }

    /// The threshold method in words (the `threshold_method` attribute of the study).
    pub fn method(&self) -> String {
        let words = [": geometric scan", "points", ": linear scan", "then "];
        format!("{}; runs: {:?}", self.scans_in(words), self.touch)
    }

    /// The scans, with `[upper kind, unit, lower kind, bisection prefix]`.
    fn scans_in(&self, [up, unit, low, then]: [&str; 4]) -> String {
        let (u, l) = (self.upper_range, self.lower_range);
        format!(
            "upper{up} {} {unit} on [{}, {}], lower{low} {} {unit} on [{}, {}], {then}{} bisections",
            self.upper_points, u.0, u.1, self.lower_points, l.0, l.1, self.bisections,
        )
    }
}
