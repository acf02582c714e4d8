//! The calibration against the claims: the free parameters that make the most claims
//! hold.
//!
//! ```text
//!     J(x) = sum_c w_c [ clamp(-m_c(x), 0, 3) + 0.01 (1 - m_c(x))^2 [c a threshold] ]
//!     w_c = 4 (required) or 1,   m_c the margin of claim c's check (checks.rs)
//! ```
//!
//! The first term counts each failing claim by how far it fails (a failing orbit type
//! counts 1, a threshold up to three tolerances); the second pulls a threshold to its
//! target inside its tolerance. `J` is piecewise constant in the orbit types, so:
//!
//! 1. **Global stage.** The start set (index 0) and `global - 1` points of a Halton
//!    sequence over the box (bases 2, 3, 5, 7, 11, 13, ..., shifted modulo 1 by a
//!    seeded random vector), in log coordinates where a range is logarithmic; evaluated in
//!    parallel in batches, each batch journaled in index order. When `kappa` and
//!    `cq_hat` are free and both threshold claims are fitted, each global point takes
//!    them from the start set and **completes** them to the thresholds before its claims
//!    are checked: three steps of the scaling laws of the thresholds
//!    (`r_up ~ kappa^-1.2`, `r_lo ~ cq_hat`; `paper/calibration.md`),
//!
//!    ```text
//!        kappa <- kappa (r_up / 27.5)^(1/1.2),    cq_hat <- cq_hat (1.5 / r_lo),
//!    ```
//!
//!    clamped to their ranges, so that the global stage explores the other parameters
//!    on sets that meet the thresholds (the shaft damping moves the upper threshold:
//!    `zeta` 0.05 to 0.08 takes it from 27.5 to 22.7).
//! 2. **Local stage.** Nelder-Mead (argmin) from each of the `starts` best distinct global
//!    points, the initial simplex of [`crate::calibrate::initial_simplex`]; one evaluation
//!    at a time, each journaled under the next index.
//!
//! Every evaluation is a record of a [`sweep`] journal next to the output, so a killed
//! calibration resumes: the global points already there are not run again, and the
//! Nelder-Mead runs replay their journaled evaluations (the same point at the same
//! index, checked bit for bit) before computing new ones. The sequence of evaluations
//! depends only on the seed and the thread count (the batch size is four per thread);
//! the CPU-time budget decides only where it stops: it is checked between batches and
//! between Nelder-Mead evaluations, and a stop by the budget is reported as such.
//!
//! **Conflicts.** Two claims conflict on the evaluated sets when each holds for some set
//! and no set makes both hold.

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result, bail, ensure};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use model::Params;
use model::params::Value;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sweep::journal::{Header, Journal};
use sweep::{Progress, Record};

use super::file::Check;
use super::{ClaimSet, ClaimSettings, Finding};
use crate::calibrate::FreeParam;

/// A free parameter and its range: the calibration's [`FreeParam`] (key, ends, whether
/// the search works on its logarithm), with the ranges of this fit.
pub type Range = FreeParam;

/// The keys the fit may free.
pub const FREE_KEYS: [&str; 6] = ["kappa", "cq_hat", "zeta", "mu", "kp", "lp"];

impl Range {
    /// The default range of `key` (see `paper/calibration.md`, "Against the claims"):
    /// `kappa` [0.01, 0.1], `cq_hat` [0.5, 6] (as `calibrate`), `zeta` [0.005, 0.1], `mu`
    /// [0.02, 0.4], `kp` [200, 5000], `lp` [1.3, 1.8].
    pub fn for_claims(key: &str) -> Result<Range> {
        let (lo, hi, log) = match key {
            "kappa" => (0.01, 0.1, true),
            "cq_hat" => (0.5, 6.0, true),
            "zeta" => (0.005, 0.1, true),
            "mu" => (0.02, 0.4, false),
            "kp" => (200.0, 5000.0, true),
            "lp" => (1.3, 1.8, false),
            other => bail!(
                "cannot fit {other:?}: the free parameters are {}",
                FREE_KEYS.join(", ")
            ),
        };
        Ok(Range {
            key: key.into(),
            lo,
            hi,
            log,
        })
    }

    /// A range `lo:hi` given for `key`, checked: finite, `lo < hi`, positive for a
    /// logarithmic range, and accepted by the model at both ends.
    pub fn checked(key: &str, lo: f64, hi: f64, log: bool, start: &Params) -> Result<Range> {
        ensure!(
            lo.is_finite() && hi.is_finite() && lo < hi,
            "--range {key}={lo}:{hi}: need finite ends with lo < hi"
        );
        ensure!(
            !log || lo > 0.0,
            "--range {key}={lo}:{hi}: {key} is searched in log coordinates, so the range must be positive"
        );
        for v in [lo, hi] {
            let mut p = start.clone();
            p.set(key, Value::Number(v))
                .and_then(|()| p.validate())
                .with_context(|| format!("--range {key}={lo}:{hi}: {key} = {v} is refused"))?;
        }
        Ok(Range {
            key: key.into(),
            lo,
            hi,
            log,
        })
    }

    /// The value at the fraction `s` in `[0, 1]` of the range (in its coordinates).
    fn at(&self, s: f64) -> f64 {
        let (a, b) = (self.to_x(self.lo), self.to_x(self.hi));
        self.value_of(a + s * (b - a)).clamp(self.lo, self.hi)
    }
}

/// The sizes of the two stages and the budget.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Points of the global stage, the start set included (>= 1).
    pub global: usize,
    /// Nelder-Mead runs, from the best distinct global points.
    pub starts: usize,
    /// Iterations of each Nelder-Mead run.
    pub local_iters: u64,
    /// Initial simplex size (coordinates: log where the range is).
    pub step: f64,
    /// Seed of the Halton shift and the simplices.
    pub seed: u64,
    /// CPU seconds (all threads) after which the calibration stops.
    pub budget_cpu: f64,
}

impl Plan {
    /// Check the plan's values.
    pub fn validate(&self) -> Result<()> {
        ensure!(
            self.global >= 1,
            "--global must be at least 1, got {}",
            self.global
        );
        ensure!(
            self.step.is_finite() && self.step > 0.0,
            "--step must be a positive number, got {}",
            self.step
        );
        ensure!(
            self.budget_cpu.is_finite() && self.budget_cpu > 0.0,
            "--budget must be a positive number of CPU seconds, got {}",
            self.budget_cpu
        );
        Ok(())
    }
}

/// Stage of an evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stage {
    /// The global stage.
    Global = 0,
    /// A Nelder-Mead run.
    Local = 1,
}

/// One evaluation: also the journal's record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Stage.
    pub stage: Stage,
    /// Nelder-Mead run (0 in the global stage).
    pub start: usize,
    /// Free values (natural units, in the order of the ranges).
    pub values: Vec<f64>,
    /// Margin of each fitted claim (NaN if not evaluated).
    pub margins: Vec<f64>,
    /// What each check found.
    pub ours: Vec<String>,
    /// Objective `J`.
    pub objective: f64,
    /// Required claims that hold.
    pub required_holding: usize,
    /// Claims that hold.
    pub holding: usize,
    /// Why the set was rejected (empty if it was not).
    pub rejected: String,
    /// CPU seconds of the evaluation (process CPU time, all threads, over its batch
    /// divided evenly in the global stage).
    pub cpu_seconds: f64,
}

impl Record for Evaluation {
    const NAME: &'static str = "claims.Evaluation";
    const SCHEMA: u32 = 1;
}

/// Objective of a rejected set.
pub const REJECTED: f64 = 1e3;

/// The calibration problem.
pub struct ClaimsFit {
    /// The claims.
    pub set: ClaimSet,
    /// The fitted claims (indices into `set.claims`): those with `fit = true`.
    pub fitted: Vec<usize>,
    /// The start set; every value not free stays as here.
    pub base: Params,
    /// The free parameters.
    pub ranges: Vec<Range>,
    /// How the runs are made.
    pub settings: ClaimSettings,
    /// Where the global stage completes `kappa` and `cq_hat` to the thresholds: their
    /// indices in `ranges` and the thresholds' targets (upper, lower); `None` when they
    /// are not both free or the threshold claims are not both fitted.
    pub completion: Option<Completion>,
}

/// The completion of `kappa` and `cq_hat` to the two thresholds (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Completion {
    /// Index of `kappa` in the ranges.
    pub kappa: usize,
    /// Index of `cq_hat` in the ranges.
    pub cq_hat: usize,
    /// The upper threshold's target.
    pub upper: f64,
    /// The lower threshold's target.
    pub lower: f64,
}

/// Steps of the completion.
pub const COMPLETION_STEPS: usize = 3;

/// The process's CPU time (user + system, all threads) in seconds, from
/// `/proc/self/stat` (clock ticks of 1/100 s); `None` where that file does not exist.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) may hold spaces: count fields after its ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// A clock of CPU seconds since a start (wall seconds times the threads where the
/// process's CPU time cannot be read).
struct CpuClock {
    cpu0: Option<f64>,
    wall0: std::time::Instant,
}

impl CpuClock {
    fn start() -> CpuClock {
        CpuClock {
            cpu0: process_cpu_seconds(),
            wall0: std::time::Instant::now(),
        }
    }
    fn seconds(&self) -> f64 {
        match (self.cpu0, process_cpu_seconds()) {
            (Some(a), Some(b)) => b - a,
            _ => self.wall0.elapsed().as_secs_f64() * rayon::current_num_threads() as f64,
        }
    }
}

/// The first `d` primes (the Halton bases).
fn primes(d: usize) -> Vec<u64> {
    let mut out = Vec::new();
    let mut k = 2u64;
    while out.len() < d {
        if (2..k)
            .take_while(|q| q * q <= k)
            .all(|q| !k.is_multiple_of(q))
        {
            out.push(k);
        }
        k += 1;
    }
    out
}

/// The radical inverse of `i` in base `b`: Halton's coordinate.
fn radical_inverse(mut i: u64, b: u64) -> f64 {
    let (mut f, mut out) = (1.0, 0.0);
    while i > 0 {
        f /= b as f64;
        out += f * (i % b) as f64;
        i /= b;
    }
    out
}

/// What [`ClaimsFit::run`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct FitResult {
    /// Every evaluation, in index order.
    pub evaluations: Vec<Evaluation>,
    /// Indices of the best distinct sets, best first (at most five).
    pub best: Vec<usize>,
    /// Pairs of fitted claims (identifiers) that conflict on the evaluated sets.
    pub conflicts: Vec<(String, String)>,
    /// Whether the budget stopped the calibration.
    pub stopped_by_budget: bool,
    /// Nelder-Mead iterations and termination of each local run.
    pub local_runs: Vec<(u64, String)>,
    /// CPU seconds used by this process (resumed evaluations not counted).
    pub cpu_seconds: f64,
    /// Evaluations computed by this run (the others were read from the journal).
    pub computed: usize,
}

struct Ledger<'a> {
    journal: Journal,
    done: Vec<Option<Evaluation>>,
    fit: &'a ClaimsFit,
}

impl ClaimsFit {
    /// The problem: the claims of `set` marked `fit`, from `base`, over `ranges`.
    pub fn new(
        set: ClaimSet,
        base: Params,
        ranges: Vec<Range>,
        settings: ClaimSettings,
    ) -> Result<Self> {
        let fitted: Vec<usize> = (0..set.claims.len())
            .filter(|&i| set.claims[i].fit)
            .collect();
        ensure!(!fitted.is_empty(), "no claim has fit = true");
        ensure!(!ranges.is_empty(), "no free parameter");
        for (i, r) in ranges.iter().enumerate() {
            ensure!(
                !ranges[..i].iter().any(|q| q.key == r.key),
                "{} is free twice",
                r.key
            );
        }
        let at = |key: &str| ranges.iter().position(|r| r.key == key);
        let target = |upper: bool| {
            fitted
                .iter()
                .find_map(|&i| match (&set.claims[i].check, upper) {
                    (Check::UpperThreshold { target, .. }, true) => Some(*target),
                    (Check::LowerThreshold { target, .. }, false) => Some(*target),
                    _ => None,
                })
        };
        let completion = match (at("kappa"), at("cq_hat"), target(true), target(false)) {
            (Some(kappa), Some(cq_hat), Some(upper), Some(lower)) => Some(Completion {
                kappa,
                cq_hat,
                upper,
                lower,
            }),
            _ => None,
        };
        Ok(ClaimsFit {
            set,
            fitted,
            base,
            ranges,
            settings,
            completion,
        })
    }

    /// The parameter set of the free values `values`.
    pub fn params_of(&self, values: &[f64]) -> Result<Params> {
        let mut p = self.base.clone();
        for (r, &v) in self.ranges.iter().zip(values) {
            p.set(&r.key, Value::Number(v))?;
        }
        p.validate()?;
        Ok(p)
    }

    /// The start set's free values.
    pub fn start_values(&self) -> Vec<f64> {
        self.ranges
            .iter()
            .map(|r| self.base.get(&r.key).unwrap_or(f64::NAN))
            .collect()
    }

    /// `J` of the fitted claims' margins.
    pub fn objective(&self, margins: &[f64]) -> f64 {
        self.fitted
            .iter()
            .zip(margins)
            .map(|(&i, &m)| {
                let c = &self.set.claims[i];
                let w = if c.required { 4.0 } else { 1.0 };
                let m = if m.is_finite() { m } else { -3.0 };
                let pull = match c.check {
                    Check::UpperThreshold { .. } | Check::LowerThreshold { .. } => {
                        0.01 * (1.0 - m).powi(2)
                    }
                    _ => 0.0,
                };
                w * ((-m).clamp(0.0, 3.0) + pull)
            })
            .sum()
    }

    /// Evaluate the fitted claims at the free values `values` (never fails: a set out of
    /// the ranges or refused by the model is rejected with objective [`REJECTED`] plus its
    /// distance to the box).
    pub fn evaluate(&self, values: &[f64], stage: Stage, start: usize) -> Evaluation {
        let mut e = Evaluation {
            stage,
            start,
            values: values.to_vec(),
            margins: vec![f64::NAN; self.fitted.len()],
            ours: vec![String::new(); self.fitted.len()],
            objective: REJECTED,
            required_holding: 0,
            holding: 0,
            rejected: String::new(),
            cpu_seconds: 0.0,
        };
        let mut dist = 0.0;
        let mut why = Vec::new();
        for (r, &v) in self.ranges.iter().zip(values) {
            if let Some((reason, d2)) = r.outside(v) {
                why.push(reason);
                dist += d2;
            }
        }
        if !why.is_empty() {
            e.objective = REJECTED + dist;
            e.rejected = why.join("; ");
            return e;
        }
        let p = match self.params_of(values) {
            Ok(p) => p,
            Err(err) => {
                e.rejected = format!("refused by the model: {err:#}");
                return e;
            }
        };
        let findings: Vec<Finding> = super::evaluate(&self.set, &self.fitted, &p, &self.settings);
        e.margins = findings.iter().map(|f| f.margin).collect();
        e.ours = findings.iter().map(|f| f.ours.clone()).collect();
        e.holding = findings.iter().filter(|f| f.pass).count();
        e.required_holding = self
            .fitted
            .iter()
            .zip(&findings)
            .filter(|(i, f)| self.set.claims[**i].required && f.pass)
            .count();
        e.objective = self.objective(&e.margins);
        e
    }

    /// The global stage's point `i` (`0`: the start set).
    pub fn global_point(&self, i: usize, seed: u64) -> Vec<f64> {
        if i == 0 {
            return self.start_values();
        }
        let d = self.ranges.len();
        let mut rng = poincare::rng::SplitMix64::new(seed);
        let shift: Vec<f64> = (0..d).map(|_| rng.next_f64()).collect();
        primes(d)
            .iter()
            .zip(&self.ranges)
            .zip(&shift)
            .map(|((&b, r), &s)| r.at((radical_inverse(i as u64, b) + s).fract()))
            .collect()
    }

    /// `values` with `kappa` and `cq_hat` completed to the thresholds ([`Completion`]);
    /// unchanged without a completion, or where a threshold run fails or a set is
    /// refused (the evaluation then says why).
    pub fn complete(&self, values: &[f64]) -> Vec<f64> {
        let mut v = values.to_vec();
        let Some(c) = self.completion else { return v };
        let s = &self.settings;
        for _ in 0..COMPLETION_STEPS {
            let Ok(p) = self.params_of(&v) else { break };
            let (up, lo) = rayon::join(
                || {
                    crate::calibrate::upper_threshold(
                        &p,
                        s.threshold_method,
                        &s.threshold_settings,
                        &s.thresholds,
                    )
                },
                || {
                    crate::calibrate::lower_threshold(
                        &p,
                        s.threshold_method,
                        &s.threshold_settings,
                        &s.thresholds,
                    )
                },
            );
            if !(up.value.is_finite() && lo.value.is_finite() && up.value > 0.0 && lo.value > 0.0) {
                break;
            }
            let (rk, rc) = (&self.ranges[c.kappa], &self.ranges[c.cq_hat]);
            v[c.kappa] = (v[c.kappa] * (up.value / c.upper).powf(1.0 / 1.2)).clamp(rk.lo, rk.hi);
            v[c.cq_hat] = (v[c.cq_hat] * (c.lower / lo.value)).clamp(rc.lo, rc.hi);
        }
        v
    }

    /// The global stage's point `i` as evaluated: [`ClaimsFit::global_point`], with
    /// `kappa` and `cq_hat` from the start set and completed ([`ClaimsFit::complete`])
    /// where there is a completion (index 0, the start set, is left as it is).
    pub fn global_candidate(&self, i: usize, seed: u64) -> Vec<f64> {
        let mut v = self.global_point(i, seed);
        if let (Some(c), true) = (self.completion, i > 0) {
            let start = self.start_values();
            v[c.kappa] = start[c.kappa];
            v[c.cq_hat] = start[c.cq_hat];
            v = self.complete(&v);
        }
        v
    }

    /// What determines the evaluations (the journal's fingerprint).
    pub fn description(&self, plan: &Plan) -> String {
        let fitted: Vec<_> = self.fitted.iter().map(|&i| &self.set.claims[i]).collect();
        format!(
            "claims fit v2; completion {:?}; claims {fitted:?}; base {:?}; ranges {:?}; global {} starts {} iters {} step {} seed {}; settings {:?}",
            self.completion,
            self.base,
            self.ranges,
            plan.global,
            plan.starts,
            plan.local_iters,
            plan.step,
            plan.seed,
            self.settings
        )
    }

    fn capacity(&self, plan: &Plan) -> usize {
        let d = self.ranges.len();
        plan.global + plan.starts * ((d + 1) + plan.local_iters as usize * (d + 2))
    }

    /// Run both stages, journaled at `journal` (resumed unless `fresh`).
    pub fn run(
        &self,
        plan: &Plan,
        journal: &Path,
        fresh: bool,
        progress: &dyn Progress,
    ) -> Result<FitResult> {
        plan.validate()?;
        let n = self.capacity(plan);
        let header = Header {
            fingerprint: sweep::fingerprint(&self.description(plan)),
            n: n as u64,
            record: Evaluation::NAME.to_string(),
            schema: Evaluation::SCHEMA,
        };
        let opened = Journal::open::<Evaluation>(journal, &header, fresh)?;
        let resumed = opened.done.iter().flatten().count();
        let mut ledger = Ledger {
            journal: opened.journal,
            done: opened.done,
            fit: self,
        };
        if resumed > 0 {
            progress.note(&format!("resuming: {resumed} evaluations journaled"));
        }
        let clock = CpuClock::start();
        let over = |clock: &CpuClock| clock.seconds() > plan.budget_cpu;
        let mut stopped = false;
        let mut evaluations: Vec<Evaluation> = Vec::new();
        let computed = AtomicUsize::new(0);

        // Global stage.
        progress.start(
            "global",
            plan.global,
            ledger.done[..plan.global].iter().flatten().count(),
        );
        let batch = 4 * rayon::current_num_threads().max(1);
        let mut i = 0;
        while i < plan.global {
            let end = (i + batch).min(plan.global);
            let todo: Vec<usize> = (i..end).filter(|&k| ledger.done[k].is_none()).collect();
            if !todo.is_empty() && over(&clock) {
                stopped = true;
                break;
            }
            let before = clock.seconds();
            let fresh_evals: Vec<(usize, Evaluation)> = todo
                .par_iter()
                .map(|&k| {
                    (
                        k,
                        self.evaluate(&self.global_point(k, plan.seed), Stage::Global, 0),
                    )
                })
                .collect();
            let each = (clock.seconds() - before) / fresh_evals.len().max(1) as f64;
            computed.fetch_add(fresh_evals.len(), Ordering::Relaxed);
            for (k, mut e) in fresh_evals {
                e.cpu_seconds = each;
                ledger.journal.append(k, &e)?;
                ledger.done[k] = Some(e);
            }
            for _ in i..end {
                progress.advance();
            }
            i = end;
        }
        ledger.journal.sync()?;
        progress.finish();
        evaluations.extend(ledger.done[..i].iter().flatten().cloned());

        // Local stage.
        let mut local_runs = Vec::new();
        if !stopped && plan.starts > 0 && plan.local_iters > 0 {
            let starts = best_distinct(&evaluations, plan.starts);
            let next = Mutex::new((plan.global, false));
            let shared = Mutex::new(ledger);
            for (s, &g) in starts.iter().enumerate() {
                let stop = Mutex::new(None);
                let problem = Local {
                    stop: &stop,
                    ledger: &shared,
                    next: &next,
                    start: s,
                    clock: &clock,
                    budget: plan.budget_cpu,
                    computed: &computed,
                };
                let x0: Vec<f64> = self
                    .ranges
                    .iter()
                    .zip(&evaluations[g].values)
                    .map(|(r, &v)| r.to_x(v))
                    .collect();
                let simplex =
                    crate::calibrate::initial_simplex(&x0, plan.step, plan.seed + s as u64);
                let solver = NelderMead::new(simplex).with_sd_tolerance(1e-9)?;
                let ran = Executor::new(problem, solver)
                    .configure(|st| st.max_iters(plan.local_iters))
                    .run();
                let stopped_by = stop
                    .lock()
                    .map_err(|_| anyhow::anyhow!("stop lock poisoned"))?
                    .take();
                let ran = match stopped_by {
                    Some(e) => Err(e),
                    None => ran,
                };
                match ran {
                    Ok(res) => {
                        let st = res.state();
                        local_runs
                            .push((st.get_iter(), format!("{:?}", st.get_termination_status())));
                    }
                    Err(e) => {
                        let budget = next.lock().map(|n| n.1).unwrap_or(false);
                        if budget {
                            stopped = true;
                            local_runs.push((0, "stopped by the budget".into()));
                            break;
                        }
                        return Err(anyhow::anyhow!("Nelder-Mead run {s}: {e}"));
                    }
                }
            }
            ledger = shared
                .into_inner()
                .map_err(|_| anyhow::anyhow!("journal lock poisoned"))?;
            ledger.journal.sync()?;
            let used = next.lock().map(|n| n.0).unwrap_or(plan.global);
            evaluations.extend(ledger.done[plan.global..used].iter().flatten().cloned());
        }
        let best = best_distinct(&evaluations, 5);
        let conflicts = self.conflicts(&evaluations);
        Ok(FitResult {
            evaluations,
            best,
            conflicts,
            stopped_by_budget: stopped,
            local_runs,
            cpu_seconds: clock.seconds(),
            computed: computed.into_inner(),
        })
    }

    /// Pairs of fitted claims that each hold for some evaluated set but never together.
    pub fn conflicts(&self, evaluations: &[Evaluation]) -> Vec<(String, String)> {
        let holds = |e: &Evaluation, k: usize| e.rejected.is_empty() && e.margins[k] >= 0.0;
        let m = self.fitted.len();
        let mut out = Vec::new();
        for a in 0..m {
            for b in a + 1..m {
                let some_a = evaluations.iter().any(|e| holds(e, a));
                let some_b = evaluations.iter().any(|e| holds(e, b));
                let both = evaluations.iter().any(|e| holds(e, a) && holds(e, b));
                if some_a && some_b && !both {
                    out.push((
                        self.set.claims[self.fitted[a]].id.clone(),
                        self.set.claims[self.fitted[b]].id.clone(),
                    ));
                }
            }
        }
        out
    }
}

/// Indices of the `k` best evaluations with distinct values, best first (ties by index).
pub fn best_distinct(evaluations: &[Evaluation], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..evaluations.len()).collect();
    order.sort_by(|&a, &b| {
        evaluations[a]
            .objective
            .total_cmp(&evaluations[b].objective)
            .then(a.cmp(&b))
    });
    let mut out: Vec<usize> = Vec::new();
    for i in order {
        if out.len() == k {
            break;
        }
        if !out
            .iter()
            .any(|&j| evaluations[j].values == evaluations[i].values)
        {
            out.push(i);
        }
    }
    out
}

/// The Nelder-Mead problem: one evaluation at a time, each journaled under the next index.
struct Local<'a, 'b> {
    ledger: &'a Mutex<Ledger<'b>>,
    next: &'a Mutex<(usize, bool)>,
    start: usize,
    clock: &'a CpuClock,
    budget: f64,
    computed: &'a AtomicUsize,
    /// Why the run must stop (the budget, a journal error), once it must: later costs
    /// are `+inf` without an evaluation, and the caller reports it after the run.
    /// (argmin's Nelder-Mead unwraps the costs of its first simplex, so a cost never
    /// returns an error.)
    stop: &'a Mutex<Option<anyhow::Error>>,
}

impl CostFunction for Local<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let mut stop = self
            .stop
            .lock()
            .map_err(|_| anyhow::anyhow!("stop lock poisoned"))?;
        if stop.is_some() {
            return Ok(f64::INFINITY);
        }
        match self.evaluate(x) {
            Ok(objective) => Ok(objective),
            Err(e) => {
                *stop = Some(e);
                Ok(f64::INFINITY)
            }
        }
    }
}

impl Local<'_, '_> {
    /// The objective at `x`: replayed from the journal, or evaluated and journaled.
    fn evaluate(&self, x: &[f64]) -> anyhow::Result<f64> {
        let mut ledger = self
            .ledger
            .lock()
            .map_err(|_| anyhow::anyhow!("journal lock poisoned"))?;
        let mut next = self
            .next
            .lock()
            .map_err(|_| anyhow::anyhow!("counter lock poisoned"))?;
        let k = next.0;
        let values: Vec<f64> = ledger
            .fit
            .ranges
            .iter()
            .zip(x)
            .map(|(r, &x)| r.value_of(x))
            .collect();
        ensure!(
            k < ledger.done.len(),
            "the journal's capacity ({}) is exhausted",
            ledger.done.len()
        );
        if let Some(e) = &ledger.done[k] {
            let same = e.values.len() == values.len()
                && e.values
                    .iter()
                    .zip(&values)
                    .all(|(a, b)| a.to_bits() == b.to_bits());
            ensure!(
                same,
                "journal evaluation {k} is of another point: the journal belongs to another run; pass --fresh"
            );
            next.0 += 1;
            return Ok(e.objective);
        }
        if self.clock.seconds() > self.budget {
            next.1 = true;
            bail!("stopped by the budget");
        }
        let before = self.clock.seconds();
        let mut e = ledger.fit.evaluate(&values, Stage::Local, self.start);
        e.cpu_seconds = self.clock.seconds() - before;
        ledger.journal.append(k, &e)?;
        self.computed.fetch_add(1, Ordering::Relaxed);
        let objective = e.objective;
        ledger.done[k] = Some(e);
        next.0 += 1;
        Ok(objective)
    }
}
